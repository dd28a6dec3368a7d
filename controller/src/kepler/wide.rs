//! Double-`f32` arithmetic for the orbit updates, so that no `f64` arithmetic is linked.
//!
//! Summary: a [`Wide`] is the unevaluated sum hi + lo of two `f32` with |lo| ≤ ulp(hi)/2,
//! about 48 significant bits. The orbit updates need more than `f32`'s 24 bits (the phase
//! increment of the mean anomaly must be right to ~1e-13 for the 30-day drift bound; the
//! fix's eccentricity vector is a difference of nearly equal terms) but `f64` arithmetic is
//! soft-float on the Cortex-M4F: about 3.5 KB of `compiler_builtins` and libm code and up
//! to 9 000 instructions a fix. These take a few dozen FPU instructions an operation.
//!
//! Algorithm: Dekker's and Knuth's error-free transformations without fused operations
//! (the same bits on the host and the target): `two_sum` gives a + b exactly as s + err,
//! `two_prod` gives a·b exactly as p + err by splitting each factor in two 12-bit halves
//! (factor 2¹² + 1). Multiplication, division and square root are the usual
//! double-single forms (one correction term; the square root one Newton step from an
//! `f32` reciprocal square root). The conversion from `f64` is exact to 2⁻⁴⁸ relative
//! and uses no `f64` arithmetic: the residual x − (x as f32) is formed from the bit
//! patterns.
//!
//! Assumptions and limitations: every magnitude (operands, products and intermediate
//! terms) below 1e31, so that the split cannot overflow, and above 1e-30, so that the low
//! parts stay normal; the callers keep to that (their domains are checked before). NaN
//! and infinity propagate (as NaN), so a comparison on the result fails and the caller
//! refuses the update. Errors over the domains used are measured by the tests below.

/// A value hi + lo, |lo| ≤ ulp(hi)/2 (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Wide {
    /// The value rounded to `f32`.
    pub hi: f32,
    /// The rest.
    pub lo: f32,
}

/// Dekker's split factor for `f32`: 2¹² + 1.
const SPLIT: f32 = 4_097.0;

/// a + b = s + err exactly (Knuth).
fn two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// a + b = s + err exactly, for |a| ≥ |b| (Dekker).
fn fast_two_sum(a: f32, b: f32) -> Wide {
    let s = a + b;
    Wide {
        hi: s,
        lo: b - (s - a),
    }
}

/// a = hi + lo with 12 significant bits in each.
fn split(a: f32) -> (f32, f32) {
    let c = SPLIT * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// a·b = p + err exactly (Dekker).
fn two_prod(a: f32, b: f32) -> (f32, f32) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

impl Wide {
    /// hi + lo from two `f32` (`lo` below half an ulp of `hi`).
    pub const fn new(hi: f32, lo: f32) -> Self {
        Self { hi, lo }
    }

    /// An `f32`, exactly.
    pub const fn from_f32(x: f32) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    /// A `u32`, exactly: its two 16-bit halves are exact in `f32` (the hardware
    /// conversion; a 64-bit one would be a software routine).
    pub fn from_u32(x: u32) -> Self {
        let (s, e) = two_sum((x >> 16) as f32 * 65_536.0, (x & 0xFFFF) as f32);
        Self { hi: s, lo: e }
    }

    /// An `f64` to 2⁻⁴⁸ relative (exactly its `f32` rounding in `hi`), by integer
    /// arithmetic on the bit patterns. Infinite `hi` when |x| exceeds `f32::MAX`; the low
    /// part is dropped (relative error 2⁻²⁴) when |x| < 2⁻⁷⁴, where its scale is not a
    /// normal `f32`.
    pub fn from_f64(x: f64) -> Self {
        let hi = x as f32;
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7FF) as i32;
        let hbits = hi.to_bits();
        let hexp = ((hbits >> 23) & 0xFF) as i32;
        // |x| = m·2^(exp − 1075), |hi| = hm·2^(hexp − 150); scale of the residual's unit.
        let scale = exp - 1075 + 127;
        if exp == 0 || hexp == 0 || hexp == 0xFF || !(1..=254).contains(&scale) {
            return Self::from_f32(hi);
        }
        let m = ((bits & 0x000F_FFFF_FFFF_FFFF) | 0x0010_0000_0000_0000) as i64;
        let hm = i64::from((hbits & 0x007F_FFFF) | 0x0080_0000);
        // 29, or 30 when the rounding carried into the next binade.
        let shift = (hexp - 150) - (exp - 1075);
        // |x| − |hi| in units of 2^(exp − 1075): at most 2^(shift − 1), exact in i32.
        let d = (m - (hm << shift)) as i32;
        let lo = d as f32 * f32::from_bits((scale as u32) << 23);
        Self {
            hi,
            lo: if bits >> 63 == 1 { -lo } else { lo },
        }
    }

    /// −x.
    pub fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    /// x·2ᵏ for a power of two `p` = 2ᵏ (exact).
    pub fn scale(self, p: f32) -> Self {
        Self {
            hi: self.hi * p,
            lo: self.lo * p,
        }
    }

    /// x + y (one copy of the code: the conversions call it some thirty times).
    #[inline(never)]
    pub fn add(self, y: Self) -> Self {
        let (s, e) = two_sum(self.hi, y.hi);
        let (t, f) = two_sum(self.lo, y.lo);
        let r = fast_two_sum(s, e + t);
        fast_two_sum(r.hi, r.lo + f)
    }

    /// x − y.
    pub fn sub(self, y: Self) -> Self {
        self.add(y.neg())
    }

    /// x·y (one copy of the code, as [`Wide::add`]).
    #[inline(never)]
    pub fn mul(self, y: Self) -> Self {
        let (p, e) = two_prod(self.hi, y.hi);
        fast_two_sum(p, e + (self.hi * y.lo + self.lo * y.hi))
    }

    /// x/y.
    pub fn div(self, y: Self) -> Self {
        let q1 = self.hi / y.hi;
        let r = self.sub(y.mul(Self::from_f32(q1)));
        let q2 = r.hi / y.hi;
        let r = r.sub(y.mul(Self::from_f32(q2)));
        let q3 = r.hi / y.hi;
        fast_two_sum(q1, q2).add(Self::from_f32(q3))
    }

    /// √x (NaN for x < 0, 0 for 0).
    pub fn sqrt(self) -> Self {
        if !(self.hi > 0.0) {
            return Self::from_f32(if self.hi == 0.0 { 0.0 } else { f32::NAN });
        }
        // 1/√hi to the f32 floor: the exponent-halving guess (3.4e-2) and four Newton steps.
        let mut y = f32::from_bits(0x5F37_59DF - (self.hi.to_bits() >> 1));
        for _ in 0..4 {
            y *= 1.5 - 0.5 * self.hi * y * y;
        }
        // s = √x to 2⁻²³, then one Newton step with the exact residual x − s².
        let s = self.hi * y;
        let (p, e) = two_prod(s, s);
        let residual = ((self.hi - p) - e) + self.lo;
        fast_two_sum(s, residual * y * 0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn val(w: Wide) -> f64 {
        f64::from(w.hi) + f64::from(w.lo)
    }

    fn rel(got: f64, want: f64) -> f64 {
        ((got - want) / want).abs()
    }

    /// A deterministic spread of values over the orders of magnitude the orbit updates
    /// use (1e-12 … 1e24), with every bit of the f64 significand exercised.
    fn samples() -> impl Iterator<Item = f64> {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        (0..200_000).map(move |_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            10f64.powf(-12.0 + 36.0 * unit)
        })
    }

    /// Catches a wrong residual (sign, shift or the carried binade): hi is the f32
    /// rounding and hi + lo is x within 1.9e-15 relative (measured 1.78e-15 on 200 000
    /// values and both signs; 2⁻⁴⁸ = 3.55e-15).
    #[test]
    fn from_f64_is_exact_to_48_bits() {
        let mut worst = 0.0f64;
        for x in samples() {
            for x in [x, -x] {
                let w = Wide::from_f64(x);
                assert_eq!(w.hi.to_bits(), (x as f32).to_bits());
                worst = worst.max(rel(val(w), x));
            }
        }
        assert!(worst < 1.9e-15, "worst {worst:e}");
        for x in [0.0, 1.0, 0.5, 3.986_004_418e14, 7.0e6, f64::from(f32::MAX)] {
            assert!(rel(val(Wide::from_f64(x)), x) < 3.55e-15 || x == 0.0);
        }
        assert!(Wide::from_f64(1e300).hi.is_infinite());
        for x in [0, 1, 65_535, 65_536, 16_777_217, 100_000, 4_294_967_295u32] {
            assert_eq!(val(Wide::from_u32(x)), f64::from(x));
        }
    }

    /// The operations' relative errors over the domain above (operands 1e-12 … 1e24,
    /// quotients kept within 1e-30 … 1e30): measured maxima mul 1.32e-14, div 8.99e-15,
    /// sqrt 2.44e-14, add of same-signed values 6.57e-15 (bounds a few per cent above).
    /// Catches a dropped correction term (each alone gives ≥ 6e-8).
    #[test]
    fn operations_error_bounds() {
        let xs: std::vec::Vec<f64> = samples().collect();
        let (mut mul, mut div, mut sqrt, mut add) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for pair in xs.chunks_exact(2) {
            let (x, y) = (pair[0], pair[1]);
            let (wx, wy) = (Wide::from_f64(x), Wide::from_f64(y));
            let (vx, vy) = (val(wx), val(wy));
            mul = mul.max(rel(val(wx.mul(wy)), vx * vy));
            if (1e-30..1e30).contains(&(vx / vy)) {
                div = div.max(rel(val(wx.div(wy)), vx / vy));
            }
            sqrt = sqrt.max(rel(val(wx.sqrt()), vx.sqrt()));
            add = add.max(rel(val(wx.add(wy)), vx + vy));
        }
        assert!(mul < 1.4e-14, "mul {mul:e}");
        assert!(div < 9.5e-15, "div {div:e}");
        assert!(sqrt < 2.5e-14, "sqrt {sqrt:e}");
        assert!(add < 6.9e-15, "add {add:e}");
    }

    proptest! {
        /// Differences of nearly equal values (the fix's v² − μ/r) are exact to the
        /// inputs' 48 bits: the error is relative to the operands, not to the result.
        #[test]
        fn sub_error_is_relative_to_operands(x in 1.0f64..1e12, d in -1e-3f64..1e-3) {
            let y = x * (1.0 + d);
            let (wx, wy) = (Wide::from_f64(x), Wide::from_f64(y));
            let got = val(wx.sub(wy));
            let want = val(wx) - val(wy);
            prop_assert!((got - want).abs() <= 1.2e-14 * x);
        }
    }

    /// Non-finite and negative inputs give NaN (so the caller's comparisons fail).
    #[test]
    fn invalid_inputs_give_nan() {
        assert!(Wide::from_f32(-1.0).sqrt().hi.is_nan());
        assert_eq!(Wide::from_f32(0.0).sqrt().hi, 0.0);
        let inf = Wide::from_f32(f32::INFINITY);
        assert!(inf.sub(inf).hi.is_nan());
        assert!(Wide::from_f32(1.0).div(Wide::from_f32(0.0)).hi.is_nan());
    }
}
