//! Encoding and decoding of one [`Record`](crate::log::Record) (layout in the `log` module doc).

use super::code::{reason_bytes, reason_from};
use super::{CRC32, DecodeError, RECORD_LEN, Record, f32_at, put, take};
use crate::mode::ModeKind;
use crate::output::WinchCommand;
use crate::safety::Faults;
use crate::time::Tick;

impl Record {
    /// The record's bytes (layout in the module doc).
    pub fn encode(&self) -> [u8; RECORD_LEN] {
        let mut b = [0u8; RECORD_LEN];
        put(&mut b, 0, &self.tick.count().to_le_bytes());
        put(&mut b, 8, &self.sequence.to_le_bytes());
        put(&mut b, 12, &[self.mode_code, self.command.code()]);
        put(&mut b, 14, &reason_bytes(self.reason));
        put(&mut b, 20, &self.faults.0.to_le_bytes());
        put(&mut b, 24, &self.command.signed_rate_m_s().to_le_bytes());
        put(&mut b, 28, &self.alpha_rad.to_le_bytes());
        put(&mut b, 32, &self.true_anomaly_rad.to_le_bytes());
        put(&mut b, 36, &self.length_m.to_le_bytes());
        let crc = CRC32.checksum(b.get(..40).unwrap_or(&[]));
        put(&mut b, 40, &crc.to_le_bytes());
        b
    }

    /// Decodes one record from the first [`RECORD_LEN`] bytes of `bytes`.
    ///
    /// # Errors
    /// [`DecodeError::Truncated`], [`DecodeError::BadChecksum`], [`DecodeError::BadField`].
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let b = bytes.get(..RECORD_LEN).ok_or(DecodeError::Truncated)?;
        let crc = u32::from_le_bytes(take(b, 40));
        if CRC32.checksum(b.get(..40).unwrap_or(&[])) != crc {
            return Err(DecodeError::BadChecksum);
        }
        let [mode_code, command] = take::<2>(b, 12);
        let command =
            WinchCommand::from_code(command, f32_at(b, 24)).ok_or(DecodeError::BadField)?;
        let faults = Faults(u16::from_le_bytes(take(b, 20)));
        let (alpha_rad, true_anomaly_rad, length_m) = (f32_at(b, 28), f32_at(b, 32), f32_at(b, 36));
        let values_ok = ModeKind::from_code(mode_code).is_some()
            && faults.0 & !Faults::DEFINED == 0
            && alpha_rad.is_finite()
            && !true_anomaly_rad.is_infinite()
            && length_m.is_finite();
        if !values_ok {
            return Err(DecodeError::BadField);
        }
        let record = Self {
            tick: Tick::new(u64::from_le_bytes(take(b, 0))),
            sequence: u32::from_le_bytes(take(b, 8)),
            mode_code,
            command,
            reason: reason_from(take(b, 14)).ok_or(DecodeError::BadField)?,
            faults,
            alpha_rad,
            true_anomaly_rad,
            length_m,
        };
        // Whatever the fields above leave unchecked (reserved bytes, bytes a reason does
        // not use) must be what a writer puts there: the record encodes back to its bytes.
        if record.encode().get(..40) != b.get(..40) {
            return Err(DecodeError::BadField);
        }
        Ok(record)
    }
}
