//! Encoding messages into delimited, stuffed frames, and the sending sequence counter.
//!
//! Summary: [`encode_frame`] writes `0x00, COBS(header, payload, CRC), 0x00` into a caller
//! buffer of [`ENCODED_LEN_MAX`] bytes; [`Transmitter`] numbers the frames of one
//! direction.
//!
//! Algorithm: postcard body into the payload field, header, CRC-32 over header and payload
//! ([`frame`]), then COBS (`cobs` crate) so that 0x00 only ever delimits.
//! The leading delimiter makes a frame cut short upstream end at the start of the next one,
//! so the receiver loses only the cut frame, not the good one after it.
//!
//! [`encode_frame`]: crate::link::encode_frame
//! [`ENCODED_LEN_MAX`]: crate::link::ENCODED_LEN_MAX
//! [`Transmitter`]: crate::link::Transmitter
//! [`frame`]: crate::link::frame

use super::frame::{self, Frame, HEADER_LEN, VERSION};
use super::message::{
    CommandMessage, ConfiguredMessage, EmitError, Kind, Message, PAYLOAD_LEN_MAX, RestoredMessage,
};
use super::writer::{write_command, write_configured, write_restored};

/// Longest unstuffed frame, bytes.
pub const FRAME_LEN_MAX: usize = frame::buffer_len(PAYLOAD_LEN_MAX);

/// Longest stuffed frame between two delimiters, bytes.
pub const STUFFED_LEN_MAX: usize = cobs::max_encoding_length(FRAME_LEN_MAX);

/// Longest encoded frame including both delimiters, bytes: the output buffer size.
pub const ENCODED_LEN_MAX: usize = STUFFED_LEN_MAX + 2;

/// Why a message could not be encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EncodeError {
    /// The body is longer than [`PAYLOAD_LEN_MAX`].
    PayloadTooLarge,
    /// The output buffer is shorter than the encoded frame.
    OutputTooSmall,
}

impl core::fmt::Display for EncodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::PayloadTooLarge => write!(f, "body longer than {PAYLOAD_LEN_MAX} bytes"),
            Self::OutputTooSmall => write!(f, "output buffer shorter than the encoded frame"),
        }
    }
}

impl core::error::Error for EncodeError {}

impl From<EmitError> for EncodeError {
    fn from(error: EmitError) -> Self {
        match error {
            EmitError::BufferFull => Self::PayloadTooLarge,
        }
    }
}

/// Encodes `message` with sequence number `sequence` into `out`, delimiters included;
/// returns the number of bytes written.
pub fn encode_frame(
    message: &Message,
    sequence: u32,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let mut raw = [0_u8; FRAME_LEN_MAX];
    let payload_len = message.emit(raw.get_mut(HEADER_LEN..).unwrap_or(&mut []))?;
    finish_frame(&mut raw, payload_len, message.kind(), sequence, out)
}

/// Header and CRC around the `payload_len` body bytes already in `raw`, then COBS into
/// `out` between two delimiters; returns the number of bytes written.
fn finish_frame(
    raw: &mut [u8; FRAME_LEN_MAX],
    payload_len: usize,
    kind: Kind,
    sequence: u32,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let raw = raw
        .get_mut(..frame::buffer_len(payload_len))
        .ok_or(EncodeError::PayloadTooLarge)?;
    let mut frame = Frame::new_unchecked(&mut *raw);
    frame.set_version(VERSION);
    frame.set_kind(kind.into());
    frame.set_sequence(sequence);
    frame.fill_crc();
    // The delimiters are placed here: `cobs::try_encode_including_sentinels` indexes past
    // its buffer (a panic) when the stuffed bytes fit but the closing delimiter does not.
    let (opening, rest) = out.split_first_mut().ok_or(EncodeError::OutputTooSmall)?;
    *opening = 0;
    let stuffed_capacity = rest.len().saturating_sub(1);
    let stuffed = rest.get_mut(..stuffed_capacity).unwrap_or(&mut []);
    let len = cobs::try_encode(raw, stuffed).map_err(|_| EncodeError::OutputTooSmall)?;
    let closing = rest.get_mut(len).ok_or(EncodeError::OutputTooSmall)?;
    *closing = 0;
    Ok(len + 2)
}

/// The sending end of one direction: numbers frames 0, 1, 2, … (wrapping), and owns the
/// unstuffed frame it builds (not on the caller's stack).
#[derive(Clone, Debug)]
pub struct Transmitter {
    next_sequence: u32,
    raw: [u8; FRAME_LEN_MAX],
}

impl Default for Transmitter {
    fn default() -> Self {
        Self::new()
    }
}

impl Transmitter {
    /// A transmitter whose first frame has sequence number 0.
    pub const fn new() -> Self {
        Self {
            next_sequence: 0,
            raw: [0; FRAME_LEN_MAX],
        }
    }

    /// The sequence number the next frame will carry.
    pub const fn next_sequence(&self) -> u32 {
        self.next_sequence
    }

    /// Encodes `message` as the next frame into `out` (at least [`ENCODED_LEN_MAX`] bytes
    /// always suffice); the sequence number advances only on success.
    pub fn encode(&mut self, message: &Message, out: &mut [u8]) -> Result<usize, EncodeError> {
        let payload_len = message.emit(self.raw.get_mut(HEADER_LEN..).unwrap_or(&mut []))?;
        self.finish(payload_len, message.kind(), out)
    }

    /// Encodes `command` as the next frame into `out`, the bytes [`Transmitter::encode`]
    /// gives `Message::Command`, from a body the caller keeps (no message built around
    /// it) and without a panicking path (the body by the link's own postcard writer).
    pub fn encode_command(
        &mut self,
        command: &CommandMessage,
        out: &mut [u8],
    ) -> Result<usize, EncodeError> {
        let payload = self.raw.get_mut(HEADER_LEN..).unwrap_or(&mut []);
        let payload_len =
            write_command(command, payload).map_err(|_| EncodeError::PayloadTooLarge)?;
        self.finish(payload_len, Kind::Command, out)
    }

    /// Encodes `configured` as the next frame into `out`, as [`Transmitter::encode_command`]
    /// does a command.
    pub fn encode_configured(
        &mut self,
        configured: &ConfiguredMessage,
        out: &mut [u8],
    ) -> Result<usize, EncodeError> {
        let payload = self.raw.get_mut(HEADER_LEN..).unwrap_or(&mut []);
        let payload_len =
            write_configured(configured, payload).map_err(|_| EncodeError::PayloadTooLarge)?;
        self.finish(payload_len, Kind::Configured, out)
    }

    /// Encodes `restored` as the next frame into `out`, as [`Transmitter::encode_command`]
    /// does a command.
    pub fn encode_restored(
        &mut self,
        restored: &RestoredMessage,
        out: &mut [u8],
    ) -> Result<usize, EncodeError> {
        let payload = self.raw.get_mut(HEADER_LEN..).unwrap_or(&mut []);
        let payload_len =
            write_restored(restored, payload).map_err(|_| EncodeError::PayloadTooLarge)?;
        self.finish(payload_len, Kind::Restored, out)
    }

    fn finish(
        &mut self,
        payload_len: usize,
        kind: Kind,
        out: &mut [u8],
    ) -> Result<usize, EncodeError> {
        let len = finish_frame(&mut self.raw, payload_len, kind, self.next_sequence, out)?;
        self.next_sequence = self.next_sequence.wrapping_add(1);
        Ok(len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::link::fixture;

    #[test]
    fn encoded_frame_is_delimited_and_has_no_inner_zero() {
        let mut out = [0_u8; ENCODED_LEN_MAX];
        let len = Transmitter::new()
            .encode(&fixture::command(5), &mut out)
            .unwrap();
        let encoded = &out[..len];
        assert_eq!(encoded.first(), Some(&0));
        assert_eq!(encoded.last(), Some(&0));
        assert!(encoded[1..len - 1].iter().all(|&byte| byte != 0));
    }

    /// Every output length from 0 to one byte short of the frame is refused, none panics,
    /// and the exact length succeeds (`cobs::try_encode_including_sentinels` panicked at
    /// one byte short).
    #[test]
    fn every_short_output_is_refused_and_exact_fits() {
        let mut full = [0_u8; ENCODED_LEN_MAX];
        let needed = encode_frame(&fixture::sensor(3), 0, &mut full).unwrap();
        for len in 0..needed {
            let mut out = vec![0_u8; len];
            let result = encode_frame(&fixture::sensor(3), 0, &mut out);
            assert_eq!(result, Err(EncodeError::OutputTooSmall), "length {len}");
        }
        let mut exact = vec![0_u8; needed];
        assert_eq!(encode_frame(&fixture::sensor(3), 0, &mut exact), Ok(needed));
        assert_eq!(exact, full[..needed]);
    }

    /// The output buffer size is the worst case and no more: the longest frame of bytes
    /// that are all non-zero (COBS's worst case) stuffs to `STUFFED_LEN_MAX`, and with its
    /// two delimiters fills `ENCODED_LEN_MAX` exactly. The error messages say which limit
    /// was hit. (A mutation run turned the `+ 2` into `− 2` and `· 2`, and blanked the
    /// messages, with every test green.)
    #[test]
    fn encoded_buffer_is_the_worst_case_frame() {
        let worst = [0x01_u8; FRAME_LEN_MAX];
        let mut stuffed = vec![0_u8; 2 * FRAME_LEN_MAX];
        let len = cobs::encode(&worst, &mut stuffed);
        assert_eq!(len, STUFFED_LEN_MAX);
        assert_eq!(len + 2, ENCODED_LEN_MAX);
        assert_eq!(
            EncodeError::PayloadTooLarge.to_string(),
            format!("body longer than {PAYLOAD_LEN_MAX} bytes")
        );
        assert_eq!(
            EncodeError::OutputTooSmall.to_string(),
            "output buffer shorter than the encoded frame"
        );
    }

    #[test]
    fn sequence_advances_only_on_success() {
        let mut transmitter = Transmitter::new();
        let mut small = [0_u8; 8];
        assert_eq!(
            transmitter.encode(&fixture::sensor(1), &mut small),
            Err(EncodeError::OutputTooSmall)
        );
        assert_eq!(transmitter.next_sequence(), 0);
        let mut out = [0_u8; ENCODED_LEN_MAX];
        transmitter.encode(&fixture::sensor(1), &mut out).unwrap();
        assert_eq!(transmitter.next_sequence(), 1);
    }
}
