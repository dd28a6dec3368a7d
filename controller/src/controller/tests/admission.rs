//! Telecommands that engage a law from idle: accepted and flying, or refused with the
//! reason logged; abort, idle and hold.

use super::*;

/// Raising a: engaged from idle, the winch moves to the length Table 3 asks for at this f
/// (f ≈ 0.2 rad after the uplink: short), at the configured rate limit at most.
#[test]
fn idle_engage_raise_apsides_flies_table_3() {
    let mut w = default_world();
    let out = w.command(Telecommand::Engage(Maneuver::RaiseApsides));
    assert_eq!(out.mode, Mode::Maneuver(Maneuver::RaiseApsides));
    assert_eq!(out.target_length_m, Some(4_000.0));
    let eff = out.expected_efficiency.unwrap();
    assert!(eff > 0.99 && eff <= 1.0, "{eff}");
    let out = w.run(20);
    assert!(matches!(out.command, WinchCommand::Retrieve { rate_m_s } if rate_m_s <= 50.0));
    let recs = w.records();
    assert!(recs.iter().any(|r| matches!(
        r.reason,
        Reason::Telecommand(CommandKind::Engage(4), Verdict::Accepted)
    )));
    assert!(
        recs.iter()
            .any(|r| r.reason == Reason::Law && r.command != WinchCommand::Hold)
    );
}

#[test]
fn idle_engage_raise_below_perigee_floor_refused() {
    let mut w = default_world();
    // The low orbit is flown from its verdict on, `ELEMENTS_STAGES` ticks after it arrives.
    w.uplink(OrbitUpdate::Elements(elements(6_671_000.0 / 0.99, 0.01)));
    let out = w.command(Telecommand::Engage(Maneuver::RaiseApsides));
    assert_eq!(out.mode, Mode::Idle);
    let refused = Reason::Telecommand(
        CommandKind::Engage(Maneuver::RaiseApsides.code()),
        Verdict::Rejected(Rejection::LawRefused(StopReason::PerigeeFloor)),
    );
    assert!(w.records().iter().any(|r| r.reason == refused));
    let out = w.command(Telecommand::Engage(Maneuver::LowerApsides));
    assert_eq!(out.mode, Mode::Maneuver(Maneuver::LowerApsides));
}

/// A keeping law whose force is NaN is refused, and the refusal says why: `NonFinite`
/// for that law's code, logged in the tick of the telecommand.
#[test]
fn idle_engage_nan_target_refused() {
    let mut w = default_world();
    let law = Maneuver::KeepForce {
        force_m_s2: f32::NAN,
    };
    let tick = w.tick;
    let out = w.command(Telecommand::Engage(law));
    assert_eq!(out.mode, Mode::Idle);
    let refused = Reason::Telecommand(
        CommandKind::Engage(law.code()),
        Verdict::Rejected(Rejection::LawRefused(StopReason::NonFinite)),
    );
    let records = w.records();
    assert!(
        records
            .iter()
            .any(|r| r.reason == refused && r.tick.count() == tick),
        "{records:?}"
    );
}

#[test]
fn maneuver_abort_holds_and_idle_command_idles() {
    let mut w = default_world();
    w.command(Telecommand::Engage(Maneuver::AdvancePerigee));
    assert_eq!(w.command(Telecommand::Abort).mode, Mode::Hold);
    assert_eq!(
        w.command(Telecommand::Engage(Maneuver::AdvancePerigee))
            .mode,
        Mode::Maneuver(Maneuver::AdvancePerigee)
    );
    assert_eq!(w.command(Telecommand::Idle).mode, Mode::Idle);
    assert_eq!(w.command(Telecommand::Hold).mode, Mode::Hold);
}

/// The default 50 m/s winch cannot fly Table 2 at 0.5 rad/s: refused with WinchTooSlow.
#[test]
fn idle_engage_spin_up_slow_winch_refused() {
    let mut w = default_world();
    let out = w.command(Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 1.0,
    }));
    assert_eq!(out.mode, Mode::Idle);
    let refused = Verdict::Rejected(Rejection::LawRefused(StopReason::WinchTooSlow));
    assert!(
        w.records()
            .iter()
            .any(|r| matches!(r.reason, Reason::Telecommand(_, v) if v == refused))
    );
}
