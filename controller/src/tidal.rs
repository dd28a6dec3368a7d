//! Averaged tidal force on the spinning tether, F_r(ρ, l) (paper Eqs 9, 22), and its
//! inverse l(F_r).
//!
//! Summary: for a spin fast against the orbit (|α̇| ≫ |φ̇|), the mass center feels the
//! central force F_C of Eq 9 (complete elliptic integrals K, E). Its departure from the
//! point-mass field, F_r = F_C + μ/ρ² (Eq 22), is what every orbit law modulates.
//! Computing F_r as that difference in `f32` cancels ~7 of 7 digits (F_r/F_C ~ 1e-7 for
//! l = 10 km in LEO), so it is computed directly as a series of positive terms.
//!
//! Algorithm: end mass i sits at distance d_i from the center of mass (d₁ = λ₂l,
//! d₂ = λ₁l). Averaging its potential −μλ_i/|ρ⃗ − d⃗_i| over the spin angle α uses the
//! Legendre expansion 1/|ρ⃗ − d⃗| = Σ_k d^k/ρ^{k+1} P_k(cos α) and the planar average
//! ⟨P_k(cos α)⟩_α = P_k(0)² (zero for odd k). The radial force −∂U/∂ρ is then
//!
//!   F_C = −(μ/ρ²) Σ_{n≥0} (2n+1) P_2n(0)² Σ_i λ_i η_i^{2n},  η₁ = λ₂l/ρ, η₂ = λ₁l/ρ,
//!
//! and dropping n = 0 (the point mass, since Σλ_i = 1):
//!
//!   F_r = −(μ/ρ²) Σ_{n≥1} c_n s_n (l/ρ)^{2n},  c_n = (2n+1) P_2n(0)²,
//!   s_n = λ₁λ₂^{2n} + λ₂λ₁^{2n},
//!
//! whose first term is −3μλ₁λ₂l²/(4ρ⁴) (s₁ = λ₁λ₂). This is the hypergeometric series of
//! Eq 9's K and E about parameter m = 0, summed to a fixed order: the fixed-count
//! elliptic method. Eq 9 itself holds with its printed argument 2√x/(1+x) read as the
//! modulus k (parameter m = k² = 4x/(1+x)²), and F(−η) = F(η) (imaginary-modulus
//! transformation); read as the parameter it is wrong. The tests check both against
//! the numerical average of Eq 4. (The brief for this module wrote the coefficient as (4n+1); that
//! contradicts its own first term 3/4; (2n+1) is the derivative of the n-th potential
//! term ρ^{−(2n+1)} and gives 3/4. The tests pin it against a numerical average of the
//! exact Eq 4 force.)
//!
//! Truncation: [`TERMS`](crate::tidal::TERMS) = 4 terms are kept. With s_n ≤ λ₁λ₂ and c_n ≤ 0.67 for n ≥ 5,
//! the remainder relative to the first term is at most Σ_{n≥5} (c_n/c₁)(l/ρ)^{2n−2} ≤
//! 0.89·(l/ρ)⁸/(1 − (l/ρ)²), i.e. ≤ 9.0e-9 for l/ρ ≤ 0.1: below the `f32` rounding
//! (6e-8). The configuration enforces l_max ≤ 0.1·(perigee floor radius).
//!
//! Inverse: l(F_r) solves P(y) = −F_r ρ²/μ for y = (l/ρ)² by [`INVERSE_NEWTON_STEPS`](crate::tidal::INVERSE_NEWTON_STEPS)
//! Newton steps from the quadrupole guess y₀ = q/(c₁s₁), q = −F_rρ²/μ. The guess is off by at most the relative size of the n ≥ 2 terms (≤ 1 % at l/ρ = 0.1),
//! so three quadratically converging steps reach `f32` precision.
//!
//! I/O: ρ, l in m, λ₁, μ; out F_r in m/s² (negative: the tether is pulled inward more
//! than a point mass) or l in m.
//!
//! Assumptions and limitations: uniform average over α (constant spin rate over a
//! turn); planar; l/ρ ≤ 0.1.

/// Series terms kept (n = 1 ..= TERMS).
pub const TERMS: usize = 4;

/// Newton steps of the inverse l(F_r).
pub const INVERSE_NEWTON_STEPS: usize = 3;

/// c_n = (2n+1)·P_2n(0)², n = 1 ..= 4: 3·(1/2)², 5·(3/8)², 7·(5/16)², 9·(35/128)².
const COEFFICIENTS: [f32; TERMS] = [0.75, 0.703_125, 0.683_593_75, 0.672_912_6];

/// The mass split of the tether, precomputed: s_n·c_n of the series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TidalModel {
    mu_m3_s2: f32,
    weights: [f32; TERMS],
}

impl TidalModel {
    /// The series weights for mass fraction `lambda1` (λ₂ = 1 − λ₁) and μ.
    pub fn new(lambda1: f32, mu_m3_s2: f32) -> Self {
        let l1 = lambda1;
        let l2 = 1.0 - lambda1;
        let mut weights = [0.0; TERMS];
        let (mut p1, mut p2) = (1.0f32, 1.0f32);
        for (w, c) in weights.iter_mut().zip(COEFFICIENTS) {
            p1 *= l1 * l1;
            p2 *= l2 * l2;
            *w = c * (l1 * p2 + l2 * p1);
        }
        Self { mu_m3_s2, weights }
    }

    /// P(y) = Σ w_n yⁿ and P'(y), by Horner's rule (all terms positive for y > 0).
    fn poly(&self, y: f32) -> (f32, f32) {
        let mut p = 0.0f32;
        let mut dp = 0.0f32;
        for &w in self.weights.iter().rev() {
            dp = dp * y + p;
            p = p * y + w;
        }
        // p currently holds Σ w_n y^{n−1}; multiply by y.
        (p * y, p + y * dp)
    }

    /// Averaged radial perturbation F_r(ρ, l), m/s² (Eq 22 via the series above).
    /// Non-finite or non-positive ρ gives NaN.
    pub fn radial_force_m_s2(&self, radius_m: f32, length_m: f32) -> f32 {
        if !(radius_m > 0.0) {
            return f32::NAN;
        }
        let x = length_m / radius_m;
        let (p, _) = self.poly(x * x);
        -(self.mu_m3_s2 / (radius_m * radius_m)) * p
    }

    /// The length l that gives the averaged force `force_m_s2` at radius ρ, m.
    /// `None` when the force is not negative and finite, or the length would exceed
    /// 0.1·ρ (outside the series accuracy).
    pub fn length_for_force_m(&self, radius_m: f32, force_m_s2: f32) -> Option<f32> {
        if !(radius_m > 0.0 && radius_m.is_finite() && force_m_s2 < 0.0 && force_m_s2.is_finite()) {
            return None;
        }
        let q = -force_m_s2 * radius_m * radius_m / self.mu_m3_s2;
        let first = self.weights.first().copied().unwrap_or(0.0);
        if !(first > 0.0) {
            return None;
        }
        let mut y = q / first;
        for _ in 0..INVERSE_NEWTON_STEPS {
            let (p, dp) = self.poly(y);
            if dp > 0.0 {
                y -= (p - q) / dp;
            }
        }
        (y > 0.0 && y <= 0.01).then(|| radius_m * libm::sqrtf(y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.986_004_418e14;

    /// The exact radial acceleration of Eq 4 (right-hand side), f64.
    fn eq4_radial(rho: f64, l: f64, alpha: f64, l1: f64) -> f64 {
        let l2 = 1.0 - l1;
        let c = alpha.cos();
        let d1 = (rho * rho - 2.0 * rho * l2 * l * c + (l2 * l).powi(2)).powf(1.5);
        let d2 = (rho * rho + 2.0 * rho * l1 * l * c + (l1 * l).powi(2)).powf(1.5);
        -MU * l1 * (rho - l2 * l * c) / d1 - MU * l2 * (rho + l1 * l * c) / d2
    }

    /// F_r from the numerical average of Eq 4 over α (periodic trapezoid rule, spectrally
    /// accurate: 2048 points resolve l/ρ ≤ 0.1 to rounding), f64.
    fn averaged_reference(rho: f64, l: f64, l1: f64) -> f64 {
        let n = 2048;
        let sum: f64 = (0..n)
            .map(|k| eq4_radial(rho, l, k as f64 * std::f64::consts::TAU / n as f64, l1))
            .sum();
        sum / n as f64 + MU / (rho * rho)
    }

    /// The series in f64 with `terms` terms, c_n from the Legendre values.
    fn series_f64(rho: f64, l: f64, l1: f64, terms: usize) -> f64 {
        let l2 = 1.0 - l1;
        let mut p0 = 1.0f64; // P_2n(0) by the recurrence P_2n(0) = −(2n−1)/(2n)·P_2n−2(0)
        let mut total = 0.0;
        for n in 1..=terms {
            p0 *= -((2 * n - 1) as f64) / ((2 * n) as f64);
            let s = l1 * (l2 * l / rho).powi(2 * n as i32) + l2 * (l1 * l / rho).powi(2 * n as i32);
            total += (2 * n + 1) as f64 * p0 * p0 * s;
        }
        -MU / (rho * rho) * total
    }

    /// The f32 series matches the numerical average of the exact Eq 4 force to 2e-6
    /// relative (f64 reference; its cancellation error is ≤ 1e-16·|F_C/F_r| ≤ 1e-7 at
    /// l/ρ = 1e-4 and negligible above) for l/ρ from 1e-4 to 0.1 and two mass splits.
    /// 2e-6 is ~30 f32 ulps: the Horner sum and μ/ρ² are a handful of roundings each.
    #[test]
    fn series_matches_numerical_average_of_eq4() {
        for &l1 in &[0.5f64, 0.2] {
            let model = TidalModel::new(l1 as f32, MU as f32);
            for &rho in &[6.8e6f64, 4.2e7] {
                for &x in &[1e-4f64, 1e-3, 1e-2, 0.05, 0.1] {
                    let l = x * rho;
                    let want = averaged_reference(rho, l, l1);
                    let got = model.radial_force_m_s2(rho as f32, l as f32) as f64;
                    let rel = (got - want).abs() / want.abs();
                    let tol = if x < 5e-4 {
                        2e-6 + 1e-16 * MU / (rho * rho) / want.abs()
                    } else {
                        2e-6
                    };
                    assert!(rel < tol, "λ1={l1} ρ={rho} l/ρ={x}: rel err {rel:e}");
                }
            }
        }
    }

    /// K(m), E(m) with parameter m = k², by the arithmetic-geometric mean (f64).
    fn elliptic_k_e(m: f64) -> (f64, f64) {
        let (mut a, mut b, mut c) = (1.0f64, (1.0 - m).sqrt(), m.sqrt());
        let (mut sum, mut pow) = (0.5 * c * c, 1.0f64);
        for _ in 0..40 {
            (a, b, c) = ((a + b) / 2.0, (a * b).sqrt(), (a - b) / 2.0);
            pow *= 2.0;
            sum += pow * c * c / 2.0;
        }
        let k = std::f64::consts::PI / (2.0 * a);
        (k, k * (1.0 - sum))
    }

    /// Paper Eq 9 with F(x) = K/(1+x) + E/(1−x), the argument q = 2√x/(1+x) taken as the
    /// modulus (m = q²) or, wrongly, as the parameter (m = q), evaluated at |η|.
    fn eq9(rho: f64, l: f64, l1: f64, modulus: bool) -> f64 {
        let f = |x: f64| {
            let q = 2.0 * x.sqrt() / (1.0 + x);
            let (k, e) = elliptic_k_e(if modulus { q * q } else { q });
            k / (1.0 + x) + e / (1.0 - x)
        };
        let l2 = 1.0 - l1;
        -MU / (std::f64::consts::PI * rho * rho) * (l1 * f(l2 * l / rho) + l2 * f(l1 * l / rho))
    }

    /// Eq 9 read with the modulus reproduces the numerical average of Eq 4 (F_C to 1e-12
    /// relative: f64 AGM and trapezoid), and F_r = F_C + μ/ρ² from it matches the series
    /// to 1e-9 relative at l/ρ = 0.05: F_C's ~1e-15 relative f64 error is amplified by
    /// |F_C/F_r| ≈ 2.5e3 in the difference, ~3e-12. Read as the parameter, Eq 9 is off
    /// by more than 100 % of F_r.
    #[test]
    fn eq9_holds_with_modulus_reading_only() {
        let (rho, l1) = (7.0e6f64, 0.3f64);
        let l = 0.05 * rho;
        let reference = averaged_reference(rho, l, l1) - MU / (rho * rho);
        let modulus = eq9(rho, l, l1, true);
        assert!(((modulus - reference) / reference).abs() < 1e-12);
        let fr_series = series_f64(rho, l, l1, 40);
        let fr_eq9 = modulus + MU / (rho * rho);
        assert!(
            ((fr_eq9 - fr_series) / fr_series).abs() < 1e-9,
            "{fr_eq9} vs {fr_series}"
        );
        let parameter = eq9(rho, l, l1, false) + MU / (rho * rho);
        assert!(((parameter - fr_series) / fr_series).abs() > 1.0);
    }

    /// The truncation bound stated in the module doc: 4 terms against 40 (f64) differ by
    /// at most 9.0e-9 relative at l/ρ = 0.1, and the first term is −3μλ₁λ₂l²/(4ρ⁴).
    #[test]
    fn truncation_remainder_within_stated_bound() {
        for &l1 in &[0.5f64, 0.1] {
            let (rho, l) = (7.0e6, 7.0e5);
            let four = series_f64(rho, l, l1, 4);
            let forty = series_f64(rho, l, l1, 40);
            let first = series_f64(rho, l, l1, 1);
            let quad = -3.0 * MU * l1 * (1.0 - l1) * l * l / (4.0 * rho.powi(4));
            assert!(((first - quad) / quad).abs() < 1e-14);
            let rel = ((four - forty) / first).abs();
            assert!(rel < 9.0e-9, "λ1={l1}: remainder {rel:e}");
        }
    }

    /// l(F_r(ρ, l)) returns l to 3e-6 relative (f32: the inverse doubles the forward
    /// rounding, F_r ∝ l²), for l/ρ up to 0.1; and refuses non-negative or NaN forces.
    #[test]
    fn inverse_round_trips() {
        let model = TidalModel::new(0.3, MU as f32);
        for &rho in &[6.8e6f32, 8.0e6] {
            for &x in &[1e-4f32, 1e-3, 1e-2, 0.05, 0.099] {
                let l = x * rho;
                let f = model.radial_force_m_s2(rho, l);
                let back = model.length_for_force_m(rho, f).unwrap();
                assert!(((back - l) / l).abs() < 3e-6, "l/ρ={x}: {back} vs {l}");
            }
        }
        assert_eq!(model.length_for_force_m(7e6, 0.0), None);
        assert_eq!(model.length_for_force_m(7e6, f32::NAN), None);
        assert_eq!(
            model.length_for_force_m(7e6, -1.0),
            None,
            "l > 0.1 ρ is refused"
        );
        assert!(model.radial_force_m_s2(0.0, 1.0).is_nan());
    }
}
