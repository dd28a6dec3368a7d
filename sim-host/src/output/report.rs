//! What a run writes: `timeseries.csv` rows and `summary.json`.
//!
//! Column names carry their units (`t_s`, `rho_m`, ...), so a spreadsheet or a script
//! needs no other documentation. The summary holds what a GNC engineer asks first: the
//! initial and final mean elements, the secular rates measured on the full model next to
//! the averaged model's prediction, command and fault counts and the conservation errors.

use crate::averaged::mean_elements::MeanElements as AveragedElements;
use crate::averaged::prediction::Prediction;
use crate::logbook;
use crate::outcome::{ModeSpan, Outcome};
use crate::scenario::{Scenario, SelectableMode};
use crate::sil::{self, Flight};
use crate::{ParamError, ValidParams};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use tether_controller::Faults;

/// Mean elements at one instant.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct MeanElements {
    /// Mid-time of the averaging window, s.
    pub t_s: f64,
    /// Mean semi-major axis, m.
    pub a_m: f64,
    /// Mean eccentricity.
    pub e: f64,
    /// Mean argument of perigee, deg.
    pub omega_deg: f64,
}

/// Secular rates, in the units the paper quotes them; `null` where a run is too short to
/// measure one (the element rates need two whole orbits).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Rates {
    /// da/dt, m/h.
    pub a_m_per_h: Option<f64>,
    /// de/dt, per day.
    pub e_per_day: Option<f64>,
    /// dω/dt, deg/s.
    pub omega_deg_per_s: Option<f64>,
    /// Change of the spin angular momentum per orbit, m²/s per orbit.
    pub spin_momentum_per_orbit_m2_s: Option<f64>,
}

/// Conservation errors over the run.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Conservation {
    /// Largest |M − M0| / |M0| of the total angular momentum (Eq 7): conserved always.
    pub angular_momentum_rel: f64,
    /// |E − E0 − W| / |E0| at the end, W the winch's work (Eqs 18–19).
    pub energy_minus_work_rel: f64,
    /// E − E0 over the run, J/kg (Fig 6's energy increments).
    pub energy_change_j_kg: f64,
    /// The winch's work −∫T dl over the run, J/kg.
    pub winch_work_j_kg: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    /// The `tether-sim` that wrote it: version and commit ([`crate::VERSION`]).
    #[serde(default)]
    pub version: String,
    /// Scenario name.
    pub scenario: String,
    /// Seed used.
    pub seed: u64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Controller ticks run.
    pub ticks: u64,
    /// How the run ended: `nominal` only when every commanded maneuver flew as commanded.
    #[serde(deserialize_with = "outcome_field")]
    pub outcome: Outcome,
    /// The controller modes actually flown (empty for an averaged-only run).
    pub timeline: Vec<ModeSpan>,
    /// Telecommands scheduled after the end of the run, not sent (their times, s).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub telecommands_not_sent: Vec<f64>,
    /// The span the full and averaged rates are measured over, s: the orbit means whose
    /// mid-time falls where a law flew (`null` when no law flew).
    pub compared_span_s: Option<(f64, f64)>,
    /// The tether schedule behind each averaged figure, span by span.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub averaged_schedules: Vec<String>,
    /// Mean elements over the first orbit (full model).
    pub initial: Option<MeanElements>,
    /// Mean elements over the last whole orbit (full model).
    #[serde(rename = "final")]
    pub final_: Option<MeanElements>,
    /// Secular rates measured on the full model.
    pub rates_full: Option<Rates>,
    /// The averaged model's prediction of the same rates under the same tether schedule.
    pub rates_averaged: Option<Rates>,
    /// Winch commands issued, by kind.
    pub commands: BTreeMap<String, u64>,
    /// Log records by reason.
    pub reasons: BTreeMap<String, u64>,
    /// The efficiency against instantaneous switching the law expected (last reported).
    pub expected_efficiency: Option<f32>,
    /// Law records in which the winch limiter overrode the law to stop inside a length
    /// limit (`length-override` in `commands.log`; none in nominal flight).
    #[serde(default)]
    pub length_overrides: u64,
    /// Faults injected by the scenario.
    pub faults_injected: u64,
    /// Conservation errors (full model).
    pub conservation: Option<Conservation>,
    /// Wall time of the run, s (not part of any comparison: machines are noisy).
    pub wall_time_s: f64,
}

/// Reads one rate out of [`Rates`].
pub type RateOf = fn(&Rates) -> Option<f64>;

/// Least-squares slope dy/dx of the points; `None` with fewer than two distinct x.
pub fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Whether `t_s` falls in a span where a law flew.
fn in_law(timeline: &[ModeSpan], t_s: f64) -> bool {
    timeline
        .iter()
        .any(|sp| sp.is_maneuver() && (sp.from_s..=sp.to_s).contains(&t_s))
}

/// Element rates from the orbit means; the spin-momentum rate from every sampled row
/// (a spin law can finish within one orbit). Where a law flew, only the means and rows
/// of its spans count.
fn rates_of(flight: &Flight) -> Rates {
    let flew = flight.timeline.iter().any(ModeSpan::is_maneuver);
    let keep = |t: f64| !flew || in_law(&flight.timeline, t);
    let pts = |f: fn(&sil::WindowMean) -> f64| {
        flight
            .means
            .iter()
            .filter(|m| keep(m.t_s))
            .map(|m| (m.t_s, f(m)))
            .collect::<Vec<_>>()
    };
    let spin: Vec<(f64, f64)> = flight
        .rows
        .iter()
        .filter(|r| keep(r.t_s))
        .map(|r| (r.t_s, r.spin_momentum_m2_s))
        .collect();
    Rates {
        a_m_per_h: slope(&pts(|m| m.a_m)).map(|r| r * 3_600.0),
        e_per_day: slope(&pts(|m| m.e)).map(|r| r * 86_400.0),
        omega_deg_per_s: slope(&pts(|m| m.omega_rad.to_degrees())),
        spin_momentum_per_orbit_m2_s: slope(&spin).map(|r| r * flight.period_s),
    }
}

/// The averaged model's rates: slopes of its history over the same span as the full run's
/// orbit means (`window`), or its initial rates when the run is shorter than two orbits;
/// for Table 2, the first-order torque average.
fn averaged_rates(
    s: &Scenario,
    params: &ValidParams,
    p: &Prediction,
    window: Option<(f64, f64)>,
    law: Option<&str>,
) -> Rates {
    let inside: Vec<&(f64, AveragedElements)> = match window {
        Some((t0, t1)) if t1 > t0 => p
            .history
            .iter()
            .filter(|(t, _)| (t0..=t1).contains(t))
            .collect(),
        _ => Vec::new(),
    };
    let slope_of = |f: fn(&AveragedElements) -> f64| {
        let pts: Vec<(f64, f64)> = inside.iter().map(|(t, el)| (*t, f(el))).collect();
        slope(&pts)
    };
    let (a0, e0, w0) = (
        p.initial_rates.a_m_s,
        p.initial_rates.e_per_s,
        p.initial_rates.omega_rad_s,
    );
    let sense = match law {
        Some("spin-up") => 1.0,
        Some("spin-down") => -1.0,
        _ => 0.0,
    };
    let spin = p.history.first().map(|(_, el)| {
        let (a, e) = (el.semi_major_axis_m, el.eccentricity);
        let period = std::f64::consts::TAU * (a.powi(3) / s.body.mu_m3_s2).sqrt();
        let lengths = (s.tether.length_min_m, s.tether.length_max_m);
        let l = s.tether.length_m;
        let h_s = params.reduced_mass() * l * l * s.tether.spin_rate_rad_s;
        sense * crate::averaged::prediction::spin_momentum_rate(params, a, e, lengths, h_s) * period
    });
    Rates {
        a_m_per_h: Some(slope_of(|el| el.semi_major_axis_m).unwrap_or(a0) * 3_600.0),
        e_per_day: Some(slope_of(|el| el.eccentricity).unwrap_or(e0) * 86_400.0),
        omega_deg_per_s: Some(slope_of(|el| el.arg_perigee_rad).unwrap_or(w0).to_degrees()),
        spin_momentum_per_orbit_m2_s: spin,
    }
}

/// Records by winch command kind and by reason, and the records with a length override.
type Counts = (BTreeMap<String, u64>, BTreeMap<String, u64>, u64);

fn counts(flight: Option<&Flight>) -> Counts {
    let (mut commands, mut reasons, mut overrides) = (BTreeMap::new(), BTreeMap::new(), 0);
    for r in flight.map_or(&[][..], |f| &f.records[..]) {
        *commands.entry(r.command.name().to_owned()).or_insert(0) += 1;
        *reasons.entry(logbook::reason_name(&r.reason)).or_insert(0) += 1;
        overrides += u64::from(r.faults.contains(Faults::LENGTH_OVERRIDE));
    }
    (commands, reasons, overrides)
}

/// The law compared: the first one that flew, or (averaged only) the first one the
/// telecommands ask for.
fn compared_law(s: &Scenario, flight: Option<&Flight>) -> Option<String> {
    match flight {
        Some(f) => f
            .timeline
            .iter()
            .find(|sp| sp.is_maneuver())
            .map(|sp| sp.mode.clone()),
        None => s
            .telecommands
            .iter()
            .find_map(|tc| tc.mode)
            .filter(|m| !matches!(m, SelectableMode::Idle | SelectableMode::Hold))
            .map(crate::averaged::prediction::maneuver_name),
    }
}

/// The span compared: the orbit means inside the law's spans (a flight), or the whole
/// propagation (averaged only).
fn compared_window(flight: Option<&Flight>, prediction: Option<&Prediction>) -> Option<(f64, f64)> {
    match flight {
        Some(f) => {
            let inside: Vec<f64> = f
                .means
                .iter()
                .map(|m| m.t_s)
                .filter(|&t| in_law(&f.timeline, t))
                .collect();
            inside.first().zip(inside.last()).map(|(a, b)| (*a, *b))
        }
        None => prediction.and_then(|p| Some((p.history.first()?.0, p.history.last()?.0))),
    }
}

/// The flight's outcome, or the averaged propagation's when there is no flight.
fn outcome_of(flight: Option<&Flight>, prediction: Option<&Prediction>) -> Outcome {
    match (flight, prediction) {
        (Some(f), _) => f.outcome.clone(),
        (None, Some(p)) => p
            .stopped
            .map_or(Outcome::Nominal, |stop| Outcome::AveragedStopped {
                reason: stop.to_string(),
                t_s: stop.t_s(),
            }),
        (None, None) => Outcome::Nominal,
    }
}

fn conservation_of(f: &Flight) -> Conservation {
    let (e0, e1, work) = (
        f.energy.start_j_kg,
        f.energy.end_j_kg,
        f.energy.winch_work_j_kg,
    );
    Conservation {
        angular_momentum_rel: f.angular_momentum_drift,
        energy_minus_work_rel: ((e1 - e0 - work) / e0).abs(),
        energy_change_j_kg: e1 - e0,
        winch_work_j_kg: work,
    }
}

/// The modes flown, their times to the microsecond.
fn rounded_timeline(timeline: &[ModeSpan]) -> Vec<ModeSpan> {
    timeline
        .iter()
        .map(|sp| ModeSpan {
            from_s: round_us(sp.from_s),
            to_s: round_us(sp.to_s),
            ..sp.clone()
        })
        .collect()
}

/// The summary of a run (either model may be absent).
pub fn summarize(
    s: &Scenario,
    flight: Option<&Flight>,
    prediction: Option<&Prediction>,
    wall_s: f64,
) -> Result<Summary, ParamError> {
    let params = crate::scenario::plant_params(s)?;
    let mean_row = |m: &sil::WindowMean| MeanElements {
        t_s: round_us(m.t_s),
        a_m: m.a_m,
        e: m.e,
        omega_deg: m.omega_rad.to_degrees(),
    };
    let (commands, reasons, length_overrides) = counts(flight);
    let law = compared_law(s, flight);
    let window = compared_window(flight, prediction);
    let rates_averaged = prediction
        .filter(|_| law.is_some())
        .map(|p| averaged_rates(s, &params, p, window, law.as_deref()));
    Ok(Summary {
        version: crate::VERSION.to_owned(),
        scenario: s.name.clone(),
        seed: s.seed,
        duration_s: s.duration_s,
        ticks: flight.map_or(0, |f| f.ticks),
        outcome: outcome_rounded(outcome_of(flight, prediction)),
        timeline: flight.map_or_else(Vec::new, |f| rounded_timeline(&f.timeline)),
        telecommands_not_sent: flight.map_or_else(Vec::new, |f| f.telecommands_not_sent.clone()),
        compared_span_s: window
            .filter(|_| law.is_some())
            .map(|(a, b)| (round_us(a), round_us(b))),
        averaged_schedules: prediction.map_or_else(Vec::new, |p| p.schedules.clone()),
        initial: flight.and_then(|f| f.means.first()).map(mean_row),
        final_: flight.and_then(|f| f.means.last()).map(mean_row),
        rates_full: flight.map(rates_of),
        rates_averaged,
        commands,
        reasons,
        expected_efficiency: flight.and_then(|f| f.expected_efficiency),
        length_overrides,
        faults_injected: flight.map_or(0, |f| f.faults_injected),
        conservation: flight.map(conservation_of),
        wall_time_s: wall_s,
    })
}

/// The opening of the summary table: the outcome, the modes flown, notes and what the
/// averaged figures stand for.
fn summary_head(s: &Summary) -> String {
    let averaged_only = s.rates_full.is_none() && s.ticks == 0;
    let mut out = if averaged_only && s.outcome.is_nominal() {
        "AVERAGED MODEL ONLY: propagated to the end under the commanded schedule \
         (the controller did not fly: whether it would accept the law is not known)\n"
            .to_owned()
    } else {
        format!("{}\n", s.outcome)
    };
    out += &format!(
        "scenario {}  seed {}  {} ticks\n",
        s.scenario, s.seed, s.ticks
    );
    for span in s.timeline.iter().filter(|sp| sp.to_s > sp.from_s) {
        out += &format!(
            "  {:>12.1} – {:>12.1} s  {:<16} ({})\n",
            span.from_s, span.to_s, span.mode, span.entered_by
        );
    }
    if !s.telecommands_not_sent.is_empty() {
        out += &format!(
            "note: {} telecommand(s) after the end of the run not sent (at {:?} s)\n",
            s.telecommands_not_sent.len(),
            s.telecommands_not_sent
        );
    }
    if s.length_overrides > 0 {
        out += &format!(
            "note: the winch limiter overrode the law in {} law record(s) to stop inside a length limit (length-override in commands.log)\n",
            s.length_overrides
        );
    }
    match s.compared_span_s {
        Some((a, b)) if b <= a => out += &format!("{}\n", single_mean_note(a)),
        Some((a, b)) if averaged_only => {
            out += &format!("rates over the span the law is commanded: {a:.1} – {b:.1} s\n");
        }
        Some((a, b)) => {
            out += &format!("rates over the span where the law flew: {a:.1} – {b:.1} s\n");
        }
        None => out += "no law flew: no averaged prediction to compare\n",
    }
    for line in &s.averaged_schedules {
        out += &format!("averaged schedule: {line}\n");
    }
    out
}

/// What the summary says when one orbit's mean, at `t_s`, falls where the law flew:
/// a rate needs two (a run shorter than two orbits of flight).
pub fn single_mean_note(t_s: f64) -> String {
    format!(
        "no mean rates: one orbit's mean (at {t_s:.1} s) where the law flew, and a rate needs two"
    )
}

/// One line of the rate table, formatted.
#[derive(Debug, Clone, PartialEq)]
pub struct RateRow {
    /// The rate and its unit.
    pub name: &'static str,
    /// The full model's figure (`—` where none).
    pub full: String,
    /// The averaged model's figure (`—` where none).
    pub averaged: String,
}

/// What a `0` in the rate table means.
pub const ZERO_NOTE: &str = "0 (<x): the rate is below x, a change over the compared span \
                             below 1e-9 of a, 1e-10 in e or 1e-9 deg in ω: float noise, no change";

/// Rates whose change over `span_s` is below these are float noise: a rate with its
/// magnitude for the relative threshold (a), or `None` (absolute: e, ω).
fn noise_floor(rate: usize, s: &Summary, span_s: f64) -> f64 {
    let a = s.initial.map_or(0.0, |m| m.a_m);
    match rate {
        0 => 1e-9 * a / (span_s / 3_600.0),
        1 => 1e-10 / (span_s / 86_400.0),
        2 => 1e-9 / span_s,
        _ => 0.0,
    }
}

/// A rate at its precision: `0` when its change over the compared span is float noise.
fn rate_cell(v: Option<f64>, floor: f64) -> String {
    match v {
        None => "—".to_owned(),
        Some(0.0) => "0".to_owned(),
        Some(v) if v.abs() < floor => format!("0 (<{})", crate::output::ticks::short(floor)),
        Some(v) => format!("{v:.4e}"),
    }
}

/// The four rates, full model against averaged, formatted at their precision.
pub fn rate_rows(s: &Summary) -> Vec<RateRow> {
    let lines: [(&str, RateOf); 4] = [
        ("da/dt (m/h)", |r| r.a_m_per_h),
        ("de/dt (1/day)", |r| r.e_per_day),
        ("dω/dt (deg/s)", |r| r.omega_deg_per_s),
        ("Δh_s per orbit (m²/s)", |r| {
            r.spin_momentum_per_orbit_m2_s
        }),
    ];
    let span_s = s
        .compared_span_s
        .map_or(s.duration_s, |(a, b)| b - a)
        .max(1.0);
    lines
        .iter()
        .enumerate()
        .map(|(i, (name, f))| {
            let floor = noise_floor(i, s, span_s);
            RateRow {
                name,
                full: rate_cell(s.rates_full.as_ref().and_then(f), floor),
                averaged: rate_cell(s.rates_averaged.as_ref().and_then(f), floor),
            }
        })
        .collect()
}

/// A time to the microsecond, as the nearest double to its decimal: `26139 × 0.1` is
/// `2613.9`, not `2613.8999999999996`.
pub fn round_us(t_s: f64) -> f64 {
    (t_s * 1e6).round() / 1e6
}

/// The outcome with its time to the microsecond.
fn outcome_rounded(o: Outcome) -> Outcome {
    let mut value = serde_json::to_value(&o).unwrap_or(serde_json::Value::Null);
    if let Some(t) = value.get_mut("t_s")
        && let Some(x) = t.as_f64()
    {
        *t = serde_json::json!(round_us(x));
    }
    outcome_of_value(&value).unwrap_or(o)
}

/// The summary as a small table for stdout: the outcome first.
pub fn summary_table(s: &Summary) -> String {
    let mut out = summary_head(s);
    if let (Some(i), Some(f)) = (s.initial, s.final_) {
        out += &format!(
            "mean a {:.1} → {:.1} m   e {:.6} → {:.6}   ω {:.5} → {:.5} deg\n",
            i.a_m, f.a_m, i.e, f.e, i.omega_deg, f.omega_deg
        );
    }
    out += &format!(
        "{:<26}{:>16}{:>16}\n",
        "rate", "full model", "averaged model"
    );
    let rows = rate_rows(s);
    for row in &rows {
        out += &format!("{:<26}{:>16}{:>16}\n", row.name, row.full, row.averaged);
    }
    if rows
        .iter()
        .any(|r| r.full.starts_with("0 (") || r.averaged.starts_with("0 ("))
    {
        out += ZERO_NOTE;
        out += "\n";
    }
    if let Some(c) = s.conservation {
        out += &format!(
            "energy: ΔE {:.6e} J/kg, winch work {:.6e} J/kg\nconservation: |ΔM|/M {:.2e}   |ΔE − W|/|E0| {:.2e}\n",
            c.energy_change_j_kg,
            c.winch_work_j_kg,
            c.angular_momentum_rel,
            c.energy_minus_work_rel
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slope of exact linear data is recovered to round-off; one point has none.
    #[test]
    fn slope_of_a_line() {
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|i| (f64::from(i), 3.0 - 0.25 * f64::from(i)))
            .collect();
        assert!((slope(&pts).unwrap() + 0.25).abs() < 1e-12);
        assert_eq!(slope(&pts[..1]), None);
    }

    /// A run whose limiter overrode a law says so at the head of its summary, with the
    /// count; one without overrides says nothing of them, and a summary written before
    /// the count existed reads back with none.
    #[test]
    fn length_overrides_are_noted_at_the_head() {
        let s = crate::scenario::builtin("raise-apsides").unwrap();
        let mut summary = summarize(&s, None, None, 0.0).unwrap();
        assert!(!summary_head(&summary).contains("overrode"));
        summary.length_overrides = 3;
        assert!(
            summary_head(&summary)
                .contains("the winch limiter overrode the law in 3 law record(s)"),
            "{}",
            summary_head(&summary)
        );
        let mut json: serde_json::Value = serde_json::to_value(&summary).unwrap();
        json.as_object_mut().unwrap().remove("length_overrides");
        let read: Summary = serde_json::from_value(json).unwrap();
        assert_eq!(read.length_overrides, 0);
    }
}

/// An outcome read from its JSON value.
///
/// `serde_json` is built here with `arbitrary_precision` (a dependency of the defmt
/// decoder enables it), under which an internally tagged enum with a float field, such
/// as [`Outcome`] (`{"kind": "safe-mode", "t_s": 1.5}`), cannot be read back ("invalid
/// type: map, expected f64"): the value is read through `toml`'s value type instead,
/// which has no such mode (an outcome holds only strings and numbers).
///
/// # Errors
/// The deserializer's message.
pub fn outcome_of_value(v: &serde_json::Value) -> Result<Outcome, String> {
    let plain = plain_value(v).ok_or("the outcome is null")?;
    Outcome::deserialize(plain).map_err(|e| e.to_string())
}

/// `summary.json`'s `outcome` field, through [`outcome_of_value`] (so a summary, a kept
/// run and a shard with a departure read back).
fn outcome_field<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Outcome, D::Error> {
    let value = serde_json::Value::deserialize(d)?;
    outcome_of_value(&value).map_err(serde::de::Error::custom)
}

/// A JSON value as a TOML value (`None` for `null`, which TOML does not have).
fn plain_value(v: &serde_json::Value) -> Option<toml::Value> {
    use serde_json::Value as J;
    Some(match v {
        J::Null => return None,
        J::Bool(b) => toml::Value::Boolean(*b),
        J::Number(n) => match n.as_i64() {
            Some(i) => toml::Value::Integer(i),
            None => toml::Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        J::String(s) => toml::Value::String(s.clone()),
        J::Array(items) => toml::Value::Array(items.iter().filter_map(plain_value).collect()),
        J::Object(map) => toml::Value::Table(
            map.iter()
                .filter_map(|(k, v)| Some((k.clone(), plain_value(v)?)))
                .collect(),
        ),
    })
}

#[cfg(test)]
mod json_tests {
    use super::*;

    /// A summary whose outcome carries a time reads back: `serde_json` alone fails on
    /// the outcome, so a non-nominal run's folder could not be rebuilt, nor a shard or a
    /// kept run with a departure be read.
    #[test]
    fn a_departure_reads_back() {
        let o = Outcome::SafeMode {
            reason: "Tension".into(),
            t_s: 2613.9,
        };
        let text = serde_json::to_string(&o).unwrap();
        assert!(
            serde_json::from_str::<Outcome>(&text).is_err(),
            "fixed upstream: simplify"
        );
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(outcome_of_value(&value), Ok(o.clone()));
        let s = crate::scenario::builtin("raise-apsides").unwrap();
        let mut summary = summarize(&s, None, None, 0.0).unwrap();
        summary.outcome = o;
        let json = serde_json::to_string(&summary).unwrap();
        assert_eq!(serde_json::from_str::<Summary>(&json).unwrap(), summary);
    }
}
