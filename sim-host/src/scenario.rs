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

use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::RangeInclusive;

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

/// Why a scenario was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioError {
    /// The file is not valid TOML, or a value has the wrong type or an unknown key.
    Parse {
        /// 1-based line of the problem, when the parser knows it.
        line: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A value is outside its allowed range.
    Invalid {
        /// Dotted path of the field, e.g. `tether.length_max_m` or `telecommand[1].at_s`.
        field: String,
        /// 1-based line of the value in the file, when it came from a file.
        line: Option<usize>,
        /// The value found.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// No built-in scenario has this name.
    UnknownBuiltin(String),
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parse {
                line: Some(line),
                message,
            } => write!(f, "line {line}: {message}"),
            Self::Parse {
                line: None,
                message,
            } => f.write_str(message),
            Self::Invalid {
                field,
                line,
                value,
                allowed,
            } => {
                if let Some(line) = line {
                    write!(f, "line {line}: ")?;
                }
                write!(f, "`{field}` = {value} is out of range: allowed {allowed}")
            }
            Self::UnknownBuiltin(name) => write!(
                f,
                "no built-in scenario named `{name}` (`tether-sim scenarios` lists them)"
            ),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// An allowed interval of a numeric field.
#[derive(Debug, Clone, Copy)]
struct Allowed {
    min: f64,
    max: f64,
    min_open: bool,
    max_open: bool,
}

impl Allowed {
    const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_open: false,
            max_open: false,
        }
    }
    const fn open(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_open: true,
            max_open: true,
        }
    }
    const fn above(min: f64) -> Self {
        Self {
            min,
            max: f64::INFINITY,
            min_open: true,
            max_open: true,
        }
    }
    const fn at_least(min: f64) -> Self {
        Self {
            min,
            max: f64::INFINITY,
            min_open: false,
            max_open: true,
        }
    }
    const fn left_open(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_open: true,
            max_open: false,
        }
    }

    fn contains(&self, x: f64) -> bool {
        // NaN fails every comparison, so it is never contained.
        let above_min = if self.min_open {
            x > self.min
        } else {
            x >= self.min
        };
        let below_max = if self.max_open {
            x < self.max
        } else {
            x <= self.max
        };
        above_min && below_max
    }
}

impl fmt::Display for Allowed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_open { '(' } else { '[' };
        let close = if self.max_open { ')' } else { ']' };
        if self.max.is_infinite() {
            write!(f, "{open}{}, ∞)", self.min)
        } else {
            write!(f, "{open}{}, {}{close}", self.min, self.max)
        }
    }
}

/// Collects range violations with their field paths.
#[derive(Default)]
struct Checks {
    found: Vec<(String, String, String)>,
}

impl Checks {
    fn num(&mut self, field: impl Into<String>, value: f64, allowed: Allowed) {
        if !allowed.contains(value) {
            self.found
                .push((field.into(), value.to_string(), allowed.to_string()));
        }
    }

    fn int(&mut self, field: &str, value: u64, allowed: RangeInclusive<u64>) {
        if !allowed.contains(&value) {
            let range = format!("[{}, {}]", allowed.start(), allowed.end());
            self.found
                .push((field.to_owned(), value.to_string(), range));
        }
    }

    fn rule(&mut self, field: &str, value: f64, ok: bool, allowed: String) {
        if !ok {
            self.found
                .push((field.to_owned(), value.to_string(), allowed));
        }
    }
}

/// Largest tether length as a fraction of the initial perigee radius: the paper's models
/// assume l ≪ ρ.
pub const MAX_LENGTH_FRACTION: f64 = 0.1;

impl Scenario {
    /// Parses and validates a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] for malformed TOML, a wrong type or an unknown key;
    /// [`ScenarioError::Invalid`] for the first value outside its range, with its line.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        let scenario: Self = toml::from_str(text).map_err(|err| ScenarioError::Parse {
            line: err.span().map(|span| line_of(text, span.start)),
            message: err.message().to_owned(),
        })?;
        scenario.validate_with_lines(Some(text))?;
        Ok(scenario)
    }

    /// The fully resolved scenario as TOML (every default written out), so a run can be
    /// repeated from its output folder.
    ///
    /// # Errors
    /// Only if a value cannot be written as TOML (a non-finite float).
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// Checks every range; for a scenario built in code rather than read from a file.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for the first value outside its range.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_with_lines(None)
    }

    /// Initial perigee radius of the mass center, m.
    pub fn perigee_radius_m(&self) -> f64 {
        self.body.radius_m + self.orbit.perigee_altitude_m
    }

    fn validate_with_lines(&self, text: Option<&str>) -> Result<(), ScenarioError> {
        let mut c = Checks::default();
        self.check(&mut c);
        match c.found.into_iter().next() {
            None => Ok(()),
            Some((field, value, allowed)) => Err(ScenarioError::Invalid {
                line: text.and_then(|text| line_of_field(text, &field)),
                field,
                value,
                allowed,
            }),
        }
    }

    fn check(&self, c: &mut Checks) {
        let angle = Allowed::closed(-std::f64::consts::TAU, std::f64::consts::TAU);
        c.num(
            "duration_s",
            self.duration_s,
            Allowed::left_open(0.0, 1.0e8),
        );
        c.num("body.mu_m3_s2", self.body.mu_m3_s2, Allowed::above(0.0));
        c.num("body.radius_m", self.body.radius_m, Allowed::above(0.0));
        let o = &self.orbit;
        c.num(
            "orbit.perigee_altitude_m",
            o.perigee_altitude_m,
            Allowed::above(0.0),
        );
        c.num(
            "orbit.eccentricity",
            o.eccentricity,
            Allowed::closed(0.0, 0.9),
        );
        c.num(
            "orbit.argument_of_perigee_rad",
            o.argument_of_perigee_rad,
            angle,
        );
        c.num("orbit.true_anomaly_rad", o.true_anomaly_rad, angle);
        self.check_tether(c);
        let w = &self.winch;
        c.num(
            "winch.rate_max_m_s",
            w.rate_max_m_s,
            Allowed::left_open(0.0, 1.0e4),
        );
        c.num(
            "winch.accel_max_m_s2",
            w.accel_max_m_s2,
            Allowed::left_open(0.0, 1.0e4),
        );
        c.num("winch.lag_s", w.lag_s, Allowed::closed(0.0, 100.0));
        let k = &self.controller;
        c.int("controller.tick_hz", u64::from(k.tick_hz), 1..=1000);
        let floor = Allowed::at_least(0.0);
        c.num(
            "controller.perigee_floor_altitude_m",
            k.perigee_floor_altitude_m,
            floor,
        );
        c.num(
            "controller.tension_max_n",
            k.tension_max_n,
            Allowed::above(0.0),
        );
        c.num(
            "controller.spin_rate_max_rad_s",
            k.spin_rate_max_rad_s,
            Allowed::above(0.0),
        );
        let fraction = Allowed::left_open(0.0, 1.0);
        c.num(
            "controller.transition_fraction_max",
            k.transition_fraction_max,
            fraction,
        );
        c.num("controller.efficiency_min", k.efficiency_min, fraction);
        c.num(
            "controller.averaging_ratio_min",
            k.averaging_ratio_min,
            Allowed::at_least(1.0),
        );
        let tick = 1.0 / f64::from(k.tick_hz.max(1));
        c.num(
            "controller.alpha_timeout_s",
            k.alpha_timeout_s,
            Allowed::closed(tick, 3_600.0),
        );
        c.num(
            "controller.orbit_timeout_s",
            k.orbit_timeout_s,
            Allowed::closed(tick, 3.0e7),
        );
        let tolerance = k.winch_tracking_tolerance_m_s;
        let band = Allowed::left_open(0.0, 1.0e3);
        c.num("controller.winch_tracking_tolerance_m_s", tolerance, band);
        let strikes = u64::from(k.winch_tracking_ticks);
        c.int("controller.winch_tracking_ticks", strikes, 1..=10_000);
        self.check_sensors(c);
        self.check_timeline(c);
        let d = &self.dispersions;
        let sigma = Allowed::at_least(0.0);
        c.num("dispersions.spin_rate_rad_s", d.spin_rate_rad_s, sigma);
        c.num("dispersions.spin_angle_rad", d.spin_angle_rad, sigma);
        c.num("dispersions.true_anomaly_rad", d.true_anomaly_rad, sigma);
        c.num("dispersions.alpha_noise_rad", d.alpha_noise_rad, sigma);
        let fraction = Allowed::closed(0.0, 0.5);
        c.num(
            "dispersions.winch_rate_fraction",
            d.winch_rate_fraction,
            fraction,
        );
    }

    fn check_tether(&self, c: &mut Checks) {
        let t = &self.tether;
        c.num("tether.lambda1", t.lambda1, Allowed::open(0.0, 1.0));
        c.num("tether.total_mass_kg", t.total_mass_kg, Allowed::above(0.0));
        c.num("tether.length_min_m", t.length_min_m, Allowed::above(0.0));
        let longest = MAX_LENGTH_FRACTION * self.perigee_radius_m();
        c.num(
            "tether.length_max_m",
            t.length_max_m,
            Allowed::closed(t.length_min_m.max(0.0), longest),
        );
        c.num(
            "tether.length_m",
            t.length_m,
            Allowed::closed(t.length_min_m, t.length_max_m),
        );
        let spin = t.spin_rate_rad_s;
        c.rule(
            "tether.spin_rate_rad_s",
            spin,
            spin.is_finite() && spin != 0.0 && spin.abs() <= 100.0,
            "[-100, 100] and not 0".to_owned(),
        );
        c.num(
            "tether.spin_angle_rad",
            t.spin_angle_rad,
            Allowed::closed(-7.0, 7.0),
        );
    }

    fn check_sensors(&self, c: &mut Checks) {
        let s = &self.sensors;
        let pi = std::f64::consts::PI;
        c.num(
            "sensors.alpha_noise_rad",
            s.alpha_noise_rad,
            Allowed::closed(0.0, pi),
        );
        c.num(
            "sensors.alpha_bias_rad",
            s.alpha_bias_rad,
            Allowed::closed(-pi, pi),
        );
        c.int(
            "sensors.alpha_latency_ticks",
            u64::from(s.alpha_latency_ticks),
            0..=100,
        );
        let p = s.alpha_dropout_probability;
        c.num(
            "sensors.alpha_dropout_probability",
            p,
            Allowed::closed(0.0, 0.99),
        );
        c.num(
            "sensors.encoder_quantum_m",
            s.encoder_quantum_m,
            Allowed::closed(0.0, 100.0),
        );
        let period = s.orbit_update_period_s;
        c.num(
            "sensors.orbit_update_period_s",
            period,
            Allowed::closed(0.0, 1.0e7),
        );
        let error = s.orbit_position_error_m;
        c.num(
            "sensors.orbit_position_error_m",
            error,
            Allowed::closed(0.0, 1.0e5),
        );
        let error = s.orbit_velocity_error_m_s;
        let allowed = Allowed::closed(0.0, 100.0);
        c.num("sensors.orbit_velocity_error_m_s", error, allowed);
    }

    fn check_timeline(&self, c: &mut Checks) {
        let within_run = Allowed::closed(0.0, self.duration_s);
        for (i, tc) in self.telecommands.iter().enumerate() {
            c.num(format!("telecommand[{i}].at_s"), tc.at_s, within_run);
            if tc.command == CommandKind::Select && tc.mode.is_none() {
                c.found.push((
                    format!("telecommand[{i}].mode"),
                    "missing".to_owned(),
                    "a mode name for `select`".to_owned(),
                ));
            }
            if let Some(target) = tc.target {
                let field = format!("telecommand[{i}].target");
                let allowed = if tc.mode == Some(Maneuver::ReelTo) {
                    Allowed::closed(self.tether.length_min_m, self.tether.length_max_m)
                } else {
                    Allowed::closed(-100.0, 100.0)
                };
                c.num(field, target, allowed);
            } else if tc.mode == Some(Maneuver::ReelTo) {
                c.found.push((
                    format!("telecommand[{i}].target"),
                    "missing".to_owned(),
                    "a length in m for `reel-to`".to_owned(),
                ));
            }
        }
        for (i, fault) in self.faults.iter().enumerate() {
            c.num(format!("fault[{i}].at_s"), fault.at_s, within_run);
            c.num(
                format!("fault[{i}].duration_s"),
                fault.duration_s,
                Allowed::at_least(0.0),
            );
            let magnitude = match fault.kind {
                FaultKind::WinchSlip => Allowed::closed(0.0, 1.0),
                _ => Allowed::at_least(0.0),
            };
            c.num(format!("fault[{i}].magnitude"), fault.magnitude, magnitude);
        }
    }
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.get(..offset)
        .map_or(1, |head| head.matches('\n').count() + 1)
}

/// 1-based line where the value of a dotted field path (`a.b`, `a[2].b`) is written.
fn line_of_field(text: &str, field: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let mut segments = field.split('.').peekable();
    while let Some(segment) = segments.next() {
        let (key, index) = match segment.split_once('[') {
            Some((key, rest)) => (key, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (segment, None),
        };
        let mut item = table.get(key)?;
        if let Some(index) = index {
            let DeValue::Array(array) = item.get_ref() else {
                return None;
            };
            item = array.get(index)?;
        }
        if segments.peek().is_none() {
            return Some(line_of(text, item.span().start));
        }
        let DeValue::Table(inner) = item.get_ref() else {
            return None;
        };
        table = inner;
    }
    None
}

/// The built-in scenarios, (name, TOML text), compiled in from `sim-host/scenarios/`.
pub const BUILTIN: &[(&str, &str)] = &[
    ("spin-up", include_str!("../scenarios/spin-up.toml")),
    ("spin-down", include_str!("../scenarios/spin-down.toml")),
    (
        "raise-apsides",
        include_str!("../scenarios/raise-apsides.toml"),
    ),
    (
        "advance-perigee",
        include_str!("../scenarios/advance-perigee.toml"),
    ),
    (
        "hold-apsides",
        include_str!("../scenarios/hold-apsides.toml"),
    ),
    (
        "frozen-orbit",
        include_str!("../scenarios/frozen-orbit.toml"),
    ),
    (
        "realistic-winch",
        include_str!("../scenarios/realistic-winch.toml"),
    ),
    (
        "retrieval-energy",
        include_str!("../scenarios/retrieval-energy.toml"),
    ),
];

/// The TOML text of a built-in scenario.
///
/// # Errors
/// [`ScenarioError::UnknownBuiltin`].
pub fn builtin_text(name: &str) -> Result<&'static str, ScenarioError> {
    BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| ScenarioError::UnknownBuiltin(name.to_owned()))
}

/// A built-in scenario, parsed and validated.
///
/// # Errors
/// [`ScenarioError::UnknownBuiltin`], or a defect of the built-in file itself.
pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(builtin_text(name)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every built-in scenario parses, validates and round-trips through its resolved TOML.
    #[test]
    fn builtins_parse_and_round_trip() {
        for (name, text) in BUILTIN {
            let s = Scenario::from_toml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&s.name, name);
            let again = Scenario::from_toml(&s.to_toml().unwrap()).unwrap();
            assert_eq!(again, s, "{name}");
        }
    }

    fn raise_with(from: &str, to: &str) -> Result<Scenario, ScenarioError> {
        let text = builtin_text("raise-apsides").unwrap();
        assert!(text.contains(from), "fixture line `{from}` missing");
        Scenario::from_toml(&text.replacen(from, to, 1))
    }

    fn line_of_text(needle: &str) -> usize {
        let text = builtin_text("raise-apsides").unwrap();
        line_of(text, text.find(needle).unwrap())
    }

    /// An out-of-range value names the field, its line, the value and the allowed range.
    #[test]
    fn out_of_range_value_names_field_line_and_range() {
        let err = raise_with("lambda1 = 0.5", "lambda1 = 1.5").unwrap_err();
        let expected = ScenarioError::Invalid {
            field: "tether.lambda1".into(),
            line: Some(line_of_text("lambda1 = 0.5")),
            value: "1.5".into(),
            allowed: "(0, 1)".into(),
        };
        assert_eq!(err, expected);
        assert!(err.to_string().contains("`tether.lambda1` = 1.5"), "{err}");
    }

    /// l_max must stay below a tenth of the perigee radius, l_min below l_max, and the
    /// initial length inside the range.
    #[test]
    fn tether_lengths_are_checked_against_each_other_and_the_orbit() {
        let err = raise_with("length_max_m = 180_000.0", "length_max_m = 900_000.0").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, .. } if field == "tether.length_max_m"),
            "{err}"
        );
        let err = raise_with("length_min_m = 20_000.0", "length_min_m = 200_000.0").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, .. } if field == "tether.length_max_m"),
            "{err}"
        );
        let err = raise_with("length_m = 180_000.0", "length_m = 10_000.0").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, .. } if field == "tether.length_m"),
            "{err}"
        );
    }

    /// NaN is refused like any out-of-range value.
    #[test]
    fn nan_is_refused() {
        let err = raise_with("eccentricity = 0.024", "eccentricity = nan").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, value, .. } if field == "orbit.eccentricity" && value == "NaN"),
            "{err}"
        );
    }

    /// Wrong types and unknown keys are parse errors with the line.
    #[test]
    fn wrong_type_and_unknown_key_are_parse_errors_with_line() {
        let err = raise_with("lambda1 = 0.5", "lambda1 = \"half\"").unwrap_err();
        assert!(
            matches!(err, ScenarioError::Parse { line: Some(l), .. } if l == line_of_text("lambda1 = 0.5")),
            "{err}"
        );
        let err = raise_with("seed = 1", "seed = 1\ncolour = 3").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Parse { message, .. } if message.contains("colour")),
            "{err}"
        );
    }

    /// Timeline entries are checked one by one and named by index.
    #[test]
    fn telecommand_after_the_end_is_named_by_index() {
        let err = raise_with("at_s = 10.0", "at_s = 1.0e6").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, line: Some(_), .. } if field == "telecommand[0].at_s"),
            "{err}"
        );
    }

    /// A `reel-to` target is a length checked against the tether's range (4–10 km in
    /// `retrieval-energy`), not the ±100 of the other targets, and it is required.
    #[test]
    fn reel_to_target_is_a_length_in_the_tether_range() {
        let text = builtin_text("retrieval-energy").unwrap();
        let with = |from: &str, to: &str| {
            assert!(text.contains(from), "fixture line `{from}` missing");
            Scenario::from_toml(&text.replacen(from, to, 1))
        };
        assert!(with("target = 4000.0", "target = 9000.0").is_ok());
        let err = with("target = 4000.0", "target = 3000.0").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, allowed, .. } if field == "telecommand[0].target" && allowed == "[4000, 10000]"),
            "{err}"
        );
        let err = with("target = 4000.0\n", "").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { field, value, .. } if field == "telecommand[0].target" && value == "missing"),
            "{err}"
        );
    }

    /// An unknown built-in name says how to list them.
    #[test]
    fn unknown_builtin_points_to_the_listing() {
        let err = builtin("raise-everything").unwrap_err();
        assert!(err.to_string().contains("tether-sim scenarios"), "{err}");
    }
}
