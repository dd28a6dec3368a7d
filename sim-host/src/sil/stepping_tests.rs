//! Free stepping against the exact-stop reference: every built-in flown both ways side by
//! side, tick by tick, the controller's inputs and decisions compared.

use super::{Lockstep, RunOptions, Sensed};
use crate::Stepping;
use crate::scenario::{BUILTIN, Scenario, builtin, controller_config};
use tether_controller::log::Record;
use tether_controller::{Controller, Inputs, OrbitUpdate};

/// How far two runs' inputs were apart over a flight.
#[derive(Debug, Default)]
struct Apart {
    ticks: u64,
    /// Ticks whose inputs differ in any bit.
    ticks_differing: u64,
    /// Largest differences, in units of each input's quantum (see [`compare`]).
    alpha_quanta: f64,
    length_quanta: f64,
    rate_quanta: f64,
    tension_quanta: f64,
    /// Largest relative difference of an uplinked orbit value (a, e, ω, M; position,
    /// velocity).
    orbit_rel: f64,
    /// Largest relative difference of the truth's energy E − W bookkeeping.
    energy_rel: f64,
    /// Largest difference of a logged estimate (α, f, l) between the runs' records, f32
    /// units in the last place.
    logged_ulps: f64,
    /// Accepted plant steps, exact and free.
    steps: (u64, u64),
}

/// The resolution of the α reading (an `f32` in [0, 2π)): its spacing just below 2π,
/// 4.8e-7 rad (finer near 0, where it means nothing: the noise and the tolerance are
/// absolute).
const ALPHA_QUANTUM_RAD: f64 = 4.768_371_582_031_25e-7;

/// One f32 unit in the last place at `x`.
fn ulp(x: f32) -> f64 {
    let x = x.abs();
    f64::from(f32::from_bits(x.to_bits() + 1) - x)
}

/// Difference of two f32 readings in units of the f32 spacing there.
fn in_ulps(a: f32, b: f32) -> f64 {
    (f64::from(a) - f64::from(b)).abs() / ulp(a.abs().max(b.abs()))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// Compares one tick's inputs (presence and age exactly; values in quanta: α in
/// [`ALPHA_QUANTUM_RAD`], rate and tension in f32 units in the last place, the length in
/// encoder quanta, or f32 units without an encoder quantum) and folds the distances into
/// `apart`.
fn compare(apart: &mut Apart, quantum_m: f64, exact: &Inputs, free: &Inputs) {
    apart.ticks += 1;
    if exact != free {
        apart.ticks_differing += 1;
    }
    assert_eq!(exact.telecommand, free.telecommand);
    match (exact.alpha_rad, free.alpha_rad) {
        (Some(a), Some(b)) => {
            assert_eq!(a.age_ticks, b.age_ticks);
            let apart_rad = f64::from(a.value - b.value).abs();
            apart.alpha_quanta = apart.alpha_quanta.max(apart_rad / ALPHA_QUANTUM_RAD);
        }
        (a, b) => assert_eq!(a, b, "α present in one run only"),
    }
    match (exact.tether, free.tether) {
        (Some(a), Some(b)) => {
            assert_eq!(a.age_ticks, b.age_ticks);
            let length = if quantum_m > 0.0 {
                f64::from(a.value.length_m - b.value.length_m).abs() / quantum_m
            } else {
                in_ulps(a.value.length_m, b.value.length_m)
            };
            apart.length_quanta = apart.length_quanta.max(length);
            apart.rate_quanta = apart
                .rate_quanta
                .max(in_ulps(a.value.rate_m_s, b.value.rate_m_s));
        }
        (a, b) => assert_eq!(a, b, "encoder reading in one run only"),
    }
    match (exact.tension_n, free.tension_n) {
        (Some(a), Some(b)) => {
            apart.tension_quanta = apart.tension_quanta.max(in_ulps(a.value, b.value));
        }
        (a, b) => assert_eq!(a, b, "tension in one run only"),
    }
    let orbit = match (exact.orbit, free.orbit) {
        (Some(OrbitUpdate::Elements(a)), Some(OrbitUpdate::Elements(b))) => {
            assert_eq!(a.epoch, b.epoch);
            [
                rel(a.semi_major_axis_m, b.semi_major_axis_m),
                rel(a.eccentricity, b.eccentricity),
                (a.argument_of_perigee_rad - b.argument_of_perigee_rad).abs(),
                (a.mean_anomaly_rad - b.mean_anomaly_rad).abs(),
            ]
            .into_iter()
            .fold(0.0, f64::max)
        }
        (Some(OrbitUpdate::Fix(a)), Some(OrbitUpdate::Fix(b))) => {
            assert_eq!(a.epoch, b.epoch);
            (0..2)
                .map(|i| {
                    rel(a.position_m[i], b.position_m[i])
                        .max(rel(a.velocity_m_s[i], b.velocity_m_s[i]))
                })
                .fold(0.0, f64::max)
        }
        (None, None) => 0.0,
        (a, b) => panic!("orbit updates differ in kind: {a:?} / {b:?}"),
    };
    apart.orbit_rel = apart.orbit_rel.max(orbit);
}

/// Checks that two records log the same decision (tick, sequence, mode, command, step,
/// reason, faults: bit for bit) and returns how far their logged estimates are apart, in
/// f32 units in the last place.
fn same_decision(a: &Record, b: &Record) -> f64 {
    let decision = |r: &Record| {
        (
            r.tick,
            r.sequence,
            r.mode_code,
            r.command,
            r.step_m_s,
            r.reason,
            r.faults,
        )
    };
    assert_eq!(
        decision(a),
        decision(b),
        "the controller decided differently:\n{a:?}\n{b:?}"
    );
    [
        in_ulps(a.alpha_rad, b.alpha_rad),
        in_ulps(a.true_anomaly_rad, b.true_anomaly_rad),
        in_ulps(a.length_m, b.length_m),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

/// Flies `scenario` for `ticks` ticks exactly and freely side by side; panics at the first
/// tick whose decisions differ (command, mode or log records).
fn fly_both(scenario: &Scenario, ticks: u64) -> Apart {
    let options = RunOptions {
        sample_period_s: 600.0,
        progress: None,
        interrupt: None,
    };
    let with = |stepping| Scenario {
        stepping,
        duration_s: ticks as f64 * scenario.tick_s(),
        ..scenario.clone()
    };
    let (exact_s, free_s) = (with(Stepping::Exact), with(Stepping::Free));
    let mut exact = Lockstep::new(&exact_s, &options).expect("exact run");
    let mut free = Lockstep::new(&free_s, &options).expect("free run");
    let config = controller_config(scenario).validate().expect("config");
    let length = scenario.tether.length_m as f32;
    let (mut ce, mut cf) = (
        Controller::new(config, length),
        Controller::new(config, length),
    );
    let quantum = scenario.sensors.encoder_quantum_m;
    let mut apart = Apart::default();
    for k in 0..ticks {
        let (se, sf): (Sensed, Sensed) = (exact.sense(k), free.sense(k));
        compare(&mut apart, quantum, &se.inputs, &sf.inputs);
        let book = |s: &Sensed, run: &Lockstep<'_>| {
            s.diag.energy_j_kg - run.start.energy_j_kg - run.plant.winch_work_j_kg()
        };
        let e0 = exact.start.energy_j_kg.abs();
        let d = (book(&se, &exact) - book(&sf, &free)) / e0;
        apart.energy_rel = apart.energy_rel.max(d.abs());
        let (re, rf) = (exact.records.len(), free.records.len());
        let stop_e = exact.act(k, &se, &mut ce).expect("exact tick");
        let stop_f = free.act(k, &sf, &mut cf).expect("free tick");
        let (new_e, new_f) = (&exact.records[re..], &free.records[rf..]);
        assert_eq!(new_e.len(), new_f.len(), "{}: tick {k}", scenario.name);
        for (a, b) in new_e.iter().zip(new_f) {
            apart.logged_ulps = apart.logged_ulps.max(same_decision(a, b));
        }
        assert_eq!(
            stop_e.is_some(),
            stop_f.is_some(),
            "{}: tick {k}",
            scenario.name
        );
        if stop_e.is_some() {
            break;
        }
    }
    apart.steps = (
        exact.plant.stats().accepted_steps,
        free.plant.stats().accepted_steps,
    );
    apart
}

/// Every built-in, flown with exact stops and freely for its first 3 hours (108 000 ticks,
/// about two orbits: each law engaged, switching, braking at its limits), gives the
/// controller the same inputs at every tick to within one quantum of each sensor, and the
/// controller decides the same at every tick: the same log records, tick, sequence, mode,
/// command, step, reason and faults bit for bit. The records' logged estimates (α, f, l)
/// may differ in their last bits where an input did (measured: at most 50 f32 units of a
/// small logged α in raise-apsides, 12 elsewhere), so `commands.log` is the same decision
/// by decision, not byte for byte. Also E − W (the bookkeeping the conservation tests
/// check) agrees to 1.4e-11 of |E0| (measured 1.35e-11 in advance-perigee and 1.15e-11 in
/// raise-apsides, the 20 km tether spinning at 4 rad/s; ≤ 1e-13 the others).
///
/// Measured (exact / free accepted steps): spin-up 108 001 / 6 729, raise-apsides
/// 108 001 / 37 591, hold-apsides 108 001 / 107 145 (its keeping law moves the winch every
/// tick), realistic-winch 108 001 / 6 181. Inputs differing in any bit: at most 1 421 of
/// the 108 000 ticks (advance-perigee); α at most 1 quantum, tension 1 unit, encoder
/// and uplinks identical.
///
/// Catches: a step that runs past a change of the winch's motion without being taken
/// again (the commands part within seconds), free steps at the exact-stop tolerance (E − W
/// 7e-8 of |E0| in raise-apsides), a dense output of the wrong order.
#[test]
fn free_stepping_gives_the_controller_what_exact_stops_give() {
    for (name, _) in BUILTIN {
        let s = builtin(name).expect("built-in");
        let apart = fly_both(&s, 108_000);
        eprintln!("{name}: {apart:?}");
        assert!(apart.alpha_quanta <= 1.0, "{name}: {apart:?}");
        assert!(apart.length_quanta <= 1.0, "{name}: {apart:?}");
        assert!(apart.rate_quanta <= 1.0, "{name}: {apart:?}");
        assert!(apart.tension_quanta <= 1.0, "{name}: {apart:?}");
        assert!(apart.orbit_rel <= 1e-12, "{name}: {apart:?}");
        assert!(apart.energy_rel <= 1.4e-11, "{name}: {apart:?}");
        assert!(apart.steps.1 < apart.steps.0, "{name}: {apart:?}");
    }
}
