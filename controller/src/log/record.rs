//! Encoding and decoding of one [`Record`](crate::log::Record) (layout in the `log` module doc).

use super::code::{reason_bytes, reason_from};
use super::field::record as field;
use super::{CRC32, DecodeError, RECORD_LEN, Record, SYNC, f32_at, put, take};
use crate::mode::ModeKind;
use crate::output::WinchCommand;
use crate::safety::Faults;
use crate::time::Tick;

impl Record {
    /// The record's bytes (layout in the module doc).
    pub fn encode(&self) -> [u8; RECORD_LEN] {
        let mut b = [0u8; RECORD_LEN];
        put(&mut b, field::SYNC, &SYNC);
        put(&mut b, field::TICK, &self.tick.count().to_le_bytes());
        put(&mut b, field::SEQUENCE, &self.sequence.to_le_bytes());
        put(&mut b, field::MODE..field::MODE + 1, &[self.mode_code]);
        put(
            &mut b,
            field::COMMAND..field::COMMAND + 1,
            &[self.command.code()],
        );
        put(&mut b, field::REASON, &reason_bytes(self.reason));
        put(&mut b, field::FAULTS, &self.faults.0.to_le_bytes());
        let floats = [
            (field::RATE, self.command.signed_rate_m_s()),
            (field::STEP, self.step_m_s),
            (field::ALPHA, self.alpha_rad),
            (field::ANOMALY, self.true_anomaly_rad),
            (field::LENGTH, self.length_m),
        ];
        for (at, v) in floats {
            put(&mut b, at, &v.to_le_bytes());
        }
        let crc = CRC32.checksum(b.get(field::CHECKED).unwrap_or(&[]));
        put(&mut b, field::CRC, &crc.to_le_bytes());
        b
    }

    /// Decodes one record from the first [`RECORD_LEN`] bytes of `bytes`.
    ///
    /// # Errors
    /// [`DecodeError::Truncated`], [`DecodeError::BadSync`], [`DecodeError::BadChecksum`],
    /// [`DecodeError::BadField`].
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let b = bytes.get(..RECORD_LEN).ok_or(DecodeError::Truncated)?;
        if take::<4>(b, field::SYNC) != SYNC {
            return Err(DecodeError::BadSync);
        }
        let crc = u32::from_le_bytes(take(b, field::CRC));
        if CRC32.checksum(b.get(field::CHECKED).unwrap_or(&[])) != crc {
            return Err(DecodeError::BadChecksum);
        }
        let mode_code = b.get(field::MODE).copied().unwrap_or(u8::MAX);
        let command = b.get(field::COMMAND).copied().unwrap_or(u8::MAX);
        let command = WinchCommand::from_code(command, f32_at(b, field::RATE))
            .ok_or(DecodeError::BadField)?;
        let faults = Faults(u16::from_le_bytes(take(b, field::FAULTS)));
        let step_m_s = f32_at(b, field::STEP);
        let alpha_rad = f32_at(b, field::ALPHA);
        let true_anomaly_rad = f32_at(b, field::ANOMALY);
        let length_m = f32_at(b, field::LENGTH);
        let values_ok = ModeKind::from_code(mode_code).is_some()
            && faults.0 & !Faults::DEFINED == 0
            && step_m_s.is_finite()
            && alpha_rad.is_finite()
            && !true_anomaly_rad.is_infinite()
            && length_m.is_finite();
        if !values_ok {
            return Err(DecodeError::BadField);
        }
        let record = Self {
            tick: Tick::new(u64::from_le_bytes(take(b, field::TICK))),
            sequence: u32::from_le_bytes(take(b, field::SEQUENCE)),
            mode_code,
            command,
            step_m_s,
            reason: reason_from(take(b, field::REASON)).ok_or(DecodeError::BadField)?,
            faults,
            alpha_rad,
            true_anomaly_rad,
            length_m,
        };
        // Whatever the fields above leave unchecked (reserved bytes, bytes a reason does
        // not use) must be what a writer puts there: the record encodes back to its bytes.
        if record.encode().get(field::CHECKED) != b.get(field::CHECKED) {
            return Err(DecodeError::BadField);
        }
        Ok(record)
    }
}
