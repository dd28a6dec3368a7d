//! Over-limit conditions (tension, spin rate, a winch off plan) go to safe mode, logged
//! once, and `ClearSafe` is refused while they last.

use super::*;

#[test]
fn maneuver_tension_over_limit_goes_safe_and_deploys() {
    let mut w = default_world();
    w.command(Telecommand::Engage(Maneuver::AdvancePerigee));
    w.tension_n = 2_500.0;
    let out = w.run(1);
    assert_eq!(out.mode, Mode::Safe);
    assert_eq!(out.target_length_m, Some(10_000.0));
    let out = w.run(10);
    assert!(matches!(out.command, WinchCommand::Deploy { .. }));
    let out = w.command(Telecommand::ClearSafe);
    assert_eq!(out.mode, Mode::Safe, "clear refused while over limit");
    let out = w.command(Telecommand::Engage(Maneuver::RaiseApsides));
    assert_eq!(out.mode, Mode::Safe);
    w.tension_n = 100.0;
    assert_eq!(w.command(Telecommand::ClearSafe).mode, Mode::Idle);
    let recs = w.records();
    let kinds: Vec<Reason> = recs
        .iter()
        .map(|r| r.reason)
        .filter(|r| *r != Reason::Law)
        .collect();
    assert!(kinds.contains(&Reason::OverLimit(Limit::Tension)));
    assert!(kinds.contains(&Reason::Telecommand(
        CommandKind::ClearSafe,
        Verdict::Rejected(Rejection::LimitActive(Limit::Tension))
    )));
    assert!(kinds.contains(&Reason::Telecommand(
        CommandKind::Engage(4),
        Verdict::Rejected(Rejection::InSafe)
    )));
    assert!(kinds.contains(&Reason::Telecommand(
        CommandKind::ClearSafe,
        Verdict::Accepted
    )));
    let over = kinds
        .iter()
        .filter(|r| **r == Reason::OverLimit(Limit::Tension))
        .count();
    assert_eq!(over, 1, "a persisting condition is logged once");
}

/// The drum stalls while raising retrieves at 50 m/s: the encoder reads 0 m/s from the
/// next tick, 50 m/s off the plan (band 0.5 + a·Δt = 2.5 m/s); after
/// `winch_tracking_ticks` (5) off-plan readings the sixth raises the fault and the mode
/// goes to safe, logged as `OverLimit(WinchTracking)` on that tick. `ClearSafe` is refused
/// while the drum stays stalled; once it follows again the fault clears on the first
/// on-plan reading and `ClearSafe` is accepted.
#[test]
fn maneuver_winch_stall_goes_safe() {
    let mut w = default_world();
    w.command(Telecommand::Engage(Maneuver::RaiseApsides));
    let out = w.run(30);
    assert_eq!(out.command, WinchCommand::Retrieve { rate_m_s: 50.0 });
    w.records();
    w.stalled = true;
    let stall_tick = w.tick;
    let out = w.run(6);
    assert_eq!(
        out.mode,
        Mode::Maneuver(Maneuver::RaiseApsides),
        "5 readings tolerated"
    );
    assert!(!out.faults.contains(Faults::WINCH_TRACKING));
    let out = w.run(1);
    assert_eq!(out.mode, Mode::Safe);
    assert!(out.faults.contains(Faults::WINCH_TRACKING));
    let recs = w.records();
    let at = recs
        .iter()
        .find(|r| r.reason == Reason::OverLimit(Limit::WinchTracking))
        .map(|r| r.tick.count());
    assert_eq!(
        at,
        Some(stall_tick + 6),
        "first off-plan reading at tick {}",
        stall_tick + 1
    );
    // Safe mode deploys toward l_max; the stalled drum stays off that plan too, except
    // for the few ticks when the planned rate passes through zero (|planned| ≤ 2.5 m/s
    // cannot be told from a stalled drum) and the five readings after them.
    let out = w.run(40);
    assert!(matches!(out.command, WinchCommand::Deploy { .. }));
    assert_eq!(w.command(Telecommand::ClearSafe).mode, Mode::Safe);
    w.stalled = false;
    w.run(2);
    assert_eq!(w.command(Telecommand::ClearSafe).mode, Mode::Idle);
    assert!(w.records().iter().any(|r| r.reason
        == Reason::Telecommand(
            CommandKind::ClearSafe,
            Verdict::Rejected(Rejection::LimitActive(Limit::WinchTracking))
        )));
}

#[test]
fn idle_spin_rate_over_limit_goes_safe_holding_when_configured() {
    let mut w = World::new(Config {
        safe_reaction: SafeReaction::HoldLength,
        ..Config::default()
    });
    w.spin_rate = 1.2;
    let out = w.run(100);
    assert_eq!(out.mode, Mode::Safe);
    assert!(out.faults.contains(Faults::SPIN_RATE));
    assert_eq!(out.target_length_m, None);
    assert_eq!(out.command, WinchCommand::Hold);
    let over = w
        .records()
        .iter()
        .filter(|r| r.reason == Reason::OverLimit(Limit::SpinRate))
        .count();
    assert_eq!(over, 1, "logged once");
}
