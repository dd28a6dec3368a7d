//! Winch tracking monitor: detects a winch that stalls or slips, i.e. whose measured reel
//! rate does not follow the rate the limiter planned.
//!
//! Summary: the limiter plans one rate per tick ([`crate::winch::WinchLimiter`]), inside
//! the acceleration limit, so a healthy winch reaches the rate planned at tick k by tick
//! k + 1. [`WinchMonitor`](crate::winch_monitor::WinchMonitor) compares every fresh encoder
//! rate with the rate planned one tick before the reading was taken; when
//! |measured − planned| exceeds the band for more than `winch_tracking_ticks`
//! consecutive readings, the winch is off plan (a stalled drum reads too slow, a slipping
//! one too fast or moving while held) and [`crate::safety::Faults::WINCH_TRACKING`] is set.
//!
//! Algorithm: the band is `winch_tracking_tolerance_m_s` + a·Δt. The a·Δt term allows for
//! a winch whose own acceleration planning differs from the limiter's by up to one tick
//! of acceleration: a drum that brakes continuously before a length limit or a target
//! (l + v²/2a) leaves the limiter's whole-tick profile by up to a·Δt/2 on the last ticks
//! (measured in SIL: 0.77·a·Δt with the raise-apsides winch, 0.50·a·Δt with the spin-up
//! one). The tolerance covers motor lag and tachometer noise. Planned rates are kept for
//! the last [`HISTORY`](crate::winch_monitor::HISTORY) ticks with their tick, so a reading of
//! age a is compared with the plan of tick now − a − 1; an older reading, a missing or
//! non-finite one, or a tick without a stored plan is no evidence either way and leaves
//! the count unchanged. The stale-length fault covers a silent encoder.
//!
//! Detection delay: a drum that stops while the plan cruises at v leaves the band on
//! the first reading after the stall when v exceeds it; a drum braking at the
//! acceleration limit a (the SIL's stall model) leaves it after
//! ⌊band/(a·Δt)⌋ + 1 ticks. The fault rises `winch_tracking_ticks` readings later.
//!
//! Parameters: `winch_tracking_tolerance_m_s`, `winch_tracking_ticks`,
//! `winch_accel_max_m_s2`, tick period.

use crate::config::ValidConfig;
use crate::input::{Reading, TetherReading};
use crate::time::Tick;

/// Ticks of planned rates kept: the oldest encoder reading that can be checked has age
/// `HISTORY − 2` ticks.
pub const HISTORY: usize = 8;

/// Planned rates of the last ticks and the count of consecutive off-plan readings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinchMonitor {
    planned: [Option<(Tick, f32)>; HISTORY],
    off_plan: u32,
}

fn slot(tick: Tick) -> usize {
    (tick.count() % HISTORY as u64) as usize
}

impl WinchMonitor {
    /// A monitor with no plan yet.
    pub const fn new() -> Self {
        Self {
            planned: [None; HISTORY],
            off_plan: 0,
        }
    }

    /// Compares this tick's encoder reading (if any) with the plan of the tick before it
    /// was taken, and counts.
    pub fn check(&mut self, now: Tick, reading: Option<Reading<TetherReading>>, cfg: &ValidConfig) {
        let Some(r) = reading.filter(|r| r.value.rate_m_s.is_finite()) else {
            return;
        };
        let Some(plan_tick) = now
            .count()
            .checked_sub(u64::from(r.age_ticks))
            .and_then(|t| t.checked_sub(1))
            .map(Tick::new)
        else {
            return;
        };
        let planned = self
            .planned
            .get(slot(plan_tick))
            .copied()
            .flatten()
            .filter(|(t, _)| *t == plan_tick);
        let Some((_, planned_rate)) = planned else {
            return;
        };
        let c = cfg.config();
        let band = c.winch_tracking_tolerance_m_s + c.winch_accel_max_m_s2 * cfg.tick_s();
        if (r.value.rate_m_s - planned_rate).abs() > band {
            self.off_plan = self.off_plan.saturating_add(1);
        } else {
            self.off_plan = 0;
        }
    }

    /// Stores the rate the limiter planned at `now`, m/s (a non-finite rate is stored as
    /// no plan).
    pub fn planned(&mut self, now: Tick, rate_m_s: f32) {
        if let Some(s) = self.planned.get_mut(slot(now)) {
            *s = rate_m_s.is_finite().then_some((now, rate_m_s));
        }
    }

    /// Whether the winch has been off plan for more than `winch_tracking_ticks` readings.
    pub fn off_plan(&self, cfg: &ValidConfig) -> bool {
        self.off_plan > cfg.config().winch_tracking_ticks
    }
}

impl Default for WinchMonitor {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    fn cfg() -> ValidConfig {
        Config::default().validate().unwrap()
    }

    fn reading(rate_m_s: f32, age_ticks: u32) -> Option<Reading<TetherReading>> {
        Some(Reading {
            value: TetherReading {
                length_m: 7_000.0,
                rate_m_s,
            },
            age_ticks,
        })
    }

    /// Runs the monitor over a plan and a measured rate per tick; returns the first tick
    /// at which it reports the winch off plan.
    fn first_off_plan(plan: impl Fn(u64) -> f32, measured: impl Fn(u64) -> f32) -> Option<u64> {
        let c = cfg();
        let mut m = WinchMonitor::new();
        (0..200u64).find(|&k| {
            m.check(Tick::new(k), reading(measured(k), 0), &c);
            m.planned(Tick::new(k), plan(k));
            m.off_plan(&c)
        })
    }

    /// A winch that follows the plan one tick late, even accelerating at the limit
    /// (2 m/s per tick at the defaults) with 0.4 m/s of error on top, is on plan.
    /// A reading off the plan by exactly the band is still on plan ("exceeds the
    /// band"); one f32 step beyond it counts. Catches `>` read as `>=` (a mutation run).
    #[test]
    fn the_band_edge_is_on_plan() {
        let c = cfg();
        let band =
            c.config().winch_tracking_tolerance_m_s + c.config().winch_accel_max_m_s2 * c.tick_s();
        let beyond = f32::from_bits(band.to_bits() + 1);
        assert_eq!(first_off_plan(|_| 0.0, |_| band), None);
        assert!(first_off_plan(|_| 0.0, |_| beyond).is_some());
    }

    #[test]
    fn following_winch_is_on_plan() {
        let plan = |k: u64| (2.0 * k as f32).min(50.0);
        let late = |k: u64| plan(k.saturating_sub(2)) + 0.4;
        assert_eq!(first_off_plan(plan, late), None);
    }

    /// A drum that stops dead at tick 40 while the plan cruises at 50 m/s: the first
    /// off-plan reading is tick 40 (rate 0 against the 50 m/s planned at 39), the fault
    /// rises `winch_tracking_ticks` (5) readings later, at tick 45.
    #[test]
    fn stalled_drum_detected_after_configured_ticks() {
        let plan = |_| 50.0;
        let measured = |k: u64| if k < 40 { 50.0 } else { 0.0 };
        assert_eq!(first_off_plan(plan, measured), Some(45));
    }

    /// A drum braking at the acceleration limit from tick 40 (rate 50 − 2(k − 40)):
    /// band 0.5 + 2 = 2.5 m/s, first exceeded at k = 42 (4 m/s off), fault 5 readings later
    /// at tick 47.
    #[test]
    fn braking_drum_detected_when_outside_one_tick_of_acceleration() {
        let plan = |_| 50.0;
        let measured = |k: u64| 50.0 - 2.0 * k.saturating_sub(40) as f32;
        assert_eq!(first_off_plan(plan, measured), Some(47));
    }

    /// A slipping drum: the plan holds (0 m/s) but the drum runs out at 3 m/s from tick 10.
    #[test]
    fn slipping_drum_detected() {
        let measured = |k: u64| if k < 10 { 0.0 } else { 3.0 };
        assert_eq!(first_off_plan(|_| 0.0, measured), Some(15));
    }

    /// An off-plan burst of `winch_tracking_ticks` readings does not raise the fault, and
    /// an on-plan reading resets the count.
    #[test]
    fn short_burst_is_tolerated() {
        let measured = |k: u64| {
            if (10..15).contains(&k) || (16..21).contains(&k) {
                9.0
            } else {
                0.0
            }
        };
        assert_eq!(first_off_plan(|_| 0.0, measured), None);
    }

    /// Readings with an age are compared with the plan of the tick before they were
    /// taken; a reading older than the history, a non-finite one or a missing one is no
    /// evidence (the count neither rises nor resets).
    #[test]
    fn aged_missing_and_non_finite_readings() {
        let c = cfg();
        let mut m = WinchMonitor::new();
        for k in 0..20u64 {
            m.planned(Tick::new(k), k as f32);
        }
        // Taken at tick 17 (age 3 at tick 20): compared with the plan of tick 16.
        m.check(Tick::new(20), reading(16.0, 3), &c);
        assert_eq!(m.off_plan, 0);
        m.check(Tick::new(20), reading(19.0, 3), &c);
        assert_eq!(m.off_plan, 1);
        m.check(Tick::new(20), reading(0.0, 12), &c);
        m.check(Tick::new(20), reading(f32::NAN, 0), &c);
        m.check(Tick::new(20), None, &c);
        assert_eq!(m.off_plan, 1);
        m.check(Tick::new(0), reading(0.0, 0), &c);
        assert_eq!(m.off_plan, 1, "no plan before tick 0");
    }
}
