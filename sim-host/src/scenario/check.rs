//! Parsing and validation: every value against its allowed range, all errors at once,
//! each with the key's dotted path, its line in the file, the value and the range.
//!
//! Three sources of ranges, one list of errors: the controller's own ranges for the
//! twenty-four numeric `Config` fields (`Config::range`, applied to the value the
//! controller gets, in `f32`), the plant's and the orbit's conditions, and the ranges of
//! the keys only the simulator reads (sensors, timeline, dispersions).

use super::{FaultKind, Scenario, SelectableMode, TelecommandKind, mapping};
use crate::Elements;
use std::fmt;
use tether_controller::{Field, Range};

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
    /// Values outside their allowed ranges or missing: every one found, in file order.
    Invalid(Vec<InvalidValue>),
    /// No built-in scenario has this name.
    UnknownBuiltin(String),
}

/// One value outside its allowed range, or missing.
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidValue {
    /// Dotted path of the key, e.g. `tether.length_max_m` or `telecommand[1].target`.
    pub field: String,
    /// 1-based line of the value in the file (of its table when it is missing), when it
    /// came from a file.
    pub line: Option<usize>,
    /// The value found; `None` when it is missing.
    pub value: Option<String>,
    /// What is allowed.
    pub allowed: String,
}

impl fmt::Display for InvalidValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        match &self.value {
            Some(value) => write!(
                f,
                "`{}` = {value} is out of range: allowed {}",
                self.field, self.allowed
            ),
            None => write!(f, "`{}` is missing: needs {}", self.field, self.allowed),
        }
    }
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
            Self::Invalid(found) => match found.as_slice() {
                [one] => write!(f, "{one}"),
                all => {
                    write!(f, "{} values are invalid:", all.len())?;
                    for one in all {
                        write!(f, "\n  {one}")?;
                    }
                    Ok(())
                }
            },
            Self::UnknownBuiltin(name) => write!(
                f,
                "no built-in scenario named `{name}` (`tether-sim scenarios` lists them)"
            ),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// A value briefly: in exponent form when very large or very small.
fn brief(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// One problem found: key, value (`None`: missing), what is allowed.
type Found = (String, Option<String>, String);

/// Collects every problem with its key.
#[derive(Default)]
struct Checks {
    found: Vec<Found>,
}

impl Checks {
    fn num(&mut self, field: impl Into<String>, value: f64, allowed: Range) {
        if !allowed.contains(value) {
            self.found
                .push((field.into(), Some(brief(value)), allowed.to_string()));
        }
    }

    fn int(&mut self, field: &str, value: u32, min: u32, max: u32) {
        if !(min..=max).contains(&value) {
            let range = format!("[{min}, {max}]");
            self.found
                .push((field.to_owned(), Some(value.to_string()), range));
        }
    }

    fn rule(&mut self, field: &str, value: f64, ok: bool, allowed: String) {
        if !ok {
            self.found
                .push((field.to_owned(), Some(brief(value)), allowed));
        }
    }

    fn missing(&mut self, field: String, needs: String) {
        self.found.push((field, None, needs));
    }
}

/// Largest tether length as a fraction of the initial perigee radius: the paper's models
/// assume l ≪ ρ.
pub const MAX_LENGTH_FRACTION: f64 = 0.1;

/// Largest apogee radius, in body radii. The plant integrates a two-body problem (the
/// body alone), which holds inside the body's sphere of influence: for Earth against the
/// Sun that is a·(m/M)^(2/5) = 9.2e8 m, 145 Earth radii; geostationary orbit is 6.6 and
/// the Moon 60. An orbit reaching farther is outside the model, and one of 1e120 m
/// would make every force vanish in `f64` and the integrator never finish.
pub const MAX_APOGEE_BODY_RADII: f64 = 100.0;

impl Scenario {
    /// Parses and validates a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] for malformed TOML, a wrong type or an unknown key;
    /// [`ScenarioError::Invalid`] with every value outside its range, each with its line.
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
    /// [`ScenarioError::Invalid`] with every value outside its range.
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
        if c.found.is_empty() {
            return Ok(());
        }
        let mut found: Vec<InvalidValue> = c
            .found
            .into_iter()
            .map(|(field, value, allowed)| InvalidValue {
                line: text.and_then(|text| {
                    line_of_field(text, &field).or_else(|| {
                        // A missing key: the line of its table.
                        value
                            .is_none()
                            .then(|| field.rsplit_once('.'))
                            .flatten()
                            .and_then(|(table, _)| line_of_field(text, table))
                    })
                }),
                field,
                value,
                allowed,
            })
            .collect();
        // File order; values the file does not write (defaults) last.
        found.sort_by_key(|v| v.line.unwrap_or(usize::MAX));
        Err(ScenarioError::Invalid(found))
    }

    fn check(&self, c: &mut Checks) {
        c.num("duration_s", self.duration_s, Range::left_open(0.0, 1.0e8));
        self.check_controller(c);
        self.check_orbit(c);
        self.check_tether(c);
        c.num("winch.lag_s", self.winch.lag_s, Range::closed(0.0, 100.0));
        self.check_sensors(c);
        self.check_timeline(c);
        let d = &self.dispersions;
        let sigma = Range::at_least(0.0);
        c.num("dispersions.spin_rate_rad_s", d.spin_rate_rad_s, sigma);
        c.num("dispersions.spin_angle_rad", d.spin_angle_rad, sigma);
        c.num("dispersions.true_anomaly_rad", d.true_anomaly_rad, sigma);
        c.num("dispersions.alpha_noise_rad", d.alpha_noise_rad, sigma);
        let fraction = Range::closed(0.0, 0.5);
        c.num(
            "dispersions.winch_rate_fraction",
            d.winch_rate_fraction,
            fraction,
        );
    }

    /// Every numeric field of the controller's configuration against the controller's
    /// own range, as the controller checks it (the value in `f32`); the error names the
    /// scenario key that sets it and shows the value as written.
    fn check_controller(&self, c: &mut Checks) {
        let config = mapping::controller_config(self);
        for field in Field::ALL {
            if config.check(field).is_ok() {
                continue;
            }
            let (key, written) = mapping::source(self, field);
            let range = config.range(field);
            let flown = config.value(field);
            let value = if range.contains(written) || written.is_finite() != flown.is_finite() {
                // In range as written, out of range in the controller's f32.
                format!(
                    "{} ({} in the controller's f32)",
                    brief(written),
                    brief(flown)
                )
            } else {
                brief(written)
            };
            c.found
                .push((key.to_owned(), Some(value), range.to_string()));
        }
    }

    /// The orbit: bound (e < 1), above the surface with the tether's reach, inside the
    /// two-body domain ([`MAX_APOGEE_BODY_RADII`]).
    fn check_orbit(&self, c: &mut Checks) {
        let angle = Range::closed(-std::f64::consts::TAU, std::f64::consts::TAU);
        let o = &self.orbit;
        let t = &self.tether;
        c.num(
            "orbit.eccentricity",
            o.eccentricity,
            Range::closed(0.0, 0.9),
        );
        // The lower end mass at perigee, the tether radial at its longest, stays above
        // the surface: h_p > max(λ1, λ2)·l_max.
        let reach = (t.lambda1.max(1.0 - t.lambda1) * t.length_max_m).max(0.0);
        let radius = self.body.radius_m;
        let e = o.eccentricity.clamp(0.0, 0.9);
        let highest = MAX_APOGEE_BODY_RADII * radius * (1.0 - e) / (1.0 + e) - radius;
        let (reach, highest) = if reach.is_finite() && highest.is_finite() {
            (reach, highest)
        } else {
            (0.0, f64::INFINITY)
        };
        // Compared as radii, as the plant compares them: an altitude that vanishes
        // against a huge radius leaves the mass center on the surface.
        let above = self.perigee_radius_m() - reach > radius;
        c.rule(
            "orbit.perigee_altitude_m",
            o.perigee_altitude_m,
            above && o.perigee_altitude_m <= highest,
            format!(
                "{} (the lower end mass above the surface at perigee with the tether at \
                 `tether.length_max_m`; the apogee within {MAX_APOGEE_BODY_RADII} body radii)",
                Range::left_open(reach, highest)
            ),
        );
        c.num(
            "orbit.argument_of_perigee_rad",
            o.argument_of_perigee_rad,
            angle,
        );
        c.num("orbit.true_anomaly_rad", o.true_anomaly_rad, angle);
    }

    /// The plant's conditions on the tether (the controller's are in
    /// [`Self::check_controller`]): l_max small against the initial perigee radius as the
    /// plant computes it, the initial length within the range, the spin and the mass.
    fn check_tether(&self, c: &mut Checks) {
        let t = &self.tether;
        c.num("tether.total_mass_kg", t.total_mass_kg, Range::above(0.0));
        let from_state =
            Elements::from_state(self.body.mu_m3_s2, &mapping::initial_state(self)).perigee_m;
        let perigee = if from_state.is_finite() {
            from_state
        } else {
            self.perigee_radius_m()
        };
        let longest = MAX_LENGTH_FRACTION * perigee;
        if longest.is_finite() && longest > 0.0 {
            c.rule(
                "tether.length_max_m",
                t.length_max_m,
                t.length_max_m <= longest,
                format!(
                    "at most {} (a tenth of the initial perigee radius: the models assume l ≪ ρ)",
                    brief(longest)
                ),
            );
        }
        c.num(
            "tether.length_m",
            t.length_m,
            Range::closed(t.length_min_m, t.length_max_m),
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
            Range::closed(-7.0, 7.0),
        );
    }

    fn check_sensors(&self, c: &mut Checks) {
        let s = &self.sensors;
        let pi = std::f64::consts::PI;
        c.num(
            "sensors.alpha_noise_rad",
            s.alpha_noise_rad,
            Range::closed(0.0, pi),
        );
        c.num(
            "sensors.alpha_bias_rad",
            s.alpha_bias_rad,
            Range::closed(-pi, pi),
        );
        c.int("sensors.alpha_latency_ticks", s.alpha_latency_ticks, 0, 100);
        let p = s.alpha_dropout_probability;
        c.num(
            "sensors.alpha_dropout_probability",
            p,
            Range::closed(0.0, 0.99),
        );
        c.num(
            "sensors.encoder_quantum_m",
            s.encoder_quantum_m,
            Range::closed(0.0, 100.0),
        );
        let period = s.orbit_update_period_s;
        c.num(
            "sensors.orbit_update_period_s",
            period,
            Range::closed(0.0, 1.0e7),
        );
        let error = s.orbit_position_error_m;
        c.num(
            "sensors.orbit_position_error_m",
            error,
            Range::closed(0.0, 1.0e5),
        );
        let error = s.orbit_velocity_error_m_s;
        let allowed = Range::closed(0.0, 100.0);
        c.num("sensors.orbit_velocity_error_m_s", error, allowed);
    }

    fn check_timeline(&self, c: &mut Checks) {
        let within_run = Range::closed(0.0, self.duration_s);
        for (i, tc) in self.telecommands.iter().enumerate() {
            c.num(format!("telecommand[{i}].at_s"), tc.at_s, within_run);
            if tc.command == TelecommandKind::Select && tc.mode.is_none() {
                c.missing(
                    format!("telecommand[{i}].mode"),
                    "a mode name for `select`".to_owned(),
                );
            }
            let field = format!("telecommand[{i}].target");
            let selected = (tc.command == TelecommandKind::Select)
                .then_some(tc.mode)
                .flatten();
            match (target_of(selected), tc.target) {
                (Some(needs), None) => c.missing(field, needs.to_owned()),
                (Some(_), Some(target)) => {
                    let allowed = if selected == Some(SelectableMode::ReelTo) {
                        Range::closed(self.tether.length_min_m, self.tether.length_max_m)
                    } else {
                        Range::closed(-100.0, 100.0)
                    };
                    c.num(field, target, allowed);
                }
                (None, Some(target)) => c.rule(
                    &field,
                    target,
                    false,
                    "no target: this telecommand takes none".to_owned(),
                ),
                (None, None) => {}
            }
        }
        for (i, fault) in self.faults.iter().enumerate() {
            c.num(format!("fault[{i}].at_s"), fault.at_s, within_run);
            c.num(
                format!("fault[{i}].duration_s"),
                fault.duration_s,
                Range::at_least(0.0),
            );
            let magnitude = match fault.kind {
                FaultKind::WinchSlip => Range::closed(0.0, 1.0),
                FaultKind::EncoderLate | FaultKind::TensionLate => {
                    Range::closed(1.0, f64::from(MAX_LATE_TICKS))
                }
                _ => Range::at_least(0.0),
            };
            c.num(format!("fault[{i}].magnitude"), fault.magnitude, magnitude);
        }
    }
}

/// Most ticks an `encoder-late` or `tension-late` fault delays the readings (the sensor
/// model keeps that many readings).
pub const MAX_LATE_TICKS: u32 = 1_000;

/// What the target of a selected mode is, for the modes that take one (`None` for the
/// others and for no mode at all).
fn target_of(mode: Option<SelectableMode>) -> Option<&'static str> {
    match mode? {
        SelectableMode::SpinUp | SelectableMode::SpinDown => {
            Some("a target spin rate (referred to l_max), rad/s, in [-100, 100]")
        }
        SelectableMode::HoldApsides => Some("a target F_r, m/s², in [-100, 100]"),
        SelectableMode::FrozenOrbit => Some("a target amplitude A, m/s², in [-100, 100]"),
        SelectableMode::ReelTo => Some("a target length, m, within the tether's range"),
        SelectableMode::Idle
        | SelectableMode::Hold
        | SelectableMode::RaiseApsides
        | SelectableMode::LowerApsides
        | SelectableMode::AdvancePerigee
        | SelectableMode::RegressPerigee => None,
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
