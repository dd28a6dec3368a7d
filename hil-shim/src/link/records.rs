//! The controller's command-log records as carried in a [`CommandMessage`].
//!
//! Summary: the target moves the oldest records of the controller's
//! [`CommandLog`] into the message's log bytes with
//! [`drain_records`], whole records only (each is the controller's own 44-byte encoding,
//! `Record::encode`, with its CRC); the host gets them back with [`records`]. The log
//! header (format version, build id, configuration) is not sent: the host writes it from
//! the same configuration, so that the PIL `commands.log` is built exactly as in SIL.
//!
//! Assumptions and limitations: at most [`LOG_RECORDS_MAX`]
//! records a tick leave the target; more stay in the controller's ring for the next
//! ticks (the ring counts what it has to drop).
//!
//! [`CommandMessage`]: crate::link::CommandMessage
//! [`CommandLog`]: tether_controller::log::CommandLog
//! [`drain_records`]: crate::link::records::drain_records
//! [`records`]: crate::link::records::records
//! [`LOG_RECORDS_MAX`]: crate::link::message::LOG_RECORDS_MAX

use super::message::LogBytes;
use tether_controller::log::{CommandLog, DecodeError, RECORD_LEN, Record};

/// Moves the oldest records from `log` into `out` while a whole record still fits;
/// returns how many moved.
pub fn drain_records(log: &mut CommandLog, out: &mut LogBytes) -> usize {
    let mut moved = 0;
    while out.capacity() - out.len() >= RECORD_LEN {
        let Some(record) = log.pop() else { break };
        // Cannot fail: a whole record's room was checked above.
        let _ = out.extend_from_slice(&record.encode());
        moved += 1;
    }
    moved
}

/// Decodes the records in `bytes`, oldest first; a damaged or partial record is an error
/// item, and decoding goes on with the next one.
pub fn records(bytes: &[u8]) -> impl Iterator<Item = Result<Record, DecodeError>> + '_ {
    bytes.chunks(RECORD_LEN).map(Record::decode)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::link::message::{LOG_BYTES_MAX, LOG_RECORDS_MAX};
    use tether_controller::Faults;
    use tether_controller::Tick;
    use tether_controller::WinchCommand;
    use tether_controller::log::Reason;

    fn record(tick: u64) -> Record {
        Record {
            tick: Tick::new(tick),
            sequence: 0,
            mode_code: 4,
            command: WinchCommand::Deploy { rate_m_s: 0.5 },
            step_m_s: 0.0,
            reason: Reason::TargetReached,
            faults: Faults(0),
            alpha_rad: 1.25,
            true_anomaly_rad: 3.0,
            length_m: 1_000.0,
        }
    }

    /// Seven records in the ring: five leave in the first message (the capacity, exactly
    /// full), two in the next; they come back in order, equal to what was logged, with the
    /// ring's consecutive sequence numbers.
    #[test]
    fn records_leave_in_order_and_whole() {
        assert_eq!(LOG_BYTES_MAX, LOG_RECORDS_MAX * RECORD_LEN);
        let mut log = CommandLog::new();
        for tick in 0..7 {
            log.push(record(tick));
        }
        let mut first = LogBytes::new();
        assert_eq!(drain_records(&mut log, &mut first), LOG_RECORDS_MAX);
        assert_eq!(first.len(), LOG_BYTES_MAX);
        let mut second = LogBytes::new();
        assert_eq!(drain_records(&mut log, &mut second), 2);
        assert!(log.is_empty());
        let back: Vec<Record> = records(&first)
            .chain(records(&second))
            .map(Result::unwrap)
            .collect();
        for (index, got) in (0_u32..).zip(&back) {
            let expected = Record {
                sequence: index,
                ..record(u64::from(index))
            };
            assert_eq!(*got, expected);
        }
        assert_eq!(back.len(), 7);
    }

    /// A flipped bit in the second record fails that record's CRC only; a cut record at
    /// the end is reported truncated.
    #[test]
    fn damaged_and_partial_records_are_errors_and_others_survive() {
        let mut log = CommandLog::new();
        for tick in 0..3 {
            log.push(record(tick));
        }
        let mut bytes = LogBytes::new();
        drain_records(&mut log, &mut bytes);
        bytes[RECORD_LEN + 7] ^= 0x01;
        bytes.truncate(3 * RECORD_LEN - 1);
        let verdicts: Vec<_> = records(&bytes).collect();
        assert!(verdicts[0].is_ok());
        assert_eq!(verdicts[1], Err(DecodeError::BadChecksum));
        assert_eq!(verdicts[2], Err(DecodeError::Truncated));
    }
}
