//! The winch command limiter: every command leaves here inside the length, rate and
//! acceleration limits, whatever the inputs.
//!
//! Summary: a law names a target length (or none, to stop); the limiter turns it into a
//! [`WinchCommand`](crate::output::WinchCommand) whose rate |v| ≤ v_max changes by at most a·Δt per tick, that never
//! deploys at or beyond l_max + m nor retrieves at or below l_min − m (m =
//! [`LENGTH_MARGIN_M`](crate::winch::LENGTH_MARGIN_M)), and that decelerates before the
//! limits and before the target.
//!
//! Algorithm: the largest speed from which the winch can stop within a distance d, in
//! whole ticks at deceleration a, is v_stop(d) = a·Δt·(k + r): the speeds k + r,
//! k − 1 + r, …, r (in units of a·Δt) cover D = d/(aΔt²) = (k + 1)(r + k/2), so k is the
//! largest integer with k(k + 1)/2 ≤ D and r = D/(k + 1) − k/2 ∈ [0, 1). It satisfies
//! v_stop(d − v_stop(d)·Δt) = v_stop(d) − a·Δt exactly, and its last step lands on the
//! limit, so following it needs no more than the acceleration limit and never passes
//! the limit. Each tick:
//! 1. l, the length acted on (below);
//! 2. v_goal = sign(e)·min(v_max, v_stop(|e|)) toward the target (0 to stop);
//! 3. v = v_goal slewed from the previous command by at most a·Δt;
//! 4. v kept within the length limits: v ≤ v_up = min(v_max, v_stop(l_max − l)) and
//!    v ≥ −v_down likewise. When obeying v_up would need more than a·Δt of deceleration
//!    (a reading moved l toward the limit: encoder quantisation, `f32` rounding), the
//!    winch decelerates by a·Δt instead as long as that still stops it within
//!    l_max + m (v ≤ v_stop(l_max + m − l)), and follows v_stop(l_max + m − l) where
//!    that asks for more than a·Δt by no more than the rounding of the length
//!    ([`rate_rounding_m_s`](crate::winch::rate_rounding_m_s)); only a larger
//!    correction, a sensor fault,
//!    makes the length limit win over the acceleration limit
//!    ([`Limited::length_override`](crate::output::Limited::length_override)).
//!
//! The length acted on: the tick's encoder reading, if one arrived (finite and at most
//! [`HISTORY_TICKS`](crate::winch::HISTORY_TICKS) old), brought forward by the rates
//! commanded since it was taken (a reading of age k misses the last k commands); without
//! one, the last length acted on advanced by the last command (dead reckoning). A
//! reading is used only in the tick it arrives, never again, so encoder silence or NaN
//! readings are dead-reckoned from the tick they start. Nothing here reads the tick: a
//! clock that goes backwards changes nothing.
//!
//! Guarantees, under any sequence of inputs (`controller/tests`, `winch.rs` tests):
//! every command is finite with |v| ≤ v_max; |v − v_prev| ≤ a·Δt (plus, toward a limit,
//! at most `rate_rounding_m_s` of it) except in a tick with `length_override`; the acted-on length l' = l + v·Δt of the
//! next tick stays within [l_min − m, l_max + m], so a winch that follows the commands
//! (encoder readings equal to the commanded motion, to `f32` rounding, however
//! delayed, lost or NaN) stays within them too, and the limiter acts on its true length
//! bit for bit; a NaN or ∞ never starts motion (it
//! gives a stop command or is not used).
//!
//! Parameters: `tether_min_m`, `tether_max_m`, `winch_rate_max_m_s`,
//! `winch_accel_max_m_s2`, tick period. A configuration whose l_max − l_min is a few
//! `f32` ulps is handled like any other: the margin keeps the rate from stepping.

use crate::config::ValidConfig;
use crate::input::Reading;
use crate::math::{clamp, floor_non_negative};
use crate::output::{Limited, WinchCommand};

/// How far past a length limit the tether may run while the winch decelerates within
/// its acceleration limit after a length correction, m. It covers the corrections of
/// nominal flight: encoder quantisation (the built-ins use 1 cm, so ±5 mm) and `f32`
/// rounding of the length (2 mm at 25 km, 16 mm at 180 km).
pub const LENGTH_MARGIN_M: f32 = 0.05;

/// Commanded rates kept to bring an aged reading forward, ticks: a reading older than
/// this is not used by the limiter (the length stays dead-reckoned).
pub const HISTORY_TICKS: usize = 64;

/// The limiter's memory: the last commanded rates and the length acted on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinchLimiter {
    // pub(crate): set by the controller's snapshot restore (`controller/snapshot.rs`).
    pub(crate) rate_m_s: f32,
    length_m: f32,
    history: [f32; HISTORY_TICKS],
    newest: usize,
    /// Whether the last step's command was a length override, until the law record of
    /// that tick takes it ([`WinchLimiter::take_override`]; never saved: a restored
    /// limiter has not stepped).
    overrode: bool,
}

/// v_stop(d): largest speed that can stop within `distance_m` in whole ticks.
fn stopping_speed(distance_m: f32, accel: f32, dt: f32) -> f32 {
    if !(distance_m > 0.0) {
        return 0.0;
    }
    let big_d = distance_m / (accel * dt * dt);
    let k = floor_non_negative((libm::sqrtf(1.0 + 8.0 * big_d) - 1.0) * 0.5);
    let r = clamp(big_d / (k + 1.0) - k * 0.5, 0.0, 1.0);
    let v = accel * dt * (k + r);
    if v.is_finite() {
        v.min(distance_m / dt)
    } else {
        0.0
    }
}

/// The speed bound toward a point `distance_m` away, min(v_max, v_stop(d)). At or beyond
/// `far_m` (twice the distance needed to stop from v_max, [`far_m`]) v_stop(d) exceeds
/// v_max by far more than `f32` rounding, so the bound is v_max exactly and the square
/// root of [`stopping_speed`] is not taken: the same value, cheaper in the common case.
fn speed_bound(distance_m: f32, v_max: f32, a: f32, dt: f32, far_m: f32) -> f32 {
    if distance_m >= far_m {
        v_max
    } else {
        v_max.min(stopping_speed(distance_m, a, dt))
    }
}

/// Twice the distance the limiter needs to stop from v_max at deceleration a in ticks
/// of Δt (v²/2a plus a tick at v), m: beyond it [`stopping_speed`] exceeds v_max.
fn far_m(v_max: f32, a: f32, dt: f32) -> f32 {
    2.0 * (v_max * v_max / (2.0 * a) + v_max * dt)
}

/// The bound on v toward a limit `distance_m` away (`distance_m + LENGTH_MARGIN_M` to
/// the margin), given the previous rate toward it `prev`:
/// - the hard bound v_stop(d) when that needs at most a·Δt of deceleration;
/// - else prev − a·Δt when that still stops within the margin (a reading moved the
///   length toward the limit: encoder quantisation, `f32` rounding);
/// - else the margin's own bound v_stop(d + m) when that needs more than a·Δt by no
///   more than [`rate_rounding_m_s`] of `longest_m` (the longest length, l_max): decelerating by a·Δt from above
///   the stopping curve leaves an excess that grows by a factor (k + 2)/(k + 1) each
///   tick, so such a winch reaches the margin's curve, and there the lengths' rounding
///   (1/16 m at 768 km) finds that curve a rounding below prev − a·Δt; following it is
///   what stops the winch at the margin;
/// - else the hard bound (`true`: an override).
fn toward_limit(
    distance_m: f32,
    longest_m: f32,
    prev: f32,
    v_max: f32,
    a: f32,
    dt: f32,
) -> (f32, bool) {
    let far = far_m(v_max, a, dt);
    let hard = speed_bound(distance_m, v_max, a, dt, far);
    let gentle = prev - a * dt;
    if hard >= gentle {
        return (hard, false);
    }
    let margin = speed_bound(distance_m + LENGTH_MARGIN_M, v_max, a, dt, far);
    if margin >= gentle {
        (gentle, false)
    } else if margin >= gentle - rate_rounding_m_s(longest_m, dt) {
        (margin, false)
    } else {
        (hard, true)
    }
}

/// The rate of two `f32` ulps of the length `limit_m` in one tick of `dt`, m/s
/// (2·ε·|limit|/Δt): how far rounding a length up to `limit_m` can move v_stop. With
/// `tether_max_m`, the longest length there is, it is how far the limiter lets the
/// margin's stopping curve ask for more than a·Δt of deceleration toward either limit
/// before calling it an override, so a rate step toward a limit may exceed a·Δt by up
/// to this much (24 mm/s at 10 km and 0.1 s; the steps measured are far smaller:
/// 0.033 mm/s over a·Δt on the 297.5 km test).
pub fn rate_rounding_m_s(limit_m: f32, dt: f32) -> f32 {
    2.0 * f32::EPSILON * limit_m.abs() / dt
}

impl WinchLimiter {
    /// A stopped winch believed to be at `length_m` (clamped into the limits).
    pub fn new(length_m: f32, cfg: &ValidConfig) -> Self {
        let c = cfg.config();
        let length_m = if length_m.is_finite() {
            length_m
        } else {
            c.tether_min_m
        };
        Self {
            rate_m_s: 0.0,
            length_m: clamp(length_m, c.tether_min_m, c.tether_max_m),
            history: [0.0; HISTORY_TICKS],
            newest: 0,
            overrode: false,
        }
    }

    /// Whether the last step's command was a length override
    /// ([`Limited::length_override`]) not yet taken; clears it. An override always
    /// leaves the law record's rate profile (its rate step exceeds a·Δt), so the law
    /// record of that tick is written, and takes it, before any later record.
    pub fn take_override(&mut self) -> bool {
        core::mem::take(&mut self.overrode)
    }

    /// The last commanded signed rate, m/s.
    pub fn rate_m_s(&self) -> f32 {
        self.rate_m_s
    }

    /// The length the limiter last acted on, m.
    pub fn length_m(&self) -> f32 {
        self.length_m
    }

    /// `reading_m`, taken `ticks` ticks ago, brought forward by the rates commanded since,
    /// m (`None` beyond the history). The commands are added one by one, oldest first,
    /// each as v·Δt, which is how [`WinchLimiter::step`] dead-reckons: a reading that
    /// agrees with the dead-reckoned past gives the dead-reckoned length now, bit for
    /// bit, however old it is (summing the rates first and adding once rounds
    /// differently, by up to k/2 ulps of the length: 0.47 m after 15 ticks at 667 km,
    /// more than [`LENGTH_MARGIN_M`] absorbs).
    fn brought_forward(&self, reading_m: f32, ticks: u32, dt: f32) -> Option<f32> {
        let n = usize::try_from(ticks)
            .ok()
            .filter(|&n| n <= HISTORY_TICKS)?;
        // The oldest of the last n commands sits n − 1 slots before the newest.
        let mut at = (self.newest + HISTORY_TICKS + 1 - n) % HISTORY_TICKS;
        let mut length_m = reading_m;
        for _ in 0..n {
            length_m += self.history.get(at).copied().unwrap_or(0.0) * dt;
            at = (at + 1) % HISTORY_TICKS;
        }
        Some(length_m)
    }

    /// One tick with a reading taken this tick (age 0), if any: the command of
    /// [`WinchLimiter::step`]; the law tests drive the limiter with it.
    #[cfg(test)]
    pub fn command(
        &mut self,
        measured_now_m: Option<f32>,
        target_m: Option<f32>,
        cfg: &ValidConfig,
    ) -> WinchCommand {
        let reading = measured_now_m.map(|value| Reading {
            value,
            age_ticks: 0,
        });
        self.step(reading, target_m, cfg).0
    }

    /// One tick. `reading` is the encoder length that arrived this tick, if any, with its
    /// age; `target_m` the law's target length, or `None` to stop.
    pub fn step(
        &mut self,
        reading: Option<Reading<f32>>,
        target_m: Option<f32>,
        cfg: &ValidConfig,
    ) -> (WinchCommand, Limited) {
        let c = cfg.config();
        let dt = cfg.tick_s();
        let (v_max, a) = (c.winch_rate_max_m_s, c.winch_accel_max_m_s2);
        let dead_reckoned = self.length_m + self.rate_m_s * dt;
        let brought_forward = reading
            .filter(|r| r.value.is_finite())
            .and_then(|r| self.brought_forward(r.value, r.age_ticks, dt))
            .filter(|l| l.is_finite());
        let l = brought_forward.unwrap_or(dead_reckoned);
        let l = if l.is_finite() { l } else { self.length_m };
        let goal = match target_m {
            Some(t) if t.is_finite() => {
                let t = clamp(t, c.tether_min_m, c.tether_max_m);
                let e = t - l;
                let far = far_m(v_max, a, dt);
                crate::math::sign(e) * speed_bound(e.abs(), v_max, a, dt, far)
            }
            Some(_) | None => 0.0,
        };
        let prev = if self.rate_m_s.is_finite() {
            self.rate_m_s
        } else {
            0.0
        };
        let slewed = clamp(goal, prev - a * dt, prev + a * dt);
        let (up, up_override) =
            toward_limit(c.tether_max_m - l, c.tether_max_m, prev, v_max, a, dt);
        let (down, down_override) =
            toward_limit(l - c.tether_min_m, c.tether_max_m, -prev, v_max, a, dt);
        let v = clamp(slewed, -down, up);
        let v = if v.is_finite() { v } else { 0.0 };
        self.rate_m_s = v;
        self.length_m = l;
        self.newest = (self.newest + 1) % HISTORY_TICKS;
        if let Some(slot) = self.history.get_mut(self.newest) {
            *slot = v;
        }
        self.overrode = (up_override && slewed > up) || (down_override && slewed < -down);
        let limited = Limited {
            length_m: l,
            measured: brought_forward.is_some(),
            length_override: self.overrode,
        };
        let command = if v > 0.0 {
            WinchCommand::Deploy { rate_m_s: v }
        } else if v < 0.0 {
            WinchCommand::Retrieve { rate_m_s: -v }
        } else {
            WinchCommand::Hold
        };
        (command, limited)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use proptest::prelude::*;
    use std::vec::Vec;

    fn cfg() -> ValidConfig {
        Config::default().validate().unwrap()
    }

    fn now(l: f32) -> Option<Reading<f32>> {
        Some(Reading {
            value: l,
            age_ticks: 0,
        })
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
            let (cmd, limited) = w.step(now(l), Some(10_000.0), &c);
            assert!(!limited.length_override);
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
        let predicted = crate::kinematics::transition_time_s(6_000.0, 50.0, 20.0) / 0.1;
        assert!(
            (ticks as f32 - predicted).abs() <= 2.0,
            "{ticks} vs {predicted}"
        );
    }

    /// A reading of age k is brought forward by the last k commands: a winch moving at
    /// 10 m/s whose encoder reports, three ticks late, where it was, is acted on at the
    /// length it has now (3 m further), not where the reading says.
    #[test]
    fn aged_reading_brought_forward() {
        let c = cfg();
        let mut w = WinchLimiter::new(7_000.0, &c);
        let mut truth = vec![7_000.0f32];
        for _ in 0..40 {
            let l = *truth.last().unwrap();
            let (cmd, _) = w.step(now(l), Some(9_000.0), &c);
            truth.push(l + cmd.signed_rate_m_s() * 0.1);
        }
        let v = w.rate_m_s();
        assert!(v > 10.0, "{v}");
        let l_now = *truth.last().unwrap();
        let old = truth[truth.len() - 4];
        let (_, limited) = w.step(
            Some(Reading {
                value: old,
                age_ticks: 3,
            }),
            Some(9_000.0),
            &c,
        );
        assert!(
            (limited.length_m - l_now).abs() < 1e-2,
            "{limited:?} vs {l_now}"
        );
        assert!(limited.measured);
        // Older than the history: not used, dead-reckoned instead.
        let (_, stale) = w.step(
            Some(Reading {
                value: 0.0,
                age_ticks: HISTORY_TICKS as u32 + 1,
            }),
            Some(9_000.0),
            &c,
        );
        assert!(!stale.measured);
        assert!((stale.length_m - (l_now + w.rate_m_s() * 0.1)).abs() < 10.0);
    }

    /// Encoder quantisation near a limit (the failure of the `realistic-winch` run before
    /// the length clamp respected the acceleration limit: 221 ticks in an hour stepped the
    /// rate by more than 1.01·a·Δt, worst −0.0288 → 0 m/s): a 3 m/s, 0.05 m/s² winch
    /// retrieving to l_min with its encoder rounded to 1 cm steps the rate by at most
    /// a·Δt (1 %) and ends within `LENGTH_MARGIN_M` of l_min.
    #[test]
    fn quantised_encoder_near_limit_keeps_acceleration_limit() {
        let c = Config {
            tether_min_m: 20_000.0,
            tether_max_m: 25_000.0,
            winch_rate_max_m_s: 3.0,
            winch_accel_max_m_s2: 0.05,
            ..Config::default()
        }
        .validate()
        .unwrap();
        for offset in [0.0f64, 0.003, 0.0049, 0.0051, 0.007] {
            let mut w = WinchLimiter::new(20_010.0, &c);
            let mut l = 20_010.0f64 + offset;
            let mut prev = 0.0f32;
            let mut lowest = l;
            for k in 0..4_000 {
                let q = ((l / 0.01).round() * 0.01) as f32;
                let (cmd, limited) = w.step(now(q), Some(20_000.0), &c);
                let v = cmd.signed_rate_m_s();
                assert!(!limited.length_override, "offset {offset} tick {k}");
                assert!(
                    (v - prev).abs() <= 0.05 * 0.1 * 1.01,
                    "offset {offset} tick {k}: {prev} -> {v}"
                );
                prev = v;
                l += f64::from(v) * 0.1;
                lowest = lowest.min(l);
            }
            assert!(
                lowest >= 20_000.0 - f64::from(LENGTH_MARGIN_M),
                "offset {offset}: {lowest}"
            );
        }
    }

    /// A configuration with l_max one ulp above l_min validates; the limiter keeps every
    /// guarantee on it (no rate step, inside the margin, finite).
    #[test]
    fn one_ulp_range_is_handled() {
        let lo = 5_000.0f32;
        let c = Config {
            tether_min_m: lo,
            tether_max_m: f32::from_bits(lo.to_bits() + 1),
            ..Config::default()
        }
        .validate()
        .unwrap();
        let mut w = WinchLimiter::new(lo, &c);
        let mut l = lo;
        let mut prev = 0.0f32;
        for k in 0..200 {
            let target = if k % 20 < 10 { 0.0 } else { 1e9 };
            let (cmd, limited) = w.step(now(l), Some(target), &c);
            let v = cmd.signed_rate_m_s();
            assert!(v.is_finite());
            assert!(limited.length_override || (v - prev).abs() <= 2.0 * 1.01);
            prev = v;
            l += v * 0.1;
            assert!((lo - LENGTH_MARGIN_M..=lo + LENGTH_MARGIN_M + 1e-3).contains(&l));
        }
    }

    /// A 297.5 km tether on a 2.3 s tick, swung from l_min to l_max and back with the
    /// encoder following exactly: lengths there round to 1/32 m, so braking onto a limit
    /// at a·Δt from a rounding above the stopping curve drifts onto the margin's curve.
    /// No tick may raise `length_override`, every step stays within a·Δt plus
    /// `rate_rounding_m_s`, the tether within `LENGTH_MARGIN_M` of the limits. Catches a
    /// limiter that calls riding the margin's curve an override (overrides at ticks 713,
    /// 809, 904 and 4 710 of this run). Measured: the steepest step 0.560791 m/s against
    /// a·Δt = 0.560758 m/s (the bound with the rounding term 0.591593 m/s).
    #[test]
    fn long_tether_rides_the_stopping_curve() {
        let c = Config {
            tether_min_m: 40.0,
            tether_max_m: 297_520.78,
            winch_rate_max_m_s: 394.8052,
            winch_accel_max_m_s2: 0.243_736_67,
            tick_period_us: 2_300_683,
            body_radius_m: 380_529.66,
            perigee_floor_altitude_m: 2_594_678.0,
            ..Config::default()
        }
        .validate()
        .unwrap();
        let (lo, hi) = (c.config().tether_min_m, c.config().tether_max_m);
        let dt = c.tick_s();
        let step_max = c.config().winch_accel_max_m_s2 * dt + rate_rounding_m_s(hi, dt);
        let mut w = WinchLimiter::new(lo, &c);
        let (mut l, mut prev, mut steepest) = (lo, 0.0f32, 0.0f32);
        for k in 0..8_000 {
            let target = if k < 4_000 { hi } else { lo };
            let (cmd, limited) = w.step(now(l), Some(target), &c);
            let v = cmd.signed_rate_m_s();
            assert!(!limited.length_override, "override at tick {k}");
            assert!((v - prev).abs() <= step_max, "tick {k}: {prev} -> {v}");
            steepest = steepest.max((v - prev).abs());
            prev = v;
            l += v * dt;
            assert!((lo - LENGTH_MARGIN_M..=hi + LENGTH_MARGIN_M).contains(&l));
        }
        assert!(l == lo, "back at l_min: {l}");
        std::eprintln!("steepest step {steepest} against a bound of {step_max}");
    }

    /// A reading as the encoder may deliver it: any f32 (NaN and ∞ included), any age.
    fn any_reading() -> impl Strategy<Value = Option<Reading<f32>>> {
        prop::option::of(
            (prop::num::f32::ANY, 0u32..100)
                .prop_map(|(value, age_ticks)| Reading { value, age_ticks }),
        )
    }

    proptest! {
        /// Arbitrary inputs (NaN, ∞, lengths outside the limits, any age, any target): the
        /// command is finite, within ±v_max, never deploys at or beyond l_max + m nor
        /// retrieves at or below l_min − m (from the length it acted on), the length acted
        /// on is finite, and the rate steps by more than a·Δt only with `length_override`.
        #[test]
        fn command_always_inside_limits(
            steps in prop::collection::vec(
                (any_reading(), prop::option::of(prop::num::f32::ANY)),
                1..200,
            )
        ) {
            let c = cfg();
            let mut w = WinchLimiter::new(7_000.0, &c);
            let mut prev = 0.0f32;
            for (reading, target) in steps {
                let (cmd, limited) = w.step(reading, target, &c);
                let v = cmd.signed_rate_m_s();
                prop_assert!(v.is_finite());
                prop_assert!(v.abs() <= 50.0);
                prop_assert!(limited.length_m.is_finite());
                let l = limited.length_m;
                if l >= 10_000.0 + LENGTH_MARGIN_M { prop_assert!(v <= 0.0); }
                if l <= 4_000.0 - LENGTH_MARGIN_M { prop_assert!(v >= 0.0); }
                prop_assert!(limited.length_override || (v - prev).abs() <= 2.0 * 1.01,
                    "{} -> {}", prev, v);
                match cmd {
                    WinchCommand::Deploy { rate_m_s } | WinchCommand::Retrieve { rate_m_s } => {
                        prop_assert!(rate_m_s > 0.0);
                    }
                    WinchCommand::Hold => {}
                }
                prev = v;
            }
        }

        /// On a winch that follows the command, whose encoder reports the true length of
        /// some ticks ago, or nothing, or NaN/∞ (each tick drawn), any target sequence
        /// (NaN and ∞ included) keeps l in [l_min − m, l_max + m] (plus 1 mm of f32
        /// rounding) and the acceleration within a (1 %: f32 length rounding, see above),
        /// with no length override: a consistent encoder never forces one. The length
        /// acted on is the true length bit for bit, however old the reading: catches a
        /// bring-forward that sums the rates before adding them to the reading (it rounds
        /// differently from the winch's own tick-by-tick motion).
        #[test]
        fn consistent_winch_stays_in_bounds(
            steps in prop::collection::vec(
                (0u8..4, 0u32..12, prop::option::of(prop::num::f32::ANY), prop::num::f32::ANY),
                1..400,
            ),
            start in 4_000.0f32..10_000.0,
        ) {
            let c = cfg();
            let mut w = WinchLimiter::new(start, &c);
            let mut past: Vec<f32> = vec![start];
            let mut prev = 0.0f32;
            for (kind, age, target, junk) in steps {
                let l = *past.last().unwrap_or(&start);
                let age = age.min(past.len() as u32 - 1);
                let reading = match kind {
                    0 => None,
                    1 => Some(Reading { value: if junk.is_finite() { f32::NAN } else { junk }, age_ticks: 0 }),
                    _ => Some(Reading { value: past[past.len() - 1 - age as usize], age_ticks: age }),
                };
                let target = target.map(|t| if t.is_finite() { t % 2e4 } else { t });
                let (cmd, limited) = w.step(reading, target, &c);
                let v = cmd.signed_rate_m_s();
                prop_assert!(!limited.length_override);
                prop_assert_eq!(limited.length_m, l);
                prop_assert!((v - prev).abs() <= 2.0 * 1.01, "{} -> {}", prev, v);
                prev = v;
                let next = l + v * 0.1;
                prop_assert!(
                    (4_000.0 - LENGTH_MARGIN_M - 1e-3..=10_000.0 + LENGTH_MARGIN_M + 1e-3).contains(&next),
                    "l = {}", next
                );
                past.push(next);
            }
        }
    }

    /// Beyond `far_m` the stopping speed exceeds v_max with room to spare, so the
    /// shortcut of `speed_bound` returns exactly what the full formula gives, for winches
    /// from the 3 m/s of `realistic-winch` to the 10 km/s the configuration allows.
    #[test]
    fn speed_bound_shortcut_is_exact() {
        for (v_max, a) in [
            (3.0, 0.05),
            (50.0, 20.0),
            (400.0, 2.0),
            (1e4, 1e4),
            (0.01, 1e-3),
        ] {
            for dt in [0.001, 0.1, 1.0] {
                let far = far_m(v_max, a, dt);
                for d in [far, far * 1.5, far * 10.0, far * 1e3] {
                    assert!(
                        stopping_speed(d, a, dt) >= v_max * 1.2,
                        "{v_max} {a} {dt} {d}"
                    );
                    assert_eq!(
                        speed_bound(d, v_max, a, dt, far),
                        v_max.min(stopping_speed(d, a, dt))
                    );
                }
                let near = far * 0.25;
                assert_eq!(
                    speed_bound(near, v_max, a, dt, far),
                    v_max.min(stopping_speed(near, a, dt))
                );
            }
        }
    }

    /// A non-finite target (NaN, +∞, −∞) is no target: a winch deploying at 20 m/s
    /// slows by exactly a·Δt = 2 m/s a tick to a stop and stays stopped, the way it
    /// does with no target at all. (A clamp of +∞ to l_max would keep it deploying, one
    /// of −∞ to l_min reverse it.)
    #[test]
    fn non_finite_target_stops_like_no_target() {
        let c = cfg();
        for target in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let mut w = WinchLimiter::new(7_000.0, &c);
            let mut l = 7_000.0f32;
            for _ in 0..10 {
                let (cmd, _) = w.step(now(l), Some(10_000.0), &c);
                l += cmd.signed_rate_m_s() * 0.1;
            }
            assert_eq!(w.rate_m_s(), 20.0);
            for k in 1..=15u8 {
                let (cmd, _) = w.step(now(l), Some(target), &c);
                let v = cmd.signed_rate_m_s();
                let expected = (20.0 - 2.0 * f32::from(k)).max(0.0);
                assert!((v - expected).abs() < 1e-3, "{target}: tick {k}: {v}");
                l += v * 0.1;
            }
        }
    }
}
