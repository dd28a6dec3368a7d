//! The polar equations (Eqs 4–6) against the independent Cartesian two-mass formulation
//! of `tether_tests::cartesian`, with the tether fixed and moving.

use tether_sim::{ConstantLength, LengthProfile, LengthSample};
use tether_tests::cartesian::{TwoMasses, integrate, masses};
use tether_tests::{SPIN_RAD_S, earth, period_s, plant, start};

/// A tether breathing smoothly: l = l0 + Δ sin(2πt/P), no break times.
struct Breathing {
    mean_m: f64,
    amplitude_m: f64,
    period_s: f64,
}

impl LengthProfile for Breathing {
    fn at(&self, t_s: f64) -> LengthSample {
        let w = core::f64::consts::TAU / self.period_s;
        let (s, c) = (w * t_s).sin_cos();
        LengthSample {
            length_m: self.mean_m + self.amplitude_m * s,
            rate_m_s: self.amplitude_m * w * c,
            accel_m_s2: -self.amplitude_m * w * w * s,
        }
    }

    fn smooth_until(&self, _t_s: f64) -> f64 {
        f64::INFINITY
    }

    fn range_m(&self) -> (f64, f64) {
        (
            self.mean_m - self.amplitude_m,
            self.mean_m + self.amplitude_m,
        )
    }
}

/// Tolerance of the polar plant in the comparison (tight, so that the comparison tests
/// the equations rather than the tolerance; see the measured scan below).
const RTOL_POLAR: f64 = 3e-14;
/// Tolerance of the Cartesian reference: tighter, because the spin phase of a rotating
/// Cartesian vector is the less accurate side at equal rtol (polar 1e-14 against Cartesian
/// 1e-12 differ by 9.7e-8, polar 1e-12 against Cartesian 1e-14 by 4.5e-9).
const RTOL_CARTESIAN: f64 = 1e-15;

/// Largest differences between the formulations, sampled every 100 s for 10 orbits
/// (e = 0.02, spin 0.051 rad/s): mass-center position over ρ and velocity over the
/// orbital speed; tether vector over l and its rate over l·θ̇.
fn max_difference<L: LengthProfile + Clone>(length: L) -> [f64; 4] {
    let params = earth();
    let s0 = start(0.02, 0.4, SPIN_RAD_S);
    let tether0 = length.at(0.0);
    let y0 = masses(&s0, tether0.length_m, tether0.rate_m_s);
    let end = 10.0 * period_s(0.02);
    let times: Vec<f64> = (1..=(end / 100.0) as usize)
        .map(|k| 100.0 * k as f64)
        .collect();
    let model = TwoMasses {
        mu: params.mu_m3_s2(),
        lambda1: params.lambda1(),
        length: &length,
    };
    let reference = integrate(&model, y0, &times, RTOL_CARTESIAN);
    let mut p = plant(length.clone(), s0, RTOL_POLAR);
    let mut worst = [0.0_f64; 4];
    for (t, cart) in times.iter().zip(&reference) {
        p.advance_to(*t).expect("no event");
        let (s, tether) = (p.state(), p.tether());
        let polar = masses(&s, tether.length_m, tether.rate_m_s);
        let scales = [
            s.rho_m,
            s.rho_m * s.phi_dot_rad_s,
            tether.length_m,
            tether.length_m * s.spin_rate_rad_s(),
        ];
        for (i, (a, b)) in polar.iter().zip(cart).enumerate() {
            let group = [0, 2, 1, 3][i / 2];
            worst[group] = worst[group].max((a - b).abs() / scales[group]);
        }
    }
    worst
}

/// Fixed 20 km tether, 10 orbits: every difference (mass-center position and velocity,
/// tether vector and its rate, each relative) is at most 1e-9. Measured: 4.3e-12 for the
/// orbit, 5.9e-11 for the tether, which is the spin phase accumulated over 2,800 rad of
/// spin; it is integration error, not a model difference: it falls ×10 per decade of
/// tolerance (9.0e-7, 9.2e-8, 9.6e-9 with both at rtol 1e-11, 1e-12, 1e-13) down to
/// 3.8e-11 at polar 1e-14 / Cartesian 1e-15. At the product's rtol 1e-10 the polar spin
/// phase is off by 3.3e-7 rad after 10 orbits (against Cartesian 1e-14). The
/// formulations share no equations, so a wrong sign, factor or angle convention in Eqs 4–6
/// shows as an O(l/ρ) = 3e-3 difference within a few spins.
#[test]
fn fixed_tether_matches_cartesian_masses() {
    let worst = max_difference(ConstantLength { length_m: 20e3 });
    assert!(worst.iter().all(|&d| d <= 1e-9), "{worst:?}");
}

/// A tether breathing 20 ± 5 km with period 1000 s (|l̇| ≤ 31 m/s, |l̈| ≤ 0.2 m/s²),
/// same orbit and tolerances: every relative difference is at most 1e-9 (measured 1.4e-12
/// for the orbit, 3.8e-10 for the tether, limited by the reference). This checks the
/// l̇ and l̈ terms of Eq 6 against the constraint multiplier of the Cartesian model.
#[test]
fn moving_tether_matches_cartesian_masses() {
    let length = Breathing {
        mean_m: 20e3,
        amplitude_m: 5e3,
        period_s: 1000.0,
    };
    let worst = max_difference(length);
    assert!(worst.iter().all(|&d| d <= 1e-9), "{worst:?}");
}

/// Eq 17's tension and Eq 8's energy (with its ½λ1λ2 l̇² term) of the polar plant against
/// the Cartesian model's own: the Lagrange multiplier of its length constraint and the
/// kinetic plus potential energy of its two masses, which share no formula with the
/// plant's diagnostics. The tether breathes 20 ± 5 km with period 1000 s, so l̈ reaches
/// ±0.2 m/s² and l̇ ±31 m/s; sampled every 20 s over 3000 s. Measured: tension to
/// 5.0e-14 relative (bound 2e-13), energy to 4.2e-7 J/kg (bound 2e-6), while the λ1λ2 l̈
/// term is up to 7.4e-3 of the tension and the ½λ1λ2 l̇² term up to 123 J/kg: dropping
/// either fails by ten orders of magnitude.
#[test]
fn moving_tether_tension_and_energy_match_cartesian() {
    let length = Breathing {
        mean_m: 20e3,
        amplitude_m: 5e3,
        period_s: 1000.0,
    };
    let params = earth();
    let s0 = start(0.02, 0.4, SPIN_RAD_S);
    let tether0 = length.at(0.0);
    let y0 = masses(&s0, tether0.length_m, tether0.rate_m_s);
    let times: Vec<f64> = (1..=150).map(|k| 20.0 * f64::from(k)).collect();
    let model = TwoMasses {
        mu: params.mu_m3_s2(),
        lambda1: params.lambda1(),
        length: &length,
    };
    let reference = integrate(&model, y0, &times, RTOL_CARTESIAN);
    let mut p = plant(length.clone(), s0, RTOL_POLAR);
    let reduced = params.lambda1() * (1.0 - params.lambda1());
    let (mut tension, mut energy, mut accel_term, mut rate_term) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (t, cart) in times.iter().zip(&reference) {
        p.advance_to(*t).expect("no event");
        let (d, tether) = (p.diagnostics(), p.tether());
        let tau = model.tension_n_kg(*t, cart);
        tension = tension.max(((d.tension_n_kg - tau) / tau).abs());
        energy = energy.max((d.energy_j_kg - model.energy_j_kg(cart)).abs());
        accel_term = accel_term.max((reduced * tether.accel_m_s2 / tau).abs());
        rate_term = rate_term.max(0.5 * reduced * tether.rate_m_s * tether.rate_m_s);
    }
    assert!(tension <= 2e-13, "tension differs by {tension:e} relative");
    assert!(energy <= 2e-6, "energy differs by {energy:e} J/kg");
    assert!(
        accel_term > 1e-3 && rate_term > 100.0,
        "{accel_term} {rate_term}"
    );
}

impl Clone for Breathing {
    fn clone(&self) -> Self {
        Self { ..*self }
    }
}
