use super::{
    Gap, Log, LogError, RateExtremes, Stream, Switch, SwitchFinder, fault_names, mode_name,
    reason_name, seconds,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use tether_controller::Tick;
use tether_controller::log::{Damage, FORMAT_VERSION, Header, RECORD_LEN, Reason, Record};
use tether_controller::{Faults, StopReason};

/// What `log inspect` reports, as text ([`inspect`]) or JSON ([`inspect_json`]). `f32`
/// values stay `f32`, so both print them at the precision they have.
#[derive(Debug, Clone, Serialize)]
pub struct Inspection {
    /// Format version and record length of this reader.
    pub format_version: u16,
    /// Record length, bytes.
    pub record_len: usize,
    /// The writer's build id.
    pub build: String,
    /// The header as written.
    pub header: HeaderFields,
    /// File length, bytes.
    pub file_bytes: usize,
    /// Valid records.
    pub records: usize,
    /// Damaged spans: `start`, `end` (bytes) and why.
    pub damage: Vec<DamageSpan>,
    /// Records the ring dropped before the first (the header's overflow count, set once
    /// when the log is started; drops after it are sequence gaps). Always 0 in SIL and
    /// PIL logs: their runners drain the ring every tick and write the header once.
    pub dropped_before: u32,
    /// First and last tick of the records, and the time between, s.
    pub span: Option<Span>,
    /// Sequence gaps, records lost in them, steps back.
    pub gaps: Gaps,
    /// Record counts by command, mode and reason.
    pub by_command: BTreeMap<String, u64>,
    /// Record counts by mode.
    pub by_mode: BTreeMap<String, u64>,
    /// Record counts by reason.
    pub by_reason: BTreeMap<String, u64>,
    /// The commanded rate over every tick the law records rebuild, m/s (min, max).
    pub rate_m_s: Option<(f32, f32)>,
    /// The length acted on in the records, m (min, max).
    pub length_m: Option<(f32, f32)>,
    /// Every fault seen in a record, by name (the averaging condition and the limiter's
    /// override apart: see `spin_too_slow_records` and `length_override_records`).
    pub faults_seen: String,
    /// Records with the averaging condition not met (`spin-too-slow`: |α̇| ≫ |ḟ| of
    /// Section III, judged on a converged spin): the orbit laws' admission condition,
    /// not a fault; a spin law flies with it set.
    pub spin_too_slow_records: usize,
    /// Law records in which the winch limiter overrode the law's command to stop inside
    /// a length limit (`length-override`): a decision, not a fault.
    pub length_override_records: usize,
    /// Stale-α stops.
    pub stale_alpha_stops: usize,
    /// The bang-bang laws' transitions, without the engage transition and trims.
    pub switching: Option<Switching>,
}

/// The header's configuration values, as written (`f32` stays `f32`).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct HeaderFields {
    /// λ₁.
    pub lambda1: f32,
    /// l_min, m.
    pub tether_min_m: f32,
    /// l_max, m.
    pub tether_max_m: f32,
    /// Winch rate limit, m/s.
    pub winch_rate_max_m_s: f32,
    /// Winch acceleration limit, m/s².
    pub winch_accel_max_m_s2: f32,
    /// Tick period, µs.
    pub tick_period_us: u32,
    /// μ, m³/s².
    pub mu_m3_s2: f64,
    /// Body radius, m.
    pub body_radius_m: f32,
    /// Perigee floor altitude, m.
    pub perigee_floor_altitude_m: f32,
    /// Spin rate limit, rad/s.
    pub spin_rate_max_rad_s: f32,
    /// Tension limit, N.
    pub tension_max_n: f32,
}

impl HeaderFields {
    fn of(h: &Header) -> Self {
        Self {
            lambda1: h.lambda1,
            tether_min_m: h.tether_min_m,
            tether_max_m: h.tether_max_m,
            winch_rate_max_m_s: h.winch_rate_max_m_s,
            winch_accel_max_m_s2: h.winch_accel_max_m_s2,
            tick_period_us: h.tick_period_us,
            mu_m3_s2: h.mu_m3_s2,
            body_radius_m: h.body_radius_m,
            perigee_floor_altitude_m: h.perigee_floor_altitude_m,
            spin_rate_max_rad_s: h.spin_rate_max_rad_s,
            tension_max_n: h.tension_max_n,
        }
    }
}

/// A damaged span, for printing.
#[derive(Debug, Clone, Serialize)]
pub struct DamageSpan {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
    /// Why the record there was refused.
    pub error: String,
}

/// The ticks the records cover.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Span {
    /// Lowest tick.
    pub first_tick: u64,
    /// Highest tick.
    pub last_tick: u64,
    /// Time between them, s.
    pub duration_s: f64,
    /// Times the tick went back from one record to the next.
    pub tick_steps_back: usize,
}

/// Sequence gaps.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Gaps {
    /// Gaps of any kind.
    pub gaps: usize,
    /// Records missing in forward gaps.
    pub records_lost: u64,
    /// Gaps where the sequence went back (repeated or reordered records).
    pub steps_back: usize,
}

/// Switching-phase errors of the transitions.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Switching {
    /// Transitions counted.
    pub transitions: usize,
    /// Mean |error|, rad.
    pub mean_error_rad: f64,
    /// Worst |error|, rad.
    pub worst_error_rad: f64,
}

/// The report of a log in memory.
pub fn inspection(log: &Log) -> Inspection {
    let mut inspector = Inspector::new(&log.header);
    for r in &log.records {
        inspector.push(r);
    }
    inspector.finish(log.bytes.len(), &log.damage).0
}

/// What `-v` adds to the report ([`details`]): every damaged span, sequence gap and
/// switching transition.
#[derive(Debug, Clone)]
pub struct Details {
    /// The damaged spans.
    pub damage: Vec<Damage>,
    /// Sequence gaps: (sequence expected, sequence found) wherever records were lost, or
    /// repeated or out of order.
    pub gaps: Vec<(u32, u32)>,
    /// The transitions of the bang-bang laws.
    pub switches: Vec<Switch>,
    /// Tick period, µs.
    pub tick_period_us: u32,
}

/// The report of a log whose records are pushed one at a time, in file order (a log
/// read in bounded memory): counts, extremes and the last record are kept, and the
/// sequence gaps and transitions (what `-v` lists).
#[derive(Debug, Clone)]
pub struct Inspector {
    header: Header,
    records: usize,
    ticks: Option<(Tick, Tick)>,
    previous: Option<(Tick, u32)>,
    tick_steps_back: usize,
    gaps: Vec<(u32, u32)>,
    by_command: Counts,
    by_mode: Counts,
    by_reason: Counts,
    rates: RateExtremes,
    length_m: Option<(f32, f32)>,
    faults: u16,
    spin_too_slow: usize,
    length_override: usize,
    stale_alpha: usize,
    switches: SwitchFinder,
}

impl Inspector {
    /// The report of a log of `header`, before its first record.
    pub fn new(header: &Header) -> Self {
        Self {
            header: *header,
            records: 0,
            ticks: None,
            previous: None,
            tick_steps_back: 0,
            gaps: Vec::new(),
            by_command: Counts::new(),
            by_mode: Counts::new(),
            by_reason: Counts::new(),
            rates: RateExtremes::new(header),
            length_m: None,
            faults: 0,
            spin_too_slow: 0,
            length_override: 0,
            stale_alpha: 0,
            switches: SwitchFinder::default(),
        }
    }

    /// Takes the next record of the log.
    pub fn push(&mut self, r: &Record) {
        self.records += 1;
        self.ticks = Some(self.ticks.map_or((r.tick, r.tick), |(lo, hi)| {
            (lo.min(r.tick), hi.max(r.tick))
        }));
        if let Some((tick, sequence)) = self.previous {
            self.tick_steps_back += usize::from(r.tick < tick);
            if r.sequence != sequence.wrapping_add(1) {
                self.gaps.push((sequence.wrapping_add(1), r.sequence));
            }
        }
        self.previous = Some((r.tick, r.sequence));
        *self
            .by_command
            .entry(r.command.name().to_owned())
            .or_default() += 1;
        *self
            .by_mode
            .entry(mode_name(r.mode_code).to_owned())
            .or_default() += 1;
        *self.by_reason.entry(reason_name(&r.reason)).or_default() += 1;
        self.rates.push(r);
        let l = r.length_m;
        self.length_m = Some(
            self.length_m
                .map_or((l, l), |(lo, hi)| (lo.min(l), hi.max(l))),
        );
        self.faults |= r.faults.0;
        self.spin_too_slow += usize::from(r.faults.contains(Faults::SPIN_TOO_SLOW));
        self.length_override += usize::from(r.faults.contains(Faults::LENGTH_OVERRIDE));
        self.stale_alpha += usize::from(matches!(r.reason, Reason::Stop(StopReason::StaleAlpha)));
        self.switches.push(r);
    }

    /// The report and its details, for a file of `file_bytes` with `damage`.
    pub fn finish(self, file_bytes: usize, damage: &[Damage]) -> (Inspection, Details) {
        let h = self.header;
        let switches = self.switches.finish();
        let inspection = Inspection {
            format_version: FORMAT_VERSION,
            record_len: RECORD_LEN,
            build: String::from_utf8_lossy(&h.build_id)
                .trim_end_matches('\0')
                .to_owned(),
            header: HeaderFields::of(&h),
            file_bytes,
            records: self.records,
            damage: damage
                .iter()
                .map(|d| DamageSpan {
                    start: d.start,
                    end: d.end,
                    error: d.error.to_string(),
                })
                .collect(),
            dropped_before: h.dropped_before,
            span: self.ticks.map(|(first, last)| Span {
                first_tick: first.count(),
                last_tick: last.count(),
                duration_s: seconds(last.saturating_since(first), h.tick_period_us),
                tick_steps_back: self.tick_steps_back,
            }),
            gaps: gap_counts(&self.gaps),
            by_command: self.by_command,
            by_mode: self.by_mode,
            by_reason: self.by_reason,
            rate_m_s: self.rates.finish(),
            length_m: self.length_m,
            faults_seen: fault_names(Faults(
                self.faults & !(Faults::SPIN_TOO_SLOW | Faults::LENGTH_OVERRIDE),
            )),
            spin_too_slow_records: self.spin_too_slow,
            length_override_records: self.length_override,
            stale_alpha_stops: self.stale_alpha,
            switching: switching(&switches),
        };
        let details = Details {
            damage: damage.to_vec(),
            gaps: self.gaps,
            switches,
            tick_period_us: h.tick_period_us,
        };
        (inspection, details)
    }
}

/// [`Inspector`] over a log read in chunks of `chunk` bytes, and each record handed to
/// `each` as well.
///
/// # Errors
/// [`LogError::Io`] when the bytes cannot be read.
pub fn inspect_stream<R: std::io::Read>(
    stream: Stream<R>,
    mut each: impl FnMut(&Record),
) -> Result<(Inspection, Details), LogError> {
    let mut inspector = Inspector::new(stream.header());
    let read = stream.for_each(|r| {
        inspector.push(r);
        each(r);
    })?;
    Ok(inspector.finish(read.file_bytes, &read.damage))
}

fn gap_counts(all: &[(u32, u32)]) -> Gaps {
    let (lost, back) = all
        .iter()
        .map(|&g| Gap::of(g))
        .fold((0u64, 0usize), |(lost, back), g| match g {
            Gap::Lost(n) => (lost.saturating_add(u64::from(n)), back),
            Gap::Back => (lost, back + 1),
        });
    Gaps {
        gaps: all.len(),
        records_lost: lost,
        steps_back: back,
    }
}

type Counts = BTreeMap<String, u64>;

fn switching(switches: &[Switch]) -> Option<Switching> {
    let errors: Vec<f64> = switches.iter().map(|s| s.error_rad.abs()).collect();
    (!errors.is_empty()).then(|| Switching {
        transitions: errors.len(),
        mean_error_rad: errors.iter().sum::<f64>() / errors.len() as f64,
        worst_error_rad: errors.iter().copied().fold(0.0, f64::max),
    })
}

/// The `log inspect` report as JSON.
pub fn inspect_json(i: &Inspection) -> String {
    serde_json::to_string_pretty(i).unwrap_or_default() + "\n"
}

/// The `log inspect` verdict in one line (what `-q` prints): whether the log is complete,
/// its records and span, records lost and the faults seen.
pub fn verdict(i: &Inspection) -> String {
    let state = if i.damage.is_empty() {
        "complete".to_owned()
    } else {
        let bytes: usize = i.damage.iter().map(|d| d.end - d.start).sum();
        format!(
            "DAMAGED ({bytes} bytes in {} spans skipped)",
            i.damage.len()
        )
    };
    let span = i
        .span
        .map_or_else(String::new, |s| format!(" over {} s", s.duration_s));
    let lost = i.gaps.records_lost + u64::from(i.dropped_before);
    format!(
        "{state}: {} records{span}, {lost} lost, faults {}",
        i.records, i.faults_seen
    )
}

/// What `-v` adds to the report: every damaged span, every sequence gap and every
/// switching transition with its error.
pub fn details(details: &Details) -> String {
    let mut s = String::new();
    if !details.damage.is_empty() {
        let _ = writeln!(s, "damaged spans");
        for d in &details.damage {
            let _ = writeln!(s, "  bytes {}..{}  {}", d.start, d.end, d.error);
        }
    }
    let all = &details.gaps;
    if !all.is_empty() {
        let _ = writeln!(s, "sequence gaps (expected → found)");
        for &(expected, found) in all {
            let what = match Gap::of((expected, found)) {
                Gap::Lost(n) => format!("{n} records lost"),
                Gap::Back => "step back".to_owned(),
            };
            let _ = writeln!(s, "  {expected:>10} → {found:<10}  {what}");
        }
    }
    let sw = &details.switches;
    if !sw.is_empty() {
        let _ = writeln!(s, "transitions (start, mode, midpoint phase, error)");
        for t in sw {
            let _ = writeln!(
                s,
                "  t = {:>12} s  {:<16} {} {:>8.4} rad  error {:>8.4} rad",
                seconds(t.start_tick, details.tick_period_us),
                mode_name(t.mode_code),
                t.phase,
                t.mid_rad,
                t.error_rad
            );
        }
    }
    s
}

/// The `log inspect` report as text.
pub fn inspect(i: &Inspection) -> String {
    let mut s = String::new();
    header_lines(&mut s, i);
    file_lines(&mut s, i);
    let counts = [
        ("by command", &i.by_command),
        ("by mode", &i.by_mode),
        ("by reason", &i.by_reason),
    ];
    for (title, counts) in counts {
        let _ = writeln!(s, "{title}");
        for (k, n) in counts {
            let _ = writeln!(s, "  {n:>8}  {k}");
        }
    }
    value_lines(&mut s, i);
    s
}

fn header_lines(s: &mut String, i: &Inspection) {
    let h = &i.header;
    let _ = writeln!(
        s,
        "format      version {} (record {} bytes), build {}",
        i.format_version, i.record_len, i.build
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
}

fn file_lines(s: &mut String, i: &Inspection) {
    let state = if i.damage.is_empty() {
        "complete".to_owned()
    } else {
        let bytes: usize = i.damage.iter().map(|d| d.end - d.start).sum();
        let mut text: Vec<String> = i
            .damage
            .iter()
            .take(10)
            .map(|d| format!("bytes {}..{} ({})", d.start, d.end, d.error))
            .collect();
        if i.damage.len() > 10 {
            text.push(format!("and {} more", i.damage.len() - 10));
        }
        let text = text.join(", ");
        format!(
            "DAMAGED: {bytes} bytes skipped in {} spans: {text}",
            i.damage.len()
        )
    };
    let _ = writeln!(
        s,
        "file        {} bytes, {} records, {state}",
        i.file_bytes, i.records
    );
    let _ = writeln!(
        s,
        "overflow    {} records dropped by the ring before the first record (the header's count, set once when the log starts; later drops show as sequence gaps; the SIL and PIL runners drain the ring every tick, so their count is always 0)",
        i.dropped_before
    );
    if let Some(span) = i.span {
        let back = match span.tick_steps_back {
            0 => String::new(),
            n => format!("; the tick goes back {n} times"),
        };
        let _ = writeln!(
            s,
            "duration    ticks {}–{} ({} s){back}",
            span.first_tick, span.last_tick, span.duration_s
        );
    }
    let g = i.gaps;
    let back = match g.steps_back {
        0 => String::new(),
        n => format!(", {n} steps back (repeated or out-of-order records)"),
    };
    let _ = writeln!(
        s,
        "gaps        {} gaps, {} records lost{back}",
        g.gaps, g.records_lost
    );
}

fn value_lines(s: &mut String, i: &Inspection) {
    if let Some((lo, hi)) = i.rate_m_s {
        let _ = writeln!(
            s,
            "rate        {lo} … {hi} m/s (commanded, signed, every tick)"
        );
    }
    if let Some((lo, hi)) = i.length_m {
        let _ = writeln!(s, "length      {lo} … {hi} m (acted on)");
    }
    let _ = writeln!(s, "faults      {}", i.faults_seen);
    let _ = writeln!(
        s,
        "averaging   spin-too-slow in {} of {} records (|α̇| ≫ |ḟ| not met: orbit laws not admitted; a condition, not a fault)",
        i.spin_too_slow_records, i.records
    );
    let _ = writeln!(
        s,
        "limiter     length-override in {} of {} records (the limiter overrode the law to stop inside a length limit)",
        i.length_override_records, i.records
    );
    let _ = writeln!(s, "dropouts    {} stale-α stops", i.stale_alpha_stops);
    if let Some(sw) = i.switching {
        let _ = writeln!(
            s,
            "switching   {} transitions (engage and trims left out); midpoint error against the ideal phase: mean {:.4} rad, worst {:.4} rad",
            sw.transitions, sw.mean_error_rad, sw.worst_error_rad
        );
    }
}
