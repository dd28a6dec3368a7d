//! Table 3: raise or lower the semi-major axis a (and with it e) by switching the tether
//! length at f = 0 and f = π.
//!
//! Summary: the averaged force F_r (Eq 22) is negative and grows in magnitude with l
//! (≈ −3μλ₁λ₂l²/(4ρ⁴)). By Eq 27, ȧ_avg ∝ ∫ sin f · F_r/(1 + e cos f)² df: to raise a, make
//! F_r least negative (short tether) where sin f > 0, f ∈ (0, π), and most negative (long)
//! where sin f < 0. So raise: at f = 0 l_max → l_min, at f = π l_min → l_max — exactly the
//! paper's Table 3 \[ȧ\]max rows; lower is the reverse (\[ȧ\]min). Eq 28 has the same
//! integral, so e rises with a; a radial force keeps p = a(1 − e²), so raising a lowers
//! the perigee r_p = p/(1 + e). The perigee floor is checked every tick one orbit ahead:
//! raising stops when r_p would cross the floor within the next orbit.
//!
//! Perigee drop per orbit: with the quadrupole F_r = −(3μλ₁λ₂/4)l²(1 + e cos f)⁴/p⁴ and
//! the ideal schedule, Eq 28's integral is (3μλ₁λ₂/4)(2 + 2e²/3)(l_max² − l_min²)/p⁴
//! (∫₀^π sin f (1 + e cos f)² df = 2 + 2e²/3), so ė_avg is that times (1 − e²)²/(2πna)
//! and, with p fixed, Δr_p = p/(1 + e)²·ė_avg·2π/n per orbit, scaled by the expected
//! efficiency. About 4 m per orbit for 4–10 km at 7 200 km, e = 0.05; the n ≥ 2 terms
//! add less than 1 % at l/ρ ≤ 0.1.
//!
//! Finite winch: the schedule is evaluated at f + ḟ·t_tr/2 (centred transitions); the
//! expected efficiency uses the ramp width ḟ_max·t_tr (perigee rate, the worst case) and
//! p = 2 (`switching.rs`).
//!
//! Assumptions and limitations: averaged model (|α̇| ≫ |ḟ|, checked by the controller);
//! lowering needs e ≥ `eccentricity_min` (at e → 0 the switching points lose meaning
//! and e cannot fall further).

use super::switching::{lookahead_phase_rad, ramp_efficiency, transition_time_s};
use super::{LawInputs, LawOutput, LawResult, Sense, extreme};
use crate::mode::StopReason;

/// Full-swing transition time and the orbit laws' expected efficiency (p = 2, ramp width
/// ḟ_max·t_tr). Shared by Tables 3 and 4.
pub fn orbit_law_plan(inputs: &LawInputs<'_>) -> (f32, f32) {
    let c = inputs.cfg.config();
    let t = transition_time_s(
        inputs.cfg.swing_m(),
        c.winch_rate_max_m_s,
        c.winch_accel_max_m_s2,
    );
    let width = inputs.orbit.max_true_anomaly_rate_rad_s() * t;
    (t, ramp_efficiency(width, 2, c.tether_min_m, c.tether_max_m))
}

/// Perigee altitude above the body radius, m.
pub fn perigee_altitude_m(inputs: &LawInputs<'_>) -> f32 {
    inputs.orbit.perigee_radius_m() - inputs.cfg.config().body_radius_m
}

/// Predicted perigee-radius drop over one orbit while raising, m (module doc).
pub fn perigee_drop_per_orbit_m(inputs: &LawInputs<'_>, efficiency: f32) -> f32 {
    let c = inputs.cfg.config();
    let o = &inputs.orbit;
    let (a, e) = (o.semi_major_axis_m, o.eccentricity);
    let p = o.semi_latus_rectum_m();
    let one_e2 = 1.0 - e * e;
    let lambdas = c.lambda1 * inputs.cfg.lambda2();
    let swing2 = c.tether_max_m * c.tether_max_m - c.tether_min_m * c.tether_min_m;
    // ė·2π/n with μ cancelled: (1 − e²)²a²/μ · μ·0.75λ₁λ₂(2 + 2e²/3)Δl²/p⁴ … over p/(1 + e)².
    let de_per_orbit =
        one_e2 * one_e2 * (a / p) * (a / p) * 0.75 * lambdas * (2.0 + 2.0 * e * e / 3.0) * swing2
            / (p * p);
    efficiency * p * de_per_orbit / ((1.0 + e) * (1.0 + e))
}

/// Table 3 this tick.
///
/// # Errors
/// [`StopReason::PerigeeFloor`] when raising would take perigee below the floor within
/// an orbit;
/// [`StopReason::WinchTooSlow`] when the efficiency is below `efficiency_min`;
/// [`StopReason::ForceOutOfRange`] when lowering a near-circular orbit. (The averaging
/// check |α̇| ≫ |ḟ|, common to all orbit laws, is made by the safety checks.)
pub fn fly(sense: Sense, inputs: &LawInputs<'_>) -> LawResult {
    let c = inputs.cfg.config();
    let (t, efficiency) = orbit_law_plan(inputs);
    let margin = perigee_drop_per_orbit_m(inputs, efficiency);
    match sense {
        Sense::Increase if !(perigee_altitude_m(inputs) - margin > c.perigee_floor_altitude_m) => {
            return Err(StopReason::PerigeeFloor);
        }
        Sense::Decrease if inputs.orbit.eccentricity < c.eccentricity_min => {
            return Err(StopReason::ForceOutOfRange);
        }
        Sense::Increase | Sense::Decrease => {}
    }
    if !(efficiency >= c.efficiency_min) {
        return Err(StopReason::WinchTooSlow);
    }
    let f = lookahead_phase_rad(
        inputs.orbit.true_anomaly_rad,
        inputs.orbit.true_anomaly_rate_rad_s,
        t,
    );
    let short = (libm::sinf(f) > 0.0) == (sense == Sense::Increase);
    Ok(LawOutput {
        target_length_m: extreme(inputs.cfg, !short),
        efficiency,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::tests_support::{inputs_at, with};

    /// The one-orbit perigee drop agrees with Eq 28 integrated numerically with the full
    /// series force (f64, 4000-point midpoint rule, ideal schedule) to 1e-4: at
    /// l/ρ ≤ 1.4e-3 the n ≥ 2 terms are ~1e-6 relative, f32 rounding ~1e-6, and the
    /// midpoint rule is exact to ~1e-7 for this smooth piecewise integrand (measured
    /// 6e-7).
    #[test]
    fn perigee_drop_matches_eq28() {
        with(|cfg, tidal| {
            let inputs = inputs_at(cfg, tidal, 0.0, 0.05);
            let (a, e) = (7.0e6f64, 0.05f64);
            let p = a * (1.0 - e * e);
            let mu = 3.986_004_418e14f64;
            let n = (mu / a.powi(3)).sqrt();
            let pts = 4000;
            let mut integral = 0.0f64;
            for j in 0..pts {
                let f = (j as f64 + 0.5) * core::f64::consts::TAU / pts as f64;
                let l = if f.sin() > 0.0 { 4_000.0 } else { 10_000.0 };
                let rho = p / (1.0 + e * f.cos());
                let fr = f64::from(tidal.radial_force_m_s2(rho as f32, l));
                integral += f.sin() * fr / (1.0 + e * f.cos()).powi(2) * core::f64::consts::TAU
                    / pts as f64;
            }
            let edot = (1.0 - e * e).powi(2) / (2.0 * core::f64::consts::PI * n * a) * integral;
            let want = p / (1.0 + e).powi(2) * edot * core::f64::consts::TAU / n;
            let got = f64::from(perigee_drop_per_orbit_m(&inputs, 1.0));
            assert!(((got - want) / want).abs() < 1e-4, "{got} vs {want}");
        });
    }

    /// Raise: short on (0, π), long on (π, 2π); lower: the reverse. Checked against the
    /// sign of Eq 27's integrand: with F_r(l) from the series, the chosen length gives a
    /// larger sin f·F_r than the other extreme at every sampled f (36 points).
    #[test]
    fn raise_and_lower_follow_eq27() {
        with(|cfg, tidal| {
            for k in 0..36 {
                let f = (k as f32 + 0.5) * core::f32::consts::TAU / 36.0;
                let inputs = inputs_at(cfg, tidal, f, 0.01);
                let raise = fly(Sense::Increase, &inputs).unwrap();
                let lower = fly(Sense::Decrease, &inputs).unwrap();
                let rho = inputs.orbit.radius_m;
                let integrand = |l: f32| libm::sinf(f) * tidal.radial_force_m_s2(rho, l);
                let other = |l: f32| if l == 4_000.0 { 10_000.0 } else { 4_000.0 };
                // Near the switching points the look-ahead may already have switched.
                let ahead = crate::math::wrap_pi(f).abs();
                if ahead > 0.2 && (ahead - core::f32::consts::PI).abs() > 0.2 {
                    let l = raise.target_length_m;
                    assert!(integrand(l) > integrand(other(l)), "raise at f={f}");
                    let l = lower.target_length_m;
                    assert!(integrand(l) < integrand(other(l)), "lower at f={f}");
                }
                assert!(raise.efficiency > 0.9 && raise.efficiency <= 1.0);
            }
        });
    }

    /// Raising stops one orbit's perigee drop above the floor; lowering refuses a
    /// circular orbit.
    #[test]
    fn raise_refused_at_perigee_floor_lower_refused_circular() {
        with(|cfg, tidal| {
            let mut inputs = inputs_at(cfg, tidal, 1.0, 0.01);
            let drop = perigee_drop_per_orbit_m(&inputs, 1.0);
            assert!(drop > 1.0 && drop < 20.0, "drop {drop} m");
            let at_floor = |extra: f32| (6_371_000.0 + 300_000.0 + extra) / 0.99;
            inputs.orbit.semi_major_axis_m = at_floor(0.0);
            assert_eq!(fly(Sense::Increase, &inputs), Err(StopReason::PerigeeFloor));
            inputs.orbit.semi_major_axis_m = at_floor(0.5 * drop);
            assert_eq!(fly(Sense::Increase, &inputs), Err(StopReason::PerigeeFloor));
            inputs.orbit.semi_major_axis_m = at_floor(2.0 * drop + 2.0);
            assert!(fly(Sense::Increase, &inputs).is_ok());
            let circular = inputs_at(cfg, tidal, 1.0, 0.0);
            assert_eq!(
                fly(Sense::Decrease, &circular),
                Err(StopReason::ForceOutOfRange)
            );
        });
    }
}
