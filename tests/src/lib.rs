//! Cross-crate tests of tidal-tether: shared fixtures of the integration tests.
//!
//! The default case is `tether_sim::dynamics::default_case` (Earth, λ1 = 0.5, perigee radius
//! 6,778 km, spin 0.051 rad/s, tether 20–180 km); the fixtures here vary its eccentricity
//! and spin phase.

use tether_sim::{LengthProfile, Plant, State, ValidParams};

/// Numerical integration of the averaged equations; per-orbit mean elements.
pub mod averaged;
/// The two masses in inertial Cartesian coordinates with the length constraint.
pub mod cartesian;
/// Table 3 flown open-loop in time on the full model.
pub mod switching;

/// Perigee radius of the default case, m (400 km altitude).
pub const PERIGEE_M: f64 = tether_sim::dynamics::default_case::PERIGEE_RADIUS_M;
/// Inertial spin rate of the default case, rad/s (paper Figs 11–13).
pub const SPIN_RAD_S: f64 = tether_sim::dynamics::default_case::SPIN_RATE_RAD_S;
/// Relative tolerance of the product's runs.
pub const RTOL: f64 = tether_sim::dynamics::default_case::RTOL;

/// Earth, equal masses.
pub fn earth() -> ValidParams {
    ValidParams::earth()
}

/// Start at perigee of an orbit of eccentricity `e`, tether at `alpha_rad`, spinning at
/// `spin_rad_s` (inertial).
pub fn start(e: f64, alpha_rad: f64, spin_rad_s: f64) -> State {
    State::at_perigee(earth().mu_m3_s2(), PERIGEE_M, e, alpha_rad, spin_rad_s)
}

/// Orbital period of the default orbit of eccentricity `e` (Kepler, mass center), s.
pub fn period_s(e: f64) -> f64 {
    let a = PERIGEE_M / (1.0 - e);
    core::f64::consts::TAU * (a * a * a / earth().mu_m3_s2()).sqrt()
}

/// A plant on Earth from `state` with `length`, at `rtol`.
pub fn plant<L: LengthProfile>(length: L, state: State, rtol: f64) -> Plant<L> {
    Plant::new(earth(), length, state, 0.0, rtol).expect("valid test case")
}

/// |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}
