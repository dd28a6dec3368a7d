//! The flight computer with a flash that survives a reset (the `reset` fault).
//!
//! [`OnBoard`](crate::sil::reset::OnBoard) is the controller in this process with the firmware's persistence loop:
//! each tick it steps, saves its snapshot (`Controller::save`, the log ring included)
//! into a NOR flash in RAM (`RamFlash`, four 4 KiB pages) through the controller's
//! `SnapshotStore` (sequential-storage), and only then sends the tick's log records to
//! the ground: what the ground has, the flash has. A `reset` fault cuts the power during
//! that save after a chosen number of bytes: the tick's records and decisions are lost
//! with it (an engage accepted in that tick is neither flown nor reported, and the
//! ground sends it again). While the computer is off the runner stops the reel; at
//! power-on the computer restores from the flash (`SnapshotStore::load`, `Controller::restore`), which
//! resumes, or holds with its reason logged, and sends the restored ring: the ground
//! drops records it already has by their sequence number (a damaged snapshot starts a
//! new log, numbered from 0, whose records all go down).
//!
//! The runner flies this computer only when the scenario has a `reset` fault: saving a
//! snapshot every tick costs a few kilobytes of flash traffic a tick, which a run without
//! resets need not pay (its flight is the same either way: saving changes nothing the
//! controller decides).

use crate::sil::{Decision, FlightComputer};
use std::convert::Infallible;
use tether_controller::log::Record;
use tether_controller::{
    Controller, Inputs, RamFlash, Restored, SnapshotStore, Tick, ValidConfig, block_on,
};

/// Bytes of the simulated flash: four 4 KiB erase pages, each holding one full snapshot
/// (the geometry of the PIL target's kept flash, so that a cut save leaves the same
/// flash in both).
pub const FLASH_LEN: usize = tether_hil::link::keeper::KEPT_FLASH_LEN;

/// The simulated flash.
pub type Flash = RamFlash<FLASH_LEN>;

/// The controller with its snapshot in flash (module doc).
pub struct OnBoard {
    controller: Controller,
    store: SnapshotStore<Flash>,
    config: ValidConfig,
    /// The sequence number of the last record sent to the ground.
    sent: Option<u32>,
}

impl OnBoard {
    /// Sends the ring's records to the ground, less those it has (`fresh_log`: a new
    /// log numbered from 0, all sent).
    fn send(&mut self, records: &mut Vec<Record>, fresh_log: bool) {
        if fresh_log {
            self.sent = None;
        }
        while let Some(record) = self.controller.log_mut().pop() {
            if self.sent.is_none_or(|last| record.sequence > last) {
                self.sent = Some(record.sequence);
                records.push(record);
            }
        }
    }
}

impl OnBoard {
    /// The computer at first boot: a new controller (`Controller::new`) and an erased flash.
    pub fn new(config: ValidConfig, length_m: f32) -> Self {
        let store = SnapshotStore::new(Flash::new(), 0..FLASH_LEN as u32);
        Self {
            controller: Controller::new(config, length_m),
            // The range is whole pages of the flash: a valid map configuration.
            store: store.unwrap_or_else(|e| unreachable!("flash range: {e:?}")),
            config,
            sent: None,
        }
    }

    /// The controller as it is now.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The flash.
    pub fn flash_mut(&mut self) -> &mut Flash {
        self.store.flash_mut()
    }
}

impl FlightComputer for OnBoard {
    type Error = Infallible;

    fn step(
        &mut self,
        now: Tick,
        inputs: &Inputs,
        records: &mut Vec<Record>,
    ) -> Result<Decision, Self::Error> {
        let out = self.controller.step(now, inputs);
        // A save cut by a power loss leaves the previous snapshot; this tick's records
        // die with the RAM.
        if block_on(self.store.save(&self.controller, now)).is_ok() {
            self.send(records, false);
        }
        Ok(Decision {
            command: out.command,
            mode: out.mode,
            expected_efficiency: out.expected_efficiency,
        })
    }

    fn cut_power_after(&mut self, bytes: usize) {
        self.flash_mut().cut_after(bytes);
    }

    fn restart(
        &mut self,
        now: Tick,
        length_m: f32,
        records: &mut Vec<Record>,
    ) -> Result<Option<Restored>, Self::Error> {
        self.flash_mut().power_on();
        let mut slot = None;
        let bytes = block_on(self.store.load());
        let restored = Controller::restore(&mut slot, &self.config, bytes, now, length_m);
        if let Some(controller) = slot {
            self.controller = controller;
        }
        self.send(records, matches!(restored, Restored::Damaged(_)));
        Ok(Some(restored))
    }
}
