//! Safety on the full dynamics: every injected fault ends in the documented reaction and
//! appears in the command log with its reason; the same run twice is bit-identical; a
//! damaged log is read up to its last valid record.

use tether_controller::log::{Damage, DecodeError, HEADER_LEN, RECORD_LEN, Reason, field};
use tether_controller::{Limit, StopReason};
use tether_sim::logbook::Log;
use tether_sim::scenario::{self, FaultKind, Scenario, TimedFault};
use tether_sim::sil::{Flight, RunOptions, fly};

fn raise(duration_s: f64) -> Scenario {
    let mut s = scenario::builtin("raise-apsides").expect("built-in");
    s.duration_s = duration_s;
    s
}

fn flown(s: &Scenario) -> Flight {
    fly(
        s,
        &RunOptions {
            sample_period_s: 1.0,
            progress: None,
            interrupt: None,
        },
    )
    .expect("run starts")
}

fn fault(kind: FaultKind, at_s: f64, duration_s: f64, magnitude: f64) -> TimedFault {
    TimedFault {
        at_s,
        kind,
        duration_s,
        magnitude,
    }
}

/// Time of the first record with this reason, s.
fn first(flight: &Flight, reason: Reason) -> Option<f64> {
    first_tick_after(flight, reason, 0).map(|tick| tick as f64 * flight.tick_s)
}

/// The tick of the first record with `reason` at or after tick `from`.
fn first_tick_after(flight: &Flight, reason: Reason, from: u64) -> Option<u64> {
    flight
        .records
        .iter()
        .map(|r| (r.tick.count(), r.reason))
        .find(|&(tick, r)| r == reason && tick >= from)
        .map(|(tick, _)| tick)
}

/// After a stop the mode is hold and the commanded reel speed falls monotonically to zero
/// (the winch cannot stop faster than its acceleration limit), then stays there.
fn assert_holds_after(f: &Flight, s: &Scenario, from_s: f64, until_s: f64) {
    let stop_within = s.winch.rate_max_m_s / s.winch.accel_max_m_s2 + 1.0;
    let mut last = f64::INFINITY;
    for row in f
        .rows
        .iter()
        .filter(|r| r.t_s > from_s + 0.5 && r.t_s < until_s)
    {
        assert_eq!(row.mode, "hold", "at {} s", row.t_s);
        let speed = row.command_rate_m_s.abs();
        assert!(
            speed <= last,
            "reel speed rose to {speed} m/s at {} s",
            row.t_s
        );
        if row.t_s > from_s + stop_within {
            assert_eq!(row.command, "hold", "still moving at {} s", row.t_s);
        }
        last = speed;
    }
}

/// α lost for 300 s from tick F = 28 000 (2 800 s), in the middle of a transition. The
/// last reading arrives at tick F − 1 with age L (`alpha_latency_ticks`, taken at
/// F − 1 − L) and no random dropout before it (probability set to 0), so the estimate is
/// fresh while its age is below T = `alpha_timeout_ticks`: `Stop(StaleAlpha)` is logged
/// at exactly tick F − 1 − L + T, not one tick earlier (`<` against `<=` in the age test)
/// nor later, and the length is held for the rest of the dropout.
#[test]
fn raise_stale_alpha_holds_the_tether() {
    let mut s = raise(3_600.0);
    s.sensors.alpha_dropout_probability = 0.0;
    s.faults
        .push(fault(FaultKind::AlphaDropout, 2_800.0, 300.0, 0.0));
    let f = flown(&s);
    let from = (2_800.0 / f.tick_s).round() as u64;
    let taken = from - 1 - u64::from(s.sensors.alpha_latency_ticks);
    let stale = first_tick_after(&f, Reason::Stop(StopReason::StaleAlpha), from);
    assert_eq!(
        stale,
        Some(taken + u64::from(s.controller.alpha_timeout_ticks))
    );
    let at = stale.expect("stale α logged") as f64 * f.tick_s;
    assert_holds_after(&f, &s, at, 3_100.0);
}

/// No orbit update after the one at tick 0 (the loss starts at 1 s, before the next
/// uplink): the orbit's age counts from its arrival, so `Stop(StaleOrbit)` is logged at
/// exactly tick `orbit_timeout_ticks` (6 000, 600 s), not one tick earlier or later, and
/// the tether is held.
#[test]
fn raise_stale_orbit_holds_the_tether() {
    let mut s = raise(1_800.0);
    s.controller.orbit_timeout_ticks = 6_000;
    s.faults.push(fault(FaultKind::OrbitLoss, 1.0, 0.0, 0.0));
    let f = flown(&s);
    assert!(
        s.sensors.orbit_update_period_s == 0.0 || s.sensors.orbit_update_period_s > 1.0,
        "an uplink falls before the loss"
    );
    let stale = first_tick_after(&f, Reason::Stop(StopReason::StaleOrbit), 0);
    assert_eq!(stale, Some(6_000));
    assert_holds_after(&f, &s, 600.0, s.duration_s);
}

/// A tension reading above the limit sends the controller to safe mode on that tick, logged
/// as `OverLimit(Tension)`.
#[test]
fn raise_tension_spike_ends_in_safe_mode() {
    let mut s = raise(1_200.0);
    s.faults
        .push(fault(FaultKind::TensionSpike, 600.0, 5.0, 2.0e9));
    let f = flown(&s);
    let at = first(&f, Reason::OverLimit(Limit::Tension)).expect("over-limit logged");
    assert!(
        (600.0..=600.2).contains(&at),
        "tension limit logged at {at} s"
    );
    assert_eq!(f.rows.last().map(|r| r.mode.as_str()), Some("safe"));
}

/// A 2e9 N tension spike from tick S = 6 000 (600 s) while the tension readings arrive
/// L ticks late with that age (`tension-late` from 590 s): with L one tick younger than
/// T = `tension_timeout_ticks` the spike is believed and `OverLimit(Tension)` is logged at
/// exactly tick S + L, the tick it arrives; with L = T it is ignored as stale (the
/// tension check reads `age < T`), no over-limit is logged and the law flies on. Catches
/// the age test's `<` turned into `<=` and a late reading passed on with age 0 (each
/// planted: the second run goes safe at 601 s).
#[test]
fn raise_late_tension_trips_only_while_younger_than_the_timeout() {
    let late = |ticks: u32| {
        let mut s = raise(1_200.0);
        s.faults
            .push(fault(FaultKind::TensionSpike, 600.0, 5.0, 2.0e9));
        s.faults.push(fault(
            FaultKind::TensionLate,
            590.0,
            100.0,
            f64::from(ticks),
        ));
        (flown(&s), s)
    };
    let timeout = raise(0.0).controller.tension_timeout_ticks;
    let (f, s) = late(timeout - 1);
    let spike = (600.0 / f.tick_s).round() as u64;
    assert_eq!(
        first_tick_after(&f, Reason::OverLimit(Limit::Tension), 0),
        Some(spike + u64::from(s.controller.tension_timeout_ticks) - 1)
    );
    assert_eq!(f.rows.last().map(|r| r.mode.as_str()), Some("safe"));
    let (f, _) = late(timeout);
    assert_eq!(first(&f, Reason::OverLimit(Limit::Tension)), None);
    assert!(f.outcome.is_nominal(), "{}", f.outcome);
}

/// The plant's own tension trips the limit, no spike injected: the first retrieval of
/// raise-apsides (180 → 20 km from 10 s) spins the tether up to a peak tension of 85 MN
/// (measured 8.5e7 N, the bound 3 % around it) at the short length. With the limit at
/// 90 % of that peak the controller goes to safe mode on the very tick whose tension
/// reading (the Eq 17 truth the sensor passes on) first exceeds the limit, logs
/// `OverLimit(Tension)` once, deploys toward l_max and ends the run in safe mode. The
/// built-in limit of 1e9 N is 12 times the peak and never trips.
#[test]
fn raise_own_tension_over_limit_ends_in_safe_mode() {
    let fly_every_tick = |s: &Scenario| {
        fly(
            s,
            &RunOptions {
                sample_period_s: 0.1,
                progress: None,
                interrupt: None,
            },
        )
        .expect("run starts")
    };
    let free = fly_every_tick(&raise(1_000.0));
    let peak = free.rows.iter().map(|r| r.tension_n).fold(0.0, f64::max);
    assert!((peak / 8.5e7 - 1.0).abs() < 0.03, "peak tension {peak} N");
    assert!(first(&free, Reason::OverLimit(Limit::Tension)).is_none());
    let mut s = raise(1_000.0);
    s.controller.tension_max_n = 0.9 * peak;
    let limit = s.controller.tension_max_n as f32;
    let over = free
        .rows
        .iter()
        .find(|r| r.tension_n as f32 > limit)
        .map(|r| r.t_s)
        .expect("the free run passes the limit");
    let f = fly_every_tick(&s);
    assert!(f.faults_injected == 0 && s.faults.is_empty());
    let at = first(&f, Reason::OverLimit(Limit::Tension)).expect("over-limit logged");
    assert!(
        (at - over).abs() < 1e-6,
        "logged at {at} s, over the limit at {over} s"
    );
    let logged = f
        .records
        .iter()
        .filter(|r| r.reason == Reason::OverLimit(Limit::Tension))
        .count();
    assert_eq!(logged, 1);
    let after: Vec<_> = f.rows.iter().filter(|r| r.t_s > at + 1.0).collect();
    assert!(after.iter().all(|r| r.mode == "safe"));
    assert!(after.iter().any(|r| r.command == "deploy"));
}

/// The winch stalls at 2 900 s, in the cruise of the deployment at apogee (planned
/// 400 m/s). The runner's stall commands 0 m/s to the winch model, which brakes at its
/// 2 m/s² limit, so the encoder rate falls 0.2 m/s per tick below the plan. With the
/// default band (0.5 m/s + a·Δt = 0.7 m/s) the fourth reading after the stall is the first
/// off plan (0.8 m/s), and the ninth, after `winch_tracking_ticks` = 5 more, raises the
/// fault: `OverLimit(WinchTracking)` is logged at exactly 2 900.9 s (the tick is an
/// integer: no tolerance), and the run ends in safe mode. Before the stall no tracking
/// fault is logged (the healthy winch stays within 0.16 m/s of the plan).
#[test]
fn raise_winch_stall_ends_in_safe_mode() {
    let mut s = raise(3_000.0);
    s.faults
        .push(fault(FaultKind::WinchStall, 2_900.0, 100.0, 0.0));
    let f = flown(&s);
    let before = f
        .rows
        .iter()
        .find(|r| (r.t_s - 2_899.0).abs() < 1e-6)
        .expect("row at 2 899 s");
    assert_eq!(before.mode, "raise-apsides");
    assert!(
        (before.command_rate_m_s - 400.0).abs() < 1e-3,
        "not cruising: {} m/s",
        before.command_rate_m_s
    );
    let records: Vec<_> = f
        .records
        .iter()
        .filter(|r| r.reason == Reason::OverLimit(Limit::WinchTracking))
        .map(|r| r.tick.count())
        .collect();
    assert_eq!(
        records.first(),
        Some(&29_009),
        "logged at ticks {records:?}"
    );
    assert_eq!(
        f.records
            .iter()
            .find(
                |r| r.tick.count() == 29_009 && r.reason == Reason::OverLimit(Limit::WinchTracking)
            )
            .map(|r| r.mode_code),
        Some(10)
    );
    assert!(
        f.rows
            .iter()
            .filter(|r| r.t_s > 2_901.0)
            .all(|r| r.mode == "safe")
    );
}

/// The drum slips at 2 900 s, in the same cruise: it reels half as fast as driven (200 m/s
/// short of the 400 m/s plan). The winch model reaches the slipped rate at its 2 m/s²
/// limit, as it does for the stall, so the rate leaves the 0.7 m/s band at the same
/// reading and `OverLimit(WinchTracking)` is logged at the same tick, 2 900.9 s; then
/// safe mode.
#[test]
fn raise_winch_slip_ends_in_safe_mode() {
    let mut s = raise(3_000.0);
    s.faults
        .push(fault(FaultKind::WinchSlip, 2_900.0, 100.0, 0.5));
    let f = flown(&s);
    let at = first(&f, Reason::OverLimit(Limit::WinchTracking)).expect("slip detected");
    assert!((at - 2_900.9).abs() < 1e-6, "slip logged at {at} s");
    assert!(
        f.rows
            .iter()
            .filter(|r| r.t_s > at + 0.5)
            .all(|r| r.mode == "safe")
    );
}

/// Raising with orbit uplinks only every 3 h and the perigee floor 4.86 km below the
/// initial perigee (449 km): the mean perigee falls about 1 km/h, so it would cross the
/// floor about 5 h in, between the uplinks at 3 h and 6 h. A check of the last uplinked
/// perigee one orbit ahead would not see it: at the 3 h uplink the osculating perigee less
/// one orbit's fall (measured from the orbit means) is still above the floor. The
/// look-ahead predicts the perigee from the uplink's age and the bound ṙ_max (Eqs 27–28):
/// `Stop(PerigeeFloor)` is logged after the 3 h uplink (measured 12 088 s), the tether is
/// held from then on, and no orbit-mean perigee a(1 − e) − R of the 6 h run goes below
/// the floor (lowest measured 450.7 km).
#[test]
fn raise_perigee_floor_predicted_between_uplinks() {
    let floor = 449_000.0;
    let mut s = raise(6.0 * 3_600.0);
    s.sensors.orbit_update_period_s = 3.0 * 3_600.0;
    s.controller.perigee_floor_altitude_m = floor;
    let f = flown(&s);
    let radius = s.body.radius_m;
    let perigees: Vec<f64> = f
        .means
        .iter()
        .map(|m| m.a_m * (1.0 - m.e) - radius)
        .collect();
    assert!(perigees.len() >= 3, "{} orbit means", perigees.len());
    let lowest = perigees.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(lowest > floor, "mean perigee {lowest} m below the floor");

    let fall_per_orbit = perigees[0] - perigees[1];
    let uplink = f
        .rows
        .iter()
        .find(|r| (r.t_s - 10_800.0).abs() < 1e-6)
        .expect("row at the 3 h uplink");
    let uplinked = uplink.a_m * (1.0 - uplink.e) - radius;
    assert!(
        uplinked - fall_per_orbit > floor,
        "a last-uplink check alone would stop here too, so the run proves nothing: {uplinked} − {fall_per_orbit} m"
    );

    let stop =
        first(&f, Reason::Stop(StopReason::PerigeeFloor)).expect("perigee floor stop logged");
    assert!(
        stop > 10_800.0 && stop < s.duration_s,
        "stopped at {stop} s"
    );
    assert_holds_after(&f, &s, stop, s.duration_s);
}

/// Two runs of one scenario and seed give the same log bytes and the same time series,
/// bit for bit (sensor noise and dropouts on).
#[test]
fn same_scenario_and_seed_give_identical_outputs() {
    let s = raise(900.0);
    let (a, b) = (flown(&s), flown(&s));
    assert_eq!(a.log, b.log);
    assert_eq!(a.rows.len(), b.rows.len());
    for (x, y) in a.rows.iter().zip(&b.rows) {
        let bits = |r: &tether_sim::sil::Row| {
            [
                r.t_s,
                r.rho_m,
                r.alpha_rad,
                r.length_m,
                r.a_m,
                r.energy_j_kg,
            ]
            .map(f64::to_bits)
        };
        assert_eq!(bits(x), bits(y));
    }
    let mut other = s.clone();
    other.seed += 1;
    assert_ne!(
        flown(&other).log,
        a.log,
        "the seed reaches the sensor noise"
    );
}

/// A damaged log loses only what is damaged. A log cut inside its fourth record keeps
/// three records and reports the rest as `Truncated` from the byte where the fourth
/// starts. A flipped mantissa bit of the second record's length (a value every field
/// check accepts: only the CRC sees it) loses that record alone, reported as
/// `BadChecksum` over its 52 bytes, and every later record is read. Header damage that
/// only the CRC sees (a bit of l_max, of μ, of the tension limit) refuses the header
/// with `BadChecksum`; a bit of the version is `UnsupportedVersion`.
#[test]
fn damaged_logs_lose_only_the_damaged_record() {
    let f = flown(&raise(900.0));
    assert!(f.records.len() >= 4, "{} records", f.records.len());
    let whole = Log::parse(&f.log).expect("header");
    assert!(whole.is_complete());
    assert_eq!(whole.records.len(), f.records.len());

    let cut = &f.log[..HEADER_LEN + 3 * RECORD_LEN + 17];
    let log = Log::parse(cut).expect("header");
    assert_eq!(log.records.len(), 3);
    let at = HEADER_LEN + 3 * RECORD_LEN;
    assert_eq!(
        log.damage,
        [Damage {
            start: at,
            end: at + 17,
            error: DecodeError::Truncated
        }]
    );

    let mut flipped = f.log.clone();
    let second = HEADER_LEN + RECORD_LEN;
    flipped[second + field::record::LENGTH.start] ^= 0x01;
    let log = Log::parse(&flipped).expect("header");
    assert_eq!(log.records.len(), f.records.len() - 1);
    assert_eq!(log.records[0], f.records[0]);
    assert_eq!(log.records[1..], f.records[2..]);
    assert_eq!(
        log.damage,
        [Damage {
            start: second,
            end: second + RECORD_LEN,
            error: DecodeError::BadChecksum
        }]
    );

    for byte in [25, 43, 62] {
        let mut bad_header = f.log.clone();
        bad_header[byte] ^= 1;
        assert_eq!(
            Log::parse(&bad_header).map(|_| ()).unwrap_err(),
            DecodeError::BadChecksum,
            "header byte {byte}"
        );
    }
    let mut bad_version = f.log.clone();
    bad_version[4] ^= 1;
    assert_eq!(
        Log::parse(&bad_version).map(|_| ()).unwrap_err(),
        DecodeError::UnsupportedVersion
    );
}

/// Every built-in scenario's command log reads back complete with the flight code's own
/// decoder (a mode code the decoder did not know once made the reel-to log "malformed").
#[test]
fn every_builtin_log_reads_back_complete() {
    for (name, _) in scenario::BUILTIN {
        let mut s = scenario::builtin(name).expect("built-in");
        s.duration_s = s.duration_s.min(600.0);
        let f = flown(&s);
        let log = Log::parse(&f.log).expect("header");
        assert!(log.is_complete(), "{name}: {:?}", log.damage);
        assert_eq!(log.records.len(), f.records.len(), "{name}");
    }
}
