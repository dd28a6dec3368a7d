//! Right-hand side of the full model: the paper's Eqs 4–6 with l(t) from a
//! [`LengthProfile`], plus the winch work of Eqs 18–19 as a seventh component.
//!
//! Solved for the second derivatives (θ = φ + α is the inertial tether angle):
//! - ρ̈ = ρφ̇² + g_r                       (Eq 4)
//! - φ̈ = (g_t − 2ρ̇φ̇)/ρ                    (Eq 5)
//! - α̈ = (g_s − 2l̇θ̇)/l − φ̈                (Eq 6)
//!
//! with g_r, g_t, g_s the exact gravity terms of [`GravityTerms`].
//!
//! Winch work. Per unit total mass the tension is τ = λ1λ2 (g_a − l̈ + lθ̇²) (Eq 17) and
//! the winch does work at the rate dW/dt = −τ l̇ (Section IV.A). The integrated seventh
//! component is W̃ with dW̃/dt = −λ1λ2 (g_a + lθ̇²) l̇, which has no l̈ in it, so its
//! derivative stays continuous at the breaks of the winch profile; the exact identity
//! W = W̃ + ½λ1λ2 (l̇² − l̇₀²) (Eq 18's ∫ l̈ l̇ dt term) recovers the work
//! ([`crate::Plant::winch_work_j_kg`]).

use differential_equations::ode::ODE;

use crate::dynamics::gravity::GravityTerms;
use crate::dynamics::length::LengthProfile;
use crate::dynamics::params::ValidParams;
use crate::dynamics::state::DIM;

/// The full model with a given length profile, in the form the ODE solver takes.
pub(crate) struct FullModel<'a, L: ?Sized> {
    /// Checked parameters.
    pub params: ValidParams,
    /// Tether length source.
    pub length: &'a L,
}

impl<L: LengthProfile + ?Sized> ODE<f64, [f64; DIM]> for FullModel<'_, L> {
    fn diff(&self, t: f64, y: &[f64; DIM], dydt: &mut [f64; DIM]) {
        *dydt = derivatives(&self.params, self.length, t, y);
    }
}

/// Time derivative of the integrated state `y` at time `t`.
pub(crate) fn derivatives<L: LengthProfile + ?Sized>(
    params: &ValidParams,
    length: &L,
    t: f64,
    y: &[f64; DIM],
) -> [f64; DIM] {
    let [rho, rho_dot, _phi, phi_dot, alpha, alpha_dot, _work] = *y;
    let tether = length.at(t);
    let (l, l_dot) = (tether.length_m, tether.rate_m_s);
    let g = GravityTerms::new(params.mu_m3_s2(), params.lambda1(), rho, alpha, l);
    let theta_dot = phi_dot + alpha_dot;
    let rho_ddot = rho * phi_dot * phi_dot + g.radial_m_s2;
    let phi_ddot = (g.transverse_m_s2 - 2.0 * rho_dot * phi_dot) / rho;
    let alpha_ddot = (g.spin_m_s2 - 2.0 * l_dot * theta_dot) / l - phi_ddot;
    let work_rate = -params.reduced_mass() * (g.axial_m_s2 + l * theta_dot * theta_dot) * l_dot;
    [
        rho_dot, rho_ddot, phi_dot, phi_ddot, alpha_dot, alpha_ddot, work_rate,
    ]
}
