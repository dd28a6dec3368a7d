//! The `reset` fault in closed loop (SIL): the flight computer loses power after a tick's
//! step, while its snapshot is written to flash (cut after any byte), stays off while
//! the drive brakes the reel, and is rebuilt from the flash. A short outage resumes the
//! maneuver, which finishes at its target, and the ground's log runs on without a lost
//! or repeated record; a tick whose save was cut is lost whole (its engage is neither
//! flown nor reported); an outage of `alpha_timeout_ticks` or more holds with
//! `StaleSnapshot` logged; a power loss before any snapshot reached the flash starts
//! again in hold with `DamagedSnapshot` logged. Every command stays finite and within the
//! rate limit, and the tether within its length limits, across every reset.

use tether_controller::log::Reason;
use tether_controller::{Restored, Staleness, StopReason};
use tether_sim::outcome::Outcome;
use tether_sim::scenario::{
    self, FaultKind, Scenario, SelectableMode, TelecommandKind, TimedFault, TimedTelecommand,
};
use tether_sim::sil::{Flight, RunOptions, fly};

const V_MAX_M_S: f64 = 50.0;
const A_MAX_M_S2: f64 = 2.0;
const TARGET_M: f64 = 21_000.0;

/// `realistic-winch` (20–25 km) with a 50 m/s, 2 m/s² winch, reeling from 25 km to 21 km
/// from t = 10 s (about 90 s of reeling), for 200 s, with `faults`.
fn reel(faults: &[TimedFault]) -> Scenario {
    let mut s = scenario::builtin("realistic-winch").expect("built-in");
    s.duration_s = 200.0;
    s.winch.rate_max_m_s = V_MAX_M_S;
    s.winch.accel_max_m_s2 = A_MAX_M_S2;
    s.telecommands = vec![TimedTelecommand {
        at_s: 10.0,
        command: TelecommandKind::Select,
        mode: Some(SelectableMode::ReelTo),
        target: Some(TARGET_M),
    }];
    s.faults = faults.to_vec();
    s.validate().expect("valid scenario");
    s
}

fn reset(at_s: f64, duration_s: f64, bytes: f64) -> TimedFault {
    TimedFault {
        at_s,
        kind: FaultKind::Reset,
        duration_s,
        magnitude: bytes,
    }
}

fn flown(s: &Scenario) -> Flight {
    let options = RunOptions {
        sample_period_s: 0.0,
        progress: None,
        interrupt: None,
    };
    fly(s, &options).expect("flies")
}

/// Commands finite and within the rate limit, the tether within [l_min − 5 cm, l_max +
/// 5 cm] on every tick.
fn assert_inside_limits(f: &Flight) {
    for r in &f.rows {
        let v = r.command_rate_m_s;
        assert!(
            v.is_finite() && v.abs() <= V_MAX_M_S * (1.0 + 1e-6),
            "{v} at {} s",
            r.t_s
        );
        assert!(
            (20_000.0 - 0.05..=25_000.0 + 0.05).contains(&r.length_m),
            "l = {} at {} s",
            r.length_m,
            r.t_s
        );
    }
}

/// The ground's log runs on: sequence numbers consecutive from 0, no record lost or
/// repeated.
fn assert_log_continuous(f: &Flight) {
    for (i, r) in f.records.iter().enumerate() {
        assert_eq!(r.sequence, i as u32, "{:?}", f.records);
    }
}

fn reached(f: &Flight) -> bool {
    f.records.iter().any(|r| r.reason == Reason::TargetReached)
}

/// Power lost at ticks spread over the run (before the engage, while accelerating, at
/// full speed, while braking into the target, after it), each cut at a different byte of
/// its snapshot save (0: nothing of it written; 1 000 000: all of it), off for 0 to 1.8 s:
/// every restart resumes (the snapshot is as old as the outage plus one tick, two when
/// the save was cut: at most 20 ticks, under the 2 s timeout; 1.9 s with a cut save is
/// stale), the reel-to finishes within 1 m of its target, the
/// log runs on and the limits hold. Catches a restore that loses the mode, the orbit or
/// the log's sequence, and a save that a cut write damages (planted: the store erasing
/// its pages before writing; the cut runs then restart `DamagedSnapshot` and never reach
/// the target).
#[test]
fn power_loss_at_any_tick_resumes_and_finishes() {
    let cases = [
        (5.0, 0.0, 1_000_000.0),
        (10.0, 0.3, 1_000_000.0),
        (12.3, 1.0, 17.0),
        (30.7, 1.8, 600.0),
        (55.1, 0.5, 2_999.0),
        (77.7, 0.1, 1_200.0),
        (92.4, 1.5, 3.0),
        (99.9, 0.2, 2_500.0),
        (150.0, 1.0, 40.0),
    ];
    for (at_s, duration_s, bytes) in cases {
        let f = flown(&reel(&[reset(at_s, duration_s, bytes)]));
        assert_eq!(f.restores.len(), 1, "at {at_s} s");
        let (boot_s, restored) = f.restores[0];
        assert!(
            matches!(restored, Restored::Resumed { age_ticks } if age_ticks <= 20),
            "at {at_s} s: {restored:?} at {boot_s} s"
        );
        assert!(
            reached(&f),
            "at {at_s} s: target not reached: {:?}",
            f.outcome
        );
        let end = f.rows.last().expect("rows").length_m;
        assert!(
            (end - TARGET_M).abs() <= 1.0,
            "at {at_s} s: ends at {end} m"
        );
        assert_log_continuous(&f);
        assert_inside_limits(&f);
    }
}

/// The records before a resumed reset are those of the same flight without the reset
/// (nothing logged is lost or rewritten), and the maneuver ends at the same length.
#[test]
fn resumed_log_matches_the_flight_without_reset() {
    let plain = flown(&reel(&[]));
    let f = flown(&reel(&[reset(40.0, 0.5, 1_000.0)]));
    let before: Vec<_> = f.records.iter().filter(|r| r.tick.count() <= 400).collect();
    let plain_before: Vec<_> = plain
        .records
        .iter()
        .filter(|r| r.tick.count() <= 400)
        .collect();
    assert_eq!(before, plain_before);
    let end = |f: &Flight| f.rows.last().expect("rows").length_m;
    assert!(
        (end(&f) - end(&plain)).abs() <= 1.0,
        "{} {}",
        end(&f),
        end(&plain)
    );
}

/// Off for 3 s, longer than `alpha_timeout_ticks` (2 s): the snapshot is stale. The
/// controller holds from its boot with `Stop(StaleSnapshot)` logged at the boot tick,
/// the run's outcome names it, the log runs on, the reel stops within the limits.
#[test]
fn long_outage_holds_with_stale_snapshot() {
    let f = flown(&reel(&[reset(40.0, 3.0, 1_000_000.0)]));
    assert_eq!(
        f.restores,
        vec![(43.1, Restored::Stale(Staleness::TooOld { age_ticks: 31 }))]
    );
    let stale = f
        .records
        .iter()
        .find(|r| r.reason == Reason::Stop(StopReason::StaleSnapshot))
        .expect("logged");
    assert_eq!(stale.tick.count(), 431);
    assert!(!reached(&f));
    assert_log_continuous(&f);
    assert_inside_limits(&f);
    let last = f.rows.last().expect("rows");
    assert_eq!(last.mode, "hold");
    assert!(
        last.command_rate_m_s.abs() < 1e-9,
        "{}",
        last.command_rate_m_s
    );
}

/// Power lost during the very first save (tick 0, nothing written): the flash holds no
/// snapshot, so the controller restarts in hold, its log opening with
/// `Stop(DamagedSnapshot)` at sequence 0 (the tick-0 records died with the cut save:
/// the ground never had them). The orbit uplinked at tick 0 was lost with them, so the
/// engage at 10 s is refused `StaleOrbit`, logged. Catches a restart that resumes from
/// nothing (idle, no record) or loses the reason.
#[test]
fn power_loss_before_any_snapshot_starts_in_hold() {
    let f = flown(&reel(&[reset(0.0, 0.5, 0.0)]));
    assert_eq!(f.restores.len(), 1);
    assert!(
        matches!(f.restores[0].1, Restored::Damaged(_)),
        "{:?}",
        f.restores
    );
    let first = &f.records[0];
    assert_eq!(first.reason, Reason::Stop(StopReason::DamagedSnapshot));
    assert_eq!(
        (first.sequence, first.mode_code, first.tick.count()),
        (0, 1, 6)
    );
    assert!(
        matches!(&f.outcome, Outcome::LawRefused { reason, .. } if reason == "StaleOrbit"),
        "{:?}",
        f.outcome
    );
    assert_log_continuous(&f);
    assert_inside_limits(&f);
}

/// Power lost in the tick an engage arrives, before any byte of that tick's snapshot is
/// written: the tick is lost whole. The restored controller is idle, as before the
/// engage; the ground's log has no record of the accepted engage (it died with the
/// save) and runs on without a gap; the ground's engage sent again at 20 s flies and
/// finishes. Catches records sent before their state is in flash (the ground would hold
/// an accepted engage the controller forgot, and the sequence would repeat).
#[test]
fn a_cut_save_loses_its_tick_whole() {
    let mut s = reel(&[reset(10.0, 0.3, 0.0)]);
    let again = TimedTelecommand {
        at_s: 20.0,
        ..s.telecommands[0]
    };
    s.telecommands.push(again);
    let f = flown(&s);
    assert_eq!(f.restores, vec![(10.4, Restored::Resumed { age_ticks: 5 })]);
    let engages: Vec<u64> = f
        .records
        .iter()
        .filter(|r| matches!(r.reason, Reason::Telecommand(..)))
        .map(|r| r.tick.count())
        .collect();
    assert_eq!(engages, [200]);
    assert!(reached(&f));
    assert_log_continuous(&f);
    assert_inside_limits(&f);
}
