//! Table 3: raise or lower the semi-major axis a (and with it e) by switching the tether
//! length at f = 0 and f = π.
//!
//! Summary: the averaged force F_r (Eq 22) is negative and grows in magnitude with l
//! (≈ −3μλ₁λ₂l²/(4ρ⁴)). By Eq 27, ȧ_avg ∝ ∫ sin f · F_r/(1 + e cos f)² df: to raise a, make
//! F_r least negative (short tether) where sin f > 0, f ∈ (0, π), and most negative (long)
//! where sin f < 0. So raise: at f = 0 l_max → l_min, at f = π l_min → l_max — exactly the
//! paper's Table 3 \[ȧ\]max rows; lower is the reverse (\[ȧ\]min). Eq 28 has the same
//! integral, so e rises with a; a radial force keeps p = a(1 − e²), so raising a lowers
//! the perigee r_p = p/(1 + e).
//!
//! Perigee floor with look-ahead: the uplinked orbit is hours old between updates, and
//! the perigee keeps falling meanwhile, so the check predicts it:
//! r̂_p = r_p(epoch) − ṙ_max·(t − t_epoch + T), with T = 2π/n one orbit ahead, and
//! raising stops (or is refused) when r̂_p is at the floor. The work is one closed form:
//! no loop depends on the age.
//!
//! The bound ṙ_max: r_p = a(1 − e), so by Eqs 27–28
//! ṙ_p = (1 − e)ȧ_avg − aė_avg = −(1 − e²)(1 − e)²/(2πn)·I, I = ∫₀^{2π} sin f·F_r/(1 + e cos f)² df
//! (the same as −p/(1 + e)²·ė_avg: p = a(1 − e²) is constant under a radial force).
//! With the quadrupole F_r = −(3μλ₁λ₂/4)l²(1 + e cos f)⁴/p⁴ (Eq 22 to first order in l/ρ),
//! I = (3μλ₁λ₂/4p⁴)∫ −sin f·l(f)²(1 + e cos f)² df, which over all schedules with
//! l ∈ [l_min, l_max] is largest for the ideal raising schedule (l_min where sin f > 0,
//! l_max where sin f < 0): I_max = (3μλ₁λ₂/4p⁴)(l_max² − l_min²)(2 + 2e²/3), since
//! ∫₀^π sin f (1 + e cos f)² df = 2 + 2e²/3. So
//! ṙ_max = (1 − e²)(1 − e)²/(2πn)·(3μλ₁λ₂/4)(l_max² − l_min²)(2 + 2e²/3)/p⁴
//! bounds the mean perigee fall of any flight in this tether range (a finite winch only
//! lowers it: efficiency ≤ 1). About 4 m per orbit for 4–10 km at 7 200 km, e = 0.05,
//! and 1 km/h for 20–180 km at 7 000 km, e = 0.024. The n ≥ 2 terms of the series force
//! (Eqs 9, 22) raise the fall by a relative ~c(l/ρ)² that the quadrupole misses (measured
//! c ≈ 0.25: 1.8e-4 at 180 km on 6 900 km): ṙ_max is multiplied by 1 + (l_max/r_p)², which
//! covers four times that and keeps it a bound. The one-orbit term T also covers the osculating perigee's
//! swing about its mean within an orbit, which is at most the fall of half an orbit at
//! l_max alone, (l_max²/(l_max² − l_min²))·T/2·ṙ_max ≤ T·ṙ_max unless l_min > l_max/√2.
//!
//! Finite winch: the schedule is evaluated at f + ḟ·t_tr/2 (centred transitions); the
//! expected efficiency uses the ramp width ḟ_max·t_tr (perigee rate, the worst case) and
//! p = 2 (`switching.rs`).
//!
//! I/O: in, [`LawInputs`](crate::law::LawInputs): the orbit state (true anomaly and its
//! rate, radius, a, e, mean motion, perigee radius) and the age of the orbit knowledge;
//! out, a [`LawOutput`](crate::law::LawOutput) (l_max or l_min, and the expected
//! efficiency) or the [`StopReason`](crate::mode::StopReason) that refuses or stops the
//! law (`PerigeeFloor` while raising, `ForceOutOfRange` when lowering a near-circular
//! orbit, `WinchTooSlow`).
//!
//! Parameters: `tether_min_m`, `tether_max_m`, `winch_rate_max_m_s`,
//! `winch_accel_max_m_s2`, `efficiency_min`, `eccentricity_min`,
//! `perigee_floor_altitude_m`, `body_radius_m`; μ and λ1 from the configuration.
//!
//! Assumptions and limitations: averaged model (|α̇| ≫ |ḟ|, checked by the controller);
//! lowering needs e ≥ `eccentricity_min` (at e → 0 the switching points lose meaning
//! and e cannot fall further).

use super::switching::{lookahead_phase_rad, ramp_efficiency};
use super::{LawInputs, LawOutput, LawResult, Sense, extreme};
use crate::mode::StopReason;

/// Full-swing transition time and the orbit laws' expected efficiency (p = 2, ramp width
/// ḟ_max·t_tr). Shared by Tables 3 and 4.
pub fn orbit_law_plan(inputs: &LawInputs<'_>) -> (f32, f32) {
    let c = inputs.cfg.config();
    let t = inputs.cfg.swing_transition_s();
    let width = inputs.orbit.max_true_anomaly_rate_rad_s() * t;
    (t, ramp_efficiency(width, 2, c.tether_min_m, c.tether_max_m))
}

/// Perigee altitude above the body radius, m.
pub fn perigee_altitude_m(inputs: &LawInputs<'_>) -> f32 {
    inputs.orbit.perigee_radius_m() - inputs.cfg.config().body_radius_m
}

/// The bound ṙ_max on the mean perigee fall rate in this tether range, m/s (module
/// doc, Eqs 27–28 with the quadrupole F_r, times 1 + (l_max/r_p)² for the series terms).
/// Non-finite intermediates give +∞ (the floor check then refuses).
pub fn perigee_fall_rate_bound_m_s(inputs: &LawInputs<'_>) -> f32 {
    let c = inputs.cfg.config();
    let o = &inputs.orbit;
    let e = o.eccentricity;
    let p = o.semi_latus_rectum_m();
    let n = mean_motion_rad_s(inputs);
    let lambdas = c.lambda1 * inputs.cfg.lambda2();
    let swing2 = c.tether_max_m * c.tether_max_m - c.tether_min_m * c.tether_min_m;
    let shape = (1.0 - e * e) * (1.0 - e) * (1.0 - e) * (2.0 + 2.0 * e * e / 3.0);
    let reach = c.tether_max_m / o.perigee_radius_m();
    let series = 1.0 + reach * reach;
    // μ/p² and 1/(n p²) kept apart so that no intermediate leaves the f32 range.
    let rate = series * shape / core::f32::consts::TAU
        * 0.75
        * lambdas
        * swing2
        * (inputs.cfg.mu_f32() / (p * p))
        / (n * p * p);
    if rate.is_finite() {
        rate
    } else {
        f32::INFINITY
    }
}

/// Mean motion n = √(μ/a³), rad/s (the orbit's, computed once per update).
fn mean_motion_rad_s(inputs: &LawInputs<'_>) -> f32 {
    inputs.orbit.mean_motion_rad_s
}

/// Perigee altitude predicted one orbit ahead of now from the orbit of age
/// `orbit_age_s`: r_p(epoch) − ṙ_max·(age + 2π/n) − body radius, m (module doc).
pub fn predicted_perigee_altitude_m(inputs: &LawInputs<'_>) -> f32 {
    let ahead_s = inputs.orbit_age_s.max(0.0) + core::f32::consts::TAU / mean_motion_rad_s(inputs);
    perigee_altitude_m(inputs) - perigee_fall_rate_bound_m_s(inputs) * ahead_s
}

/// Table 3 this tick.
///
/// # Errors
/// [`StopReason::PerigeeFloor`] when the perigee predicted one orbit ahead of now
/// ([`predicted_perigee_altitude_m`]) is at or below the floor while raising;
/// [`StopReason::WinchTooSlow`] when the efficiency is below `efficiency_min`;
/// [`StopReason::ForceOutOfRange`] when lowering a near-circular orbit. (The averaging
/// check |α̇| ≫ |ḟ|, common to all orbit laws, is made by the safety checks.)
pub fn fly(sense: Sense, inputs: &LawInputs<'_>) -> LawResult {
    let c = inputs.cfg.config();
    let (t, efficiency) = orbit_law_plan(inputs);
    match sense {
        Sense::Increase if !(predicted_perigee_altitude_m(inputs) > c.perigee_floor_altitude_m) => {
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
    let short = crate::math::sin_is_positive(f) == (sense == Sense::Increase);
    Ok(LawOutput {
        target_length_m: extreme(inputs.cfg, !short),
        efficiency,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::tests_support::{inputs_at, with};
    use std::{boxed::Box, vec::Vec};

    use crate::config::{Config, ValidConfig};
    use crate::tidal::TidalModel;

    /// Mean perigee rate ṙ_p = (1 − e)ȧ_avg − aė_avg from Eqs 27 and 28 in f64 for the
    /// schedule l(f), with the series force of `tidal.rs` (Eqs 9, 22), by a 4000-point
    /// midpoint rule over f; also returns −p/(1 + e)²·ė_avg, the same rate at constant p.
    fn perigee_rate_eq27_28(
        tidal: &TidalModel,
        a: f64,
        e: f64,
        schedule: impl Fn(f64) -> f64,
    ) -> (f64, f64) {
        let p = a * (1.0 - e * e);
        let n = (3.986_004_418e14f64 / a.powi(3)).sqrt();
        let pts = 4000;
        let step = core::f64::consts::TAU / f64::from(pts);
        let mut integral = 0.0f64;
        for j in 0..pts {
            let f = (f64::from(j) + 0.5) * step;
            let rho = p / (1.0 + e * f.cos());
            let fr = f64::from(tidal.radial_force_m_s2(rho as f32, schedule(f) as f32));
            integral += f.sin() * fr / (1.0 + e * f.cos()).powi(2) * step;
        }
        let pi = core::f64::consts::PI;
        let a_dot = e * (1.0 - e * e) / (pi * n) * integral;
        let e_dot = (1.0 - e * e).powi(2) / (2.0 * pi * n * a) * integral;
        (
            (1.0 - e) * a_dot - a * e_dot,
            -p / (1.0 + e).powi(2) * e_dot,
        )
    }

    /// Schedules in [l_min, l_max]: the ideal raising one, it switched 0.3 rad late and
    /// 0.5 rad early, constant mid length, the lowering one, and 64 sectors of
    /// pseudo-random lengths (fixed LCG).
    fn schedules(l_min: f64, l_max: f64) -> Vec<Box<dyn Fn(f64) -> f64>> {
        let bang = move |shift: f64| {
            move |f: f64| {
                if (f - shift).sin() > 0.0 {
                    l_min
                } else {
                    l_max
                }
            }
        };
        let mut seed = 12_345u64;
        let sectors: Vec<f64> = (0..64)
            .map(|_| {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                l_min + (l_max - l_min) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
            })
            .collect();
        vec![
            Box::new(bang(0.0)),
            Box::new(bang(0.3)),
            Box::new(bang(-0.5)),
            Box::new(move |_| 0.5 * (l_min + l_max)),
            Box::new(bang(core::f64::consts::PI)),
            Box::new(move |f: f64| sectors[(f / core::f64::consts::TAU * 64.0) as usize % 64]),
        ]
    }

    fn long_tether() -> ValidConfig {
        Config {
            tether_min_m: 20_000.0,
            tether_max_m: 180_000.0,
            winch_rate_max_m_s: 1_000.0,
            winch_accel_max_m_s2: 1_000.0,
            ..Config::default()
        }
        .validate()
        .unwrap()
    }

    /// The closed-form bound ṙ_max against Eqs 27–28 evaluated in f64 (series force), on
    /// 4–10 km and 20–180 km tethers at e = 0.01, 0.05 and 0.2: no schedule falls faster
    /// than ṙ_max, to 1e-5 (f32 rounding of the force, ~1e-6; the midpoint rule is exact
    /// to ~1e-7 with the switches on grid boundaries); the ideal raising schedule falls at
    /// ṙ_max to 1e-4 on 4–10 km (the series factor 1 + (l_max/r_p)² is 1 + 2e-6) and to
    /// 1e-3 on 20–180 km (factor 1 + 7e-4 against a measured series excess of 1.8e-4).
    /// Measured ratios fall/ṙ_max of the ideal schedule: 0.999999 (10 km), 0.99942 to
    /// 0.99946 (180 km); switched 0.3 rad late 0.955, 0.5 rad early 0.878. The two forms of
    /// ṙ_p (Eqs 27 and 28 combined, and at constant p) agree to 1e-9.
    #[test]
    fn fall_rate_bound_matches_eq27_28() {
        let long = long_tether();
        let default = Config::default().validate().unwrap();
        for (cfg, tolerance) in [(&default, 1e-4), (&long, 1e-3)] {
            let tidal = TidalModel::new(0.5, cfg.mu_f32());
            let c = cfg.config();
            for e in [0.01f32, 0.05, 0.2] {
                let inputs = inputs_at(cfg, &tidal, 0.0, e);
                let bound = f64::from(perigee_fall_rate_bound_m_s(&inputs));
                let (l_min, l_max) = (f64::from(c.tether_min_m), f64::from(c.tether_max_m));
                for (k, schedule) in schedules(l_min, l_max).into_iter().enumerate() {
                    let (rate, at_constant_p) =
                        perigee_rate_eq27_28(&tidal, 7.0e6, f64::from(e), schedule);
                    assert!(((rate - at_constant_p) / bound).abs() < 1e-9);
                    assert!(
                        -rate <= bound * (1.0 + tolerance),
                        "schedule {k}, e {e}: {rate} vs {bound}"
                    );
                    if k == 0 {
                        assert!(
                            (-rate / bound - 1.0).abs() < tolerance,
                            "e {e}: {rate} vs {bound}"
                        );
                    }
                }
            }
        }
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

    /// Raising stops when the perigee predicted one orbit ahead of now is at the floor:
    /// with a 20–180 km tether at e = 0.01 (ṙ_max ≈ 0.27 m/s, one orbit ≈ 1.6 km) a
    /// fresh orbit whose perigee is one orbit's fall plus 1 km (the fall of ~1 h) above
    /// the floor may raise; the same orbit half an hour old still may, two hours old may
    /// not; at the floor or half an orbit's fall above it, raising is refused. The
    /// margins (≥ 0.5 km) dwarf the f32 rounding of a 6.7e6 m perigee (0.5 m). Lowering
    /// refuses a circular orbit.
    #[test]
    fn raise_refused_at_predicted_perigee_floor_lower_refused_circular() {
        let cfg = long_tether();
        let tidal = TidalModel::new(0.5, cfg.mu_f32());
        let mut inputs = inputs_at(&cfg, &tidal, 1.0, 0.01);
        let at_floor = |extra: f32| (6_371_000.0 + 300_000.0 + extra) / 0.99;
        // The rate at the floor; a few km higher it is smaller by ~1e-3 relative (a few m).
        inputs.orbit.semi_major_axis_m = at_floor(0.0);
        let rate = perigee_fall_rate_bound_m_s(&inputs);
        let orbit_s = core::f32::consts::TAU / mean_motion_rad_s(&inputs);
        let drop = rate * orbit_s;
        assert!(drop > 1_000.0 && drop < 3_000.0, "drop {drop} m per orbit");
        assert_eq!(fly(Sense::Increase, &inputs), Err(StopReason::PerigeeFloor));
        inputs.orbit.semi_major_axis_m = at_floor(0.5 * drop);
        assert_eq!(fly(Sense::Increase, &inputs), Err(StopReason::PerigeeFloor));
        let hour_ahead = drop + rate * 3_600.0;
        inputs.orbit.semi_major_axis_m = at_floor(hour_ahead);
        assert!(fly(Sense::Increase, &inputs).is_ok());
        inputs.orbit_age_s = 1_800.0;
        assert!(fly(Sense::Increase, &inputs).is_ok());
        inputs.orbit_age_s = 7_200.0;
        assert_eq!(fly(Sense::Increase, &inputs), Err(StopReason::PerigeeFloor));
        assert!(
            fly(Sense::Decrease, &inputs).is_ok(),
            "lowering raises the perigee"
        );
        let predicted = predicted_perigee_altitude_m(&inputs);
        let rate = perigee_fall_rate_bound_m_s(&inputs);
        let orbit_s = core::f32::consts::TAU / mean_motion_rad_s(&inputs);
        let want = 300_000.0 + hour_ahead - rate * (7_200.0 + orbit_s);
        assert!((predicted - want).abs() < 1.0, "{predicted} vs {want}");
        let circular = inputs_at(&cfg, &tidal, 1.0, 0.0);
        assert_eq!(
            fly(Sense::Decrease, &circular),
            Err(StopReason::ForceOutOfRange)
        );
    }
}
