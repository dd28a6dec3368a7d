//! Physical parameters of the plant, checked once into a trusted type.
//!
//! [`PlantParams`] is the plain, user-facing description (central body and mass split);
//! [`PlantParams::validate`] turns it into [`ValidParams`], which every model in this
//! crate takes, so the dynamics never see a NaN or a mass fraction outside (0, 1).
//! The tether-length range and the initial state are checked against these parameters
//! when a [`crate::Plant`] is built ([`crate::Plant::new`]).

use core::fmt;

/// Earth's gravitational parameter GM, m³/s² (EGM2008 / WGS-84 value).
pub const EARTH_MU_M3_S2: f64 = 3.986_004_418e14;
/// Earth's equatorial radius, m (WGS-84).
pub const EARTH_RADIUS_M: f64 = 6_378_137.0;

/// Mass split and central body, as given by a user.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantParams {
    /// Normalized mass λ1 = m1 / (m1 + m2) of end mass 1, in (0, 1). Default 0.5.
    /// λ2 = 1 − λ1.
    pub lambda1: f64,
    /// Gravitational parameter μ of the central body, m³/s², > 0. Default: Earth.
    pub mu_m3_s2: f64,
    /// Radius of the central body, m, > 0: an end mass below it has hit the surface.
    /// Default: Earth's equatorial radius.
    pub body_radius_m: f64,
    /// Largest tether length allowed, as a fraction of the initial perigee radius of the
    /// mass center, in (0, 1). Default 0.1: the paper's models assume l ≪ ρ.
    pub max_length_fraction: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            lambda1: 0.5,
            mu_m3_s2: EARTH_MU_M3_S2,
            body_radius_m: EARTH_RADIUS_M,
            max_length_fraction: 0.1,
        }
    }
}

/// The parameter an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// [`PlantParams::lambda1`].
    Lambda1,
    /// [`PlantParams::mu_m3_s2`].
    Mu,
    /// [`PlantParams::body_radius_m`].
    BodyRadius,
    /// [`PlantParams::max_length_fraction`].
    MaxLengthFraction,
    /// Shortest tether length of a length profile or winch, m.
    LengthMin,
    /// Longest tether length of a length profile or winch, m.
    LengthMax,
    /// Tether length at the initial time, m.
    Length,
    /// A winch rate or acceleration limit.
    WinchLimit,
    /// A component of the initial state (named by the `&str`).
    State(&'static str),
    /// A tolerance or time setting of the integrator.
    Integrator(&'static str),
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Lambda1 => f.write_str("lambda1"),
            Self::Mu => f.write_str("mu_m3_s2"),
            Self::BodyRadius => f.write_str("body_radius_m"),
            Self::MaxLengthFraction => f.write_str("max_length_fraction"),
            Self::LengthMin => f.write_str("length_min_m"),
            Self::LengthMax => f.write_str("length_max_m"),
            Self::Length => f.write_str("length_m"),
            Self::WinchLimit => f.write_str("winch limit"),
            Self::State(name) => write!(f, "state.{name}"),
            Self::Integrator(name) => write!(f, "integrator.{name}"),
        }
    }
}

/// What is wrong with a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Problem {
    /// NaN or infinite.
    NotFinite,
    /// Not strictly positive.
    NotPositive,
    /// Outside the open interval (0, 1).
    NotAFraction,
    /// Shortest length above the longest one (the other bound, m).
    AboveMax(f64),
    /// Longer than the allowed fraction of the perigee radius (the limit, m).
    NotSmallAgainstPerigee(f64),
    /// Radius at or below the central body's radius (the body radius, m).
    BelowSurface(f64),
    /// Outside the allowed length range (the range, m).
    OutsideRange(f64, f64),
    /// The equations of motion are not finite at the start state (the field names the
    /// derivative): a value so extreme that `f64` arithmetic overflows.
    EquationsNotFinite,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => f.write_str("must be finite"),
            Self::NotPositive => f.write_str("must be > 0"),
            Self::NotAFraction => f.write_str("must lie in (0, 1)"),
            Self::AboveMax(max) => write!(f, "must not exceed length_max_m = {max} m"),
            Self::NotSmallAgainstPerigee(limit) => write!(
                f,
                "must be small against the perigee radius (at most {limit} m)"
            ),
            Self::BelowSurface(radius) => {
                write!(f, "must be above the body's radius {radius} m")
            }
            Self::OutsideRange(min, max) => write!(f, "must lie in [{min}, {max}] m"),
            Self::EquationsNotFinite => f.write_str(
                "the equations of motion are not finite at this start (a state or parameter too extreme for f64)",
            ),
        }
    }
}

/// A parameter that makes no physical sense, with its field and value.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {problem}")]
pub struct ParamError {
    /// The offending parameter.
    pub field: Field,
    /// Its value.
    pub value: f64,
    /// Why it is refused.
    pub problem: Problem,
}

impl ParamError {
    /// Error about `field` having `value`.
    pub const fn new(field: Field, value: f64, problem: Problem) -> Self {
        Self {
            field,
            value,
            problem,
        }
    }
}

/// Refuses NaN and ±∞.
pub(crate) fn finite(field: Field, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::new(field, value, Problem::NotFinite))
    }
}

/// Refuses non-finite and non-positive values.
pub(crate) fn positive(field: Field, value: f64) -> Result<f64, ParamError> {
    if finite(field, value)? > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::new(field, value, Problem::NotPositive))
    }
}

/// Refuses values outside the open interval (0, 1).
fn fraction(field: Field, value: f64) -> Result<f64, ParamError> {
    if finite(field, value)? > 0.0 && value < 1.0 {
        Ok(value)
    } else {
        Err(ParamError::new(field, value, Problem::NotAFraction))
    }
}

impl PlantParams {
    /// Checks every field: λ1 and the length fraction in (0, 1), μ and the radius > 0,
    /// nothing NaN or infinite.
    pub fn validate(&self) -> Result<ValidParams, ParamError> {
        Ok(ValidParams {
            lambda1: fraction(Field::Lambda1, self.lambda1)?,
            mu: positive(Field::Mu, self.mu_m3_s2)?,
            body_radius: positive(Field::BodyRadius, self.body_radius_m)?,
            max_length_fraction: fraction(Field::MaxLengthFraction, self.max_length_fraction)?,
        })
    }
}

/// Checked plant parameters (see [`PlantParams`] for units and ranges).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidParams {
    lambda1: f64,
    mu: f64,
    body_radius: f64,
    max_length_fraction: f64,
}

impl ValidParams {
    /// Earth, equal end masses.
    pub fn earth() -> Self {
        Self {
            lambda1: 0.5,
            mu: EARTH_MU_M3_S2,
            body_radius: EARTH_RADIUS_M,
            max_length_fraction: 0.1,
        }
    }

    /// λ1, normalized mass of end mass 1.
    pub const fn lambda1(&self) -> f64 {
        self.lambda1
    }

    /// λ2 = 1 − λ1, normalized mass of end mass 2.
    pub fn lambda2(&self) -> f64 {
        1.0 - self.lambda1
    }

    /// λ1 λ2, the reduced mass of the pair per unit total mass.
    pub fn reduced_mass(&self) -> f64 {
        self.lambda1 * self.lambda2()
    }

    /// Gravitational parameter μ, m³/s².
    pub const fn mu_m3_s2(&self) -> f64 {
        self.mu
    }

    /// Radius of the central body, m.
    pub const fn body_radius_m(&self) -> f64 {
        self.body_radius
    }

    /// Largest tether length as a fraction of the initial perigee radius.
    pub const fn max_length_fraction(&self) -> f64 {
        self.max_length_fraction
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_earth_and_valid() {
        let p = PlantParams::default().validate().unwrap();
        assert_eq!(p, ValidParams::earth());
        assert!((p.lambda2() - 0.5).abs() < 1e-15);
    }

    #[test]
    fn lambda_outside_unit_interval_is_refused_with_field_and_value() {
        for bad in [0.0, 1.0, -0.2, 1.5, f64::NAN] {
            let e = PlantParams {
                lambda1: bad,
                ..PlantParams::default()
            }
            .validate()
            .unwrap_err();
            assert_eq!(e.field, Field::Lambda1);
            assert!(e.to_string().starts_with("lambda1 = "), "{e}");
        }
    }

    #[test]
    fn nan_mu_and_negative_radius_are_refused() {
        let e = PlantParams {
            mu_m3_s2: f64::NAN,
            ..PlantParams::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!((e.field, e.problem), (Field::Mu, Problem::NotFinite));
        let e = PlantParams {
            body_radius_m: -1.0,
            ..PlantParams::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.to_string(), "body_radius_m = -1: must be > 0");
    }
}
