//! The record reader: yields every valid record, and each damaged span once, by byte
//! range, resynchronising on the next sync word that starts a valid record.

use super::{DecodeError, HEADER_LEN, Header, RECORD_LEN, Reason, Record, SYNC, step_is_written};

/// Bytes `start..end` of a log that hold no valid record: from a record that failed a
/// check to the next sync word starting a valid record, or to the end of the bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Damage {
    /// First byte of the damaged span.
    pub start: usize,
    /// One past its last byte.
    pub end: usize,
    /// Why the record at `start` was refused ([`DecodeError::Truncated`] when the bytes
    /// end inside it).
    pub error: DecodeError,
}

/// Reads the records after a header. Each item is a valid record or a [`Damage`]; a
/// record is valid when it starts with [`SYNC`], its CRC matches, and every field holds
/// what a writer of this header produces ([`Record::decode`], and a profile step of 0 or
/// ±a·Δt of the header's winch, 0 in a law record at rest or at ±v_max).
#[derive(Clone, Debug)]
pub struct RecordReader<'a> {
    bytes: &'a [u8],
    offset: usize,
    accel_step_m_s: f32,
    rate_max_m_s: f32,
}

impl<'a> RecordReader<'a> {
    /// Decodes the header of a log and returns it with a reader of its records.
    ///
    /// # Errors
    /// The header's [`DecodeError`].
    pub fn new(bytes: &'a [u8]) -> Result<(Header, Self), DecodeError> {
        let header = Header::decode(bytes)?;
        Ok((
            header,
            Self {
                bytes,
                offset: HEADER_LEN,
                accel_step_m_s: header.accel_step_m_s(),
                rate_max_m_s: header.winch_rate_max_m_s,
            },
        ))
    }

    /// The record at byte `at`, checked against the header.
    fn record_at(&self, at: usize) -> Result<Record, DecodeError> {
        let record = Record::decode(self.bytes.get(at..).unwrap_or(&[]))?;
        let written = step_is_written(
            record.step_m_s,
            record.command.signed_rate_m_s(),
            record.reason == Reason::Law,
            self.accel_step_m_s,
            self.rate_max_m_s,
        );
        if written {
            Ok(record)
        } else {
            Err(DecodeError::BadField)
        }
    }

    /// The first byte at or after `from` where a valid record starts, or the end.
    fn resync(&self, from: usize) -> usize {
        let end = self.bytes.len();
        let last_start = end.saturating_sub(RECORD_LEN);
        (from..=last_start)
            .find(|&at| {
                self.bytes.get(at..at + SYNC.len()) == Some(&SYNC[..]) && self.record_at(at).is_ok()
            })
            .unwrap_or(end)
    }
}

impl Iterator for RecordReader<'_> {
    type Item = Result<Record, Damage>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.offset >= self.bytes.len() {
            return None;
        }
        let start = self.offset;
        match self.record_at(start) {
            Ok(record) => {
                self.offset = start + RECORD_LEN;
                Some(Ok(record))
            }
            Err(error) => {
                let end = self.resync(start + 1).max(start + 1);
                self.offset = end;
                Some(Err(Damage { start, end, error }))
            }
        }
    }
}
