//! Plant state in the paper's polar coordinates (Fig. 1, Eqs 4–6).
//!
//! Conventions (also in the crate docs):
//! - ρ, φ: polar radius and polar angle of the mass center in the inertial orbit plane,
//!   φ counter-clockwise from the inertial X axis.
//! - α: tether azimuth, measured from the **outward** local radial (the unit vector from
//!   the central body to the mass center) to the vector from mass 1 to mass 2,
//!   counter-clockwise (same sense as φ). Mass 1 sits at ρ r̂ − λ2 l û and mass 2 at
//!   ρ r̂ + λ1 l û with û = cos α r̂ + sin α t̂, which is what makes
//!   |OS1|² = ρ² − 2ρλ2 l cos α + (λ2 l)² in Eq 4 hold. The paper's Fig. 1 draws Cx
//!   toward the centre; with that axis Eq 4 would carry the opposite sign of cos α, so
//!   the equations as printed use the outward radial.
//! - Angles are not wrapped in the state (the integrator needs them continuous); wrap
//!   them for display with [`crate::state::wrap_angle`].

/// Number of integrated components: the six of [`State`] plus the winch work.
pub(crate) const DIM: usize = 7;

/// Mass-center and spin state (ρ, ρ̇, φ, φ̇, α, α̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Polar radius ρ of the mass center, m.
    pub rho_m: f64,
    /// Radial velocity ρ̇, m/s.
    pub rho_dot_m_s: f64,
    /// Polar angle φ of the mass center, rad (continuous, not wrapped).
    pub phi_rad: f64,
    /// Polar angle rate φ̇, rad/s.
    pub phi_dot_rad_s: f64,
    /// Tether azimuth α from the outward local radial, rad (continuous, not wrapped).
    pub alpha_rad: f64,
    /// Spin rate α̇ relative to the local radial, rad/s. The inertial spin rate is φ̇ + α̇.
    pub alpha_dot_rad_s: f64,
}

impl State {
    /// Circular-orbit start: mass center at radius `rho_m` on the X axis with the local
    /// circular speed √(μ/ρ), tether at azimuth `alpha_rad` spinning at inertial rate
    /// `spin_rate_rad_s` (= φ̇ + α̇).
    pub fn circular(mu_m3_s2: f64, rho_m: f64, alpha_rad: f64, spin_rate_rad_s: f64) -> Self {
        let n = (mu_m3_s2 / (rho_m * rho_m * rho_m)).sqrt();
        Self {
            rho_m,
            rho_dot_m_s: 0.0,
            phi_rad: 0.0,
            phi_dot_rad_s: n,
            alpha_rad,
            alpha_dot_rad_s: spin_rate_rad_s - n,
        }
    }

    /// Start at the perigee of a Kepler ellipse of perigee radius `perigee_m` and
    /// eccentricity `e` (mass center treated as a point mass), perigee on the X axis.
    pub fn at_perigee(
        mu_m3_s2: f64,
        perigee_m: f64,
        e: f64,
        alpha_rad: f64,
        spin_rate_rad_s: f64,
    ) -> Self {
        let h = (mu_m3_s2 * perigee_m * (1.0 + e)).sqrt();
        let phi_dot = h / (perigee_m * perigee_m);
        Self {
            rho_m: perigee_m,
            rho_dot_m_s: 0.0,
            phi_rad: 0.0,
            phi_dot_rad_s: phi_dot,
            alpha_rad,
            alpha_dot_rad_s: spin_rate_rad_s - phi_dot,
        }
    }

    /// Inertial spin rate φ̇ + α̇ of the tether, rad/s.
    pub fn spin_rate_rad_s(&self) -> f64 {
        self.phi_dot_rad_s + self.alpha_dot_rad_s
    }

    /// The components in integration order.
    pub(crate) fn to_array(self, work: f64) -> [f64; DIM] {
        [
            self.rho_m,
            self.rho_dot_m_s,
            self.phi_rad,
            self.phi_dot_rad_s,
            self.alpha_rad,
            self.alpha_dot_rad_s,
            work,
        ]
    }

    /// Inverse of [`State::to_array`] (drops the work component).
    pub(crate) fn from_array(y: &[f64; DIM]) -> Self {
        Self {
            rho_m: y[0],
            rho_dot_m_s: y[1],
            phi_rad: y[2],
            phi_dot_rad_s: y[3],
            alpha_rad: y[4],
            alpha_dot_rad_s: y[5],
        }
    }

    /// Name of the first non-finite component, if any.
    pub(crate) fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("rho_m", self.rho_m),
            ("rho_dot_m_s", self.rho_dot_m_s),
            ("phi_rad", self.phi_rad),
            ("phi_dot_rad_s", self.phi_dot_rad_s),
            ("alpha_rad", self.alpha_rad),
            ("alpha_dot_rad_s", self.alpha_dot_rad_s),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

/// Wraps an angle to [0, 2π).
pub fn wrap_angle(angle_rad: f64) -> f64 {
    let w = angle_rad.rem_euclid(core::f64::consts::TAU);
    // rem_euclid can round up to exactly 2π for tiny negative inputs.
    if w >= core::f64::consts::TAU { 0.0 } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::TAU;

    #[test]
    fn wrap_angle_lands_in_range() {
        for a in [-1e-18, -7.0, 0.0, TAU, 3.0 * TAU + 0.5, 1e6] {
            let w = wrap_angle(a);
            assert!((0.0..TAU).contains(&w), "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn circular_start_has_inertial_spin_rate() {
        let s = State::circular(3.986e14, 6.778e6, 0.3, 0.051);
        assert!((s.spin_rate_rad_s() - 0.051).abs() < 1e-15);
        assert!(
            (s.rho_m * s.rho_m * s.phi_dot_rad_s - (3.986e14 * 6.778e6_f64).sqrt()).abs() < 1e-3
        );
    }
}
