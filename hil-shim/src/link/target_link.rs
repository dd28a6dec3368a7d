//! The target's end of the link around the controller: what the firmware does with each
//! received byte and each tick, sans-IO.
//!
//! Summary: [`TargetLink::serve`] takes one received byte; when it completes a good
//! sensor frame, the controller steps once on exactly that frame's inputs and the answer
//! (winch command, mode, link health, up to five log records) is encoded for the host.
//! A bad frame is counted and never reaches the controller. [`TargetLink::guard`] gives
//! the command the winch may fly at a tick of the target's own clock: the controller's
//! while the link is fresh, [`WinchCommand::Hold`] once no good frame has arrived for
//! more than the configured timeout (and before the first one). Good frames make the link
//! fresh again at once.
//!
//! I/O: bytes in, encoded command frames out, the winch command to apply; the firmware
//! moves the bytes over its UART and owns the clock, so the same code runs on the host in
//! tests.
//!
//! Assumptions and limitations: lockstep, one command message per sensor message; the
//! controller is stepped at the sensor message's tick (the host's clock), the staleness
//! timeout counts target ticks.
//!
//! [`TargetLink::serve`]: crate::link::TargetLink::serve
//! [`TargetLink::guard`]: crate::link::TargetLink::guard
//! [`WinchCommand::Hold`]: tether_controller::WinchCommand::Hold

use super::health::Health;
use super::message::{CommandMessage, Direction, LogBytes, Message};
use super::monitor::LinkMonitor;
use super::receiver::Receiver;
use super::records::drain_records;
use super::transmitter::{EncodeError, Transmitter};
use tether_controller::{Controller, Output, Tick, WinchCommand};

/// Receiver, transmitter and staleness monitor of the target.
#[derive(Debug)]
pub struct TargetLink {
    rx: Receiver,
    tx: Transmitter,
    monitor: LinkMonitor,
    last_command: WinchCommand,
}

impl TargetLink {
    /// A link that goes stale after more than `stale_timeout_ticks` target ticks without a
    /// good frame.
    pub const fn new(stale_timeout_ticks: u64) -> Self {
        Self {
            rx: Receiver::new(Direction::ToTarget),
            tx: Transmitter::new(),
            monitor: LinkMonitor::new(stale_timeout_ticks),
            last_command: WinchCommand::Hold,
        }
    }

    /// Takes one byte received at target tick `now_tick`. When it completes a good sensor
    /// frame, steps `controller` on it and encodes the answer into `out` (at least
    /// [`ENCODED_LEN_MAX`](super::ENCODED_LEN_MAX) bytes), returning the encoded length.
    pub fn serve(
        &mut self,
        byte: u8,
        now_tick: u64,
        controller: &mut Controller,
        out: &mut [u8],
    ) -> Option<Result<usize, EncodeError>> {
        let received = self.rx.push(byte)?.ok()?;
        let Message::Sensor(sensor) = received.message else {
            // The receiver only accepts host-to-target kinds; nothing else reaches here.
            return None;
        };
        self.monitor.frame_received(now_tick);
        let output = controller.step(sensor.tick, &sensor.inputs);
        self.last_command = output.command;
        let message = self.answer(sensor.tick, &output, controller);
        Some(self.tx.encode(&Message::Command(message), out))
    }

    /// The winch command to fly at target tick `now_tick`: the controller's last command
    /// while the link is fresh, `Hold` while it is waiting or stale.
    pub fn guard(&mut self, now_tick: u64) -> WinchCommand {
        self.monitor.update(now_tick);
        self.monitor.guard(self.last_command)
    }

    /// The health the target reports.
    pub fn health(&self) -> Health {
        Health {
            rx: *self.rx.counters(),
            link: self.monitor.state(),
            stale_episodes: self.monitor.stale_episodes(),
        }
    }

    fn answer(&self, tick: Tick, output: &Output, controller: &mut Controller) -> CommandMessage {
        let mut log = LogBytes::new();
        drain_records(controller.log_mut(), &mut log);
        CommandMessage {
            tick,
            winch: output.command,
            mode: output.mode,
            health: self.health(),
            log,
        }
    }
}

#[cfg(test)]
mod tests;
