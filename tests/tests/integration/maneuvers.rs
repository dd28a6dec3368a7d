//! Each law of the paper moves its target the right way on the full dynamics, in closed
//! loop with the flight controller, at the rate the averaged model predicts.
//!
//! Every run here is the built-in scenario of the law, shortened. Tolerances compare the
//! secular rate measured on orbit means of the full model (least-squares slope over whole
//! orbits, every tick averaged) with the averaged model's rate over the same span (Eqs
//! 27–29 under the law's schedule with the winch's transitions as centred ramps; for
//! Table 2 the first-order torque average, `prediction::spin_momentum_rate`). A fast
//! length change at an arbitrary spin phase also exchanges angular momentum between spin
//! and orbit (`docs/physics.md`), which the averaged model leaves out: the bounds leave room for
//! that, a few per cent, and no more.

use tether_sim::averaged::prediction::of_scenario as predict;
use tether_sim::output::report::summarize;
use tether_sim::output::report::{Rates, Summary};
use tether_sim::scenario::{self, Scenario, SelectableMode};
use tether_sim::sil::{Flight, RunOptions, fly};

/// Runs a built-in scenario for `duration_s`, optionally switching its law.
fn run(name: &str, duration_s: f64, law: Option<SelectableMode>) -> (Flight, Summary) {
    let mut s = scenario::builtin(name).expect("built-in scenario");
    s.duration_s = duration_s;
    if let Some(m) = law {
        for tc in &mut s.telecommands {
            if tc.mode.is_some() {
                tc.mode = Some(m);
            }
        }
    }
    fly_scenario(&s)
}

fn fly_scenario(s: &Scenario) -> (Flight, Summary) {
    let flight = fly(
        s,
        &RunOptions {
            sample_period_s: 1.0,
            progress: None,
            interrupt: None,
        },
    )
    .expect("run starts");
    let prediction = predict(s, Some(&flight)).expect("prediction");
    let summary = summarize(s, Some(&flight), Some(&prediction), 0.0).expect("summary");
    (flight, summary)
}

fn rates(summary: &Summary) -> (Rates, Rates) {
    (
        summary.rates_full.expect("full rates"),
        summary.rates_averaged.expect("averaged rates"),
    )
}

fn ratio(full: Option<f64>, averaged: Option<f64>) -> f64 {
    full.expect("measured") / averaged.expect("predicted")
}

/// Whether `value` lies within `band` (relative) of `measured`.
fn near(value: f64, measured: f64, band: f64) -> bool {
    ((value - measured) / measured).abs() < band
}

/// The median |error| of the midpoints of the flight's length transitions against the
/// law's ideal switching phases, read from its command log (`logbook::switches`, what
/// `log inspect` reports), rad; the median leaves out the first, partial transition at
/// engagement.
fn median_switching_error_rad(flight: &Flight) -> f64 {
    let mut errors: Vec<f64> = tether_sim::logbook::switches(&flight.records)
        .iter()
        .map(|s| s.error_rad.abs())
        .collect();
    assert!(errors.len() >= 5, "{} transitions", errors.len());
    errors.sort_by(f64::total_cmp);
    errors[errors.len() / 2]
}

/// Four orbits of the raise-apsides scenario (a = 7 000 km, e = 0.024).
const FOUR_ORBITS_S: f64 = 4.0 * 5_828.5;

/// Table 3, [ȧ]max: mean a and e grow together; ȧ within 2 % of its measured ratio to
/// Eq 27 under the same ramped schedule (measured 1.0086: the spin-phase exchange of the
/// fast length changes, which the averaged model leaves out, moves it by about a per
/// cent); ȧ/ė = 2ea/(1 − e²) within 2 % of the measured 1.0158, so p stays put
/// (Section V.A). Table 3 also turns ω (Eq 29 over its schedule): within 3 % of the
/// measured 1.068 of the averaged rate. The transitions are centred on f = 0, π: the
/// median logged switching-phase error is at most 1e-3 rad (measured 5.0e-4). With the
/// transitions not centred (no look-ahead) ȧ falls to 0.959, ω̇ rises to 11.1× the
/// averaged rate and the median error to 0.33 rad.
#[test]
fn raise_apsides_raises_a_and_e_at_the_averaged_rate() {
    let (flight, summary) = run("raise-apsides", FOUR_ORBITS_S, None);
    let (full, avg) = rates(&summary);
    assert!(
        full.a_m_per_h.unwrap() > 0.0 && full.e_per_day.unwrap() > 0.0,
        "{full:?}"
    );
    let r = ratio(full.a_m_per_h, avg.a_m_per_h);
    assert!(near(r, 1.0086, 0.02), "ȧ full/averaged = {r}");
    let i = summary.initial.unwrap();
    let coupling = 2.0 * i.e * i.a_m / (1.0 - i.e * i.e);
    let measured = full.a_m_per_h.unwrap() / 3_600.0 / (full.e_per_day.unwrap() / 86_400.0);
    assert!(
        near(measured / coupling, 1.0158, 0.02),
        "ȧ/ė = {measured}, 2ea/(1−e²) = {coupling}"
    );
    let w = ratio(full.omega_deg_per_s, avg.omega_deg_per_s);
    assert!(near(w, 1.068, 0.03), "ω̇ full/averaged = {w}");
    let error = median_switching_error_rad(&flight);
    assert!(error <= 1e-3, "median switching error {error} rad");
}

/// Table 3, [ȧ]min: the reverse schedule lowers a and e at the averaged rate (within 2 %
/// of the measured 1.0070), turns ω at 1.111 of the averaged rate (3 %), and centres its
/// transitions (median error at most 1e-3 rad, measured 5.0e-4).
#[test]
fn lower_apsides_lowers_a_and_e() {
    let (flight, summary) = run(
        "raise-apsides",
        FOUR_ORBITS_S,
        Some(SelectableMode::LowerApsides),
    );
    let (full, avg) = rates(&summary);
    assert!(
        full.a_m_per_h.unwrap() < 0.0 && full.e_per_day.unwrap() < 0.0,
        "{full:?}"
    );
    let r = ratio(full.a_m_per_h, avg.a_m_per_h);
    assert!(near(r, 1.0070, 0.02), "ȧ full/averaged = {r}");
    let w = ratio(full.omega_deg_per_s, avg.omega_deg_per_s);
    assert!(near(w, 1.111, 0.03), "ω̇ full/averaged = {w}");
    let error = median_switching_error_rad(&flight);
    assert!(error <= 1e-3, "median switching error {error} rad");
}

/// Table 4, [ω̇]max: ω advances within 2 % of the measured 1.0069 of Eq 29, while mean a
/// moves by at most 0.6 m/h (measured 0.576; Table 3 moves it by 50.9 m/h with this
/// tether), and the transitions are centred on f = π/2, 3π/2 (median error at most
/// 6e-3 rad, measured 4.9e-3).
#[test]
fn advance_perigee_advances_omega_and_keeps_a() {
    let (flight, summary) = run("advance-perigee", FOUR_ORBITS_S, None);
    let (full, avg) = rates(&summary);
    let r = ratio(full.omega_deg_per_s, avg.omega_deg_per_s);
    assert!(
        full.omega_deg_per_s.unwrap() > 0.0 && near(r, 1.0069, 0.02),
        "ω̇ full/averaged = {r}"
    );
    assert!(
        full.a_m_per_h.unwrap().abs() < 0.6,
        "ȧ = {:?} m/h",
        full.a_m_per_h
    );
    let error = median_switching_error_rad(&flight);
    assert!(error <= 6e-3, "median switching error {error} rad");
}

/// Table 4, [ω̇]min: the reverse schedule regresses ω within 2 % of the measured 1.0067
/// of the averaged rate.
#[test]
fn regress_perigee_regresses_omega() {
    let (_, summary) = run(
        "advance-perigee",
        FOUR_ORBITS_S,
        Some(SelectableMode::RegressPerigee),
    );
    let (full, avg) = rates(&summary);
    let r = ratio(full.omega_deg_per_s, avg.omega_deg_per_s);
    assert!(
        full.omega_deg_per_s.unwrap() < 0.0 && near(r, 1.0067, 0.02),
        "ω̇ full/averaged = {r}"
    );
}

/// Table 2, ΔL > 0 (this settles the sign of the table's '1+'/'1−' reading on the full
/// model): h_s grows, at 1.0017 of the instantaneous-switching rate (the averaged rate)
/// against the 0.939 the law promises: the ramp model is conservative by 6.7 % since the
/// look-ahead uses the mean spin rate of the transition, α̇·l/l_mid. Band: 2.5 % around
/// the measured ratio, and a median logged switching-phase error (in α) of at most
/// 0.055 rad (measured 0.0524). With the look-ahead at α̇ itself the ratio falls to
/// 0.9455.
#[test]
fn spin_up_increases_spin_momentum_at_the_averaged_rate() {
    assert_spin_law_at_measured_rate("spin-up", 1.0, 1.0017, 0.055);
}

/// Table 2, ΔL < 0: the reverse schedule lowers h_s at 1.0039 of the averaged rate
/// (promised 0.950; with the look-ahead at α̇: 0.9422), band as above, median switching
/// error at most 0.057 rad (measured 0.0544).
#[test]
fn spin_down_decreases_spin_momentum_at_the_averaged_rate() {
    assert_spin_law_at_measured_rate("spin-down", -1.0, 1.0039, 0.057);
}

/// The Table 2 rate has the sign `sign`, is never below what the law promises (averaged
/// rate × expected efficiency), lies within 2.5 % of `measured` times the averaged rate,
/// and the median switching-phase error is at most `error_max_rad`.
fn assert_spin_law_at_measured_rate(name: &str, sign: f64, measured: f64, error_max_rad: f64) {
    let (flight, summary) = run(name, 3_000.0, None);
    let (full, avg) = rates(&summary);
    let r = ratio(
        full.spin_momentum_per_orbit_m2_s,
        avg.spin_momentum_per_orbit_m2_s,
    );
    let promised = f64::from(
        summary
            .expected_efficiency
            .expect("the law states its efficiency"),
    );
    assert!(
        sign * full.spin_momentum_per_orbit_m2_s.unwrap() > 0.0,
        "{full:?}"
    );
    assert!(
        r >= promised,
        "Δh_s full/averaged = {r}, promised {promised}"
    );
    assert!(
        near(r, measured, 0.025),
        "Δh_s full/averaged = {r}, measured {measured}, promised {promised}"
    );
    let error = median_switching_error_rad(&flight);
    assert!(error <= error_max_rad, "median switching error {error} rad");
}

/// Section V.B with constant F_r: mean a holds within 0.1 m/h (Table 3 moves it by 50 m/h
/// with this tether; measured 0.0065) and e within 1e-5 per day (measured 4e-7), while ω
/// regresses at the Eq 29 rate within 0.5 % (measured 0.15 %): constant F_r is not
/// constant l.
#[test]
fn hold_apsides_holds_a_and_e_and_regresses_omega() {
    let (_, summary) = run("hold-apsides", FOUR_ORBITS_S, None);
    let (full, avg) = rates(&summary);
    assert!(
        full.a_m_per_h.unwrap().abs() < 0.1,
        "ȧ = {:?} m/h",
        full.a_m_per_h
    );
    assert!(
        full.e_per_day.unwrap().abs() < 1e-5,
        "ė = {:?}/day",
        full.e_per_day
    );
    let r = ratio(full.omega_deg_per_s, avg.omega_deg_per_s);
    assert!(
        full.omega_deg_per_s.unwrap() < 0.0 && (r - 1.0).abs() < 0.005,
        "ω̇ full/averaged = {r}"
    );
}

/// Section V.B frozen orbit: a, e and ω all hold: ȧ within 0.1 m/h, ė within 1e-5 per
/// day and ω̇ within 2 % of the drift that constant F_r gives (measured 0.13 %).
#[test]
fn frozen_orbit_holds_a_e_and_omega() {
    let (_, summary) = run("frozen-orbit", FOUR_ORBITS_S, None);
    let (full, _) = rates(&summary);
    assert!(
        full.a_m_per_h.unwrap().abs() < 0.1,
        "ȧ = {:?} m/h",
        full.a_m_per_h
    );
    assert!(
        full.e_per_day.unwrap().abs() < 1e-5,
        "ė = {:?}/day",
        full.e_per_day
    );
    assert!(
        full.omega_deg_per_s.unwrap().abs() < 0.02 * 2.284e-6,
        "ω̇ = {:?} deg/s",
        full.omega_deg_per_s
    );
}

/// Conservation in closed loop: total angular momentum to 1e-11 relative over four orbits
/// with the tether moving 160 km twice an orbit, and E − E0 equal to the winch's work to
/// 1e-8 of |E0| (Eqs 7, 18–19).
#[test]
fn closed_loop_run_conserves_momentum_and_balances_energy() {
    let (_, summary) = run("raise-apsides", FOUR_ORBITS_S, None);
    let c = summary.conservation.unwrap();
    assert!(c.angular_momentum_rel < 1e-11, "{c:?}");
    assert!(c.energy_minus_work_rel < 1e-8, "{c:?}");
}

/// Orbit knowledge as on-board position/velocity fixes (50 m and 0.05 m/s per axis, every
/// 3 h) instead of uplinked elements: the controller converts them to elements itself,
/// and Table 3 still raises a at the averaged rate: ȧ within 2 % of its measured ratio to
/// the averaged model (1.0068 over four orbits; 1.0086 on elements over a day). With
/// the transitions not centred (Table 3 without its look-ahead) it is 0.958, which the
/// 10 % band this test had let pass.
#[test]
fn raise_apsides_flies_on_position_velocity_fixes() {
    let mut s = scenario::builtin("raise-apsides").expect("built-in");
    s.duration_s = FOUR_ORBITS_S;
    s.sensors.orbit_source = scenario::OrbitSource::Fix;
    s.sensors.orbit_velocity_error_m_s = 0.05;
    let (flight, summary) = fly_scenario(&s);
    assert!(!flight.records.iter().any(|r| matches!(
        r.reason,
        tether_controller::log::Reason::OrbitUpdate(tether_controller::log::Verdict::Rejected(_))
    )));
    let (full, avg) = rates(&summary);
    let r = ratio(full.a_m_per_h, avg.a_m_per_h);
    assert!(near(r, 1.0068, 0.02), "ȧ full/averaged = {r}");
}

/// A motor lagging its command by a 2 s time constant on the 3 m/s winch: the law still
/// flies (no tracking fault: the lag keeps the reel within about 0.1 m/s of the plan) and
/// ȧ stays within 2 % of its measured ratio to the averaged rate over four orbits
/// (1.0057; 0.60 without the look-ahead).
#[test]
fn realistic_winch_with_motor_lag_still_raises_a() {
    let mut s = scenario::builtin("realistic-winch").expect("built-in");
    s.duration_s = FOUR_ORBITS_S;
    s.winch.lag_s = 2.0;
    let (flight, summary) = fly_scenario(&s);
    assert!(
        flight.rows.iter().all(|r| r.mode != "safe"),
        "went to safe mode"
    );
    let (full, avg) = rates(&summary);
    let r = ratio(full.a_m_per_h, avg.a_m_per_h);
    assert!(
        full.a_m_per_h.unwrap() > 0.0 && near(r, 1.0057, 0.02),
        "ȧ full/averaged = {r}"
    );
}
