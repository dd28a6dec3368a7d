//! The lockstep software-in-the-loop runner.
//!
//! At every controller tick k (time t_k = k·Δ):
//! truth (plant state at t_k) → [`Sensors::measure`](crate::sensor::Sensors::measure) → scenario telecommands →
//! the controller's step ([`FlightComputer`](crate::sil::FlightComputer): in process, or on a target) → log records → injected winch faults →
//! `Winch::command` plans the reel motion over [t_k, t_k+1] → `Plant::advance_to(t_k+1)`.
//!
//! The plant integrates with exact stops at every tick, so the controller sees the state
//! at its own tick time, and nothing depends on threads, wall time or machine load: the
//! same scenario and seed give bit-identical outputs.

use crate::report::Row;
use crate::scenario::{
    FaultKind, Scenario, controller_config, initial_state, plant_params, telecommand,
};
use crate::sensor::{SensorFaults, Sensors, Truth};
use crate::{Plant, Winch, WinchLimits};
use tether_controller::log::{Header, Record};
use tether_controller::{Controller, Inputs, Maneuver, Mode, Telecommand, Tick, WinchCommand};

/// Relative tolerance of the plant's integrator in a run.
pub const RUN_RTOL: f64 = 1e-10;

/// Why a run could not start or stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario maps onto a plant the simulator refuses.
    #[error("plant: {0}")]
    Plant(#[from] crate::ParamError),
    /// The scenario maps onto a controller configuration the flight code refuses.
    #[error("controller configuration: {0}")]
    Config(#[from] tether_controller::ConfigError),
    /// The flight computer could not be stepped (PIL: the link to the target failed).
    #[error("flight computer: {0}")]
    FlightComputer(Box<dyn std::error::Error + Send + Sync>),
    /// The sensor model's noise settings are invalid.
    #[error("sensor model: {0}")]
    Sensor(String),
}

/// Everything one run produced.
pub struct Flight {
    /// Sampled time series.
    pub rows: Vec<Row>,
    /// The command log as the controller encoded it (header + records).
    pub log: Vec<u8>,
    /// Records in order, decoded from the ring as they were drained.
    pub records: Vec<Record>,
    /// Ticks run.
    pub ticks: u64,
    /// How the run ended.
    pub ended: String,
    /// Faults injected.
    pub faults_injected: u64,
    /// Total angular momentum at the start, m²/s.
    pub angular_momentum_start: f64,
    /// Largest relative drift of the total angular momentum.
    pub angular_momentum_drift: f64,
    /// Energy at start and end and the winch's work, J/kg.
    pub energy: (f64, f64, f64),
    /// Orbital period at the start, s.
    pub period_s: f64,
    /// Controller tick, s.
    pub tick_s: f64,
    /// The last efficiency against instantaneous switching the active law expected.
    pub expected_efficiency: Option<f32>,
    /// Mean elements (and spin momentum) over consecutive whole orbits, from every tick.
    pub means: Vec<WindowMean>,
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

/// How a run is sampled and observed.
#[derive(Clone, Copy)]
pub struct RunOptions<'a> {
    /// One time-series row every this many seconds (rounded to whole ticks, ≥ 1 tick).
    pub sample_period_s: f64,
    /// Called now and then with the fraction done (for a progress bar).
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
}

/// Short stable name of a mode, for the CSV and the summary.
pub fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Idle => "idle",
        Mode::Hold => "hold",
        Mode::Safe => "safe",
        Mode::Maneuver(m) => match m {
            Maneuver::SpinUp { .. } => "spin-up",
            Maneuver::SpinDown { .. } => "spin-down",
            Maneuver::RaiseApsides => "raise-apsides",
            Maneuver::LowerApsides => "lower-apsides",
            Maneuver::AdvancePerigee => "advance-perigee",
            Maneuver::RegressPerigee => "regress-perigee",
            Maneuver::KeepForce { .. } => "hold-apsides",
            Maneuver::Freeze { .. } => "frozen-orbit",
            Maneuver::ReelTo { .. } => "reel-to",
        },
    }
}

/// Short name of a winch command.
pub fn command_name(command: WinchCommand) -> &'static str {
    match command {
        WinchCommand::Hold => "hold",
        WinchCommand::Deploy { .. } => "deploy",
        WinchCommand::Retrieve { .. } => "retrieve",
    }
}

/// Mean anomaly of true anomaly `f` at eccentricity `e` (e < 1), rad in [0, 2π).
pub fn mean_anomaly(f: f64, e: f64) -> f64 {
    let ecc = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (0.5 * f).tan()).atan();
    (ecc - e * ecc.sin()).rem_euclid(std::f64::consts::TAU)
}

/// A fault window on the tick timeline.
#[derive(Debug, Clone, Copy)]
struct FaultWindow {
    kind: FaultKind,
    from: u64,
    to: u64,
    magnitude: f64,
}

/// What the controller decided in one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// The winch command.
    pub command: WinchCommand,
    /// Mode after the tick.
    pub mode: Mode,
    /// The active law's expected efficiency, when the computer reports it.
    pub expected_efficiency: Option<f32>,
}

/// Where the flight code runs: in this process (software in the loop) or on a target
/// behind a link (processor in the loop). Either way it is stepped once per tick with
/// the tick's inputs and hands back its decision and the log records of that tick.
pub trait FlightComputer {
    /// Why a step could not be completed (a broken link; never the controller itself).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Steps the controller at `now`, appending the records it logged to `records`.
    ///
    /// # Errors
    /// `Self::Error` when the step could not be carried out.
    fn step(
        &mut self,
        now: Tick,
        inputs: &Inputs,
        records: &mut Vec<Record>,
    ) -> Result<Decision, Self::Error>;
}

/// The flight code in this process.
impl FlightComputer for Controller {
    type Error = std::convert::Infallible;

    fn step(
        &mut self,
        now: Tick,
        inputs: &Inputs,
        records: &mut Vec<Record>,
    ) -> Result<Decision, Self::Error> {
        let out = Controller::step(self, now, inputs);
        while let Some(record) = self.log_mut().pop() {
            records.push(record);
        }
        Ok(Decision {
            command: out.command,
            mode: out.mode,
            expected_efficiency: out.expected_efficiency,
        })
    }
}

/// Flies `scenario` closed-loop for its duration, the controller in this process.
///
/// # Errors
/// [`RunError`] when the scenario maps onto a plant or controller that refuses it. A
/// trajectory that reaches the surface is not an error: the run ends there and says so in
/// [`Flight::ended`].
pub fn fly(scenario: &Scenario, options: &RunOptions<'_>) -> Result<Flight, RunError> {
    let config = controller_config(scenario).validate()?;
    let mut controller = Controller::new(config, scenario.tether.length_m as f32);
    fly_with(scenario, options, &mut controller)
}

/// Flies `scenario` closed-loop with the flight code on `computer` (configured by the
/// caller with [`controller_config`](crate::scenario::controller_config) and the scenario's initial length).
///
/// # Errors
/// As [`fly`], and [`RunError::FlightComputer`] when a step fails.
pub fn fly_with<C: FlightComputer>(
    scenario: &Scenario,
    options: &RunOptions<'_>,
    computer: &mut C,
) -> Result<Flight, RunError> {
    let s = scenario;
    let tick_s = s.tick_s();
    let ticks = (s.duration_s / tick_s).round() as u64;
    let params = plant_params(s)?;
    let limits = WinchLimits {
        length_min_m: s.tether.length_min_m,
        length_max_m: s.tether.length_max_m,
        rate_max_m_s: s.winch.rate_max_m_s,
        accel_max_m_s2: s.winch.accel_max_m_s2,
    };
    let winch = Winch::new(limits, s.tether.length_m, 0.0)?;
    let mut plant = Plant::new(params, winch, initial_state(s), 0.0, RUN_RTOL)?;
    let config = controller_config(s);
    config.validate()?;
    let mut sensors =
        Sensors::new(s.sensors, s.seed, tick_s).map_err(|e| RunError::Sensor(e.to_string()))?;

    let at_tick = |t_s: f64| (t_s / tick_s).round() as u64;
    let mut telecommands: Vec<(u64, Telecommand)> = s
        .telecommands
        .iter()
        .map(|tc| {
            (
                at_tick(tc.at_s),
                telecommand(tc.command, tc.mode, tc.target),
            )
        })
        .collect();
    telecommands.sort_by_key(|(tick, _)| *tick);
    let mut pending = telecommands.into_iter().peekable();
    let faults: Vec<FaultWindow> = s
        .faults
        .iter()
        .map(|f| FaultWindow {
            kind: f.kind,
            from: at_tick(f.at_s),
            to: if f.kind == FaultKind::OrbitLoss {
                u64::MAX
            } else {
                at_tick(f.at_s + f.duration_s)
            },
            magnitude: f.magnitude,
        })
        .collect();

    let sample_every = ((options.sample_period_s / tick_s).round() as u64).max(1);
    let progress_every = (ticks / 200).max(1);
    let mu = s.body.mu_m3_s2;
    let start = plant.diagnostics();
    let period_s = plant.elements().period_s(mu);
    let mut log = Header::new(&config, 0).encode().to_vec();
    let mut flight = Flight {
        rows: Vec::new(),
        log: Vec::new(),
        records: Vec::new(),
        ticks: 0,
        ended: "completed".to_owned(),
        faults_injected: faults.len() as u64,
        angular_momentum_start: start.angular_momentum_m2_s,
        angular_momentum_drift: 0.0,
        energy: (start.energy_j_kg, start.energy_j_kg, 0.0),
        period_s,
        tick_s,
        expected_efficiency: None,
        means: Vec::new(),
    };
    // The motor follows the command with a first-order lag (exact for a command held over
    // the tick); the drum may then stall or slip (injected faults).
    let motor_follow = if s.winch.lag_s > 0.0 {
        1.0 - (-tick_s / s.winch.lag_s).exp()
    } else {
        1.0
    };
    let mut motor_rate = 0.0;
    let window_ticks = ((period_s / tick_s).round() as u64).max(1);
    let mut window = WindowSum::default();
    let mut omega_unwrapped = plant.elements().arg_perigee_rad;

    for k in 0..ticks {
        let now = Tick::new(k);
        let t = k as f64 * tick_s;
        let active = |kind: FaultKind| {
            faults
                .iter()
                .find(|w| w.kind == kind && (w.from..w.to).contains(&k))
        };
        let state = plant.state();
        let tether = plant.tether();
        let diag = plant.diagnostics();
        let el = plant.elements();
        let tension_n = diag.tension_n(s.tether.total_mass_kg);
        let (sin_phi, cos_phi) = state.phi_rad.sin_cos();
        let truth = Truth {
            alpha_rad: state.alpha_rad,
            length_m: tether.length_m,
            length_rate_m_s: tether.rate_m_s,
            tension_n,
            a_m: el.semi_major_axis_m,
            e: el.eccentricity,
            omega_rad: el.arg_perigee_rad,
            mean_anomaly_rad: mean_anomaly(el.true_anomaly_rad, el.eccentricity),
            position_m: [state.rho_m * cos_phi, state.rho_m * sin_phi],
            velocity_m_s: [
                state.rho_dot_m_s * cos_phi - state.rho_m * state.phi_dot_rad_s * sin_phi,
                state.rho_dot_m_s * sin_phi + state.rho_m * state.phi_dot_rad_s * cos_phi,
            ],
        };
        let sensor_faults = SensorFaults {
            alpha_dropout: active(FaultKind::AlphaDropout).is_some(),
            tension_spike_n: active(FaultKind::TensionSpike).map(|w| w.magnitude),
            orbit_lost: active(FaultKind::OrbitLoss).is_some(),
        };
        let mut inputs = sensors.measure(now, &truth, sensor_faults);
        if pending.peek().is_some_and(|(tick, _)| *tick <= k) {
            inputs.telecommand = pending.next().map(|(_, tc)| tc);
        }
        let logged = flight.records.len();
        let out = computer
            .step(now, &inputs, &mut flight.records)
            .map_err(|e| RunError::FlightComputer(Box::new(e)))?;
        flight.expected_efficiency = out.expected_efficiency.or(flight.expected_efficiency);
        for record in flight.records.get(logged..).unwrap_or_default() {
            log.extend_from_slice(&record.encode());
        }
        let step = (el.arg_perigee_rad - omega_unwrapped + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        omega_unwrapped += step;
        if window.n == 0 {
            window.start_s = t;
        }
        window.n += 1;
        window.a += el.semi_major_axis_m;
        window.e += el.eccentricity;
        window.omega += omega_unwrapped;
        window.h += diag.spin_angular_momentum_m2_s;
        if window.n == window_ticks {
            flight.means.push(window.mean(tick_s));
            window = WindowSum::default();
        }
        let drift = ((diag.angular_momentum_m2_s - start.angular_momentum_m2_s)
            / start.angular_momentum_m2_s)
            .abs();
        flight.angular_momentum_drift = flight.angular_momentum_drift.max(drift);
        if k % sample_every == 0 {
            flight.rows.push(Row {
                t_s: t,
                rho_m: state.rho_m,
                phi_rad: state.phi_rad.rem_euclid(std::f64::consts::TAU),
                alpha_rad: state.alpha_rad.rem_euclid(std::f64::consts::TAU),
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
                mode: mode_name(out.mode).to_owned(),
                command: command_name(out.command).to_owned(),
                command_rate_m_s: f64::from(out.command.signed_rate_m_s()),
            });
        }
        motor_rate += (f64::from(out.command.signed_rate_m_s()) - motor_rate) * motor_follow;
        let slip = active(FaultKind::WinchSlip).map_or(0.0, |w| w.magnitude.clamp(0.0, 1.0));
        let rate = if active(FaultKind::WinchStall).is_some() {
            0.0
        } else {
            motor_rate * (1.0 - slip)
        };
        plant.length_mut().command(t, rate, tick_s);
        flight.ticks = k + 1;
        if let Err(stop) = plant.advance_to(t + tick_s) {
            flight.ended = stop.to_string();
            break;
        }
        if let Some(report) = options
            .progress
            .filter(|_| k.is_multiple_of(progress_every))
        {
            report(k as f64 / ticks as f64);
        }
    }
    let end = plant.diagnostics();
    flight.energy = (start.energy_j_kg, end.energy_j_kg, plant.winch_work_j_kg());
    flight.log = log;
    Ok(flight)
}
