//! Osculating Kepler elements of the mass center.
//!
//! The mass center is treated as a point mass in the field μ/ρ² (the tidal part of the
//! force is the perturbation F_r of Eq 22, so these are the elements the perturbation
//! equations 23–29 are written in). From ρ, ρ̇, φ, φ̇: h = ρ²φ̇, p = h²/μ,
//! e cos f = p/ρ − 1, e sin f = ρ̇ h/μ, a = p/(1 − e²), ω = φ − f.

use crate::dynamics::state::{State, wrap_angle};

/// Osculating elements of the mass center's orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    /// Semi-major axis a, m (negative for a hyperbola).
    pub semi_major_axis_m: f64,
    /// Eccentricity e.
    pub eccentricity: f64,
    /// Argument of perigee ω from the inertial X axis, rad in [0, 2π).
    pub arg_perigee_rad: f64,
    /// True anomaly f, rad in [0, 2π).
    pub true_anomaly_rad: f64,
    /// Semi-latus rectum p = a(1 − e²), m.
    pub semi_latus_rectum_m: f64,
    /// Perigee radius a(1 − e) = p/(1 + e), m.
    pub perigee_m: f64,
    /// Apogee radius a(1 + e), m (infinite if e ≥ 1).
    pub apogee_m: f64,
}

impl Elements {
    /// Elements of the mass center of `state` in the field `mu_m3_s2`.
    pub fn from_state(mu_m3_s2: f64, state: &State) -> Self {
        let h = state.rho_m * state.rho_m * state.phi_dot_rad_s;
        let p = h * h / mu_m3_s2;
        let e_cos = p / state.rho_m - 1.0;
        let e_sin = state.rho_dot_m_s * h / mu_m3_s2;
        Self::from_p_e_vector(p, e_cos, e_sin, state.phi_rad)
    }

    /// Elements from p, the eccentricity vector in the (radial, transverse) frame
    /// (e cos f, e sin f) and the polar angle `phi_rad` of the point.
    fn from_p_e_vector(p: f64, e_cos: f64, e_sin: f64, phi_rad: f64) -> Self {
        let e = e_cos.hypot(e_sin);
        let f = e_sin.atan2(e_cos);
        let a = p / (1.0 - e * e);
        Self {
            semi_major_axis_m: a,
            eccentricity: e,
            arg_perigee_rad: wrap_angle(phi_rad - f),
            true_anomaly_rad: wrap_angle(f),
            semi_latus_rectum_m: p,
            perigee_m: p / (1.0 + e),
            apogee_m: if e < 1.0 {
                p / (1.0 - e)
            } else {
                f64::INFINITY
            },
        }
    }

    /// Mean motion n = √(μ/a³), rad/s (NaN for a hyperbola).
    pub fn mean_motion_rad_s(&self, mu_m3_s2: f64) -> f64 {
        (mu_m3_s2 / self.semi_major_axis_m.powi(3)).sqrt()
    }

    /// Orbital period 2π/n, s.
    pub fn period_s(&self, mu_m3_s2: f64) -> f64 {
        core::f64::consts::TAU / self.mean_motion_rad_s(mu_m3_s2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A perigee start returns its own perigee radius, e and f = 0 to rounding (1e-12).
    #[test]
    fn perigee_start_round_trips() {
        let mu = 3.986_004_418e14;
        let s = State::at_perigee(mu, 6.778e6, 0.03, 0.0, 0.051);
        let el = Elements::from_state(mu, &s);
        assert!((el.perigee_m / 6.778e6 - 1.0).abs() < 1e-12);
        assert!((el.eccentricity - 0.03).abs() < 1e-12);
        assert!(
            el.true_anomaly_rad
                .min(core::f64::consts::TAU - el.true_anomaly_rad)
                < 1e-12
        );
        let a = 6.778e6 / (1.0 - 0.03);
        assert!((el.semi_major_axis_m / a - 1.0).abs() < 1e-12);
        assert!((el.apogee_m / (a * 1.03) - 1.0).abs() < 1e-12);
    }
}
