//! Reading winch command logs: inspect, export, plot and diff.
//!
//! The bytes are decoded by the flight code's own decoder (`tether_controller::log`), so
//! the ground tool reads exactly the layout the controller writes. A log is read up to
//! its last valid record: a truncated or corrupted file is reported with the byte offset
//! where the damage starts, never a crash.

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt::Write as _;
use tether_controller::WinchCommand;
use tether_controller::log::{
    CommandKind, DecodeError, HEADER_LEN, Header, RECORD_LEN, Reason, Record, RecordReader, Verdict,
};
use tether_controller::mode::{ModeKind, Rejection, StopReason};

/// How much of a log could be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Completeness {
    /// Every byte belongs to a valid record.
    Complete,
    /// The file ends inside a record starting at this byte.
    Truncated {
        /// Offset of the partial record.
        at_byte: usize,
    },
    /// A record starting at this byte fails its checksum or holds an impossible field.
    Malformed {
        /// Offset of the bad record.
        at_byte: usize,
        /// What was wrong.
        error: DecodeError,
    },
}

/// A log read into memory.
#[derive(Debug, Clone)]
pub struct Log {
    /// The header.
    pub header: Header,
    /// The valid records, in file order.
    pub records: Vec<Record>,
    /// Whether the whole file was valid.
    pub completeness: Completeness,
}

/// Why a log could not be read at all.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The header is missing or damaged: nothing can be trusted.
    #[error("{path}: bad header ({error:?}) in bytes 0..{HEADER_LEN}")]
    Header {
        /// The file.
        path: String,
        /// What was wrong.
        error: DecodeError,
    },
}

impl Log {
    /// Decodes a log from its bytes.
    ///
    /// # Errors
    /// The header's decode error (a damaged record is not an error: see
    /// [`Log::completeness`]).
    pub fn parse(bytes: &[u8]) -> Result<Self, DecodeError> {
        let (header, mut reader) = RecordReader::new(bytes)?;
        let records: Vec<Record> = reader.by_ref().collect();
        let completeness = match reader.damage_offset() {
            None => Completeness::Complete,
            Some((at_byte, DecodeError::Truncated)) => Completeness::Truncated { at_byte },
            Some((at_byte, error)) => Completeness::Malformed { at_byte, error },
        };
        Ok(Self {
            header,
            records,
            completeness,
        })
    }

    /// Reads and decodes a log file.
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be read or its header is damaged.
    pub fn read(path: &std::path::Path) -> Result<Self, LogError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| LogError::Io {
            path: name.clone(),
            source,
        })?;
        Self::parse(&bytes).map_err(|error| LogError::Header { path: name, error })
    }

    /// Tick period, s.
    pub fn tick_s(&self) -> f64 {
        f64::from(self.header.tick_period_us) * 1e-6
    }
}

/// Stable short name of a mode code (`ModeKind::name`), `unknown` for a code no writer
/// produces.
pub fn mode_name(code: u8) -> &'static str {
    ModeKind::from_code(code).map_or("unknown", ModeKind::name)
}

/// A rejection with its detail, as the log tool prints it: `LawRefused(StaleAlpha)`.
fn rejection_name(why: &Rejection) -> String {
    match why {
        Rejection::LawRefused(r) => format!("{}({})", why.name(), r.name()),
        Rejection::LimitActive(l) => format!("{}({})", why.name(), l.name()),
        Rejection::InSafe | Rejection::NotInSafe | Rejection::BadOrbit => why.name().to_owned(),
    }
}

/// Short name of a reason, with the telecommand or fault and the verdict.
pub fn reason_name(reason: &Reason) -> String {
    let verdict = |v: &Verdict| match v {
        Verdict::Accepted => "accepted".to_owned(),
        Verdict::Rejected(why) => format!("rejected: {}", rejection_name(why)),
    };
    match reason {
        Reason::Law => "law".to_owned(),
        Reason::Telecommand(kind, v) => {
            let what = match kind {
                CommandKind::Engage(code) => format!("{} {}", kind.name(), mode_name(*code)),
                CommandKind::Idle
                | CommandKind::Hold
                | CommandKind::Abort
                | CommandKind::ClearSafe => kind.name().to_owned(),
            };
            format!("telecommand {what} ({})", verdict(v))
        }
        Reason::Stop(why) => format!("stop: {}", why.name()),
        Reason::OverLimit(limit) => format!("over limit: {}", limit.name()),
        Reason::TargetReached => "target reached".to_owned(),
        Reason::OrbitUpdate(v) => format!("orbit update ({})", verdict(v)),
    }
}

/// The ideal switching phases of a mode and which phase they refer to, if it has them:
/// f = 0, π for Table 3; f = π/2, 3π/2 for Table 4; α = 0, α1 ≈ π/2, π, α2 ≈ 3π/2 for
/// Table 2 (Eq 20's boundaries are within l/ρ of the quarter points).
fn ideal_phases(mode_code: u8) -> Option<(&'static str, &'static [f64])> {
    match ModeKind::from_code(mode_code)? {
        ModeKind::SpinUp | ModeKind::SpinDown => {
            Some(("alpha", &[0.0, FRAC_PI_2, PI, 3.0 * FRAC_PI_2]))
        }
        ModeKind::RaiseApsides | ModeKind::LowerApsides => Some(("f", &[0.0, PI])),
        ModeKind::AdvancePerigee | ModeKind::RegressPerigee => {
            Some(("f", &[FRAC_PI_2, 3.0 * FRAC_PI_2]))
        }
        ModeKind::Idle
        | ModeKind::Hold
        | ModeKind::KeepForce
        | ModeKind::Freeze
        | ModeKind::Safe
        | ModeKind::ReelTo => None,
    }
}

/// Signed distance from `phase` to the nearest of `ideal`, wrapped to (−π, π].
fn phase_error(phase: f64, ideal: &[f64]) -> f64 {
    ideal
        .iter()
        .map(|&p| (phase - p + PI).rem_euclid(TAU) - PI)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(f64::NAN)
}

/// One length transition of a bang-bang law: where it started and ended, and the error of
/// its midpoint against the nearest ideal switching phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// Tick the move started.
    pub start_tick: u64,
    /// Mode code.
    pub mode_code: u8,
    /// `alpha` or `f`.
    pub phase: &'static str,
    /// Midpoint phase of the transition, rad.
    pub mid_rad: f64,
    /// Midpoint minus the nearest ideal phase, rad.
    pub error_rad: f64,
}

/// The transitions of the bang-bang laws (a move record followed by the law's hold).
pub fn switches(records: &[Record]) -> Vec<Switch> {
    let mut out = Vec::new();
    for pair in records.windows(2) {
        let (start, end) = (&pair[0], &pair[1]);
        let moving = !matches!(start.command, WinchCommand::Hold);
        let same_law = start.reason == Reason::Law
            && end.reason == Reason::Law
            && start.mode_code == end.mode_code;
        let Some((phase, ideal)) = ideal_phases(start.mode_code) else {
            continue;
        };
        if !(moving && same_law && matches!(end.command, WinchCommand::Hold)) {
            continue;
        }
        let (a, b) = if phase == "f" {
            (
                f64::from(start.true_anomaly_rad),
                f64::from(end.true_anomaly_rad),
            )
        } else {
            (f64::from(start.alpha_rad), f64::from(end.alpha_rad))
        };
        let mid = (a + 0.5 * ((b - a + PI).rem_euclid(TAU) - PI)).rem_euclid(TAU);
        out.push(Switch {
            start_tick: start.tick.count(),
            mode_code: start.mode_code,
            phase,
            mid_rad: mid,
            error_rad: phase_error(mid, ideal),
        });
    }
    out
}

/// Sequence gaps: (sequence expected, sequence found) wherever records were lost, or
/// repeated or out of order (a found sequence behind the expected one).
pub fn gaps(records: &[Record]) -> Vec<(u32, u32)> {
    records
        .windows(2)
        .filter(|p| p[1].sequence != p[0].sequence.wrapping_add(1))
        .map(|p| (p[0].sequence.wrapping_add(1), p[1].sequence))
        .collect()
}

/// How a sequence gap reads: records lost (the found sequence ahead of the expected one,
/// by less than half the 32-bit range: a wrap of the counter is a forward step), or a
/// step back (the same record again, or a log joined across a reboot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gap {
    /// This many records are missing.
    Lost(u32),
    /// The sequence went back (repeated or out-of-order records).
    Back,
}

impl Gap {
    /// The gap from `expected` to `found`.
    pub fn of((expected, found): (u32, u32)) -> Self {
        match found.wrapping_sub(expected) {
            ahead if ahead < 1 << 31 => Self::Lost(ahead),
            _ => Self::Back,
        }
    }
}

/// Times the tick went backwards from one record to the next (a log concatenated across
/// reboots, or a caller clock that went back).
pub fn tick_steps_back(records: &[Record]) -> usize {
    records.windows(2).filter(|p| p[1].tick < p[0].tick).count()
}

/// The `log inspect` report as text.
pub fn inspect(log: &Log) -> String {
    let h = &log.header;
    let mut s = String::new();
    let build = String::from_utf8_lossy(&h.build_id)
        .trim_end_matches('\0')
        .to_owned();
    let _ = writeln!(
        s,
        "format      version {} (record {RECORD_LEN} bytes), build {build}",
        tether_controller::log::FORMAT_VERSION
    );
    let _ = writeln!(
        s,
        "config      λ1 {}  l {}–{} m  winch {} m/s {} m/s²  tick {} µs  μ {:e}  R {} m",
        h.lambda1,
        h.tether_min_m,
        h.tether_max_m,
        h.winch_rate_max_m_s,
        h.winch_accel_max_m_s2,
        h.tick_period_us,
        h.mu_m3_s2,
        h.body_radius_m
    );
    let _ = writeln!(
        s,
        "limits      perigee floor {} m  spin {} rad/s  tension {} N",
        h.perigee_floor_altitude_m, h.spin_rate_max_rad_s, h.tension_max_n
    );
    let completeness = match log.completeness {
        Completeness::Complete => "complete".to_owned(),
        Completeness::Truncated { at_byte } => format!("truncated at byte {at_byte}"),
        Completeness::Malformed { at_byte, error } => {
            format!("malformed at byte {at_byte} ({error:?})")
        }
    };
    let _ = writeln!(
        s,
        "file        {} records, {completeness}",
        log.records.len()
    );
    let (Some(first), Some(last)) = (log.records.first(), log.records.last()) else {
        return s;
    };
    let (lo, hi) = log
        .records
        .iter()
        .fold((first.tick, last.tick), |(lo, hi), r| {
            (lo.min(r.tick), hi.max(r.tick))
        });
    let span = hi.saturating_since(lo) as f64 * log.tick_s();
    let back = tick_steps_back(&log.records);
    let back = if back == 0 {
        String::new()
    } else {
        format!("; the tick goes back {back} times")
    };
    let _ = writeln!(
        s,
        "duration    ticks {}–{} ({span:.1} s){back}",
        lo.count(),
        hi.count()
    );
    let all_gaps = gaps(&log.records);
    let (lost, back) =
        all_gaps
            .iter()
            .map(|&g| Gap::of(g))
            .fold((0u64, 0usize), |(lost, back), g| match g {
                Gap::Lost(n) => (lost + u64::from(n), back),
                Gap::Back => (lost, back + 1),
            });
    let back = if back == 0 {
        String::new()
    } else {
        format!(", {back} steps back (repeated or out-of-order records)")
    };
    let _ = writeln!(
        s,
        "gaps        {} gaps, {lost} records lost{back}; {} dropped before the first",
        all_gaps.len(),
        h.dropped_before
    );
    let mut by = |title: &str, key: &dyn Fn(&Record) -> String| {
        let mut counts: BTreeMap<String, u64> = BTreeMap::new();
        for r in &log.records {
            *counts.entry(key(r)).or_default() += 1;
        }
        let _ = writeln!(s, "{title}");
        for (k, n) in counts {
            let _ = writeln!(s, "  {n:>8}  {k}");
        }
    };
    by("by command", &|r| r.command.name().to_owned());
    by("by mode", &|r| mode_name(r.mode_code).to_owned());
    by("by reason", &|r| reason_name(&r.reason));
    let rates = log
        .records
        .iter()
        .map(|r| f64::from(r.command.signed_rate_m_s()));
    let lengths = log.records.iter().map(|r| f64::from(r.length_m));
    let (rmin, rmax) = extremes(rates);
    let (lmin, lmax) = extremes(lengths);
    let _ = writeln!(s, "rate        {rmin} … {rmax} m/s (commanded, signed)");
    let _ = writeln!(s, "length      {lmin} … {lmax} m (acted on)");
    let dropouts = log
        .records
        .iter()
        .filter(|r| matches!(r.reason, Reason::Stop(StopReason::StaleAlpha)))
        .count();
    let _ = writeln!(s, "dropouts    {dropouts} stale-α stops");
    let sw = switches(&log.records);
    if !sw.is_empty() {
        let errs: Vec<f64> = sw.iter().map(|x| x.error_rad.abs()).collect();
        let mean = errs.iter().sum::<f64>() / errs.len() as f64;
        let worst = errs.iter().copied().fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "switching   {} transitions; midpoint error against the ideal phase: mean {:.4} rad, worst {:.4} rad",
            sw.len(),
            mean,
            worst
        );
    }
    s
}

fn extremes(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// Every record as CSV (header row with units).
pub fn export_csv(log: &Log) -> String {
    let mut s = String::from(
        "tick,t_s,sequence,mode,command,rate_m_s,reason,faults,alpha_rad,f_rad,length_m\n",
    );
    let tick_s = log.tick_s();
    for r in &log.records {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},\"{}\",{},{},{},{}",
            r.tick.count(),
            r.tick.count() as f64 * tick_s,
            r.sequence,
            mode_name(r.mode_code),
            r.command.name(),
            r.command.signed_rate_m_s(),
            reason_name(&r.reason).replace('"', "'"),
            r.faults.0,
            r.alpha_rad,
            r.true_anomaly_rad,
            r.length_m
        );
    }
    s
}

/// The first difference between two logs, described; `None` when they are identical.
/// Headers and records are compared by their bytes, so a NaN field equals itself.
pub fn diff(a: &Log, b: &Log) -> Option<String> {
    if a.header.encode() != b.header.encode() {
        return Some(format!(
            "headers differ:\n  a: {:?}\n  b: {:?}",
            a.header, b.header
        ));
    }
    for (i, (x, y)) in a.records.iter().zip(&b.records).enumerate() {
        if x.encode() != y.encode() {
            return Some(format!(
                "first divergence at record {i} (tick {} / {}):\n  a: {x:?}\n  b: {y:?}",
                x.tick.count(),
                y.tick.count()
            ));
        }
    }
    match a.records.len().cmp(&b.records.len()) {
        std::cmp::Ordering::Equal if a.completeness == b.completeness => None,
        std::cmp::Ordering::Equal => Some(format!(
            "same records; a is {:?}, b is {:?}",
            a.completeness, b.completeness
        )),
        _ => Some(format!(
            "identical for {} records; a has {}, b has {}",
            a.records.len().min(b.records.len()),
            a.records.len(),
            b.records.len()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tether_controller::Config;
    use tether_controller::Tick;
    use tether_controller::safety::Faults;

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
}
