/// The corpus of the streaming tests and its golden outputs.
mod corpus;

use super::*;
use std::f64::consts::{PI, TAU};
use tether_controller::Config;
use tether_controller::Faults;
use tether_controller::Tick;
use tether_controller::WinchCommand;
use tether_controller::log::{
    CommandKind, HEADER_LEN, Header, RECORD_LEN, Reason, Record, Verdict,
};
use tether_controller::{Controller, Inputs};
use tether_controller::{Rejection, StopReason};

fn record(tick: u64, sequence: u32, command: WinchCommand, f: f32) -> Record {
    Record {
        tick: Tick::new(tick),
        sequence,
        mode_code: 4,
        command,
        step_m_s: 0.0,
        reason: Reason::Law,
        faults: Faults::default(),
        alpha_rad: 1.0,
        true_anomaly_rad: f,
        length_m: 20_000.0,
    }
}

fn bytes(records: &[Record]) -> Vec<u8> {
    let mut b = Header::new(&Config::default(), 0).encode().to_vec();
    for r in records {
        b.extend_from_slice(&r.encode());
    }
    b
}

fn stream(b: &[u8]) -> Stream<std::io::Cursor<&[u8]>> {
    Stream::new(std::io::Cursor::new(b), "log".to_owned(), CHUNK).unwrap()
}

/// The `log inspect` report of a log's bytes.
fn report(b: &[u8]) -> (Inspection, Details) {
    inspect_stream(stream(b), |_| {}).unwrap()
}

fn text_of(b: &[u8]) -> String {
    inspect(&report(b).0)
}

fn csv_of(b: &[u8]) -> String {
    let mut csv = CSV_HEADER.to_owned();
    let period = stream(b).header().tick_period_us;
    stream(b)
        .for_each(|r| csv_row(&mut csv, r, period))
        .unwrap();
    csv
}

fn compare_of(a: &[u8], b: &[u8], all: bool) -> Comparison {
    let side = |bytes| (std::io::Cursor::new(bytes), "log".to_owned());
    compare(side(a), side(b), all, CHUNK).unwrap()
}

fn diff_of(a: &[u8], b: &[u8]) -> Option<String> {
    diff(&compare_of(a, b, false))
}

/// The engage of raise-apsides at tick 5, then two transitions (retrieve 10–20, deploy
/// 30–40) with a lost record (sequence 2) between them.
fn sample() -> Vec<Record> {
    let retrieve = WinchCommand::Retrieve { rate_m_s: 3.0 };
    let mut engage = record(5, 0, WinchCommand::Hold, 5.9);
    engage.reason = Reason::Telecommand(CommandKind::Engage(4), Verdict::Accepted);
    let mut moving = record(10, 1, retrieve, 6.0);
    moving.length_m = 30_000.0;
    let mut deploying = record(30, 4, WinchCommand::Deploy { rate_m_s: 3.0 }, 2.9);
    deploying.length_m = 30_000.0;
    vec![
        engage,
        moving,
        record(20, 2, WinchCommand::Hold, 0.4),
        deploying,
        record(40, 5, WinchCommand::Hold, 3.5),
    ]
}

/// The midpoint of a Table 3 transition is compared with the nearest of f = 0, π across
/// the 2π wrap: (6.0 + 0.4 + 2π)/2 − 2π = −0.0584 rad; (2.9 + 3.5)/2 − π = 0.0584 rad.
#[test]
fn switching_errors_wrap_around() {
    let sw = switches(&sample());
    assert_eq!(sw.len(), 2);
    let expected = 0.5 * (6.4 - TAU);
    assert!((sw[0].error_rad - expected).abs() < 1e-6, "{sw:?}");
    assert!((sw[1].error_rad - (3.2 - PI)).abs() < 1e-6, "{sw:?}");
}

#[test]
fn sequence_gaps_are_found() {
    assert_eq!(report(&bytes(&sample())).1.gaps, vec![(3, 4)]);
}

/// The engage transition (starting at the tick the mode was entered: it moves the tether
/// to the law's first length, not at a switching point) is not a switch; an orbit
/// update inside a transition does not end it (before, the pair formed by the records
/// around it was the transition, so the end-of-ramp trims were measured); a trim (a
/// move of under a tenth of the longest) is not a switch.
#[test]
fn switching_leaves_out_engage_orbit_updates_and_trims() {
    let s = sample();
    let mut at_engage = record(5, 1, WinchCommand::Retrieve { rate_m_s: 3.0 }, 5.9);
    at_engage.length_m = 40_000.0;
    let mut engaged = record(6, 2, WinchCommand::Hold, 6.1);
    engaged.length_m = 30_000.0;
    let mut update = record(35, 5, WinchCommand::Deploy { rate_m_s: 3.0 }, 3.2);
    update.reason = Reason::OrbitUpdate(Verdict::Accepted);
    let trim = record(50, 9, WinchCommand::Retrieve { rate_m_s: 0.01 }, 4.0);
    let mut trim_end = record(51, 10, WinchCommand::Hold, 4.01);
    trim_end.length_m = 20_000.5;
    let all = vec![
        s[0], at_engage, engaged, s[1], s[2], s[3], update, s[4], trim, trim_end,
    ];
    let sw = switches(&all);
    let starts: Vec<u64> = sw.iter().map(|s| s.start_tick).collect();
    assert_eq!(starts, [10, 30], "{sw:?}");
    assert!((sw[1].error_rad - (3.2 - PI)).abs() < 1e-6, "{sw:?}");
}

/// The inspection report names the damage by byte range, the gaps and the switching
/// summary; a flipped bit in the second record loses that record only.
#[test]
fn inspect_reports_gaps_and_damage() {
    let mut b = bytes(&sample());
    b.truncate(b.len() - 5);
    let text = text_of(&b);
    let last = HEADER_LEN + 4 * RECORD_LEN;
    assert!(
        text.contains(&format!(
            "4 records, DAMAGED: 47 bytes skipped in 1 spans: bytes {last}..{} (truncated",
            last + 47
        )),
        "{text}"
    );
    assert!(text.contains("1 gaps, 1 records lost"), "{text}");
    let mut flipped = bytes(&sample());
    flipped[HEADER_LEN + RECORD_LEN + 40] ^= 0x01;
    assert_eq!(Log::parse(&flipped).unwrap().records.len(), 4);
    let text = text_of(&flipped);
    let at = HEADER_LEN + RECORD_LEN;
    assert!(
        text.contains(&format!(
            "bytes {at}..{} (the CRC does not match)",
            at + RECORD_LEN
        )),
        "{text}"
    );
}

/// `f32` values print as `f32` (`-245.3974`, not the `f64` of it, `-245.39739990234375`),
/// times are exact (`2613.9`, not `2613.8999999999996`), fault bits by name, in the
/// text and in the JSON.
#[test]
fn inspect_prints_values_at_their_precision() {
    let mut r = sample();
    r[1].command = WinchCommand::Retrieve { rate_m_s: 245.3974 };
    r[1].faults = Faults(Faults::STALE_ALPHA | Faults::WINCH_TRACKING);
    r[4].tick = Tick::new(26_139 + 5);
    let log = bytes(&r);
    let text = text_of(&log);
    assert!(text.contains("rate        -245.3974 … 3 m/s"), "{text}");
    assert!(text.contains("(2613.9 s)"), "{text}");
    assert!(
        text.contains("faults      stale-alpha+winch-tracking"),
        "{text}"
    );
    assert!(
        text.contains("overflow    0 records dropped by the ring before the first record")
            && text.contains(
                "the SIL and PIL runners drain the ring every tick, so their count is always 0"
            ),
        "the overflow line says what its count can and cannot show: {text}"
    );
    let json: serde_json::Value = serde_json::from_str(&inspect_json(&report(&log).0)).unwrap();
    assert_eq!(json["rate_m_s"][0].to_string(), "-245.3974");
    assert_eq!(json["span"]["duration_s"].to_string(), "2613.9");
    assert_eq!(json["header"]["lambda1"].to_string(), "0.5");
    assert_eq!(json["faults_seen"], "stale-alpha+winch-tracking");
    assert_eq!(json["records"], 5);
    let csv = csv_of(&log);
    assert!(csv.contains(",2614.4,5,"), "{csv}");
    assert_eq!(seconds(26_139, 100_000).to_string(), "2613.9");
}

/// A law record with the limiter's override bit is counted on the `limiter` line and in
/// the JSON's `length_override_records`, kept as bit 8 (256) in the CSV's mask, and not
/// listed among the faults (it is a decision, not a fault). Catches an override that
/// `log inspect` shows as a fault or not at all.
#[test]
fn inspect_counts_length_overrides_apart_from_faults() {
    let mut r = sample();
    r[2].faults = Faults(Faults::LENGTH_OVERRIDE);
    r[3].faults = Faults(Faults::LENGTH_OVERRIDE | Faults::STALE_ALPHA);
    let log = bytes(&r);
    let text = text_of(&log);
    assert!(
        text.contains("limiter     length-override in 2 of 5 records"),
        "{text}"
    );
    assert!(text.contains("faults      stale-alpha\n"), "{text}");
    let json: serde_json::Value = serde_json::from_str(&inspect_json(&report(&log).0)).unwrap();
    assert_eq!(json["length_override_records"], 2);
    assert_eq!(json["faults_seen"], "stale-alpha");
    assert!(csv_of(&log).contains(",\"law\",256,"), "{}", csv_of(&log));
}

/// diff names every differing field with its values (no byte-array dumps); identical
/// logs (NaN anomalies included) are identical.
#[test]
fn diff_names_fields_and_values() {
    let mut a = sample();
    a[0].true_anomaly_rad = f32::NAN;
    let la = bytes(&a);
    assert_eq!(diff_of(&la, &la), None);
    let mut b = a.clone();
    b[2].length_m = 20_001.5;
    let text = diff_of(&la, &bytes(&b)).unwrap();
    let at = HEADER_LEN + 2 * RECORD_LEN;
    assert!(
        text.contains(&format!("  changed: sequence 2, byte {at}: tick 20 (2 s)")),
        "{text}"
    );
    assert!(
        text.contains("      length_m: a 20000, b 20001.5\n"),
        "{text}"
    );
    assert!(text.contains("      crc: a 0x"), "{text}");
    assert!(!text.contains('['), "{text}");
}

/// A record whose reserved bytes are not zero (CRC fixed: a writer of another version,
/// or damage the CRC was recomputed over) makes two files differ: every byte counts,
/// and the reserved bytes are named (before: "identical").
#[test]
fn diff_compares_reserved_bytes() {
    let a = bytes(&sample());
    let mut b = a.clone();
    let at = HEADER_LEN + RECORD_LEN;
    b[at + 26] = 0x01;
    let crc = tether_controller::log::checksum(&b[at..at + 48]);
    b[at + 48..at + 52].copy_from_slice(&crc.to_le_bytes());
    let c = compare_of(&a, &b, false);
    assert!(!c.identical);
    assert_eq!((c.damaged, c.only_in_a, c.records_same), (1, 0, 4));
    let fields: Vec<&str> = c.records[0]
        .fields
        .iter()
        .map(|d| d.field.as_str())
        .collect();
    assert_eq!(fields, ["reserved", "crc"]);
    assert_eq!(c.records[0].fields[0].b, "0x01 0x00");
    let json: serde_json::Value =
        serde_json::from_str(&diff_json(&compare_of(&a, &b, true))).unwrap();
    assert_eq!(json["identical"], false);
    assert_eq!(json["records"][0]["change"], "damaged_in_b");
    assert_eq!(json["records"][0]["fields"][0]["field"], "reserved");
}

/// A header holding a NaN (a damaged or foreign writer's file: the header's CRC covers
/// the bytes, not their sense) does not make a log differ from itself (found by the
/// `log_reader` fuzz target: `diff` compared headers as values, and NaN ≠ NaN); a
/// header that differs by one field still differs, by name.
#[test]
fn diff_of_a_nan_header_with_itself_is_none() {
    let mut header = Header::new(&Config::default(), 0);
    header.mu_m3_s2 = f64::NAN;
    let mut b = header.encode().to_vec();
    b.extend_from_slice(&sample()[0].encode());
    assert_eq!(diff_of(&b, &b), None);
    header.tick_period_us += 1;
    let mut c = header.encode().to_vec();
    c.extend_from_slice(&sample()[0].encode());
    let text = diff_of(&b, &c).unwrap();
    assert!(
        text.contains("header tick_period_us: a 100000, b 100001"),
        "{text}"
    );
}

/// Records are aligned by sequence number: one record inserted into the second log (the
/// sequence 3 the first lacks) is that one record only in b, and every later record is
/// the same; one removed is only in a. Catches the slot-by-slot comparison, where one
/// inserted record made every later one differ.
#[test]
fn diff_aligns_records_by_sequence() {
    let a = sample();
    let la = bytes(&a);
    let mut inserted = a.clone();
    let mut extra = record(25, 3, WinchCommand::Hold, 1.0);
    extra.reason = Reason::TargetReached;
    inserted.insert(3, extra);
    let lb = bytes(&inserted);
    let c = compare_of(&la, &lb, false);
    assert_eq!(
        (
            c.only_in_b,
            c.only_in_a,
            c.changed,
            c.damaged,
            c.records_same
        ),
        (1, 0, 0, 0, 5)
    );
    let only = &c.records[0];
    assert_eq!((only.change, only.sequence), (Change::OnlyInB, Some(3)));
    assert_eq!(only.b_offset, Some(HEADER_LEN + 3 * RECORD_LEN));
    let text = diff_of(&la, &lb).unwrap();
    assert!(
        text.contains(&format!(
            "  only in b: sequence 3, byte {}: tick 25 (2.5 s), raise-apsides, target reached, hold 0 m/s",
            HEADER_LEN + 3 * RECORD_LEN
        )),
        "{text}"
    );
    assert_eq!(text.lines().count(), 2, "{text}");
    let mut removed = a;
    removed.remove(1);
    let c = compare_of(&la, &bytes(&removed), false);
    assert_eq!((c.only_in_a, c.only_in_b, c.records_same), (1, 0, 4));
    assert_eq!(c.records[0].sequence, Some(1));
}

/// CSV export has a header with units and one line per record.
#[test]
fn export_has_one_line_per_record() {
    let csv = csv_of(&bytes(&sample()));
    assert!(csv.starts_with("tick,t_s,sequence,mode,command,rate_m_s"));
    assert_eq!(csv.lines().count(), 6);
}

/// Records whose ticks decrease (a log joined across a reboot) are inspected without
/// a panic (before: "attempt to subtract with overflow" under overflow checks), the
/// span covers the lowest to the highest tick, and the steps back are named.
#[test]
fn inspect_ticks_going_back() {
    let mut r = sample();
    r[3].tick = Tick::new(5);
    r[4].tick = Tick::new(1);
    let text = text_of(&bytes(&r));
    assert!(
        text.contains("ticks 1–20 (1.9 s); the tick goes back 2 times"),
        "{text}"
    );
}

/// Duplicated records are a step back of the sequence, not 4 294 967 286 records lost
/// (a wrapping count); a wrap of the 32-bit counter is a forward step.
#[test]
fn inspect_duplicates_are_not_losses() {
    let s = sample();
    let dup = vec![s[1], s[2], s[1], s[2]];
    let text = text_of(&bytes(&dup));
    assert!(
        text.contains("1 gaps, 0 records lost, 1 steps back"),
        "{text}"
    );
    assert_eq!(Gap::of((u32::MAX, 2)), Gap::Lost(3));
    assert_eq!(Gap::of((5, 3)), Gap::Back);
}

/// The names are the controller's: a mode code no writer produces prints `unknown`,
/// and the strings the CSV, the summary and `log inspect` show are unchanged.
#[test]
fn names_come_from_the_controller() {
    assert_eq!(mode_name(8), "hold-apsides");
    assert_eq!(mode_name(200), "unknown");
    let refused = Reason::Telecommand(
        CommandKind::Engage(4),
        Verdict::Rejected(Rejection::LawRefused(StopReason::SpinTooSlow)),
    );
    assert_eq!(
        reason_name(&refused),
        "telecommand engage raise-apsides (rejected: LawRefused(SpinTooSlow))"
    );
    assert_eq!(
        reason_name(&Reason::Stop(StopReason::StaleAlpha)),
        "stop: StaleAlpha"
    );
}

/// Every tick's command is rebuilt from the law records alone, bit for bit, for a
/// controller that ramps, cruises and brakes with the encoder following it: the
/// replayed rates equal the `Output` commands of 3 000 ticks of reel-to moves between
/// the limits (ticks with and without a reading).
#[test]
fn commands_replay_from_law_records() {
    let cfg = Config::default().validate().unwrap();
    let mut ctl = Controller::new(cfg, 7_000.0);
    let mut length = 7_000.0f32;
    let (mut records, mut commanded) = (Vec::new(), Vec::new());
    for k in 0..3_000u64 {
        let mut inputs = Inputs::default();
        if k % 3 != 0 {
            inputs.tether = Some(tether_controller::Reading {
                value: tether_controller::TetherReading {
                    length_m: length,
                    rate_m_s: 0.0,
                },
                age_ticks: 0,
            });
        }
        inputs.alpha_rad = Some(tether_controller::Reading {
            value: 0.1 * k as f32 % 6.0,
            age_ticks: 0,
        });
        if k % 700 == 10 {
            let target = if (k / 700) % 2 == 0 { 9_500.0 } else { 4_200.0 };
            inputs.telecommand = Some(tether_controller::Telecommand::Engage(
                tether_controller::Maneuver::ReelTo { length_m: target },
            ));
        }
        let out = ctl.step(Tick::new(k), &inputs);
        let v = out.command.signed_rate_m_s();
        commanded.push(v);
        length += v * 0.1;
        records.extend(core::iter::from_fn(|| ctl.log_mut().pop()));
    }
    let replayed = commanded_rates(&records, commanded.len() as u64);
    let moving = commanded.iter().filter(|v| **v != 0.0).count();
    assert!(moving > 500, "the winch moved in {moving} ticks");
    for (k, (a, b)) in replayed.iter().zip(&commanded).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "tick {k}: replayed {a}, commanded {b}"
        );
    }
    let laws = records.iter().filter(|r| r.reason == Reason::Law).count();
    assert!(
        laws < moving / 2,
        "{laws} law records for {moving} moving ticks"
    );
}

/// Reading a file in chunks finds what parsing it whole finds: the same records in the
/// same order and the same damaged spans, for chunks from 1 byte to longer than the file,
/// on a log with a flipped bit, garbage bytes between records, a cut record and a file
/// that ends inside a record (each chunk boundary falls somewhere in a damaged span);
/// the time span read from the file's ends is that of the first and last record.
/// Catches a span split or lost at a chunk's end, and a record read twice.
#[test]
fn streaming_reads_what_parsing_reads() {
    let mut records = Vec::new();
    for k in 0..40u32 {
        let mut r = record(u64::from(k) * 10, k, WinchCommand::Hold, 0.1 * k as f32);
        r.length_m = 20_000.0 + k as f32;
        records.push(r);
    }
    let good = bytes(&records);
    let mut bad = good.clone();
    bad[HEADER_LEN + 3 * RECORD_LEN + 30] ^= 0x10;
    let garbage_at = HEADER_LEN + 10 * RECORD_LEN;
    bad.splice(
        garbage_at..garbage_at,
        b"TTRC garbage TTRC and more".iter().copied(),
    );
    let cut = HEADER_LEN + 20 * RECORD_LEN + 26 + 7;
    bad.drain(cut..cut + 20);
    bad.truncate(bad.len() - 9);
    let dir = std::env::temp_dir().join(format!("tether-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, file) in [("good", &good), ("bad", &bad)] {
        let path = dir.join(name);
        std::fs::write(&path, file).unwrap();
        let whole = Log::parse(file).unwrap();
        for chunk in [1, 7, 51, 52, 53, 100, 333, 4096] {
            let mut seen = Vec::new();
            let s = Stream::open(&path, chunk)
                .unwrap()
                .for_each(|r| seen.push(*r))
                .unwrap();
            assert_eq!(seen, whole.records, "{name}, chunk {chunk}");
            assert_eq!(s.damage, whole.damage, "{name}, chunk {chunk}");
            assert_eq!((s.records, s.file_bytes), (whole.records.len(), file.len()));
        }
        let ends = whole.records.first().zip(whole.records.last());
        let (_, span) = Log::tick_span(&path).unwrap();
        assert_eq!(span, ends.map(|(a, b)| (a.tick.count(), b.tick.count())));
    }
    assert_eq!(Log::parse(&bad).unwrap().damage.len(), 4);
    let _ = std::fs::remove_dir_all(&dir);
}
