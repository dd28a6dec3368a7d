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
//! Memory: every message lives in the link, not on the stack: a good frame's body is
//! decoded into the link's slot for its kind, the controller steps on that slot by
//! reference, the answer is built in place in the link's answer and encoded into the
//! link's output buffer, which [`TargetLink::serve`] lends to the caller. In the `pil`
//! firmware the link is a static, so the stack holds only the frames of the calls
//! (BENCHMARKS.md, firmware section).
//!
//! Assumptions and limitations: lockstep, one command message per sensor message; the
//! controller is stepped at the sensor message's tick (the host's clock), the staleness
//! timeout counts target ticks.
//!
//! [`TargetLink::serve`]: crate::link::TargetLink::serve
//! [`TargetLink::guard`]: crate::link::TargetLink::guard
//! [`WinchCommand::Hold`]: tether_controller::WinchCommand::Hold

use super::health::{Health, LinkState, RxCounters};
use super::message::{
    CommandMessage, ConfigureMessage, ConfiguredMessage, Direction, Kind, LogBytes, ParseError,
    SensorMessage, Verdict, parse_into,
};
use super::monitor::LinkMonitor;
use super::receiver::Receiver;
use super::records::drain_records;
use super::transmitter::{ENCODED_LEN_MAX, EncodeError, Transmitter};
use tether_controller::Problem;
use tether_controller::{ConfigError, Controller, Mode, Tick, WinchCommand};

/// Receiver, transmitter, staleness monitor and (once configured) the controller of the
/// target, with the storage of the messages (module doc).
#[derive(Debug)]
pub struct TargetLink {
    rx: Receiver,
    tx: Transmitter,
    monitor: LinkMonitor,
    served: Served,
    /// The last good sensor message, decoded in place.
    sensor: Option<SensorMessage>,
    /// The last good configure message, decoded in place.
    configure: Option<ConfigureMessage>,
    /// The command answer, built in place.
    answer: CommandMessage,
    /// The encoded answer, lent to the caller of [`TargetLink::serve`].
    out: [u8; ENCODED_LEN_MAX],
}

/// The controller and what the link did with it.
#[derive(Debug)]
struct Served {
    controller: Option<Controller>,
    last: Decided,
    unconfigured_frames: u32,
    configures: u32,
    last_configure: Option<Result<(), ConfigError>>,
}

/// A good frame's body, in its slot of the link.
enum Inbound<'a> {
    Sensor(&'a SensorMessage),
    Configure(&'a ConfigureMessage),
    Flush,
}

/// The last decision sent, repeated in the answers to flush messages.
#[derive(Clone, Copy, Debug)]
struct Decided {
    tick: Tick,
    command: WinchCommand,
    mode: Mode,
    expected_efficiency: Option<f32>,
}

impl TargetLink {
    /// An unconfigured link that goes stale after more than `stale_timeout_ticks` target
    /// ticks without a good frame.
    pub const fn new(stale_timeout_ticks: u64) -> Self {
        Self {
            rx: Receiver::new(Direction::ToTarget),
            tx: Transmitter::new(),
            monitor: LinkMonitor::new(stale_timeout_ticks),
            served: Served {
                controller: None,
                last: Decided {
                    tick: Tick::new(0),
                    command: WinchCommand::Hold,
                    mode: Mode::Hold,
                    expected_efficiency: None,
                },
                unconfigured_frames: 0,
                configures: 0,
                last_configure: None,
            },
            sensor: None,
            configure: None,
            answer: CommandMessage {
                tick: Tick::new(0),
                winch: WinchCommand::Hold,
                mode: Mode::Hold,
                expected_efficiency: None,
                health: Health {
                    rx: RxCounters::ZERO,
                    link: LinkState::Waiting,
                    stale_episodes: 0,
                },
                log: LogBytes::new(),
            },
            out: [0; ENCODED_LEN_MAX],
        }
    }

    /// Takes one byte received at target tick `now_tick`. When it completes a good frame,
    /// acts on it (configure, step, flush) and returns the encoded answer, in the link's
    /// own buffer. Never inlined, nor the step and the configuration under it: each
    /// frame then holds only its own locals, not the sum of every path's (the stack
    /// depth in BENCHMARKS.md).
    #[inline(never)]
    pub fn serve(&mut self, byte: u8, now_tick: u64) -> Option<Result<&[u8], EncodeError>> {
        let pending = self.rx.push_frame(byte)?.ok()?;
        let payload = self.rx.payload();
        let inbound = match pending.kind {
            Kind::Sensor => parse_into(payload, &mut self.sensor).map(|s| Inbound::Sensor(s)),
            Kind::Configure => {
                parse_into(payload, &mut self.configure).map(|c| Inbound::Configure(c))
            }
            Kind::Flush => parse_into::<()>(payload, &mut None).map(|_| Inbound::Flush),
            // The receiver passes only host-to-target kinds.
            other => Err(ParseError::UnknownKind(other.into())),
        };
        let inbound = match inbound {
            Ok(inbound) => inbound,
            Err(error) => {
                self.rx.reject(error);
                return None;
            }
        };
        self.rx.accept(pending).ok()?;
        self.monitor.frame_received(now_tick);
        let encoded = match inbound {
            Inbound::Configure(message) => {
                let answer = self.served.configure(message);
                self.tx.encode_configured(&answer, &mut self.out)
            }
            Inbound::Sensor(sensor) => {
                self.served.step(sensor);
                self.encode_answer()
            }
            Inbound::Flush => self.encode_answer(),
        };
        Some(encoded.map(|len| self.out.get(..len).unwrap_or(&[])))
    }

    /// The winch command to fly at target tick `now_tick`: the controller's last command
    /// while the link is fresh, `Hold` while it is waiting or stale.
    pub fn guard(&mut self, now_tick: u64) -> WinchCommand {
        self.monitor.update(now_tick);
        self.monitor.guard(self.served.last.command)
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
        self.served.controller.as_ref()
    }

    /// The tick, winch command and mode of the last answer (tick 0, `Hold`, `Hold` before
    /// any sensor message): what the firmware logs when the command or mode changes.
    pub const fn decision(&self) -> (Tick, WinchCommand, Mode) {
        let last = &self.served.last;
        (last.tick, last.command, last.mode)
    }

    /// How many configure messages were served, and the verdict on the last one (`None`
    /// before any): `Ok` when it built a controller, else the refused field.
    pub const fn configure_outcome(&self) -> (u32, Option<Result<(), ConfigError>>) {
        (self.served.configures, self.served.last_configure)
    }

    /// Sensor messages answered with `Hold` because no valid configuration was in place.
    pub const fn unconfigured_frames(&self) -> u32 {
        self.served.unconfigured_frames
    }

    /// Fills the answer in place with the last decision and the next log records
    /// waiting in the controller's ring, and encodes it.
    fn encode_answer(&mut self) -> Result<usize, EncodeError> {
        let health = self.health();
        let last = self.served.last;
        let answer = &mut self.answer;
        answer.tick = last.tick;
        answer.winch = last.command;
        answer.mode = last.mode;
        answer.expected_efficiency = last.expected_efficiency;
        answer.health = health;
        answer.log.clear();
        if let Some(controller) = &mut self.served.controller {
            drain_records(controller.log_mut(), &mut answer.log);
        }
        self.tx.encode_command(&self.answer, &mut self.out)
    }
}

impl Served {
    /// Steps the controller on `sensor` (`Hold` and counted when unconfigured).
    #[inline(never)]
    fn step(&mut self, sensor: &SensorMessage) {
        self.last = match &mut self.controller {
            Some(controller) => {
                let output = controller.step(sensor.tick, &sensor.inputs);
                Decided {
                    tick: sensor.tick,
                    command: output.command,
                    mode: output.mode,
                    expected_efficiency: output.expected_efficiency,
                }
            }
            None => {
                self.unconfigured_frames = self.unconfigured_frames.saturating_add(1);
                Decided {
                    tick: sensor.tick,
                    command: WinchCommand::Hold,
                    mode: Mode::Hold,
                    expected_efficiency: None,
                }
            }
        };
    }

    /// Validates `configure`; when valid, a fresh controller replaces any previous one.
    /// Never inlined: the new `Controller` (3 KB) passes through this frame, which
    /// would otherwise sit in `serve`'s on every sensor message.
    #[inline(never)]
    fn configure(&mut self, configure: &ConfigureMessage) -> ConfiguredMessage {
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
}

#[cfg(test)]
mod tests;
