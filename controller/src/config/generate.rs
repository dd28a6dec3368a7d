//! Valid configurations drawn from a stream of random words, for property tests and fuzz
//! targets (feature `generate`).
//!
//! Summary: [`Config::generate`] sets every numeric [`Field`] to a value inside its own
//! [`Config::range`] (the one table `validate` checks: no range is repeated here) and
//! `safe_reaction` to one of its two values, then validates. A field whose range
//! depends on others (`tether_max_m`, `rate_gain`) is drawn again once those are set;
//! when such a range is empty (a shortest tether longer than the body allows) the whole
//! draw starts again, so the result follows the draws' distribution restricted to the
//! valid configurations.
//!
//! Spread: half the configurations are wide, half near the defaults (one draw decides).
//! In a wide one, per field, one draw in eight gives the lowest value of the range, one
//! in eight the highest (an excluded bound's nearest representable neighbour), the
//! others a value uniform over the representable numbers between them: for a float that
//! is uniform in its bit pattern, so every binade from the smallest subnormal to
//! `f32::MAX` is as likely, and for an integer the bit length is uniform, so 1-tick
//! timeouts are as likely as `u32::MAX`. Near the defaults, every field is its default
//! value times a factor log-uniform in [1/100, 100] (rounded for an integer), drawn as
//! in a wide configuration when that falls outside the range: a mission-like scale
//! (tether kilometres long on a planet-sized body, a tick near 0.1 s), where a
//! millimetre or an acceleration step means something. A stream of zeros gives a wide
//! configuration with the lowest value of every field.

use super::{Config, ConfigError, Field, SafeReaction, ValidConfig};

/// How many times the whole draw starts again before giving up.
const ATTEMPTS: usize = 16;

/// The storage type of a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Width {
    U32,
    F32,
    F64,
}

const fn width(field: Field) -> Width {
    match field {
        Field::TickPeriodUs
        | Field::AlphaTimeoutTicks
        | Field::LengthTimeoutTicks
        | Field::TensionTimeoutTicks
        | Field::OrbitTimeoutTicks
        | Field::WinchTrackingTicks => Width::U32,
        Field::MuM3S2 => Width::F64,
        Field::Lambda1
        | Field::TetherMinM
        | Field::TetherMaxM
        | Field::WinchRateMaxMS
        | Field::WinchAccelMaxMS2
        | Field::BodyRadiusM
        | Field::PerigeeFloorAltitudeM
        | Field::SpinRateMaxRadS
        | Field::TensionMaxN
        | Field::AlphaGain
        | Field::RateGain
        | Field::AveragingRatioMin
        | Field::TransitionFractionMax
        | Field::EfficiencyMin
        | Field::EccentricityMin
        | Field::WinchTrackingToleranceMS
        | Field::ReelToleranceM => Width::F32,
    }
}

/// An `f32` mapped to a `u32` whose order is the numbers' order.
fn key32(x: f32) -> u32 {
    let b = x.to_bits();
    if b >> 31 == 1 { !b } else { b | 1 << 31 }
}

fn unkey32(k: u32) -> f32 {
    f32::from_bits(if k >> 31 == 1 { k & !(1 << 31) } else { !k })
}

/// An `f64` mapped to a `u64` whose order is the numbers' order.
fn key64(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | 1 << 63 }
}

fn unkey64(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// `lo + draw mod (hi − lo + 1)`, the whole `u64` range included.
fn within(lo: u64, hi: u64, draw: u64) -> u64 {
    match (hi - lo).checked_add(1) {
        Some(span) => lo + draw % span,
        None => lo.wrapping_add(draw),
    }
}

/// The pick of a draw between the lowest and highest allowed keys (module doc).
fn pick(lo: u64, hi: u64, draw: u64, spread: impl FnOnce(u64, u64, u64) -> u64) -> u64 {
    match draw % 8 {
        0 => lo,
        1 => hi,
        _ => spread(lo, hi, draw >> 3),
    }
}

/// Uniform in bit length, then uniform among the integers of that length.
fn log_spread(lo: u64, hi: u64, draw: u64) -> u64 {
    let bits = |x: u64| u64::from(u64::BITS - x.leading_zeros());
    let length = within(bits(lo), bits(hi), draw & 0x7f);
    let first = if length == 0 { 0 } else { 1 << (length - 1) };
    let last = (1u64 << length).wrapping_sub(1);
    within(first.max(lo), last.min(hi), draw >> 7)
}

/// The default of `field` times 100^(2u − 1), u uniform in [0, 1) from `draw`, in the
/// field's type; `None` outside `cfg.range(field)`.
fn near_default(cfg: &Config, field: Field, draw: u64) -> Option<f64> {
    let u = (draw >> 11) as f64 / (1u64 << 53) as f64;
    let x = Config::default().value(field) * libm::pow(100.0, 2.0 * u - 1.0);
    let x = match width(field) {
        Width::U32 => libm::round(x),
        Width::F32 => f64::from(x as f32),
        Width::F64 => x,
    };
    cfg.range(field).contains(x).then_some(x)
}

/// A value of `field` inside `cfg.range(field)` from `draw` (near the default when
/// `near`), `None` when the range holds no value of the field's type.
fn draw_value(cfg: &Config, field: Field, draw: u64, near: bool) -> Option<f64> {
    near.then(|| near_default(cfg, field, draw))
        .flatten()
        .or_else(|| wide(cfg, field, draw))
}

/// A value of `field` anywhere in `cfg.range(field)` from `draw` (module doc).
fn wide(cfg: &Config, field: Field, draw: u64) -> Option<f64> {
    let r = cfg.range(field);
    let inside = |x: f64| r.contains(x);
    match width(field) {
        Width::U32 => {
            let lo = libm::ceil(r.min).max(0.0);
            let lo = if inside(lo) { lo } else { lo + 1.0 };
            let hi = libm::floor(r.max).min(f64::from(u32::MAX));
            let hi = if inside(hi) { hi } else { hi - 1.0 };
            (inside(lo) && inside(hi) && lo <= hi)
                .then(|| pick(lo as u64, hi as u64, draw, log_spread) as f64)
        }
        Width::F32 => {
            let lo = r.min as f32;
            let lo = if inside(f64::from(lo)) {
                lo
            } else {
                lo.next_up()
            };
            let hi = (r.max as f32).min(f32::MAX);
            let hi = if inside(f64::from(hi)) {
                hi
            } else {
                hi.next_down()
            };
            let (klo, khi) = (u64::from(key32(lo)), u64::from(key32(hi)));
            let ok = inside(f64::from(lo)) && inside(f64::from(hi)) && klo <= khi;
            ok.then(|| f64::from(unkey32(pick(klo, khi, draw, within) as u32)))
        }
        Width::F64 => {
            let lo = if inside(r.min) {
                r.min
            } else {
                r.min.next_up()
            };
            let hi = r.max.min(f64::MAX);
            let hi = if inside(hi) { hi } else { hi.next_down() };
            let (klo, khi) = (key64(lo), key64(hi));
            let ok = inside(lo) && inside(hi) && klo <= khi;
            ok.then(|| unkey64(pick(klo, khi, draw, within)))
        }
    }
}

impl Config {
    /// Sets `field` to `value`, converted to the field's type (`as`: saturating for the
    /// integers, nearest for `f32`).
    pub fn set(&mut self, field: Field, value: f64) {
        let c = self;
        let single = value as f32;
        let integer = value as u32;
        match field {
            Field::Lambda1 => c.lambda1 = single,
            Field::TetherMinM => c.tether_min_m = single,
            Field::TetherMaxM => c.tether_max_m = single,
            Field::WinchRateMaxMS => c.winch_rate_max_m_s = single,
            Field::WinchAccelMaxMS2 => c.winch_accel_max_m_s2 = single,
            Field::TickPeriodUs => c.tick_period_us = integer,
            Field::MuM3S2 => c.mu_m3_s2 = value,
            Field::BodyRadiusM => c.body_radius_m = single,
            Field::PerigeeFloorAltitudeM => c.perigee_floor_altitude_m = single,
            Field::SpinRateMaxRadS => c.spin_rate_max_rad_s = single,
            Field::TensionMaxN => c.tension_max_n = single,
            Field::AlphaTimeoutTicks => c.alpha_timeout_ticks = integer,
            Field::LengthTimeoutTicks => c.length_timeout_ticks = integer,
            Field::TensionTimeoutTicks => c.tension_timeout_ticks = integer,
            Field::OrbitTimeoutTicks => c.orbit_timeout_ticks = integer,
            Field::AlphaGain => c.alpha_gain = single,
            Field::RateGain => c.rate_gain = single,
            Field::AveragingRatioMin => c.averaging_ratio_min = single,
            Field::TransitionFractionMax => c.transition_fraction_max = single,
            Field::EfficiencyMin => c.efficiency_min = single,
            Field::EccentricityMin => c.eccentricity_min = single,
            Field::WinchTrackingToleranceMS => c.winch_tracking_tolerance_m_s = single,
            Field::WinchTrackingTicks => c.winch_tracking_ticks = integer,
            Field::ReelToleranceM => c.reel_tolerance_m = single,
        }
    }

    /// A configuration that [`Config::validate`] accepts, every field drawn from `draw`
    /// (module doc: the spread and how dependent ranges are drawn).
    ///
    /// # Errors
    /// The validation error of the last attempt when 16 draws in a row gave a field an
    /// empty range (a stream of zeros or of equal words can).
    pub fn generate(mut draw: impl FnMut() -> u64) -> Result<ValidConfig, ConfigError> {
        let mut c = Config::default();
        for _ in 0..ATTEMPTS {
            let near = draw() % 2 == 1;
            c.safe_reaction = match draw() % 2 {
                0 => SafeReaction::HoldLength,
                _ => SafeReaction::DeployToMax,
            };
            let mut complete = true;
            // A field's range depends only on fields that do not depend on others, so
            // the second pass sets every dependent field inside its final range.
            for pass in 0..2 {
                for field in Field::ALL {
                    if pass == 1 && c.check(field).is_ok() {
                        continue;
                    }
                    match draw_value(&c, field, draw(), near) {
                        Some(v) => c.set(field, v),
                        // Set in the first pass, a dependent range may still be empty.
                        None => complete &= pass == 0,
                    }
                }
            }
            if complete && let Ok(valid) = c.validate() {
                return Ok(valid);
            }
        }
        c.validate()
    }
}

#[cfg(test)]
mod tests;
