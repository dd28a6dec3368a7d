//! The built-in default case: the paper's Section V.A setting on a 400 km orbit.
//!
//! Earth ([`crate::PlantParams::default`]: μ = 3.986 004 418e14 m³/s², R = 6 378 137 m),
//! equal end masses (λ1 = 0.5), mass center starting at the perigee of an orbit of
//! perigee radius 6,778 km (400 km altitude) and eccentricity 0.02 (Kepler period
//! 5,724 s, orbit rate ≈ 1.1e-3 rad/s), tether along the outward radial (α = 0), inertial
//! spin 0.051 rad/s (Figs 11–13), tether lengths between 20 and 180 km.
//!
//! The spin belongs to one length: h_s = λ1λ2 l² ω is nearly conserved when the length
//! changes, so ω scales as 1/l². The paper gives 0.051 rad/s for its 20–180 km runs
//! without saying at which length. At 180 km that is 4.1 rad/s at 20 km (tip speed
//! 41 km/s); at 20 km it is 6.3e-4 rad/s at 180 km, slower than the orbit, where the
//! averaging fails. This case therefore pairs 0.051 rad/s with [`crate::dynamics::default_case::LENGTH_M`] = 20 km for
//! fixed-length runs (45 spins per orbit at 180 km, 0.051 rad/s too), and a length
//! schedule over the whole range should state its own spin at l_max.

use crate::dynamics::params::ValidParams;
use crate::dynamics::state::State;

/// Perigee radius of the default orbit, m (400 km altitude).
pub const PERIGEE_RADIUS_M: f64 = 6_778_000.0;
/// Eccentricity of the default orbit.
pub const ECCENTRICITY: f64 = 0.02;
/// Inertial spin rate φ̇ + α̇ at the start, rad/s.
pub const SPIN_RATE_RAD_S: f64 = 0.051;
/// Tether length of fixed-length runs, m.
pub const LENGTH_M: f64 = 20e3;
/// Shortest tether length of the paper's schedules, m.
pub const LENGTH_MIN_M: f64 = 20e3;
/// Longest tether length of the paper's schedules, m.
pub const LENGTH_MAX_M: f64 = 180e3;
/// Relative tolerance of the product's full-model runs.
pub const RTOL: f64 = 1e-10;

/// The default start: at perigee, α = 0, spinning at [`SPIN_RATE_RAD_S`].
pub fn start_state(params: &ValidParams) -> State {
    State::at_perigee(
        params.mu_m3_s2(),
        PERIGEE_RADIUS_M,
        ECCENTRICITY,
        0.0,
        SPIN_RATE_RAD_S,
    )
}

/// Kepler period of the default orbit (mass center as a point mass), s.
pub fn period_s(params: &ValidParams) -> f64 {
    let a = PERIGEE_RADIUS_M / (1.0 - ECCENTRICITY);
    core::f64::consts::TAU * (a * a * a / params.mu_m3_s2()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default start is valid for the plant with the longest tether (180 km is 2.7 %
    /// of the perigee radius) and its period is the 5,724 s the docs state (to 1 s).
    #[test]
    fn default_case_is_consistent() {
        let params = ValidParams::earth();
        let start = start_state(&params);
        let plant = crate::Plant::new(
            params,
            crate::ConstantLength {
                length_m: LENGTH_MAX_M,
            },
            start,
            0.0,
            RTOL,
        );
        assert!(plant.is_ok());
        assert!(
            (period_s(&params) - 5724.3).abs() < 1.0,
            "{}",
            period_s(&params)
        );
    }
}
