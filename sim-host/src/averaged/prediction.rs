//! The averaged model's prediction beside a closed-loop run (`--model averaged|both`).
//!
//! Each orbit law flies, as the averaged model sees it, a tether-length schedule l(f):
//! Table 3 switches at f = 0, π; Table 4 at f = π/2, 3π/2, each switch spread over the
//! true anomaly the scenario's winch needs for the full swing and centred on the switch
//! (as the controller centres it); Section V.B holds F_r constant (l solved from F_r at
//! ρ(f)) or sets F_r = A(1 + e cos f)². The mean-element rates of Eqs 27–29 under that
//! schedule, and the mean elements propagated with them, are the prediction the full
//! model is compared with. The ramps matter most for ω̇ under Table 3: its switches sit
//! where the Eq 29 weight cos f is largest, so a 1 000 s ramp removes about a tenth of
//! the drift an instantaneous switch would give, while ȧ (weight sin f, zero there)
//! loses about 2 %. The spin laws change no mean element to first order (their effect averages out
//! over the fast spin); with them, and in idle or hold, the schedule is the constant
//! initial length.

use crate::averaged::mean_elements::{
    LengthSchedule, MeanElementPropagator, MeanElements, MeanElementsError, mean_rates,
};
use crate::averaged::tidal::perturbation_force;
use crate::outcome::ModeSpan;
use crate::scenario::{Scenario, SelectableMode, TelecommandKind};
use crate::sil::Flight;
use crate::{ParamError, ValidParams};
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A bang-bang law's l(f): short on one arc between two switch anomalies, long on the
/// other, with each switch spread over the true-anomaly width the winch needs
/// (ḟ at the switch times the transition time), linearly, centred on the switch as the
/// controller centres it.
#[derive(Debug, Clone, Copy)]
pub struct BangBang {
    /// Switch anomalies s0 < s1 in [0, 2π), rad.
    pub switches_rad: [f64; 2],
    /// Whether the tether is long on (s0, s1) (short there otherwise).
    pub long_between: bool,
    /// Shortest length, m.
    pub short_m: f64,
    /// Longest length, m.
    pub long_m: f64,
    /// Width of each transition in true anomaly, rad (0: instantaneous).
    pub ramp_rad: [f64; 2],
    /// Ramp ends, wrapped and sorted: where l(f) has kinks.
    edges_rad: [f64; 4],
}

impl BangBang {
    /// The schedule with its ramp ends computed.
    pub fn new(
        switches_rad: [f64; 2],
        long_between: bool,
        range_m: (f64, f64),
        ramp_rad: [f64; 2],
    ) -> Self {
        let [s0, s1] = switches_rad;
        let [w0, w1] = ramp_rad.map(|w| w.clamp(0.0, PI));
        let mut edges_rad =
            [s0 - w0 / 2.0, s0 + w0 / 2.0, s1 - w1 / 2.0, s1 + w1 / 2.0].map(|x| x.rem_euclid(TAU));
        edges_rad.sort_by(f64::total_cmp);
        Self {
            switches_rad,
            long_between,
            short_m: range_m.0,
            long_m: range_m.1,
            ramp_rad: [w0, w1],
            edges_rad,
        }
    }

    fn length_at(&self, f: f64) -> f64 {
        let [s0, s1] = self.switches_rad;
        let (inside, outside) = if self.long_between {
            (self.long_m, self.short_m)
        } else {
            (self.short_m, self.long_m)
        };
        // Signed distance past each switch, wrapped to (−π, π].
        let past = |s: f64| (f - s + PI).rem_euclid(TAU) - PI;
        for (s, w, before, after) in [
            (s0, self.ramp_rad[0], outside, inside),
            (s1, self.ramp_rad[1], inside, outside),
        ] {
            let d = past(s);
            if w > 0.0 && d.abs() < w / 2.0 {
                return before + (after - before) * (d / w + 0.5);
            }
        }
        if (s0..s1).contains(&f.rem_euclid(TAU)) {
            inside
        } else {
            outside
        }
    }
}

/// The l(f) of the law a scenario flies, as the averaged model sees it.
#[derive(Debug, Clone, Copy)]
pub enum Schedule {
    /// A fixed length, m.
    Constant(f64),
    /// Tables 3 and 4: bang-bang between l_min and l_max.
    BangBang(BangBang),
    /// Section V.B: F_r = target·(1 + e cos f)^power, l from F_r at ρ = p/(1 + e cos f),
    /// clipped to [l_min, l_max].
    Force {
        /// Plant parameters (for F_r).
        params: ValidParams,
        /// F_r (power 0) or A (power 2), m/s².
        target_m_s2: f64,
        /// 0: constant F_r; 2: frozen orbit.
        power: i32,
        /// Semi-latus rectum of the orbit the schedule is built for, m.
        p_m: f64,
        /// Eccentricity.
        e: f64,
        /// Length range, m.
        range_m: (f64, f64),
    },
}

impl LengthSchedule for Schedule {
    fn length_m(&self, f: f64) -> f64 {
        match *self {
            Self::Constant(l) => l,
            Self::BangBang(b) => b.length_at(f),
            Self::Force {
                params,
                target_m_s2,
                power,
                p_m,
                e,
                range_m,
            } => {
                let w = 1.0 + e * f.cos();
                let rho = p_m / w;
                let wanted = target_m_s2 * w.powi(power);
                length_for_force(&params, rho, wanted, range_m)
            }
        }
    }

    fn switches_rad(&self) -> &[f64] {
        match self {
            Self::BangBang(b) => &b.edges_rad,
            Self::Constant(_) | Self::Force { .. } => &[],
        }
    }
}

/// l in `range` with F_r(ρ, l) = `force`.
///
/// F_r is monotonic in l and, to first order in l/ρ, linear in l² (Eq 22's quadrupole
/// term −3μλ1λ2l²/4ρ⁴), so the root is found by regula falsi in u = l² (Illinois
/// variant, which keeps both ends moving), inside a bracket that only shrinks: a few
/// evaluations reach the f64 resolution of l where bisection took 60.
fn length_for_force(params: &ValidParams, rho: f64, force: f64, range: (f64, f64)) -> f64 {
    let g = |u: f64| perturbation_force(params, rho, u.sqrt()) - force;
    let (mut lo, mut hi) = (range.0 * range.0, range.1 * range.1);
    let (mut g_lo, mut g_hi) = (g(lo), g(hi));
    if g_lo <= 0.0 {
        return range.0;
    }
    if g_hi >= 0.0 {
        return range.1;
    }
    // g(lo) > 0 > g(hi): F_r falls as l grows. `best` is the evaluated u with the
    // smallest |g| (the Illinois halving scales the kept g values, not these).
    let mut best = if g_lo < -g_hi {
        (lo, g_lo)
    } else {
        (hi, -g_hi)
    };
    let mut side = 0i8;
    for _ in 0..60 {
        let u = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        if !(u > lo && u < hi) || hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
        let g_u = g(u);
        if g_u.abs() < best.1 {
            best = (u, g_u.abs());
        }
        if g_u > 0.0 {
            lo = u;
            g_lo = g_u;
            if side == 1 {
                g_hi *= 0.5;
            }
            side = 1;
        } else if g_u < 0.0 {
            hi = u;
            g_hi = g_u;
            if side == -1 {
                g_lo *= 0.5;
            }
            side = -1;
        } else {
            return u.sqrt();
        }
    }
    best.0.sqrt()
}

/// Time for a rate- and acceleration-limited move of `delta_m` (trapezoid or triangle
/// profile), s: what the controller plans with.
fn transition_time_s(delta_m: f64, rate_m_s: f64, accel_m_s2: f64) -> f64 {
    if delta_m >= rate_m_s * rate_m_s / accel_m_s2 {
        delta_m / rate_m_s + rate_m_s / accel_m_s2
    } else {
        2.0 * (delta_m / accel_m_s2).sqrt()
    }
}

/// The schedule of `law` (with its target) as the averaged model sees it, or the
/// constant `length_m` when no orbit law flies. Bang-bang transitions take the scenario
/// winch's full-swing time, spread over ḟ(s)·t_tr of true anomaly at each switch s.
pub fn schedule_for(
    s: &Scenario,
    params: ValidParams,
    law: Option<(SelectableMode, f64)>,
    length_m: f64,
) -> Schedule {
    let t = &s.tether;
    let range = (t.length_min_m, t.length_max_m);
    let e = s.orbit.eccentricity;
    let p = s.perigee_radius_m() * (1.0 + e);
    let n = (s.body.mu_m3_s2 * (1.0 - e * e).powi(3) / p.powi(3)).sqrt();
    let t_tr = full_swing_s(s);
    let f_dot = |f: f64| n * (1.0 + e * f.cos()).powi(2) / (1.0 - e * e).powf(1.5);
    let bang = |switches: [f64; 2], long_between| {
        let ramp = switches.map(|f| f_dot(f) * t_tr);
        Schedule::BangBang(BangBang::new(switches, long_between, range, ramp))
    };
    let force = |target_m_s2, power| Schedule::Force {
        params,
        target_m_s2,
        power,
        p_m: p,
        e,
        range_m: range,
    };
    let perigee_arc = [FRAC_PI_2, 3.0 * FRAC_PI_2];
    match law {
        // Table 3 raise: short on (0, π), where sin f > 0 (Eq 27); lower: long there.
        Some((SelectableMode::RaiseApsides, _)) => bang([0.0, PI], false),
        Some((SelectableMode::LowerApsides, _)) => bang([0.0, PI], true),
        // Table 4 advance: short on (π/2, 3π/2), where cos f < 0 (Eq 29); regress: long.
        Some((SelectableMode::AdvancePerigee, _)) => bang(perigee_arc, false),
        Some((SelectableMode::RegressPerigee, _)) => bang(perigee_arc, true),
        Some((SelectableMode::HoldApsides, target)) => force(target, 0),
        Some((SelectableMode::FrozenOrbit, target)) => force(target, 2),
        Some((
            SelectableMode::Idle
            | SelectableMode::Hold
            | SelectableMode::SpinUp
            | SelectableMode::SpinDown
            | SelectableMode::ReelTo,
            _,
        ))
        | None => Schedule::Constant(length_m),
    }
}

/// The time of one full l_min ↔ l_max swing of the scenario's winch, s.
pub fn full_swing_s(s: &Scenario) -> f64 {
    transition_time_s(
        s.tether.length_max_m - s.tether.length_min_m,
        s.winch.rate_max_m_s,
        s.winch.accel_max_m_s2,
    )
}

/// The schedule of the first orbit law the scenario commands (constant initial length
/// otherwise), whether or not the controller accepts it.
pub fn schedule_of(s: &Scenario, params: ValidParams) -> Schedule {
    let law = s
        .telecommands
        .iter()
        .find_map(|tc| tc.mode.map(|m| (m, tc.target.unwrap_or(0.0))));
    schedule_for(s, params, law, s.tether.length_m)
}

/// What schedule the averaged model flies in a span, in words (for the summary).
fn describe(s: &Scenario, schedule: &Schedule, mode: &str) -> String {
    let km = |m: f64| m / 1e3;
    match schedule {
        Schedule::Constant(l) => format!("{mode}: constant length {:.3} km", km(*l)),
        Schedule::BangBang(b) => format!(
            "{mode}: bang-bang {:.3}–{:.3} km with the controller's centred ramps \
             ({:.1} s per full swing of the winch, not instantaneous switching)",
            km(b.short_m),
            km(b.long_m),
            full_swing_s(s)
        ),
        Schedule::Force {
            target_m_s2, power, ..
        } => format!(
            "{mode}: F_r = {target_m_s2:e}·(1 + e cos f)^{power} m/s², length solved at each f"
        ),
    }
}

/// Mean-element rates at one instant (Eqs 27–29).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InitialRates {
    /// ȧ, m/s.
    pub a_m_s: f64,
    /// ė, 1/s.
    pub e_per_s: f64,
    /// ω̇, rad/s.
    pub omega_rad_s: f64,
}

/// A mean-element history predicted by the averaged model.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// (t, elements) samples, the start included.
    pub history: Vec<(f64, MeanElements)>,
    /// The mean-element rates at the start.
    pub initial_rates: InitialRates,
    /// Why it stopped early, if it did (its time on the run's clock).
    pub stopped: Option<MeanElementsError>,
    /// The schedule flown in each span, in words: which modes, which tether schedule
    /// (the controller's ramps or a constant length).
    pub schedules: Vec<String>,
}

/// Steps a long prediction keeps at least (a year: a quarter-day step, 1 460 points).
const HISTORY_STEPS: f64 = 400.0;

/// Propagates the averaged model from `start` for `duration_s` under `schedule`, with a
/// step of a tenth of an orbit for runs up to 400 such steps (so short runs still get a
/// history) and up to a quarter day beyond; a stop is located to a tenth of an orbit.
pub fn predict(
    params: ValidParams,
    schedule: &Schedule,
    start: MeanElements,
    duration_s: f64,
    period_s: f64,
) -> Prediction {
    let r = mean_rates(&params, &start, schedule);
    let initial_rates = InitialRates {
        a_m_s: r.semi_major_axis_m_s,
        e_per_s: r.eccentricity_per_s,
        omega_rad_s: r.arg_perigee_rad_s(start.eccentricity),
    };
    // A tenth of an orbit resolves a short run (and any stop); a long run takes up to a
    // quarter day a step (the rates move by about 1e-3 of themselves over it), keeping
    // at least HISTORY_STEPS points of history.
    let fine = (0.1 * period_s).clamp(1.0, 21_600.0);
    // A whole number of fine steps, so that a stop is located on the fine grid.
    let step = fine
        * (duration_s / HISTORY_STEPS / fine)
            .clamp(1.0, (21_600.0 / fine).max(1.0))
            .floor();
    let propagator = MeanElementPropagator::new(params, schedule, step).locating_stops_within(fine);
    let mut history = vec![(0.0, start)];
    let stopped = propagator
        .propagate(start, duration_s, |t, el| history.push((t, *el)))
        .err();
    // ω comes back from (e cos ω, e sin ω) in (−π, π]: make it continuous from the start,
    // so its slope and its plot are the drift and not a 2π jump.
    for k in 1..history.len() {
        let previous = history[k - 1].1.arg_perigee_rad;
        let step = (history[k].1.arg_perigee_rad - previous + PI).rem_euclid(TAU) - PI;
        history[k].1.arg_perigee_rad = previous + step;
    }
    Prediction {
        history,
        initial_rates,
        stopped,
        schedules: Vec::new(),
    }
}

/// Table 2's averaged rate of the spin angular momentum, m²/s per s, for instantaneous
/// switching between `l_min` and `l_max` (positive: spin-up), at spin momentum `h_s_m2_s`.
///
/// Derivation (first order in l/ρ, fast spin): dh_s/dt = −(3μ/2ρ³)λ1λ2 l² sin 2α (Eq 6).
/// At length l the tether turns at α̇_l = h_s/(λ1λ2 l²) − φ̇ relative to the local
/// vertical, so a quarter spin transfers (3μ/2ρ³)λ1λ2 l²/α̇_l · ∫|sin 2α| dα =
/// (3μ/2ρ³)λ1λ2 l²/α̇_l and lasts (π/2)/α̇_l. Two quarters long with the torque and two
/// short against it make, per spin,
///
///   dh_s/dt = (3μλ1λ2/πρ³) (L²/α̇_L − l²/α̇_l) / (1/α̇_L + 1/α̇_l),
///
/// which for φ̇ ≪ α̇ is (3μλ1λ2/πρ³)(L² − l²), independent of h_s. Here φ̇ is taken as the
/// mean motion and ρ⁻³ as its orbit average a⁻³(1 − e²)^{−3/2}. The φ̇ term matters: at
/// 0.011 rad/s and 10 km the long quarters last 11 % longer than h_s alone says.
pub fn spin_momentum_rate(
    params: &ValidParams,
    a_m: f64,
    e: f64,
    lengths_m: (f64, f64),
    h_s_m2_s: f64,
) -> f64 {
    let red = params.reduced_mass();
    let mu = params.mu_m3_s2();
    let n = (mu / a_m.powi(3)).sqrt();
    let inv_rho3 = 1.0 / (a_m.powi(3) * (1.0 - e * e).powf(1.5));
    let turn_rate = |l: f64| (h_s_m2_s.abs() / (red * l * l) - n).max(f64::MIN_POSITIVE);
    let (short, long) = lengths_m;
    let (ws, wl) = (turn_rate(short), turn_rate(long));
    3.0 * mu * red / PI * inv_rho3 * (long * long / wl - short * short / ws) / (1.0 / wl + 1.0 / ws)
}

/// The averaged model's prediction for a scenario, span by span over the modes the
/// controller actually flew (the flight's timeline), or over the modes the telecommands
/// ask for when there is no flight (`--model averaged`). A refused law therefore gets no
/// prediction: its span is the idle or hold the controller stayed in. It starts from the
/// full run's first orbit mean when there is one (at that window's mid-time), so both
/// curves start together; otherwise from the scenario's initial osculating elements at
/// t = 0.
///
/// # Errors
/// [`ParamError`] when the plant refuses the scenario's parameters.
pub fn of_scenario(s: &Scenario, flight: Option<&Flight>) -> Result<Prediction, ParamError> {
    let params = crate::scenario::plant_params(s)?;
    let (t0, start) = match flight.and_then(|f| f.means.first()) {
        Some(m) => (
            m.t_s,
            MeanElements {
                semi_major_axis_m: m.a_m,
                eccentricity: m.e,
                arg_perigee_rad: m.omega_rad,
            },
        ),
        None => (
            0.0,
            MeanElements {
                semi_major_axis_m: s.perigee_radius_m() / (1.0 - s.orbit.eccentricity),
                eccentricity: s.orbit.eccentricity,
                arg_perigee_rad: s.orbit.argument_of_perigee_rad,
            },
        ),
    };
    let (spans, end_s) = match flight {
        Some(f) => (f.timeline.clone(), f.end_s),
        None => (commanded_timeline(s), s.duration_s),
    };
    let mut out = Prediction {
        history: vec![(t0, start)],
        initial_rates: InitialRates::default(),
        stopped: None,
        schedules: Vec::new(),
    };
    let mut first = true;
    for span in &spans {
        let (from, to) = (span.from_s.max(t0), span.to_s.min(end_s));
        if to <= from {
            continue;
        }
        let Some(&(_, el)) = out.history.last() else {
            break;
        };
        let schedule = span_schedule(s, params, span, flight);
        out.schedules.push(describe(s, &schedule, &span.mode));
        let a = el.semi_major_axis_m;
        let period = TAU * (a * a * a / s.body.mu_m3_s2).sqrt();
        let piece = predict(params, &schedule, el, to - from, period);
        if first {
            out.initial_rates = piece.initial_rates;
            first = false;
        }
        out.history
            .extend(piece.history.iter().skip(1).map(|(t, el)| (t + from, *el)));
        if let Some(stop) = piece.stopped {
            out.stopped = Some(stop.delayed_by(from));
            break;
        }
    }
    Ok(out)
}

/// The modes a scenario's telecommands ask for, as a timeline (no controller decided:
/// used by `--model averaged`).
fn commanded_timeline(s: &Scenario) -> Vec<ModeSpan> {
    let mut spans = vec![ModeSpan {
        mode: "idle".to_owned(),
        from_s: 0.0,
        to_s: s.duration_s,
        entered_by: "boot".to_owned(),
    }];
    for tc in &s.telecommands {
        let mode = match (tc.command, tc.mode) {
            (TelecommandKind::Abort, _) | (TelecommandKind::Select, None) => "hold".to_owned(),
            (TelecommandKind::Select, Some(m)) => maneuver_name(m),
        };
        if let Some(last) = spans.last_mut() {
            last.to_s = tc.at_s;
        }
        spans.push(ModeSpan {
            mode,
            from_s: tc.at_s,
            to_s: s.duration_s,
            entered_by: "telecommand".to_owned(),
        });
    }
    spans.retain(|sp| sp.to_s > sp.from_s);
    spans
}

/// The scenario name of a maneuver (`raise-apsides`, …), as the scenario file spells it.
pub fn maneuver_name(m: SelectableMode) -> String {
    serde_json::to_value(m)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

/// The maneuver a mode name stands for (`None` for idle, hold and safe).
fn maneuver_of(mode: &str) -> Option<SelectableMode> {
    use serde::de::IntoDeserializer;
    let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
        mode.into_deserializer();
    SelectableMode::deserialize(de).ok()
}

/// The schedule of one span: the law's, with the target of the telecommand that engaged
/// it; or the length held (the last sampled length of the span).
fn span_schedule(
    s: &Scenario,
    params: ValidParams,
    span: &ModeSpan,
    flight: Option<&Flight>,
) -> Schedule {
    let law = maneuver_of(&span.mode).map(|m| {
        let target = s
            .telecommands
            .iter()
            .rfind(|tc| tc.mode == Some(m) && tc.at_s <= span.from_s + 1.0)
            .and_then(|tc| tc.target)
            .unwrap_or(0.0);
        (m, target)
    });
    let held = flight
        .and_then(|f| {
            f.rows
                .iter()
                .rfind(|r| (span.from_s..=span.to_s).contains(&r.t_s))
        })
        .map_or(s.tether.length_m, |r| r.length_m);
    schedule_for(s, params, law, held)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn schedule(long_between: bool, ramp: f64) -> BangBang {
        BangBang::new(
            [FRAC_PI_2, 3.0 * FRAC_PI_2],
            long_between,
            (1.0, 2.0),
            [ramp, ramp],
        )
    }

    /// Table 4's advancing schedule is long around perigee, short around apogee; the
    /// regressing one the reverse.
    #[test]
    fn perigee_schedule_is_long_around_perigee_when_advancing() {
        let s = schedule(false, 0.0);
        assert!((s.length_at(0.1) - 2.0).abs() < 1e-12);
        assert!((s.length_at(PI) - 1.0).abs() < 1e-12);
        assert!((schedule(true, 0.0).length_at(0.1) - 1.0).abs() < 1e-12);
    }

    /// A ramp is centred on its switch: halfway there, continuous at its ends.
    #[test]
    fn ramps_are_centred_on_the_switch() {
        let s = schedule(false, 0.4);
        assert!((s.length_at(FRAC_PI_2) - 1.5).abs() < 1e-12);
        assert!((s.length_at(FRAC_PI_2 - 0.2 + 1e-9) - 2.0).abs() < 1e-6);
        assert!((s.length_at(FRAC_PI_2 + 0.2 - 1e-9) - 1.0).abs() < 1e-6);
        assert!((s.length_at(3.0 * FRAC_PI_2) - 1.5).abs() < 1e-12);
    }

    /// The root finder for l gives the length a 200-step bisection gives, to 1e-15
    /// relative (measured 4.1e-16 worst over these cases), at both ends of the tether
    /// ranges of the built-ins and in between, from perigee to apogee, and clips to the
    /// range outside it. Catches a search that stops early (two steps leave 1e-8).
    #[test]
    fn force_length_matches_bisection() {
        let params = ValidParams::earth();
        let bisect = |rho: f64, force: f64, (mut lo, mut hi): (f64, f64)| {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if perturbation_force(&params, rho, mid) > force {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let mut worst: f64 = 0.0;
        for range in [(4e3, 10e3), (20e3, 180e3), (1e3, 20e3)] {
            for rho in [6.7e6, 7.0e6, 7.3e6] {
                let (f_short, f_long) = (
                    perturbation_force(&params, rho, range.0),
                    perturbation_force(&params, rho, range.1),
                );
                for k in 1..40 {
                    let force = f_short + (f_long - f_short) * f64::from(k) / 40.0;
                    let l = length_for_force(&params, rho, force, range);
                    let reference = bisect(rho, force, range);
                    worst = worst.max((l - reference).abs() / reference);
                }
                // Outside the range the ends are returned exactly (the clip).
                let clipped = [
                    length_for_force(&params, rho, f_short * 0.5, range),
                    length_for_force(&params, rho, f_long * 2.0, range),
                ];
                assert!(clipped[0].to_bits() == range.0.to_bits(), "{clipped:?}");
                assert!(clipped[1].to_bits() == range.1.to_bits(), "{clipped:?}");
            }
        }
        assert!(worst < 1e-15, "worst relative difference {worst:e}");
    }

    /// A long prediction (30 days: steps of 11 tenth-orbits) ends where a propagation
    /// at a tenth of an orbit a step ends, to 1e-11 relative in a and e and 5e-10 rad in ω
    /// for every built-in's schedule (a year at quarter-day steps, measured with
    /// `examples/averaged_year.rs`, agrees to 2.2e-8 in e and 5e-9 in ω). Measured over
    /// 30 days: 4.2e-12 in e and 1.9e-10 rad in ω (advance-perigee). Catches a step too
    /// long for the rates (10-day steps are off by 1.4e-5 in raise-apsides' e).
    #[test]
    fn long_steps_follow_the_fine_propagation() {
        for (name, _) in crate::scenario::BUILTIN {
            let s = crate::scenario::builtin(name).expect("built-in");
            let params = crate::scenario::plant_params(&s).expect("params");
            let schedule = schedule_of(&s, params);
            let start = MeanElements {
                semi_major_axis_m: s.perigee_radius_m() / (1.0 - s.orbit.eccentricity),
                eccentricity: s.orbit.eccentricity,
                arg_perigee_rad: s.orbit.argument_of_perigee_rad,
            };
            let a = start.semi_major_axis_m;
            let period = TAU * (a * a * a / s.body.mu_m3_s2).sqrt();
            let duration = 30.0 * 86_400.0;
            let long = predict(params, &schedule, start, duration, period);
            let fine = MeanElementPropagator::new(params, &schedule, 0.1 * period);
            let mut reference = vec![(0.0, start)];
            let stopped = fine
                .propagate(start, duration, |t, el| reference.push((t, *el)))
                .err();
            let stop_s = |e: Option<MeanElementsError>| e.map_or(-1.0, |e| e.t_s());
            let (stop_long, stop_fine) = (stop_s(long.stopped), stop_s(stopped));
            assert!(
                (stop_long - stop_fine).abs() < 1e-6,
                "{name}: stops at {stop_long} and {stop_fine}"
            );
            let (t_long, end) = *long.history.last().expect("history");
            let (t_ref, want) = *reference.last().expect("reference");
            assert!((t_long - t_ref).abs() < 1e-6, "{name}: {t_long} vs {t_ref}");
            let rel = |x: f64, y: f64| ((x - y) / y).abs();
            let omega = (end.arg_perigee_rad - want.arg_perigee_rad + PI).rem_euclid(TAU) - PI;
            assert!(
                rel(end.semi_major_axis_m, want.semi_major_axis_m) < 1e-11
                    && rel(end.eccentricity, want.eccentricity) < 1e-11
                    && omega.abs() < 5e-10,
                "{name}: {end:?} vs {want:?}"
            );
        }
    }
}
