//! M (Eq 7) is conserved always, E (Eq 8) while l is fixed, and while the tether moves
//! E changes by exactly the winch work −∫T dl (Eqs 18–19).

use tether_sim::{ConstantLength, LengthProfile, Plant, SmoothChange};
use tether_tests::{RTOL, SPIN_RAD_S, period_s, plant, rel, start};

/// Largest relative drift of (M, E) from their start values over `duration_s`, sampled
/// every 60 s (so the run also exercises the exact stops).
fn max_drift<L: LengthProfile>(p: &mut Plant<L>, duration_s: f64) -> (f64, f64) {
    let d0 = p.diagnostics();
    let (mut dm, mut de) = (0.0_f64, 0.0_f64);
    let mut t = 0.0;
    while t < duration_s {
        t = (t + 60.0).min(duration_s);
        p.advance_to(t).expect("no event");
        let d = p.diagnostics();
        dm = dm.max(rel(d.angular_momentum_m2_s, d0.angular_momentum_m2_s));
        de = de.max(rel(d.energy_j_kg, d0.energy_j_kg));
    }
    (dm, de)
}

/// Fixed 20 km tether, spin 0.051 rad/s, e = 0.02, 10 orbits at the product's rtol 1e-10,
/// sampled every 60 s: M and E drift by at most 1e-10 relative (the bound;
/// measured 9e-15 and 2.9e-12). A first-order error in the equations would break energy
/// conservation at the 1e-3 level (the spin energy is 5e-3 of |E|), and a 4th-order
/// integrator at these steps (~12 s) drifts far above 1e-10, so the test can fail.
#[test]
fn fixed_short_tether_conserves_momentum_and_energy() {
    let mut p = plant(
        ConstantLength { length_m: 20e3 },
        start(0.02, 0.3, SPIN_RAD_S),
        RTOL,
    );
    let (dm, de) = max_drift(&mut p, 10.0 * period_s(0.02));
    assert!(dm <= 1e-10, "M drift {dm:e}");
    assert!(de <= 1e-10, "E drift {de:e}");
}

/// Fixed 180 km tether (l/ρ = 2.7 %, spin energy 1/3 of |E|), same orbit, 10 orbits.
/// The energy drift is proportional to the tolerance, about 3·rtol here (measured
/// 2.9e-10 at rtol 1e-10, 3.0e-11 at 1e-11, 3.2e-12 at 1e-12), because the step error
/// allowed in α̇ maps into E through a spin energy that is now a third of E. So the bound
/// 1e-10 is tested at rtol 2e-11: the bound is the physics claim, the tolerance is the
/// user's knob, and this states what rtol a 180 km run needs to hold it.
#[test]
fn fixed_long_tether_conserves_momentum_and_energy() {
    let mut p = plant(
        ConstantLength { length_m: 180e3 },
        start(0.02, 0.3, SPIN_RAD_S),
        2e-11,
    );
    let (dm, de) = max_drift(&mut p, 10.0 * period_s(0.02));
    assert!(dm <= 1e-10, "M drift {dm:e}");
    assert!(de <= 1e-10, "E drift {de:e}");
}

/// The Fig 6 manoeuvre: 10 km → 4 km retrieval (or 4 → 10 km deployment) over 600 s
/// (peak 18.75 m/s), starting 100 s into a near-circular orbit.
fn length_change(from_m: f64, to_m: f64) -> SmoothChange {
    SmoothChange {
        from_m,
        to_m,
        start_s: 100.0,
        duration_s: 600.0,
    }
}

/// What a length change did, sampled every 10 s over 1000 s.
struct Exchange {
    /// E(end) − E(0), J/kg.
    energy_change_j_kg: f64,
    /// Largest |E(t) − E(0) − W(t)| over the samples, J/kg.
    worst_bookkeeping_j_kg: f64,
    /// Largest relative drift of M.
    momentum_drift: f64,
}

/// Runs a length change at inertial spin rate `spin` from α = 0, e = 0.01.
fn energy_change(change: SmoothChange, spin: f64) -> Exchange {
    let mut p = plant(change, start(0.01, 0.0, spin), RTOL);
    let d0 = p.diagnostics();
    let (mut worst, mut dm) = (0.0_f64, 0.0_f64);
    for k in 1..=100 {
        p.advance_to(10.0 * f64::from(k)).expect("no event");
        let d = p.diagnostics();
        worst = worst.max((d.energy_j_kg - d0.energy_j_kg - p.winch_work_j_kg()).abs());
        dm = dm.max(rel(d.angular_momentum_m2_s, d0.angular_momentum_m2_s));
    }
    Exchange {
        energy_change_j_kg: p.diagnostics().energy_j_kg - d0.energy_j_kg,
        worst_bookkeeping_j_kg: worst,
        momentum_drift: dm,
    }
}

/// The winch work bookkeeping of Eqs 18–19: at every 10 s sample, during and after the
/// motion, E(t) − E(0) equals the work −∫τ l̇ dt integrated alongside the state to 1e-8 of
/// the final |ΔE|, for retrieval and deployment at three spin rates (measured: 1.4e-11 to
/// 4.7e-10), and M stays conserved to 1e-10 while the tether moves (measured 2e-15).
/// ΔE is 1e-5 to 2e-3 of |E|, so the bound is 1e-13 to 2e-11 of E, above the
/// integration error over these 1000 s. It fails if E lacks the ½λ1λ2 l̇² term (44 J/kg
/// mid-manoeuvre, 6e-3 of the smallest retrieval ΔE) or the tension lacks Eq 17's l̈.
#[test]
fn energy_change_equals_winch_work() {
    for spin in [0.011, 0.021, 0.031] {
        for (from, to) in [(10e3, 4e3), (4e3, 10e3)] {
            let x = energy_change(length_change(from, to), spin);
            let relative = x.worst_bookkeeping_j_kg / x.energy_change_j_kg.abs();
            assert!(relative <= 1e-8, "{from}->{to} at {spin}: {relative:e}");
            assert!(x.momentum_drift <= 1e-10, "M drift {:e}", x.momentum_drift);
        }
    }
}

/// Section IV.A on the full model (Fig 6's retrieval 10 km → 4 km at 0.011, 0.021,
/// 0.031 rad/s): retrieval raises E, deployment lowers it, the increment grows with the
/// spin rate, and it matches Eq 19 with h_s conserved, ΔE ≈ (h_s²/2λ1λ2)(1/l₂² − 1/l₁²),
/// to 4 %. The neglected gravity term of Eq 18 is ~n²/(2θ̇²) ≤ 0.5 % of the spin term;
/// the rest is the gravity-gradient torque, which changes h_s (ΔE ∝ h_s²) without
/// averaging out at the slowest spin (one revolution in 570 s, about the manoeuvre's
/// length): 2·(3n²/2θ̇)·(spin period/π) ≈ 4 % at 0.011 rad/s at the worst phase.
/// Measured: 1.5 %, 0.44 %, 0.20 %.
#[test]
fn retrieval_raises_energy_more_at_faster_spin() {
    let mut previous = 0.0;
    for spin in [0.011, 0.021, 0.031] {
        let gain = energy_change(length_change(10e3, 4e3), spin).energy_change_j_kg;
        let loss = energy_change(length_change(4e3, 10e3), spin).energy_change_j_kg;
        assert!(gain > 0.0 && loss < 0.0, "spin {spin}: {gain} {loss}");
        assert!(gain > previous, "spin {spin}: {gain} after {previous}");
        previous = gain;
        let h_s = 0.25 * 10e3_f64.powi(2) * spin;
        let predicted = h_s * h_s / 0.5 * (1.0 / 4e3_f64.powi(2) - 1.0 / 10e3_f64.powi(2));
        assert!(
            rel(gain, predicted) < 0.04,
            "spin {spin}: {gain} vs Eq 19 {predicted}"
        );
    }
}
