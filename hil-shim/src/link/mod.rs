//! The serial link protocol a hardware-in-the-loop rig speaks.
//!
//! Summary: the host configures the target's controller once ([`ConfigureMessage`]), then
//! sends one [`SensorMessage`] per tick, the target answers with one
//! [`CommandMessage`]. Each message travels as one frame: a version byte, a kind byte, a
//! sequence number, the postcard-encoded body and a CRC-32, COBS-stuffed between two 0x00
//! delimiters. The same code runs in the firmware and in the host's HIL runner.
//!
//! I/O: [`Transmitter::encode`] writes the bytes of a frame into a buffer;
//! [`Receiver::push`] takes received bytes one at a time and yields validated messages,
//! counting each kind of bad input; [`LinkMonitor`] holds the tether when the link falls
//! silent.
//!
//! Dependencies: `postcard` + `serde` for the bodies (documented, stable encoding),
//! `cobs` for the byte stuffing, `crc` for the checksum; the frame header follows the
//! smoltcp `wire` pattern by hand because it is six bytes.
//!
//! [`SensorMessage`]: crate::link::SensorMessage
//! [`ConfigureMessage`]: crate::link::ConfigureMessage
//! [`CommandMessage`]: crate::link::CommandMessage
//! [`Transmitter::encode`]: crate::link::Transmitter::encode
//! [`Receiver::push`]: crate::link::Receiver::push
//! [`LinkMonitor`]: crate::link::LinkMonitor

/// Wire layout of one frame: header fields, payload, CRC.
pub mod frame;
/// Receive counters, link state and the health report.
pub mod health;
/// What the target keeps across a reset.
pub mod keeper;
/// The messages and their payload encoding.
pub mod message;
/// Serde mirrors of the controller's types that cross the link (the byte layer is `frame`).
pub mod mirror;
/// Link staleness and the hold it forces.
pub mod monitor;
/// Byte-at-a-time receiver with error counters.
pub mod receiver;
/// The controller's log records in command messages.
pub mod records;
/// The target's end of the link around the controller.
pub mod target_link;
/// Frame encoding and the sending sequence counter.
pub mod transmitter;
/// The target's bodies in postcard's encoding, without a panicking path.
mod writer;

#[cfg(test)]
mod fixture;

pub use health::{Health, LinkState, RxCounters};
pub use message::{
    CommandMessage, ConfigureMessage, ConfiguredMessage, Direction, Kind, Message, ResetMessage,
    RestoreMessage, RestoredMessage, SensorMessage, Verdict,
};
pub use monitor::LinkMonitor;
pub use receiver::{ReceiveError, Received, Receiver};
pub use target_link::TargetLink;
pub use transmitter::{ENCODED_LEN_MAX, EncodeError, Transmitter, encode_frame};
