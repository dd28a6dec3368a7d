use super::*;
use std::f64::consts::{PI, TAU};
use tether_controller::Config;
use tether_controller::Faults;
use tether_controller::Tick;
use tether_controller::WinchCommand;
use tether_controller::log::{
    CommandKind, HEADER_LEN, Header, RECORD_LEN, Reason, Record, Verdict,
};
use tether_controller::{Rejection, StopReason};

fn record(tick: u64, sequence: u32, command: WinchCommand, f: f32) -> Record {
    Record {
        tick: Tick::new(tick),
        sequence,
        mode_code: 4,
        command,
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

fn sample() -> Vec<Record> {
    let retrieve = WinchCommand::Retrieve { rate_m_s: 3.0 };
    vec![
        record(10, 0, retrieve, 6.0),
        record(20, 1, WinchCommand::Hold, 0.4),
        record(30, 3, WinchCommand::Deploy { rate_m_s: 3.0 }, 2.9),
        record(40, 4, WinchCommand::Hold, 3.5),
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
    assert_eq!(gaps(&sample()), vec![(2, 3)]);
}

/// The inspection report names completeness, gaps and the switching summary.
#[test]
fn inspect_reports_gaps_and_truncation() {
    let mut b = bytes(&sample());
    b.truncate(b.len() - 5);
    let log = Log::parse(&b).unwrap();
    let text = inspect(&log);
    assert!(
        text.contains(&format!(
            "3 records, truncated at byte {}",
            HEADER_LEN + 3 * RECORD_LEN
        )),
        "{text}"
    );
    assert!(text.contains("1 gaps, 1 records lost"), "{text}");
    assert!(text.contains("1 transitions"), "{text}");
}

/// diff names the first differing record; identical logs (NaN anomalies included) are
/// identical.
#[test]
fn diff_finds_the_first_divergence() {
    let mut a = sample();
    a[0].true_anomaly_rad = f32::NAN;
    let la = Log::parse(&bytes(&a)).unwrap();
    assert_eq!(diff(&la, &la.clone()), None);
    let mut b = a.clone();
    b[2].length_m = 20_001.0;
    let text = diff(&la, &Log::parse(&bytes(&b)).unwrap()).unwrap();
    assert!(
        text.starts_with("first divergence at record 2 (tick 30"),
        "{text}"
    );
}

/// A header holding a NaN (a damaged or foreign writer's file: the header's CRC covers
/// the bytes, not their sense) does not make a log differ from itself (found by the
/// `log_reader` fuzz target: `diff` compared headers as values, and NaN ≠ NaN); a
/// header that differs by one field still differs.
#[test]
fn diff_of_a_nan_header_with_itself_is_none() {
    let mut header = Header::new(&Config::default(), 0);
    header.mu_m3_s2 = f64::NAN;
    let mut b = header.encode().to_vec();
    b.extend_from_slice(&sample()[0].encode());
    let log = Log::parse(&b).unwrap();
    assert_eq!(diff(&log, &log.clone()), None);
    let mut other = log.clone();
    other.header.tick_period_us += 1;
    assert!(diff(&log, &other).unwrap().starts_with("headers differ"));
}

/// CSV export has a header with units and one line per record.
#[test]
fn export_has_one_line_per_record() {
    let csv = export_csv(&Log::parse(&bytes(&sample())).unwrap());
    assert!(csv.starts_with("tick,t_s,sequence,mode,command,rate_m_s"));
    assert_eq!(csv.lines().count(), 5);
}

/// Records whose ticks decrease (a log joined across a reboot) are inspected without
/// a panic (before: "attempt to subtract with overflow" under overflow checks), the
/// span covers the lowest to the highest tick, and the steps back are named.
#[test]
fn inspect_ticks_going_back() {
    let mut r = sample();
    r[2].tick = Tick::new(5);
    r[3].tick = Tick::new(1);
    let text = inspect(&Log::parse(&bytes(&r)).unwrap());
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
    let dup = vec![s[0], s[1], s[0], s[1]];
    let text = inspect(&Log::parse(&bytes(&dup)).unwrap());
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
