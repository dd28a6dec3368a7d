//! A target served in this process: the byte stream a [`HostLink`] talks to when no QEMU
//! is wanted (host tests, the simulator's PIL runner tested without an emulator).
//!
//! Summary: [`Loopback`] is a [`TargetLink`] behind an in-memory line: every byte written
//! is served at once (at target tick 0, so the link never goes stale), and the answers
//! are queued for reading. Reading an empty queue returns end of stream, so a host waiting
//! for an answer that never comes fails instead of hanging.
//!
//! Resets: the target keeps its snapshot as the `pil` firmware does, in the controller's
//! `SnapshotStore` over a NOR flash of [`KEPT_FLASH_LEN`] bytes (here a `RamFlash`, whose
//! power a reset message cuts at the byte it names, [`RamKeeper`]). When the target has
//! answered the step of an armed reset, the loopback resets it: a new [`TargetLink`]
//! (its controller, counters and sequence numbers gone), a new store over the kept flash.
//!
//! [`HostLink`]: crate::host::HostLink
//! [`TargetLink`]: crate::link::TargetLink
//! [`KEPT_FLASH_LEN`]: crate::link::keeper::KEPT_FLASH_LEN
//! [`RamKeeper`]: crate::host::loopback::RamKeeper
//! [`Loopback`]: crate::host::loopback::Loopback

use crate::link::TargetLink;
use crate::link::keeper::{KEPT_FLASH_LEN, Keeper};
use std::collections::VecDeque;
use std::io::{self, Read, Write};
use tether_controller::{
    Controller, RamFlash, Restored, SnapshotStore, Tick, ValidConfig, block_on,
};

/// The kept flash of the in-process target.
pub type KeptFlash = RamFlash<KEPT_FLASH_LEN>;

/// The in-process target's keeper: the controller's `SnapshotStore` over a [`KeptFlash`]
/// whose power can be cut at any byte.
pub struct RamKeeper {
    store: SnapshotStore<KeptFlash>,
}

impl RamKeeper {
    /// A store over all of `flash` (whole pages: a valid map range).
    fn over(flash: KeptFlash) -> Self {
        let store = SnapshotStore::new(flash, 0..KEPT_FLASH_LEN as u32);
        Self {
            store: store.unwrap_or_else(|e| unreachable!("kept flash range: {e:?}")),
        }
    }

    /// The target boots again: power back on the flash, a new store over it.
    fn reboot(&mut self) {
        let mut flash = std::mem::replace(self, Self::over(KeptFlash::new()))
            .store
            .into_flash();
        flash.power_on();
        *self = Self::over(flash);
    }
}

impl std::fmt::Debug for RamKeeper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("RamKeeper")
    }
}

impl Keeper for RamKeeper {
    fn forget(&mut self) {
        *self = Self::over(KeptFlash::new());
    }

    fn save(&mut self, controller: &Controller, now: Tick) -> bool {
        block_on(self.store.save(controller, now)).is_ok()
    }

    fn restore(
        &mut self,
        config: &ValidConfig,
        now: Tick,
        length_m: f32,
        slot: &mut Option<Controller>,
    ) -> Restored {
        Controller::restore(slot, config, block_on(self.store.load()), now, length_m)
    }

    fn cut_power_after(&mut self, bytes: u32) {
        self.store.flash_mut().cut_after(bytes as usize);
    }
}

/// A [`TargetLink`] behind an in-memory line.
#[derive(Debug)]
pub struct Loopback {
    target: TargetLink,
    keeper: RamKeeper,
    stale_timeout_ticks: u64,
    resets: u32,
    answers: VecDeque<u8>,
}

impl Loopback {
    /// An unconfigured target whose link goes stale after `stale_timeout_ticks` (never
    /// reached here: the target clock stays at 0), with an erased kept flash.
    pub fn new(stale_timeout_ticks: u64) -> Self {
        Self {
            target: TargetLink::new(stale_timeout_ticks),
            keeper: RamKeeper::over(KeptFlash::new()),
            stale_timeout_ticks,
            resets: 0,
            answers: VecDeque::new(),
        }
    }

    /// How many times the target was reset.
    pub const fn resets(&self) -> u32 {
        self.resets
    }

    /// The target's end, to inspect its controller and health.
    pub const fn target(&self) -> &TargetLink {
        &self.target
    }
}

impl Write for Loopback {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        for &byte in bytes {
            if let Some(encoded) = self.target.serve_kept(byte, 0, &mut self.keeper) {
                let answer = encoded.map_err(|e| io::Error::other(e.to_string()))?;
                self.answers.extend(answer);
                if self.target.reset_due() {
                    self.target = TargetLink::new(self.stale_timeout_ticks);
                    self.keeper.reboot();
                    self.resets += 1;
                }
            }
        }
        Ok(bytes.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Read for Loopback {
    fn read(&mut self, buffer: &mut [u8]) -> io::Result<usize> {
        let n = buffer.len().min(self.answers.len());
        for (slot, byte) in buffer.iter_mut().zip(self.answers.drain(..n)) {
            *slot = byte;
        }
        Ok(n)
    }
}
