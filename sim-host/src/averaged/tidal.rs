//! The averaged (tidal) central force of a fast-spinning tether: paper Eqs 9, 11 and 22.
//!
//! Summary: averaged over the spin angle α, the two end masses act on the mass center as
//! two rings, of radii λ2 l (mass 1, weight λ1) and λ1 l (mass 2, weight λ2) around it.
//! The resulting force is central, F_C(ρ, l) (Eq 9), with potential U (Eq 11); its excess
//! over the point-mass pull is the radial perturbation F_r = F_C + μ/ρ² (Eq 22).
//!
//! Argument convention, settled: with η_i = λ_i l/ρ and x the ring radius over ρ, the
//! paper's F(x) = K(k)/(1+x) + E(k)/(1−x) with k = 2√x/(1+x) is exact **when k is the
//! modulus**, i.e. K and E are taken at the parameter m = k² = 4x/(1+x)². (Mathematica's
//! `EllipticK[m]` takes the parameter: fed the printed argument 2√x/(1+x) itself, it
//! gives a force whose excess over μ/ρ² is of order √x instead of x², wrong by orders of
//! magnitude; the tests compare both readings with a numerical average of Eq 4 over α.)
//! The parameter form also answers the √ of a negative number in F(−η1): m = 4x/(1+x)² is
//! real for x = −η1 (m < 0, where K and E are real), and by the imaginary-modulus
//! transformation F(−η) = F(η), Z(−η) = Z(η): the sign only says which side of C the
//! mass sits, which a full ring average cannot see. So the formula is exact as printed,
//! read with modulus 2√x/(1+x) (parameter 4x/(1+x)²).
//!
//! F_r without cancellation: the circle average of a ring's potential is
//! −(μ/ρ) Σ_{n≥0} P_2n(0)² x^{2n}, so
//! F_r = −(μ/ρ²) Σ_{n≥1} (2n+1) P_2n(0)² [λ1 η2^{2n} + λ2 η1^{2n}],
//! first term −3μλ1λ2 l²/(4ρ⁴) (the quadrupole). (The factor is 2n+1, from −∂/∂ρ of
//! ρ^{−2n−1}; a (4n+1) would give 5/4 instead of 3/4 for the quadrupole.) The series is
//! summed until a term is below a quarter ulp of the sum; for x ≤ 0.1 that is about 8 terms.
//!
//! Assumptions: planar motion, l < ρ (x < 1; the plant allows at most 10 % of perigee).

use crate::dynamics::params::ValidParams;

/// Complete elliptic integrals (K(m), E(m)) at parameter m < 1.
fn elliptic_ke(m: f64) -> (f64, f64) {
    // ellip fails only for m ≥ 1 or NaN, which x ∈ (−1, 1) never produces.
    let k = ellip::ellipk(m).unwrap_or(f64::NAN);
    let e = ellip::ellipe(m).unwrap_or(f64::NAN);
    (k, e)
}

/// The parameter m = 4x/(1+x)² of the ring at relative radius `x` (any sign, |x| < 1).
fn ring_parameter(x: f64) -> f64 {
    4.0 * x / ((1.0 + x) * (1.0 + x))
}

/// The paper's F(x) = K/(1+x) + E/(1−x) at parameter 4x/(1+x)² (Eq 9); F(0) = π.
pub fn ring_force_factor(x: f64) -> f64 {
    let (k, e) = elliptic_ke(ring_parameter(x));
    k / (1.0 + x) + e / (1.0 - x)
}

/// The paper's Z(x) = K/(1+x) at parameter 4x/(1+x)² (Eq 11); Z(0) = π/2.
pub fn ring_potential_factor(x: f64) -> f64 {
    elliptic_ke(ring_parameter(x)).0 / (1.0 + x)
}

/// Ring radii over ρ and weights: (η2 = λ2 l/ρ with λ1, η1 = λ1 l/ρ with λ2).
fn rings(params: &ValidParams, rho_m: f64, length_m: f64) -> [(f64, f64); 2] {
    let (l1, l2) = (params.lambda1(), params.lambda2());
    [(l2 * length_m / rho_m, l1), (l1 * length_m / rho_m, l2)]
}

/// F_C(ρ, l) of Eq 9 from the elliptic integrals, m/s² (negative: toward the centre).
pub fn central_force(params: &ValidParams, rho_m: f64, length_m: f64) -> f64 {
    let [(eta2, w1), (eta1, w2)] = rings(params, rho_m, length_m);
    -params.mu_m3_s2() / (core::f64::consts::PI * rho_m * rho_m)
        * (w1 * ring_force_factor(eta2) + w2 * ring_force_factor(-eta1))
}

/// U(ρ, l) of Eq 11 from the elliptic integrals, J/kg.
pub fn averaged_potential(params: &ValidParams, rho_m: f64, length_m: f64) -> f64 {
    let [(eta2, w1), (eta1, w2)] = rings(params, rho_m, length_m);
    -2.0 * params.mu_m3_s2() / (core::f64::consts::PI * rho_m)
        * (w1 * ring_potential_factor(eta2) + w2 * ring_potential_factor(-eta1))
}

/// Sums Σ_{n≥1} c(n) P_2n(0)² [λ1 η2^{2n} + λ2 η1^{2n}] until it stops changing.
fn ring_series(params: &ValidParams, rho_m: f64, length_m: f64, c: impl Fn(f64) -> f64) -> f64 {
    let [(eta2, w1), (eta1, w2)] = rings(params, rho_m, length_m);
    let (x2, y2) = (eta2 * eta2, eta1 * eta1);
    let (mut px, mut py) = (1.0, 1.0);
    let mut p_sq_root = 1.0; // P_2n(0) in magnitude: (2n−1)!!/(2n)!!
    let mut sum = 0.0;
    for n in 1..200 {
        let nf = f64::from(n);
        p_sq_root *= (2.0 * nf - 1.0) / (2.0 * nf);
        px *= x2;
        py *= y2;
        let term = c(nf) * p_sq_root * p_sq_root * (w1 * px + w2 * py);
        sum += term;
        if term.abs() <= 0.25 * f64::EPSILON * sum.abs() {
            break;
        }
    }
    sum
}

/// F_r = F_C + μ/ρ² (Eq 22), m/s², summed as a series with no cancellation
/// (see the module doc). Negative: the averaged tether is pulled in a little harder.
pub fn perturbation_force(params: &ValidParams, rho_m: f64, length_m: f64) -> f64 {
    -params.mu_m3_s2() / (rho_m * rho_m) * ring_series(params, rho_m, length_m, |n| 2.0 * n + 1.0)
}

/// U + μ/ρ, the averaged potential's excess over the point mass, J/kg (series form).
pub fn perturbation_potential(params: &ValidParams, rho_m: f64, length_m: f64) -> f64 {
    -params.mu_m3_s2() / rho_m * ring_series(params, rho_m, length_m, |_| 1.0)
}

/// ∂F_r/∂ρ, s⁻² (series form), for the radial-motion solver.
pub fn perturbation_force_gradient(params: &ValidParams, rho_m: f64, length_m: f64) -> f64 {
    // At fixed l the n-th term of F_r is ∝ ρ^{−2n−2}: ∂/∂ρ multiplies it by −(2n+2)/ρ.
    params.mu_m3_s2() / (rho_m * rho_m * rho_m)
        * ring_series(params, rho_m, length_m, |n| {
            (2.0 * n + 1.0) * (2.0 * n + 2.0)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the quadrupole limit (l = 1 km) the series equals −3μλ1λ2l²/(4ρ⁴) to 1e-8:
    /// for λ1 = ½ the next term is (45/1024)x⁴ against (3/16)x², x = l/ρ, i.e.
    /// 0.23·x² ≈ 5e-9 of it; a wrong first-term factor is O(1) off.
    #[test]
    fn series_starts_with_the_quadrupole() {
        let p = ValidParams::earth();
        let (rho, l): (f64, f64) = (6.778e6, 1e3);
        let quad = -3.0 * p.mu_m3_s2() * p.reduced_mass() * l * l / (4.0 * rho.powi(4));
        let fr = perturbation_force(&p, rho, l);
        assert!(((fr - quad) / quad).abs() < 1e-8, "{fr} vs {quad}");
    }

    /// The gradient is the derivative of the force: central difference with step 1 m
    /// agrees to 1e-6 relative (difference error ~ (1 m/ρ)² ≈ 2e-14 plus rounding of F_r
    /// differences, 1e-16·F_r/(F_r'·1 m) ≈ 1e-9).
    #[test]
    fn gradient_matches_difference() {
        let p = ValidParams::earth();
        let (rho, l) = (6.9e6, 100e3);
        let d = (perturbation_force(&p, rho + 1.0, l) - perturbation_force(&p, rho - 1.0, l)) / 2.0;
        let g = perturbation_force_gradient(&p, rho, l);
        assert!(((d - g) / g).abs() < 1e-6, "{d} {g}");
    }
}
