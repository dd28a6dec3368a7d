//! The averaging condition (|α̇| ≫ |ḟ|) referred to the lengths each law flies.

use super::*;

/// The 20–180 km tether of the `hold-apsides` scenario at 100 km, on the fixture's
/// 7000 km orbit (e = 0.01, ḟ_max = 1.10e-3 rad/s: the averaging check needs 0.022 rad/s
/// at the slowest), spinning at 0.05 rad/s (45 times ḟ_max). Referred to l_max the spin
/// is 0.05·(100/180)² = 0.0154 rad/s: too slow for a bang-bang law that flies 180 km.
fn long_tether() -> World {
    let cfg = Config {
        tether_min_m: 20_000.0,
        tether_max_m: 180_000.0,
        ..Config::default()
    };
    let mut w = World::at(cfg, 100_000.0, 0.05);
    w.run(20);
    w
}

/// Constant F_r with the length at 100 km here (F_r of 100 km at this ρ): the longest
/// length over the orbit is at apogee, l ∝ ρ² gives ≈ 102 km, where the spin is
/// 0.05·(100/102)² ≈ 0.048 rad/s ≥ 0.022: the law engages (before, it was refused as
/// `SpinTooSlow` because the check referred the spin to 180 km). Table 3 on the same
/// tether commands 180 km and is still refused.
#[test]
fn idle_engage_keeping_law_on_long_tether_accepted() {
    let mut w = long_tether();
    let tidal = TidalModel::new(0.5, MU as f32);
    let rho = w.run(1).orbit.unwrap().radius_m;
    let force = tidal.radial_force_m_s2(rho, 100_000.0);
    let keep = Maneuver::KeepForce { force_m_s2: force };
    assert_eq!(
        w.command(Telecommand::Engage(keep)).mode,
        Mode::Maneuver(keep)
    );
    let out = w.run(50);
    assert_eq!(out.mode, Mode::Maneuver(keep));
    assert!(!out.faults.contains(Faults::SPIN_TOO_SLOW));
    let target = out.target_length_m.unwrap();
    assert!((95_000.0..105_000.0).contains(&target), "{target}");
    w.command(Telecommand::Idle);
    let out = w.command(Telecommand::Engage(Maneuver::RaiseApsides));
    assert_eq!(out.mode, Mode::Idle);
    let refused = Reason::Telecommand(
        CommandKind::Engage(4),
        Verdict::Rejected(Rejection::LawRefused(StopReason::SpinTooSlow)),
    );
    assert!(w.records().iter().any(|r| r.reason == refused));
}

/// A keeping law whose own longest length makes the spin too slow is still refused: the
/// frozen orbit with A such that the apogee length is 170 km needs the spin at
/// 0.05·(100/170)² = 0.0173 rad/s < 0.022.
#[test]
fn idle_engage_keeping_law_too_long_refused() {
    let mut w = long_tether();
    let tidal = TidalModel::new(0.5, MU as f32);
    let out = w.run(1);
    let o = out.orbit.unwrap();
    let g = 1.0 - o.eccentricity;
    let amplitude = tidal.radial_force_m_s2(o.apogee_radius_m(), 170_000.0) / (g * g);
    let frozen = Maneuver::Freeze {
        amplitude_m_s2: amplitude,
    };
    assert_eq!(w.command(Telecommand::Engage(frozen)).mode, Mode::Idle);
    let refused = Reason::Telecommand(
        CommandKind::Engage(9),
        Verdict::Rejected(Rejection::LawRefused(StopReason::SpinTooSlow)),
    );
    assert!(w.records().iter().any(|r| r.reason == refused));
}

/// |α̇| = 0.02 rad/s at 7 km is 0.0098 rad/s referred to 10 km, below 20·ḟ_max = 0.022:
/// orbit laws refused; once engaged, slowing the spin stops them.
#[test]
fn idle_engage_orbit_law_spin_too_slow_refused() {
    let mut w = default_world();
    w.spin_rate = 0.02;
    w.run(200);
    let out = w.command(Telecommand::Engage(Maneuver::LowerApsides));
    assert_eq!(out.mode, Mode::Idle);
    let refused = Reason::Telecommand(
        CommandKind::Engage(5),
        Verdict::Rejected(Rejection::LawRefused(StopReason::SpinTooSlow)),
    );
    assert!(w.records().iter().any(|r| r.reason == refused));
}

#[test]
fn maneuver_spin_slows_stops_orbit_law() {
    let mut w = default_world();
    assert_eq!(
        w.command(Telecommand::Engage(Maneuver::LowerApsides)).mode,
        Mode::Maneuver(Maneuver::LowerApsides)
    );
    w.spin_rate = 0.02;
    let out = w.run(300);
    assert_eq!(out.mode, Mode::Hold);
    assert!(
        w.records()
            .iter()
            .any(|r| r.reason == Reason::Stop(StopReason::SpinTooSlow))
    );
}
