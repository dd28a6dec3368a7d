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
//! mass 2, counter-clockwise like φ (see [`dynamics::state`] for why that matches Eq 4 although the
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

/// The averaged model: tidal force, reduced radial motion, mean-element rates and the
/// prediction of a scenario.
pub mod averaged;
/// The full model: state, parameters, gravity, equations of motion, integrator, length
/// profiles, the plant and its diagnostics, the winch.
pub mod dynamics;

// Software in the loop: scenarios, the lockstep runner, its outputs and the command line.

/// What each command does.
pub mod app;
/// The `tether-sim` command line.
pub mod cli;
/// Reading winch command logs: inspect, export, plot, diff.
pub mod logbook;
/// Monte Carlo campaigns over dispersions, sharded for batch systems.
pub mod montecarlo;
/// How a run ended (nominal, refused, stopped, safe, surface, interrupted) and the modes
/// it flew.
pub mod outcome;
/// What a run leaves behind: time series, summary, figures, ULog, the output folder.
pub mod output;
/// Scenarios: what a run flies, as validated TOML; the built-in maneuvers of the paper.
pub mod scenario;
/// The lockstep SIL runner (plant → sensors → controller → winch, tick by tick) and the
/// processor-in-the-loop runner beside it.
pub mod sil;

/// The product's version and the commit it was built from, as `--version`, `summary.json`
/// and Monte Carlo shards give it.
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("TETHER_SIM_COMMIT"),
    ")"
);

pub use dynamics::diagnostics::Diagnostics;
pub use dynamics::elements::Elements;
pub use dynamics::length::{ConstantLength, LengthProfile, LengthSample, SmoothChange};
pub use dynamics::params::{ParamError, PlantParams, ValidParams};
pub use dynamics::plant::{AdvanceError, EndMass, Plant, StepLimits, Stepping};
pub use dynamics::state::{State, Turns};
pub use dynamics::winch::{Winch, WinchLimits};
