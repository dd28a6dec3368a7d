//! Reel to length: move the tether to a commanded length and hold it there, the ordinary
//! deployment or retrieval (and the paper's Fig 6 case, a retrieval 10 → 4 km whose
//! energy jump is the winch's work, Eqs 16–19).
//!
//! Summary: the law's target is the commanded length itself; the winch limiter moves
//! toward it inside the rate and acceleration limits and decelerates to stop on it.
//! The maneuver has arrived when the length is within `reel_tolerance_m` of the target
//! and the planned rate is within one tick of acceleration (a·Δt) of zero, so the winch
//! stops within that tick; the controller then logs `TargetReached` and holds.
//!
//! I/O: in, the commanded length, the length estimate and the limiter's planned rate;
//! out, a [`LawOutput`](crate::law::LawOutput) (the commanded length, efficiency 1) or
//! [`StopReason::LengthOutOfRange`](crate::mode::StopReason::LengthOutOfRange), and
//! whether the maneuver has arrived.
//!
//! Parameters: `tether_min_m`, `tether_max_m`, `reel_tolerance_m`,
//! `winch_accel_max_m_s2`, the tick period.
//!
//! Assumptions and limitations: not an orbit law (no averaging condition); the spin
//! rate grows about as 1/l² while retrieving (h_s nearly conserved), so the spin-rate
//! and tension limits of `safety.rs` apply as to every mode. A length outside
//! [l_min, l_max] is refused, not clamped: the operator asked for something the winch
//! cannot do.

use super::{LawOutput, LawResult};
use crate::config::ValidConfig;
use crate::mode::StopReason;

/// The reel-to law this tick: the target length, and efficiency 1 (no switching).
///
/// # Errors
/// [`StopReason::LengthOutOfRange`] when `length_m` is outside [l_min, l_max] (or NaN).
pub fn fly(length_m: f32, cfg: &ValidConfig) -> LawResult {
    let c = cfg.config();
    if !(length_m >= c.tether_min_m && length_m <= c.tether_max_m) {
        return Err(StopReason::LengthOutOfRange);
    }
    Ok(LawOutput {
        target_length_m: length_m,
        efficiency: 1.0,
    })
}

/// Whether the tether at `length_m` with the planned rate `planned_rate_m_s` has arrived
/// at `target_m` (module doc).
pub fn arrived(target_m: f32, length_m: f32, planned_rate_m_s: f32, cfg: &ValidConfig) -> bool {
    let c = cfg.config();
    (length_m - target_m).abs() <= c.reel_tolerance_m
        && planned_rate_m_s.abs() <= c.winch_accel_max_m_s2 * cfg.tick_s()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    /// Inside [4, 10] km the target is the length itself; outside, or NaN, refused.
    #[test]
    fn target_inside_range_outside_refused() {
        let cfg = Config::default().validate().unwrap();
        for l in [4_000.0, 6_500.0, 10_000.0] {
            assert_eq!(fly(l, &cfg).map(|o| o.target_length_m), Ok(l));
        }
        for l in [3_999.0, 10_000.5, f32::NAN, f32::INFINITY] {
            assert_eq!(fly(l, &cfg), Err(StopReason::LengthOutOfRange), "{l}");
        }
    }

    /// Arrival needs both: within 1 m of the target, and a planned rate the winch stops
    /// from in one tick (≤ a·Δt = 2 m/s at the defaults).
    #[test]
    fn arrival_needs_length_and_rate() {
        let cfg = Config::default().validate().unwrap();
        assert!(arrived(4_000.0, 4_000.9, -1.9, &cfg));
        assert!(!arrived(4_000.0, 4_001.1, 0.0, &cfg));
        assert!(!arrived(4_000.0, 4_000.0, -2.1, &cfg));
        assert!(!arrived(4_000.0, f32::NAN, 0.0, &cfg));
    }
}
