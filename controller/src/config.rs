//! Mission configuration, validated once into the trusted [`ValidConfig`](crate::config::ValidConfig).
//!
//! Summary: [`Config`](crate::config::Config) is a plain struct, one field per physical parameter, each with its
//! unit, accepted range and default. [`Config::validate`](crate::config::Config::validate) checks every field once and
//! returns a [`ValidConfig`](crate::config::ValidConfig) (with derived quantities such as the tick period in seconds)
//! or a [`ConfigError`](crate::config::ConfigError) naming the offending field. The controller only accepts the
//! validated type, so no step ever re-checks the configuration.
//!
//! Defaults describe the paper's Fig. 9 case (tether 4–10 km, equal masses, LEO) with a
//! fast laboratory-class winch; a mission replaces them.

use core::fmt;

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
    /// Shortest tether length the winch may reach, m. Range > 0. Default 4 000.
    pub tether_min_m: f32,
    /// Longest tether length, m. Range (`tether_min_m`, 0.1·(body radius + floor)), so the
    /// averaged force series stays inside its stated accuracy. Default 10 000.
    pub tether_max_m: f32,
    /// Winch rate limit, m/s. Range (0, 1 000]. Default 50.
    pub winch_rate_max_m_s: f32,
    /// Winch acceleration limit, m/s². Range (0, 1 000]. Default 20.
    pub winch_accel_max_m_s2: f32,
    /// Tick period, µs. Range 1 000 ..= 10 000 000. Default 100 000 (10 Hz).
    pub tick_period_us: u32,
    /// Gravitational parameter μ of the central body, m³/s². Range > 0. Default
    /// 3.986 004 418e14 (Earth).
    pub mu_m3_s2: f64,
    /// Mean radius of the central body, m. Range > 0. Default 6 371 000.
    pub body_radius_m: f32,
    /// Lowest perigee altitude a law may fly to, m above `body_radius_m`. Range ≥ 0.
    /// Default 300 000.
    pub perigee_floor_altitude_m: f32,
    /// Largest tolerated spin rate |α̇|, rad/s. Range > 0. Default 1.0.
    pub spin_rate_max_rad_s: f32,
    /// Largest tolerated tether tension, N. Range > 0. Default 2 000.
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

/// A configuration checked by [`Config::validate`], with derived quantities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidConfig {
    config: Config,
    tick_s: f32,
}

fn check(field: &'static str, value: f32, ok: bool) -> Result<(), ConfigError> {
    if !value.is_finite() {
        Err(ConfigError {
            field,
            problem: Problem::NotFinite,
        })
    } else if !ok {
        Err(ConfigError {
            field,
            problem: Problem::OutOfRange,
        })
    } else {
        Ok(())
    }
}

impl Config {
    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// The first field (in declaration order) that is non-finite or out of range.
    pub fn validate(self) -> Result<ValidConfig, ConfigError> {
        let c = &self;
        check("lambda1", c.lambda1, c.lambda1 > 0.0 && c.lambda1 < 1.0)?;
        check("tether_min_m", c.tether_min_m, c.tether_min_m > 0.0)?;
        let perigee_floor_radius = c.body_radius_m + c.perigee_floor_altitude_m;
        check(
            "tether_max_m",
            c.tether_max_m,
            c.tether_max_m > c.tether_min_m && c.tether_max_m <= 0.1 * perigee_floor_radius,
        )?;
        let rate = c.winch_rate_max_m_s;
        check("winch_rate_max_m_s", rate, rate > 0.0 && rate <= 1_000.0)?;
        let accel = c.winch_accel_max_m_s2;
        check(
            "winch_accel_max_m_s2",
            accel,
            accel > 0.0 && accel <= 1_000.0,
        )?;
        let tick = c.tick_period_us;
        check("tick_period_us", 0.0, (1_000..=10_000_000).contains(&tick))?;
        let mu_ok = c.mu_m3_s2.is_finite() && c.mu_m3_s2 > 0.0 && c.mu_m3_s2 < 1e25;
        check("mu_m3_s2", 0.0, mu_ok)?;
        check("body_radius_m", c.body_radius_m, c.body_radius_m > 0.0)?;
        let floor = c.perigee_floor_altitude_m;
        check("perigee_floor_altitude_m", floor, floor >= 0.0)?;
        let spin = c.spin_rate_max_rad_s;
        check("spin_rate_max_rad_s", spin, spin > 0.0)?;
        check("tension_max_n", c.tension_max_n, c.tension_max_n > 0.0)?;
        check("alpha_timeout_ticks", 0.0, c.alpha_timeout_ticks >= 1)?;
        check("length_timeout_ticks", 0.0, c.length_timeout_ticks >= 1)?;
        check("tension_timeout_ticks", 0.0, c.tension_timeout_ticks >= 1)?;
        check("orbit_timeout_ticks", 0.0, c.orbit_timeout_ticks >= 1)?;
        let g = c.alpha_gain;
        check("alpha_gain", g, g > 0.0 && g < 1.0)?;
        let h = c.rate_gain;
        check("rate_gain", h, h > 0.0 && h < 4.0 - 2.0 * g)?;
        let ratio = c.averaging_ratio_min;
        check("averaging_ratio_min", ratio, ratio >= 1.0)?;
        let frac = c.transition_fraction_max;
        check("transition_fraction_max", frac, frac > 0.0 && frac <= 1.0)?;
        let eff = c.efficiency_min;
        check("efficiency_min", eff, eff > 0.0 && eff <= 1.0)?;
        let ecc = c.eccentricity_min;
        check("eccentricity_min", ecc, (0.0..0.5).contains(&ecc))?;
        let tol = c.winch_tracking_tolerance_m_s;
        check("winch_tracking_tolerance_m_s", tol, tol > 0.0)?;
        let strikes = c.winch_tracking_ticks;
        check("winch_tracking_ticks", 0.0, (1..=10_000).contains(&strikes))?;
        let reel = c.reel_tolerance_m;
        check("reel_tolerance_m", reel, reel > 0.0)?;
        let tick_s = tick as f32 * 1e-6;
        Ok(ValidConfig {
            config: self,
            tick_s,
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

    /// Tick period, s, in `f64` (for phase increments computed once per orbit update).
    pub fn tick_s_f64(&self) -> f64 {
        f64::from(self.config.tick_period_us) * 1e-6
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
}
