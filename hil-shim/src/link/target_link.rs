//! The target's end of the link around the controller: what the firmware does with each
//! received byte and each tick, sans-IO.
//!
//! Summary: the target's controller does not exist until the host configures it:
//! [`TargetLink::serve`] takes one received byte; a good configure frame is validated
//! with `Config::validate` (and the initial length checked finite and positive) and, when
//! valid, builds a fresh controller; either way it is answered with the verdict (the
//! refused field, never a panic). A good sensor frame steps the controller once on
//! exactly that frame's inputs and the answer (winch command, mode, link health, up to
//! five log records) is encoded for the host; before a valid configuration it is answered
//! with `Hold` and counted. A good flush frame is answered with the last decision again
//! and the next records still in the controller's ring, so that none is lost at the end of
//! a run. A bad frame is counted and never reaches the controller. [`TargetLink::guard`]
//! gives the command the winch may fly at a tick of the target's own clock: the
//! controller's while the link is fresh, [`WinchCommand::Hold`] once no good frame has
//! arrived for more than the configured timeout (and before the first one). Good frames
//! make the link fresh again at once.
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
use super::message::{
    CommandMessage, ConfigureMessage, ConfiguredMessage, Direction, LogBytes, Message, Verdict,
};
use super::monitor::LinkMonitor;
use super::receiver::Receiver;
use super::records::drain_records;
use super::transmitter::{EncodeError, Transmitter};
use tether_controller::Problem;
use tether_controller::{ConfigError, Controller, Mode, Tick, WinchCommand};

/// Receiver, transmitter, staleness monitor and (once configured) the controller of the
/// target.
#[derive(Debug)]
pub struct TargetLink {
    rx: Receiver,
    tx: Transmitter,
    monitor: LinkMonitor,
    controller: Option<Controller>,
    last: Decided,
    unconfigured_frames: u32,
    configures: u32,
    last_configure: Option<Result<(), ConfigError>>,
}

/// The last decision sent, repeated in the answers to flush messages.
#[derive(Clone, Copy, Debug)]
struct Decided {
    tick: Tick,
    command: WinchCommand,
    mode: Mode,
}

impl TargetLink {
    /// An unconfigured link that goes stale after more than `stale_timeout_ticks` target
    /// ticks without a good frame.
    pub const fn new(stale_timeout_ticks: u64) -> Self {
        Self {
            rx: Receiver::new(Direction::ToTarget),
            tx: Transmitter::new(),
            monitor: LinkMonitor::new(stale_timeout_ticks),
            controller: None,
            last: Decided {
                tick: Tick::new(0),
                command: WinchCommand::Hold,
                mode: Mode::Hold,
            },
            unconfigured_frames: 0,
            configures: 0,
            last_configure: None,
        }
    }

    /// Takes one byte received at target tick `now_tick`. When it completes a good frame,
    /// acts on it (configure, step, flush) and encodes the answer into `out` (at least
    /// [`ENCODED_LEN_MAX`](super::ENCODED_LEN_MAX) bytes), returning the encoded length.
    pub fn serve(
        &mut self,
        byte: u8,
        now_tick: u64,
        out: &mut [u8],
    ) -> Option<Result<usize, EncodeError>> {
        let received = self.rx.push(byte)?.ok()?;
        self.monitor.frame_received(now_tick);
        let answer = match received.message {
            Message::Configure(configure) => Message::Configured(self.configure(configure)),
            Message::Sensor(sensor) => {
                self.last = match &mut self.controller {
                    Some(controller) => {
                        let output = controller.step(sensor.tick, &sensor.inputs);
                        Decided {
                            tick: sensor.tick,
                            command: output.command,
                            mode: output.mode,
                        }
                    }
                    None => {
                        self.unconfigured_frames = self.unconfigured_frames.saturating_add(1);
                        Decided {
                            tick: sensor.tick,
                            command: WinchCommand::Hold,
                            mode: Mode::Hold,
                        }
                    }
                };
                Message::Command(self.answer())
            }
            Message::Flush => Message::Command(self.answer()),
            // The receiver only accepts host-to-target kinds; nothing else reaches here.
            Message::Command(_) | Message::Configured(_) => return None,
        };
        Some(self.tx.encode(&answer, out))
    }

    /// The winch command to fly at target tick `now_tick`: the controller's last command
    /// while the link is fresh, `Hold` while it is waiting or stale.
    pub fn guard(&mut self, now_tick: u64) -> WinchCommand {
        self.monitor.update(now_tick);
        self.monitor.guard(self.last.command)
    }

    /// The health the target reports.
    pub fn health(&self) -> Health {
        Health {
            rx: *self.rx.counters(),
            link: self.monitor.state(),
            stale_episodes: self.monitor.stale_episodes(),
        }
    }

    /// The controller, once a valid configuration has arrived.
    pub const fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }

    /// The tick, winch command and mode of the last answer (tick 0, `Hold`, `Hold` before
    /// any sensor message): what the firmware logs when the command or mode changes.
    pub const fn decision(&self) -> (Tick, WinchCommand, Mode) {
        (self.last.tick, self.last.command, self.last.mode)
    }

    /// How many configure messages were served, and the verdict on the last one (`None`
    /// before any): `Ok` when it built a controller, else the refused field.
    pub const fn configure_outcome(&self) -> (u32, Option<Result<(), ConfigError>>) {
        (self.configures, self.last_configure)
    }

    /// Sensor messages answered with `Hold` because no valid configuration was in place.
    pub const fn unconfigured_frames(&self) -> u32 {
        self.unconfigured_frames
    }

    /// Validates `configure`; when valid, a fresh controller replaces any previous one.
    /// Never inlined: the new `Controller` (3 KB) passes through this frame, which
    /// would otherwise sit in `serve`'s on every sensor message.
    #[inline(never)]
    fn configure(&mut self, configure: ConfigureMessage) -> ConfiguredMessage {
        let length = configure.initial_length_m;
        let outcome = if !length.is_finite() || length <= 0.0 {
            Err(ConfigError {
                field: "initial_length_m",
                problem: if length.is_finite() {
                    Problem::OutOfRange
                } else {
                    Problem::NotFinite
                },
            })
        } else {
            configure.config.validate().map(|valid| {
                self.controller = Some(Controller::new(valid, length));
            })
        };
        self.configures = self.configures.saturating_add(1);
        self.last_configure = Some(outcome);
        let verdict = match outcome {
            Ok(()) => Verdict::Accepted,
            Err(error) => Verdict::refused(error),
        };
        ConfiguredMessage {
            verdict,
            unconfigured_frames: self.unconfigured_frames,
        }
    }

    /// The last decision with the next log records waiting in the controller's ring.
    fn answer(&mut self) -> CommandMessage {
        let mut log = LogBytes::new();
        if let Some(controller) = &mut self.controller {
            drain_records(controller.log_mut(), &mut log);
        }
        CommandMessage {
            tick: self.last.tick,
            winch: self.last.command,
            mode: self.last.mode,
            health: self.health(),
            log,
        }
    }
}

#[cfg(test)]
mod tests;
