//! Orbit updates: elements and position/velocity fixes accepted, bad ones rejected and
//! logged.

use super::*;

/// A position/velocity fix on the same orbit as the uplinked elements is accepted and
/// gives the same true anomaly (to 1e-5 rad: f64 conversion, f32 storage).
#[test]
fn idle_fix_update_accepted_matches_elements() {
    let mut w = default_world();
    let (a, e) = (7.0e6f64, 0.01f64);
    let tick = w.tick;
    let now = w
        .ctl
        .step(Tick::new(tick), &w.inputs(None, None))
        .orbit
        .unwrap();
    let f = f64::from(now.true_anomaly_rad);
    let p = a * (1.0 - e * e);
    let r = p / (1.0 + e * f.cos());
    let h = (MU * p).sqrt();
    let (vr, vt) = (MU / h * e * f.sin(), h / r);
    let fix = StateFix {
        position_m: [r * f.cos(), r * f.sin()],
        velocity_m_s: [vr * f.cos() - vt * f.sin(), vr * f.sin() + vt * f.cos()],
        epoch: Tick::new(tick),
    };
    let out = w.ctl.step(
        Tick::new(tick),
        &w.inputs(Some(OrbitUpdate::Fix(fix)), None),
    );
    let got = out.orbit.unwrap();
    assert!((got.true_anomaly_rad - now.true_anomaly_rad).abs() < 1e-5);
    assert!((got.semi_major_axis_m - 7.0e6).abs() < 1.0);
    assert!(
        w.records()
            .iter()
            .filter(|r| r.reason == Reason::OrbitUpdate(Verdict::Accepted))
            .count()
            >= 2
    );
}

#[test]
fn idle_bad_orbit_update_rejected_and_logged() {
    let mut w = default_world();
    w.step_with(Some(OrbitUpdate::Elements(elements(7.0e6, 1.5))), None);
    let recs = w.records();
    assert!(
        recs.iter()
            .any(|r| r.reason == Reason::OrbitUpdate(Verdict::Rejected(Rejection::BadOrbit)))
    );
    assert!(
        recs.iter()
            .any(|r| r.reason == Reason::OrbitUpdate(Verdict::Accepted))
    );
}
