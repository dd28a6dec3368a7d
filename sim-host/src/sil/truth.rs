//! What the sensors look at: the plant's true state at a tick, as the sensor model
//! takes it (the tether every tick; the orbit in elements and in inertial position and
//! velocity only at the ticks an uplink goes out).

use crate::sil::sensor::{OrbitTruth, Truth};
use crate::{Diagnostics, Elements, LengthProfile, Plant};

/// Mean anomaly of true anomaly `f` at eccentricity `e` (e < 1), rad in [0, 2π).
pub fn mean_anomaly(f: f64, e: f64) -> f64 {
    let ecc = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (0.5 * f).tan()).atan();
    (ecc - e * ecc.sin()).rem_euclid(std::f64::consts::TAU)
}

/// The truth the sensors see at every tick: α, the tether and the tension (from the
/// plant's `diag` of this instant, for a pair of `total_mass_kg`).
pub fn truth_of<L: LengthProfile>(
    plant: &Plant<L>,
    diag: &Diagnostics,
    total_mass_kg: f64,
) -> Truth {
    let tether = plant.tether();
    Truth {
        alpha_rad: plant.state().alpha_rad,
        length_m: tether.length_m,
        length_rate_m_s: tether.rate_m_s,
        tension_n: diag.tension_n(total_mass_kg),
    }
}

/// The orbit's truth an uplink is made from: the osculating elements `el` of the plant
/// now (the runner has them at hand every tick, for the recorder), the mean anomaly, and
/// the mass center's inertial position and velocity in the orbit plane (from ρ, φ and
/// their rates).
pub fn orbit_truth_of<L: LengthProfile>(plant: &Plant<L>, el: &Elements) -> OrbitTruth {
    let state = plant.state();
    let (sin_phi, cos_phi) = state.phi_rad.sin_cos();
    OrbitTruth {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The uplink's truth a quarter orbit after perigee: the mass center's position and
    /// velocity are the plant's (ρ, and ρ²φ̇ as r × v), and the mean anomaly solves Kepler's
    /// equation back to the true anomaly (E by Newton from M = E − e sin E, then
    /// f = 2 atan2(√(1+e) sin E/2, √(1−e) cos E/2)), to 1e-12 rad. Catches an uplink made
    /// with the true anomaly for the mean one (0.02 rad apart here) or a wrong fix.
    #[test]
    fn orbit_truth_is_the_plants_orbit() {
        let s = crate::scenario::builtin("raise-apsides").unwrap();
        let mut plant = crate::sil::plant_of(&s).unwrap();
        plant.advance_to(1_500.0).unwrap();
        let el = plant.elements();
        let o = orbit_truth_of(&plant, &el);
        let st = plant.state();
        let [x, y] = o.position_m;
        let [vx, vy] = o.velocity_m_s;
        assert!((x.hypot(y) / st.rho_m - 1.0).abs() < 1e-15);
        let h = st.rho_m * st.rho_m * st.phi_dot_rad_s;
        assert!(((x * vy - y * vx) / h - 1.0).abs() < 1e-14);
        let e = o.e;
        let mut ecc = o.mean_anomaly_rad;
        for _ in 0..50 {
            ecc -= (ecc - e * ecc.sin() - o.mean_anomaly_rad) / (1.0 - e * ecc.cos());
        }
        let f = 2.0
            * ((1.0 + e).sqrt() * (0.5 * ecc).sin()).atan2((1.0 - e).sqrt() * (0.5 * ecc).cos());
        let f = f.rem_euclid(std::f64::consts::TAU);
        assert!(
            (f - el.true_anomaly_rad).abs() < 1e-12,
            "{f} {}",
            el.true_anomaly_rad
        );
        assert!((o.mean_anomaly_rad - el.true_anomaly_rad).abs() > 1e-3);
        assert_eq!(
            (o.a_m, o.omega_rad),
            (el.semi_major_axis_m, el.arg_perigee_rad)
        );
    }
}
