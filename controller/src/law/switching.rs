//! Finite winch speed: how long a length change takes, where to centre it, and what it
//! costs against instantaneous switching.
//!
//! Summary: every bang-bang law switches between l_min and l_max at ideal phases (α
//! quadrant boundaries for Table 2, f = 0, π for Table 3, f = π/2, 3π/2 for Table 4). A
//! real winch needs [`transition_time_s`](crate::kinematics::transition_time_s) for the full swing, so the law starts the
//! change half a transition early: it evaluates its schedule at the look-ahead phase
//! [`lookahead_phase_rad`](crate::law::switching::lookahead_phase_rad) = phase + rate·t_tr/2, which centres the ramp on the ideal
//! point. The ramp still loses some effect: [`ramp_efficiency`](crate::law::switching::ramp_efficiency).
//!
//! Algorithm (transition time): a rate-limited, acceleration-limited move of Δl takes
//! Δl/v + v/a when Δl ≥ v²/a (trapezoid), else 2√(Δl/a) (triangle).
//!
//! Algorithm (efficiency): every law's rate integrand is, near its switching point, a
//! sine crossing zero: sin y with y = f for Tables 3 and 4 (Eqs 27, 29, up to the slowly
//! varying weight (1 + e cos f)⁻²) and y = 2α for Table 2 (torque ∝ sin 2α, Eq 6). The
//! control enters through u = (lᵖ − l_minᵖ)/(l_maxᵖ − l_minᵖ)·2 − 1 ∈ [−1, 1] with p = 2
//! for the orbit laws (F_r ∝ l², Eq 22) and p = 4 for the spin law (per unit α the
//! transferred momentum is ∫ l⁴ sin 2α dα, since α̇ ≈ h_s/(λ₁λ₂l²)). Ideal switching sets
//! u = sign(sin y), whose effect per half period is ∫|sin y| = 2. A linear length ramp of
//! width W (in y) centred on the zero loses
//!
//!   L(W) = ∫_{−W/2}^{W/2} (|sin y| − u(y) sin y) dy,
//!
//! the same for the up and the down switch (mirror symmetry), and there is one switch
//! per half period, so the expected efficiency is η = 1 − L(W)/2. For p = 1 this is
//! closed form: L = 2(1 − cos(W/2)) − (4/W)(sin(W/2) − (W/2)cos(W/2)) ≈ W²/12.
//!
//! Evaluation, for p = 1 ..= 4, without a quadrature: with y = W·t, t ∈ [−½, ½], the
//! length is l = m + d·t (m the mid length, d the swing), so u is a polynomial in t of
//! which only the odd terms a₁t + a₃t³ survive against the odd sin y:
//! a_k = C(p, k)ρᵏ / Σ_{k odd} C(p, k)(ρ/2)ᵏ with ρ = d/m (a₁ = 2 for p = 1 and 2, which
//! therefore lose the same). Then L = 4 sin²(W/4) − W Σ a_k J_k(W) with
//! J_k(W) = ∫_{−½}^{½} tᵏ sin(Wt) dt = 2 Σ_j (−1)ʲ W^{2j+1}/((2j+1)!·2^{k+2j+2}(k+2j+2)),
//! summed to [`SERIES_TERMS`](crate::law::switching::SERIES_TERMS) terms (fixed count;
//! for W < π the first omitted term is below 2e-9). One `f32` sine and about 40
//! operations, against the 32-point midpoint rule with 32 `sinf` and 32 `powf` (about
//! 77 000 instructions on the Cortex-M4F) that it replaces; the value is the exact
//! integral (the midpoint rule was off by up to 1.3e-3 at W = 3). Ramps wider than π
//! overlap the next switch: efficiency 0 (the law refuses).
//!
//! I/O: in, a length change Δl, the winch's rate and acceleration limits, a phase and
//! its rate; out, the transition time, the look-ahead phase at which a change starts so
//! that it is centred on its switching point, and the ramp efficiency in [0, 1].
//!
//! Parameters: none of its own; the callers pass `winch_rate_max_m_s`,
//! `winch_accel_max_m_s2`, `tether_min_m`, `tether_max_m`.
//!
//! Assumptions and limitations: the ramp is taken linear in phase (constant winch rate
//! and phase rate over the transition; the acceleration phases and the change of α̇ with
//! l during a Table 2 transition are neglected).

use core::f32::consts::PI;

use crate::math::{sin_cos, wrap_two_pi};

/// Terms of the series J_k(W) of the efficiency integral (module doc).
pub const SERIES_TERMS: usize = 7;

/// Per term j of the series: 1/(2j + 3), 1/(2j + 5) and 1/(4(2j + 2)(2j + 3)).
const SERIES: [[f32; 3]; SERIES_TERMS] = [
    [1.0 / 3.0, 1.0 / 5.0, 1.0 / 24.0],
    [1.0 / 5.0, 1.0 / 7.0, 1.0 / 80.0],
    [1.0 / 7.0, 1.0 / 9.0, 1.0 / 168.0],
    [1.0 / 9.0, 1.0 / 11.0, 1.0 / 288.0],
    [1.0 / 11.0, 1.0 / 13.0, 1.0 / 440.0],
    [1.0 / 13.0, 1.0 / 15.0, 1.0 / 624.0],
    [1.0 / 15.0, 1.0 / 17.0, 1.0 / 840.0],
];

/// The phase at which to evaluate an ideal switching schedule so that transitions of
/// `transition_s` are centred on its switching points: phase + rate·transition/2, wrapped.
pub fn lookahead_phase_rad(phase_rad: f32, rate_rad_s: f32, transition_s: f32) -> f32 {
    wrap_two_pi(phase_rad + rate_rad_s * transition_s * 0.5)
}

/// Expected efficiency of a bang-bang law with linear ramps of width `width_rad` (in the
/// integrand's sine argument) between `l_min_m` and `l_max_m`, when the effect scales as
/// l^`power` (1 ..= 4). In [0, 1]; 0 for widths ≥ π or invalid input (module doc).
pub fn ramp_efficiency(width_rad: f32, power: i32, l_min_m: f32, l_max_m: f32) -> f32 {
    let valid = (0.0..PI).contains(&width_rad)
        && l_max_m > l_min_m
        && l_min_m > 0.0
        && l_max_m.is_finite()
        && (1..=4).contains(&power);
    if !valid {
        return 0.0;
    }
    if width_rad == 0.0 {
        return 1.0;
    }
    // u(t) = a₁t + a₃t³ + (even terms), from C(p, 1) = p and C(p, 3).
    let p = power as f32;
    let (c1, c3) = (p, p * (p - 1.0) * (p - 2.0) / 6.0);
    let x = 0.5 * (l_max_m - l_min_m) / (0.5 * (l_max_m + l_min_m)); // ρ/2
    let norm = c1 * x + c3 * x * x * x;
    let (a1, a3) = (2.0 * c1 * x / norm, 8.0 * c3 * x * x * x / norm);
    // Σ_j (−1)ʲ W^{2j+1}/((2j+1)!·4ʲ) / (k + 2j + 2) for k = 1 and 3, by the ratio of
    // consecutive terms −W²/(4(2j+2)(2j+3)) (constants: no division in the loop).
    let w = width_rad;
    let w2 = w * w;
    let mut term = w;
    let (mut s1, mut s3) = (0.0f32, 0.0f32);
    for &[r1, r3, ratio] in &SERIES {
        s1 += term * r1;
        s3 += term * r3;
        term *= -w2 * ratio;
    }
    // J₁ = 2·2⁻³·s1, J₃ = 2·2⁻⁵·s3.
    let odd = a1 * 0.25 * s1 + a3 * 0.0625 * s3;
    let quarter = sin_cos(0.25 * w).0;
    let loss = 4.0 * quarter * quarter - w * odd;
    crate::math::clamp(1.0 - loss / 2.0, 0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    /// η from Eq L(W) by a 20 000-point f64 midpoint rule (error ~W³/(24·n²) < 1e-9).
    fn efficiency_f64(w: f64, p: i32, l_min: f64, l_max: f64) -> f64 {
        let n = 20_000;
        let (lo, span) = (l_min.powi(p), l_max.powi(p) - l_min.powi(p));
        let h = w / f64::from(n);
        let loss: f64 = (0..n)
            .map(|k| {
                let s = (f64::from(k) + 0.5) / f64::from(n);
                let y = (s - 0.5) * w;
                let u = 2.0 * ((l_min + s * (l_max - l_min)).powi(p) - lo) / span - 1.0;
                (y.sin().abs() - u * y.sin()) * h
            })
            .sum();
        1.0 - loss / 2.0
    }

    /// The series against the integral in f64 (a fine midpoint rule, and the closed form
    /// for p = 1) over the whole domain W ∈ [0, π) on 400 widths, for p = 1, 2, 4 and
    /// the tether ranges 4–10 km (the default), 20–180 km and 4–4.5 km (the full-model
    /// spin test): within 2.1e-7 (measured 1.98e-7: f32 rounding of a sum of O(1) terms;
    /// the series truncation is below 2e-9); for small W, η = 1 − W²/24 for p = 1.
    #[test]
    fn efficiency_matches_integral_over_the_domain() {
        let mut worst = 0.0f64;
        for &(l_min, l_max) in &[(4e3f32, 1e4f32), (2e4, 1.8e5), (4e3, 4.5e3)] {
            for &p in &[1, 2, 4] {
                for k in 0..400 {
                    let w = k as f32 * (PI / 400.0);
                    let want = efficiency_f64(f64::from(w), p, f64::from(l_min), f64::from(l_max));
                    let got = f64::from(ramp_efficiency(w, p, l_min, l_max));
                    worst = worst.max((got - want.clamp(0.0, 1.0)).abs());
                }
            }
        }
        assert!(worst < 2.1e-7, "efficiency error {worst:e}");
        for &w in &[0.1f64, 1.0, 3.0] {
            let h = w / 2.0;
            let loss = 2.0 * (1.0 - h.cos()) - (4.0 / w) * (h.sin() - h * h.cos());
            let got = f64::from(ramp_efficiency(w as f32, 1, 1.0, 2.0));
            assert!((got - (1.0 - loss / 2.0)).abs() < 2.1e-7, "W={w}");
        }
        assert!((ramp_efficiency(0.05, 1, 1.0, 2.0) - (1.0 - 0.05f32 * 0.05 / 24.0)).abs() < 1e-6);
        assert_eq!(ramp_efficiency(1.0, 5, 1.0, 2.0), 0.0);
        assert_eq!(ramp_efficiency(1.0, 0, 1.0, 2.0), 0.0);
    }

    /// Efficiency falls monotonically with width, is 1 at zero width, 0 from π on, and a
    /// nonlinear control (p = 4 over 4–10 km) costs more than a linear one at the same
    /// width (the ramp's midpoint is biased toward the short end).
    #[test]
    fn efficiency_shape() {
        assert_eq!(ramp_efficiency(0.0, 4, 4e3, 1e4), 1.0);
        assert_eq!(ramp_efficiency(PI, 4, 4e3, 1e4), 0.0);
        let mut last = 1.0;
        for k in 1..30 {
            let e = ramp_efficiency(k as f32 * 0.1, 4, 4e3, 1e4);
            assert!(e < last, "not monotone at {k}");
            last = e;
        }
        assert!(ramp_efficiency(1.0, 4, 4e3, 1e4) < ramp_efficiency(1.0, 1, 4e3, 1e4));
    }

    /// Centring: a transition of 2 s at 0.5 rad/s is evaluated 0.5 rad ahead (wrapped).
    #[test]
    fn lookahead_centres_the_ramp() {
        assert!((lookahead_phase_rad(1.0, 0.5, 2.0) - 1.5).abs() < 1e-6);
        assert!(
            (lookahead_phase_rad(0.1, -0.5, 2.0) - (core::f32::consts::TAU - 0.4)).abs() < 1e-5
        );
    }
}
