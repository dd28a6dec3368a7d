//! Angle wrapping and guarded arithmetic shared by the estimator and the laws.
//!
//! Summary: every angle the controller keeps is wrapped to [0, 2π); differences of angles
//! are wrapped to [−π, π). All functions are total: a non-finite input gives a
//! non-finite or zero output that the callers check, never a panic.
//!
//! Trigonometry on the tick path is computed here in `f32`
//! ([`sin_cos`](crate::math::sin_cos), [`atan2`](crate::math::atan2)): libm's `f32`
//! functions compute in `f64`, which is soft-float on the Cortex-M4F (about
//! 1 200 instructions a `sinf` there, 91 % of a step); micromath's (maximum error 1.1e-3)
//! changed the laws' decisions when tried. These take a few dozen instructions, stay
//! within 8e-8 (sin, cos) and 3e-7 (atan2) of the exact value on the domains the
//! controller uses (tests below), and are the same bits on the host and the target (plain
//! `f32` arithmetic, no fused operations).
//!
//! Algorithm (sin, cos): Cody–Waite reduction by the multiple k of π/2 nearest to |x|,
//! with π/4 split in three parts whose products with k are exact for k < 2¹³ (hence the
//! domain |x| ≤ [`TRIG_ARG_MAX`](crate::math::TRIG_ARG_MAX)); then degree-7 (sin) and
//! degree-8 (cos) polynomials on [−π/4, π/4] (the Cephes `sinf` coefficients). Algorithm (atan2): the ratio of the
//! smaller to the larger magnitude in [0, 1], reduced once more about tan(π/8), a degree-9
//! odd polynomial (Cephes `atanf`), then the octant and the signs.

use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

/// Largest |x| accepted by [`sin_cos`], rad (the reduction is exact below it).
pub const TRIG_ARG_MAX: f32 = 4_096.0;

/// π/4 in three parts (8, 11 and 24 significant bits; Cephes), summing to π/4 beyond f32.
const PIO4_PARTS: [f32; 3] = [0.785_156_25, 2.418_756_5e-4, 3.774_895e-8];

/// (sin x, cos x); NaN for |x| > [`TRIG_ARG_MAX`] or non-finite x (module doc).
pub fn sin_cos(x: f32) -> (f32, f32) {
    let ax = x.abs();
    if !(ax <= TRIG_ARG_MAX) {
        return (f32::NAN, f32::NAN);
    }
    // Octant count, made even: r = |x| − j·π/4 ∈ [−π/4, π/4].
    let mut j = (ax * (4.0 / PI)) as u32;
    j += j & 1;
    let y = j as f32;
    let [p1, p2, p3] = PIO4_PARTS;
    let r = ((ax - y * p1) - y * p2) - y * p3;
    let z = r * r;
    let sin_r = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r;
    let cos_r =
        ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    let (s, c) = match (j >> 1) & 3 {
        0 => (sin_r, cos_r),
        1 => (cos_r, -sin_r),
        2 => (-sin_r, -cos_r),
        _ => (-cos_r, sin_r),
    };
    (if x < 0.0 { -s } else { s }, c)
}

/// atan(t) for t ∈ [0, 1] (module doc).
fn atan_unit(t: f32) -> f32 {
    let (base, x) = if t > 0.414_213_57 {
        (FRAC_PI_4, (t - 1.0) / (t + 1.0))
    } else {
        (0.0, t)
    };
    let z = x * x;
    base + (((8.053_744_5e-2 * z - 1.387_768_6e-1) * z + 1.997_771_1e-1) * z - 3.333_295e-1) * z * x
        + x
}

/// The angle of (x, y) in [−π, π], rad: 0 at (0, 0), NaN when an input is NaN.
pub fn atan2(y: f32, x: f32) -> f32 {
    let (ay, ax) = (y.abs(), x.abs());
    if ay == 0.0 && ax == 0.0 {
        return 0.0;
    }
    let mut t = if ay <= ax {
        atan_unit(ay / ax)
    } else {
        FRAC_PI_2 - atan_unit(ax / ay)
    };
    if x < 0.0 {
        t = PI - t;
    }
    if y < 0.0 { -t } else { t }
}

/// The exact remainder of finite `x` by f32 2π, with the sign of `x` (C `fmodf`): the
/// integer long division of the significands, one shift per binary order of magnitude
/// of x/2π (none below 2π, at most 125). libm's `fmodf` gets the same bits through a
/// 64-bit division, a software routine on the Cortex-M (about 1.2 KB of code).
fn fmod_tau(x: f32) -> f32 {
    let ax = x.abs();
    if !(ax >= TAU) {
        return x;
    }
    let (ux, uy) = (ax.to_bits(), TAU.to_bits());
    let (mut e, ey) = (ux >> 23, uy >> 23);
    let my = (uy & 0x007F_FFFF) | 0x0080_0000;
    let mut m = (ux & 0x007F_FFFF) | 0x0080_0000;
    // Invariant m < 2·my < 2²⁵: the remainder of (x's significand)·2^(e − ey) by my.
    while e > ey {
        if m >= my {
            m -= my;
        }
        m <<= 1;
        e -= 1;
    }
    if m >= my {
        m -= my;
    }
    if m == 0 {
        return 0.0 * x;
    }
    while m < 0x0080_0000 {
        m <<= 1;
        e -= 1;
    }
    let r = f32::from_bits((e << 23) | (m & 0x007F_FFFF));
    if x < 0.0 { -r } else { r }
}

/// `x` wrapped to [0, 2π) rad (non-finite input returns 0).
pub fn wrap_two_pi(x: f32) -> f32 {
    if !x.is_finite() {
        return 0.0;
    }
    let r = fmod_tau(x);
    let r = if r < 0.0 { r + TAU } else { r };
    // r + TAU can round up to TAU for tiny negative r.
    if r >= TAU { 0.0 } else { r }
}

/// `x` wrapped to [−π, π) rad (non-finite input returns 0); tests compare angles with it.
#[cfg(test)]
pub fn wrap_pi(x: f32) -> f32 {
    let r = wrap_two_pi(x + PI) - PI;
    if r >= PI { r - TAU } else { r }
}

/// ⌊x⌋ for x ≥ 0 (NaN and +∞ give themselves), the bits of libm's `floorf` there: below
/// 2²³ the truncating conversion to `u32` and back, above it x is an integer already.
pub fn floor_non_negative(x: f32) -> f32 {
    if x < 8_388_608.0 {
        (x as u32) as f32
    } else {
        x
    }
}

/// 3π/2 rounded up: the smallest f32 above 3π/2 = 4.712 388 98….
const THREE_PI_2_UP: f32 = 4.712_389;

/// Whether sin f > 0, for f in [0, 2π) (a wrapped angle): f ∈ (0, π). f32 π lies above
/// π, so this is exactly the sign of the correctly rounded sine (test below).
pub fn sin_is_positive(f: f32) -> bool {
    f > 0.0 && f < PI
}

/// Whether cos f < 0, for f in [0, 2π): f ∈ [f32 π/2, 3π/2 rounded up). Both f32 bounds
/// lie above the exact values, so this is exactly the sign of the correctly rounded
/// cosine (test below).
pub fn cos_is_negative(f: f32) -> bool {
    (FRAC_PI_2..THREE_PI_2_UP).contains(&f)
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

    /// The remainder by 2π is libm's `fmodf(x, 2π)` bit for bit on every 251st f32 bit
    /// pattern (17 million finite values of both signs, every exponent) and on every f32
    /// within 100 000 ulps of ±2π, ±4π and 0.
    #[test]
    fn fmod_tau_matches_libm() {
        let check = |x: f32| {
            if x.is_finite() {
                let (got, want) = (fmod_tau(x), libm::fmodf(x, TAU));
                assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "fmod({x}, 2π): {got} vs {want}"
                );
            }
        };
        for bits in (0..=u32::MAX).step_by(251) {
            check(f32::from_bits(bits));
        }
        for centre in [0.0f32, TAU, -TAU, 2.0 * TAU, -2.0 * TAU] {
            let bits = centre.to_bits();
            for d in 0..100_000u32 {
                check(f32::from_bits(bits.wrapping_add(d)));
                check(f32::from_bits(bits.wrapping_sub(d)));
            }
        }
    }

    /// The angle comparisons give the sign of libm's (correctly rounded) `sinf` and
    /// `cosf`, which the laws called before, on every f32 within 200 000 ulps of each
    /// zero and bound (0, π/2, π, 3π/2, 2π) and on a 1-million-point grid of [0, 2π).
    #[test]
    fn sign_tests_match_libm() {
        let check = |f: f32| {
            if (0.0..TAU).contains(&f) {
                assert_eq!(sin_is_positive(f), libm::sinf(f) > 0.0, "sin at {f}");
                assert_eq!(cos_is_negative(f), libm::cosf(f) < 0.0, "cos at {f}");
            }
        };
        for centre in [0.0f32, FRAC_PI_2, PI, THREE_PI_2_UP, TAU] {
            let bits = centre.to_bits();
            for d in 0..200_000u32 {
                check(f32::from_bits(bits.saturating_add(d)));
                check(f32::from_bits(bits.saturating_sub(d)));
            }
        }
        for k in 0..1_000_000u32 {
            check(k as f32 * (TAU / 1e6));
        }
    }

    /// ⌊x⌋ is libm's `floorf` bit for bit on every 257th non-negative bit pattern and
    /// around 2²³ and each integer up to 1 000.
    #[test]
    fn floor_non_negative_matches_libm() {
        let check = |x: f32| {
            let (got, want) = (floor_non_negative(x), libm::floorf(x));
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "floor({x:e}) = {got:e}, libm {want:e}"
            );
        };
        for bits in (0..=0x7FFF_FFFFu32).step_by(257) {
            check(f32::from_bits(bits));
        }
        for centre in (0..=1_000)
            .map(|k| k as f32)
            .chain([8_388_608.0, 16_777_216.0])
        {
            let b = centre.to_bits();
            for d in 0..64 {
                check(f32::from_bits(b + d));
                check(f32::from_bits(b.saturating_sub(d)));
            }
        }
        check(f32::INFINITY);
    }

    /// The largest |sin − sin_ref| and |cos − cos_ref| over `n` evenly spaced points of
    /// [lo, hi], against std's f64 functions of the same f32 argument.
    fn trig_error(lo: f32, hi: f32, n: u32) -> (f64, f64) {
        let (mut es, mut ec) = (0.0f64, 0.0f64);
        for k in 0..=n {
            let x = lo + (hi - lo) * (k as f32 / n as f32);
            let (s, c) = sin_cos(x);
            es = es.max((f64::from(s) - f64::from(x).sin()).abs());
            ec = ec.max((f64::from(c) - f64::from(x).cos()).abs());
        }
        (es, ec)
    }

    /// sin and cos within 8e-8 of the exact value on [−4, 2π + 4], which holds every
    /// argument the controller passes (wrapped angles, E, E/2, W/4 of the ramp
    /// efficiency), on 2 million points, and on the whole domain up to ±4 096 rad.
    /// Measured: 7.1e-8 (sin) and 7.7e-8 (cos) on the first, 7.8e-8 and 7.7e-8 on the
    /// second (libm's correctly rounded `sinf` is within 6e-8; micromath's 1.1e-3).
    /// Outside the domain and for NaN the result is NaN.
    #[test]
    fn sin_cos_error_bound_over_the_domain() {
        let (es, ec) = trig_error(-4.0, TAU + 4.0, 2_000_000);
        assert!(es < 8e-8 && ec < 8e-8, "near: sin {es:e}, cos {ec:e}");
        let (es, ec) = trig_error(-TRIG_ARG_MAX, TRIG_ARG_MAX, 2_000_000);
        assert!(es < 8e-8 && ec < 8e-8, "far: sin {es:e}, cos {ec:e}");
        for &x in &[0.0f32, -0.0, 1e-30, PI, -PI, FRAC_PI_2, TAU] {
            let (s, c) = sin_cos(x);
            assert!((f64::from(s) - f64::from(x).sin()).abs() < 8e-8, "{x}");
            assert!((f64::from(c) - f64::from(x).cos()).abs() < 8e-8, "{x}");
        }
        assert!(sin_cos(TRIG_ARG_MAX * 1.001).0.is_nan());
        assert!(sin_cos(f32::NAN).1.is_nan());
        assert!(sin_cos(f32::INFINITY).0.is_nan());
    }

    /// atan2 within 3e-7 rad of std's f64 `atan2` on every direction: 1 million angles on
    /// the unit circle at radii from 1e-6 to 1e6, the axes, and (0, 0) → 0. Measured
    /// 2.88e-7: the polynomial's 1.07e-7 on [0, 1] plus the rounding of π − t near π
    /// (half an ulp there is 1.2e-7) and of f32 π itself (8.7e-8).
    #[test]
    fn atan2_error_bound_over_the_circle() {
        let mut worst = 0.0f64;
        for k in 0..1_000_000u32 {
            let a = -core::f64::consts::PI + core::f64::consts::TAU * f64::from(k) / 1e6;
            let r = 10f64.powi((k % 13) as i32 - 6);
            let (y, x) = ((r * a.sin()) as f32, (r * a.cos()) as f32);
            let want = f64::from(y).atan2(f64::from(x));
            worst = worst.max((f64::from(atan2(y, x)) - want).abs());
        }
        assert!(worst < 3e-7, "atan2 error {worst:e}");
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert_eq!(atan2(0.0, 1.0), 0.0);
        assert!((atan2(1.0, 0.0) - FRAC_PI_2).abs() < 1e-7);
        assert!((atan2(0.0, -1.0) - PI).abs() < 1e-7);
        assert!((atan2(-1.0, 0.0) + FRAC_PI_2).abs() < 1e-7);
        assert!(atan2(f32::NAN, 1.0).is_nan());
    }
}
