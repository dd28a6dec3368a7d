//! The byte-at-a-time receiver: from a serial byte stream to validated messages.
//!
//! Summary: [`Receiver::push`] takes one byte (as a UART delivers it) and, at each frame
//! delimiter, yields either a validated [`Received`] message or the [`ReceiveError`] that
//! rejected the frame. Every rejection is counted by kind in [`RxCounters`]; a rejected
//! frame is never acted on. The receiver needs no reset: whatever garbage came before,
//! the next delimited good frame is accepted.
//!
//! Algorithm, per delimited run of bytes (see [`frame`] for the layout):
//! 1. COBS is undone byte by byte as the bytes arrive, by the `cobs` crate's state machine
//!    (`DecoderState`; its slice decoders index in ways the compiler cannot prove in
//!    bounds, which the firmware's no-panic proof rejects). Broken stuffing: `framing`;
//! 2. more than [`FRAME_LEN_MAX`] decoded bytes:
//!    `oversize` (the rest of the run is skipped);
//! 3. shorter than header plus CRC: `truncated`;
//! 4. CRC: `crc`; then version: `version`; kind: `unknown_kind`; direction:
//!    `wrong_direction`; payload: `malformed`;
//! 5. sequence number not newer than the last accepted one in serial-number arithmetic
//!    (RFC 1982 on `u32`: newer means `seq − last` in 1..2³¹): `replayed`; a gap adds the
//!    skipped count to `lost`.
//!
//! Empty runs (back-to-back delimiters, idle line) are ignored, not counted.
//!
//! Assumptions and limitations: the first accepted frame sets the sequence origin, so the
//! sender must not restart its numbering while the receiver runs (a restarted host is
//! rejected as a replay until its numbers pass the old ones).
//!
//! [`Receiver::push`]: crate::link::Receiver::push
//! [`Received`]: crate::link::Received
//! [`ReceiveError`]: crate::link::ReceiveError
//! [`RxCounters`]: crate::link::RxCounters
//! [`frame`]: crate::link::frame
//! [`FRAME_LEN_MAX`]: crate::link::transmitter::FRAME_LEN_MAX

use super::frame::{CRC_LEN, Frame, HEADER_LEN, VERSION};
use super::health::RxCounters;
use super::message::{Direction, Kind, Message, ParseError};
use super::transmitter::FRAME_LEN_MAX;
use cobs::{DecodeResult, DecoderState};

/// A validated message and its sequence number.
#[derive(Clone, Debug, PartialEq)]
pub struct Received {
    /// Sequence number of the frame.
    pub sequence: u32,
    /// The message.
    pub message: Message,
}

/// A frame that passed every check but those of its body and sequence number: its
/// payload waits in the receiver ([`Receiver::payload`]) until [`Receiver::accept`] or
/// [`Receiver::reject`] settles it, so that a caller can decode the body into storage of
/// its own instead of receiving a [`Message`] by value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Pending {
    /// The frame's kind (of the receiver's direction).
    pub(crate) kind: Kind,
    sequence: u32,
}

/// Why a delimited run of bytes was rejected (one counter of [`RxCounters`] each).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ReceiveError {
    /// Longer than the receive buffer.
    Oversize,
    /// Not valid COBS.
    Framing,
    /// Shorter than header plus CRC.
    Truncated,
    /// CRC mismatch.
    Crc,
    /// Another protocol version.
    Version(u8),
    /// Unknown message kind.
    UnknownKind(u8),
    /// A message for the other endpoint.
    WrongDirection,
    /// Payload does not decode.
    Malformed,
    /// Sequence number not newer than the last accepted one.
    Replayed {
        /// The rejected sequence number.
        sequence: u32,
        /// The last accepted sequence number.
        last: u32,
    },
}

impl core::fmt::Display for ReceiveError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Oversize => write!(f, "frame longer than {FRAME_LEN_MAX} bytes"),
            Self::Framing => write!(f, "invalid COBS stuffing"),
            Self::Truncated => write!(f, "frame shorter than header and CRC"),
            Self::Crc => write!(f, "CRC mismatch"),
            Self::Version(version) => write!(f, "protocol version {version}, expected {VERSION}"),
            Self::UnknownKind(kind) => write!(f, "unknown message kind 0x{kind:02x}"),
            Self::WrongDirection => write!(f, "message meant for the other endpoint"),
            Self::Malformed => write!(f, "payload does not decode as its kind"),
            Self::Replayed { sequence, last } => {
                write!(f, "sequence {sequence} not newer than {last}")
            }
        }
    }
}

impl core::error::Error for ReceiveError {}

/// Where the receiver is in the current run of bytes between delimiters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Run {
    /// No byte since the last delimiter.
    Idle,
    /// Decoding.
    Receiving,
    /// The COBS structure broke; skipping to the next delimiter.
    Invalid,
    /// Longer than the buffer; skipping to the next delimiter.
    Overflowed,
}

/// Fixed-buffer receiver of one endpoint.
#[derive(Debug)]
pub struct Receiver {
    decoder: DecoderState,
    buffer: [u8; FRAME_LEN_MAX],
    len: usize,
    /// Length of the last frame that passed the frame checks (its payload is read back).
    frame_len: usize,
    run: Run,
    accepts: Direction,
    last_sequence: Option<u32>,
    counters: RxCounters,
}

impl Receiver {
    /// A receiver for the endpoint that messages of direction `accepts` are sent to.
    pub const fn new(accepts: Direction) -> Self {
        Self {
            decoder: DecoderState::Idle,
            buffer: [0; FRAME_LEN_MAX],
            len: 0,
            frame_len: 0,
            run: Run::Idle,
            accepts,
            last_sequence: None,
            counters: RxCounters::ZERO,
        }
    }

    /// The counters so far.
    pub const fn counters(&self) -> &RxCounters {
        &self.counters
    }

    /// Takes one byte; at the end of a non-empty frame returns its verdict.
    pub fn push(&mut self, byte: u8) -> Option<Result<Received, ReceiveError>> {
        let pending = match self.push_frame(byte)? {
            Ok(pending) => pending,
            Err(error) => return Some(Err(error)),
        };
        Some(match Message::parse(pending.kind, self.payload()) {
            Ok(message) => self
                .accept(pending)
                .map(|sequence| Received { sequence, message }),
            Err(error) => Err(self.reject(error)),
        })
    }

    /// Takes one byte; at the end of a non-empty frame returns the frame's verdict short
    /// of its body: a rejection (counted) or a [`Pending`] frame, which the caller must
    /// settle with [`Receiver::accept`] or [`Receiver::reject`] once it has decoded
    /// [`Receiver::payload`].
    pub(crate) fn push_frame(&mut self, byte: u8) -> Option<Result<Pending, ReceiveError>> {
        if byte != 0 {
            self.unstuff(byte);
            return None;
        }
        let verdict = match self.run {
            Run::Idle => None,
            Run::Overflowed => Some(Err(ReceiveError::Oversize)),
            Run::Invalid => Some(Err(ReceiveError::Framing)),
            Run::Receiving => Some(match self.decoder.feed(0) {
                Ok(DecodeResult::DataComplete) => self.check_frame(),
                _ => Err(ReceiveError::Framing),
            }),
        };
        self.decoder = DecoderState::Idle;
        self.len = 0;
        self.run = Run::Idle;
        if let Some(Err(error)) = &verdict {
            self.count(Some(error));
        }
        verdict
    }

    /// The payload of the last [`Pending`] frame (empty before any).
    pub(crate) fn payload(&self) -> &[u8] {
        let end = self.frame_len.saturating_sub(CRC_LEN);
        self.buffer.get(HEADER_LEN..end).unwrap_or(&[])
    }

    /// Settles a pending frame whose body decoded: its sequence number is checked
    /// (`replayed`, `lost`) and the frame counted; returns the sequence number.
    pub(crate) fn accept(&mut self, pending: Pending) -> Result<u32, ReceiveError> {
        let outcome = self.accept_sequence(pending.sequence);
        self.count(outcome.as_ref().err());
        outcome.map(|()| pending.sequence)
    }

    /// Settles a pending frame whose body did not decode: counted, never acted on.
    pub(crate) fn reject(&mut self, error: ParseError) -> ReceiveError {
        let error = match error {
            ParseError::UnknownKind(byte) => ReceiveError::UnknownKind(byte),
            ParseError::Malformed => ReceiveError::Malformed,
        };
        self.count(Some(&error));
        error
    }

    /// Feeds one non-delimiter byte to the COBS state machine (`cobs` crate) and stores
    /// the decoded byte it yields, if any.
    fn unstuff(&mut self, byte: u8) {
        match self.run {
            Run::Invalid | Run::Overflowed => return,
            Run::Idle | Run::Receiving => self.run = Run::Receiving,
        }
        match self.decoder.feed(byte) {
            Ok(DecodeResult::DataContinue(decoded)) => match self.buffer.get_mut(self.len) {
                Some(slot) => {
                    *slot = decoded;
                    self.len += 1;
                }
                None => self.run = Run::Overflowed,
            },
            Ok(DecodeResult::DataStart) => self.len = 0,
            Ok(DecodeResult::NoData | DecodeResult::DataComplete) => {}
            Err(_) => self.run = Run::Invalid,
        }
    }

    /// The frame checks up to the direction (steps 3 and 4 of the module doc, without
    /// the payload).
    fn check_frame(&mut self) -> Result<Pending, ReceiveError> {
        let raw = self.buffer.get(..self.len).unwrap_or(&[]);
        let frame = Frame::new_checked(raw).map_err(|_| ReceiveError::Truncated)?;
        if !frame.verify_crc() {
            return Err(ReceiveError::Crc);
        }
        if frame.version() != VERSION {
            return Err(ReceiveError::Version(frame.version()));
        }
        let kind = Kind::from(frame.kind());
        match kind.direction() {
            None => return Err(ReceiveError::UnknownKind(frame.kind())),
            Some(direction) if direction != self.accepts => {
                return Err(ReceiveError::WrongDirection);
            }
            Some(_) => {}
        }
        let sequence = frame.sequence();
        self.frame_len = self.len;
        Ok(Pending { kind, sequence })
    }

    fn accept_sequence(&mut self, sequence: u32) -> Result<(), ReceiveError> {
        if let Some(last) = self.last_sequence {
            let ahead = sequence.wrapping_sub(last);
            if ahead == 0 || ahead > i32::MAX as u32 {
                return Err(ReceiveError::Replayed { sequence, last });
            }
            self.counters.lost = self.counters.lost.saturating_add(ahead - 1);
        }
        self.last_sequence = Some(sequence);
        Ok(())
    }

    /// Counts one verdict: `None` is an accepted frame.
    fn count(&mut self, error: Option<&ReceiveError>) {
        let counters = &mut self.counters;
        let counter = match error {
            None => &mut counters.accepted,
            Some(ReceiveError::Oversize) => &mut counters.oversize,
            Some(ReceiveError::Framing) => &mut counters.framing,
            Some(ReceiveError::Truncated) => &mut counters.truncated,
            Some(ReceiveError::Crc) => &mut counters.crc,
            Some(ReceiveError::Version(_)) => &mut counters.version,
            Some(ReceiveError::UnknownKind(_)) => &mut counters.unknown_kind,
            Some(ReceiveError::WrongDirection) => &mut counters.wrong_direction,
            Some(ReceiveError::Malformed) => &mut counters.malformed,
            Some(ReceiveError::Replayed { .. }) => &mut counters.replayed,
        };
        *counter = counter.saturating_add(1);
    }
}

#[cfg(test)]
mod tests;
