//! Finite winch speed: how long a length change takes, where to centre it, and what it
//! costs against instantaneous switching.
//!
//! Summary: every bang-bang law switches between l_min and l_max at ideal phases (α
//! quadrant boundaries for Table 2, f = 0, π for Table 3, f = π/2, 3π/2 for Table 4). A
//! real winch needs [`transition_time_s`](crate::law::switching::transition_time_s) for the full swing, so the law starts the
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
//! closed form: L = 2(1 − cos(W/2)) − (4/W)(sin(W/2) − (W/2)cos(W/2)) ≈ W²/12. It is
//! evaluated by a [`QUADRATURE_POINTS`](crate::law::switching::QUADRATURE_POINTS)-point midpoint rule (fixed count). Ramps wider
//! than π overlap the next switch: efficiency 0 (the law refuses).
//!
//! Assumptions and limitations: the ramp is taken linear in phase (constant winch rate
//! and phase rate over the transition; the acceleration phases and the change of α̇ with
//! l during a Table 2 transition are neglected).

use core::f32::consts::PI;

use crate::math::wrap_two_pi;

/// Midpoint-rule points of the efficiency integral.
pub const QUADRATURE_POINTS: usize = 32;

/// Time for a rate- and acceleration-limited move of `delta_m`, s (0 for non-positive or
/// non-finite input; ∞ when the limits are not positive).
pub fn transition_time_s(delta_m: f32, rate_max_m_s: f32, accel_max_m_s2: f32) -> f32 {
    if !(delta_m > 0.0 && delta_m.is_finite()) {
        return 0.0;
    }
    if !(rate_max_m_s > 0.0 && accel_max_m_s2 > 0.0) {
        return f32::INFINITY;
    }
    let v = rate_max_m_s;
    if delta_m >= v * v / accel_max_m_s2 {
        delta_m / v + v / accel_max_m_s2
    } else {
        2.0 * libm::sqrtf(delta_m / accel_max_m_s2)
    }
}

/// The phase at which to evaluate an ideal switching schedule so that transitions of
/// `transition_s` are centred on its switching points: phase + rate·transition/2, wrapped.
pub fn lookahead_phase_rad(phase_rad: f32, rate_rad_s: f32, transition_s: f32) -> f32 {
    wrap_two_pi(phase_rad + rate_rad_s * transition_s * 0.5)
}

/// Expected efficiency of a bang-bang law with linear ramps of width `width_rad` (in the
/// integrand's sine argument) between `l_min_m` and `l_max_m`, when the effect scales as
/// l^`power`. In [0, 1]; 0 for widths ≥ π or invalid input.
pub fn ramp_efficiency(width_rad: f32, power: i32, l_min_m: f32, l_max_m: f32) -> f32 {
    if !((0.0..PI).contains(&width_rad) && l_max_m > l_min_m && l_min_m > 0.0) {
        return 0.0;
    }
    if width_rad == 0.0 {
        return 1.0;
    }
    let lo = libm::powf(l_min_m, power as f32);
    let span = libm::powf(l_max_m, power as f32) - lo;
    let h = width_rad / QUADRATURE_POINTS as f32;
    let mut loss = 0.0f32;
    for k in 0..QUADRATURE_POINTS {
        let s = (k as f32 + 0.5) / QUADRATURE_POINTS as f32; // ramp fraction
        let y = (s - 0.5) * width_rad;
        let l = l_min_m + s * (l_max_m - l_min_m);
        let u = 2.0 * (libm::powf(l, power as f32) - lo) / span - 1.0;
        let sy = libm::sinf(y);
        loss += (sy.abs() - u * sy) * h;
    }
    crate::math::clamp(1.0 - loss / 2.0, 0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Trapezoid and triangle profiles, exact to f32 rounding (1e-5 relative).
    #[test]
    fn transition_time_profiles() {
        assert!((transition_time_s(6000.0, 10.0, 1.0) - 610.0).abs() < 1e-3);
        assert!((transition_time_s(50.0, 10.0, 1.0) - 2.0 * 50.0f32.sqrt()).abs() < 1e-4);
        assert_eq!(transition_time_s(0.0, 10.0, 1.0), 0.0);
        assert_eq!(transition_time_s(f32::NAN, 10.0, 1.0), 0.0);
        assert_eq!(transition_time_s(1.0, 0.0, 1.0), f32::INFINITY);
    }

    /// For p = 1 the quadrature matches the closed form 1 − L(W)/2 within the midpoint
    /// rule's bound: the loss integrand has |f''| ≤ 1 + 4/W, so the error in η is at most
    /// W·h²·(1 + 4/W)/48 with h = W/32 (1.3e-3 at W = 3, 3.3e-4 at W = 2), plus 1e-5 for
    /// f32 rounding; for small W, η = 1 − W²/24 to 1e-5.
    #[test]
    fn linear_ramp_matches_closed_form() {
        for &w in &[0.1f32, 0.5, 1.0, 2.0, 3.0] {
            let h = w / 2.0;
            let loss = 2.0 * (1.0 - h.cos()) - (4.0 / w) * (h.sin() - h * h.cos());
            let want = 1.0 - loss / 2.0;
            let got = ramp_efficiency(w, 1, 1.0, 2.0);
            let h = w / QUADRATURE_POINTS as f32;
            let tol = w * h * h * (1.0 + 4.0 / w) / 48.0 + 1e-5;
            assert!((got - want).abs() < tol, "W={w}: {got} vs {want}");
        }
        assert!((ramp_efficiency(0.05, 1, 1.0, 2.0) - (1.0 - 0.05f32 * 0.05 / 24.0)).abs() < 1e-5);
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
