//! What the sensors look at: the plant's true state at a tick, as the sensor model
//! takes it (the orbit in elements and in inertial position and velocity).

use crate::sil::sensor::Truth;
use crate::{Diagnostics, Elements, LengthProfile, Plant};

/// Mean anomaly of true anomaly `f` at eccentricity `e` (e < 1), rad in [0, 2π).
pub fn mean_anomaly(f: f64, e: f64) -> f64 {
    let ecc = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (0.5 * f).tan()).atan();
    (ecc - e * ecc.sin()).rem_euclid(std::f64::consts::TAU)
}

/// The truth the sensors see now: α, the tether, the tension (from the plant's `diag`
/// of this instant, for a pair of `total_mass_kg`), the osculating elements and the mass
/// center's inertial position and velocity in the orbit plane (from ρ, φ and their rates).
pub fn truth_of<L: LengthProfile>(
    plant: &Plant<L>,
    diag: &Diagnostics,
    total_mass_kg: f64,
) -> Truth {
    truth_with(plant, diag, &plant.elements(), total_mass_kg)
}

/// [`truth_of`] with the plant's osculating elements `el` of this instant already at hand
/// (the runner computes them once a tick for the sensors and the recorder).
pub fn truth_with<L: LengthProfile>(
    plant: &Plant<L>,
    diag: &Diagnostics,
    el: &Elements,
    total_mass_kg: f64,
) -> Truth {
    let state = plant.state();
    let tether = plant.tether();
    let (sin_phi, cos_phi) = state.phi_rad.sin_cos();
    Truth {
        alpha_rad: state.alpha_rad,
        length_m: tether.length_m,
        length_rate_m_s: tether.rate_m_s,
        tension_n: diag.tension_n(total_mass_kg),
        a_m: el.semi_major_axis_m,
        e: el.eccentricity,
        omega_rad: el.arg_perigee_rad,
        mean_anomaly_rad: mean_anomaly(el.true_anomaly_rad, el.eccentricity),
        position_m: [state.rho_m * cos_phi, state.rho_m * sin_phi],
        velocity_m_s: [
            state.rho_dot_m_s * cos_phi - state.rho_m * state.phi_dot_rad_s * sin_phi,
            state.rho_dot_m_s * sin_phi + state.rho_m * state.phi_dot_rad_s * cos_phi,
        ],
    }
}
