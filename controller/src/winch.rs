//! The winch command limiter: every command leaves here inside the length, rate and
//! acceleration limits, whatever the inputs.
//!
//! Summary: a law names a target length (or none, to stop); the limiter turns it into a
//! [`WinchCommand`](crate::output::WinchCommand) whose rate |v| ≤ v_max changes by at most a·Δt per tick, that never
//! deploys at or beyond l_max nor retrieves at or below l_min, and that decelerates
//! before the limits and before the target.
//!
//! Algorithm: the largest speed from which the winch can stop within a distance d, in
//! whole ticks at deceleration a, is v_stop(d) = a·Δt·(k + r): the speeds k + r,
//! k − 1 + r, …, r (in units of a·Δt) cover D = d/(aΔt²) = (k + 1)(r + k/2), so k is the
//! largest integer with k(k + 1)/2 ≤ D and r = D/(k + 1) − k/2 ∈ [0, 1). It satisfies
//! v_stop(d − v_stop(d)·Δt) = v_stop(d) − a·Δt exactly, and its last step lands on the
//! limit, so following it needs no more than the acceleration limit and never passes
//! the limit. Each tick:
//! 1. v_goal = sign(e)·min(v_max, v_stop(|e|)) toward the target (0 to stop);
//! 2. v = v_goal slewed from the previous command by at most a·Δt;
//! 3. v clamped to [−v_stop(l − l_min), v_stop(l_max − l)] and to ±v_max.
//!
//! Step 3 can override step 2 only if the length jumps against the commanded motion
//! (a sensor fault): the length limits win over the acceleration limit.
//!
//! The length l used is the encoder reading when fresh, else the last reading advanced
//! by the commanded rates since (dead reckoning, reset by every fresh reading). Any
//! non-finite intermediate gives a stop command.
//!
//! Parameters: `tether_min_m`, `tether_max_m`, `winch_rate_max_m_s`,
//! `winch_accel_max_m_s2`, tick period.

use crate::config::ValidConfig;
use crate::math::clamp;
use crate::output::WinchCommand;

/// The limiter's memory: the last commanded rate and the dead-reckoned length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinchLimiter {
    rate_m_s: f32,
    length_m: f32,
}

/// v_stop(d): largest speed that can stop within `distance_m` in whole ticks.
fn stopping_speed(distance_m: f32, accel: f32, dt: f32) -> f32 {
    if !(distance_m > 0.0) {
        return 0.0;
    }
    let big_d = distance_m / (accel * dt * dt);
    let k = libm::floorf((libm::sqrtf(1.0 + 8.0 * big_d) - 1.0) * 0.5);
    let r = clamp(big_d / (k + 1.0) - k * 0.5, 0.0, 1.0);
    let v = accel * dt * (k + r);
    if v.is_finite() {
        v.min(distance_m / dt)
    } else {
        0.0
    }
}

impl WinchLimiter {
    /// A stopped winch believed to be at `length_m` (clamped into the limits).
    pub fn new(length_m: f32, cfg: &ValidConfig) -> Self {
        let c = cfg.config();
        Self {
            rate_m_s: 0.0,
            length_m: clamp(length_m, c.tether_min_m, c.tether_max_m),
        }
    }

    /// The last commanded signed rate, m/s.
    pub fn rate_m_s(&self) -> f32 {
        self.rate_m_s
    }

    /// The length the limiter works from, m.
    pub fn length_m(&self) -> f32 {
        self.length_m
    }

    /// One tick. `measured_length_m` is the fresh encoder length if any; `target_m` the
    /// law's target length, or `None` to stop.
    pub fn command(
        &mut self,
        measured_length_m: Option<f32>,
        target_m: Option<f32>,
        cfg: &ValidConfig,
    ) -> WinchCommand {
        let c = cfg.config();
        let dt = cfg.tick_s();
        let (v_max, a) = (c.winch_rate_max_m_s, c.winch_accel_max_m_s2);
        let dead_reckoned = self.length_m + self.rate_m_s * dt;
        let l = match measured_length_m {
            Some(m) if m.is_finite() => m,
            Some(_) | None => dead_reckoned,
        };
        let l = if l.is_finite() { l } else { c.tether_min_m };
        let goal = match target_m {
            Some(t) if t.is_finite() => {
                let t = clamp(t, c.tether_min_m, c.tether_max_m);
                let e = t - l;
                crate::math::sign(e) * v_max.min(stopping_speed(e.abs(), a, dt))
            }
            Some(_) | None => 0.0,
        };
        let prev = if self.rate_m_s.is_finite() {
            self.rate_m_s
        } else {
            0.0
        };
        let slewed = clamp(goal, prev - a * dt, prev + a * dt);
        let up = v_max.min(stopping_speed(c.tether_max_m - l, a, dt));
        let down = v_max.min(stopping_speed(l - c.tether_min_m, a, dt));
        let v = clamp(slewed, -down, up);
        let v = if v.is_finite() { v } else { 0.0 };
        self.rate_m_s = v;
        self.length_m = l;
        if v > 0.0 {
            WinchCommand::Deploy { rate_m_s: v }
        } else if v < 0.0 {
            WinchCommand::Retrieve { rate_m_s: -v }
        } else {
            WinchCommand::Hold
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use proptest::prelude::*;

    fn cfg() -> ValidConfig {
        Config::default().validate().unwrap()
    }

    /// A full swing 4 → 10 km on a perfect winch: arrives within 1 mm of the target, never
    /// passes it (to 1 mm, f32 rounding of 1e4 m is 1e-3 m), takes the predicted
    /// 122.5 s of `transition_time_s` within 2 ticks (discrete ramps), and respects both
    /// limits every tick. The acceleration bound has a 1 % tolerance: the f32 length
    /// (ulp 1e-3 m at 10 km) enters v_stop with slope a/v ≤ 1/Δt = 10 s⁻¹, so one ulp
    /// moves the rate by ≤ 0.01 m/s = 0.5 % of a·Δt.
    #[test]
    fn full_swing_tracks_profile() {
        let c = cfg();
        let mut w = WinchLimiter::new(4_000.0, &c);
        let mut l = 4_000.0f32;
        let mut prev = 0.0f32;
        let mut arrived = None;
        for k in 0..2_000 {
            let cmd = w.command(Some(l), Some(10_000.0), &c);
            let v = cmd.signed_rate_m_s();
            assert!(v.abs() <= 50.0 + 1e-4);
            assert!(
                (v - prev).abs() <= 20.0 * 0.1 * 1.01,
                "tick {k}: {prev} -> {v}"
            );
            prev = v;
            l += v * 0.1;
            assert!(l <= 10_000.001, "overshoot {l}");
            if arrived.is_none() && (l - 10_000.0).abs() < 1e-3 && v == 0.0 {
                arrived = Some(k);
            }
        }
        let ticks = arrived.expect("never arrived");
        let predicted = crate::law::switching::transition_time_s(6_000.0, 50.0, 20.0) / 0.1;
        assert!(
            (ticks as f32 - predicted).abs() <= 2.0,
            "{ticks} vs {predicted}"
        );
    }

    proptest! {
        /// Arbitrary inputs (NaN, ∞, lengths outside the limits, any target): the command
        /// is finite, within ±v_max, never deploys at or beyond l_max nor retrieves at or
        /// below l_min (from the length it acted on).
        #[test]
        fn command_always_inside_limits(
            steps in prop::collection::vec((any::<Option<f32>>(), any::<Option<f32>>()), 1..200)
        ) {
            let c = cfg();
            let mut w = WinchLimiter::new(7_000.0, &c);
            for (measured, target) in steps {
                let cmd = w.command(measured, target, &c);
                let v = cmd.signed_rate_m_s();
                prop_assert!(v.is_finite());
                prop_assert!(v.abs() <= 50.0);
                let l = w.length_m();
                if l >= 10_000.0 { prop_assert!(v <= 0.0); }
                if l <= 4_000.0 { prop_assert!(v >= 0.0); }
                match cmd {
                    WinchCommand::Deploy { rate_m_s } | WinchCommand::Retrieve { rate_m_s } => {
                        prop_assert!(rate_m_s > 0.0);
                    }
                    WinchCommand::Hold => {}
                }
            }
        }

        /// On a winch that follows the command (with the encoder arbitrarily dropping
        /// out), any target sequence keeps l in [l_min, l_max] (to 1 mm of f32 rounding)
        /// and the acceleration within a (to 1 %: f32 length rounding, see above).
        #[test]
        fn consistent_winch_stays_in_bounds(
            steps in prop::collection::vec((any::<bool>(), prop::option::of(-1e5f32..1e5)), 1..400),
            start in 4_000.0f32..10_000.0,
        ) {
            let c = cfg();
            let mut w = WinchLimiter::new(start, &c);
            let mut l = start;
            let mut prev = 0.0f32;
            for (seen, target) in steps {
                let cmd = w.command(seen.then_some(l), target, &c);
                let v = cmd.signed_rate_m_s();
                prop_assert!((v - prev).abs() <= 2.0 * 1.01, "{} -> {}", prev, v);
                prev = v;
                l += v * 0.1;
                prop_assert!((4_000.0 - 1e-3..=10_000.0 + 1e-3).contains(&l), "l = {}", l);
            }
        }
    }
}
