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

/// `bytes` with bytes `at..` replaced by `patch` and the CRC made valid again, so only the
/// field check can refuse it.
fn patched(mut bytes: [u8; RECORD_LEN], at: usize, patch: &[u8]) -> [u8; RECORD_LEN] {
    bytes[at..at + patch.len()].copy_from_slice(patch);
    let crc = CRC32.checksum(&bytes[..40]);
    bytes[40..].copy_from_slice(&crc.to_le_bytes());
    bytes
}

/// Fields no writer produces are `BadField` even under a valid CRC: a deploy at +∞ or
/// NaN, a hold with a rate, undefined fault bits (0xff00), non-zero reserved bytes, an
/// engage with maneuver code 200 (or naming idle), a maneuver byte on a non-engage
/// telecommand, an accepted verdict with a rejection code, a mode code 12, a length
/// that is not finite, a stop reason code 10. Before, all but the mode code decoded.
#[test]
fn fields_no_writer_produces_are_bad() {
    let engage = Reason::Telecommand(CommandKind::Engage(4), Verdict::Accepted);
    let good = record(3, engage).encode();
    assert_eq!(Record::decode(&good), Ok(record(3, engage)));
    let mut deploy = record(3, engage);
    deploy.command = WinchCommand::Deploy { rate_m_s: 1.0 };
    let deploy = deploy.encode();
    assert!(Record::decode(&deploy).is_ok());
    assert_eq!(
        Record::decode(&patched(deploy, 24, &f32::INFINITY.to_le_bytes())),
        Err(DecodeError::BadField),
        "deploy at +inf"
    );
    let cases: [(&str, usize, &[u8]); 12] = [
        ("retrieve at NaN", 24, &f32::NAN.to_le_bytes()),
        ("hold with a rate", 13, &[0]),
        ("fault bits 0xff00", 20, &[0, 0xff]),
        ("reserved byte 22", 22, &[1]),
        ("reserved byte 23", 23, &[0x80]),
        ("engage maneuver 200", 19, &[200]),
        ("engage naming idle", 19, &[0]),
        ("accepted with a rejection", 17, &[2]),
        ("mode code 12", 12, &[12]),
        ("length +inf", 36, &f32::INFINITY.to_le_bytes()),
        ("alpha NaN", 28, &f32::NAN.to_le_bytes()),
        ("anomaly -inf", 32, &f32::NEG_INFINITY.to_le_bytes()),
    ];
    for (what, at, patch) in cases {
        assert_eq!(
            Record::decode(&patched(good, at, patch)),
            Err(DecodeError::BadField),
            "{what}"
        );
    }
    let abort = record(
        3,
        Reason::Telecommand(CommandKind::Abort, Verdict::Accepted),
    )
    .encode();
    assert_eq!(
        Record::decode(&patched(abort, 19, &[4])),
        Err(DecodeError::BadField),
        "maneuver byte on an abort"
    );
    let stop = record(3, Reason::Stop(StopReason::NotConverged)).encode();
    assert_eq!(
        Record::decode(&stop),
        Ok(record(3, Reason::Stop(StopReason::NotConverged)))
    );
    assert_eq!(
        Record::decode(&patched(stop, 15, &[12])),
        Err(DecodeError::BadField),
        "stop reason 12"
    );
    // A record without an orbit carries f = NaN: that is written, so it reads back.
    let mut no_orbit = record(3, Reason::Law);
    no_orbit.true_anomaly_rad = f32::NAN;
    assert!(Record::decode(&no_orbit.encode()).is_ok());
}

/// The codes appended for new reasons leave the earlier encodings unchanged: every stop
/// reason's code is its index in `StopReason::ALL`, `NotConverged` 9, then the
/// snapshot's `StaleSnapshot` 10 and `DamagedSnapshot` 11.
#[test]
fn new_stop_reason_is_appended() {
    let bytes = record(1, Reason::Stop(StopReason::NotConverged)).encode();
    assert_eq!(bytes[14..16], [2, 9]);
    let bytes = record(1, Reason::Stop(StopReason::LengthOutOfRange)).encode();
    assert_eq!(bytes[14..16], [2, 8]);
    let bytes = record(1, Reason::Stop(StopReason::DamagedSnapshot)).encode();
    assert_eq!(bytes[14..16], [2, 11]);
}
