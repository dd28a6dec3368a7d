//! Reduced radial motion of the averaged model with a fixed tether: paper Eqs 11–15.
//!
//! Summary: with the spin averaged out the mass center moves in the central field
//! F_C(ρ, l) (Eq 9), so the orbital angular momentum h = ρ²φ̇ and the orbital energy
//! E = ½ρ̇² + V(ρ) are conserved, with the effective potential V(ρ) = U(ρ) + h²/(2ρ²)
//! (Eqs 12–13; the paper writes M for h: in the averaged model the spin momentum is
//! conserved separately). The radius oscillates between the roots R_min, R_max of
//! V(ρ) = E; the polar angle swept from R_min to R_max is the apsidal angle
//! Φ = ∫ h dρ/(ρ²√(2(E − V))) (Eq 14), and the time it takes is
//! T_½ = ∫ dρ/√(2(E − V)) (Eq 15's denominator).
//!
//! Drift sign: after one radial period the perigee has turned by 2Φ − 2π in the sense of
//! the orbital motion, so the argument of perigee drifts at dω/dt = (Φ − π)/T_½, which
//! [`crate::averaged::radial::RadialMotion::perigee_drift_rad_s`] returns. The paper's Eq 15 defines ν = (π − Φ)/T_½,
//! the opposite sign, and calls Φ > π "clockwise": that holds for an orbit running
//! clockwise in its figure; in this crate's frame (φ counter-clockwise) a longer tether,
//! F_r < 0 growing as ρ⁻⁴, gives Φ > π and a prograde drift (dω/dt > 0).
//!
//! Algorithm: E − V(ρ) is evaluated as V(ρ0) − V(ρ) + ½ρ̇0² with the Kepler parts written
//! as exact differences ((ρ − ρ0)/(ρρ0) …), so the gap near the turning points keeps its
//! digits; turning points by bisection to the last bit (written here: a bracketed root of
//! a smooth monotone function needs nothing more); both integrals with the substitution
//! ρ = c − d cos ψ (c, d the mean and half-difference of the turning points), which
//! removes the inverse-square-root end singularities, and 64-point Gauss–Legendre in ψ.

use gauss_quad::GaussLegendre;

use crate::averaged::tidal::{
    perturbation_force, perturbation_force_gradient, perturbation_potential,
};
use crate::dynamics::params::ValidParams;
use crate::dynamics::state::State;

/// Why the radial motion has no bounded oscillation.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RadialError {
    /// The orbit is not bound (E ≥ 0 or no outer turning point).
    #[error("the averaged orbit is not bound (orbital energy {energy_j_kg} J/kg)")]
    Unbound {
        /// Orbital energy, J/kg.
        energy_j_kg: f64,
    },
    /// The orbit is circular to rounding: no apsides to speak of.
    #[error("the averaged orbit is circular: no apsides")]
    Circular,
}

/// The averaged radial motion of one fixed tether length.
#[derive(Debug, Clone, PartialEq)]
pub struct RadialMotion {
    params: ValidParams,
    length_m: f64,
    /// Orbital angular momentum ρ²φ̇, m²/s.
    h: f64,
    /// Reference point: radius and ½ρ̇² there.
    rho0: f64,
    kinetic0: f64,
}

impl RadialMotion {
    /// The averaged motion through `state` with a tether of `length_m`.
    pub fn from_state(params: ValidParams, state: &State, length_m: f64) -> Self {
        Self {
            params,
            length_m,
            h: state.rho_m * state.rho_m * state.phi_dot_rad_s,
            rho0: state.rho_m,
            kinetic0: 0.5 * state.rho_dot_m_s * state.rho_dot_m_s,
        }
    }

    /// Orbital angular momentum h = ρ²φ̇, m²/s.
    pub const fn angular_momentum_m2_s(&self) -> f64 {
        self.h
    }

    /// Effective potential V(ρ) = U(ρ) + h²/(2ρ²) (Eq 12), J/kg.
    pub fn effective_potential(&self, rho_m: f64) -> f64 {
        let mu = self.params.mu_m3_s2();
        -mu / rho_m
            + perturbation_potential(&self.params, rho_m, self.length_m)
            + self.h * self.h / (2.0 * rho_m * rho_m)
    }

    /// Orbital energy E = ½ρ̇² + V(ρ) (Eq 13), J/kg.
    pub fn energy_j_kg(&self) -> f64 {
        self.kinetic0 + self.effective_potential(self.rho0)
    }

    /// E − V(ρ) = ½ρ̇² at radius ρ, computed without cancellation of the Kepler parts.
    pub fn energy_gap(&self, rho_m: f64) -> f64 {
        let (mu, r0, h2) = (self.params.mu_m3_s2(), self.rho0, self.h * self.h);
        let d = rho_m - r0;
        let kepler =
            -mu * d / (rho_m * r0) + 0.5 * h2 * d * (rho_m + r0) / (rho_m * rho_m * r0 * r0);
        let tidal = perturbation_potential(&self.params, r0, self.length_m)
            - perturbation_potential(&self.params, rho_m, self.length_m);
        self.kinetic0 + kepler + tidal
    }

    /// Radius of the circular orbit with the same h (minimum of V), m, by Newton on
    /// V'(ρ) = μ/ρ² − F_r − h²/ρ³ = 0 from the Kepler value h²/μ.
    fn circular_radius_m(&self) -> f64 {
        let mu = self.params.mu_m3_s2();
        let mut rho = self.h * self.h / mu;
        for _ in 0..50 {
            let fr = perturbation_force(&self.params, rho, self.length_m);
            let dfr = perturbation_force_gradient(&self.params, rho, self.length_m);
            let slope = mu / (rho * rho) - fr - self.h * self.h / rho.powi(3);
            let curvature = -2.0 * mu / rho.powi(3) - dfr + 3.0 * self.h * self.h / rho.powi(4);
            let step = slope / curvature;
            rho -= step;
            if step.abs() <= 1e-15 * rho {
                break;
            }
        }
        rho
    }

    /// Turning points (R_min, R_max) where V(ρ) = E (Eq 13), m.
    pub fn turning_points_m(&self) -> Result<(f64, f64), RadialError> {
        let energy = self.energy_j_kg();
        if energy >= 0.0 {
            return Err(RadialError::Unbound {
                energy_j_kg: energy,
            });
        }
        let rc = self.circular_radius_m();
        if self.energy_gap(rc) <= 0.0 {
            return Err(RadialError::Circular);
        }
        let mut lo = rc;
        while self.energy_gap(lo) > 0.0 {
            lo *= 0.9;
        }
        let mut hi = rc;
        while self.energy_gap(hi) > 0.0 {
            hi *= 1.1;
            if hi > 1e3 * rc {
                return Err(RadialError::Unbound {
                    energy_j_kg: energy,
                });
            }
        }
        Ok((self.bisect(lo, rc), self.bisect(hi, rc)))
    }

    /// The root of the energy gap between `outside` (gap ≤ 0) and `inside` (gap > 0).
    fn bisect(&self, mut outside: f64, mut inside: f64) -> f64 {
        for _ in 0..200 {
            if (inside - outside).abs() <= 2.0 * f64::EPSILON * inside {
                break;
            }
            let mid = 0.5 * (outside + inside);
            if self.energy_gap(mid) > 0.0 {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    }

    /// ∫_{R_min}^{R_max} w(ρ) dρ/√(2(E − V)) with the ψ substitution of the module doc.
    fn radial_integral(&self, w: impl Fn(f64) -> f64) -> Result<f64, RadialError> {
        let (r_min, r_max) = self.turning_points_m()?;
        let (c, d) = (0.5 * (r_max + r_min), 0.5 * (r_max - r_min));
        let quad = GaussLegendre::new(
            core::num::NonZeroUsize::new(64).unwrap_or(core::num::NonZeroUsize::MIN),
        );
        Ok(quad.integrate(0.0, core::f64::consts::PI, |psi| {
            let rho = c - d * psi.cos();
            let gap = self.energy_gap(rho).max(0.0);
            w(rho) * d * psi.sin() / (2.0 * gap).sqrt()
        }))
    }

    /// Apsidal angle Φ (Eq 14), rad: π for a Kepler orbit.
    pub fn apsidal_angle_rad(&self) -> Result<f64, RadialError> {
        self.radial_integral(|rho| self.h / (rho * rho))
    }

    /// Time from R_min to R_max (Eq 15's denominator), s.
    pub fn half_radial_period_s(&self) -> Result<f64, RadialError> {
        self.radial_integral(|_| 1.0)
    }

    /// Drift rate of the argument of perigee, dω/dt = (Φ − π)/T_½, rad/s
    /// (the negative of the paper's ν of Eq 15; see the module doc).
    pub fn perigee_drift_rad_s(&self) -> Result<f64, RadialError> {
        Ok((self.apsidal_angle_rad()? - core::f64::consts::PI) / self.half_radial_period_s()?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With a 1 m tether the motion is Kepler's: Φ = π to 1e-10 (F_r/g ≈ 4e-15 here, so
    /// what remains is the quadrature and turning-point error) and T½ = π√(a³/μ) to 1e-10.
    #[test]
    fn kepler_limit() {
        let p = ValidParams::earth();
        let s = State::at_perigee(p.mu_m3_s2(), 6.778e6, 0.05, 0.0, 0.051);
        let m = RadialMotion::from_state(p, &s, 1.0);
        let phi = m.apsidal_angle_rad().unwrap();
        assert!((phi - core::f64::consts::PI).abs() < 1e-10, "{phi}");
        let a: f64 = 6.778e6 / 0.95;
        let half = core::f64::consts::PI * (a.powi(3) / p.mu_m3_s2()).sqrt();
        let t = m.half_radial_period_s().unwrap();
        assert!(((t - half) / half).abs() < 1e-10, "{t} vs {half}");
    }

    /// A circular start has no apsides (or, by rounding, two within 1 mm of its radius),
    /// and 1.5 times the circular speed (above escape) no bound motion.
    #[test]
    fn circular_and_unbound_are_reported() {
        let p = ValidParams::earth();
        let s = State::circular(p.mu_m3_s2(), 6.778e6, 0.0, 0.051);
        let m = RadialMotion::from_state(p, &s, 1.0);
        match m.turning_points_m() {
            Err(RadialError::Circular) => {}
            Ok((lo, hi)) => assert!((lo - 6.778e6).abs() < 1e-3 && (hi - 6.778e6).abs() < 1e-3),
            Err(e) => panic!("{e}"),
        }
        let mut fast = s;
        fast.phi_dot_rad_s *= 1.5;
        let m = RadialMotion::from_state(p, &fast, 1.0);
        assert!(matches!(
            m.turning_points_m(),
            Err(RadialError::Unbound { .. })
        ));
    }
}
