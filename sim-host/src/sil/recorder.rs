//! What a run keeps of every tick: the sampled `timeseries.csv` rows, the orbit means
//! (every tick of each whole orbit weighted alike, ω unwrapped) and the largest drift of
//! the total angular momentum.

use crate::dynamics::state::rem_tau;
use crate::{Diagnostics, Elements, LengthProfile, Plant};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use tether_controller::{Mode, WinchCommand};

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

/// Time averages of the osculating elements and the spin momentum over one window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowMean {
    /// Mid-time of the window, s.
    pub t_s: f64,
    /// Mean semi-major axis, m.
    pub a_m: f64,
    /// Mean eccentricity.
    pub e: f64,
    /// Mean argument of perigee, rad (unwrapped: continuous from the start).
    pub omega_rad: f64,
    /// Mean spin angular momentum h_s, m²/s.
    pub spin_momentum_m2_s: f64,
}

/// Sums the ticks of the current window; every tick has the same weight.
#[derive(Debug, Default)]
struct WindowSum {
    start_s: f64,
    n: u64,
    a: f64,
    e: f64,
    omega: f64,
    h: f64,
}

impl WindowSum {
    fn mean(&self, tick_s: f64) -> WindowMean {
        let n = self.n.max(1) as f64;
        WindowMean {
            t_s: self.start_s + 0.5 * (self.n as f64 - 1.0) * tick_s,
            a_m: self.a / n,
            e: self.e / n,
            omega_rad: self.omega / n,
            spin_momentum_m2_s: self.h / n,
        }
    }
}

/// The recorder of one run.
#[derive(Debug)]
pub struct Recorder {
    tick_s: f64,
    sample_every: u64,
    window_ticks: u64,
    window: WindowSum,
    omega_unwrapped: f64,
    angular_momentum_start: f64,
    /// Sampled rows.
    pub rows: Vec<Row>,
    /// Orbit means, one per whole orbit.
    pub means: Vec<WindowMean>,
    /// Largest |M − M0|/|M0| seen.
    pub angular_momentum_drift: f64,
}

impl Recorder {
    /// A recorder sampling a row every `sample_period_s` (rounded to whole ticks, at
    /// least one) and averaging over windows of one `period_s` orbit, starting from the
    /// plant's state now.
    pub fn new<L: LengthProfile>(
        plant: &Plant<L>,
        tick_s: f64,
        sample_period_s: f64,
        period_s: f64,
    ) -> Self {
        Self {
            tick_s,
            sample_every: ((sample_period_s / tick_s).round() as u64).max(1),
            window_ticks: ((period_s / tick_s).round() as u64).max(1),
            window: WindowSum::default(),
            omega_unwrapped: plant.elements().arg_perigee_rad,
            angular_momentum_start: plant.diagnostics().angular_momentum_m2_s,
            rows: Vec::new(),
            means: Vec::new(),
            angular_momentum_drift: 0.0,
        }
    }

    /// Records tick `k`: the plant at its start (`diag` its diagnostics, `el` its
    /// osculating elements, `tension_n` the tension the sensors saw) and the controller's
    /// decision of that tick.
    #[allow(clippy::too_many_arguments)] // one tick's parts, each computed once by the runner
    pub fn record<L: LengthProfile>(
        &mut self,
        k: u64,
        plant: &Plant<L>,
        diag: &Diagnostics,
        el: &Elements,
        tension_n: f64,
        mode: Mode,
        command: WinchCommand,
    ) {
        let t = k as f64 * self.tick_s;
        let state = plant.state();
        let step = rem_tau(el.arg_perigee_rad - self.omega_unwrapped + PI) - PI;
        self.omega_unwrapped += step;
        if self.window.n == 0 {
            self.window.start_s = t;
        }
        self.window.n += 1;
        self.window.a += el.semi_major_axis_m;
        self.window.e += el.eccentricity;
        self.window.omega += self.omega_unwrapped;
        self.window.h += diag.spin_angular_momentum_m2_s;
        if self.window.n == self.window_ticks {
            self.means.push(self.window.mean(self.tick_s));
            self.window = WindowSum::default();
        }
        let drift = ((diag.angular_momentum_m2_s - self.angular_momentum_start)
            / self.angular_momentum_start)
            .abs();
        self.angular_momentum_drift = self.angular_momentum_drift.max(drift);
        if k.is_multiple_of(self.sample_every) {
            let tether = plant.tether();
            self.rows.push(Row {
                t_s: t,
                rho_m: state.rho_m,
                phi_rad: rem_tau(state.phi_rad),
                alpha_rad: rem_tau(state.alpha_rad),
                spin_rate_rad_s: state.spin_rate_rad_s(),
                length_m: tether.length_m,
                length_rate_m_s: tether.rate_m_s,
                a_m: el.semi_major_axis_m,
                e: el.eccentricity,
                omega_rad: el.arg_perigee_rad,
                f_rad: el.true_anomaly_rad,
                spin_momentum_m2_s: diag.spin_angular_momentum_m2_s,
                energy_j_kg: diag.energy_j_kg,
                angular_momentum_m2_s: diag.angular_momentum_m2_s,
                tension_n,
                mode: mode.name().to_owned(),
                command: command.name().to_owned(),
                command_rate_m_s: f64::from(command.signed_rate_m_s()),
            });
        }
    }
}
