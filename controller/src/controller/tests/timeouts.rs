//! Stale and non-finite inputs stop a flying law: each timeout takes effect on the tick
//! it expires, not one tick earlier or later. A reading is fresh while its age (ticks
//! since it was taken) is below the timeout: with the default 20 ticks for α, the last
//! reading of tick t keeps α fresh through tick t + 19 and α is stale at tick t + 20.

use super::*;

/// The first tick at which `mode` changed from the mode the law flies, with its output,
/// stepping `w` at most `ticks` times; `None` when the law flew throughout.
fn first_stop(w: &mut World, ticks: usize) -> Option<(u64, Output)> {
    let flying = w.ctl.mode();
    (0..ticks).find_map(|_| {
        let tick = w.tick;
        let out = w.run(1);
        (out.mode != flying).then_some((tick, out))
    })
}

/// α falls silent after its reading of tick t: the law flies through t + 19 with no
/// `STALE_ALPHA` bit and stops at t + 20 (hold, the bit, `Stop(StaleAlpha)` logged in
/// that tick). Catches a `<` of the staleness test turned into `<=` (one tick late) and
/// a timeout counted from the tick after the reading (one tick early).
#[test]
fn maneuver_alpha_silent_stale_at_timeout_not_before() {
    let mut w = default_world();
    let law = Maneuver::AdvancePerigee;
    assert_eq!(
        w.command(Telecommand::Engage(law)).mode,
        Mode::Maneuver(law)
    );
    w.run(10);
    let last = w.tick - 1;
    w.alpha_ok = false;
    w.records();
    for _ in 1..20 {
        let out = w.run(1);
        assert_eq!(out.mode, Mode::Maneuver(law), "tick {}", w.tick - 1);
        assert!(!out.faults.contains(Faults::STALE_ALPHA));
    }
    let (tick, out) = first_stop(&mut w, 5).expect("stopped");
    assert_eq!(tick, last + 20);
    assert_eq!(out.mode, Mode::Hold);
    assert!(out.faults.contains(Faults::STALE_ALPHA));
    let stop = w
        .records()
        .into_iter()
        .find(|r| r.reason == Reason::Stop(StopReason::StaleAlpha))
        .map(|r| (r.tick.count(), r.mode_code));
    assert_eq!(stop, Some((last + 20, Mode::Hold.code())));
}

/// α readings that arrive every tick but are 19 ticks old keep the law flying (fresh:
/// 19 < 20; before, the tracker measured the gap to the arrival and restarted on every
/// reading, so the law stopped as `NotConverged` at once). Readings 20 ticks old are
/// refused, and α goes stale on the next tick: the last accepted reading, taken 19 ticks
/// before it arrived, is then 20 ticks old.
#[test]
fn maneuver_alpha_age_below_timeout_flies_at_timeout_stale() {
    let mut w = default_world();
    let law = Maneuver::AdvancePerigee;
    w.command(Telecommand::Engage(law));
    w.alpha_age_ticks = 19;
    let out = w.run(60);
    assert_eq!(out.mode, Mode::Maneuver(law), "{:?}", w.records());
    assert!(!out.faults.contains(Faults::STALE_ALPHA));
    let last = w.tick - 1;
    w.alpha_age_ticks = 20;
    let (tick, out) = first_stop(&mut w, 30).expect("stopped");
    assert_eq!((tick, out.mode), (last + 1, Mode::Hold));
    assert!(out.faults.contains(Faults::STALE_ALPHA));
}

/// The encoder falls silent after its reading of tick t: the law flies through t + 9
/// and stops at t + 10 (`length_timeout_ticks`), with `STALE_LENGTH` and
/// `Stop(StaleLength)` logged in that tick; the winch then decelerates to a stop on the
/// dead-reckoned length.
#[test]
fn maneuver_length_silent_stale_at_timeout_not_before() {
    let mut w = default_world();
    let law = Maneuver::RaiseApsides;
    w.command(Telecommand::Engage(law));
    w.run(30);
    let last = w.tick - 1;
    w.encoder_ok = false;
    w.records();
    for _ in 1..10 {
        let out = w.run(1);
        assert_eq!(out.mode, Mode::Maneuver(law), "tick {}", w.tick - 1);
        assert!(!out.faults.contains(Faults::STALE_LENGTH));
    }
    let (tick, out) = first_stop(&mut w, 5).expect("stopped");
    assert_eq!((tick, out.mode), (last + 10, Mode::Hold));
    assert!(out.faults.contains(Faults::STALE_LENGTH));
    let stop = w
        .records()
        .into_iter()
        .find(|r| r.reason == Reason::Stop(StopReason::StaleLength))
        .map(|r| r.tick.count());
    assert_eq!(stop, Some(last + 10));
    let out = w.run(40);
    assert_eq!(out.command, WinchCommand::Hold);
}

/// At rest in idle, encoder readings 9 ticks old are fresh and 10 ticks old are stale
/// at once (the reading's own age counts, not its arrival).
#[test]
fn idle_length_reading_age_at_timeout_stale() {
    let mut w = default_world();
    w.encoder_age_ticks = 9;
    for _ in 0..20 {
        assert!(!w.run(1).faults.contains(Faults::STALE_LENGTH));
    }
    w.encoder_age_ticks = 10;
    assert!(w.run(1).faults.contains(Faults::STALE_LENGTH));
    w.encoder_age_ticks = 9;
    assert!(!w.run(1).faults.contains(Faults::STALE_LENGTH));
}

/// The orbit uplinked at tick 0 with `orbit_timeout_ticks` = 50: the law flies through
/// tick 49 on it and stops at tick 50 (`STALE_ORBIT`, `Stop(StaleOrbit)` logged then).
#[test]
fn maneuver_orbit_stale_at_timeout_not_before() {
    let mut w = World::new(Config {
        orbit_timeout_ticks: 50,
        ..Config::default()
    });
    let law = Maneuver::RaiseApsides;
    assert_eq!(
        w.command(Telecommand::Engage(law)).mode,
        Mode::Maneuver(law)
    );
    while w.tick < 49 {
        w.run(1);
    }
    let out = w.run(1);
    assert_eq!(out.mode, Mode::Maneuver(law), "tick 49");
    assert!(out.orbit.is_some() && !out.faults.contains(Faults::STALE_ORBIT));
    w.records();
    let out = w.run(1);
    assert_eq!(out.mode, Mode::Hold, "tick 50");
    assert!(out.orbit.is_none() && out.faults.contains(Faults::STALE_ORBIT));
    let stop = w
        .records()
        .into_iter()
        .find(|r| r.reason == Reason::Stop(StopReason::StaleOrbit))
        .map(|r| r.tick.count());
    assert_eq!(stop, Some(50));
}

/// An over-limit tension 9 ticks old (below `tension_timeout_ticks` = 10) trips the
/// limit: safe, `OverLimit(Tension)` logged; the same tension 10 ticks old is ignored and
/// the law flies on.
#[test]
fn maneuver_tension_age_below_timeout_trips_at_timeout_ignored() {
    let law = Maneuver::AdvancePerigee;
    let mut w = default_world();
    w.command(Telecommand::Engage(law));
    w.tension_n = 2_500.0;
    w.tension_age_ticks = 10;
    let out = w.run(5);
    assert_eq!(out.mode, Mode::Maneuver(law));
    assert!(!out.faults.contains(Faults::TENSION));
    w.tension_age_ticks = 9;
    let out = w.run(1);
    assert_eq!(out.mode, Mode::Safe);
    assert!(out.faults.contains(Faults::TENSION));
    assert!(
        w.records()
            .iter()
            .any(|r| r.reason == Reason::OverLimit(Limit::Tension))
    );
}

/// A NaN α while a law flies: hold at once, `NON_FINITE` flagged, `Stop(NonFinite)`
/// logged in that tick.
#[test]
fn maneuver_nan_input_holds_and_flags() {
    let mut w = default_world();
    w.command(Telecommand::Engage(Maneuver::RegressPerigee));
    w.records();
    w.alpha_value = Some(f32::NAN);
    let tick = w.tick;
    let out = w.run(1);
    assert_eq!(out.mode, Mode::Hold);
    assert!(out.faults.contains(Faults::NON_FINITE));
    assert!(
        w.records()
            .iter()
            .any(|r| r.reason == Reason::Stop(StopReason::NonFinite)
                && r.tick.count() == tick
                && r.mode_code == Mode::Hold.code())
    );
}
