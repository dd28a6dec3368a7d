//! The commanded-rate profile the log records: what lets a reader rebuild the winch
//! command of every tick from the law records alone.
//!
//! Summary: a law record holds the tick's signed rate v and a per-tick step s; until the
//! next law record the command of each tick is the previous one plus s, in `f32` (`v + s`,
//! then `v + s + s`, …). The controller keeps the rate this predicts for the next tick
//! and writes a law record only when the command is not that rate, bit for bit (or when
//! the direction changes), so the flight cost per tick is one comparison and, while the
//! profile holds, one addition.
//!
//! Algorithm: the limiter (`winch.rs`) slews by exactly ±a·Δt (its `prev ± a * dt`,
//! the same `f32` operations as `v + s` with s = ±a·Δt), cruises at ±v_max and holds at 0,
//! so the step written is 0 for a hold or a rate at ±v_max, else ±a·Δt in the direction
//! the rate just moved. The deceleration before a target or a limit follows the stopping
//! speed, which differs from the slew in the last bits: there the profile misses and a
//! record is written every tick or two (the log's size per day is in BENCHMARKS.md).
//! A reader replays the same additions ([`Profile::next_rate`]), so the rebuilt rate is
//! the commanded one exactly, not to a tolerance.

/// The rate profile in force since the last law record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Profile {
    next_m_s: f32,
    step_m_s: f32,
}

impl Profile {
    /// The profile before the first command: the winch held (rate 0, step 0).
    pub const fn new() -> Self {
        Self {
            next_m_s: 0.0,
            step_m_s: 0.0,
        }
    }

    /// The profile a law record starts: rate `rate_m_s` at its tick, then `step_m_s` more
    /// each tick.
    pub fn starting(rate_m_s: f32, step_m_s: f32) -> Self {
        Self {
            next_m_s: rate_m_s + step_m_s,
            step_m_s,
        }
    }

    /// The per-tick step in force, m/s.
    pub const fn step_m_s(&self) -> f32 {
        self.step_m_s
    }

    /// The rate of the next tick without a law record, and the profile moved past it.
    pub fn next_rate(&mut self) -> f32 {
        let rate = self.next_m_s;
        self.next_m_s = rate + self.step_m_s;
        rate
    }

    /// Whether `rate_m_s` is the rate this profile predicts for this tick, bit for bit;
    /// when it is, the profile moves on to the next tick.
    pub fn follows(&mut self, rate_m_s: f32) -> bool {
        let hit = rate_m_s.to_bits() == self.next_m_s.to_bits();
        if hit {
            self.next_m_s = rate_m_s + self.step_m_s;
        }
        hit
    }

    /// The profile a law record for `rate_m_s` starts, after a tick at `prev_m_s`, on a
    /// winch of slew `accel_step_m_s` (a·Δt) and rate limit `rate_max_m_s`
    /// ([`step_for`]).
    pub fn restart(prev_m_s: f32, rate_m_s: f32, accel_step_m_s: f32, rate_max_m_s: f32) -> Self {
        Self::starting(
            rate_m_s,
            step_for(prev_m_s, rate_m_s, accel_step_m_s, rate_max_m_s),
        )
    }
}

/// The step a law record carries: 0 for a hold or a rate at ±v_max, else ±a·Δt in the
/// direction the rate moved from `prev_m_s` (0 if it did not move).
pub fn step_for(prev_m_s: f32, rate_m_s: f32, accel_step_m_s: f32, rate_max_m_s: f32) -> f32 {
    if rate_m_s == 0.0 || rate_m_s.abs().to_bits() == rate_max_m_s.to_bits() {
        0.0
    } else if rate_m_s > prev_m_s {
        accel_step_m_s
    } else if rate_m_s < prev_m_s {
        -accel_step_m_s
    } else {
        0.0
    }
}

/// Whether a writer can put `step_m_s` in a record: 0 or ±a·Δt, and 0 in a law record
/// whose rate is 0 or ±v_max.
pub fn step_is_written(
    step_m_s: f32,
    rate_m_s: f32,
    law: bool,
    accel_step_m_s: f32,
    rate_max_m_s: f32,
) -> bool {
    let zero = step_m_s.to_bits() == 0;
    let slew = step_m_s.abs().to_bits() == accel_step_m_s.to_bits() && accel_step_m_s != 0.0;
    let at_rest_or_cruise = rate_m_s == 0.0 || rate_m_s.abs().to_bits() == rate_max_m_s.to_bits();
    zero || (slew && !(law && at_rest_or_cruise))
}
