//! One snapshot of everything the controller receives in a step.
//!
//! Summary: each sensor reading is an `Option<Reading<T>>`: `None` when the sensor
//! delivered nothing this tick (dropout), otherwise the value and its age in ticks at the
//! time of the step. Orbit knowledge arrives occasionally as an [`OrbitUpdate`](crate::input::OrbitUpdate) (uplinked
//! elements with their epoch, or a position/velocity fix); telecommands arrive as a
//! [`Telecommand`](crate::input::Telecommand). Nothing here is trusted: the estimator and the safety checks reject
//! non-finite and stale values.

use crate::maneuver::Maneuver;
use crate::time::Tick;

/// A measured value and how old it was when the step ran.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Reading<T> {
    /// The measured value.
    pub value: T,
    /// Age of the measurement at this step, ticks (0 = taken this tick).
    pub age_ticks: u32,
}

/// Winch encoder reading.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TetherReading {
    /// Deployed tether length l, m.
    pub length_m: f32,
    /// Length rate dl/dt, m/s (positive while deploying).
    pub rate_m_s: f32,
}

/// Osculating planar Keplerian elements of the mass center, uplinked with their epoch.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Elements {
    /// Semi-major axis a, m.
    pub semi_major_axis_m: f64,
    /// Eccentricity e, in [0, 0.9].
    pub eccentricity: f64,
    /// Argument of perigee ω, rad.
    pub argument_of_perigee_rad: f64,
    /// Mean anomaly at `epoch`, rad.
    pub mean_anomaly_rad: f64,
    /// The tick at which `mean_anomaly_rad` holds.
    pub epoch: Tick,
}

/// A planar position/velocity fix of the mass center in the inertial orbit-plane frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct StateFix {
    /// Position (x, y), m.
    pub position_m: [f64; 2],
    /// Velocity (vx, vy), m/s.
    pub velocity_m_s: [f64; 2],
    /// The tick at which the fix holds.
    pub epoch: Tick,
}

/// New orbit knowledge, when some arrives.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum OrbitUpdate {
    /// Uplinked elements with epoch.
    Elements(Elements),
    /// A position/velocity fix, converted on board to elements.
    Fix(StateFix),
}

/// A command from the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Telecommand {
    /// Stop any law and go idle (winch stopped).
    Idle,
    /// Stop any law and hold the length.
    Hold,
    /// Fly this maneuver (with its target). Refused if its law cannot fly now.
    Engage(Maneuver),
    /// Stop the active maneuver and hold.
    Abort,
    /// Leave safe mode (accepted only when no over-limit condition remains).
    ClearSafe,
}

/// Everything the controller receives in one step.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Inputs {
    /// Tether azimuth α from the local radial, rad (any real value; wrapped on board).
    pub alpha_rad: Option<Reading<f32>>,
    /// Winch encoder: length and rate.
    pub tether: Option<Reading<TetherReading>>,
    /// Tether tension, N, where a sensor exists.
    pub tension_n: Option<Reading<f32>>,
    /// New orbit knowledge this tick, if any.
    pub orbit: Option<OrbitUpdate>,
    /// Telecommand received this tick, if any.
    pub telecommand: Option<Telecommand>,
}
