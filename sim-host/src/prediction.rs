//! The averaged model's prediction beside a closed-loop run (`--model averaged|both`).
//!
//! Each orbit law flies, in the averaged model's idealisation, a tether-length schedule
//! l(f) with instantaneous switches: Table 3 switches at f = 0, π; Table 4 at f = π/2,
//! 3π/2; Section V.B holds F_r constant (l solved from F_r at ρ(f)) or sets
//! F_r = A(1 + e cos f)². The mean-element rates of Eqs 27–29 under that schedule, and
//! the mean elements propagated with them, are the prediction the full model is compared
//! with. The spin laws change no mean element to first order (their effect averages out
//! over the fast spin); with them, and in idle or hold, the schedule is the constant
//! initial length.

use crate::ValidParams;
use crate::mean_elements::{
    Apsides, ApsidesSchedule, LengthSchedule, MeanElementPropagator, MeanElements,
    MeanElementsError, mean_rates,
};
use crate::scenario::{Maneuver, Scenario};
use crate::tidal::perturbation_force;
use std::f64::consts::{FRAC_PI_2, PI};

/// Switch anomalies of Table 4.
const PERIGEE_SWITCHES: [f64; 2] = [FRAC_PI_2, 3.0 * FRAC_PI_2];

/// The ideal l(f) of the law a scenario flies.
#[derive(Debug, Clone, Copy)]
pub enum Schedule {
    /// A fixed length, m.
    Constant(f64),
    /// Table 3.
    Apsides(ApsidesSchedule),
    /// Table 4: long on (−π/2, π/2) to advance ω (short to regress).
    Perigee {
        /// Shortest length, m.
        short_m: f64,
        /// Longest length, m.
        long_m: f64,
        /// Advance (true) or regress.
        advance: bool,
    },
    /// Section V.B: F_r = target·(1 + e cos f)^power, l from F_r at ρ = p/(1 + e cos f),
    /// clipped to [l_min, l_max].
    Force {
        /// Plant parameters (for F_r).
        params: ValidParams,
        /// F_r (power 0) or A (power 2), m/s².
        target_m_s2: f64,
        /// 0: constant F_r; 2: frozen orbit.
        power: i32,
        /// Semi-latus rectum, m, and eccentricity of the orbit the schedule is built for.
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
            Self::Apsides(s) => s.length_m(f),
            Self::Perigee {
                short_m,
                long_m,
                advance,
            } => {
                let near_perigee = !(FRAC_PI_2..3.0 * FRAC_PI_2).contains(&f);
                if near_perigee == advance {
                    long_m
                } else {
                    short_m
                }
            }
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
            Self::Apsides(s) => s.switches_rad(),
            Self::Perigee { .. } => &PERIGEE_SWITCHES,
            Self::Constant(_) | Self::Force { .. } => &[],
        }
    }
}

/// l in `range` with F_r(ρ, l) = `force` (F_r is monotonic in l: bisection, 60 halvings).
fn length_for_force(params: &ValidParams, rho: f64, force: f64, range: (f64, f64)) -> f64 {
    let (mut lo, mut hi) = range;
    if force >= perturbation_force(params, rho, lo) {
        return lo;
    }
    if force <= perturbation_force(params, rho, hi) {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if perturbation_force(params, rho, mid) > force {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// The schedule of the first orbit law the scenario engages (constant length otherwise).
pub fn schedule_of(s: &Scenario, params: ValidParams) -> Schedule {
    let t = &s.tether;
    let (short, long) = (t.length_min_m, t.length_max_m);
    let e = s.orbit.eccentricity;
    let p = s.perigee_radius_m() * (1.0 + e);
    let law = s
        .telecommands
        .iter()
        .find_map(|tc| tc.mode.map(|m| (m, tc.target.unwrap_or(0.0))));
    let apsides = |direction| {
        Schedule::Apsides(ApsidesSchedule {
            length_min_m: short,
            length_max_m: long,
            direction,
        })
    };
    let force = |target_m_s2, power| Schedule::Force {
        params,
        target_m_s2,
        power,
        p_m: p,
        e,
        range_m: (short, long),
    };
    match law {
        Some((Maneuver::RaiseApsides, _)) => apsides(Apsides::Raise),
        Some((Maneuver::LowerApsides, _)) => apsides(Apsides::Lower),
        Some((Maneuver::AdvancePerigee, _)) => Schedule::Perigee {
            short_m: short,
            long_m: long,
            advance: true,
        },
        Some((Maneuver::RegressPerigee, _)) => Schedule::Perigee {
            short_m: short,
            long_m: long,
            advance: false,
        },
        Some((Maneuver::HoldApsides, target)) => force(target, 0),
        Some((Maneuver::FrozenOrbit, target)) => force(target, 2),
        Some((Maneuver::Idle | Maneuver::Hold | Maneuver::SpinUp | Maneuver::SpinDown, _))
        | None => Schedule::Constant(t.length_m),
    }
}

/// A mean-element history predicted by the averaged model.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// (t, elements) samples, the start included.
    pub history: Vec<(f64, MeanElements)>,
    /// Rates at the start: ȧ m/s, ė 1/s, ω̇ rad/s.
    pub initial_rates: (f64, f64, f64),
    /// Why it stopped early, if it did.
    pub stopped: Option<MeanElementsError>,
}

/// Propagates the averaged model from `start` for `duration_s` under `schedule`, with a
/// step of a tenth of an orbit at most (so short runs still get a history).
pub fn predict(
    params: ValidParams,
    schedule: &Schedule,
    start: MeanElements,
    duration_s: f64,
    period_s: f64,
) -> Prediction {
    let r = mean_rates(&params, &start, schedule);
    let initial_rates = (
        r.semi_major_axis_m_s,
        r.eccentricity_per_s,
        r.arg_perigee_rad_s(start.eccentricity),
    );
    let step = (0.1 * period_s).clamp(1.0, 21_600.0);
    let propagator = MeanElementPropagator::new(params, schedule, step);
    let mut history = vec![(0.0, start)];
    let stopped = propagator
        .propagate(start, duration_s, |t, el| history.push((t, *el)))
        .err();
    Prediction {
        history,
        initial_rates,
        stopped,
    }
}

/// Table 2's averaged rate of the spin angular momentum, m²/s per s, for instantaneous
/// switching between `l_min` and `l_max` (positive: spin-up).
///
/// Derivation (first order in l/ρ, fast spin): dh_s/dt = −(3μ/2ρ³)λ1λ2 l² sin 2α (Eq 6).
/// Per unit spin angle dt = dα/α̇ with α̇ ≈ h_s/(λ1λ2 l²), so one quarter at length l
/// transfers (3μ/2ρ³)(λ1λ2)² l⁴/h_s ∫|sin 2α| dα = (3μ/2ρ³)(λ1λ2)² l⁴/h_s and lasts
/// (π/2)λ1λ2 l²/h_s. Two quarters long with the torque, two short against it, per spin:
/// Δh_s = (3μ/ρ³)(λ1λ2)²(L⁴ − l⁴)/h_s over a spin of π λ1λ2 (L² + l²)/h_s, hence
///
///   dh_s/dt = (3μ λ1λ2 / π ρ³)(L² − l²),
///
/// independent of h_s itself; averaged over the orbit ⟨ρ⁻³⟩ = a⁻³(1 − e²)^{−3/2}.
pub fn spin_momentum_rate(
    params: &ValidParams,
    a_m: f64,
    e: f64,
    l_min_m: f64,
    l_max_m: f64,
) -> f64 {
    let inv_rho3 = 1.0 / (a_m.powi(3) * (1.0 - e * e).powf(1.5));
    3.0 * params.mu_m3_s2() * params.reduced_mass() / PI
        * inv_rho3
        * (l_max_m.powi(2) - l_min_m.powi(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 4's schedule is long around perigee to advance ω, short around it to regress.
    #[test]
    fn perigee_schedule_is_long_around_perigee_when_advancing() {
        let s = Schedule::Perigee {
            short_m: 1.0,
            long_m: 2.0,
            advance: true,
        };
        assert!((s.length_m(0.1) - 2.0).abs() < 1e-12);
        assert!((s.length_m(PI) - 1.0).abs() < 1e-12);
        let r = Schedule::Perigee {
            short_m: 1.0,
            long_m: 2.0,
            advance: false,
        };
        assert!((r.length_m(0.1) - 1.0).abs() < 1e-12);
    }
}
