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
//! a run. A bad frame is counted and never reaches the controller.
//!
//! Persistence ([`TargetLink::serve_kept`], with a [`Keeper`]): after each step the
//! controller's snapshot is saved, and the step's log records go into the answer only
//! when the save completed (the others stay in the ring, which the next save keeps); an
//! accepted configuration erases what was kept (a new flight). A reset message arms a
//! power cut during the next step's save; that step is answered as usual and
//! [`TargetLink::reset_due`] then tells the firmware to reset. After the reset, a restore
//! message (validated as a configuration) rebuilds the controller from the keeper and is
//! answered with what the restore found. [`TargetLink::serve`] serves with a keeper that
//! keeps nothing ([`Forgetful`]). [`TargetLink::guard`]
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
//! [`TargetLink::serve_kept`]: crate::link::TargetLink::serve_kept
//! [`TargetLink::reset_due`]: crate::link::TargetLink::reset_due
//! [`Keeper`]: crate::link::keeper::Keeper
//! [`Forgetful`]: crate::link::keeper::Forgetful
//! [`WinchCommand::Hold`]: tether_controller::WinchCommand::Hold

use super::health::{Health, LinkState, RxCounters};
use super::keeper::{Forgetful, Keeper};
use super::message::{
    CommandMessage, ConfigureMessage, ConfiguredMessage, Direction, Kind, LogBytes, ParseError,
    ResetMessage, RestoreMessage, RestoredMessage, SensorMessage, Verdict, parse_into,
};
use super::monitor::LinkMonitor;
use super::receiver::Receiver;
use super::records::drain_records;
use super::transmitter::{ENCODED_LEN_MAX, EncodeError, Transmitter};
use tether_controller::Problem;
use tether_controller::{ConfigError, Controller, Mode, Restored, Tick, WinchCommand};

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
    /// The last good restore message, decoded in place.
    restore: Option<RestoreMessage>,
    /// The power cut armed for the next step's save: its bytes.
    reset_armed: Option<u32>,
    /// The last answer was the step of an armed power cut: the target resets now.
    reset_due: bool,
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
    restores: u32,
    last_restore: Option<Restored>,
}

/// A good frame's body, in its slot of the link.
enum Inbound<'a> {
    Sensor(&'a SensorMessage),
    Configure(&'a ConfigureMessage),
    Flush,
    Reset(ResetMessage),
    Restore(&'a RestoreMessage),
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
                restores: 0,
                last_restore: None,
            },
            sensor: None,
            configure: None,
            restore: None,
            reset_armed: None,
            reset_due: false,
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

    /// Takes one byte received at target tick `now_tick`, with nothing kept across a
    /// reset ([`Forgetful`]): [`serve_kept`](Self::serve_kept).
    pub fn serve(&mut self, byte: u8, now_tick: u64) -> Option<Result<&[u8], EncodeError>> {
        self.serve_kept(byte, now_tick, &mut Forgetful)
    }

    /// Takes one byte received at target tick `now_tick`. When it completes a good frame,
    /// acts on it (configure, step and save into `keeper`, flush, arm a reset, restore
    /// from `keeper`) and returns the encoded answer, in the link's own buffer (none to a
    /// reset message). Never inlined, nor the step and the configuration under it: each
    /// frame then holds only its own locals, not the sum of every path's (the stack
    /// depth in BENCHMARKS.md).
    #[inline(never)]
    pub fn serve_kept<K: Keeper>(
        &mut self,
        byte: u8,
        now_tick: u64,
        keeper: &mut K,
    ) -> Option<Result<&[u8], EncodeError>> {
        let pending = self.rx.push_frame(byte)?.ok()?;
        let payload = self.rx.payload();
        let inbound = match pending.kind {
            Kind::Sensor => parse_into(payload, &mut self.sensor).map(|s| Inbound::Sensor(s)),
            Kind::Configure => {
                parse_into(payload, &mut self.configure).map(|c| Inbound::Configure(c))
            }
            Kind::Flush => parse_into::<()>(payload, &mut None).map(|_| Inbound::Flush),
            Kind::Reset => parse_into(payload, &mut None).map(|r| Inbound::Reset(*r)),
            Kind::Restore => parse_into(payload, &mut self.restore).map(|r| Inbound::Restore(r)),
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
                if answer.verdict == Verdict::Accepted {
                    keeper.forget();
                }
                self.tx.encode_configured(&answer, &mut self.out)
            }
            Inbound::Sensor(sensor) => {
                let tick = sensor.tick;
                if let Some(bytes) = self.reset_armed.take() {
                    keeper.cut_power_after(bytes);
                    self.reset_due = true;
                }
                self.served.step(sensor);
                let kept = match &self.served.controller {
                    Some(controller) => keeper.save(controller, tick),
                    None => true,
                };
                self.encode_answer(kept)
            }
            Inbound::Flush => self.encode_answer(true),
            Inbound::Reset(message) => {
                self.reset_armed = Some(message.save_bytes);
                return None;
            }
            Inbound::Restore(message) => match self.served.restore(message, keeper) {
                Ok(restored) => self
                    .tx
                    .encode_restored(&RestoredMessage { restored }, &mut self.out),
                Err(refused) => self.tx.encode_configured(&refused, &mut self.out),
            },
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

    /// How many restores rebuilt the controller, and what the last one found (`None`
    /// before any).
    pub const fn restore_outcome(&self) -> (u32, Option<Restored>) {
        (self.served.restores, self.served.last_restore)
    }

    /// Whether the last answer was to the step of an armed power cut: the firmware sends
    /// it, then resets (the host restores it after its outage).
    pub const fn reset_due(&self) -> bool {
        self.reset_due
    }

    /// Sensor messages answered with `Hold` because no valid configuration was in place.
    pub const fn unconfigured_frames(&self) -> u32 {
        self.served.unconfigured_frames
    }

    /// Fills the answer in place with the last decision and, when the controller's state
    /// is `kept`, the next log records waiting in its ring (else they wait), and encodes
    /// it.
    fn encode_answer(&mut self, kept: bool) -> Result<usize, EncodeError> {
        let health = self.health();
        let last = self.served.last;
        let answer = &mut self.answer;
        answer.tick = last.tick;
        answer.winch = last.command;
        answer.mode = last.mode;
        answer.expected_efficiency = last.expected_efficiency;
        answer.health = health;
        answer.log.clear();
        if let Some(controller) = self.served.controller.as_mut().filter(|_| kept) {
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

    /// Validates `configure`; when valid, a fresh controller replaces any previous one,
    /// built in its slot (`Controller::configure`). Never inlined: what validating
    /// takes stays out of `serve`'s frame on every sensor message.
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
                Controller::configure(&mut self.controller, &valid, length);
            })
        };
        self.configured(outcome)
    }

    /// Counts a configuration's verdict and builds its answer.
    fn configured(&mut self, outcome: Result<(), ConfigError>) -> ConfiguredMessage {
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

    /// Validates `restore`'s configuration and length; when valid, the controller is
    /// the one `keeper` restores, and the outcome is returned; else the refusal's answer
    /// (counted as a configuration). Never inlined, as [`Served::configure`].
    #[inline(never)]
    fn restore<K: Keeper>(
        &mut self,
        restore: &RestoreMessage,
        keeper: &mut K,
    ) -> Result<Restored, ConfiguredMessage> {
        // Borrowed from the result, not moved out of it: each move of the configuration
        // is a copy in this frame.
        let checked =
            check_length(restore.length_m, "length_m").and_then(|()| restore.config.validate());
        let valid = match &checked {
            Ok(valid) => valid,
            Err(error) => return Err(self.configured(Err(*error))),
        };
        let restored = keeper.restore(valid, restore.tick, restore.length_m, &mut self.controller);
        self.restores = self.restores.saturating_add(1);
        self.last_restore = Some(restored);
        Ok(restored)
    }
}

/// A tether length the controller can start from: finite and positive (else refused as
/// the field `field`).
fn check_length(length_m: f32, field: &'static str) -> Result<(), ConfigError> {
    if length_m.is_finite() && length_m > 0.0 {
        return Ok(());
    }
    Err(ConfigError {
        field,
        problem: if length_m.is_finite() {
            Problem::OutOfRange
        } else {
            Problem::NotFinite
        },
    })
}

#[cfg(test)]
mod tests;
