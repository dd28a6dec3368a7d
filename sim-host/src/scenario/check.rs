//! Parsing and validation: every field against its allowed range, errors with the field's
//! dotted path, its line in the file and the range.

use super::{CommandKind, FaultKind, Maneuver, Scenario};
use std::fmt;
use std::ops::RangeInclusive;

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
pub(super) fn line_of(text: &str, offset: usize) -> usize {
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
