//! The averaged model (Eqs 9–15, 27–29) against numerical integrations of the averaged
//! equations and of the full model.

use core::f64::consts::PI;

use tether_sim::averaged::mean_elements::{MeanElements, mean_rates};
use tether_sim::averaged::radial::RadialMotion;
use tether_sim::{ConstantLength, Elements};
use tether_tests::averaged::{integrate, orbit_means};
use tether_tests::{RTOL, SPIN_RAD_S, earth, period_s, plant, rel, start};

/// Eqs 13–15 against Eqs 9–10 integrated at rtol 1e-13 (l = 180 km, e = 0.02, from
/// perigee): after T½ the orbit is at R_max with ρ̇ = 0 and has swept Φ; after ten radial
/// periods it is back at R_min, having turned by 20Φ. Tolerances: ρ to 1e-9 relative and
/// ρ̇ to 1e-6 of the orbital speed (timing errors of T½ enter quadratically at an apsis);
/// Φ to 1e-8 rad, 2e-7 after 20 half periods: the turning points carry the rounding of
/// E − V (≈ 1e-16·g·(R_max − R_min) ≈ 2e-10 J/kg, i.e. ~1e-9 m), and the integrals react
/// to an endpoint error δ like √(δ/(R_max − R_min)) ≈ 1e-7 relative at worst (measured
/// 1.3e-9 rad after T½; 64 and 128 Gauss points differ by 9e-11). Φ − π is 3.8e-4 rad
/// here, so a wrong Φ fails by orders.
#[test]
fn apsidal_angle_and_turning_points_match_the_averaged_integration() {
    let params = earth();
    let s0 = start(0.02, 0.0, SPIN_RAD_S);
    let motion = RadialMotion::from_state(params, &s0, 180e3);
    let (r_min, r_max) = motion.turning_points_m().expect("bound");
    let half = motion.half_radial_period_s().expect("bound");
    let phi = motion.apsidal_angle_rad().expect("bound");
    assert!(rel(r_min, s0.rho_m) < 1e-12);
    assert!((phi - PI) > 1e-4, "Φ − π = {}", phi - PI);
    let times = [half, 20.0 * half];
    let out = integrate(params, 180e3, &s0, &times, 1e-13);
    let v = s0.rho_m * s0.phi_dot_rad_s;
    assert!(
        rel(out[0].rho_m, r_max) < 1e-9,
        "{} vs {r_max}",
        out[0].rho_m
    );
    assert!(
        out[0].rho_dot_m_s.abs() < 1e-6 * v,
        "ρ̇ {}",
        out[0].rho_dot_m_s
    );
    assert!(
        (out[0].phi_rad - phi).abs() < 1e-8,
        "{} vs {phi}",
        out[0].phi_rad
    );
    assert!(rel(out[1].rho_m, r_min) < 1e-9);
    assert!(
        (out[1].phi_rad - 20.0 * phi).abs() < 2e-7,
        "{}",
        out[1].phi_rad - 20.0 * phi
    );
}

/// The perigee drift (Φ − π)/T½ of the exact averaged motion equals Eq 29's mean rate
/// for a constant tether to 1e-3 relative: Eq 29 is first order in F_r, whose relative
/// size F_r/(μ/ρ²) is 1.3e-4 at 180 km, so the second-order difference is ~1e-4.
#[test]
fn perigee_drift_matches_eq29() {
    let params = earth();
    for e in [0.01, 0.05] {
        let s0 = start(e, 0.0, SPIN_RAD_S);
        let drift = RadialMotion::from_state(params, &s0, 180e3)
            .perigee_drift_rad_s()
            .expect("bound");
        let el = Elements::from_state(params.mu_m3_s2(), &s0);
        let mean = MeanElements {
            semi_major_axis_m: el.semi_major_axis_m,
            eccentricity: el.eccentricity,
            arg_perigee_rad: 0.0,
        };
        let rates = mean_rates(&params, &mean, &|_f: f64| 180e3);
        let eq29 = rates.arg_perigee_rad_s(el.eccentricity);
        assert!(
            drift > 0.0 && rel(drift, eq29) < 1e-3,
            "e {e}: {drift} vs {eq29}"
        );
        assert!(rates.semi_major_axis_m_s.abs() < 1e-9 && rates.eccentricity_per_s.abs() < 1e-16);
    }
}

/// Averaged against full model over one day with a fixed 180 km tether spinning at
/// 0.051 rad/s (45 spins per orbit), e = 0.02, both from the same state; per-orbit means
/// of the osculating a, e, ω over 15 orbits (measured values in brackets):
/// - Offsets: the full model trades angular momentum with the spin at 2θ̇, amplitude
///   (3/2)n²λ1λ2l²/(2θ̇) ≈ 3e-6 of h, so its mean a sits up to 2a·3e-6 ≈ 41 m from the
///   averaged model started at the same instantaneous state: a offset < 60 m [42.9 m].
/// - Secular a and e: constant in both (energy and h conserved); the full model's orbit
///   window holds a non-integer number of spins, so its means wobble by ≲ 1/45 of the
///   offsets: change over the day < 1 m [0.096 m] and < 2e-7 [1.4e-8] more than the
///   averaged one.
/// - ω drifts 1.12e-2 rad over the day in both; the averaging neglects terms of relative
///   order (n/θ̇)² = 4.7e-4 (the gravity-gradient torque modulates the spin rate, so α is
///   not uniformly distributed), so the drifts agree to 10·(n/θ̇)² = 4.7e-3 [1.4e-3].
#[test]
fn averaged_matches_full_over_one_day() {
    let params = earth();
    let s0 = start(0.02, 0.0, SPIN_RAD_S);
    let per_orbit = 279;
    let dt = period_s(0.02) / per_orbit as f64;
    let n = 15 * per_orbit;
    let times: Vec<f64> = (1..=n).map(|k| k as f64 * dt).collect();
    let averaged = integrate(params, 180e3, &s0, &times, 1e-12);
    let mut p = plant(ConstantLength { length_m: 180e3 }, s0, RTOL);
    let full: Vec<_> = times
        .iter()
        .map(|t| {
            p.advance_to(*t).expect("no event");
            p.state()
        })
        .collect();
    let mu = params.mu_m3_s2();
    let ma = orbit_means(mu, &averaged, per_orbit);
    let mf = orbit_means(mu, &full, per_orbit);
    let last = ma.len() - 1;
    let drift = |m: &[[f64; 3]], i: usize| m[last][i] - m[0][i];
    let offset_a = mf
        .iter()
        .zip(&ma)
        .map(|(f, a)| (f[0] - a[0]).abs())
        .fold(0.0, f64::max);
    assert!(offset_a < 60.0, "a offset {offset_a}");
    assert!((drift(&mf, 0) - drift(&ma, 0)).abs() < 1.0, "a drift");
    assert!((drift(&mf, 1) - drift(&ma, 1)).abs() < 2e-7, "e drift");
    let (w_full, w_avg) = (drift(&mf, 2), drift(&ma, 2));
    assert!(
        w_avg > 1e-2 && rel(w_full, w_avg) < 4.7e-3,
        "ω drift {w_full} vs {w_avg}"
    );
}
