//! The messages of the link and their payload encoding (postcard over serde).
//!
//! Summary: the host first sends a [`ConfigureMessage`] (the controller's `Config` and the
//! initial tether length), which the target answers with a [`ConfiguredMessage`]
//! (accepted, or the field it refused). Then one [`SensorMessage`] per controller tick
//! (measurements and at most one telecommand); the target answers with one
//! [`CommandMessage`] (winch command, mode, health and the controller's log records of that
//! tick as opaque bytes). At the end [`Message::Flush`] asks for the records still in the
//! target's ring, answered by a [`CommandMessage`] that repeats the last decision. A
//! [`Message`] is any of these; its [`Kind`] byte goes in the frame header, its body is the
//! frame payload. The configure, configured and flush kinds were added in version 1 after
//! the first two without changing their encodings (an older peer counts the new kinds as
//! unknown and never acts on them); version 2 added the command's expected efficiency,
//! a change of an encoding. Version 3 adds the reset of a rig that cuts the target's
//! power: [`ResetMessage`] (the power fails during the snapshot save of the next step,
//! after a given number of flash bytes; the target answers that step, then resets; the
//! only message with no answer of its own), [`RestoreMessage`] (power back: rebuild the
//! controller from the kept snapshot) and its answer [`RestoredMessage`] (what the restore
//! found). A version-2 target would count them unknown and never reset, so the protocol
//! [`VERSION`] is 3 (a version-2 peer rejects every frame, counted as `version`).
//!
//! Encoding: postcard 1 (stable, documented wire format: varint integers, `f32` as 4
//! little-endian bytes, `Option` as a 0/1 tag, enums as a varint variant index). Parsing is
//! strict: trailing bytes after the body are an error. Field order and variant order are
//! the wire format: changing them changes [`VERSION`].
//!
//! The bodies carry the controller's own types ([`Inputs`], [`Mode`], [`WinchCommand`])
//! through the serde mirrors of [`mirror`], bit for bit.
//!
//! [`SensorMessage`]: crate::link::SensorMessage
//! [`CommandMessage`]: crate::link::CommandMessage
//! [`ConfigureMessage`]: crate::link::ConfigureMessage
//! [`ConfiguredMessage`]: crate::link::ConfiguredMessage
//! [`Message::Flush`]: crate::link::Message::Flush
//! [`ResetMessage`]: crate::link::ResetMessage
//! [`RestoreMessage`]: crate::link::RestoreMessage
//! [`RestoredMessage`]: crate::link::RestoredMessage
//! [`Message`]: crate::link::Message
//! [`Kind`]: crate::link::Kind
//! [`VERSION`]: crate::link::frame::VERSION
//! [`Inputs`]: tether_controller::Inputs
//! [`Mode`]: tether_controller::Mode
//! [`WinchCommand`]: tether_controller::WinchCommand
//! [`mirror`]: crate::link::mirror

use super::health::Health;
use super::mirror;
use serde::{Deserialize, Serialize};
use tether_controller::Inputs;
use tether_controller::Mode;
use tether_controller::Tick;
use tether_controller::{Config, ConfigError, WinchCommand};
use tether_controller::{Problem, Restored};

/// Most controller log records one command message carries (more wait in the
/// controller's ring for the next tick).
pub const LOG_RECORDS_MAX: usize = 5;

/// Most log-record bytes one command message carries: whole records only.
pub const LOG_BYTES_MAX: usize = LOG_RECORDS_MAX * tether_controller::log::RECORD_LEN;

/// Most payload bytes of any message: the largest [`CommandMessage`] (349 bytes with a
/// full log, see the test `largest_command_is_349_bytes_and_fits`) rounded up.
pub const PAYLOAD_LEN_MAX: usize = 352;

/// Longest configuration field name a refusal carries, bytes (the longest `Config` field
/// name has 28).
pub const FIELD_NAME_LEN_MAX: usize = 32;

/// The controller's log records of one tick, as opaque encoded bytes.
pub type LogBytes = heapless::Vec<u8, LOG_BYTES_MAX>;

/// Which way a message goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Direction {
    /// Host (simulator or rig) to target (flight computer).
    ToTarget,
    /// Target to host.
    ToHost,
}

/// The message kind byte of the frame header; unknown values are kept, never acted on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Kind {
    /// [`SensorMessage`], host to target (0x01).
    Sensor,
    /// [`ConfigureMessage`], host to target (0x02).
    Configure,
    /// [`Message::Flush`], host to target (0x03).
    Flush,
    /// [`ResetMessage`], host to target (0x04).
    Reset,
    /// [`RestoreMessage`], host to target (0x05).
    Restore,
    /// [`CommandMessage`], target to host (0x81).
    Command,
    /// [`ConfiguredMessage`], target to host (0x82).
    Configured,
    /// [`RestoredMessage`], target to host (0x83).
    Restored,
    /// Any other byte.
    Unknown(u8),
}

impl Kind {
    /// The direction messages of this kind travel, `None` for an unknown kind.
    pub const fn direction(self) -> Option<Direction> {
        match self {
            Self::Sensor | Self::Configure | Self::Flush | Self::Reset | Self::Restore => {
                Some(Direction::ToTarget)
            }
            Self::Command | Self::Configured | Self::Restored => Some(Direction::ToHost),
            Self::Unknown(_) => None,
        }
    }
}

impl From<u8> for Kind {
    fn from(byte: u8) -> Self {
        match byte {
            0x01 => Self::Sensor,
            0x02 => Self::Configure,
            0x03 => Self::Flush,
            0x04 => Self::Reset,
            0x05 => Self::Restore,
            0x81 => Self::Command,
            0x82 => Self::Configured,
            0x83 => Self::Restored,
            other => Self::Unknown(other),
        }
    }
}

impl From<Kind> for u8 {
    fn from(kind: Kind) -> Self {
        match kind {
            Kind::Sensor => 0x01,
            Kind::Configure => 0x02,
            Kind::Flush => 0x03,
            Kind::Reset => 0x04,
            Kind::Restore => 0x05,
            Kind::Command => 0x81,
            Kind::Configured => 0x82,
            Kind::Restored => 0x83,
            Kind::Unknown(other) => other,
        }
    }
}

/// Host to target: everything the controller receives in one step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorMessage {
    /// Host tick these inputs belong to (the tick the target steps the controller at).
    #[serde(with = "mirror::tick")]
    pub tick: Tick,
    /// The controller's inputs of that tick: α, tether length and rate, tension, orbit
    /// knowledge, telecommand, each with validity and age.
    #[serde(with = "mirror::inputs")]
    pub inputs: Inputs,
}

/// Target to host: what the controller decided this tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CommandMessage {
    /// Tick of the sensor message this answers.
    #[serde(with = "mirror::tick")]
    pub tick: Tick,
    /// The winch command sent to the winch.
    #[serde(with = "mirror::winch_command")]
    pub winch: WinchCommand,
    /// The controller mode after this tick.
    #[serde(with = "mirror::mode")]
    pub mode: Mode,
    /// The active law's expected efficiency (`Output::expected_efficiency`: what the
    /// PIL summary reports as SIL's does), `None` when no law reports one.
    pub expected_efficiency: Option<f32>,
    /// Link health of the target.
    pub health: Health,
    /// The controller's log records of this tick, each in the controller's own encoding
    /// (see [`records`](crate::link::records)); opaque to the link.
    pub log: LogBytes,
}

/// Host to target: the configuration the controller is built with, and its initial
/// tether length. The target validates it with `Config::validate` before building.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConfigureMessage {
    /// The controller's configuration, every field.
    #[serde(with = "mirror::config")]
    pub config: Config,
    /// Tether length the controller starts from, m.
    pub initial_length_m: f32,
}

/// The target's verdict on a configuration.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Verdict {
    /// Valid: a new controller runs on it from the next sensor message.
    Accepted,
    /// Refused by `Config::validate` (or a non-finite or non-positive initial length,
    /// reported as the field `initial_length_m`); the previous state is kept.
    Refused {
        /// Name of the refused field.
        field: heapless::String<FIELD_NAME_LEN_MAX>,
        /// What is wrong with it.
        #[serde(with = "mirror::problem")]
        problem: Problem,
    },
}

impl Verdict {
    /// The refusal of `error`'s field (a name longer than [`FIELD_NAME_LEN_MAX`] is cut).
    pub fn refused(error: ConfigError) -> Self {
        let mut field = heapless::String::new();
        for c in error.field.chars() {
            if field.push(c).is_err() {
                break;
            }
        }
        Self::Refused {
            field,
            problem: error.problem,
        }
    }
}

/// Target to host: the answer to a [`ConfigureMessage`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ConfiguredMessage {
    /// Accepted or refused.
    pub verdict: Verdict,
    /// Sensor messages answered with `Hold` since start because no valid configuration
    /// was in place.
    pub unconfigured_frames: u32,
}

/// Host to target, from a rig that cuts the target's power (the `reset` fault): the power
/// fails during the snapshot save that follows the next sensor message's step, after
/// `save_bytes` bytes of the kept flash changed (0: none of the save; more than the save
/// needs: all of it). The target answers that sensor message (its log records only when
/// the save completed: the others die with the RAM), then resets. No answer of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ResetMessage {
    /// Flash bytes the save changes before the power fails.
    pub save_bytes: u32,
}

/// Host to target, after a reset: power is back. The target validates the configuration
/// as for a [`ConfigureMessage`] (it stands for the constants of a flight image: the
/// flight's state is in the snapshot, which records the configuration's CRC) and rebuilds
/// the controller from the snapshot kept across the reset (`Controller::restore`) for a
/// first step at `tick`; answered with a [`RestoredMessage`], or a [`ConfiguredMessage`]
/// with the refused field.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RestoreMessage {
    /// The tick of the first sensor message after the reset.
    #[serde(with = "mirror::tick")]
    pub tick: Tick,
    /// The controller's configuration, every field.
    #[serde(with = "mirror::config")]
    pub config: Config,
    /// The tether length at boot (as the encoder reads it), m: the controller's length
    /// when the snapshot cannot be read.
    pub length_m: f32,
}

/// Target to host: what the restore after a reset found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RestoredMessage {
    /// Resumed, stale (holding) or damaged (holding, a new log), as `Controller::restore`
    /// returned it.
    #[serde(with = "mirror::restored")]
    pub restored: Restored,
}

/// Any message of the link.
#[derive(Clone, Debug, PartialEq)]
#[allow(
    clippy::large_enum_variant,
    reason = "no heap to box into; the target never builds a Message (it decodes into a slot per kind)"
)]
pub enum Message {
    /// Host to target.
    Sensor(SensorMessage),
    /// Target to host.
    Command(CommandMessage),
    /// Host to target, before the first sensor message.
    Configure(ConfigureMessage),
    /// Target to host, the answer to a configuration.
    Configured(ConfiguredMessage),
    /// Host to target, at the end of a run: send the log records still waiting (no body).
    Flush,
    /// Host to target: a power cut during the next step's save.
    Reset(ResetMessage),
    /// Host to target, after a reset: restore from the kept snapshot.
    Restore(RestoreMessage),
    /// Target to host, the answer to a restore.
    Restored(RestoredMessage),
}

/// Why a payload is not a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ParseError {
    /// The kind byte names no message.
    UnknownKind(u8),
    /// The payload does not decode as its kind, or has trailing bytes.
    Malformed,
}

/// Why a message cannot be emitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EmitError {
    /// The output buffer is too small for the encoded body.
    BufferFull,
}

impl core::fmt::Display for ParseError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::UnknownKind(kind) => write!(f, "unknown message kind 0x{kind:02x}"),
            Self::Malformed => write!(f, "payload does not decode as its message kind"),
        }
    }
}

impl core::error::Error for ParseError {}

impl core::fmt::Display for EmitError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::BufferFull => write!(f, "message does not fit the output buffer"),
        }
    }
}

impl core::error::Error for EmitError {}

impl Message {
    /// The kind byte this message travels under.
    pub const fn kind(&self) -> Kind {
        match self {
            Self::Sensor(_) => Kind::Sensor,
            Self::Command(_) => Kind::Command,
            Self::Configure(_) => Kind::Configure,
            Self::Configured(_) => Kind::Configured,
            Self::Flush => Kind::Flush,
            Self::Reset(_) => Kind::Reset,
            Self::Restore(_) => Kind::Restore,
            Self::Restored(_) => Kind::Restored,
        }
    }

    /// Decodes a payload of the given kind; the whole payload must be consumed.
    pub fn parse(kind: Kind, payload: &[u8]) -> Result<Self, ParseError> {
        match kind {
            Kind::Sensor => parse_exact(payload).map(Self::Sensor),
            Kind::Command => parse_exact(payload).map(Self::Command),
            Kind::Configure => parse_exact(payload).map(Self::Configure),
            Kind::Configured => parse_exact(payload).map(Self::Configured),
            Kind::Flush => parse_exact::<()>(payload).map(|()| Self::Flush),
            Kind::Reset => parse_exact(payload).map(Self::Reset),
            Kind::Restore => parse_exact(payload).map(Self::Restore),
            Kind::Restored => parse_exact(payload).map(Self::Restored),
            Kind::Unknown(byte) => Err(ParseError::UnknownKind(byte)),
        }
    }

    /// Encodes the body into `buffer`, returning the number of bytes written.
    pub fn emit(&self, buffer: &mut [u8]) -> Result<usize, EmitError> {
        let written = match self {
            Self::Sensor(body) => postcard::to_slice(body, buffer),
            Self::Command(body) => postcard::to_slice(body, buffer),
            Self::Configure(body) => postcard::to_slice(body, buffer),
            Self::Configured(body) => postcard::to_slice(body, buffer),
            Self::Flush => postcard::to_slice(&(), buffer),
            Self::Reset(body) => postcard::to_slice(body, buffer),
            Self::Restore(body) => postcard::to_slice(body, buffer),
            Self::Restored(body) => postcard::to_slice(body, buffer),
        };
        written
            .map(|bytes| bytes.len())
            .map_err(|_| EmitError::BufferFull)
    }
}

/// Decodes a whole `payload` into `slot` (strict, as [`Message::parse`]) and returns the
/// decoded body there; `slot` keeps its value when the payload does not decode. Never
/// inlined: the decoder's temporaries stay in this frame, one body at a time, instead of
/// in the caller's.
#[inline(never)]
pub(crate) fn parse_into<'de, 's, T: Deserialize<'de>>(
    payload: &'de [u8],
    slot: &'s mut Option<T>,
) -> Result<&'s mut T, ParseError> {
    Ok(slot.insert(parse_exact(payload)?))
}

fn parse_exact<'de, T: Deserialize<'de>>(payload: &'de [u8]) -> Result<T, ParseError> {
    match postcard::take_from_bytes(payload) {
        Ok((body, [])) => Ok(body),
        _ => Err(ParseError::Malformed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::link::fixture;
    use crate::link::health::RxCounters;
    use tether_controller::Maneuver;
    use tether_controller::{OrbitUpdate, Reading, StateFix, Telecommand};

    /// Every parse and emit error says what went wrong (a mutation run blanked both
    /// messages with every test green).
    #[test]
    fn errors_say_what_went_wrong() {
        assert_eq!(
            ParseError::UnknownKind(0x7e).to_string(),
            "unknown message kind 0x7e"
        );
        assert_eq!(
            ParseError::Malformed.to_string(),
            "payload does not decode as its message kind"
        );
        assert_eq!(
            EmitError::BufferFull.to_string(),
            "message does not fit the output buffer"
        );
    }

    fn round_trip(message: &Message) -> Message {
        let mut buffer = [0_u8; PAYLOAD_LEN_MAX];
        let len = message.emit(&mut buffer).unwrap();
        Message::parse(message.kind(), &buffer[..len]).unwrap()
    }

    #[test]
    fn typical_messages_round_trip_bit_for_bit() {
        for message in [fixture::sensor(7), fixture::command(7)] {
            assert_eq!(round_trip(&message), message);
        }
    }

    /// NaN payload bits survive the link: the host sees exactly what the target computed.
    #[test]
    fn nan_payload_bits_survive() {
        let mut sensor = fixture::sensor_body(1);
        sensor.inputs.tension_n = Some(Reading {
            value: f32::from_bits(0x7FC0_1234),
            age_ticks: 2,
        });
        let Message::Sensor(back) = round_trip(&Message::Sensor(sensor)) else {
            panic!("kind changed");
        };
        let tension = back.inputs.tension_n.unwrap();
        assert_eq!(tension.value.to_bits(), 0x7FC0_1234);
        assert_eq!(tension.age_ticks, 2);
    }

    /// The largest command body is 349 bytes: tick 10 (a `u64::MAX` varint), winch
    /// command 5, mode 6 (a maneuver with its `f32`), expected efficiency 5 (tag and
    /// `f32`), health 61 (11 counters and the
    /// episode count at 5 varint bytes each, the state 1), log 262 (a 2-byte length and
    /// five 52-byte records of log format 2). It fits [`PAYLOAD_LEN_MAX`], on which every
    /// buffer size of the link rests; the exact figure catches an encoding change.
    #[test]
    fn largest_command_is_349_bytes_and_fits() {
        let mut command = fixture::command_body(u64::MAX);
        command.mode = Mode::Maneuver(Maneuver::Freeze {
            amplitude_m_s2: -1.0,
        });
        command.health.rx = saturated_counters();
        command.health.stale_episodes = u32::MAX;
        command.expected_efficiency = Some(1.0);
        command.log.clear();
        command.log.resize(LOG_BYTES_MAX, 0xFF).unwrap();
        let mut buffer = [0_u8; PAYLOAD_LEN_MAX];
        let len = Message::Command(command).emit(&mut buffer).unwrap();
        assert_eq!(len, 349);
    }

    /// The largest sensor body is 95 bytes: tick 10, α 10 and tension 10 (tag, `f32`, age
    /// at 5 varint bytes), tether 14, orbit 44 (tag, variant, four `f64`, epoch 10),
    /// telecommand 7 (tag, `Engage`, maneuver, `f32`).
    #[test]
    fn largest_sensor_is_95_bytes() {
        let age_ticks = u32::MAX;
        let mut sensor = fixture::sensor_body(u64::MAX);
        let inputs = &mut sensor.inputs;
        inputs.alpha_rad = Some(Reading {
            value: 1.0,
            age_ticks,
        });
        inputs.tension_n = Some(Reading {
            value: 1.0,
            age_ticks,
        });
        inputs.tether = inputs.tether.map(|reading| Reading {
            age_ticks,
            ..reading
        });
        if let Some(OrbitUpdate::Elements(elements)) = &mut inputs.orbit {
            elements.epoch = Tick::new(u64::MAX);
        }
        let mut buffer = [0_u8; PAYLOAD_LEN_MAX];
        let len = Message::Sensor(sensor).emit(&mut buffer).unwrap();
        assert_eq!(len, 95);
    }

    /// Every variant of every mirrored enum survives a round trip (the mirrors are
    /// hand-written: a swapped variant would show here).
    #[test]
    fn every_variant_round_trips() {
        let maneuvers = [
            Maneuver::SpinUp {
                target_rate_rad_s: 0.1,
            },
            Maneuver::SpinDown {
                target_rate_rad_s: 0.2,
            },
            Maneuver::RaiseApsides,
            Maneuver::LowerApsides,
            Maneuver::AdvancePerigee,
            Maneuver::RegressPerigee,
            Maneuver::KeepForce { force_m_s2: -1e-6 },
            Maneuver::Freeze {
                amplitude_m_s2: -2e-6,
            },
            Maneuver::ReelTo { length_m: 4_000.0 },
        ];
        let winch = [
            WinchCommand::Hold,
            WinchCommand::Deploy { rate_m_s: 0.5 },
            WinchCommand::Retrieve { rate_m_s: 0.25 },
        ];
        let modes = [Mode::Idle, Mode::Hold, Mode::Safe]
            .into_iter()
            .chain(maneuvers.map(Mode::Maneuver));
        for (mode, winch) in modes.zip(winch.into_iter().cycle()) {
            let mut command = fixture::command_body(9);
            command.mode = mode;
            command.winch = winch;
            let message = Message::Command(command);
            assert_eq!(round_trip(&message), message);
        }
        let telecommands = [
            Telecommand::Idle,
            Telecommand::Hold,
            Telecommand::Abort,
            Telecommand::ClearSafe,
        ]
        .into_iter()
        .chain(maneuvers.map(Telecommand::Engage));
        let fix = OrbitUpdate::Fix(StateFix {
            position_m: [7.0e6, -1.5],
            velocity_m_s: [0.25, 7.5e3],
            epoch: Tick::new(77),
        });
        for telecommand in telecommands {
            let mut sensor = fixture::sensor_body(9);
            sensor.inputs.telecommand = Some(telecommand);
            sensor.inputs.orbit = Some(fix);
            let message = Message::Sensor(sensor);
            assert_eq!(round_trip(&message), message);
        }
        let empty = Message::Sensor(SensorMessage {
            tick: Tick::new(0),
            inputs: Inputs::default(),
        });
        assert_eq!(round_trip(&empty), empty);
    }

    #[test]
    fn trailing_byte_is_malformed() {
        let mut buffer = [0_u8; PAYLOAD_LEN_MAX];
        let len = fixture::sensor(3).emit(&mut buffer).unwrap();
        assert_eq!(
            Message::parse(Kind::Sensor, &buffer[..=len]),
            Err(ParseError::Malformed)
        );
    }

    #[test]
    fn sensor_body_under_command_kind_is_malformed() {
        let mut buffer = [0_u8; PAYLOAD_LEN_MAX];
        let len = fixture::sensor(3).emit(&mut buffer).unwrap();
        assert_eq!(
            Message::parse(Kind::Command, &buffer[..len]),
            Err(ParseError::Malformed)
        );
    }

    #[test]
    fn unknown_kind_is_refused_and_kept() {
        assert_eq!(Kind::from(0x42), Kind::Unknown(0x42));
        assert_eq!(u8::from(Kind::Unknown(0x42)), 0x42);
        assert_eq!(
            Message::parse(Kind::from(0x42), &[]),
            Err(ParseError::UnknownKind(0x42))
        );
        let kinds = [
            Kind::Sensor,
            Kind::Command,
            Kind::Configure,
            Kind::Configured,
            Kind::Flush,
            Kind::Reset,
            Kind::Restore,
            Kind::Restored,
        ];
        for kind in kinds {
            assert_eq!(Kind::from(u8::from(kind)), kind);
        }
    }

    #[test]
    fn small_buffer_is_full() {
        let mut buffer = [0_u8; 4];
        assert_eq!(
            fixture::command(1).emit(&mut buffer),
            Err(EmitError::BufferFull)
        );
    }

    fn saturated_counters() -> RxCounters {
        let max = u32::MAX;
        RxCounters {
            accepted: max,
            framing: max,
            oversize: max,
            truncated: max,
            crc: max,
            version: max,
            unknown_kind: max,
            wrong_direction: max,
            malformed: max,
            replayed: max,
            lost: max,
        }
    }
}
