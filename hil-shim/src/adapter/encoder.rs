//! Tether length and rate from the winch encoder count.
//!
//! Summary: [`Encoder::update`] turns the raw count of a quadrature counter, read once per
//! tick, into the controller's [`TetherReading`]: length
//! `l = length_at_zero_m + (count − zero_count) · metres_per_count` and rate
//! `dl/dt = (count − previous count) · metres_per_count / tick_s`.
//!
//! Algorithm: differences are taken in wrapping `i32` arithmetic, so a hardware counter
//! that wraps (a 32-bit counter, or a 16-bit one sign-extended) gives the right length and
//! rate across the wrap as long as one tick moves fewer than 2³¹ counts.
//!
//! Assumptions and limitations: the rate is a one-tick difference, quantized to
//! `metres_per_count / tick_s` (1 mm/s for 0.1 mm counts at 10 Hz); the controller's
//! estimator filters it. `f32` holds counts exactly up to 2²⁴ from the zero, beyond that
//! the length is rounded to the nearest representable `f32` (at most 2 counts' error
//! below 2²⁵ counts).
//!
//! [`Encoder::update`]: crate::adapter::Encoder::update
//! [`TetherReading`]: tether_controller::TetherReading

use tether_controller::TetherReading;

/// Encoder scale and reference; checked once by [`EncoderConfig::validate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderConfig {
    /// Tether paid out per count, m; finite, ≠ 0 (negative when counting down deploys).
    pub metres_per_count: f32,
    /// Count at which the length is `length_at_zero_m`.
    pub zero_count: i32,
    /// Length at `zero_count`, m; finite.
    pub length_at_zero_m: f32,
    /// Tick period (time between two `update` calls), s; finite, > 0.
    pub tick_s: f32,
}

/// A field of [`EncoderConfig`] that is out of range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EncoderConfigError {
    /// `metres_per_count` is zero or not finite.
    MetresPerCount,
    /// `length_at_zero_m` is not finite.
    LengthAtZero,
    /// `tick_s` is not finite and positive.
    TickPeriod,
}

impl core::fmt::Display for EncoderConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::MetresPerCount => "metres_per_count must be finite and non-zero",
            Self::LengthAtZero => "length_at_zero_m must be finite",
            Self::TickPeriod => "tick_s must be finite and > 0",
        })
    }
}

impl core::error::Error for EncoderConfigError {}

impl EncoderConfig {
    /// Checks every field; the first one out of range is named.
    pub fn validate(self) -> Result<Encoder, EncoderConfigError> {
        if !self.metres_per_count.is_finite() || self.metres_per_count == 0.0 {
            return Err(EncoderConfigError::MetresPerCount);
        }
        if !self.length_at_zero_m.is_finite() {
            return Err(EncoderConfigError::LengthAtZero);
        }
        if !(self.tick_s.is_finite() && self.tick_s > 0.0) {
            return Err(EncoderConfigError::TickPeriod);
        }
        Ok(Encoder {
            config: self,
            last_count: None,
        })
    }
}

/// Converts encoder counts into tether length and rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoder {
    config: EncoderConfig,
    last_count: Option<i32>,
}

impl Encoder {
    /// Takes this tick's count; the rate is zero on the first call (no previous count).
    pub fn update(&mut self, count: i32) -> TetherReading {
        let c = &self.config;
        let from_zero = count.wrapping_sub(c.zero_count) as f32;
        let moved = self.last_count.map_or(0, |last| count.wrapping_sub(last)) as f32;
        self.last_count = Some(count);
        TetherReading {
            length_m: c.length_at_zero_m + from_zero * c.metres_per_count,
            rate_m_s: moved * c.metres_per_count / c.tick_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encoder() -> Encoder {
        EncoderConfig {
            metres_per_count: 1e-3,
            zero_count: 1_000,
            length_at_zero_m: 10.0,
            tick_s: 0.1,
        }
        .validate()
        .unwrap()
    }

    /// 1 mm counts, 10 m at count 1000: 1500 counts is 10.5 m; 50 counts in 0.1 s is
    /// 0.5 m/s. Tolerance 1e-5 relative: a few f32 ulps of the products.
    #[test]
    fn length_and_rate_from_counts() {
        let mut encoder = encoder();
        let first = encoder.update(1_500);
        assert!((first.length_m - 10.5).abs() < 1e-4, "{first:?}");
        assert!(first.rate_m_s.abs() < 1e-9, "{first:?}");
        let second = encoder.update(1_550);
        assert!((second.length_m - 10.55).abs() < 1e-4, "{second:?}");
        assert!((second.rate_m_s - 0.5).abs() < 5e-6, "{second:?}");
        let back = encoder.update(1_530);
        assert!((back.rate_m_s + 0.2).abs() < 5e-6, "{back:?}");
    }

    /// A 32-bit counter wrapping from i32::MAX to i32::MIN moved +1 count, not −2³².
    #[test]
    fn counter_wrap_is_one_count() {
        let mut encoder = EncoderConfig {
            zero_count: i32::MAX - 10,
            ..encoder().config
        }
        .validate()
        .unwrap();
        encoder.update(i32::MAX);
        let wrapped = encoder.update(i32::MIN);
        assert!((wrapped.rate_m_s - 0.01).abs() < 1e-6, "{wrapped:?}");
        assert!((wrapped.length_m - 10.011).abs() < 1e-4, "{wrapped:?}");
    }

    #[test]
    fn invalid_fields_are_named() {
        let good = encoder().config;
        let zero_scale = EncoderConfig {
            metres_per_count: 0.0,
            ..good
        };
        assert_eq!(
            zero_scale.validate(),
            Err(EncoderConfigError::MetresPerCount)
        );
        let nan_length = EncoderConfig {
            length_at_zero_m: f32::NAN,
            ..good
        };
        assert_eq!(nan_length.validate(), Err(EncoderConfigError::LengthAtZero));
        let no_tick = EncoderConfig {
            tick_s: 0.0,
            ..good
        };
        assert_eq!(no_tick.validate(), Err(EncoderConfigError::TickPeriod));
    }
}
