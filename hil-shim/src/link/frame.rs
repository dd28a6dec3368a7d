//! Wire layout of one link frame, before COBS byte stuffing (smoltcp `wire` style).
//!
//! Summary: a [`Frame`] is a view over a byte buffer with checked length and typed field
//! accessors; the message body is an opaque payload here (its encoding lives in
//! [`message`]).
//!
//! ```text
//!  0         1        2               6                       n-4          n
//!  +---------+--------+---------------+-----------------------+------------+
//!  | version | kind   | sequence (LE) | payload (postcard)    | CRC-32 (LE)|
//!  +---------+--------+---------------+-----------------------+------------+
//! ```
//!
//! The CRC is CRC-32/ISCSI (Castagnoli, from the `crc` crate) over bytes `0..n-4`: it
//! detects every error of up to 3 bits in frames of this size and any single burst of up to
//! 32 bits. It is checked before the version, so a corrupted version byte counts as a CRC
//! error, and a frame with a good CRC but another version really comes from another
//! protocol revision.
//!
//! Assumptions and limitations: `new_checked` checks only the length (as in smoltcp); the
//! receiver checks CRC, version, kind and sequence in that order.
//!
//! [`Frame`]: crate::link::frame::Frame
//! [`message`]: crate::link::message

use crc::{CRC_32_ISCSI, Crc};

/// Protocol version carried in every frame; bumped on any change of the wire layout or of a
/// message encoding (2: the command message carries the expected efficiency; 3: the reset
/// and restore messages of a rig that cuts the target's power).
pub const VERSION: u8 = 3;

/// Length of the header (version, kind, sequence), bytes.
pub const HEADER_LEN: usize = 6;

/// Length of the CRC trailer, bytes.
pub const CRC_LEN: usize = 4;

/// The CRC algorithm of the link (CRC-32/ISCSI, table driven: 1 KiB of flash).
const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISCSI);

/// Byte ranges of the frame fields.
mod field {
    use core::ops::Range;

    /// Protocol version.
    pub const VERSION: usize = 0;
    /// Message kind.
    pub const KIND: usize = 1;
    /// Sequence number, little endian.
    pub const SEQUENCE: Range<usize> = 2..6;
    /// First byte of the payload.
    pub const PAYLOAD_START: usize = 6;
}

/// Why a byte buffer is not a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FrameError {
    /// Shorter than header plus CRC.
    Truncated,
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Truncated => write!(f, "frame shorter than {} bytes", HEADER_LEN + CRC_LEN),
        }
    }
}

impl core::error::Error for FrameError {}

/// Length of a frame that carries `payload_len` payload bytes.
pub const fn buffer_len(payload_len: usize) -> usize {
    HEADER_LEN + payload_len + CRC_LEN
}

/// A read/write view of one unstuffed frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame<T: AsRef<[u8]>> {
    buffer: T,
}

impl<T: AsRef<[u8]>> Frame<T> {
    /// Wraps a buffer without checking it; accessors of a too-short buffer return zeros and
    /// empty slices, never panic.
    pub const fn new_unchecked(buffer: T) -> Self {
        Self { buffer }
    }

    /// Wraps a buffer after checking that it holds at least a header and a CRC.
    pub fn new_checked(buffer: T) -> Result<Self, FrameError> {
        let frame = Self::new_unchecked(buffer);
        frame.check_len()?;
        Ok(frame)
    }

    /// Checks that the buffer holds at least a header and a CRC.
    pub fn check_len(&self) -> Result<(), FrameError> {
        if self.buffer.as_ref().len() < buffer_len(0) {
            Err(FrameError::Truncated)
        } else {
            Ok(())
        }
    }

    /// Returns the wrapped buffer.
    pub fn into_inner(self) -> T {
        self.buffer
    }

    /// Protocol version byte.
    pub fn version(&self) -> u8 {
        self.byte(field::VERSION)
    }

    /// Message kind byte (see [`Kind`](super::message::Kind)).
    pub fn kind(&self) -> u8 {
        self.byte(field::KIND)
    }

    /// Sequence number of the frame in its direction.
    pub fn sequence(&self) -> u32 {
        match self.buffer.as_ref().get(field::SEQUENCE) {
            Some(&[a, b, c, d]) => u32::from_le_bytes([a, b, c, d]),
            _ => 0,
        }
    }

    /// The payload bytes between header and CRC.
    pub fn payload(&self) -> &[u8] {
        let data = self.buffer.as_ref();
        data.get(field::PAYLOAD_START..self.crc_start())
            .unwrap_or(&[])
    }

    /// The CRC stored in the frame.
    pub fn crc(&self) -> u32 {
        match self.buffer.as_ref().get(self.crc_start()..) {
            Some(&[a, b, c, d]) => u32::from_le_bytes([a, b, c, d]),
            _ => 0,
        }
    }

    /// The CRC computed over header and payload.
    pub fn compute_crc(&self) -> u32 {
        let data = self.buffer.as_ref();
        CRC32.checksum(data.get(..self.crc_start()).unwrap_or(&[]))
    }

    /// Whether the stored CRC matches the computed one (false for a truncated buffer).
    pub fn verify_crc(&self) -> bool {
        self.check_len().is_ok() && self.crc() == self.compute_crc()
    }

    fn byte(&self, index: usize) -> u8 {
        self.buffer.as_ref().get(index).copied().unwrap_or(0)
    }

    fn crc_start(&self) -> usize {
        self.buffer.as_ref().len().saturating_sub(CRC_LEN)
    }
}

impl<T: AsRef<[u8]> + AsMut<[u8]>> Frame<T> {
    /// Sets the protocol version byte.
    pub fn set_version(&mut self, version: u8) {
        self.set_byte(field::VERSION, version);
    }

    /// Sets the message kind byte.
    pub fn set_kind(&mut self, kind: u8) {
        self.set_byte(field::KIND, kind);
    }

    /// Sets the sequence number.
    pub fn set_sequence(&mut self, sequence: u32) {
        if let Some(bytes) = self.buffer.as_mut().get_mut(field::SEQUENCE) {
            bytes.copy_from_slice(&sequence.to_le_bytes());
        }
    }

    /// The payload bytes, writable.
    pub fn payload_mut(&mut self) -> &mut [u8] {
        let end = self.crc_start();
        self.buffer
            .as_mut()
            .get_mut(field::PAYLOAD_START..end)
            .unwrap_or(&mut [])
    }

    /// Computes the CRC over header and payload and stores it in the trailer.
    pub fn fill_crc(&mut self) {
        let crc = self.compute_crc();
        let start = self.crc_start();
        if let Some(bytes) = self.buffer.as_mut().get_mut(start..)
            && bytes.len() == CRC_LEN
        {
            bytes.copy_from_slice(&crc.to_le_bytes());
        }
    }

    fn set_byte(&mut self, index: usize, value: u8) {
        if let Some(byte) = self.buffer.as_mut().get_mut(index) {
            *byte = value;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2-byte-payload frame with header and CRC still zero, to be filled by the tests.
    static FRAME_BYTES: [u8; 12] = [
        0x01, 0x01, 0x01, 0x02, 0x03, 0x04, 0xAA, 0xBB, 0x00, 0x00, 0x00, 0x00,
    ];

    #[test]
    fn emit_then_parse_round_trips_every_field() {
        let mut bytes = FRAME_BYTES;
        let mut frame = Frame::new_checked(&mut bytes[..]).unwrap();
        frame.set_version(VERSION);
        frame.set_kind(0x01);
        frame.set_sequence(0x0403_0201);
        frame.payload_mut().copy_from_slice(&[0xAA, 0xBB]);
        frame.fill_crc();
        let frame = Frame::new_checked(&bytes[..]).unwrap();
        assert_eq!(frame.version(), VERSION);
        assert_eq!(frame.kind(), 0x01);
        assert_eq!(frame.sequence(), 0x0403_0201);
        assert_eq!(frame.payload(), &[0xAA, 0xBB]);
        assert!(frame.verify_crc());
        assert_eq!(frame.crc(), CRC32.checksum(&bytes[..8]));
    }

    /// The standard check value of CRC-32/ISCSI (the CRC of ASCII "123456789") pins the
    /// algorithm: the firmware and any other host tool must compute the same.
    #[test]
    fn crc_is_castagnoli() {
        assert_eq!(CRC32.checksum(b"123456789"), 0xE306_9283);
    }

    #[test]
    fn short_buffer_is_truncated_and_accessors_do_not_panic() {
        let short = [0x01_u8; HEADER_LEN + CRC_LEN - 1];
        assert_eq!(Frame::new_checked(&short[..]), Err(FrameError::Truncated));
        let frame = Frame::new_unchecked(&short[..2]);
        assert_eq!(frame.sequence(), 0);
        assert_eq!(frame.payload(), &[] as &[u8]);
        assert!(!frame.verify_crc());
    }

    #[test]
    fn flipped_payload_bit_fails_crc() {
        let mut bytes = FRAME_BYTES;
        Frame::new_unchecked(&mut bytes[..]).fill_crc();
        bytes[7] ^= 0x10;
        assert!(!Frame::new_checked(&bytes[..]).unwrap().verify_crc());
    }
}
