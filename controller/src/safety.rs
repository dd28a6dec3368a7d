//! Fault checks: stale, non-finite and over-limit inputs, and the averaging condition.
//!
//! Summary: each tick [`check`](crate::safety::check) sets one bit per condition in [`Faults`](crate::safety::Faults); the
//! controller turns them into mode events in a fixed priority: over-limit (tension,
//! spin rate, winch off plan → safe), non-finite input (→ hold, flagged), stale α, stale length, stale
//! orbit (→ hold), spin too slow for the averaged model (orbit laws → hold), then the
//! active law's own refusal.
//!
//! Algorithm: a reading is stale when none arrived within its timeout. The averaging
//! condition is |α̇_slow| ≥ `averaging_ratio_min`·ḟ_max with the slowest spin of the
//! length range, α̇_slow = α̇·(l/l_max)² (h_s nearly conserved while l changes), and the
//! largest ḟ of the orbit (at perigee).
//!
//! A winch off plan (stalled or slipping, detected by `tracking.rs`) is an over-limit
//! condition, not a law stop: the hardware does not do what it is told, so no law may be
//! engaged until the ground clears safe mode (a stop would go to hold, from which any
//! telecommand re-engages a law), and `ClearSafe` is refused while the winch is still
//! off plan.
//!
//! Parameters: `tension_max_n`, `spin_rate_max_rad_s`, `averaging_ratio_min`, timeouts.
//! `Faults` is a `u16` with named bits rather than the `bitflags` crate: eight constants
//! and two methods, with a stable layout that the command log stores verbatim.

use crate::config::ValidConfig;
use crate::estimator::{Freshness, SpinEstimate, TetherEstimate};
use crate::input::{Inputs, OrbitUpdate};
use crate::kepler::OrbitState;

/// Active fault conditions, one bit each (stable: stored in every log record).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Faults(pub u16);

impl Faults {
    /// α not measured within `alpha_timeout_ticks`.
    pub const STALE_ALPHA: u16 = 1 << 0;
    /// No winch encoder reading within `length_timeout_ticks`.
    pub const STALE_LENGTH: u16 = 1 << 1;
    /// No usable orbit within `orbit_timeout_ticks`.
    pub const STALE_ORBIT: u16 = 1 << 2;
    /// A NaN or ∞ arrived in an input this tick.
    pub const NON_FINITE: u16 = 1 << 3;
    /// Tension above `tension_max_n`.
    pub const TENSION: u16 = 1 << 4;
    /// |α̇| above `spin_rate_max_rad_s`.
    pub const SPIN_RATE: u16 = 1 << 5;
    /// |α̇| not ≫ |ḟ|: orbit laws refused.
    pub const SPIN_TOO_SLOW: u16 = 1 << 6;
    /// The winch does not follow the planned reel rate (`tracking.rs`).
    pub const WINCH_TRACKING: u16 = 1 << 7;

    /// Whether every bit of `bits` is set.
    pub const fn contains(self, bits: u16) -> bool {
        self.0 & bits == bits
    }

    /// Bits set now that were clear in `before`.
    pub const fn newly_set(self, before: Faults) -> Faults {
        Faults(self.0 & !before.0)
    }
}

/// Whether any value in this tick's inputs is NaN or ∞.
pub fn any_non_finite(inputs: &Inputs) -> bool {
    let alpha = inputs.alpha_rad.is_some_and(|r| !r.value.is_finite());
    let tether = inputs
        .tether
        .is_some_and(|r| !(r.value.length_m.is_finite() && r.value.rate_m_s.is_finite()));
    let tension = inputs.tension_n.is_some_and(|r| !r.value.is_finite());
    let orbit = match inputs.orbit {
        None => false,
        Some(OrbitUpdate::Elements(e)) => ![
            e.semi_major_axis_m,
            e.eccentricity,
            e.argument_of_perigee_rad,
            e.mean_anomaly_rad,
        ]
        .iter()
        .all(|v| v.is_finite()),
        Some(OrbitUpdate::Fix(f)) => !f
            .position_m
            .iter()
            .chain(f.velocity_m_s.iter())
            .all(|v| v.is_finite()),
    };
    alpha || tether || tension || orbit
}

/// Everything the checks look at.
#[derive(Clone, Copy, Debug)]
pub struct SafetyInputs<'a> {
    /// This tick's raw inputs (non-finite values, tension).
    pub inputs: &'a Inputs,
    /// Spin estimate.
    pub spin: SpinEstimate,
    /// Tether estimate.
    pub tether: TetherEstimate,
    /// Orbit now, if a fresh one exists.
    pub orbit: Option<OrbitState>,
    /// Whether the winch monitor finds the winch off plan (`tracking.rs`).
    pub winch_off_plan: bool,
}

/// The fault conditions of this tick.
pub fn check(s: &SafetyInputs<'_>, cfg: &ValidConfig) -> Faults {
    let c = cfg.config();
    let mut bits = 0u16;
    if s.spin.freshness == Freshness::Stale {
        bits |= Faults::STALE_ALPHA;
    }
    if s.tether.freshness == Freshness::Stale {
        bits |= Faults::STALE_LENGTH;
    }
    if s.orbit.is_none() {
        bits |= Faults::STALE_ORBIT;
    }
    if any_non_finite(s.inputs) {
        bits |= Faults::NON_FINITE;
    }
    if s.winch_off_plan {
        bits |= Faults::WINCH_TRACKING;
    }
    if let Some(t) = s.inputs.tension_n
        && t.age_ticks < c.tension_timeout_ticks
        && t.value > c.tension_max_n
    {
        bits |= Faults::TENSION;
    }
    let fresh_spin = s.spin.freshness == Freshness::Fresh;
    if fresh_spin && !(s.spin.rate_rad_s.abs() <= c.spin_rate_max_rad_s) {
        bits |= Faults::SPIN_RATE;
    }
    let ratio = s.tether.length_m / c.tether_max_m;
    let slowest = s.spin.rate_rad_s.abs() * ratio * ratio;
    let fast_enough = s
        .orbit
        .is_some_and(|o| slowest >= c.averaging_ratio_min * o.max_true_anomaly_rate_rad_s());
    if !(fresh_spin && fast_enough) {
        bits |= Faults::SPIN_TOO_SLOW;
    }
    Faults(bits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::input::{Elements, Reading};
    use crate::time::Tick;

    fn orbit() -> OrbitState {
        OrbitState {
            mean_anomaly_rad: 0.0,
            true_anomaly_rad: 0.0,
            radius_m: 7.0e6,
            true_anomaly_rate_rad_s: 1.08e-3,
            semi_major_axis_m: 7.0e6,
            eccentricity: 0.0,
            argument_of_perigee_rad: 0.0,
            mean_motion_rad_s: 1.08e-3,
            max_true_anomaly_rate_rad_s: 1.08e-3,
        }
    }

    fn fresh(rate: f32, length: f32) -> (SpinEstimate, TetherEstimate) {
        (
            SpinEstimate {
                alpha_rad: 0.0,
                rate_rad_s: rate,
                freshness: Freshness::Fresh,
            },
            TetherEstimate {
                length_m: length,
                rate_m_s: 0.0,
                freshness: Freshness::Fresh,
            },
        )
    }

    /// A healthy state raises nothing; each bad input raises exactly its bit.
    #[test]
    fn each_condition_raises_its_bit() {
        let cfg = Config::default().validate().unwrap();
        let (spin, tether) = fresh(0.5, 10_000.0);
        let inputs = Inputs::default();
        let ok = SafetyInputs {
            inputs: &inputs,
            spin,
            tether,
            orbit: Some(orbit()),
            winch_off_plan: false,
        };
        assert_eq!(check(&ok, &cfg), Faults(0));
        let off_plan = SafetyInputs {
            winch_off_plan: true,
            ..ok
        };
        assert_eq!(check(&off_plan, &cfg), Faults(Faults::WINCH_TRACKING));

        let hot = Inputs {
            tension_n: Some(Reading {
                value: 2_500.0,
                age_ticks: 0,
            }),
            ..Inputs::default()
        };
        assert_eq!(
            check(&SafetyInputs { inputs: &hot, ..ok }, &cfg),
            Faults(Faults::TENSION)
        );
        let old = Inputs {
            tension_n: Some(Reading {
                value: 2_500.0,
                age_ticks: 10,
            }),
            ..Inputs::default()
        };
        assert_eq!(
            check(&SafetyInputs { inputs: &old, ..ok }, &cfg),
            Faults(0),
            "old tension ignored"
        );

        let (fast, _) = fresh(1.5, 10_000.0);
        assert_eq!(
            check(&SafetyInputs { spin: fast, ..ok }, &cfg),
            Faults(Faults::SPIN_RATE)
        );

        // 0.5 rad/s at 10 km referred to 10 km: ratio 460 ≫ 20; at 0.02 rad/s: 18.4 < 20.
        let (slow, _) = fresh(0.02, 10_000.0);
        assert_eq!(
            check(&SafetyInputs { spin: slow, ..ok }, &cfg),
            Faults(Faults::SPIN_TOO_SLOW)
        );

        let nan = Inputs {
            alpha_rad: Some(Reading {
                value: f32::NAN,
                age_ticks: 0,
            }),
            ..Inputs::default()
        };
        assert_eq!(
            check(&SafetyInputs { inputs: &nan, ..ok }, &cfg),
            Faults(Faults::NON_FINITE)
        );
        let el = Elements {
            semi_major_axis_m: f64::INFINITY,
            eccentricity: 0.0,
            argument_of_perigee_rad: 0.0,
            mean_anomaly_rad: 0.0,
            epoch: Tick::new(0),
        };
        let bad_orbit = Inputs {
            orbit: Some(OrbitUpdate::Elements(el)),
            ..Inputs::default()
        };
        assert!(
            check(
                &SafetyInputs {
                    inputs: &bad_orbit,
                    ..ok
                },
                &cfg
            )
            .contains(Faults::NON_FINITE)
        );

        let stale = SafetyInputs { orbit: None, ..ok };
        assert_eq!(
            check(&stale, &cfg),
            Faults(Faults::STALE_ORBIT | Faults::SPIN_TOO_SLOW)
        );
        let stale_spin = SpinEstimate {
            freshness: Freshness::Stale,
            ..spin
        };
        let f = check(
            &SafetyInputs {
                spin: stale_spin,
                ..ok
            },
            &cfg,
        );
        assert_eq!(f, Faults(Faults::STALE_ALPHA | Faults::SPIN_TOO_SLOW));
        assert_eq!(
            f.newly_set(Faults(Faults::STALE_ALPHA)),
            Faults(Faults::SPIN_TOO_SLOW)
        );
    }
}
