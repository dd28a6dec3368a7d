//! The messages of the link and their payload encoding (postcard over serde).
//!
//! Summary: the host sends one [`SensorMessage`](crate::link::SensorMessage) per controller tick (measurements and at
//! most one telecommand); the target answers with one [`CommandMessage`](crate::link::CommandMessage) (winch command,
//! mode, health and the controller's log records of that tick as opaque bytes). A
//! [`Message`](crate::link::Message) is either; its [`Kind`](crate::link::Kind) byte goes in the frame header, its body is the
//! frame payload.
//!
//! Encoding: postcard 1 (stable, documented wire format: varint integers, `f32` as 4
//! little-endian bytes, `Option` as a 0/1 tag, enums as a varint variant index). Parsing is
//! strict: trailing bytes after the body are an error. Field order and variant order are
//! the wire format: changing them changes [`VERSION`](crate::link::frame::VERSION).
//!
//! Assumptions and limitations: the link carries the orbit in the orbit plane (the plant is
//! planar, see DESIGN.md); `f32` positions near 7000 km resolve 0.5 m, velocities 0.5 mm/s.
//! Mode codes are the controller's wire numbering, carried as [`ModeCode`](crate::link::ModeCode).

use serde::{Deserialize, Serialize};
use tether_controller::WinchCommand;

/// Most log-record bytes one command message carries.
pub const LOG_BYTES_MAX: usize = 256;

/// Most payload bytes of any message: the largest [`CommandMessage`] (about 300 bytes with
/// a full log) rounded up.
pub const PAYLOAD_LEN_MAX: usize = 384;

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
    /// [`CommandMessage`], target to host (0x81).
    Command,
    /// Any other byte.
    Unknown(u8),
}

impl Kind {
    /// The direction messages of this kind travel, `None` for an unknown kind.
    pub const fn direction(self) -> Option<Direction> {
        match self {
            Self::Sensor => Some(Direction::ToTarget),
            Self::Command => Some(Direction::ToHost),
            Self::Unknown(_) => None,
        }
    }
}

impl From<u8> for Kind {
    fn from(byte: u8) -> Self {
        match byte {
            0x01 => Self::Sensor,
            0x81 => Self::Command,
            other => Self::Unknown(other),
        }
    }
}

impl From<Kind> for u8 {
    fn from(kind: Kind) -> Self {
        match kind {
            Kind::Sensor => 0x01,
            Kind::Command => 0x81,
            Kind::Unknown(other) => other,
        }
    }
}

/// A controller mode as numbered on the wire (the controller maps it to its `Mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[serde(transparent)]
pub struct ModeCode(pub u8);

/// Winch encoder reading of one tick.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WinchReading {
    /// Raw encoder count (wraps like the hardware counter).
    pub encoder_count: i32,
    /// Deployed tether length from the encoder, m.
    pub length_m: f32,
    /// Length rate dl/dt from the encoder, m/s, positive when deploying.
    pub rate_m_s: f32,
}

/// Position and velocity of the mass center in the orbit plane (inertial, origin at the
/// primary, x towards the reference direction of the elements).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitFix {
    /// Tick at which the fix was valid.
    pub epoch_tick: u64,
    /// Position (x, y), m.
    pub position_m: [f32; 2],
    /// Velocity (x, y), m/s.
    pub velocity_m_s: [f32; 2],
}

/// Uplinked planar Keplerian elements of the mass center.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitElements {
    /// Tick at which the mean anomaly is given.
    pub epoch_tick: u64,
    /// Semi-major axis a, m.
    pub semi_major_axis_m: f32,
    /// Eccentricity e, [0, 1).
    pub eccentricity: f32,
    /// Argument of periapsis ω, rad, [0, 2π).
    pub periapsis_argument_rad: f32,
    /// Mean anomaly at the epoch, rad, [0, 2π).
    pub mean_anomaly_rad: f32,
}

/// Where the orbit knowledge of this tick comes from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum OrbitReport {
    /// A navigation fix.
    Fix(OrbitFix),
    /// Uplinked elements.
    Elements(OrbitElements),
}

/// A ground telecommand, carried at most once per sensor message.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Telecommand {
    /// Switch the controller to a mode.
    SelectMode(ModeCode),
    /// Set the target of the active mode, in that mode's unit (the controller documents it).
    SetTarget(f32),
    /// Stop the maneuver: the controller goes to its safe reaction.
    Abort,
}

/// Host to target: the measurements of one tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorMessage {
    /// Tick of the host clock these measurements belong to.
    pub tick: u64,
    /// Tether azimuth α from the local radial, rad, [0, 2π); `None` when invalid.
    pub alpha_rad: Option<f32>,
    /// Winch encoder reading; `None` when the encoder reports a fault.
    pub winch: Option<WinchReading>,
    /// Tether tension, N; `None` where no tension sensor is fitted or it is invalid.
    pub tension_n: Option<f32>,
    /// Orbit knowledge; `None` when nothing new arrived this tick.
    pub orbit: Option<OrbitReport>,
    /// Telecommand to execute this tick, if any.
    pub telecommand: Option<Telecommand>,
}

/// Receive counters of one link endpoint, saturating at `u32::MAX`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RxCounters {
    /// Frames accepted and handed on.
    pub accepted: u32,
    /// Byte runs that are not valid COBS.
    pub framing: u32,
    /// Byte runs longer than the receive buffer.
    pub oversize: u32,
    /// Frames shorter than header plus CRC.
    pub truncated: u32,
    /// Frames whose CRC does not match.
    pub crc: u32,
    /// Frames of another protocol version (good CRC).
    pub version: u32,
    /// Frames of an unknown kind (good CRC).
    pub unknown_kind: u32,
    /// Frames of a known kind meant for the other endpoint.
    pub wrong_direction: u32,
    /// Frames whose payload does not parse as their kind.
    pub malformed: u32,
    /// Frames whose sequence number is not newer than the last accepted (replays,
    /// duplicates, out of order).
    pub replayed: u32,
    /// Sequence numbers skipped between accepted frames (frames lost upstream).
    pub lost: u32,
}

/// State of the link as judged by the staleness monitor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum LinkState {
    /// No good frame yet since start.
    Waiting,
    /// A good frame arrived within the timeout.
    Fresh,
    /// No good frame within the timeout: the tether is held.
    Stale,
}

/// Link health the target reports every tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Health {
    /// The target's receive counters.
    pub rx: RxCounters,
    /// The link state this tick.
    pub link: LinkState,
    /// How many times the link has gone stale since start.
    pub stale_episodes: u32,
}

/// Target to host: what the controller decided this tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CommandMessage {
    /// Tick of the sensor message this answers.
    pub tick: u64,
    /// The winch command sent to the winch.
    #[serde(with = "WinchCommandWire")]
    pub winch: WinchCommand,
    /// The controller mode after this tick.
    pub mode: ModeCode,
    /// Link health of the target.
    pub health: Health,
    /// The controller's log records of this tick, opaque.
    pub log: LogBytes,
}

/// Wire mirror of the controller's [`WinchCommand`] (serde remote derive): a change of the
/// controller's type breaks this build instead of the wire silently.
#[derive(Serialize, Deserialize)]
#[serde(remote = "WinchCommand")]
enum WinchCommandWire {
    Hold,
    Deploy { rate_m_s: f32 },
    Retrieve { rate_m_s: f32 },
}

/// Any message of the link.
#[derive(Clone, Debug, PartialEq)]
#[expect(
    clippy::large_enum_variant,
    reason = "no heap to box into; one message lives on the stack per tick"
)]
pub enum Message {
    /// Host to target.
    Sensor(SensorMessage),
    /// Target to host.
    Command(CommandMessage),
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
        }
    }

    /// Decodes a payload of the given kind; the whole payload must be consumed.
    pub fn parse(kind: Kind, payload: &[u8]) -> Result<Self, ParseError> {
        match kind {
            Kind::Sensor => parse_exact(payload).map(Self::Sensor),
            Kind::Command => parse_exact(payload).map(Self::Command),
            Kind::Unknown(byte) => Err(ParseError::UnknownKind(byte)),
        }
    }

    /// Encodes the body into `buffer`, returning the number of bytes written.
    pub fn emit(&self, buffer: &mut [u8]) -> Result<usize, EmitError> {
        let written = match self {
            Self::Sensor(body) => postcard::to_slice(body, buffer),
            Self::Command(body) => postcard::to_slice(body, buffer),
        };
        written
            .map(|bytes| bytes.len())
            .map_err(|_| EmitError::BufferFull)
    }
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
        sensor.alpha_rad = Some(f32::from_bits(0x7FC0_1234));
        let Message::Sensor(back) = round_trip(&Message::Sensor(sensor)) else {
            panic!("kind changed");
        };
        assert_eq!(back.alpha_rad.map(f32::to_bits), Some(0x7FC0_1234));
    }

    /// The largest body (every counter at `u32::MAX`, a full log, the largest tick) fits
    /// [`PAYLOAD_LEN_MAX`]: the bound on which every buffer size of the link rests.
    #[test]
    fn largest_command_fits_payload_bound() {
        let mut command = fixture::command_body(u64::MAX);
        command.health.rx = saturated_counters();
        command.health.stale_episodes = u32::MAX;
        command.log.clear();
        command.log.resize(LOG_BYTES_MAX, 0xFF).unwrap();
        let mut buffer = [0_u8; PAYLOAD_LEN_MAX];
        let len = Message::Command(command).emit(&mut buffer).unwrap();
        assert!(len <= PAYLOAD_LEN_MAX, "{len} bytes");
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
        for kind in [Kind::Sensor, Kind::Command] {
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
