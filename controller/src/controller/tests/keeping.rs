//! Section V.B's keeping laws in the loop: the length follows the solved force.

use super::*;

/// Constant F_r in the middle of its range is accepted and the length settles on the
/// solved value within 0.5 m (the limiter's final approach and ρ's slow drift); a force
/// outside the range is refused.
#[test]
fn idle_engage_keep_force_tracks_solved_length() {
    let mut w = default_world();
    let tidal = TidalModel::new(0.5, MU as f32);
    let force = tidal.radial_force_m_s2(7.0e6, 7_000.0);
    let out = w.command(Telecommand::Engage(Maneuver::KeepForce {
        force_m_s2: force,
    }));
    assert_eq!(
        out.mode,
        Mode::Maneuver(Maneuver::KeepForce { force_m_s2: force })
    );
    let out = w.run(600);
    let target = out.target_length_m.unwrap();
    let rho = out.orbit.unwrap().radius_m;
    assert!((tidal.radial_force_m_s2(rho, target) - force).abs() < 1e-5 * force.abs());
    assert!(
        (w.length_m - target).abs() < 0.5,
        "{} vs {}",
        w.length_m,
        target
    );
    w.records();
    let freeze = Maneuver::Freeze {
        amplitude_m_s2: force * 100.0,
    };
    let out = w.command(Telecommand::Engage(freeze));
    assert_eq!(
        out.mode,
        Mode::Maneuver(Maneuver::KeepForce { force_m_s2: force }),
        "refused: stays"
    );
    let refused = Reason::Telecommand(
        CommandKind::Engage(freeze.code()),
        Verdict::Rejected(Rejection::LawRefused(StopReason::ForceOutOfRange)),
    );
    assert!(w.records().iter().any(|r| r.reason == refused));
}
