//! What a run writes: `timeseries.csv` rows and `summary.json`.
//!
//! Column names carry their units (`t_s`, `rho_m`, ...), so a spreadsheet or a script
//! needs no other documentation. The summary holds what a GNC engineer asks first: the
//! initial and final mean elements, the secular rates measured on the full model next to
//! the averaged model's prediction, command and fault counts and the conservation errors.

use serde::{Deserialize, Serialize};

/// One row of `timeseries.csv`: truth, osculating elements, diagnostics and the command.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Row {
    /// Time since the start, s.
    pub t_s: f64,
    /// Radius of the mass center ρ, m.
    pub rho_m: f64,
    /// Polar angle of the mass center φ, rad, wrapped to [0, 2π).
    pub phi_rad: f64,
    /// Tether azimuth α from the outward radial, rad, wrapped to [0, 2π).
    pub alpha_rad: f64,
    /// Inertial spin rate φ̇ + α̇, rad/s.
    pub spin_rate_rad_s: f64,
    /// Tether length l, m.
    pub length_m: f64,
    /// Tether rate l̇, m/s.
    pub length_rate_m_s: f64,
    /// Osculating semi-major axis a, m.
    pub a_m: f64,
    /// Osculating eccentricity e.
    pub e: f64,
    /// Osculating argument of perigee ω, rad.
    pub omega_rad: f64,
    /// Osculating true anomaly f, rad.
    pub f_rad: f64,
    /// Spin angular momentum h_s = λ1λ2 l²(φ̇ + α̇) per unit total mass, m²/s.
    pub spin_momentum_m2_s: f64,
    /// Mechanical energy per unit total mass (Eq 8 with the l̇² term), J/kg.
    pub energy_j_kg: f64,
    /// Total angular momentum per unit total mass (Eq 7), m²/s.
    pub angular_momentum_m2_s: f64,
    /// Tether tension, N.
    pub tension_n: f64,
    /// Controller mode after this tick.
    pub mode: String,
    /// Winch command of this tick: hold, deploy or retrieve.
    pub command: String,
    /// Commanded reel rate, m/s (+ deploy, − retrieve).
    pub command_rate_m_s: f64,
}

/// Mean elements at one instant.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct MeanElements {
    /// Mid-time of the averaging window, s.
    pub t_s: f64,
    /// Mean semi-major axis, m.
    pub a_m: f64,
    /// Mean eccentricity.
    pub e: f64,
    /// Mean argument of perigee, deg.
    pub omega_deg: f64,
}

/// Secular rates, in the units the paper quotes them; `null` where a run is too short to
/// measure one (the element rates need two whole orbits).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Rates {
    /// da/dt, m/h.
    pub a_m_per_h: Option<f64>,
    /// de/dt, per day.
    pub e_per_day: Option<f64>,
    /// dω/dt, deg/s.
    pub omega_deg_per_s: Option<f64>,
    /// Change of the spin angular momentum per orbit, m²/s per orbit.
    pub spin_momentum_per_orbit_m2_s: Option<f64>,
}

/// Conservation errors over the run.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Conservation {
    /// Largest |M − M0| / |M0| of the total angular momentum (Eq 7): conserved always.
    pub angular_momentum_rel: f64,
    /// |E − E0 − W| / |E0| at the end, W the winch's work (Eqs 18–19).
    pub energy_minus_work_rel: f64,
    /// E − E0 over the run, J/kg (Fig 6's energy increments).
    pub energy_change_j_kg: f64,
    /// The winch's work −∫T dl over the run, J/kg.
    pub winch_work_j_kg: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Seed used.
    pub seed: u64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Controller ticks run.
    pub ticks: u64,
    /// How the run ended (`completed`, or the event that stopped it).
    pub ended: String,
    /// Mean elements over the first orbit (full model).
    pub initial: Option<MeanElements>,
    /// Mean elements over the last whole orbit (full model).
    #[serde(rename = "final")]
    pub final_: Option<MeanElements>,
    /// Secular rates measured on the full model.
    pub rates_full: Option<Rates>,
    /// The averaged model's prediction of the same rates under the same tether schedule.
    pub rates_averaged: Option<Rates>,
    /// Winch commands issued, by kind.
    pub commands: std::collections::BTreeMap<String, u64>,
    /// Log records by reason.
    pub reasons: std::collections::BTreeMap<String, u64>,
    /// The efficiency against instantaneous switching the law expected (last reported).
    pub expected_efficiency: Option<f32>,
    /// Faults injected by the scenario.
    pub faults_injected: u64,
    /// Conservation errors (full model).
    pub conservation: Option<Conservation>,
    /// Wall time of the run, s (not part of any comparison: machines are noisy).
    pub wall_time_s: f64,
}

/// Reads one rate out of [`Rates`].
pub type RateOf = fn(&Rates) -> Option<f64>;

/// Least-squares slope dy/dx of the points; `None` with fewer than two distinct x.
pub fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slope of exact linear data is recovered to round-off; one point has none.
    #[test]
    fn slope_of_a_line() {
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|i| (f64::from(i), 3.0 - 0.25 * f64::from(i)))
            .collect();
        assert!((slope(&pts).unwrap() + 0.25).abs() < 1e-12);
        assert_eq!(slope(&pts[..1]), None);
    }
}
