//! Table 2: increase or decrease the spin angular momentum h_s by switching the tether
//! length at the α quadrant boundaries 0, α₁, π, α₂.
//!
//! Summary: the gravity-gradient torque on the tether changes sign four times per turn;
//! being long where it helps and short where it opposes pumps |h_s| up (or down).
//!
//! Derivation (paper Eqs 6, 20). The left side of Eq 6 is (1/l)·d/dt[l²(φ̇ + α̇)], so with
//! h_s = λ₁λ₂l²(φ̇ + α̇),
//!
//!   dh_s/dt = λ₁λ₂ l · RHS(6),  RHS(6) = −μρ sin α (|OS₁|⁻³ − |OS₂|⁻³).
//!
//! Expanding |OS₁|⁻³ ≈ ρ⁻³(1 + 3λ₂l cos α/ρ), |OS₂|⁻³ ≈ ρ⁻³(1 − 3λ₁l cos α/ρ) to first
//! order in l/ρ gives dh_s/dt ≈ −(3μ/2ρ³)λ₁λ₂ l² sin 2α. RHS(6) vanishes at sin α = 0
//! and at |OS₁| = |OS₂|, i.e. cos α = (λ₂ − λ₁)l/(2ρ) (Eq 20): α₁ ∈ (0, π) near π/2 and
//! α₂ = 2π − α₁ near 3π/2. So the torque is negative on (0, α₁) and (π, α₂), positive on
//! (α₁, π) and (α₂, 2π) (the sign of Eq 6 is opposite to Table 1's sign of Eq 5). Tension
//! acts along the tether and exerts no torque about the mass center, so only this
//! torque changes h_s. Per unit angle the transfer is dh_s/dα = τ/α̇ ∝ l⁴ sin 2α (α̇ ≈
//! h_s/(λ₁λ₂l²)), so the length matters to the fourth power.
//!
//! Schedule. To spin up (|h_s| grows for the current spin direction σ = sign(φ̇ + α̇) =
//! sign α̇ for a fast spin), be LONG where sign(τ) = σ and SHORT where sign(τ) = −σ; to
//! spin down, the reverse. For a prograde spin (σ = +1) spin-up is: deploy at α₁ and α₂,
//! retrieve at π and 0; for a retrograde spin (α decreasing) the long quadrants swap.
//!
//! Reading of the paper's Table 2. Its '1+'/'1−' cells and the text on Figs 9–10
//! ("deploys at (0, α₁), (π, α₂) and retrieves at (α₁, π), (α₂, 2π)" for ΔL > 0, with α
//! increasing) agree with this schedule only if '1+' in a quadrant means a quick
//! deployment at the END of that quadrant (and '1−' a quick retrieval at its end), so that
//! the tether is long through the following, positive-torque quadrant. The other two
//! readings fail: '1+' as "long in this quadrant" is exactly the reverse (spin down), and
//! a deployment spread over the whole quadrant makes l(α) a triangle wave symmetric
//! about α₁ and α₂, against which the antisymmetric sin 2α integrates to zero at first
//! order. We implement the torque-derived schedule (changes centred on the boundaries);
//! the SIL tests prove its sign on the full model. The Fig. 10 caption says "increase"
//! for the reversed schedule where, by the same torque, it must mean decrease.
//!
//! Finite winch: each change is centred on its boundary by evaluating the schedule at
//! the look-ahead angle α + ᾱ̇·t_tr/2 (`switching.rs`), where ᾱ̇ is the mean spin rate
//! over the first half of the transition. The spin rate follows the length
//! (α̇ = α̇₀(l₀/l)², h_s conserved by the tension), so for a length ramp l₀ → l₁ linear in
//! time the angle swept in the first half is α̇₀l₀²∫₀^{T/2} dt/l(t)² = α̇₀(T/2)·l₀/l_mid,
//! l_mid = (l₀ + l₁)/2: ᾱ̇ = α̇·l/l_mid. Using α̇ itself would start a deployment from
//! l_min too early by the factor l_mid/l_min (1.75 for 4–10 km) and a retrieval late. The law is flyable only if the
//! full-swing transition t_tr is a small part of a quarter spin at the fastest spin
//! (shortest tether, α̇·(l/l_min)²): t_tr ≤ `transition_fraction_max`·(π/2)/|α̇_fast|,
//! and the expected efficiency (ramp width 2·|α̇_fast|·t_tr in the argument of sin 2α,
//! p = 4) is at least `efficiency_min`. Otherwise it refuses with
//! [`StopReason::WinchTooSlow`](crate::mode::StopReason::WinchTooSlow): a slower winch shrinks the effect and can reverse it.
//!
//! I/O: in, [`LawInputs`](crate::law::LawInputs): α and α̇ of the spin estimate, the
//! tether length, the orbit's radius ρ and anomaly rate ḟ; out, a
//! [`LawOutput`](crate::law::LawOutput) (l_max or l_min, and the expected efficiency) or
//! the [`StopReason`](crate::mode::StopReason) that refuses or stops the law
//! (`WinchTooSlow`, `SpinTooSlow`).
//!
//! Parameters: `tether_min_m`, `tether_max_m`, `winch_rate_max_m_s`,
//! `winch_accel_max_m_s2`, `transition_fraction_max`, `efficiency_min`; λ1 from the
//! configuration (Eq 20's boundaries α1, α2).
//!
//! Assumptions and limitations: fast spin: the spin law requires |α̇| > |ḟ| (α turns
//! one way in the orbit frame), else [`StopReason::SpinTooSlow`](crate::mode::StopReason::SpinTooSlow). The target of a
//! spin maneuver is the spin rate referred to the full length, |α̇|·(l/l_max)², which is
//! nearly constant within a turn (h_s ∝ l²α̇) while α̇ itself varies (l_max/l_min)².

use core::f32::consts::{FRAC_PI_2, PI, TAU};

use super::switching::{lookahead_phase_rad, ramp_efficiency};
use super::{LawInputs, LawOutput, LawResult, Sense, extreme};
use crate::mode::StopReason;

/// Whether the winch can fly Table 2 at the current spin.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpinPlan {
    /// Full-swing transition time, s.
    pub transition_s: f32,
    /// Quarter-spin time at the fastest spin (shortest tether), s.
    pub quarter_spin_s: f32,
    /// Expected efficiency against instantaneous switching.
    pub efficiency: f32,
}

/// The quadrant boundaries (α₁, α₂) of Eq 20, rad: cos α = (λ₂ − λ₁)l/(2ρ).
pub fn boundaries_rad(lambda1: f32, length_m: f32, radius_m: f32) -> (f32, f32) {
    let c = crate::math::clamp(
        (1.0 - 2.0 * lambda1) * length_m / (2.0 * radius_m),
        -1.0,
        1.0,
    );
    let a1 = libm::acosf(c);
    (a1, TAU - a1)
}

/// Sign of the torque (of RHS(6)) in the quadrant containing `alpha_rad`.
pub fn torque_sign(alpha_rad: f32, a1: f32, a2: f32) -> f32 {
    if alpha_rad < a1 {
        -1.0
    } else if alpha_rad < PI {
        1.0
    } else if alpha_rad < a2 {
        -1.0
    } else {
        1.0
    }
}

/// The transition, quarter-spin time and expected efficiency at spin rate α̇.
pub fn plan(inputs: &LawInputs<'_>) -> SpinPlan {
    let c = inputs.cfg.config();
    let shortest = c.tether_min_m;
    let ratio = inputs.length_m / shortest;
    let fastest = inputs.spin.rate_rad_s.abs() * ratio * ratio;
    let transition_s = inputs.cfg.swing_transition_s();
    let quarter_spin_s = if fastest > 0.0 {
        FRAC_PI_2 / fastest
    } else {
        f32::INFINITY
    };
    let width = 2.0 * fastest * transition_s;
    let efficiency = ramp_efficiency(width, 4, shortest, c.tether_max_m);
    SpinPlan {
        transition_s,
        quarter_spin_s,
        efficiency,
    }
}

/// The mean spin rate over the first half of a full-swing transition from the current
/// length, rad/s: α̇·l/l_mid (module doc), the rate the look-ahead uses to centre it.
pub fn half_transition_rate_rad_s(inputs: &LawInputs<'_>) -> f32 {
    let c = inputs.cfg.config();
    let mid = 0.5 * (c.tether_min_m + c.tether_max_m);
    inputs.spin.rate_rad_s * inputs.length_m / mid
}

/// Spin rate referred to the full length, |α̇|·(l/l_max)², rad/s (the spin maneuvers'
/// target quantity).
pub fn rate_at_full_length_rad_s(inputs: &LawInputs<'_>) -> f32 {
    let r = inputs.length_m / inputs.cfg.config().tether_max_m;
    inputs.spin.rate_rad_s.abs() * r * r
}

/// Table 2 this tick: the target length, or why the law cannot fly.
///
/// # Errors
/// [`StopReason::SpinTooSlow`] when |α̇| ≤ |ḟ|; [`StopReason::WinchTooSlow`] when the
/// transition is too long for a quarter spin or the efficiency too low.
pub fn fly(sense: Sense, inputs: &LawInputs<'_>) -> LawResult {
    let c = inputs.cfg.config();
    let rate = inputs.spin.rate_rad_s;
    if !(rate.abs() > inputs.orbit.true_anomaly_rate_rad_s.abs()) {
        return Err(StopReason::SpinTooSlow);
    }
    let p = plan(inputs);
    let fraction_ok = p.transition_s <= c.transition_fraction_max * p.quarter_spin_s;
    if !(fraction_ok && p.efficiency >= c.efficiency_min) {
        return Err(StopReason::WinchTooSlow);
    }
    let (a1, a2) = boundaries_rad(c.lambda1, inputs.length_m, inputs.orbit.radius_m);
    let ahead = lookahead_phase_rad(
        inputs.spin.alpha_rad,
        half_transition_rate_rad_s(inputs),
        p.transition_s,
    );
    let spin_direction = crate::math::sign(rate);
    let long = torque_sign(ahead, a1, a2) * spin_direction * sense.sign() > 0.0;
    Ok(LawOutput {
        target_length_m: extreme(inputs.cfg, long),
        efficiency: p.efficiency,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Config, ValidConfig};
    use crate::estimator::{Freshness, SpinEstimate};
    use crate::kepler::OrbitState;
    use crate::kepler::fixture::orbit_7000_km;
    use crate::tidal::TidalModel;

    /// A winch fast enough for a 0.05 rad/s spin: 6 km in 7 s, against a 31 s quarter
    /// spin at 4 km (fraction 0.22 ≤ 0.25).
    fn fast_winch() -> ValidConfig {
        Config {
            winch_rate_max_m_s: 1_000.0,
            winch_accel_max_m_s2: 1_000.0,
            ..Config::default()
        }
        .validate()
        .unwrap()
    }

    fn at(cfg: &ValidConfig, alpha: f32, rate: f32) -> Result<f32, StopReason> {
        let tidal = TidalModel::new(0.5, 3.986e14);
        let inputs = LawInputs {
            cfg,
            tidal: &tidal,
            spin: SpinEstimate {
                alpha_rad: alpha,
                rate_rad_s: rate,
                freshness: Freshness::Fresh,
            },
            length_m: 4_000.0,
            orbit: orbit_7000_km(),
            orbit_age_s: 0.0,
        };
        fly(Sense::Increase, &inputs).map(|o| o.target_length_m)
    }

    /// The first-order torque −(3μ/2ρ³)λ₁λ₂l² sin 2α agrees in sign with λ₁λ₂ l·RHS(6)
    /// (exact Eq 6, f64) on every quadrant interior, and RHS(6) changes sign at the Eq 20
    /// boundaries (λ₁ = 0.3 so α₁ ≠ π/2): sampled 1e-4 rad either side.
    #[test]
    fn torque_sign_matches_eq6() {
        let (l1, l, rho) = (0.3f64, 2.0e5f64, 7.0e6f64);
        let l2 = 1.0 - l1;
        let rhs6 = |a: f64| {
            let d1 = (rho * rho - 2.0 * rho * l2 * l * a.cos() + (l2 * l).powi(2)).powf(1.5);
            let d2 = (rho * rho + 2.0 * rho * l1 * l * a.cos() + (l1 * l).powi(2)).powf(1.5);
            -3.986e14 * rho * a.sin() / d1 + 3.986e14 * rho * a.sin() / d2
        };
        let (a1, a2) = boundaries_rad(l1 as f32, l as f32, rho as f32);
        assert!(a1 < FRAC_PI_2 && a1 > 1.5, "α₁ = {a1}");
        for k in 0..200 {
            let a = (k as f64 + 0.5) * std::f64::consts::TAU / 200.0;
            let s = torque_sign(a as f32, a1, a2);
            assert_eq!(rhs6(a).signum() as f32, s, "α = {a}");
        }
        for b in [a1 as f64, a2 as f64] {
            assert!(
                rhs6(b - 1e-4).signum() != rhs6(b + 1e-4).signum(),
                "no sign change at {b}"
            );
        }
    }

    /// Prograde spin-up: short on (0, α₁) and (π, α₂), long on (α₁, π) and (α₂, 2π)
    /// (evaluated well inside the quadrants so the 1.6 s look-ahead does not cross).
    #[test]
    fn spin_up_prograde_long_where_torque_positive() {
        let cfg = fast_winch();
        let (lmin, lmax) = (4_000.0, 10_000.0);
        assert_eq!(at(&cfg, 0.5, 0.05), Ok(lmin));
        assert_eq!(at(&cfg, 2.5, 0.05), Ok(lmax));
        assert_eq!(at(&cfg, 3.6, 0.05), Ok(lmin));
        assert_eq!(at(&cfg, 5.5, 0.05), Ok(lmax));
    }

    /// Retrograde spin-up swaps the long quadrants (torque must have the sign of h_s < 0).
    #[test]
    fn spin_up_retrograde_long_where_torque_negative() {
        let cfg = fast_winch();
        assert_eq!(at(&cfg, 0.5, -0.05), Ok(10_000.0));
        assert_eq!(at(&cfg, 2.5, -0.05), Ok(4_000.0));
    }

    /// The change is started half a transition before the boundary: just before α₁ (by
    /// less than ᾱ̇·t_tr/2, the angle swept in the first half of the deployment)
    /// prograde spin-up already asks for the long tether, and not earlier.
    #[test]
    fn spin_up_near_boundary_starts_early() {
        let cfg = fast_winch();
        let tidal = TidalModel::new(0.5, 3.986e14);
        let spin = SpinEstimate {
            alpha_rad: 1.0,
            rate_rad_s: 0.05,
            freshness: Freshness::Fresh,
        };
        let inputs = LawInputs {
            cfg: &cfg,
            tidal: &tidal,
            spin,
            length_m: 4_000.0,
            orbit: orbit_7000_km(),
            orbit_age_s: 0.0,
        };
        // Deploying from 4 km: the spin slows during the change, mean rate 0.05·4/7.
        let half = 0.05 * (4.0 / 7.0) * plan(&inputs).transition_s / 2.0;
        assert!(half > 0.01);
        assert!((half_transition_rate_rad_s(&inputs) - 0.05 * 4.0 / 7.0).abs() < 1e-7);
        assert_eq!(at(&cfg, FRAC_PI_2 - 0.5 * half, 0.05), Ok(10_000.0));
        assert_eq!(at(&cfg, FRAC_PI_2 - 2.0 * half, 0.05), Ok(4_000.0));
    }

    /// The default winch (50 m/s: 6 km in 122.5 s) cannot fly a 0.05 rad/s spin whose
    /// quarter turn is 31 s (at 4 km): refused, as is a spin slower than the orbit.
    #[test]
    fn spin_law_refuses_slow_winch_and_slow_spin() {
        let cfg = Config::default().validate().unwrap();
        assert_eq!(at(&cfg, 0.5, 0.05), Err(StopReason::WinchTooSlow));
        assert_eq!(at(&fast_winch(), 0.5, 1e-4), Err(StopReason::SpinTooSlow));
    }

    /// Planar Eqs 4–6 in f64: (ρ, φ, α, ρ̇, φ̇, α̇) → derivatives, for length l and rate l̇.
    fn eqs_4_to_6(s: [f64; 6], l: f64, ld: f64) -> [f64; 6] {
        let (mu, l1, l2) = (3.986_004_418e14f64, 0.5f64, 0.5f64);
        let [rho, _, al, rd, pd, ad] = s;
        let (c, sn) = (al.cos(), al.sin());
        let d1 = (rho * rho - 2.0 * rho * l2 * l * c + (l2 * l).powi(2)).powf(1.5);
        let d2 = (rho * rho + 2.0 * rho * l1 * l * c + (l1 * l).powi(2)).powf(1.5);
        let r4 = -mu * l1 * (rho - l2 * l * c) / d1 - mu * l2 * (rho + l1 * l * c) / d2;
        let r5 = mu * l1 * l2 * l * sn / d1 - mu * l1 * l2 * l * sn / d2;
        let r6 = -mu * rho * sn / d1 + mu * rho * sn / d2;
        let pdd = (r5 - 2.0 * rd * pd) / rho;
        [
            rd,
            pd,
            ad,
            rho * pd * pd + r4,
            pdd,
            (r6 - 2.0 * ld * (pd + ad)) / l - pdd,
        ]
    }

    /// Flies the law for 1500 s on the full model (RK4, 5 substeps per 0.1 s tick, the
    /// real winch limiter) and returns the relative change of |h_s| and its averaged
    /// prediction.
    fn fly_on_full_model(sense: Sense, spin: f64) -> (f64, f64) {
        let cfg = Config {
            tether_min_m: 4_000.0,
            tether_max_m: 4_500.0,
            winch_rate_max_m_s: 500.0,
            winch_accel_max_m_s2: 1_000.0,
            ..Config::default()
        }
        .validate()
        .unwrap();
        let tidal = TidalModel::new(0.5, 3.986e14);
        let mut winch = crate::winch::WinchLimiter::new(4_250.0, &cfg);
        let rho0 = 7.0e6f64;
        let mut s = [
            rho0,
            0.0,
            0.3,
            0.0,
            (3.986_004_418e14 / rho0.powi(3)).sqrt(),
            spin,
        ];
        let mut l = 4_250.0f64;
        let h = |s: &[f64; 6], l: f64| 0.25 * l * l * (s[4] + s[5]);
        let h0 = h(&s, l);
        let mut turns = 0.0f64;
        let mut efficiency = 0.0f32;
        for _ in 0..15_000 {
            let inputs = LawInputs {
                cfg: &cfg,
                tidal: &tidal,
                spin: SpinEstimate {
                    alpha_rad: s[2].rem_euclid(std::f64::consts::TAU) as f32,
                    rate_rad_s: s[5] as f32,
                    freshness: Freshness::Fresh,
                },
                length_m: l as f32,
                orbit: OrbitState {
                    radius_m: s[0] as f32,
                    true_anomaly_rate_rad_s: s[4] as f32,
                    ..orbit_7000_km()
                },
                orbit_age_s: 0.0,
            };
            let out = fly(sense, &inputs).unwrap();
            efficiency = out.efficiency;
            let ld = f64::from(
                winch
                    .command(Some(l as f32), Some(out.target_length_m), &cfg)
                    .signed_rate_m_s(),
            );
            let dt = 0.02;
            for _ in 0..5 {
                let add =
                    |a: [f64; 6], k: [f64; 6], f: f64| core::array::from_fn(|i| a[i] + f * k[i]);
                let k1 = eqs_4_to_6(s, l, ld);
                let k2 = eqs_4_to_6(add(s, k1, dt / 2.0), l + ld * dt / 2.0, ld);
                let k3 = eqs_4_to_6(add(s, k2, dt / 2.0), l + ld * dt / 2.0, ld);
                let k4 = eqs_4_to_6(add(s, k3, dt), l + ld * dt, ld);
                s = core::array::from_fn(|i| {
                    s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                });
                l += ld * dt;
                turns += s[5].abs() * dt / std::f64::consts::TAU;
            }
        }
        // Averaged prediction: per turn |Δh| = (3μ/2ρ³)(λ₁λ₂)²/|h|·2(l_max⁴ − l_min⁴)·η.
        let per_turn = 1.5 * 3.986_004_418e14 / rho0.powi(3) * 0.0625 / h0.abs()
            * 2.0
            * (4_500.0f64.powi(4) - 4_000.0f64.powi(4))
            * f64::from(efficiency);
        (
            (h(&s, l).abs() - h0.abs()) / h0.abs(),
            sense.sign() as f64 * per_turn * turns / h0.abs(),
        )
    }

    /// On the full model (paper Eqs 4–6, f64 RK4, not the first-order torque the schedule
    /// was derived from) spin-up raises |h_s| and spin-down lowers it, for both spin
    /// directions, and the change (about 0.8 % in 1500 s, 12 turns) agrees with the
    /// averaged prediction (3μ/2ρ³)(λ₁λ₂)²·2(l_max⁴ − l_min⁴)·η/|h_s| per turn within 10 %
    /// (the prediction holds ρ, α₁ = π/2 and α̇ ∝ 1/l² fixed within a turn and ignores the
    /// O(l/ρ) terms of the torque). Measured in Python on the same setup: +0.78 %, −0.80 %.
    #[test]
    fn spin_law_sign_on_full_model() {
        for spin in [0.05, -0.05] {
            for sense in [Sense::Increase, Sense::Decrease] {
                let (got, want) = fly_on_full_model(sense, spin);
                assert!(got * want > 0.0, "{sense:?} spin {spin}: {got} vs {want}");
                assert!(
                    ((got - want) / want).abs() < 0.1,
                    "{sense:?} spin {spin}: {got} vs {want}"
                );
            }
        }
    }
}
