//! The energy jump of a retrieval (paper Fig 6, Eqs 16–19) flown by the controller's
//! reel-to maneuver on the full dynamics.

use tether_controller::log::Reason;
use tether_controller::transition_time_s;
use tether_sim::scenario;
use tether_sim::sil::{Flight, RunOptions, fly};

/// The built-in retrieval 10 → 4 km flown at inertial spin rate `spin_rate_rad_s`.
fn retrieval(spin_rate_rad_s: f64) -> (scenario::Scenario, Flight) {
    let mut s = scenario::builtin("retrieval-energy").expect("built-in");
    s.tether.spin_rate_rad_s = spin_rate_rad_s;
    let f = fly(
        &s,
        &RunOptions {
            sample_period_s: 1.0,
            progress: None,
            interrupt: None,
        },
    )
    .expect("run starts");
    (s, f)
}

/// Fig 6: retrieving 10 → 4 km raises the mechanical energy, and more at a faster spin
/// (0.011, 0.021, 0.031 rad/s). Each run:
/// - reels to 4 km and holds: `TargetReached` at 60 s + the 122.5 s of a 6 km change at
///   50 m/s and 20 m/s² (`transition_time_s`), to two ticks (the plant's length lags the
///   limiter's whole-tick plan by half a tick, so the last approach may take a tick
///   more; measured: exact, 182.5 s), and the final length is within
///   `reel_tolerance_m` (1 m) of 4 km;
/// - ΔE equals the winch's work −∫T dl to 1e-6 of it: the integrator's relative
///   tolerance (1e-10) on a state whose energy is 2.8e7 J/kg bounds the bookkeeping error
///   by ~3e-3 J/kg, 4e-7 of the smallest jump (7 772 J/kg); measured 1.6e-11;
/// - ΔE agrees with Eq 19 at conserved spin momentum, ½λ₁λ₂ω²l₁²((l₁/l₂)² − 1), to 5 %:
///   the gravity-gradient torque (Eq 6) moves h_s during the 122.5 s retrieval by up to
///   (3/2)(μ/ρ³)/ω·t ≈ 2.4 % at 0.011 rad/s, and the energy goes as h_s²; measured
///   −2.1 %, −0.6 %, −0.2 %.
#[test]
fn retrieval_energy_jump_grows_with_spin_and_is_the_winch_work() {
    let mut jumps = Vec::new();
    for spin in [0.011, 0.021, 0.031] {
        let (s, f) = retrieval(spin);
        let (start, end, work) = (
            f.energy.start_j_kg,
            f.energy.end_j_kg,
            f.energy.winch_work_j_kg,
        );
        let jump = end - start;
        assert!(jump > 0.0, "{spin} rad/s: ΔE = {jump} J/kg");
        assert!(
            ((jump - work) / work).abs() < 1e-6,
            "{spin} rad/s: ΔE {jump} vs work {work} J/kg"
        );
        let (l1, l2) = (s.tether.length_m, 4_000.0);
        let lambdas = s.tether.lambda1 * (1.0 - s.tether.lambda1);
        let eq19 = 0.5 * lambdas * spin * spin * l1 * l1 * ((l1 / l2).powi(2) - 1.0);
        assert!(
            (jump / eq19 - 1.0).abs() < 0.05,
            "{spin} rad/s: ΔE {jump} vs Eq 19 {eq19} J/kg"
        );

        let reached = f
            .records
            .iter()
            .find(|r| r.reason == Reason::TargetReached)
            .map(|r| r.tick.count() as f64 * f.tick_s)
            .expect("target reached");
        let planned = 60.0
            + f64::from(transition_time_s(
                (l1 - l2) as f32,
                s.winch.rate_max_m_s as f32,
                s.winch.accel_max_m_s2 as f32,
            ));
        assert!(
            (reached - planned).abs() <= 2.0 * f.tick_s + 1e-9,
            "{spin} rad/s: arrived at {reached} s, planned {planned} s"
        );
        let last = f.rows.last().expect("rows");
        assert_eq!(last.mode, "hold");
        assert!((last.length_m - l2).abs() <= 1.0, "{}", last.length_m);
        jumps.push(jump);
    }
    assert!(
        jumps.windows(2).all(|w| w[1] > w[0]),
        "energy jumps {jumps:?} J/kg"
    );
}
