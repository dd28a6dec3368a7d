//! Conserved quantities and loads of the full model at one instant (per unit total mass).
//!
//! - Total angular momentum M = ρ²φ̇ + λ1λ2 l²(φ̇ + α̇) (Eq 7), conserved always.
//! - Mechanical energy E = ½[ρ̇² + (ρφ̇)² + λ1λ2 l²(φ̇ + α̇)² + λ1λ2 l̇²] − μλ1/|OS1| −
//!   μλ2/|OS2| (Eq 8, exact potential). The paper's Eq 8 omits the ½λ1λ2 l̇² kinetic
//!   energy of the moving tether; with l̇ ≠ 0 it belongs in E (it is Eq 18's
//!   ∫ l̈ l̇ dt = ½ l̇² term) and Eq 8 is recovered when l̇ = 0. With it, E changes
//!   exactly by the winch work: dE/dt = −τ l̇.
//! - Spin angular momentum h_s = λ1λ2 l²(φ̇ + α̇).
//! - Tether tension τ = λ1λ2 [g_a − l̈ + l(φ̇ + α̇)²] from Eq 17 (N per kg of total mass;
//!   multiply by the total mass for newtons, [`Diagnostics::tension_n`]).

use crate::dynamics::gravity::GravityTerms;
use crate::dynamics::length::LengthSample;
use crate::dynamics::params::ValidParams;
use crate::dynamics::state::State;

/// Diagnostics of the full model at one instant, per unit total mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// Total angular momentum M (Eq 7), m²/s.
    pub angular_momentum_m2_s: f64,
    /// Orbital part ρ²φ̇ of M, m²/s.
    pub orbit_angular_momentum_m2_s: f64,
    /// Spin angular momentum h_s = λ1λ2 l²(φ̇ + α̇), m²/s.
    pub spin_angular_momentum_m2_s: f64,
    /// Mechanical energy E (Eq 8 with the ½λ1λ2 l̇² term), J/kg.
    pub energy_j_kg: f64,
    /// Tether tension per unit total mass (Eq 17), N/kg; negative means the tether
    /// would have to push (slack in reality).
    pub tension_n_kg: f64,
    /// Distance of end mass 1 from the centre, m.
    pub r1_m: f64,
    /// Distance of end mass 2 from the centre, m.
    pub r2_m: f64,
}

impl Diagnostics {
    /// Evaluates the diagnostics of `state` with tether `tether`.
    pub fn new(params: &ValidParams, state: &State, tether: &LengthSample) -> Self {
        let red = params.reduced_mass();
        let l = tether.length_m;
        let g = GravityTerms::new(
            params.mu_m3_s2(),
            params.lambda1(),
            state.rho_m,
            state.alpha_rad,
            l,
        );
        let theta_dot = state.spin_rate_rad_s();
        let orbit_h = state.rho_m * state.rho_m * state.phi_dot_rad_s;
        let spin_h = red * l * l * theta_dot;
        let v_rho = state.rho_m * state.phi_dot_rad_s;
        let kinetic = 0.5
            * (state.rho_dot_m_s * state.rho_dot_m_s
                + v_rho * v_rho
                + red * l * l * theta_dot * theta_dot
                + red * tether.rate_m_s * tether.rate_m_s);
        Self {
            angular_momentum_m2_s: orbit_h + spin_h,
            orbit_angular_momentum_m2_s: orbit_h,
            spin_angular_momentum_m2_s: spin_h,
            energy_j_kg: kinetic + g.potential_j_kg,
            tension_n_kg: red * (g.axial_m_s2 - tether.accel_m_s2 + l * theta_dot * theta_dot),
            r1_m: g.r1_m,
            r2_m: g.r2_m,
        }
    }

    /// Tether tension in newtons for a system of total mass `total_mass_kg`.
    pub fn tension_n(&self, total_mass_kg: f64) -> f64 {
        self.tension_n_kg * total_mass_kg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A radial tether (α = 0) spinning at inertial rate ω = 0.051 rad/s carries
    /// λ1λ2 l ω² (centripetal) plus the gravity-gradient stretch 2μλ1λ2 l/ρ³ (the
    /// difference of μ/r² over the tether): 0.25 · 20 km · (ω² + 2n²), n² = μ/ρ³.
    /// The gradient part is 9e-4 of the total and its neglected corrections are
    /// O(l/ρ) ≈ 3e-3 of it, ~3e-6 of the total; the 1e-5 tolerance sits between that and
    /// the 4.5e-4 error a wrong gradient coefficient (3n² instead of 2n²) would make.
    #[test]
    fn tension_is_centripetal_plus_gradient() {
        let p = ValidParams::earth();
        let s = State::circular(p.mu_m3_s2(), 6.778e6, 0.0, 0.051);
        let tether = LengthSample {
            length_m: 20e3,
            rate_m_s: 0.0,
            accel_m_s2: 0.0,
        };
        let d = Diagnostics::new(&p, &s, &tether);
        let n2 = p.mu_m3_s2() / 6.778e6_f64.powi(3);
        let expected = 0.25 * 20e3 * (0.051 * 0.051 + 2.0 * n2);
        assert!(
            (d.tension_n_kg - expected).abs() < 1e-5 * expected,
            "{} {expected}",
            d.tension_n_kg
        );
        assert!((d.tension_n(1000.0) - 1000.0 * d.tension_n_kg).abs() < 1e-9);
    }
}
