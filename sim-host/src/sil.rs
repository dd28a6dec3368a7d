//! The lockstep software-in-the-loop runner.
//!
//! At every controller tick k (time t_k = k·Δ):
//! truth (plant state at t_k) → [`Sensors::measure`](crate::sil::sensor::Sensors::measure) → scenario telecommands →
//! the controller's step ([`FlightComputer`](crate::sil::FlightComputer): in process, or on a target) → log records → injected winch faults →
//! `Winch::command` plans the reel motion over [t_k, t_k+1] → `Plant::advance_to(t_k+1)`.
//!
//! The controller sees the plant's state at its own tick time. By the scenario's
//! `stepping` ([`crate::Stepping`]) the plant either stops exactly at every tick
//! (`exact`, at [`RUN_RTOL`](crate::sil::RUN_RTOL)) or steps freely across ticks and gives each tick's state
//! from its dense output, a step ending where the winch's motion changes (`free`, the
//! default, at [`FREE_RUN_RTOL`](crate::sil::FREE_RUN_RTOL); see [`crate::dynamics::plant`]). Both give the
//! controller the same inputs to within the sensors' quanta and the same decisions at
//! every tick of every built-in (`stepping_tests`). Nothing depends on threads, wall time
//! or machine load: the same scenario and seed give bit-identical outputs.

use crate::dynamics::winch::Drive;
use crate::outcome::{self, ModeSpan, Outcome};
use crate::scenario::{Scenario, controller_config, initial_state, plant_params};
use crate::sil::sensor::Sensors;
use crate::{AdvanceError, Plant, Stepping, Winch, WinchLimits};
use std::sync::atomic::{AtomicBool, Ordering};

/// Processor in the loop: the SIL runner with the controller on QEMU behind the link.
pub mod pil;
/// Rows, orbit means and the angular-momentum drift of a run.
mod recorder;
/// The flight computer with a flash that survives a reset (the `reset` fault).
pub mod reset;
/// Sensor model: noisy, late, dropping α; quantized encoder; uplinked orbit elements.
pub mod sensor;
/// Free stepping against exact stops, every built-in.
#[cfg(test)]
mod stepping_tests;
/// Telecommands and fault windows on the tick clock.
mod timeline;
/// The plant's truth as the sensors see it.
mod truth;

use recorder::Recorder;
pub use recorder::{Row, WindowMean};
use tether_controller::log::{Header, Record};
use tether_controller::{Controller, Inputs, Mode, Restored, Tick, WinchCommand};
pub use timeline::{Timeline, WinchFaults};
pub use truth::{mean_anomaly, orbit_truth_of, truth_of};

/// Relative tolerance of the plant's integrator in a run with exact stops.
pub const RUN_RTOL: f64 = 1e-10;

/// Relative tolerance of the plant's integrator in a run with free stepping. Tighter than
/// [`RUN_RTOL`]: stopped at every 0.1 s tick the integration is far more accurate than its
/// tolerance asks (its steps are much shorter than the error control would take), while
/// free steps are as accurate as the tolerance. Where a short tether spins fast (20 km at
/// 4 rad/s in raise-apsides, whose spin energy is 30 times |E0|) free steps at 1e-10 let
/// E − W drift 7e-8 of |E0| in 3 h against 1e-11 stopped, at 1e-12 still 6e-9; at 1e-13
/// free and stopped runs agree to 1.4e-11 of |E0| (`sil::stepping_tests`), with 35 % of
/// the stopped run's steps there and 6 % with the tether slow.
pub const FREE_RUN_RTOL: f64 = 1e-13;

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
    Sensor(#[from] rand_distr::NormalError),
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
    /// How the run ended: nominal, or the first thing that departed from the commands.
    pub outcome: Outcome,
    /// The controller modes actually flown, from its log.
    pub timeline: Vec<ModeSpan>,
    /// Simulated time reached, s (the duration unless the run ended early).
    pub end_s: f64,
    /// Telecommands scheduled after the end of the run, not sent (time, s).
    pub telecommands_not_sent: Vec<f64>,
    /// Faults injected.
    pub faults_injected: u64,
    /// Total angular momentum at the start, m²/s.
    pub angular_momentum_start: f64,
    /// Largest relative drift of the total angular momentum.
    pub angular_momentum_drift: f64,
    /// Energy at start and end and the winch's work over the run.
    pub energy: EnergyBook,
    /// Orbital period at the start, s.
    pub period_s: f64,
    /// Controller tick, s.
    pub tick_s: f64,
    /// The last efficiency against instantaneous switching the active law expected.
    pub expected_efficiency: Option<f32>,
    /// Mean elements (and spin momentum) over consecutive whole orbits, from every tick.
    pub means: Vec<WindowMean>,
    /// What each restart after a `reset` fault found: the time it booted at, s, and the
    /// restore's outcome.
    pub restores: Vec<(f64, Restored)>,
}

/// The energy account of a run, per unit total mass: E at the start and at the end
/// (Eq 8 with the ½λ1λ2 l̇² term) and the winch's work −∫T dl (Eqs 16–19), which their
/// difference must equal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyBook {
    /// Energy at the start, J/kg.
    pub start_j_kg: f64,
    /// Energy at the end, J/kg.
    pub end_j_kg: f64,
    /// The winch's work over the run, J/kg.
    pub winch_work_j_kg: f64,
}

/// How a run is sampled and observed.
#[derive(Clone, Copy)]
pub struct RunOptions<'a> {
    /// One time-series row every this many seconds (rounded to whole ticks, ≥ 1 tick).
    pub sample_period_s: f64,
    /// Called now and then with the fraction done (for a progress bar).
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
    /// Set (by a signal handler) to stop the run at the next tick: the flight so far is
    /// returned with the outcome [`Outcome::Interrupted`].
    pub interrupt: Option<&'a AtomicBool>,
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

    /// Plans a power loss (the `reset` fault): the snapshot save of the next step stops
    /// after `bytes` bytes. A computer that keeps nothing across a reset ignores it.
    fn cut_power_after(&mut self, bytes: usize) {
        let _ = bytes;
    }

    /// Power back at `now` after a reset (the tether at `length_m`, as its encoder would
    /// say at boot): the flight code rebuilt from what it kept, the records the restore
    /// logged appended to `records`. `None`: this computer is not reset (it flies on).
    ///
    /// # Errors
    /// `Self::Error` when the restart could not be carried out.
    fn restart(
        &mut self,
        now: Tick,
        length_m: f32,
        records: &mut Vec<Record>,
    ) -> Result<Option<Restored>, Self::Error> {
        let _ = (now, length_m, records);
        Ok(None)
    }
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
/// [`Flight::outcome`].
pub fn fly(scenario: &Scenario, options: &RunOptions<'_>) -> Result<Flight, RunError> {
    let config = controller_config(scenario).validate()?;
    let length_m = scenario.tether.length_m as f32;
    if scenario
        .faults
        .iter()
        .any(|f| f.kind == crate::scenario::FaultKind::Reset)
    {
        fly_with(
            scenario,
            options,
            &mut reset::OnBoard::new(config, length_m),
        )
    } else {
        fly_with(scenario, options, &mut Controller::new(config, length_m))
    }
}

/// Flies `scenario` closed-loop with the flight code on `computer` (configured by the
/// caller with [`controller_config`] and the scenario's initial length).
///
/// # Errors
/// As [`fly`], and [`RunError::FlightComputer`] when a step fails.
pub fn fly_with<C: FlightComputer>(
    scenario: &Scenario,
    options: &RunOptions<'_>,
    computer: &mut C,
) -> Result<Flight, RunError> {
    let mut run = Lockstep::new(scenario, options)?;
    let ticks = run.ticks;
    let progress_every = (ticks / 200).max(1);
    let interrupted = || {
        options
            .interrupt
            .is_some_and(|flag| flag.load(Ordering::Relaxed))
    };
    let mut ended = None;
    for k in 0..ticks {
        if interrupted() {
            ended = Some(Outcome::Interrupted {
                t_s: k as f64 * run.tick_s,
            });
            break;
        }
        if let Some(stop) = run.tick(k, computer)? {
            ended = Some(stop);
            break;
        }
        if let Some(report) = options
            .progress
            .filter(|_| k.is_multiple_of(progress_every))
        {
            report(k as f64 / ticks as f64);
        }
    }
    Ok(run.finish(ended))
}

/// What the runner sensed at one tick: the plant's diagnostics and truth as the recorder
/// and the restart need them, and the controller's inputs.
struct Sensed {
    diag: crate::Diagnostics,
    elements: crate::Elements,
    tension_n: f64,
    length_m: f64,
    inputs: Inputs,
}

/// Everything a lockstep run carries from tick to tick: the plant and the models around
/// the controller, the recorder and the controller's log.
struct Lockstep<'s> {
    scenario: &'s Scenario,
    tick_s: f64,
    ticks: u64,
    plant: Plant<Winch>,
    sensors: Sensors,
    timeline: Timeline,
    drive: Drive,
    recorder: Recorder,
    start: crate::Diagnostics,
    period_s: f64,
    log: Vec<u8>,
    records: Vec<Record>,
    expected_efficiency: Option<f32>,
    ran: u64,
    restores: Vec<(f64, Restored)>,
    /// While the computer is off after a reset: the tick it boots at, its last decision.
    off: Option<(u64, Decision)>,
}

impl<'s> Lockstep<'s> {
    /// The run's parts at t = 0, checked.
    fn new(s: &'s Scenario, options: &RunOptions<'_>) -> Result<Self, RunError> {
        let tick_s = s.tick_s();
        let ticks = (s.duration_s / tick_s).round() as u64;
        let plant = plant_of(s)?;
        let config = controller_config(s);
        config.validate()?;
        let period_s = plant.elements().period_s(s.body.mu_m3_s2);
        Ok(Self {
            scenario: s,
            tick_s,
            ticks,
            sensors: Sensors::new(s.sensors, s.seed, tick_s)?,
            timeline: Timeline::new(s, tick_s, ticks),
            drive: Drive::new(s.winch.lag_s, tick_s),
            recorder: Recorder::new(&plant, tick_s, options.sample_period_s, period_s),
            start: plant.diagnostics(),
            period_s,
            log: Header::new(&config, 0).encode().to_vec(),
            records: Vec::new(),
            expected_efficiency: None,
            ran: 0,
            restores: Vec::new(),
            off: None,
            plant,
        })
    }

    /// Tick k: truth → sensors (with the faults due) and telecommands → the controller →
    /// its log records → the recorder → the winch (faults, motor lag) → the plant to
    /// t_k+1. `Some` when the plant stopped the run.
    fn tick<C: FlightComputer>(
        &mut self,
        k: u64,
        computer: &mut C,
    ) -> Result<Option<Outcome>, RunError> {
        let sensed = self.sense(k);
        self.act(k, &sensed, computer)
    }

    /// Tick k's truth and the controller's inputs from it.
    fn sense(&mut self, k: u64) -> Sensed {
        let diag = self.plant.diagnostics();
        let elements = self.plant.elements();
        let truth = truth_of(&self.plant, &diag, self.scenario.tether.total_mass_kg);
        let plant = &self.plant;
        let mut inputs = self.sensors.measure(
            Tick::new(k),
            &truth,
            || orbit_truth_of(plant, &elements),
            self.timeline.sensor_faults(k),
        );
        inputs.telecommand = self.timeline.telecommand_due(k);
        Sensed {
            diag,
            elements,
            tension_n: truth.tension_n,
            length_m: truth.length_m,
            inputs,
        }
    }

    /// The rest of tick k from what was `sensed`: the controller, its records, the
    /// recorder, the winch and the plant to t_k+1.
    fn act<C: FlightComputer>(
        &mut self,
        k: u64,
        sensed: &Sensed,
        computer: &mut C,
    ) -> Result<Option<Outcome>, RunError> {
        let t = k as f64 * self.tick_s;
        let Sensed {
            diag,
            elements,
            tension_n,
            length_m,
            inputs,
        } = sensed;
        let logged = self.records.len();
        let out = self.decide(k, t, inputs, *length_m as f32, computer)?;
        self.expected_efficiency = out.expected_efficiency.or(self.expected_efficiency);
        for record in self.records.get(logged..).unwrap_or_default() {
            self.log.extend_from_slice(&record.encode());
        }
        self.recorder.record(
            k,
            &self.plant,
            diag,
            elements,
            *tension_n,
            out.mode,
            out.command,
        );
        let faults = self.timeline.winch_faults(k);
        let commanded = f64::from(out.command.signed_rate_m_s());
        let rate = self.drive.rate_m_s(commanded, faults.stalled, faults.slip);
        self.plant.length_mut().command(t, rate, self.tick_s);
        self.ran = k + 1;
        Ok(self
            .plant
            .advance_to(t + self.tick_s)
            .err()
            .map(|stop| plant_stop(stop, t)))
    }

    /// The computer's decision at tick k (time `t`): its step, with a `reset` fault's
    /// power loss planned when one starts at k; while it is off after a reset, the last
    /// decision with the reel stopped (this tick's telecommand is lost); at its boot
    /// tick, its restart first (the tether at `length_m`).
    fn decide<C: FlightComputer>(
        &mut self,
        k: u64,
        t: f64,
        inputs: &Inputs,
        length_m: f32,
        computer: &mut C,
    ) -> Result<Decision, RunError> {
        let failed = |e| RunError::FlightComputer(Box::new(e));
        if self.off.is_some_and(|(boot, _)| boot == k) {
            let restarted = computer
                .restart(Tick::new(k), length_m, &mut self.records)
                .map_err(failed)?;
            self.restores.extend(restarted.map(|r| (t, r)));
            self.off = None;
        }
        if let Some((_, last)) = self.off {
            return Ok(Decision {
                command: WinchCommand::Hold,
                ..last
            });
        }
        let reset = self.timeline.reset_at(k);
        if let Some((bytes, _)) = reset {
            computer.cut_power_after(bytes);
        }
        let out = computer
            .step(Tick::new(k), inputs, &mut self.records)
            .map_err(failed)?;
        self.off = reset.map(|(_, down)| (k + 1 + down, out));
        Ok(out)
    }

    /// The flight as it ended: `ended` when the run stopped early, else the first
    /// departure from the commands in the log, else nominal.
    fn finish(self, ended: Option<Outcome>) -> Flight {
        let end_s = self.plant.time_s();
        let outcome = ended
            .or_else(|| outcome::first_departure(&self.records, self.tick_s))
            .unwrap_or(Outcome::Nominal);
        Flight {
            timeline: outcome::timeline(&self.records, self.tick_s, end_s),
            outcome,
            end_s,
            telecommands_not_sent: self.timeline.not_sent_s().to_vec(),
            faults_injected: self.timeline.fault_count(),
            angular_momentum_start: self.start.angular_momentum_m2_s,
            angular_momentum_drift: self.recorder.angular_momentum_drift,
            energy: EnergyBook {
                start_j_kg: self.start.energy_j_kg,
                end_j_kg: self.plant.diagnostics().energy_j_kg,
                winch_work_j_kg: self.plant.winch_work_j_kg(),
            },
            period_s: self.period_s,
            tick_s: self.tick_s,
            expected_efficiency: self.expected_efficiency,
            rows: self.recorder.rows,
            means: self.recorder.means,
            restores: self.restores,
            log: self.log,
            records: self.records,
            ticks: self.ran,
        }
    }
}

/// The plant a scenario flies: its parameters, its winch at the initial length, its
/// initial state, at the runner's tolerance, with the scenario's stepping.
///
/// # Errors
/// [`RunError::Plant`] when the plant refuses the scenario.
pub fn plant_of(s: &Scenario) -> Result<Plant<Winch>, RunError> {
    let limits = WinchLimits {
        length_min_m: s.tether.length_min_m,
        length_max_m: s.tether.length_max_m,
        rate_max_m_s: s.winch.rate_max_m_s,
        accel_max_m_s2: s.winch.accel_max_m_s2,
    };
    let winch = Winch::new(limits, s.tether.length_m, 0.0)?;
    Ok(Plant::new(
        plant_params(s)?,
        winch,
        initial_state(s),
        0.0,
        match s.stepping {
            Stepping::Exact => RUN_RTOL,
            Stepping::Free => FREE_RUN_RTOL,
        },
    )?
    .with_stepping(s.stepping))
}

/// The outcome of a plant that stopped advancing during the tick that started at `t_s`.
fn plant_stop(stop: AdvanceError, t_s: f64) -> Outcome {
    match stop {
        AdvanceError::Surface { t_s, mass } => Outcome::SurfaceReached {
            mass: format!("end mass {mass:?}"),
            t_s,
        },
        AdvanceError::NonFinite { t_s, .. } | AdvanceError::TooManySteps { t_s, .. } => {
            Outcome::PlantStopped {
                reason: stop.to_string(),
                t_s,
            }
        }
        AdvanceError::Backward { .. } | AdvanceError::Step(_) => Outcome::PlantStopped {
            reason: stop.to_string(),
            t_s,
        },
    }
}
