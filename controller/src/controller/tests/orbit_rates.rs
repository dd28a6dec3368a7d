//! Tables 3 and 4 and Section V.B through the whole controller on the averaged model:
//! each law moves (or holds) the mean elements at the rate Eqs 27–29 predict.

use super::*;

/// F_r(ρ, l) from the first three series terms in f64 (λ₁ = λ₂ = 1/2: s_n = 2^{−2n}).
fn series_force(rho: f64, l: f64) -> f64 {
    let x2 = (l / rho).powi(2);
    -MU / (rho * rho)
        * (0.75 * 0.25 * x2 + 0.703_125 * 0.0625 * x2 * x2 + 0.683_593_75 * 0.015_625 * x2.powi(3))
}

/// Semi-major axis and eccentricity of the averaged-model runs.
const RUN_A_M: f64 = 7.2e6;
const RUN_E: f64 = 0.05;

/// Changes of the mean elements over one orbit, and the law's expected efficiency.
struct OrbitChange {
    da_m: f64,
    de: f64,
    dw_rad: f64,
    efficiency: Option<f32>,
}

/// Averaged-model plant, measured over the second orbit after engagement (every
/// transition then a full swing): osculating a, e, ω, M under the radial force
/// F_r(ρ, l(t)) of the f64 series (Eqs 23–26, explicit steps of one tick), the tether
/// following the controller's commands, α measured from a fast synthetic spin.
fn second_orbit_on_averaged_model(maneuver: Maneuver, cfg: Config) -> OrbitChange {
    let (mut a, mut e, mut w, mut m) = (RUN_A_M, RUN_E, 0.0f64, 0.0f64);
    let anomaly = |m: f64, e: f64| {
        let mut big_e = m;
        for _ in 0..30 {
            big_e -= (big_e - e * big_e.sin() - m) / (1.0 - e * big_e.cos());
        }
        2.0 * ((1.0 + e).sqrt() * (big_e / 2.0).sin()).atan2((1.0 - e).sqrt() * (big_e / 2.0).cos())
    };
    let mut ctl = Controller::new(cfg.validate().unwrap(), 7_000.0);
    let mut l = 7_000.0f64;
    let el = Elements {
        semi_major_axis_m: a,
        eccentricity: e,
        argument_of_perigee_rad: w,
        mean_anomaly_rad: m,
        epoch: Tick::new(0),
    };
    let ticks = (std::f64::consts::TAU / (MU / a.powi(3)).sqrt() / 0.1) as u64;
    let (mut a0, mut e0, mut w0) = (a, e, w);
    let mut efficiency = None;
    let mut rate = 0.0f32;
    for k in 0..(2 * ticks + 600) {
        let inputs = Inputs {
            alpha_rad: Some(Reading {
                value: (0.5 * 0.1 * k as f64 % std::f64::consts::TAU) as f32,
                age_ticks: 0,
            }),
            tether: Some(Reading {
                value: TetherReading {
                    length_m: l as f32,
                    rate_m_s: rate,
                },
                age_ticks: 0,
            }),
            tension_n: None,
            orbit: (k == 0).then_some(OrbitUpdate::Elements(el)),
            telecommand: (k == 600).then_some(Telecommand::Engage(maneuver)),
        };
        let out = ctl.step(Tick::new(k), &inputs);
        rate = out.command.signed_rate_m_s();
        l += f64::from(rate) * 0.1;
        // The tracker settles for 600 ticks, then the law is engaged; the first orbit
        // after that is skipped, the second measured.
        if k == 600 + ticks {
            (a0, e0, w0) = (a, e, w);
        }
        efficiency = out.expected_efficiency;
        let n = (MU / a.powi(3)).sqrt();
        let f = anomaly(m, e);
        let p = a * (1.0 - e * e);
        let rho = p / (1.0 + e * f.cos());
        let force = series_force(rho, l);
        let s = (1.0 - e * e).sqrt();
        let da = 2.0 * e * f.sin() / (n * s) * force;
        let de = s * f.sin() / (n * a) * force;
        let dw = -s * f.cos() / (n * a * e) * force;
        let dm = n - (1.0 - e * e) / (n * a * e) * (2.0 * e * rho / p - f.cos()) * force;
        a += da * 0.1;
        e += de * 0.1;
        w += dw * 0.1;
        m += dm * 0.1;
    }
    OrbitChange {
        da_m: a - a0,
        de: e - e0,
        dw_rad: w - w0,
        efficiency,
    }
}

/// Eqs 27 and 29 over one orbit for a force given as F_r(f, ρ): (Δa, Δω), by a
/// 20 000-point midpoint rule over f.
fn eq27_29_per_orbit(force: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    let (a, e) = (RUN_A_M, RUN_E);
    let n = (MU / a.powi(3)).sqrt();
    let pts = 20_000;
    let df = std::f64::consts::TAU / pts as f64;
    let (mut ia, mut iw) = (0.0f64, 0.0f64);
    for j in 0..pts {
        let f = (j as f64 + 0.5) * df;
        let rho = a * (1.0 - e * e) / (1.0 + e * f.cos());
        let g = force(f, rho) / (1.0 + e * f.cos()).powi(2) * df;
        ia += f.sin() * g;
        iw -= f.cos() * g;
    }
    let period = std::f64::consts::TAU / n;
    let adot = e * (1.0 - e * e) / (std::f64::consts::PI * n) * ia;
    let wdot = (1.0 - e * e).powi(2) / (2.0 * std::f64::consts::PI * n * a * e) * iw;
    (adot * period, wdot * period)
}

/// The ideal (instantaneous) bang-bang force of an orbit law at (f, ρ).
fn bang_bang(maneuver: Maneuver) -> impl Fn(f64, f64) -> f64 {
    move |f: f64, rho: f64| {
        let long = match maneuver {
            Maneuver::RaiseApsides => f.sin() < 0.0,
            Maneuver::LowerApsides => f.sin() > 0.0,
            Maneuver::AdvancePerigee => f.cos() > 0.0,
            _ => f.cos() < 0.0,
        };
        series_force(rho, if long { 10_000.0 } else { 4_000.0 })
    }
}

/// A winch whose full swing (6 km at 5 m/s, 1 m/s²: 1 205 s) covers 1.3 rad of f at
/// perigee, so finite speed costs a visible share of the effect.
fn slow_winch() -> Config {
    Config {
        winch_rate_max_m_s: 5.0,
        winch_accel_max_m_s2: 1.0,
        ..Config::default()
    }
}

/// Whether `share` (measured / ideal) is what the law promises, its expected efficiency
/// η, or up to 3 % more: the law's η uses the perigee ḟ, the widest ramp, so the measured
/// share exceeds it slightly (the mean ramp is narrower), and it must never fall short of
/// it. Measured against η = 0.923: raise 0.9355 (1.0139 η), lower 0.9341 (1.0123 η),
/// advance 0.9392 (1.0179 η), regress 0.9316 (1.0096 η); instantaneous switching would
/// give 1.
fn share_is_efficiency(share: f64, eta: f32) -> bool {
    let promised = share / f64::from(eta);
    (1.0..1.03).contains(&promised)
}

/// Table 3 through the whole controller (tracker, Kepler, centred transitions, limiter)
/// on the averaged model, over the second orbit after engagement: a rises (lowering:
/// falls) by the instantaneous-switching prediction of Eq 27 times the expected
/// efficiency (`share_is_efficiency`; the acceleration phases and the
/// (1 + e cos f)⁻² weight are outside the ramp model); ȧ/ė = 2ea/(1 − e²) to 1e-4
/// (measured 1.7e-5). Table 3 also turns ω (Eq 29 over its schedule: the two halves do
/// not cancel), by a share of the ideal that depends on where the transitions sit:
/// within 3 % of the measured 0.871 (raise) and 0.836 (lower).
#[test]
fn maneuver_apsides_rate_matches_eq27() {
    for (maneuver, sign, omega_share) in [
        (Maneuver::RaiseApsides, 1.0, 0.871),
        (Maneuver::LowerApsides, -1.0, 0.836),
    ] {
        let run = second_orbit_on_averaged_model(maneuver, slow_winch());
        let (ideal, ideal_omega) = eq27_29_per_orbit(bang_bang(maneuver));
        let eta = run.efficiency.unwrap();
        assert!(run.da_m * sign > 0.0, "{maneuver:?}: Δa = {}", run.da_m);
        assert!(run.de * sign > 0.0, "{maneuver:?}: Δe = {}", run.de);
        let share = run.da_m / ideal;
        assert!(
            share_is_efficiency(share, eta),
            "{maneuver:?}: Δa {} vs {ideal}, η {eta}",
            run.da_m
        );
        let ratio = run.da_m / run.de / (2.0 * RUN_E * RUN_A_M / (1.0 - RUN_E * RUN_E));
        assert!(
            (ratio - 1.0).abs() < 1e-4,
            "{maneuver:?}: ȧ/ė ratio {ratio}"
        );
        let omega = run.dw_rad / ideal_omega / omega_share;
        assert!(
            (omega - 1.0).abs() < 0.03,
            "{maneuver:?}: Δω {} vs ideal {ideal_omega}",
            run.dw_rad
        );
    }
}

/// Table 4 the same way against Eq 29: ω advances (regresses) by η times the ideal.
#[test]
fn maneuver_perigee_rate_matches_eq29() {
    for (maneuver, sign) in [
        (Maneuver::AdvancePerigee, 1.0),
        (Maneuver::RegressPerigee, -1.0),
    ] {
        let run = second_orbit_on_averaged_model(maneuver, slow_winch());
        let (_, ideal) = eq27_29_per_orbit(bang_bang(maneuver));
        let eta = run.efficiency.unwrap();
        assert!(run.dw_rad * sign > 0.0, "{maneuver:?}: Δω = {}", run.dw_rad);
        let share = run.dw_rad / ideal;
        assert!(
            share_is_efficiency(share, eta),
            "{maneuver:?}: Δω {} vs {ideal}, η {eta}",
            run.dw_rad
        );
    }
}

/// Section V.B, constant F_r = C (the force of 7 km at the mean radius): over an orbit a
/// and e stay put to 1e-5 of what Table 3 moves them (measured 2.6e-6 and 2.7e-6), and ω
/// drifts as Eq 29 with F_r = C predicts, to 0.1 % (measured 0.028 %; the length is solved
/// every tick and the limiter tracks it within a few mm).
#[test]
fn maneuver_keep_force_holds_a_e_and_drifts_omega_per_eq29() {
    let c = series_force(RUN_A_M, 7_000.0);
    let run = second_orbit_on_averaged_model(
        Maneuver::KeepForce {
            force_m_s2: c as f32,
        },
        Config::default(),
    );
    let raise = second_orbit_on_averaged_model(Maneuver::RaiseApsides, Config::default());
    assert!(
        run.da_m.abs() < 1e-5 * raise.da_m.abs(),
        "Δa {} vs Table 3 {}",
        run.da_m,
        raise.da_m
    );
    assert!(
        run.de.abs() < 1e-5 * raise.de.abs(),
        "Δe {} vs Table 3 {}",
        run.de,
        raise.de
    );
    let (_, dw) = eq27_29_per_orbit(|_, _| c);
    assert!(
        ((run.dw_rad - dw) / dw).abs() < 1e-3,
        "Δω {} vs {dw}",
        run.dw_rad
    );
}

/// Section V.B, frozen orbit F_r = A(1 + e cos f)²: over an orbit a, e and ω all stay
/// put: a and e to 1e-5 of the change Table 3 makes (measured 2.0e-6 and 1.8e-6), ω to
/// 1e-3 of the constant-force law's drift (measured 2.5e-4).
#[test]
fn maneuver_freeze_holds_a_e_omega() {
    let g = (1.0 + RUN_E).powi(2);
    let amplitude = series_force(RUN_A_M * (1.0 - RUN_E * RUN_E) / (1.0 + RUN_E), 6_000.0) / g;
    let run = second_orbit_on_averaged_model(
        Maneuver::Freeze {
            amplitude_m_s2: amplitude as f32,
        },
        Config::default(),
    );
    let keep = second_orbit_on_averaged_model(
        Maneuver::KeepForce {
            force_m_s2: series_force(RUN_A_M, 7_000.0) as f32,
        },
        Config::default(),
    );
    let raise = second_orbit_on_averaged_model(Maneuver::RaiseApsides, Config::default());
    assert!(run.efficiency.is_some(), "frozen law refused");
    assert!(run.da_m.abs() < 1e-5 * raise.da_m.abs(), "Δa {}", run.da_m);
    assert!(run.de.abs() < 1e-5 * raise.de.abs(), "Δe {}", run.de);
    assert!(
        run.dw_rad.abs() < 1e-3 * keep.dw_rad.abs(),
        "Δω {} vs constant force {}",
        run.dw_rad,
        keep.dw_rad
    );
}
