//! Scenarios: what a run flies, as a TOML file a user can copy and edit.
//!
//! A [`Scenario`](crate::scenario::Scenario) holds everything a run needs: the central body, the initial orbit of
//! the mass center, the tether and its winch, the controller's tick and limits, the
//! sensor errors, the telecommands and faults on a timeline, and the Monte Carlo
//! dispersions. [`Scenario::from_toml`](crate::scenario::Scenario::from_toml) parses and validates in one go: a value of the
//! wrong type, an unknown key or a value outside its allowed range is refused with an
//! error that names the field, its line in the file and the allowed range
//! ([`ScenarioError`](crate::scenario::ScenarioError)). Built-in scenarios live in `sim-host/scenarios/*.toml` and are
//! compiled in ([`builtin`](crate::scenario::builtin)).

/// The built-in scenarios of the paper's maneuvers.
mod builtin;
/// Parsing, validation with field, line and range, and the resolved TOML.
mod check;

pub use builtin::{BUILTIN, builtin, builtin_text};
pub use check::{MAX_LENGTH_FRACTION, ScenarioError};

use serde::{Deserialize, Serialize};

/// A maneuver to fly: initial conditions, hardware, controller settings and a timeline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for output folders and listings.
    pub name: String,
    /// One paragraph: what the scenario shows and where its parameters come from.
    pub description: String,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Seed of every random draw (sensor noise, dropouts, dispersions).
    pub seed: u64,
    /// Central body (Earth by default).
    #[serde(default)]
    pub body: Body,
    /// Initial osculating orbit of the mass center.
    pub orbit: Orbit,
    /// The tethered pair and its initial spin.
    pub tether: Tether,
    /// Winch hardware.
    pub winch: Winch,
    /// Controller tick and safety limits.
    #[serde(default)]
    pub controller: ControllerSettings,
    /// Sensor errors.
    #[serde(default)]
    pub sensors: Sensors,
    /// Telecommands on the timeline, in time order.
    #[serde(default, rename = "telecommand", skip_serializing_if = "Vec::is_empty")]
    pub telecommands: Vec<TimedTelecommand>,
    /// Faults to inject on the timeline.
    #[serde(default, rename = "fault", skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<TimedFault>,
    /// Monte Carlo dispersions (one standard deviation each; zero means none).
    #[serde(default)]
    pub dispersions: Dispersions,
}

/// Central body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Gravitational parameter μ, m³/s². Default Earth, 3.986 004 418e14.
    pub mu_m3_s2: f64,
    /// Radius, m. Default Earth's equatorial radius, 6 378 137.
    pub radius_m: f64,
}

impl Default for Body {
    fn default() -> Self {
        Self {
            mu_m3_s2: 3.986_004_418e14,
            radius_m: 6_378_137.0,
        }
    }
}

/// Initial osculating elements of the mass center (planar orbit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Orbit {
    /// Perigee altitude above the body's radius, m.
    pub perigee_altitude_m: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Argument of perigee ω, rad.
    #[serde(default)]
    pub argument_of_perigee_rad: f64,
    /// True anomaly f at the start, rad.
    #[serde(default)]
    pub true_anomaly_rad: f64,
}

/// The tethered pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tether {
    /// Normalized mass λ1 of end body 1 (λ2 = 1 − λ1).
    pub lambda1: f64,
    /// Total mass of the pair, kg (turns specific tension into newtons).
    pub total_mass_kg: f64,
    /// Initial length, m.
    pub length_m: f64,
    /// Shortest length the winch may reach, m.
    pub length_min_m: f64,
    /// Longest length the winch may reach, m.
    pub length_max_m: f64,
    /// Initial inertial spin rate φ̇ + α̇, rad/s (positive: same sense as the orbit).
    pub spin_rate_rad_s: f64,
    /// Initial spin angle α from the outward local radial, rad.
    #[serde(default)]
    pub spin_angle_rad: f64,
}

/// Winch hardware.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Winch {
    /// Largest reel rate, m/s.
    pub rate_max_m_s: f64,
    /// Largest reel acceleration, m/s².
    pub accel_max_m_s2: f64,
    /// Time constant of the motor's first-order lag behind the commanded rate, s
    /// (0: none).
    #[serde(default)]
    pub lag_s: f64,
}

/// Controller tick and limits (the rest of its configuration keeps its defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSettings {
    /// Tick rate, Hz.
    pub tick_hz: u32,
    /// Lowest perigee altitude a law may fly to, m.
    pub perigee_floor_altitude_m: f64,
    /// Largest tolerated tether tension, N.
    pub tension_max_n: f64,
    /// Largest tolerated spin rate, rad/s.
    pub spin_rate_max_rad_s: f64,
    /// Largest length-transition time of the spin law as a fraction of a quarter spin.
    pub transition_fraction_max: f64,
    /// Smallest expected efficiency against instantaneous switching that a law flies.
    pub efficiency_min: f64,
    /// Smallest |α̇|/|ḟ| for which the orbit laws trust the averaged model.
    pub averaging_ratio_min: f64,
    /// Time without an α measurement before α is stale, s.
    pub alpha_timeout_s: f64,
    /// Time after the last orbit update before the orbit is stale, s.
    pub orbit_timeout_s: f64,
    /// Largest departure of the measured reel rate from the planned one before a reading
    /// counts against the winch, m/s.
    pub winch_tracking_tolerance_m_s: f64,
    /// Readings off the planned rate in a row before the winch is declared stalled or
    /// slipping (safe mode).
    pub winch_tracking_ticks: u32,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        Self {
            tick_hz: 10,
            perigee_floor_altitude_m: 200_000.0,
            tension_max_n: 1.0e6,
            spin_rate_max_rad_s: 10.0,
            transition_fraction_max: 0.25,
            efficiency_min: 0.5,
            averaging_ratio_min: 20.0,
            alpha_timeout_s: 2.0,
            orbit_timeout_s: 259_200.0,
            winch_tracking_tolerance_m_s: 0.5,
            winch_tracking_ticks: 5,
        }
    }
}

/// Sensor errors. All default to a perfect sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sensors {
    /// Standard deviation of the α measurement noise, rad.
    pub alpha_noise_rad: f64,
    /// Constant bias of the α measurement, rad.
    pub alpha_bias_rad: f64,
    /// Latency of the α measurement, ticks.
    pub alpha_latency_ticks: u32,
    /// Probability that an α measurement is lost, per tick.
    pub alpha_dropout_probability: f64,
    /// Quantum of the winch encoder's length reading, m (0: exact).
    pub encoder_quantum_m: f64,
    /// Period of orbit element uplinks, s (0: once, at the start).
    pub orbit_update_period_s: f64,
    /// Standard deviation of the uplinked position error, m.
    pub orbit_position_error_m: f64,
    /// What orbit knowledge arrives: uplinked `elements` or a position/velocity `fix`.
    pub orbit_source: OrbitSource,
    /// Standard deviation of a fix's velocity error, per axis, m/s.
    pub orbit_velocity_error_m_s: f64,
}

/// The form in which orbit knowledge reaches the controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OrbitSource {
    /// Osculating elements with their epoch, as a ground station uplinks them.
    #[default]
    Elements,
    /// A planar position/velocity fix of the mass center (a GNSS receiver on board),
    /// which the controller turns into elements itself.
    Fix,
}

/// A maneuver mode a telecommand can select.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Maneuver {
    /// Winch idle (brake on).
    Idle,
    /// Hold the current length.
    Hold,
    /// Table 2, increase the spin angular momentum.
    SpinUp,
    /// Table 2, decrease the spin angular momentum.
    SpinDown,
    /// Table 3, raise a (and e).
    RaiseApsides,
    /// Table 3, lower a (and e).
    LowerApsides,
    /// Table 4, advance ω.
    AdvancePerigee,
    /// Table 4, regress ω.
    RegressPerigee,
    /// Section V.B, hold a and e with constant F_r.
    HoldApsides,
    /// Section V.B, frozen orbit with F_r = A (1 + e cos f)².
    FrozenOrbit,
    /// Reel the tether to the length `target` (m) and hold: a deployment or retrieval.
    ReelTo,
}

/// What a telecommand does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CommandKind {
    /// Select a mode (`mode`, and `target` where the mode takes one).
    Select,
    /// Abort: stop the winch and go to hold.
    Abort,
}

/// A telecommand at a time on the timeline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimedTelecommand {
    /// Time after the start, s.
    pub at_s: f64,
    /// What it does.
    pub command: CommandKind,
    /// The mode selected (for `select`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<Maneuver>,
    /// The mode's target, where it takes one: the spin rate of `spin-up` and `spin-down`,
    /// rad/s; the constant F_r of `hold-apsides` or the amplitude A of `frozen-orbit`,
    /// m/s²; the tether length of `reel-to`, m, within the tether's range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<f64>,
}

/// A fault the simulator injects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultKind {
    /// The winch stops moving whatever it is told (for `duration_s`).
    WinchStall,
    /// The drum slips: it reels `magnitude` (a fraction in [0, 1]) slower than driven.
    WinchSlip,
    /// The tension reading jumps to `magnitude` N (for `duration_s`).
    TensionSpike,
    /// No α measurement arrives (for `duration_s`).
    AlphaDropout,
    /// No orbit update arrives any more.
    OrbitLoss,
}

/// A fault at a time on the timeline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimedFault {
    /// Time after the start, s.
    pub at_s: f64,
    /// What fails.
    pub kind: FaultKind,
    /// How long it lasts, s (ignored by `orbit-loss`).
    #[serde(default)]
    pub duration_s: f64,
    /// Size of the fault where it has one (`tension-spike`: N).
    #[serde(default)]
    pub magnitude: f64,
}

/// Monte Carlo dispersions: one standard deviation each, zero for none.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dispersions {
    /// Initial spin rate, rad/s.
    pub spin_rate_rad_s: f64,
    /// Initial spin angle, rad.
    pub spin_angle_rad: f64,
    /// Initial true anomaly, rad.
    pub true_anomaly_rad: f64,
    /// α measurement noise standard deviation, rad (added to the nominal, floored at 0).
    pub alpha_noise_rad: f64,
    /// Winch rate limit, as a fraction of the nominal.
    pub winch_rate_fraction: f64,
}

#[cfg(test)]
mod tests;
