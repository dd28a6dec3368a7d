//! Host simulator of the spinning tether: full and averaged dynamics, winch model, and the
//! software-in-the-loop (SIL) runner that flies the real flight controller
//! (`tether-controller`) against them, with scenarios, reports, plots, Monte Carlo
//! campaigns and the winch-command-log tool behind the `tether-sim` command line.
//!
//! The physics follows Baoyin, Yu and Li, "Orbit Maneuver of Spinning Tether via Tidal
//! Force" (equation numbers in the docs are the paper's). Units are SI; quantities
//! "per unit total mass" (energy J/kg, angular momentum m²/s, tension N/kg) are those of
//! the paper's normalized equations.
//!
//! Conventions: α is measured from the outward local radial to the vector from mass 1 to
//! mass 2, counter-clockwise like φ (see [`state`] for why that matches Eq 4 although the
//! paper's Fig. 1 draws its x axis toward the centre).
//!
//! ```
//! use tether_sim::{ConstantLength, Plant, PlantParams, State};
//! let params = PlantParams::default().validate()?;
//! let start = State::circular(params.mu_m3_s2(), 6.778e6, 0.0, 0.051);
//! let mut plant = Plant::new(params, ConstantLength { length_m: 20e3 }, start, 0.0, 1e-10)?;
//! let m0 = plant.diagnostics().angular_momentum_m2_s;
//! plant.advance_to(600.0)?;
//! let m1 = plant.diagnostics().angular_momentum_m2_s;
//! assert!(((m1 - m0) / m0).abs() < 1e-11);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// The plant: full dynamics (Eqs 4–8, 16–19) and the averaged model (Eqs 9–15, 22–29).

/// The documented default case (400 km orbit, λ1 = 0.5, spin 0.051 rad/s, 20–180 km).
pub mod default_case;
/// Angular momentum, energy, spin momentum, tension.
pub mod diagnostics;
/// Osculating elements of the mass center.
pub mod elements;
/// Right-hand side of the full model (Eqs 4–6) and of the winch work.
mod equations;
/// Exact gravity on the end masses (right-hand sides of Eqs 4–6, 17).
pub mod gravity;
/// DOP853 with exact stops.
pub mod integrator;
/// Tether length profiles l(t) with their break times.
pub mod length;
/// Mean-element rates under a length schedule l(f) and their propagator (Eqs 27–29).
pub mod mean_elements;
/// Physical parameters, validated into a trusted type.
pub mod params;
/// The plant a runner advances tick by tick.
pub mod plant;
/// Reduced radial motion: V(ρ), turning points, apsidal angle, perigee drift (Eqs 11–15).
pub mod radial;
/// Plant state (ρ, ρ̇, φ, φ̇, α, α̇) and angle conventions.
pub mod state;
/// Averaged tidal force F_C, F_r and potential U (Eqs 9, 11, 22).
pub mod tidal;
/// Rate- and acceleration-limited winch.
pub mod winch;

// Software in the loop: scenarios, sensors, the lockstep runner, the averaged prediction
// beside it, reports and the command line.

/// What each command does.
pub mod app;
/// The `tether-sim` command line.
pub mod cli;
/// The figures of a run and of a command log.
pub mod figures;
/// Reading winch command logs: inspect, export, plot, diff.
pub mod logbook;
/// Monte Carlo campaigns over dispersions, sharded for batch systems.
pub mod montecarlo;
/// How a run ended (nominal, refused, stopped, safe, surface, interrupted) and the modes
/// it flew.
pub mod outcome;
/// Output folders that are complete or absent: staged, then moved into place.
pub mod output_folder;
/// Processor in the loop: the SIL runner with the controller on QEMU behind the link.
pub mod pil;
/// SVG plots.
pub mod plot;
/// The averaged model's prediction of a scenario's mean elements and spin momentum.
pub mod prediction;
/// `timeseries.csv` rows, `summary.json`, secular rates.
pub mod report;
/// Scenarios: what a run flies, as validated TOML; the built-in maneuvers of the paper.
pub mod scenario;
/// Sensor model: noisy, late, dropping α; quantized encoder; uplinked orbit elements.
pub mod sensor;
/// The lockstep SIL runner: plant → sensors → controller → winch, tick by tick.
pub mod sil;
/// A run or a command log as a ULog file (PX4's log format: pyulog, PlotJuggler).
pub mod ulog;

/// The product's version and the commit it was built from, as `--version`, `summary.json`
/// and Monte Carlo shards give it.
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("TETHER_SIM_COMMIT"),
    ")"
);

pub use diagnostics::Diagnostics;
pub use elements::Elements;
pub use length::{ConstantLength, LengthProfile, LengthSample, SmoothChange};
pub use params::{ParamError, PlantParams, ValidParams};
pub use plant::{AdvanceError, EndMass, Plant, StepLimits};
pub use state::{State, Turns};
pub use winch::{Winch, WinchLimits};
