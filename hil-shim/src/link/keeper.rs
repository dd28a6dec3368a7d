//! Where the target keeps its controller across a reset: the [`Keeper`] the
//! [`TargetLink`] saves the controller's snapshot into after every step and restores it
//! from after a reset.
//!
//! Summary: a configuration starts a new flight ([`Keeper::forget`]: nothing of an
//! earlier one is restored); each step is followed by [`Keeper::save`], and the step's
//! log records go to the host only when the save completed (what the host has, the
//! keeper has); after a reset [`Keeper::restore`] rebuilds the controller
//! (`Controller::restore`, which resumes, or holds with the reason logged).
//! [`Keeper::cut_power_after`] plans the power failure of a rig's reset during the next
//! save. [`Forgetful`] keeps nothing: every save succeeds, a restore finds no snapshot.
//!
//! The `pil` firmware keeps the snapshot in RAM that survives a system reset, through the
//! controller's `SnapshotStore` (sequential-storage) over a NOR-flash driver of that RAM;
//! the host's in-process target keeps it in a `RamFlash` the same way.
//!
//! [`TargetLink`]: crate::link::TargetLink
//! [`Keeper`]: crate::link::keeper::Keeper
//! [`Keeper::forget`]: crate::link::keeper::Keeper::forget
//! [`Keeper::save`]: crate::link::keeper::Keeper::save
//! [`Keeper::restore`]: crate::link::keeper::Keeper::restore
//! [`Keeper::cut_power_after`]: crate::link::keeper::Keeper::cut_power_after
//! [`Forgetful`]: crate::link::keeper::Forgetful

use tether_controller::{Controller, Restored, Tick, ValidConfig};

/// Bytes of the NOR flash a target keeps its snapshot in: four 4 KiB erase pages, each
/// holding one full snapshot (`SNAPSHOT_MAX_LEN` and the store's item header). The SIL
/// flight computer's flash has the same geometry, so that a save cut after the same
/// number of bytes leaves the same flash in both (PIL equals SIL across resets).
pub const KEPT_FLASH_LEN: usize = 4 * 4_096;

/// The erase page of that flash, bytes.
pub const KEPT_PAGE_LEN: usize = 4_096;

/// What the target keeps across a reset (module doc).
pub trait Keeper {
    /// A new flight: whatever was kept is erased, so that no restore finds it.
    fn forget(&mut self);

    /// Keeps the snapshot of `controller` after its step of tick `now`; `false` when it
    /// was not kept whole (the power failed during the save): the previous one is then
    /// what a restore finds.
    fn save(&mut self, controller: &Controller, now: Tick) -> bool;

    /// The controller after a reset, for a first step at `now`, put into `slot`: restored
    /// from what was kept (`Controller::restore`; the tether at `length_m` when nothing
    /// readable was). Into a slot, not returned: a 4 KB controller returned by value is
    /// copied through every frame on the way (the stack figures in BENCHMARKS.md).
    fn restore(
        &mut self,
        config: &ValidConfig,
        now: Tick,
        length_m: f32,
        slot: &mut Option<Controller>,
    ) -> Restored;

    /// The power fails during the next save, after `bytes` bytes of it changed.
    fn cut_power_after(&mut self, bytes: u32);
}

/// A keeper that keeps nothing (a target without persistence): every save succeeds and
/// is lost, a restore finds no snapshot (`Restored::Damaged`, a new controller in hold).
#[derive(Clone, Copy, Debug, Default)]
pub struct Forgetful;

impl Keeper for Forgetful {
    fn forget(&mut self) {}

    fn save(&mut self, _: &Controller, _: Tick) -> bool {
        true
    }

    fn restore(
        &mut self,
        config: &ValidConfig,
        now: Tick,
        length_m: f32,
        slot: &mut Option<Controller>,
    ) -> Restored {
        Controller::restore(slot, config, &[], now, length_m)
    }

    fn cut_power_after(&mut self, _: u32) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kept flash is four erase pages of 4 KiB, each longer than the longest
    /// snapshot, as the SIL flight computer's flash is (a mutation run turned `4 * 4_096`
    /// into `4 + 4_096` and `4 / 4_096` with every test green).
    #[test]
    fn kept_flash_is_four_pages_each_holding_a_snapshot() {
        assert_eq!(KEPT_PAGE_LEN, 4_096);
        assert_eq!(KEPT_FLASH_LEN, 4 * KEPT_PAGE_LEN);
        const { assert!(tether_controller::SNAPSHOT_MAX_LEN < KEPT_PAGE_LEN) };
    }
}
