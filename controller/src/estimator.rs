//! Estimates the controller acts on: spin angle α and rate α̇, tether length, orbit.
//!
//! Summary: an α–β tracker follows the measured tether azimuth through noise and
//! dropouts; the winch encoder gives l and l̇; the orbit comes from [`crate::kepler`].
//! Every estimate carries its freshness so the safety checks can react to stale data.
//!
//! I/O: in, the sensor part of [`Inputs`](crate::input::Inputs); out, [`SpinEstimate`](crate::estimator::SpinEstimate) and [`TetherEstimate`](crate::estimator::TetherEstimate).
//!
//! Algorithm (α–β tracker on a wrapped angle): the angle is an integer phase, 2³² units
//! per turn, so wrap-around is exact (`u32` wrapping arithmetic) and no `f32` angle ever
//! grows. Each tick: predict α⁻ = α + α̇·Δt and α̇⁻ = α̇·(1 − 2(l̇/l)·Δt), the feed-forward
//! of a length change (h_s = λ₁λ₂l²(φ̇ + α̇) is conserved by the tension, so for a fast
//! spin α̇ ∝ 1/l² and dα̇/dt = −2α̇·l̇/l); if a fresh finite measurement z arrived,
//! the residual r = wrap_[−π,π)(z − α⁻) updates α = α⁻ + g_α·r and α̇ = α̇ + g_β·r/Δt.
//! Without a measurement it coasts on α̇. The gains (g_α, g_β) are the configuration's
//! `alpha_gain`, `rate_gain` (stable for 0 < g_α < 1, 0 < g_β < 4 − 2g_α). The first
//! two measurements initialise α and a finite-difference α̇; until
//! [`SETTLE_MEASUREMENTS`](crate::estimator::SETTLE_MEASUREMENTS) have been taken the
//! estimate is [`Freshness::Settling`](crate::estimator::Freshness::Settling) (measured,
//! not yet converged: not a fault, but no law that uses α or α̇ flies on it), then
//! fresh.
//!
//! Assumptions and limitations: between length changes α̇ is nearly constant over a few
//! ticks (the gravity-gradient torque modulates it at 2α by a relative ~3(ḟ/α̇)²); the
//! feed-forward neglects φ̇ against α̇. The per-tick rotation must stay below π
//! (|α̇|·Δt < π).
//!
//! Parameters: `alpha_gain`, `rate_gain`, `alpha_timeout_ticks`,
//! `length_timeout_ticks`, `tension_timeout_ticks`.

use core::f32::consts::TAU;

use crate::config::ValidConfig;
use crate::input::{Inputs, Reading};
use crate::time::Tick;

/// Measurements before the spin estimate counts as fresh: the first two initialise α and
/// a raw finite-difference α̇ (noise/Δt: ±0.2 rad/s for ±0.02 rad at 10 Hz, enough to
/// trip the spin-rate limit); the α–β filter needs ~1/√β ticks to average it down.
pub const SETTLE_MEASUREMENTS: u8 = 20;

/// Integer phase units per turn for α, as f32.
const ALPHA_UNITS: f32 = 4_294_967_296.0;

/// Whether an estimate can be acted on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Freshness {
    /// Updated within its timeout.
    Fresh,
    /// Updated within its timeout, but the filter has not converged yet (the α tracker's
    /// first [`SETTLE_MEASUREMENTS`] measurements after boot or after a gap): the sensor
    /// works, the value is not yet fit to act on. Only the spin estimate settles.
    Settling,
    /// Not updated within its timeout (or never).
    Stale,
}

/// The spin estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpinEstimate {
    /// Tether azimuth α, rad in [0, 2π).
    pub alpha_rad: f32,
    /// Spin rate α̇, rad/s (sign gives the spin direction).
    pub rate_rad_s: f32,
    /// Whether α was measured recently enough.
    pub freshness: Freshness,
}

/// The tether estimate (what the encoder last said; the winch limiter acts on its own
/// length, the reading of the tick brought forward, `winch.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TetherEstimate {
    /// Length l, m (last valid reading).
    pub length_m: f32,
    /// Rate l̇, m/s (last valid reading).
    pub rate_m_s: f32,
    /// Whether the encoder reading is recent enough.
    pub freshness: Freshness,
}

/// α–β tracker of the spin angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpinTracker {
    // pub(crate): saved and restored by the controller's snapshot (`controller/snapshot.rs`).
    pub(crate) phase: u32,
    pub(crate) rate_rad_s: f32,
    pub(crate) measurements: u8,
    pub(crate) last_seen: Option<Tick>,
}

fn to_units(rad: f32) -> u32 {
    let turns = crate::math::wrap_two_pi(rad) / TAU;
    // `as` saturates; turns < 1.
    (turns * ALPHA_UNITS) as u64 as u32
}

fn to_rad(units: u32) -> f32 {
    (units >> 8) as f32 * (TAU / 16_777_216.0)
}

fn units_signed_rad(units: i32) -> f32 {
    units as f32 * (TAU / ALPHA_UNITS)
}

impl SpinTracker {
    /// A tracker that has seen nothing yet.
    pub const fn new() -> Self {
        Self {
            phase: 0,
            rate_rad_s: 0.0,
            measurements: 0,
            last_seen: None,
        }
    }

    /// One tick: predict (with the relative length rate `length_rate_per_s` = l̇/l, 1/s,
    /// ignored unless finite), then correct with `measurement` if present, finite and
    /// fresh.
    pub fn update(
        &mut self,
        now: Tick,
        measurement: Option<Reading<f32>>,
        length_rate_per_s: f32,
        cfg: &ValidConfig,
    ) {
        let dt = cfg.tick_s();
        let c = cfg.config();
        let advance = self.rate_rad_s * dt / TAU * ALPHA_UNITS;
        let advance = if advance.is_finite() {
            advance as i32
        } else {
            0
        };
        self.phase = self.phase.wrapping_add(advance as u32);
        let scale = 1.0 - 2.0 * crate::math::finite_or(length_rate_per_s, 0.0) * dt;
        if scale.is_finite() && scale > 0.0 {
            self.rate_rad_s *= scale;
        }
        let Some(m) =
            measurement.filter(|m| m.value.is_finite() && m.age_ticks < c.alpha_timeout_ticks)
        else {
            return;
        };
        // After a gap longer than the timeout the coasted state is not trusted: restart.
        // The gap runs to when this measurement was taken, not to its arrival: readings
        // that all arrive late by the same age below the timeout are 1 tick apart.
        let timeout = u64::from(c.alpha_timeout_ticks);
        let taken = Tick::new(now.count().saturating_sub(u64::from(m.age_ticks)));
        // A clock that went backwards makes the gap unknown: restart too.
        if self.last_seen.is_some_and(|t| {
            now.since(t).is_none() || taken.since(t).is_some_and(|gap| gap >= timeout)
        }) {
            self.measurements = 0;
            self.rate_rad_s = 0.0;
        }
        // The measurement was taken `age` ticks ago: bring it to now with α̇.
        let z = m.value + self.rate_rad_s * dt * m.age_ticks as f32;
        let z = to_units(z);
        let residual = units_signed_rad(z.wrapping_sub(self.phase) as i32);
        match self.measurements {
            0 => {
                self.phase = z;
                self.measurements = 1;
            }
            1 => {
                self.phase = z;
                self.rate_rad_s += residual / dt;
                self.measurements = 2;
            }
            _ => {
                let step = c.alpha_gain * residual / TAU * ALPHA_UNITS;
                self.phase = self.phase.wrapping_add(step as i32 as u32);
                self.rate_rad_s += c.rate_gain * residual / dt;
                self.measurements = self.measurements.saturating_add(1);
            }
        }
        if !self.rate_rad_s.is_finite() {
            self.rate_rad_s = 0.0;
        }
        self.last_seen = Some(taken);
    }

    /// The current estimate.
    pub fn estimate(&self, now: Tick, cfg: &ValidConfig) -> SpinEstimate {
        let timeout = u64::from(cfg.config().alpha_timeout_ticks);
        let measured = self
            .last_seen
            .is_some_and(|t| now.since(t).is_some_and(|age| age < timeout));
        let freshness = match (measured, self.measurements >= SETTLE_MEASUREMENTS) {
            (false, _) => Freshness::Stale,
            (true, false) => Freshness::Settling,
            (true, true) => Freshness::Fresh,
        };
        SpinEstimate {
            alpha_rad: to_rad(self.phase),
            rate_rad_s: self.rate_rad_s,
            freshness,
        }
    }
}

impl Default for SpinTracker {
    fn default() -> Self {
        Self::new()
    }
}

/// Last valid winch encoder reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetherTracker {
    // pub(crate): saved and restored by the controller's snapshot (`controller/snapshot.rs`).
    pub(crate) length_m: f32,
    pub(crate) rate_m_s: f32,
    pub(crate) last_seen: Option<Tick>,
}

impl TetherTracker {
    /// A tracker that assumes `initial_length_m` until the first reading.
    pub const fn new(initial_length_m: f32) -> Self {
        Self {
            length_m: initial_length_m,
            rate_m_s: 0.0,
            last_seen: None,
        }
    }

    /// Takes the reading if present and finite.
    pub fn update(&mut self, now: Tick, inputs: &Inputs) {
        if let Some(r) = inputs.tether
            && r.value.length_m.is_finite()
            && r.value.rate_m_s.is_finite()
        {
            self.length_m = r.value.length_m;
            self.rate_m_s = r.value.rate_m_s;
            self.last_seen = Some(Tick::new(
                now.count().saturating_sub(u64::from(r.age_ticks)),
            ));
        }
    }

    /// The current estimate.
    pub fn estimate(&self, now: Tick, cfg: &ValidConfig) -> TetherEstimate {
        let timeout = u64::from(cfg.config().length_timeout_ticks);
        // A reading stamped after `now` (the clock went backwards) is not fresh.
        let fresh = self
            .last_seen
            .is_some_and(|t| now.since(t).is_some_and(|age| age < timeout));
        TetherEstimate {
            length_m: self.length_m,
            rate_m_s: self.rate_m_s,
            freshness: if fresh {
                Freshness::Fresh
            } else {
                Freshness::Stale
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    fn cfg() -> ValidConfig {
        Config::default().validate().unwrap()
    }

    /// Small deterministic noise in [−amp, amp] (xorshift), so the test is repeatable.
    struct Noise(u32);
    impl Noise {
        fn next(&mut self, amp: f32) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 17;
            self.0 ^= self.0 << 5;
            (self.0 as f32 / u32::MAX as f32 * 2.0 - 1.0) * amp
        }
    }

    /// Tracks a spin of 0.3 rad/s measured with ±0.02 rad uniform noise (σ = 0.0115 rad)
    /// and 30 % dropouts over 2000 ticks (many wrap-arounds, both spin directions).
    /// Steady-state α–β theory at the default gains (0.2, 0.01) gives σ_α = 0.36σ =
    /// 0.0042 rad and σ_α̇ = 0.017σ/Δt = 0.0019 rad/s; after the transient every sample
    /// stays within 6σ: 0.025 rad and 0.012 rad/s (4 % of the rate). Dropouts only
    /// widen this slightly (fewer corrections).
    #[test]
    fn tracks_through_noise_dropouts_and_wraps() {
        for &rate in &[0.3f32, -0.3] {
            let c = cfg();
            let mut tr = SpinTracker::new();
            let mut noise = Noise(12345);
            let mut truth = 6.0f64;
            for k in 0..2000u64 {
                truth += f64::from(rate) * 0.1;
                let drop = noise.next(1.0) < -0.4;
                let z = (truth as f32).rem_euclid(TAU) + noise.next(0.02);
                let m = if drop {
                    None
                } else {
                    Some(Reading {
                        value: z,
                        age_ticks: 0,
                    })
                };
                tr.update(Tick::new(k), m, 0.0, &c);
                if k > 300 {
                    let est = tr.estimate(Tick::new(k), &c);
                    let err = crate::math::wrap_pi(est.alpha_rad - (truth as f32).rem_euclid(TAU));
                    assert!(err.abs() < 0.025, "tick {k}: angle error {err}");
                    assert!(
                        (est.rate_rad_s - rate).abs() < 0.012,
                        "rate {}",
                        est.rate_rad_s
                    );
                }
            }
        }
    }

    /// Through a full retrieval 10 → 4 km at 50 m/s (the spin speeds up from 0.08 to
    /// 0.5 rad/s, truth α̇ = ω₀(l₀/l)²), noise-free measurements every tick: with the l̇/l
    /// feed-forward the rate error stays below 2e-3 rad/s: one tick of the ramp, since the
    /// truth's rate at tick k already includes that tick's length step (2α̇·|l̇|/l·Δt =
    /// 1.25e-3 rad/s at 4 km), plus the second-order term of (l/(l + Δl))². Without it the
    /// same tracker lags by more than 0.01 rad/s (measured 0.022; feed-forward 0.0012).
    #[test]
    fn feed_forward_follows_length_change() {
        let c = cfg();
        let worst = |feed_forward: bool| {
            let mut tr = SpinTracker::new();
            let (mut l, mut truth, w0, l0) = (10_000.0f64, 0.0f64, 0.08f64, 10_000.0f64);
            let mut worst = 0.0f32;
            for k in 0..2_000u64 {
                let rate_l = if (200..1_400).contains(&k) && l > 4_000.0 {
                    -50.0
                } else {
                    0.0
                };
                l += rate_l * 0.1;
                let w = w0 * (l0 / l).powi(2);
                truth += w * 0.1;
                let ratio = if feed_forward {
                    (rate_l / l) as f32
                } else {
                    0.0
                };
                let z = Some(Reading {
                    value: truth.rem_euclid(std::f64::consts::TAU) as f32,
                    age_ticks: 0,
                });
                tr.update(Tick::new(k), z, ratio, &c);
                if k > 100 {
                    worst = worst.max((tr.estimate(Tick::new(k), &c).rate_rad_s - w as f32).abs());
                }
            }
            worst
        };
        let (with, without) = (worst(true), worst(false));
        assert!(with < 2e-3, "with feed-forward: {with}");
        assert!(without > 0.01, "without: {without}");
    }

    /// α goes stale after `alpha_timeout_ticks` without a measurement and coasts on α̇
    /// meanwhile (the coasted angle is exact to the f32 rate: < 1e-3 rad after 19 ticks);
    /// after the gap the tracker restarts and needs `SETTLE_MEASUREMENTS` again (noise-free
    /// ramp: the rate is then exact to 1e-3 rad/s, f32 finite differences).
    #[test]
    fn alpha_goes_stale_after_timeout() {
        let c = cfg();
        let mut tr = SpinTracker::new();
        for k in 0..50u64 {
            let z = 0.1 * k as f32 * 0.1;
            tr.update(
                Tick::new(k),
                Some(Reading {
                    value: z,
                    age_ticks: 0,
                }),
                0.0,
                &c,
            );
        }
        assert_eq!(tr.estimate(Tick::new(49), &c).freshness, Freshness::Fresh);
        for k in 50..69u64 {
            tr.update(Tick::new(k), None, 0.0, &c);
        }
        let est = tr.estimate(Tick::new(68), &c);
        assert_eq!(est.freshness, Freshness::Fresh);
        assert!(
            (est.alpha_rad - 0.01 * 68.0).abs() < 1e-3,
            "{}",
            est.alpha_rad
        );
        tr.update(Tick::new(69), None, 0.0, &c);
        assert_eq!(tr.estimate(Tick::new(69), &c).freshness, Freshness::Stale);
        let nan = Some(Reading {
            value: f32::NAN,
            age_ticks: 0,
        });
        tr.update(Tick::new(70), nan, 0.0, &c);
        assert_eq!(tr.estimate(Tick::new(70), &c).freshness, Freshness::Stale);
        // Measurements resume: the tracker restarts, settling (measured, not a stale
        // sensor), and is fresh again only once settled.
        for k in 71..(70 + u64::from(SETTLE_MEASUREMENTS)) {
            let z = Some(Reading {
                value: 0.01 * k as f32,
                age_ticks: 0,
            });
            tr.update(Tick::new(k), z, 0.0, &c);
            assert_eq!(
                tr.estimate(Tick::new(k), &c).freshness,
                Freshness::Settling,
                "tick {k}"
            );
        }
        let k = 70 + u64::from(SETTLE_MEASUREMENTS);
        tr.update(
            Tick::new(k),
            Some(Reading {
                value: 0.01 * k as f32,
                age_ticks: 0,
            }),
            0.0,
            &c,
        );
        let est = tr.estimate(Tick::new(k), &c);
        assert_eq!(est.freshness, Freshness::Fresh);
        assert!((est.rate_rad_s - 0.1).abs() < 1e-3, "{}", est.rate_rad_s);
    }

    /// The first finite measurement makes the estimate `Settling`, never `Stale`: a
    /// working sensor is not a fault while the filter converges (before this state the
    /// tracker reported `Stale` at tick 0 and the controller logged a stale-α stop on
    /// every boot). Fresh exactly at the `SETTLE_MEASUREMENTS`-th measurement.
    #[test]
    fn first_measurement_settles_not_stale() {
        let c = cfg();
        let mut tr = SpinTracker::new();
        assert_eq!(tr.estimate(Tick::new(0), &c).freshness, Freshness::Stale);
        for k in 0..u64::from(SETTLE_MEASUREMENTS) {
            let z = Some(Reading {
                value: 0.01 * k as f32,
                age_ticks: 0,
            });
            tr.update(Tick::new(k), z, 0.0, &c);
            let expected = if k + 1 < u64::from(SETTLE_MEASUREMENTS) {
                Freshness::Settling
            } else {
                Freshness::Fresh
            };
            assert_eq!(
                tr.estimate(Tick::new(k), &c).freshness,
                expected,
                "tick {k}"
            );
        }
    }
}
