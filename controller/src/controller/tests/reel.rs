//! Reel-to: the winch reaches the commanded length inside its limits and holds.

use super::*;

/// Reel 7 → 4.5 km: the winch retrieves inside its limits (≤ 50 m/s, ≤ 2 m/s per tick),
/// never passes the target, arrives within `reel_tolerance_m` (1 m) and holds, with one
/// `TargetReached` record. 2.5 km at 50 m/s and 20 m/s² takes 52.5 s
/// (`transition_time_s`): mode hold by 60 s, not before 50 s.
#[test]
fn idle_engage_reel_to_reaches_target_and_holds() {
    let mut w = default_world();
    let target = 4_500.0;
    let out = w.command(Telecommand::Engage(Maneuver::ReelTo { length_m: target }));
    assert_eq!(
        out.mode,
        Mode::Maneuver(Maneuver::ReelTo { length_m: target })
    );
    let mut prev = out.command.signed_rate_m_s();
    let mut held_at = None;
    for k in 0..600 {
        let out = w.run(1);
        let v = out.command.signed_rate_m_s();
        assert!((-50.0..=0.0).contains(&v), "tick {k}: {v} m/s");
        assert!((v - prev).abs() <= 2.0 * 1.01, "tick {k}: {prev} -> {v}");
        assert!(
            w.length_m >= target - 1e-3,
            "passed the target: {}",
            w.length_m
        );
        prev = v;
        if held_at.is_none() && out.mode == Mode::Hold {
            held_at = Some(k);
        }
    }
    let held_at = held_at.expect("never arrived");
    assert!(
        (500..600).contains(&held_at),
        "arrived after {held_at} ticks"
    );
    assert!((w.length_m - target).abs() <= 1.0, "{}", w.length_m);
    assert_eq!(w.run(1).command, WinchCommand::Hold);
    let reached = w
        .records()
        .iter()
        .filter(|r| r.reason == Reason::TargetReached)
        .count();
    assert_eq!(reached, 1);
}

/// A reel-to length outside [l_min, l_max] is refused with `LengthOutOfRange`, a NaN one
/// with `NonFinite`; a spin too slow for the orbit laws does not stop it (not an orbit
/// law).
#[test]
fn idle_engage_reel_to_out_of_range_refused_slow_spin_accepted() {
    let mut w = default_world();
    let out = w.command(Telecommand::Engage(Maneuver::ReelTo { length_m: 12_000.0 }));
    assert_eq!(out.mode, Mode::Idle);
    let out = w.command(Telecommand::Engage(Maneuver::ReelTo { length_m: f32::NAN }));
    assert_eq!(out.mode, Mode::Idle);
    let refusals: Vec<Reason> = w.records().iter().map(|r| r.reason).collect();
    let code = Maneuver::ReelTo { length_m: 0.0 }.code();
    for why in [StopReason::LengthOutOfRange, StopReason::NonFinite] {
        assert!(refusals.contains(&Reason::Telecommand(
            CommandKind::Engage(code),
            Verdict::Rejected(Rejection::LawRefused(why))
        )));
    }
    w.spin_rate = 0.02;
    w.run(300);
    let reel = Maneuver::ReelTo { length_m: 9_000.0 };
    assert_eq!(
        w.command(Telecommand::Engage(reel)).mode,
        Mode::Maneuver(reel)
    );
    assert!(matches!(w.run(20).command, WinchCommand::Deploy { .. }));
}
