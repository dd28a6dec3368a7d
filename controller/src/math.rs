//! Angle wrapping and guarded arithmetic shared by the estimator and the laws.
//!
//! Summary: every angle the controller keeps is wrapped to [0, 2π); differences of angles
//! are wrapped to [−π, π). All functions are total: a non-finite input gives a
//! non-finite or zero output that the callers check, never a panic. libm supplies the
//! transcendental functions so host and target compute the same bits.

use core::f32::consts::{PI, TAU};

/// `x` wrapped to [0, 2π) rad (non-finite input returns 0).
pub fn wrap_two_pi(x: f32) -> f32 {
    if !x.is_finite() {
        return 0.0;
    }
    let r = libm::fmodf(x, TAU);
    let r = if r < 0.0 { r + TAU } else { r };
    // r + TAU can round up to TAU for tiny negative r.
    if r >= TAU { 0.0 } else { r }
}

/// `x` wrapped to [−π, π) rad (non-finite input returns 0).
pub fn wrap_pi(x: f32) -> f32 {
    let r = wrap_two_pi(x + PI) - PI;
    if r >= PI { r - TAU } else { r }
}

/// `value` if finite, else `fallback`.
pub fn finite_or(value: f32, fallback: f32) -> f32 {
    if value.is_finite() { value } else { fallback }
}

/// `x` clamped to [lo, hi]; NaN maps to `lo`.
pub fn clamp(x: f32, lo: f32, hi: f32) -> f32 {
    if x.is_nan() || x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// The sign of `x` as ±1 (zero and NaN count as +1).
pub fn sign(x: f32) -> f32 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wrapped values land in their half-open ranges, to within one ulp of 2π.
    #[test]
    fn wrapping_ranges() {
        for &x in &[-100.0f32, -TAU, -PI, -1e-9, 0.0, 1.0, PI, TAU, 7.0, 1e6] {
            let w = wrap_two_pi(x);
            assert!((0.0..TAU).contains(&w), "{x} -> {w}");
            let p = wrap_pi(x);
            assert!((-PI..PI).contains(&p), "{x} -> {p}");
        }
        assert!((wrap_two_pi(-0.5) - (TAU - 0.5)).abs() < 1e-6);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-6);
        assert_eq!(wrap_two_pi(f32::NAN), 0.0);
        assert_eq!(clamp(f32::NAN, 1.0, 2.0), 1.0);
        assert_eq!(clamp(5.0, 1.0, 2.0), 2.0);
    }
}
