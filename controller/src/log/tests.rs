//! Log tests: golden layout, round trips, overflow, damage detection.

use super::*;
use std::vec::Vec;

fn record(k: u64, reason: Reason) -> Record {
    Record {
        tick: Tick::new(k),
        sequence: 0,
        mode_code: 4,
        command: WinchCommand::Retrieve { rate_m_s: 12.5 },
        reason,
        faults: Faults(Faults::STALE_ALPHA),
        alpha_rad: 1.25,
        true_anomaly_rad: 3.0,
        length_m: 7_000.0,
    }
}

/// A known record encodes to fixed bytes (golden vector): the layout is the format.
static RECORD_BYTES: [u8; RECORD_LEN] = [
    7, 0, 0, 0, 0, 0, 0, 0, // tick
    0, 0, 0, 0, // sequence
    4, 2, // mode, command
    1, 2, 2, 2, 3, 4, // telecommand engage, rejected, law refused, perigee floor, maneuver 4
    1, 0, 0, 0, // faults, reserved
    0, 0, 0x48, 0xc1, // −12.5
    0, 0, 0xa0, 0x3f, // 1.25
    0, 0, 0x40, 0x40, // 3.0
    0, 0xc0, 0xda, 0x45, // 7000
    0, 0, 0, 0, // crc, patched in the test
];

#[test]
fn record_layout_matches_golden_bytes() {
    let reason = Reason::Telecommand(
        CommandKind::Engage(4),
        Verdict::Rejected(Rejection::LawRefused(StopReason::PerigeeFloor)),
    );
    let bytes = record(7, reason).encode();
    assert_eq!(bytes[..40], RECORD_BYTES[..40]);
    assert_eq!(
        u32::from_le_bytes(bytes[40..].try_into().unwrap()),
        CRC32.checksum(&bytes[..40])
    );
    assert_eq!(Record::decode(&bytes), Ok(record(7, reason)));
}

/// Every reason kind survives the round trip.
#[test]
fn all_reasons_round_trip() {
    let reasons = [
        Reason::Law,
        Reason::Telecommand(CommandKind::Idle, Verdict::Accepted),
        Reason::Telecommand(
            CommandKind::ClearSafe,
            Verdict::Rejected(Rejection::LimitActive(Limit::SpinRate)),
        ),
        Reason::Telecommand(CommandKind::Abort, Verdict::Rejected(Rejection::InSafe)),
        Reason::Telecommand(CommandKind::Hold, Verdict::Rejected(Rejection::NotInSafe)),
        Reason::Stop(StopReason::NonFinite),
        Reason::Stop(StopReason::LengthOutOfRange),
        Reason::OverLimit(Limit::Tension),
        Reason::OverLimit(Limit::WinchTracking),
        Reason::TargetReached,
        Reason::OrbitUpdate(Verdict::Rejected(Rejection::BadOrbit)),
    ];
    for r in reasons {
        let rec = record(1, r);
        assert_eq!(Record::decode(&rec.encode()), Ok(rec));
    }
}

/// Overflow drops the oldest, counts it, and leaves a sequence gap a reader can see.
#[test]
fn ring_overflow_counted_never_silent() {
    let mut log = CommandLog::new();
    for k in 0..(LOG_CAPACITY as u64 + 5) {
        log.push(record(k, Reason::Law));
    }
    assert_eq!(log.len(), LOG_CAPACITY);
    assert_eq!(log.dropped(), 5);
    assert_eq!(log.pop().map(|r| r.sequence), Some(5));
}

/// A drained log decodes back; a flipped byte in record 3 stops the reader at that
/// record's first byte, after the 3 valid ones.
#[test]
fn reader_stops_at_damage_and_reports_offset() {
    let mut log = CommandLog::new();
    for k in 0..10 {
        log.push(record(k, Reason::Law));
    }
    let cfg = Config::default();
    let mut buf = [0u8; HEADER_LEN + 10 * RECORD_LEN];
    let n = log.drain_into(&cfg, &mut buf).unwrap();
    assert_eq!(n, buf.len());
    assert!(log.is_empty());
    let (header, reader) = RecordReader::new(&buf).unwrap();
    assert_eq!(header, Header::new(&cfg, 0));
    assert_eq!(reader.count(), 10);

    let at = HEADER_LEN + 3 * RECORD_LEN + 17;
    buf[at] ^= 0x40;
    let (_, mut reader) = RecordReader::new(&buf).unwrap();
    let seqs: Vec<u32> = reader.by_ref().map(|r| r.sequence).collect();
    assert_eq!(seqs, [0, 1, 2]);
    assert_eq!(
        reader.damage_offset(),
        Some((HEADER_LEN + 3 * RECORD_LEN, DecodeError::BadChecksum))
    );

    let (_, mut short) = RecordReader::new(&buf[..HEADER_LEN + RECORD_LEN + 5]).unwrap();
    assert_eq!(short.by_ref().count(), 1);
    assert_eq!(
        short.damage_offset(),
        Some((HEADER_LEN + RECORD_LEN, DecodeError::Truncated))
    );

    buf[2] = b'X';
    assert_eq!(
        RecordReader::new(&buf).map(|_| ()),
        Err(DecodeError::BadMagic)
    );
}

/// A partial drain writes whole records only and keeps the rest in the ring.
#[test]
fn drain_writes_whole_records_only() {
    let mut log = CommandLog::new();
    for k in 0..4 {
        log.push(record(k, Reason::Law));
    }
    let mut buf = [0u8; HEADER_LEN + 2 * RECORD_LEN + 10];
    assert_eq!(
        log.drain_into(&Config::default(), &mut buf),
        Ok(HEADER_LEN + 2 * RECORD_LEN)
    );
    assert_eq!(log.len(), 2);
    assert_eq!(
        log.drain_into(&Config::default(), &mut [0u8; 10]),
        Err(EncodeError)
    );
}
