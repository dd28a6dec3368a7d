//! The averaged force F_C (Eq 9), its potential U (Eq 11) and the perturbation F_r
//! (Eq 22) against a numerical average of the exact force of Eq 4 over the spin angle.

use tether_sim::averaged::tidal::{
    averaged_potential, central_force, perturbation_force, perturbation_potential,
    ring_force_factor,
};
use tether_sim::dynamics::gravity::GravityTerms;
use tether_sim::{PlantParams, ValidParams};
use tether_tests::rel;

/// Mean of the exact radial force (Eq 4 right-hand side) over α, by the trapezoid rule
/// on 512 points: the integrand is periodic and analytic, so the rule converges
/// geometrically (error ~ (l/ρ)^512, nil).
fn numerical_average(p: &ValidParams, rho: f64, l: f64) -> f64 {
    let n = 512;
    (0..n)
        .map(|k| {
            let alpha = core::f64::consts::TAU * f64::from(k) / f64::from(n);
            GravityTerms::new(p.mu_m3_s2(), p.lambda1(), rho, alpha, l).radial_m_s2
        })
        .sum::<f64>()
        / f64::from(n)
}

fn cases() -> Vec<(ValidParams, f64, f64)> {
    let mut out = Vec::new();
    for lambda1 in [0.5, 0.3] {
        let p = PlantParams {
            lambda1,
            ..PlantParams::default()
        }
        .validate()
        .expect("valid");
        for l in [20e3, 180e3, 600e3] {
            out.push((p, 6.9e6, l));
        }
    }
    out
}

/// F_C from the elliptic integrals, read with parameter m = 4x/(1+x)², equals the
/// numerical average of Eq 4 to 1e-13 relative (rounding of the 512-term mean), for
/// λ1 = 0.5 and 0.3 and l = 20, 180, 600 km.
#[test]
fn elliptic_force_is_the_spin_average_of_eq4() {
    for (p, rho, l) in cases() {
        let exact = numerical_average(&p, rho, l);
        let elliptic = central_force(&p, rho, l);
        assert!(
            rel(elliptic, exact) < 1e-13,
            "λ1 {} l {l}: {elliptic} vs {exact}",
            p.lambda1()
        );
    }
}

/// The same F(x) evaluated as Mathematica would with the printed argument as its
/// parameter, K(m = 2√x/(1+x)), gives an F_r more than 10× the true one at l = 180 km:
/// that reading is wrong. (F(−η1) cannot even be formed in it: √ of a negative number.)
#[test]
fn printed_argument_as_parameter_is_wrong() {
    let p = ValidParams::earth();
    let (rho, l): (f64, f64) = (6.9e6, 180e3);
    let x = 0.5 * l / rho;
    let m = 2.0 * x.sqrt() / (1.0 + x);
    let k = ellip::ellipk(m).expect("m < 1");
    let e = ellip::ellipe(m).expect("m < 1");
    let f_wrong = k / (1.0 + x) + e / (1.0 - x);
    // Both masses sit at x for λ1 = ½; F(−x) is taken equal to F(x) to give it a chance.
    let fc_wrong = -p.mu_m3_s2() / (core::f64::consts::PI * rho * rho) * f_wrong;
    let fr_wrong = fc_wrong + p.mu_m3_s2() / (rho * rho);
    let fr_true = numerical_average(&p, rho, l) + p.mu_m3_s2() / (rho * rho);
    assert!((fr_wrong / fr_true).abs() > 10.0, "{fr_wrong} vs {fr_true}");
}

/// F(−η) is real and equal to F(η) (imaginary-modulus transformation), to 1e-14.
#[test]
fn negative_ring_argument_is_real_and_symmetric() {
    for x in [1e-4, 3e-3, 0.05] {
        let (plus, minus) = (ring_force_factor(x), ring_force_factor(-x));
        assert!(
            minus.is_finite() && rel(minus, plus) < 1e-14,
            "{x}: {minus} {plus}"
        );
    }
}

/// The series F_r (Eq 22) equals the elliptic F_C + μ/ρ² and the numerical average +
/// μ/ρ². Those two lose digits to the cancellation: F_r/F_C ≈ (3/4)λ1λ2(l/ρ)² is 1.3e-6
/// at 20 km with λ1 = 0.3, and the 512-term mean carries ~√512·ε ≈ 3e-15 relative
/// rounding, so the references are good to ~2e-9 of F_r there (measured 7.7e-10; 1e-13
/// to 3e-12 at 180 and 600 km); the bound is 1e-8. At 180 km the quadrupole alone is off by the next term,
/// 0.23·(l/ρ)² ≈ 1.6e-4 relative (λ1 = ½; measured 1.59e-4): the test asserts it is off
/// by 1e-5 to 1e-3.
#[test]
fn series_perturbation_matches_both_references_and_the_quadrupole() {
    for (p, rho, l) in cases() {
        let mu = p.mu_m3_s2();
        let series = perturbation_force(&p, rho, l);
        let from_elliptic = central_force(&p, rho, l) + mu / (rho * rho);
        let from_average = numerical_average(&p, rho, l) + mu / (rho * rho);
        assert!(
            rel(from_elliptic, series) < 1e-8,
            "l {l}: {from_elliptic} vs {series}"
        );
        assert!(
            rel(from_average, series) < 1e-8,
            "l {l}: {from_average} vs {series}"
        );
        let u_series = -mu / rho + perturbation_potential(&p, rho, l);
        assert!(rel(averaged_potential(&p, rho, l), u_series) < 1e-14);
    }
    let p = ValidParams::earth();
    let (rho, l): (f64, f64) = (6.9e6, 180e3);
    let quad = -3.0 * p.mu_m3_s2() * p.reduced_mass() * l * l / (4.0 * rho.powi(4));
    let off = rel(quad, perturbation_force(&p, rho, l));
    assert!((1e-5..1e-3).contains(&off), "quadrupole off by {off:e}");
}

/// −∂U/∂ρ = F_C (Eq 11): central difference with a 10 m step, to 1e-9 relative
/// (difference error (10 m/ρ)² ≈ 2e-12, rounding 1e-16·|U|/(|F_C|·10 m) ≈ 7e-11).
#[test]
fn potential_gradient_is_the_force() {
    for (p, rho, l) in cases() {
        let d =
            -(averaged_potential(&p, rho + 10.0, l) - averaged_potential(&p, rho - 10.0, l)) / 20.0;
        assert!(rel(d, central_force(&p, rho, l)) < 1e-9, "l {l}");
    }
}
