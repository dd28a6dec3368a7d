//! Scenarios: what a run flies, as a TOML file a user can copy and edit.
//!
//! A [`Scenario`](crate::scenario::Scenario) holds everything a run needs: the central body, the initial orbit of
//! the mass center, the tether and its winch, the controller's settings, the sensor
//! errors, the telecommands and faults on a timeline, and the Monte Carlo dispersions.
//! [`Scenario::from_toml`](crate::scenario::Scenario::from_toml) parses and validates in one go: a value of the wrong type
//! or an unknown key is refused with its line; then every value is checked and every
//! value outside its allowed range is reported at once, each with its key, its line in
//! the file, the value and the allowed range ([`ScenarioError`](crate::scenario::ScenarioError)).
//!
//! The flight code's configuration comes from the scenario one to one ([`mapping`](crate::scenario::mapping)):
//! each field of `tether_controller::Config` is set by exactly one key. Seven come from
//! the tables that describe the hardware and the body, so that nothing is set twice:
//! `lambda1`, `tether_min_m` and `tether_max_m` from `[tether]` (`lambda1`,
//! `length_min_m`, `length_max_m`), `winch_rate_max_m_s` and `winch_accel_max_m_s2` from
//! `[winch]` (`rate_max_m_s`, `accel_max_m_s2`), `mu_m3_s2` and `body_radius_m` from
//! `[body]` (`mu_m3_s2`, `radius_m`). The other eighteen are the `[controller]` table,
//! under the same names, with `Config::default()` as their defaults. Every one of them is
//! checked against the controller's own range (`Config::range`, on the value in `f32` as
//! the controller gets it), so a scenario that validates configures the controller, and
//! one the controller would refuse does not validate. The plant's own conditions and the
//! orbit's (bound, above the surface with the tether's reach, inside the two-body
//! domain) are checked beside them. Built-in scenarios live in `sim-host/scenarios/*.toml`
//! and are compiled in ([`builtin`](crate::scenario::builtin)).

/// The built-in scenarios of the paper's maneuvers.
mod builtin;
/// Parsing, validation with field, line and range, and the resolved TOML.
mod check;
/// From a scenario to the models: the controller's configuration, the plant's
/// parameters and initial state, the telecommands.
pub mod mapping;

pub use builtin::{BUILTIN, builtin, builtin_text};
pub use check::{
    InvalidValue, MAX_APOGEE_BODY_RADII, MAX_LATE_TICKS, MAX_LENGTH_FRACTION, ScenarioError,
};
pub use mapping::{controller_config, initial_state, plant_params, telecommand};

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
    /// How the plant meets the controller's ticks: `free` (the default: the integrator
    /// steps across ticks, each tick's state from its dense output, a step ending where
    /// the winch's motion changes) or `exact` (the integration stops at every tick, the
    /// reference free stepping is tested against). See [`crate::dynamics::plant`].
    #[serde(default)]
    pub stepping: crate::Stepping,
    /// Central body (Earth by default).
    #[serde(default)]
    pub body: Body,
    /// Initial osculating orbit of the mass center.
    pub orbit: OrbitSettings,
    /// The tethered pair and its initial spin.
    pub tether: TetherSettings,
    /// Winch hardware.
    pub winch: WinchSettings,
    /// The controller's tick, limits, timeouts, gains and law bounds.
    #[serde(default)]
    pub controller: ControllerSettings,
    /// Sensor errors.
    #[serde(default)]
    pub sensors: SensorSettings,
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

/// Central body, for the plant and the controller alike (a key left out: Earth's value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Body {
    /// Gravitational parameter μ, m³/s² (the controller's `mu_m3_s2`). Default Earth,
    /// [`EARTH_MU_M3_S2`](crate::dynamics::params::EARTH_MU_M3_S2).
    pub mu_m3_s2: f64,
    /// Radius, m (the controller's `body_radius_m`): an end mass at or below it has hit
    /// the surface. Default Earth's equatorial radius,
    /// [`EARTH_RADIUS_M`](crate::dynamics::params::EARTH_RADIUS_M).
    pub radius_m: f64,
}

impl Default for Body {
    fn default() -> Self {
        Self {
            mu_m3_s2: crate::dynamics::params::EARTH_MU_M3_S2,
            radius_m: crate::dynamics::params::EARTH_RADIUS_M,
        }
    }
}

/// Initial osculating elements of the mass center (planar orbit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitSettings {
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
pub struct TetherSettings {
    /// Normalized mass λ1 of end body 1 (λ2 = 1 − λ1); the controller's `lambda1`.
    pub lambda1: f64,
    /// Total mass of the pair, kg (turns specific tension into newtons).
    pub total_mass_kg: f64,
    /// Initial length, m.
    pub length_m: f64,
    /// Shortest length the winch may reach, m; the controller's `tether_min_m`.
    pub length_min_m: f64,
    /// Longest length the winch may reach, m; the controller's `tether_max_m`.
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
pub struct WinchSettings {
    /// Largest reel rate, m/s; the controller's `winch_rate_max_m_s`.
    pub rate_max_m_s: f64,
    /// Largest reel acceleration, m/s²; the controller's `winch_accel_max_m_s2`.
    pub accel_max_m_s2: f64,
    /// Time constant of the motor's first-order lag behind the commanded rate, s
    /// (0: none).
    #[serde(default)]
    pub lag_s: f64,
}

/// The controller's settings that no other table gives: the fields of
/// `tether_controller::Config` under their own names, units and ranges (see that type
/// for each field's meaning and range). A key left out takes `Config::default()`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSettings {
    /// Tick period, µs.
    pub tick_period_us: u32,
    /// Lowest perigee altitude a law may fly to, m above the body's radius.
    pub perigee_floor_altitude_m: f64,
    /// Largest tolerated spin rate |α̇|, rad/s (above it: safe mode).
    pub spin_rate_max_rad_s: f64,
    /// Largest tolerated tether tension, N (above it: safe mode).
    pub tension_max_n: f64,
    /// What safe mode does.
    pub safe_reaction: SafeReactionSetting,
    /// Ticks without an α measurement before α is stale.
    pub alpha_timeout_ticks: u32,
    /// Ticks without a tether length reading before it is stale.
    pub length_timeout_ticks: u32,
    /// Ticks without a tension reading before it is ignored.
    pub tension_timeout_ticks: u32,
    /// Ticks after the last orbit update before the orbit is stale.
    pub orbit_timeout_ticks: u32,
    /// α–β spin tracker position gain.
    pub alpha_gain: f64,
    /// α–β spin tracker rate gain.
    pub rate_gain: f64,
    /// Smallest |α̇|/|ḟ| for which the orbit laws trust the averaged model.
    pub averaging_ratio_min: f64,
    /// Largest length-transition time of the spin law as a fraction of a quarter spin.
    pub transition_fraction_max: f64,
    /// Smallest expected efficiency against instantaneous switching that a law flies.
    pub efficiency_min: f64,
    /// Eccentricity below which the perigee laws and lowering the apsides are refused.
    pub eccentricity_min: f64,
    /// Largest departure of the measured reel rate from the planned one beyond one tick
    /// of acceleration before a reading counts against the winch, m/s.
    pub winch_tracking_tolerance_m_s: f64,
    /// Readings off the planned rate in a row before the winch is declared stalled or
    /// slipping (safe mode).
    pub winch_tracking_ticks: u32,
    /// Distance from its target within which a `reel-to` has arrived, m.
    pub reel_tolerance_m: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        mapping::settings_of(&tether_controller::Config::default())
    }
}

/// What the controller does in safe mode (the controller's `SafeReaction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SafeReactionSetting {
    /// Stop the winch and keep the length.
    HoldLength,
    /// Deploy to the longest length, where spin rate and tension are lowest.
    DeployToMax,
}

/// Sensor errors. All default to a perfect sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSettings {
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
pub enum SelectableMode {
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
pub enum TelecommandKind {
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
    pub command: TelecommandKind,
    /// The mode selected (for `select`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<SelectableMode>,
    /// The mode's target, required by the modes that take one and refused by the others:
    /// the spin rate of `spin-up` and `spin-down`, rad/s; the constant F_r of
    /// `hold-apsides` or the amplitude A of `frozen-orbit`, m/s²; the tether length of
    /// `reel-to`, m, within the tether's range.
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
    /// No winch encoder reading arrives (for `duration_s`).
    EncoderDropout,
    /// The winch encoder reads NaN (for `duration_s`).
    EncoderNan,
    /// The winch encoder's readings arrive `magnitude` ticks late, with that age (for
    /// `duration_s`; whole ticks, 1 to 1 000).
    EncoderLate,
    /// The tension readings arrive `magnitude` ticks late, with that age (for
    /// `duration_s`; whole ticks, 1 to 1 000): a spike shows that much later, and a
    /// reading as old as `tension_timeout_ticks` is ignored.
    TensionLate,
    /// The flight computer loses power at the tick of `at_s`, after that tick's step and
    /// command, while it saves its snapshot to flash: `magnitude` bytes of that save reach
    /// the flash (0: none; more than the save's length: all). It is off for `duration_s`
    /// (the winch drive stops the reel meanwhile), then boots and restores from the
    /// flash: it resumes when the snapshot is fresh, else it holds with the reason logged
    /// (`StaleSnapshot`, `DamagedSnapshot`).
    Reset,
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
