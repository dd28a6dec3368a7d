use super::{Completeness, Gap, Log, gaps, mode_name, reason_name, switches, tick_steps_back};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use tether_controller::StopReason;
use tether_controller::log::{RECORD_LEN, Reason, Record};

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
