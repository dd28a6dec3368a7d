//! Mission configuration, validated once into the trusted [`ValidConfig`](crate::config::ValidConfig).
//!
//! Summary: [`Config`](crate::config::Config) is a plain struct, one field per physical parameter, each with its
//! unit, accepted range and default. The ranges are data: [`Config::range`](crate::config::Config::range) gives the
//! allowed [`Range`](crate::config::Range) of every numeric [`Field`](crate::config::Field) (some depend on other fields),
//! [`Config::value`](crate::config::Config::value) its value, and [`Config::check`](crate::config::Config::check) checks one field
//! against them. [`Config::validate`](crate::config::Config::validate) checks every field with exactly these and returns a
//! [`ValidConfig`](crate::config::ValidConfig) (with derived quantities such as the tick period in seconds) or a
//! [`ConfigError`](crate::config::ConfigError) naming the first offending field. A host that builds a configuration
//! from its own input (the simulator's scenario files) checks every field the same way,
//! so it refuses exactly what the controller refuses. The controller only accepts the
//! validated type, so no step ever re-checks the configuration.
//!
//! Defaults describe the paper's Fig. 9 case (tether 4–10 km, equal masses, LEO) with a
//! fast laboratory-class winch; a mission replaces them.

use core::fmt;

/// Valid configurations drawn from random words (property tests, fuzz targets).
#[cfg(any(test, feature = "generate"))]
mod generate;

/// What the controller does in safe mode (tension or spin rate over its limit).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SafeReaction {
    /// Stop the winch and keep the length.
    HoldLength,
    /// Deploy to `tether_max_m`: with h_s nearly conserved the spin rate falls as 1/l² and
    /// the tether tension as about 1/l³, so a longer tether is the relaxed state.
    DeployToMax,
}

/// Mission configuration. Every field: unit, accepted range, default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Normalized mass λ1 of end body 1 (λ2 = 1 − λ1). Range (0, 1). Default 0.5.
    pub lambda1: f32,
    /// Shortest tether length the winch may reach, m. Range ≥ 1 ([`TETHER_MIN_FLOOR_M`]).
    /// Default 4 000.
    pub tether_min_m: f32,
    /// Longest tether length, m. Range (`tether_min_m`, 0.1·(body radius + floor)), so the
    /// averaged force series stays inside its stated accuracy. Default 10 000.
    pub tether_max_m: f32,
    /// Winch rate limit |l̇|, m/s: the winch's rated reel speed. The limiter never
    /// commands a faster rate, so this protects the drum, the level-wind and the motor
    /// from overspeed; it also sets how fast a law can change the length (the transition
    /// times the laws check). Range [0.001, 10 000] ([`WINCH_LIMIT_MIN`],
    /// [`WINCH_LIMIT_MAX`]). Default 50.
    pub winch_rate_max_m_s: f32,
    /// Winch acceleration limit |l̈|, m/s²: the largest rate change the motor and drum
    /// take. The limiter changes the commanded rate by at most this × tick per tick and
    /// brakes before the length limits with it, so it bounds the motor torque and the
    /// tension transient a rate change adds (the end masses' λ1λ2·l̈ on top of the spin
    /// tension); the stall check allows one tick of it as motor response. Range
    /// [0.001, 10 000] ([`WINCH_LIMIT_MIN`], [`WINCH_LIMIT_MAX`]). Default 20.
    pub winch_accel_max_m_s2: f32,
    /// Tick period, µs. Range 1 000 ..= 10 000 000. Default 100 000 (10 Hz).
    pub tick_period_us: u32,
    /// Gravitational parameter μ of the central body, m³/s². Range > 0. Default
    /// 3.986 004 418e14 (Earth).
    pub mu_m3_s2: f64,
    /// Mean radius of the central body, m. Range > 0 (finite, like every `f32` field).
    /// Default 6 371 000.
    pub body_radius_m: f32,
    /// Lowest perigee altitude a law may fly to, m above `body_radius_m`. Range ≥ 0.
    /// Default 300 000.
    pub perigee_floor_altitude_m: f32,
    /// Largest tolerated spin rate |α̇|, rad/s: above it, safe mode (it protects the end
    /// masses and the tether from centrifugal overload). Range > 0. Default 1.0.
    pub spin_rate_max_rad_s: f32,
    /// Largest tolerated tether tension, N: above it, safe mode (it protects the tether
    /// and the winch from overload). Range > 0. Default 2 000.
    pub tension_max_n: f32,
    /// What safe mode does. Default [`SafeReaction::DeployToMax`].
    pub safe_reaction: SafeReaction,
    /// Ticks without an α measurement before α is stale. Range ≥ 1. Default 20 (2 s).
    pub alpha_timeout_ticks: u32,
    /// Ticks without a tether length reading before it is stale. Range ≥ 1. Default 10.
    pub length_timeout_ticks: u32,
    /// Ticks without a tension reading before it is ignored. Range ≥ 1. Default 10.
    pub tension_timeout_ticks: u32,
    /// Ticks after the last orbit update before the orbit is stale. Range ≥ 1.
    /// Default 2 592 000 (3 days at 10 Hz).
    pub orbit_timeout_ticks: u32,
    /// α–β tracker position gain (α), dimensionless. Range (0, 1). Default 0.2.
    pub alpha_gain: f32,
    /// α–β tracker rate gain (β), dimensionless. Range (0, 4 − 2·`alpha_gain`). Default 0.01.
    /// With ±σ measurement noise the steady rate error is
    /// σ/Δt·√(2β²/(α(4 − 2α − β))) (0.017·σ/Δt at the defaults).
    pub rate_gain: f32,
    /// Smallest |α̇|/|ḟ| for which the averaged model (and so every orbit law) is trusted,
    /// evaluated at the slowest spin (longest tether). Range ≥ 1. Default 20.
    pub averaging_ratio_min: f32,
    /// Largest length-transition time of the spin law as a fraction of a quarter spin
    /// (at the fastest spin, shortest tether). Range (0, 1]. Default 0.25.
    pub transition_fraction_max: f32,
    /// Smallest expected efficiency against instantaneous switching for which a
    /// bang-bang law is flown. Range (0, 1]. Default 0.5.
    pub efficiency_min: f32,
    /// Eccentricity below which the perigee laws (Table 4) and lowering the apsides are
    /// refused: ω and the switching points are ill-defined. Range [0, 0.5). Default 1e-3.
    pub eccentricity_min: f32,
    /// Largest tolerated |measured − planned| reel rate beyond one tick of acceleration
    /// (`winch_accel_max_m_s2` × tick period), m/s: motor lag and tachometer noise.
    /// Range > 0. Default 0.5.
    pub winch_tracking_tolerance_m_s: f32,
    /// Consecutive encoder readings the reel rate may stay outside that band before the
    /// winch is declared stalled or slipping (safe mode). Range 1 ..= 10 000. Default 5
    /// (0.5 s at 10 Hz).
    pub winch_tracking_ticks: u32,
    /// Distance from its target length within which a reel-to maneuver has arrived (once
    /// the planned rate is within one tick of acceleration of zero), m. Range > 0.
    /// Default 1.0.
    pub reel_tolerance_m: f32,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            lambda1: 0.5,
            tether_min_m: 4_000.0,
            tether_max_m: 10_000.0,
            winch_rate_max_m_s: 50.0,
            winch_accel_max_m_s2: 20.0,
            tick_period_us: 100_000,
            mu_m3_s2: 3.986_004_418e14,
            body_radius_m: 6_371_000.0,
            perigee_floor_altitude_m: 300_000.0,
            spin_rate_max_rad_s: 1.0,
            tension_max_n: 2_000.0,
            safe_reaction: SafeReaction::DeployToMax,
            alpha_timeout_ticks: 20,
            length_timeout_ticks: 10,
            tension_timeout_ticks: 10,
            orbit_timeout_ticks: 2_592_000,
            alpha_gain: 0.2,
            rate_gain: 0.01,
            averaging_ratio_min: 20.0,
            transition_fraction_max: 0.25,
            efficiency_min: 0.5,
            eccentricity_min: 1e-3,
            winch_tracking_tolerance_m_s: 0.5,
            winch_tracking_ticks: 5,
            reel_tolerance_m: 1.0,
        }
    }
}

/// What is wrong with a configuration field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Problem {
    /// The value is NaN or infinite.
    NotFinite,
    /// The value is outside the documented range.
    OutOfRange,
}

/// A configuration rejected by [`Config::validate`]: the field and the problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ConfigError {
    /// Name of the offending [`Config`] field.
    pub field: &'static str,
    /// What is wrong with it.
    pub problem: Problem,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.problem {
            Problem::NotFinite => "is not finite",
            Problem::OutOfRange => "is outside its documented range",
        };
        write!(f, "configuration field `{}` {}", self.field, what)
    }
}

impl core::error::Error for ConfigError {}

/// Upper bound of `winch_rate_max_m_s` (m/s) and of `winch_accel_max_m_s2` (m/s²).
///
/// Derived from the regime of the paper's Table 2, which assumes switching within a
/// fraction of a quarter spin: each full length change Δl must take at most
/// `transition_fraction_max` (default 0.25) of a quarter spin at the shortest tether, and
/// a change at rate v and acceleration a takes Δl/v + v/a. The paper's case is
/// l = 4–10 km (Δl = 6 km) with 0.011 to 0.031 rad/s at 10 km (Fig. 6), so h_s
/// conservation gives 0.069 to 0.19 rad/s at 4 km, a quarter spin of 22.8 to 8.1 s and
/// an allowed transition of 5.7 to 2.0 s. The slowest spin needs v = a = 2 000 (3 s + 1 s);
/// the fastest, 2.0 s, needs v = a = 6 000 (1 s + 1 s). 10 000 flies the fastest case
/// with a fifth to spare (0.6 s + 1 s) and is the simulator's own limit; an idealised
/// winch is a numerical experiment, a real one is slower by orders of magnitude (the
/// `realistic-winch` scenario: 3 m/s, 0.05 m/s²).
pub const WINCH_LIMIT_MAX: f32 = 10_000.0;

/// Smallest winch rate (m/s) and acceleration (m/s²) limit a configuration may give.
/// Below it the limiter's braking arithmetic in `f32` leaves normal numbers: a fuzzed
/// configuration with limits of 1e-19 m/s and 1.6e-38 m/s² (and a tether range of
/// 2.9e-38 to 3.5e-38 m) had a·Δt and the distances to the limits subnormal, and the
/// limiter overrode the acceleration limit on a plant that followed every command. No
/// winch that can fly a law is within orders of magnitude of it (`realistic-winch`:
/// 3 m/s, 0.05 m/s²).
pub const WINCH_LIMIT_MIN: f32 = 1e-3;

/// Shortest `tether_min_m` a configuration may give, m: below it the lengths, and their
/// differences near the limits, can leave normal `f32` numbers (see [`WINCH_LIMIT_MIN`]);
/// no tethered pair is shorter.
pub const TETHER_MIN_FLOOR_M: f32 = 1.0;

/// A numeric field of [`Config`] (every field but `safe_reaction`, which has no range).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Field {
    /// [`Config::lambda1`].
    Lambda1,
    /// [`Config::tether_min_m`].
    TetherMinM,
    /// [`Config::tether_max_m`].
    TetherMaxM,
    /// [`Config::winch_rate_max_m_s`].
    WinchRateMaxMS,
    /// [`Config::winch_accel_max_m_s2`].
    WinchAccelMaxMS2,
    /// [`Config::tick_period_us`].
    TickPeriodUs,
    /// [`Config::mu_m3_s2`].
    MuM3S2,
    /// [`Config::body_radius_m`].
    BodyRadiusM,
    /// [`Config::perigee_floor_altitude_m`].
    PerigeeFloorAltitudeM,
    /// [`Config::spin_rate_max_rad_s`].
    SpinRateMaxRadS,
    /// [`Config::tension_max_n`].
    TensionMaxN,
    /// [`Config::alpha_timeout_ticks`].
    AlphaTimeoutTicks,
    /// [`Config::length_timeout_ticks`].
    LengthTimeoutTicks,
    /// [`Config::tension_timeout_ticks`].
    TensionTimeoutTicks,
    /// [`Config::orbit_timeout_ticks`].
    OrbitTimeoutTicks,
    /// [`Config::alpha_gain`].
    AlphaGain,
    /// [`Config::rate_gain`].
    RateGain,
    /// [`Config::averaging_ratio_min`].
    AveragingRatioMin,
    /// [`Config::transition_fraction_max`].
    TransitionFractionMax,
    /// [`Config::efficiency_min`].
    EfficiencyMin,
    /// [`Config::eccentricity_min`].
    EccentricityMin,
    /// [`Config::winch_tracking_tolerance_m_s`].
    WinchTrackingToleranceMS,
    /// [`Config::winch_tracking_ticks`].
    WinchTrackingTicks,
    /// [`Config::reel_tolerance_m`].
    ReelToleranceM,
}

impl Field {
    /// Every numeric field, in declaration order (the order [`Config::validate`] checks).
    pub const ALL: [Self; 24] = [
        Self::Lambda1,
        Self::TetherMinM,
        Self::TetherMaxM,
        Self::WinchRateMaxMS,
        Self::WinchAccelMaxMS2,
        Self::TickPeriodUs,
        Self::MuM3S2,
        Self::BodyRadiusM,
        Self::PerigeeFloorAltitudeM,
        Self::SpinRateMaxRadS,
        Self::TensionMaxN,
        Self::AlphaTimeoutTicks,
        Self::LengthTimeoutTicks,
        Self::TensionTimeoutTicks,
        Self::OrbitTimeoutTicks,
        Self::AlphaGain,
        Self::RateGain,
        Self::AveragingRatioMin,
        Self::TransitionFractionMax,
        Self::EfficiencyMin,
        Self::EccentricityMin,
        Self::WinchTrackingToleranceMS,
        Self::WinchTrackingTicks,
        Self::ReelToleranceM,
    ];

    /// The field's name in [`Config`].
    pub const fn name(self) -> &'static str {
        match self {
            Self::Lambda1 => "lambda1",
            Self::TetherMinM => "tether_min_m",
            Self::TetherMaxM => "tether_max_m",
            Self::WinchRateMaxMS => "winch_rate_max_m_s",
            Self::WinchAccelMaxMS2 => "winch_accel_max_m_s2",
            Self::TickPeriodUs => "tick_period_us",
            Self::MuM3S2 => "mu_m3_s2",
            Self::BodyRadiusM => "body_radius_m",
            Self::PerigeeFloorAltitudeM => "perigee_floor_altitude_m",
            Self::SpinRateMaxRadS => "spin_rate_max_rad_s",
            Self::TensionMaxN => "tension_max_n",
            Self::AlphaTimeoutTicks => "alpha_timeout_ticks",
            Self::LengthTimeoutTicks => "length_timeout_ticks",
            Self::TensionTimeoutTicks => "tension_timeout_ticks",
            Self::OrbitTimeoutTicks => "orbit_timeout_ticks",
            Self::AlphaGain => "alpha_gain",
            Self::RateGain => "rate_gain",
            Self::AveragingRatioMin => "averaging_ratio_min",
            Self::TransitionFractionMax => "transition_fraction_max",
            Self::EfficiencyMin => "efficiency_min",
            Self::EccentricityMin => "eccentricity_min",
            Self::WinchTrackingToleranceMS => "winch_tracking_tolerance_m_s",
            Self::WinchTrackingTicks => "winch_tracking_ticks",
            Self::ReelToleranceM => "reel_tolerance_m",
        }
    }

    /// Whether the field is an integer (`u32`); the others are floating point.
    pub const fn is_integer(self) -> bool {
        matches!(
            self,
            Self::TickPeriodUs
                | Self::AlphaTimeoutTicks
                | Self::LengthTimeoutTicks
                | Self::TensionTimeoutTicks
                | Self::OrbitTimeoutTicks
                | Self::WinchTrackingTicks
        )
    }
}

/// An interval of allowed values; each bound is included or not. A NaN is in no range.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_included: bool,
    /// Upper bound.
    pub max: f64,
    /// Whether `max` itself is allowed.
    pub max_included: bool,
}

impl Range {
    /// [min, max].
    pub const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            min_included: true,
            max,
            max_included: true,
        }
    }

    /// (min, max).
    pub const fn open(min: f64, max: f64) -> Self {
        Self {
            min,
            min_included: false,
            max,
            max_included: false,
        }
    }

    /// (min, max].
    pub const fn left_open(min: f64, max: f64) -> Self {
        Self {
            min,
            min_included: false,
            max,
            max_included: true,
        }
    }

    /// [min, max).
    pub const fn right_open(min: f64, max: f64) -> Self {
        Self {
            min,
            min_included: true,
            max,
            max_included: false,
        }
    }

    /// (min, ∞): any finite value above `min`.
    pub const fn above(min: f64) -> Self {
        Self::open(min, f64::INFINITY)
    }

    /// [min, ∞): any finite value from `min` on.
    pub const fn at_least(min: f64) -> Self {
        Self::right_open(min, f64::INFINITY)
    }

    /// Whether `x` lies in the range (never for NaN, nor in a range with a NaN bound).
    ///
    /// Written with `<` alone (an included bound as "not beyond it"), after ruling NaN
    /// out by its bits: the M4F has no `f64` hardware, and each kind of soft-float
    /// comparison is its own routine, so this links `__aeabi_dcmplt` only, not also
    /// `dcmpge`, `dcmpgt` and `dcmple` (flight text 24 552 → 24 340 bytes, measured).
    pub fn contains(&self, x: f64) -> bool {
        let nan = |v: f64| v.to_bits() & !(1 << 63) > f64::INFINITY.to_bits();
        if nan(x) || nan(self.min) || nan(self.max) {
            return false;
        }
        let above_min = if self.min_included {
            !(x < self.min)
        } else {
            self.min < x
        };
        let below_max = if self.max_included {
            !(self.max < x)
        } else {
            x < self.max
        };
        above_min && below_max
    }
}

/// Writes a bound briefly: whole numbers below 1e16 in full, others with the shortest
/// digits of the `f32` they came from when they are one, in exponent form when very large
/// or very small.
fn write_number(f: &mut fmt::Formatter<'_>, x: f64) -> fmt::Result {
    if x.is_infinite() {
        return f.write_str(if x > 0.0 { "∞" } else { "-∞" });
    }
    if x.abs() < 1e16 && libm::trunc(x).to_bits() == x.to_bits() {
        return write!(f, "{x}");
    }
    let exponent_form = x != 0.0 && !(1e-4..1e7).contains(&x.abs());
    let narrow = x as f32;
    match (f64::from(narrow).to_bits() == x.to_bits(), exponent_form) {
        (true, true) => write!(f, "{narrow:e}"),
        (true, false) => write!(f, "{narrow}"),
        (false, true) => write!(f, "{x:e}"),
        (false, false) => write!(f, "{x}"),
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.min_included { "[" } else { "(" })?;
        write_number(f, self.min)?;
        f.write_str(", ")?;
        write_number(f, self.max)?;
        let open = !self.max_included || self.max.is_infinite();
        f.write_str(if open { ")" } else { "]" })
    }
}

/// A configuration checked by [`Config::validate`], with derived quantities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidConfig {
    config: Config,
    tick_s: f32,
    swing_transition_s: f32,
}

/// Any finite `f32` above `min` (an `f32` field has no other upper bound).
fn f32_above(min: f32) -> Range {
    Range::left_open(f64::from(min), f64::from(f32::MAX))
}

/// Any finite `f32` from `min` on.
fn f32_at_least(min: f32) -> Range {
    Range::closed(f64::from(min), f64::from(f32::MAX))
}

/// Any `u32` from `min` on.
fn u32_at_least(min: u32) -> Range {
    Range::closed(f64::from(min), f64::from(u32::MAX))
}

impl Config {
    /// The value of `field`, widened to `f64` (exactly: every `f32` and `u32` is an `f64`).
    pub fn value(&self, field: Field) -> f64 {
        let c = self;
        match field {
            Field::Lambda1 => f64::from(c.lambda1),
            Field::TetherMinM => f64::from(c.tether_min_m),
            Field::TetherMaxM => f64::from(c.tether_max_m),
            Field::WinchRateMaxMS => f64::from(c.winch_rate_max_m_s),
            Field::WinchAccelMaxMS2 => f64::from(c.winch_accel_max_m_s2),
            Field::TickPeriodUs => f64::from(c.tick_period_us),
            Field::MuM3S2 => c.mu_m3_s2,
            Field::BodyRadiusM => f64::from(c.body_radius_m),
            Field::PerigeeFloorAltitudeM => f64::from(c.perigee_floor_altitude_m),
            Field::SpinRateMaxRadS => f64::from(c.spin_rate_max_rad_s),
            Field::TensionMaxN => f64::from(c.tension_max_n),
            Field::AlphaTimeoutTicks => f64::from(c.alpha_timeout_ticks),
            Field::LengthTimeoutTicks => f64::from(c.length_timeout_ticks),
            Field::TensionTimeoutTicks => f64::from(c.tension_timeout_ticks),
            Field::OrbitTimeoutTicks => f64::from(c.orbit_timeout_ticks),
            Field::AlphaGain => f64::from(c.alpha_gain),
            Field::RateGain => f64::from(c.rate_gain),
            Field::AveragingRatioMin => f64::from(c.averaging_ratio_min),
            Field::TransitionFractionMax => f64::from(c.transition_fraction_max),
            Field::EfficiencyMin => f64::from(c.efficiency_min),
            Field::EccentricityMin => f64::from(c.eccentricity_min),
            Field::WinchTrackingToleranceMS => f64::from(c.winch_tracking_tolerance_m_s),
            Field::WinchTrackingTicks => f64::from(c.winch_tracking_ticks),
            Field::ReelToleranceM => f64::from(c.reel_tolerance_m),
        }
    }

    /// The allowed range of `field`, as its doc states it. Two ranges depend on other
    /// fields: `tether_max_m` on `tether_min_m`, `body_radius_m` and
    /// `perigee_floor_altitude_m`, and `rate_gain` on `alpha_gain` (their bounds are
    /// computed in `f32`, as the controller flies them).
    pub fn range(&self, field: Field) -> Range {
        let c = self;
        let winch = Range::closed(f64::from(WINCH_LIMIT_MIN), f64::from(WINCH_LIMIT_MAX));
        match field {
            Field::Lambda1 | Field::AlphaGain => Range::open(0.0, 1.0),
            Field::TetherMinM => f32_at_least(TETHER_MIN_FLOOR_M),
            Field::BodyRadiusM
            | Field::SpinRateMaxRadS
            | Field::TensionMaxN
            | Field::WinchTrackingToleranceMS
            | Field::ReelToleranceM => f32_above(0.0),
            Field::TetherMaxM => {
                let perigee_floor_radius = c.body_radius_m + c.perigee_floor_altitude_m;
                let longest = 0.1 * perigee_floor_radius;
                Range::left_open(f64::from(c.tether_min_m), f64::from(longest))
            }
            Field::WinchRateMaxMS | Field::WinchAccelMaxMS2 => winch,
            Field::TickPeriodUs => Range::closed(1_000.0, 10_000_000.0),
            Field::MuM3S2 => Range::open(0.0, 1e25),
            Field::PerigeeFloorAltitudeM => f32_at_least(0.0),
            Field::AlphaTimeoutTicks
            | Field::LengthTimeoutTicks
            | Field::TensionTimeoutTicks
            | Field::OrbitTimeoutTicks => u32_at_least(1),
            Field::RateGain => Range::open(0.0, f64::from(4.0 - 2.0 * c.alpha_gain)),
            Field::AveragingRatioMin => f32_at_least(1.0),
            Field::TransitionFractionMax | Field::EfficiencyMin => Range::left_open(0.0, 1.0),
            Field::EccentricityMin => Range::right_open(0.0, 0.5),
            Field::WinchTrackingTicks => Range::closed(1.0, 10_000.0),
        }
    }

    /// Checks one field against its range.
    ///
    /// # Errors
    /// [`Problem::NotFinite`] for NaN or ±∞, else [`Problem::OutOfRange`] outside
    /// [`Config::range`].
    pub fn check(&self, field: Field) -> Result<(), ConfigError> {
        let value = self.value(field);
        let problem = if !value.is_finite() {
            Problem::NotFinite
        } else if !self.range(field).contains(value) {
            Problem::OutOfRange
        } else {
            return Ok(());
        };
        Err(ConfigError {
            field: field.name(),
            problem,
        })
    }

    /// Checks every field against its documented range ([`Config::check`] over
    /// [`Field::ALL`]).
    ///
    /// # Errors
    /// The first field (in declaration order) that is non-finite or out of range.
    pub fn validate(self) -> Result<ValidConfig, ConfigError> {
        for field in Field::ALL {
            self.check(field)?;
        }
        let tick_s = self.tick_period_us as f32 * 1e-6;
        // Constant for a configuration, and a square root on the short-swing branch: the
        // laws read it every tick, so it is computed once here.
        let swing_transition_s = crate::kinematics::transition_time_s(
            self.tether_max_m - self.tether_min_m,
            self.winch_rate_max_m_s,
            self.winch_accel_max_m_s2,
        );
        Ok(ValidConfig {
            config: self,
            tick_s,
            swing_transition_s,
        })
    }
}

impl ValidConfig {
    /// The validated configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Tick period, s.
    pub fn tick_s(&self) -> f32 {
        self.tick_s
    }

    /// λ2 = 1 − λ1.
    pub fn lambda2(&self) -> f32 {
        1.0 - self.config.lambda1
    }

    /// μ in `f32`, m³/s².
    pub fn mu_f32(&self) -> f32 {
        self.config.mu_m3_s2 as f32
    }

    /// Full length swing l_max − l_min, m.
    pub fn swing_m(&self) -> f32 {
        self.config.tether_max_m - self.config.tether_min_m
    }

    /// Time of a full-swing transition l_min ↔ l_max at the winch's rate and
    /// acceleration limits, s ([`transition_time_s`](crate::kinematics::transition_time_s)
    /// of [`ValidConfig::swing_m`]).
    pub fn swing_transition_s(&self) -> f32 {
        self.swing_transition_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults are inside every documented range.
    #[test]
    fn default_validates() {
        let v = Config::default().validate();
        assert!(v.is_ok(), "{v:?}");
    }

    /// Each kind of bad value names its field.
    #[test]
    fn errors_name_the_field() {
        let c = Config {
            tether_max_m: 3_000.0,
            ..Config::default()
        };
        assert_eq!(
            c.validate(),
            Err(ConfigError {
                field: "tether_max_m",
                problem: Problem::OutOfRange
            })
        );
        let c = Config {
            lambda1: f32::NAN,
            ..Config::default()
        };
        assert_eq!(
            c.validate(),
            Err(ConfigError {
                field: "lambda1",
                problem: Problem::NotFinite
            })
        );
        for reel in [0.0, -1.0, f32::NAN] {
            let c = Config {
                reel_tolerance_m: reel,
                ..Config::default()
            };
            assert_eq!(
                c.validate().map(|_| ()).unwrap_err().field,
                "reel_tolerance_m"
            );
        }
        let c = Config {
            tick_period_us: 0,
            ..Config::default()
        };
        assert_eq!(
            c.validate().map(|_| ()).unwrap_err().field,
            "tick_period_us"
        );
        let c = Config {
            rate_gain: 3.7,
            ..Config::default()
        };
        assert_eq!(c.validate().map(|_| ()).unwrap_err().field, "rate_gain");
        let msg = format!("{}", c.validate().map(|_| ()).unwrap_err());
        assert!(msg.contains("rate_gain"), "{msg}");
    }

    /// The ranges as data: the documented bounds of a few fields, each bound's inclusion
    /// (a value on an excluded bound is refused, on an included one accepted), and the
    /// two ranges that depend on other fields.
    #[test]
    fn ranges_are_the_documented_ones() {
        let c = Config::default();
        let shown = |f: Field| format!("{}", c.range(f));
        assert_eq!(shown(Field::Lambda1), "(0, 1)");
        assert_eq!(shown(Field::WinchRateMaxMS), "[0.001, 10000]");
        assert_eq!(shown(Field::TetherMinM), "[1, 3.4028235e38]");
        assert_eq!(shown(Field::TickPeriodUs), "[1000, 10000000]");
        assert_eq!(shown(Field::MuM3S2), "(0, 1e25)");
        assert_eq!(shown(Field::TensionMaxN), "(0, 3.4028235e38]");
        assert_eq!(shown(Field::AlphaTimeoutTicks), "[1, 4294967295]");
        assert_eq!(shown(Field::EccentricityMin), "[0, 0.5)");
        // 0.1 × (6 371 km + 300 km) in f32, and 4 − 2 × 0.2.
        assert_eq!(shown(Field::TetherMaxM), "(4000, 667100]");
        assert_eq!(shown(Field::RateGain), "(0, 3.6)");
        // Each refusal names the field and says what is wrong with it.
        let with = |f: fn(&mut Config)| {
            let mut c = Config::default();
            f(&mut c);
            c.validate().map(|_| ()).map_err(|e| (e.field, e.problem))
        };
        let range = |field| Err((field, Problem::OutOfRange));
        assert!(with(|c| c.winch_rate_max_m_s = WINCH_LIMIT_MAX).is_ok());
        assert_eq!(
            with(|c| c.winch_rate_max_m_s = 10_001.0),
            range("winch_rate_max_m_s")
        );
        assert!(with(|c| c.winch_accel_max_m_s2 = WINCH_LIMIT_MAX).is_ok());
        // The floors that keep the limiter's arithmetic in normal f32 numbers (the
        // fuzzer's configuration: 1e-19 m/s, 1.6e-38 m/s², 2.9e-38 m).
        assert!(with(|c| c.winch_rate_max_m_s = WINCH_LIMIT_MIN).is_ok());
        assert!(with(|c| c.winch_accel_max_m_s2 = WINCH_LIMIT_MIN).is_ok());
        assert!(with(|c| c.tether_min_m = TETHER_MIN_FLOOR_M).is_ok());
        assert_eq!(
            with(|c| c.winch_rate_max_m_s = 1e-19),
            range("winch_rate_max_m_s")
        );
        assert_eq!(
            with(|c| c.winch_accel_max_m_s2 = WINCH_LIMIT_MIN.next_down()),
            range("winch_accel_max_m_s2")
        );
        assert_eq!(with(|c| c.tether_min_m = 2.9e-38), range("tether_min_m"));
        assert!(with(|c| c.eccentricity_min = 0.0).is_ok());
        assert_eq!(
            with(|c| c.eccentricity_min = 0.5),
            range("eccentricity_min")
        );
        assert_eq!(
            with(|c| c.tether_max_m = c.tether_min_m),
            range("tether_max_m")
        );
        assert!(with(|c| c.tether_max_m = 667_100.0).is_ok());
        assert_eq!(with(|c| c.tether_max_m = 667_100.1), range("tether_max_m"));
        assert_eq!(with(|c| c.mu_m3_s2 = 1e300), range("mu_m3_s2"));
        // 1e-300 in f32 is 0.
        assert_eq!(with(|c| c.lambda1 = 0.0), range("lambda1"));
        assert_eq!(
            with(|c| c.averaging_ratio_min = f32::INFINITY),
            Err(("averaging_ratio_min", Problem::NotFinite))
        );
    }

    /// `validate` is `check` over every field: for each field set out of its range (NaN
    /// for the floats, 0 for the integers) it names that field, and nothing else fails.
    #[test]
    fn validate_checks_every_field_with_its_range() {
        for field in Field::ALL {
            let mut c = Config::default();
            match field {
                Field::Lambda1 => c.lambda1 = f32::NAN,
                Field::TetherMinM => c.tether_min_m = f32::NAN,
                Field::TetherMaxM => c.tether_max_m = f32::NAN,
                Field::WinchRateMaxMS => c.winch_rate_max_m_s = f32::NAN,
                Field::WinchAccelMaxMS2 => c.winch_accel_max_m_s2 = f32::NAN,
                Field::TickPeriodUs => c.tick_period_us = 0,
                Field::MuM3S2 => c.mu_m3_s2 = f64::NAN,
                Field::BodyRadiusM => c.body_radius_m = f32::INFINITY,
                Field::PerigeeFloorAltitudeM => c.perigee_floor_altitude_m = -1.0,
                Field::SpinRateMaxRadS => c.spin_rate_max_rad_s = f32::NAN,
                Field::TensionMaxN => c.tension_max_n = f32::NAN,
                Field::AlphaTimeoutTicks => c.alpha_timeout_ticks = 0,
                Field::LengthTimeoutTicks => c.length_timeout_ticks = 0,
                Field::TensionTimeoutTicks => c.tension_timeout_ticks = 0,
                Field::OrbitTimeoutTicks => c.orbit_timeout_ticks = 0,
                Field::AlphaGain => c.alpha_gain = 1.0,
                Field::RateGain => c.rate_gain = f32::NAN,
                Field::AveragingRatioMin => c.averaging_ratio_min = f32::NAN,
                Field::TransitionFractionMax => c.transition_fraction_max = f32::NAN,
                Field::EfficiencyMin => c.efficiency_min = f32::NAN,
                Field::EccentricityMin => c.eccentricity_min = f32::NAN,
                Field::WinchTrackingToleranceMS => c.winch_tracking_tolerance_m_s = f32::NAN,
                Field::WinchTrackingTicks => c.winch_tracking_ticks = 0,
                Field::ReelToleranceM => c.reel_tolerance_m = f32::NAN,
            }
            let failing: std::vec::Vec<&str> = Field::ALL
                .iter()
                .filter(|f| c.check(**f).is_err())
                .map(|f| f.name())
                .collect();
            // A NaN shortest length also makes the longest one's range (NaN, …] empty.
            assert_eq!(failing.first(), Some(&field.name()), "{failing:?}");
            assert!(
                failing.len() == 1 || field == Field::TetherMinM,
                "{failing:?}"
            );
            assert_eq!(c.validate().unwrap_err().field, field.name());
        }
    }

    /// The winch bound flies the regime it is derived from: the paper's fastest Table 2
    /// spin (0.031 rad/s at 10 km, so 0.031 × 6.25 = 0.194 rad/s at 4 km) allows a 6 km
    /// change in a quarter of a quarter spin, 2.03 s; at v = a = 10 000 it takes
    /// 6 000/v + v/a = 1.6 s, and at the old bound of 1 000 it took 7 s.
    #[test]
    fn winch_bound_flies_the_table2_regime() {
        let transition = |v: f32, a: f32| 6_000.0 / v + v / a;
        let allowed = 0.25 * core::f32::consts::FRAC_PI_2 / (0.031 * 6.25);
        assert!((allowed - 2.027).abs() < 1e-3, "{allowed}");
        assert!(transition(WINCH_LIMIT_MAX, WINCH_LIMIT_MAX) < allowed);
        assert!(transition(1_000.0, 1_000.0) > allowed);
        // The slowest (0.011 rad/s at 10 km): 5.7 s, flown by a 2 km/s winch.
        let slowest = 0.25 * core::f32::consts::FRAC_PI_2 / (0.011 * 6.25);
        assert!(
            transition(2_000.0, 2_000.0) < slowest && slowest < 5.8,
            "{slowest}"
        );
    }
}
