//! Table 2 in the loop: admitted only with a winch fast enough, switching at the
//! quadrant boundaries, ended by its target.

use super::*;

/// With a fast winch and a 0.5 km swing, spin-up is admitted, switches between the two
/// lengths several times per turn, and a target below the current rate ends it at once.
#[test]
fn idle_engage_spin_up_switches_and_target_reached_holds() {
    let mut w = spin_world();
    let out = w.command(Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 1.0,
    }));
    assert_eq!(
        out.mode,
        Mode::Maneuver(Maneuver::SpinUp {
            target_rate_rad_s: 1.0
        })
    );
    let mut targets = Vec::new();
    for _ in 0..1_300 {
        let out = w.run(1);
        if targets.last() != out.target_length_m.as_ref() {
            targets.push(out.target_length_m.unwrap());
        }
    }
    // 1300 ticks at 0.05 rad/s is ~1 turn: 4 switches (±1 at the ends).
    assert!((4..=6).contains(&targets.len()), "{targets:?}");
    let out = w.command(Telecommand::Engage(Maneuver::SpinDown {
        target_rate_rad_s: 0.01,
    }));
    assert_eq!(
        out.mode,
        Mode::Maneuver(Maneuver::SpinDown {
            target_rate_rad_s: 0.01
        })
    );
    let out = w.command(Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 0.01,
    }));
    assert_eq!(out.mode, Mode::Hold);
    assert!(
        w.records()
            .iter()
            .any(|r| r.reason == Reason::TargetReached)
    );
}
