//! Log tests: the format pinned by literal bytes (real CRCs), round trips, overflow,
//! damage detection and resynchronisation, the rate profile.

use super::field::record as field;
use super::*;
use proptest::prelude::*;
use std::string::ToString;
use std::vec::Vec;

fn record(k: u64, reason: Reason) -> Record {
    Record {
        tick: Tick::new(k),
        sequence: 0,
        mode_code: 4,
        command: WinchCommand::Retrieve { rate_m_s: 12.5 },
        step_m_s: -2.0,
        reason,
        faults: Faults(Faults::STALE_ALPHA),
        alpha_rad: 1.25,
        true_anomaly_rad: 3.0,
        length_m: 7_000.0,
    }
}

/// The check value of CRC-32/ISO-HDLC (the zlib, PNG and Ethernet CRC): the algorithm
/// the log names, not another 32-bit CRC (iSCSI's check value is 0xE3069283), both as
/// the encoder computes it and as the public `checksum` gives it to ground tools (a
/// mutation run found `checksum` returning 0 with every test green).
#[test]
fn crc_is_iso_hdlc() {
    assert_eq!(CRC32.checksum(b"123456789"), 0xCBF4_3926);
    assert_eq!(checksum(b"123456789"), 0xCBF4_3926);
}

/// The names and messages a ground tool prints: the telecommand kinds' and the winch
/// directions' names, and every decode and encode error's message (each one its own,
/// none empty); an empty ring says so until a record is pushed. Each was blanked or
/// inverted by a mutation run with every controller test green.
#[test]
fn names_and_messages_are_the_documented_ones() {
    use crate::output::WinchCommand;
    let kinds = [
        CommandKind::Idle,
        CommandKind::Hold,
        CommandKind::Engage(4),
        CommandKind::Abort,
        CommandKind::ClearSafe,
    ]
    .map(CommandKind::name);
    assert_eq!(kinds, ["idle", "hold", "engage", "abort", "clear-safe"]);
    let directions = [
        WinchCommand::Hold,
        WinchCommand::Deploy { rate_m_s: 1.0 },
        WinchCommand::Retrieve { rate_m_s: 1.0 },
    ]
    .map(|c| c.name());
    assert_eq!(directions, ["hold", "deploy", "retrieve"]);
    let errors = [
        DecodeError::Truncated,
        DecodeError::BadMagic,
        DecodeError::UnsupportedVersion,
        DecodeError::BadSync,
        DecodeError::BadChecksum,
        DecodeError::BadField,
    ]
    .map(|e| e.to_string());
    assert_eq!(errors[4], "the CRC does not match");
    for (i, e) in errors.iter().enumerate() {
        assert!(!e.is_empty() && !errors[..i].contains(e), "{errors:?}");
    }
    assert_eq!(
        EncodeError.to_string(),
        "the output buffer cannot hold the log header"
    );
    let mut log = CommandLog::new();
    assert!(log.is_empty());
    log.push(record(1, Reason::Law));
    assert!(!log.is_empty());
}

/// The header's build id is the crate version's first eight bytes, zero padded: a short
/// version is padded, a long one cut at eight bytes, and `BUILD_ID` is this crate's
/// version so (caught by none before: a mutation run replaced the function's body or its
/// loop bounds with every test green).
#[test]
fn build_id_is_the_version_zero_padded() {
    assert_eq!(build_id("0.1.0"), *b"0.1.0\0\0\0");
    assert_eq!(build_id("12.345.6789"), *b"12.345.6");
    assert_eq!(build_id(""), [0; 8]);
    let version = env!("CARGO_PKG_VERSION").as_bytes();
    let n = version.len().min(8);
    assert_eq!(&BUILD_ID[..n], &version[..n]);
    assert!(BUILD_ID[n..].iter().all(|&b| b == 0));
}

/// A known record as bytes, CRC included, computed outside this code (Python's
/// `zlib.crc32` of bytes 0..48): the layout and the checksum are the format.
static RECORD_BYTES: [u8; RECORD_LEN] = [
    0x54, 0x54, 0x52, 0x43, // sync "TTRC"
    7, 0, 0, 0, 0, 0, 0, 0, // tick
    0, 0, 0, 0, // sequence
    4, 2, // mode raise-apsides, command retrieve
    1, 2, 2, 2, 3, 4, // telecommand engage, rejected, law refused, perigee floor, maneuver 4
    1, 0, 0, 0, // faults (stale α), reserved
    0, 0, 0x48, 0xc1, // rate −12.5
    0, 0, 0x00, 0xc0, // step −2.0
    0, 0, 0xa0, 0x3f, // α 1.25
    0, 0, 0x40, 0x40, // f 3.0
    0, 0xc0, 0xda, 0x45, // l 7000
    0x1e, 0x61, 0x69, 0x65, // CRC-32/ISO-HDLC
];

fn golden_reason() -> Reason {
    Reason::Telecommand(
        CommandKind::Engage(4),
        Verdict::Rejected(Rejection::LawRefused(StopReason::PerigeeFloor)),
    )
}

#[test]
fn record_layout_matches_golden_bytes() {
    assert_eq!(record(7, golden_reason()).encode(), RECORD_BYTES);
    assert_eq!(
        Record::decode(&RECORD_BYTES),
        Ok(record(7, golden_reason()))
    );
}

/// A known header as bytes, CRC included (Python's `zlib.crc32` of bytes 0..68).
static HEADER_BYTES: [u8; HEADER_LEN] = [
    0x54, 0x54, 0x4c, 0x47, // magic "TTLG"
    0x02, 0x00, 0x34, 0x00, // version 2, record length 52
    0x30, 0x2e, 0x31, 0x2e, 0x30, 0, 0, 0, // build id "0.1.0"
    0x00, 0x00, 0x80, 0x3e, // λ1 0.25
    0x00, 0x00, 0x7a, 0x45, // l_min 4000
    0x00, 0x40, 0x1c, 0x46, // l_max 10000
    0x00, 0x00, 0x48, 0x42, // rate limit 50
    0x00, 0x00, 0xa0, 0x41, // acceleration limit 20
    0xa0, 0x86, 0x01, 0x00, // tick 100 000 µs
    0x00, 0x54, 0xda, 0x5b, 0x66, 0xa8, 0xf6, 0x42, // μ 3.986004418e14
    0x32, 0xa5, 0xc2, 0x4a, // body radius 6 378 137
    0x00, 0x7c, 0x92, 0x48, // perigee floor 300 000
    0x00, 0x00, 0x00, 0x40, // spin rate limit 2
    0x28, 0x6b, 0x6e, 0x4e, // tension limit 1e9
    0x05, 0x00, 0x00, 0x00, // dropped before: 5
    0x41, 0x5a, 0x83, 0x5c, // CRC-32/ISO-HDLC
];

fn golden_header() -> Header {
    Header {
        build_id: *b"0.1.0\0\0\0",
        lambda1: 0.25,
        tether_min_m: 4_000.0,
        tether_max_m: 10_000.0,
        winch_rate_max_m_s: 50.0,
        winch_accel_max_m_s2: 20.0,
        tick_period_us: 100_000,
        mu_m3_s2: 3.986_004_418e14,
        body_radius_m: 6_378_137.0,
        perigee_floor_altitude_m: 300_000.0,
        spin_rate_max_rad_s: 2.0,
        tension_max_n: 1e9,
        dropped_before: 5,
    }
}

#[test]
fn header_layout_matches_golden_bytes() {
    assert_eq!(golden_header().encode(), HEADER_BYTES);
    assert_eq!(Header::decode(&HEADER_BYTES), Ok(golden_header()));
}

/// A header of another format version, or of this version with another record length,
/// checksummed as its writer would, is `UnsupportedVersion`: either alone refuses it
/// (a mutation run found `||` replaceable by `&&` with every test green: a version-3 log
/// with 52-byte records would have been read as this format).
#[test]
fn other_version_or_record_length_alone_is_unsupported() {
    use super::field::header;
    for (at, value) in [(header::VERSION, 3_u16), (header::RECORD_LEN, 56)] {
        let mut h = HEADER_BYTES;
        h[at].copy_from_slice(&value.to_le_bytes());
        let crc = CRC32.checksum(&h[header::CHECKED]);
        h[header::CRC].copy_from_slice(&crc.to_le_bytes());
        assert_eq!(
            Header::decode(&h),
            Err(DecodeError::UnsupportedVersion),
            "{value}"
        );
    }
}

/// A flipped bit that only the CRC can see (a mantissa bit of a float, in the header's
/// λ1, l_max and tension limit, and its CRC bytes) is `BadChecksum`; so is one in a
/// record's α. A header whose CRC check were removed would decode these.
#[test]
fn crc_alone_catches_a_flipped_value_bit() {
    for at in [16, 25, 61, 70] {
        let mut h = HEADER_BYTES;
        h[at] ^= 0x01;
        assert_eq!(
            Header::decode(&h),
            Err(DecodeError::BadChecksum),
            "byte {at}"
        );
    }
    let mut r = RECORD_BYTES;
    r[field::ALPHA.start] ^= 0x01;
    assert_eq!(Record::decode(&r), Err(DecodeError::BadChecksum));
}

/// Every reason a writer can produce survives the round trip: each reason kind, each
/// verdict and rejection (orbit updates `Superseded` and `BadOrbit` included), every stop
/// reason, limit and telecommand kind a code decodes to. Catches a decoder arm deleted
/// or mapped to another variant (a mutation run found `Superseded`'s arm unguarded).
#[test]
fn all_reasons_round_trip() {
    let mut verdicts = std::vec![
        Verdict::Accepted,
        Verdict::Rejected(Rejection::InSafe),
        Verdict::Rejected(Rejection::NotInSafe),
        Verdict::Rejected(Rejection::BadOrbit),
        Verdict::Rejected(Rejection::Superseded),
    ];
    let mut reasons = std::vec![Reason::Law, Reason::TargetReached];
    for code in 0..=u8::MAX {
        if let Some(stop) = StopReason::from_code(code) {
            reasons.push(Reason::Stop(stop));
            verdicts.push(Verdict::Rejected(Rejection::LawRefused(stop)));
        }
        if let Some(limit) = Limit::from_code(code) {
            reasons.push(Reason::OverLimit(limit));
            verdicts.push(Verdict::Rejected(Rejection::LimitActive(limit)));
        }
    }
    for &verdict in &verdicts {
        reasons.push(Reason::OrbitUpdate(verdict));
        for code in 0..=u8::MAX {
            for maneuver in 0..=u8::MAX {
                if let Some(kind) = CommandKind::from_code(code, maneuver) {
                    reasons.push(Reason::Telecommand(kind, verdict));
                }
            }
        }
    }
    assert!(reasons.len() > 200, "{} reasons", reasons.len());
    for r in reasons {
        let rec = record(1, r);
        assert_eq!(Record::decode(&rec.encode()), Ok(rec), "{r:?}");
    }
}

/// Overflow drops the oldest, counts it, leaves a sequence gap a reader can see, and
/// writes the count into the header of the drain.
#[test]
fn ring_overflow_counted_never_silent() {
    let mut log = CommandLog::new();
    for k in 0..(LOG_CAPACITY as u64 + 5) {
        log.push(record(k, Reason::Law));
    }
    assert_eq!(log.len(), LOG_CAPACITY);
    assert_eq!(log.dropped(), 5);
    let mut buf = [0u8; HEADER_LEN + RECORD_LEN];
    assert_eq!(
        log.drain_into(&Config::default(), &mut buf),
        Ok(HEADER_LEN + RECORD_LEN)
    );
    let (header, mut reader) = RecordReader::new(&buf).unwrap();
    assert_eq!(header.dropped_before, 5);
    assert_eq!(reader.next().map(|r| r.map(|r| r.sequence)), Some(Ok(5)));
}

/// Ten law records of the default configuration as a drained log (steps 0 and ±a·Δt).
fn ten_records() -> Vec<u8> {
    let mut log = CommandLog::new();
    let step = Header::new(&Config::default(), 0).accel_step_m_s();
    for k in 0..10 {
        let mut r = record(k, Reason::Law);
        r.step_m_s = if k % 2 == 0 { -step } else { 0.0 };
        if k % 2 == 1 {
            r.command = WinchCommand::Hold;
        }
        log.push(r);
    }
    let mut buf = std::vec![0u8; HEADER_LEN + 10 * RECORD_LEN];
    assert_eq!(log.drain_into(&Config::default(), &mut buf), Ok(buf.len()));
    assert!(log.is_empty());
    buf
}

fn read(bytes: &[u8]) -> (Vec<u32>, Vec<Damage>) {
    let (_, reader) = RecordReader::new(bytes).unwrap();
    let (mut seqs, mut damage) = (Vec::new(), Vec::new());
    for item in reader {
        match item {
            Ok(r) => seqs.push(r.sequence),
            Err(d) => damage.push(d),
        }
    }
    (seqs, damage)
}

/// A flipped bit of record 3's α (which only its CRC sees) loses record 3 alone: the
/// reader reports bytes of record 3 as damaged with `BadChecksum` and reads records 4–9.
/// A flip in the sync word is `BadSync`; a cut inside record 1 keeps record 0 and
/// reports the rest as `Truncated`; three stray bytes between records 5 and 6 are one
/// damaged span of three bytes and lose nothing; two damaged records in a row are one
/// span.
#[test]
fn reader_skips_damage_and_resynchronises() {
    let buf = ten_records();
    assert_eq!(read(&buf), ((0..10).collect(), Vec::new()));
    let at = |i: usize| HEADER_LEN + i * RECORD_LEN;

    let mut flipped = buf.clone();
    flipped[at(3) + field::ALPHA.start + 1] ^= 0x10;
    let expected: Vec<u32> = (0..10).filter(|&i| i != 3).collect();
    let damage = Damage {
        start: at(3),
        end: at(4),
        error: DecodeError::BadChecksum,
    };
    assert_eq!(read(&flipped), (expected.clone(), std::vec![damage]));

    let mut sync = buf.clone();
    sync[at(3) + 2] ^= 0x01;
    let damage = Damage {
        error: DecodeError::BadSync,
        ..damage
    };
    assert_eq!(read(&sync), (expected, std::vec![damage]));

    let cut = &buf[..at(1) + 5];
    let damage = Damage {
        start: at(1),
        end: at(1) + 5,
        error: DecodeError::Truncated,
    };
    assert_eq!(read(cut), (std::vec![0], std::vec![damage]));

    let mut stray = buf[..at(6)].to_vec();
    stray.extend_from_slice(&[0x54, 0x54, 0x52]);
    stray.extend_from_slice(&buf[at(6)..]);
    let damage = Damage {
        start: at(6),
        end: at(6) + 3,
        error: DecodeError::BadSync,
    };
    assert_eq!(read(&stray), ((0..10).collect(), std::vec![damage]));

    // Records 3 and 4 both damaged, each keeping its sync word: one span from record 3 to
    // record 5, the first valid record. Catches a resynchronisation that stops at any
    // sync word (record 4's), whose record does not decode, splitting the span in two.
    let mut two = buf.clone();
    two[at(3) + field::ALPHA.start + 1] ^= 0x10;
    two[at(4) + field::ALPHA.start + 1] ^= 0x10;
    let damage = Damage {
        start: at(3),
        end: at(5),
        error: DecodeError::BadChecksum,
    };
    let expected: Vec<u32> = (0..10).filter(|&i| i != 3 && i != 4).collect();
    assert_eq!(read(&two), (expected, std::vec![damage]));

    let mut magic = buf;
    magic[2] = b'X';
    assert_eq!(
        RecordReader::new(&magic).map(|_| ()),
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
    let crc = CRC32.checksum(&bytes[field::CHECKED]);
    bytes[field::CRC].copy_from_slice(&crc.to_le_bytes());
    bytes
}

/// Fields no writer produces are `BadField` even under a valid CRC: a deploy at +∞ or
/// NaN, a hold with a rate, undefined fault bits (0xff00), non-zero reserved bytes, an
/// engage with maneuver code 200 (or naming idle), a maneuver byte on a non-engage
/// telecommand, an accepted verdict with a rejection code, a mode code 12, a length
/// that is not finite, a step that is not finite, a stop reason code 10, a hold at −0.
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
        Record::decode(&patched(
            deploy,
            field::RATE.start,
            &f32::INFINITY.to_le_bytes()
        )),
        Err(DecodeError::BadField),
        "deploy at +inf"
    );
    let mut hold = record(3, engage);
    hold.command = WinchCommand::Hold;
    let hold = hold.encode();
    assert!(Record::decode(&hold).is_ok());
    assert_eq!(
        Record::decode(&patched(hold, field::RATE.start, &(-0.0f32).to_le_bytes())),
        Err(DecodeError::BadField),
        "hold at -0"
    );
    let reason = field::REASON.start;
    let cases: [(&str, usize, &[u8]); 14] = [
        (
            "retrieve at NaN",
            field::RATE.start,
            &f32::NAN.to_le_bytes(),
        ),
        ("hold with a rate", field::COMMAND, &[0]),
        ("fault bits 0xff00", field::FAULTS.start, &[0, 0xff]),
        ("reserved byte 26", field::RESERVED.start, &[1]),
        ("reserved byte 27", field::RESERVED.start + 1, &[0x80]),
        ("engage maneuver 200", reason + 5, &[200]),
        ("engage naming idle", reason + 5, &[0]),
        ("accepted with a rejection", reason + 3, &[2]),
        ("mode code 12", field::MODE, &[12]),
        (
            "length +inf",
            field::LENGTH.start,
            &f32::INFINITY.to_le_bytes(),
        ),
        ("alpha NaN", field::ALPHA.start, &f32::NAN.to_le_bytes()),
        (
            "anomaly -inf",
            field::ANOMALY.start,
            &f32::NEG_INFINITY.to_le_bytes(),
        ),
        ("step NaN", field::STEP.start, &f32::NAN.to_le_bytes()),
        (
            "step -inf",
            field::STEP.start,
            &f32::NEG_INFINITY.to_le_bytes(),
        ),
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
        Record::decode(&patched(abort, reason + 5, &[4])),
        Err(DecodeError::BadField),
        "maneuver byte on an abort"
    );
    let stop = record(3, Reason::Stop(StopReason::NotConverged)).encode();
    assert_eq!(
        Record::decode(&stop),
        Ok(record(3, Reason::Stop(StopReason::NotConverged)))
    );
    assert_eq!(
        Record::decode(&patched(stop, reason + 1, &[12])),
        Err(DecodeError::BadField),
        "stop reason 12"
    );
    // A record without an orbit carries f = NaN: that is written, so it reads back.
    let mut no_orbit = record(3, Reason::Law);
    no_orbit.true_anomaly_rad = f32::NAN;
    assert!(Record::decode(&no_orbit.encode()).is_ok());
}

/// Read with its header, a record's step must be one the writer's winch takes: 0 or
/// ±a·Δt (here ±2 m/s a tick), and 0 in a law record that holds or cruises at ±v_max.
/// A step of 1.0, of a·Δt one ulp off, or −2.0 in a law hold are `BadField`.
#[test]
fn steps_no_writer_produces_are_bad() {
    let header = Header::new(&Config::default(), 0);
    let step = header.accel_step_m_s();
    let with = |command: WinchCommand, step_m_s: f32, reason: Reason| {
        let mut bytes = header.encode().to_vec();
        let mut r = record(1, reason);
        r.command = command;
        r.step_m_s = step_m_s;
        bytes.extend_from_slice(&r.encode());
        let (_, mut reader) = RecordReader::new(&bytes).unwrap();
        reader
            .next()
            .map(|item| item.map(|_| ()).map_err(|d| d.error))
    };
    let moving = WinchCommand::Deploy { rate_m_s: 3.0 };
    let cruise = WinchCommand::Retrieve { rate_m_s: 50.0 };
    let ok = Some(Ok(()));
    let bad = Some(Err(DecodeError::BadField));
    assert_eq!(with(moving, step, Reason::Law), ok);
    assert_eq!(with(moving, -step, Reason::Law), ok);
    assert_eq!(with(moving, 0.0, Reason::Law), ok);
    assert_eq!(with(moving, 1.0, Reason::Law), bad);
    assert_eq!(
        with(moving, f32::from_bits(step.to_bits() + 1), Reason::Law),
        bad
    );
    assert_eq!(with(WinchCommand::Hold, -step, Reason::Law), bad);
    assert_eq!(with(cruise, step, Reason::Law), bad);
    // An event record carries the step in force, which may end a ramp at rest.
    assert_eq!(with(WinchCommand::Hold, -step, Reason::TargetReached), ok);
}

/// The profile predicts a ramp of ±a·Δt bit for bit (the limiter's `prev + a * dt`),
/// misses anything else, and replays the same rates a reader rebuilds.
#[test]
fn profile_follows_ramps_and_misses_the_rest() {
    let (step, v_max) = (2.0f32 * 0.1, 50.0f32);
    let mut p = Profile::restart(0.0, step, step, v_max);
    assert_eq!(p.step_m_s(), step);
    let mut replay = p;
    let mut v = step;
    for _ in 0..100 {
        v += step;
        assert!(p.follows(v));
        assert_eq!(replay.next_rate().to_bits(), v.to_bits());
    }
    assert!(!p.follows(v + step * 0.5));
    assert_eq!(step_for(v, v_max, step, v_max), 0.0);
    assert_eq!(step_for(1.0, 0.0, step, v_max), 0.0);
    assert_eq!(step_for(1.0, 0.5, step, v_max), -step);
    assert_eq!(step_for(0.5, 0.5, step, v_max), 0.0);
    assert!(!Profile::new().follows(-0.0), "−0 is not the held rate");
}

proptest! {
    /// Any bytes after a valid header: the reader never panics, and its items cover the
    /// bytes after the header exactly once, in order (records of `RECORD_LEN` bytes and
    /// damaged spans that end where the next item starts).
    #[test]
    fn reader_partitions_any_bytes(tail in prop::collection::vec(any::<u8>(), 0..600)) {
        let mut bytes = HEADER_BYTES.to_vec();
        bytes.extend_from_slice(&tail);
        let (_, reader) = RecordReader::new(&bytes).unwrap();
        let mut at = HEADER_LEN;
        for item in reader {
            match item {
                Ok(r) => {
                    prop_assert_eq!(&r.encode()[..], &bytes[at..at + RECORD_LEN]);
                    at += RECORD_LEN;
                }
                Err(d) => {
                    prop_assert_eq!(d.start, at);
                    prop_assert!(d.end > d.start);
                    at = d.end;
                }
            }
        }
        prop_assert_eq!(at, bytes.len());
    }

    /// A valid record with damaged content under a recomputed CRC (so the CRC passes
    /// and only the field checks can refuse it): it decodes to a record that encodes
    /// back to the same bytes, or it is `BadField`, never `BadChecksum`; between two
    /// valid records it is one damaged span of exactly its bytes, or a record.
    #[test]
    fn crc_valid_damaged_records_are_fields_or_records(
        at in 4usize..48,
        value in any::<u8>(),
        tick in any::<u64>(),
    ) {
        let header = golden_header();
        let step = header.accel_step_m_s();
        let mut r = record(tick, Reason::Law);
        r.step_m_s = -step;
        let mut damaged = r.encode();
        damaged[at] = value;
        let crc = CRC32.checksum(&damaged[field::CHECKED]);
        damaged[field::CRC].copy_from_slice(&crc.to_le_bytes());
        match Record::decode(&damaged) {
            Ok(back) => prop_assert_eq!(back.encode(), damaged),
            Err(e) => prop_assert_eq!(e, DecodeError::BadField),
        }
        let mut bytes = HEADER_BYTES.to_vec();
        bytes.extend_from_slice(&r.encode());
        bytes.extend_from_slice(&damaged);
        bytes.extend_from_slice(&r.encode());
        let (_, reader) = RecordReader::new(&bytes).unwrap();
        let items: Vec<_> = reader.collect();
        prop_assert_eq!(items.len(), 3);
        prop_assert!(items[0].is_ok() && items[2].is_ok());
        if let Err(d) = items[1] {
            prop_assert_eq!((d.start, d.end), (HEADER_LEN + RECORD_LEN, HEADER_LEN + 2 * RECORD_LEN));
            prop_assert_eq!(d.error, DecodeError::BadField);
        }
    }
}

/// The codes appended for new reasons leave the earlier encodings unchanged: every stop
/// reason's code is its index in `StopReason::ALL`, `NotConverged` 9, then the
/// snapshot's `StaleSnapshot` 10 and `DamagedSnapshot` 11.
#[test]
fn new_stop_reason_is_appended() {
    let bytes = record(1, Reason::Stop(StopReason::NotConverged)).encode();
    assert_eq!(bytes[field::REASON][..2], [2, 9]);
    let bytes = record(1, Reason::Stop(StopReason::LengthOutOfRange)).encode();
    assert_eq!(bytes[field::REASON][..2], [2, 8]);
    let bytes = record(1, Reason::Stop(StopReason::DamagedSnapshot)).encode();
    assert_eq!(bytes[field::REASON][..2], [2, 11]);
}
