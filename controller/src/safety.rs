//! Fault checks: stale, non-finite and over-limit inputs, and the averaging condition.
//!
//! Summary: each tick [`check`](crate::safety::check) sets one bit per condition in [`Faults`](crate::safety::Faults); the
//! controller turns them into mode events in the one priority order of [`FAULT_PRIORITY`](crate::safety::FAULT_PRIORITY):
//! over-limit (tension, spin rate, winch off plan → safe), non-finite input (→ hold,
//! flagged), stale α, stale length, stale orbit (→ hold). A law is then refused or stopped
//! by [`stopping_fault`](crate::safety::stopping_fault): the stop bits of that table, then an α tracker
//! that has not converged (laws that use α or α̇), then the averaging condition (orbit
//! laws), then the active law's own refusal.
//!
//! Algorithm: a reading is stale when none arrived within its timeout. The averaging
//! condition ([`spin_fast_enough`](crate::safety::spin_fast_enough)) is |α̇_slow| ≥ `averaging_ratio_min`·ḟ_max
//! with the slowest spin the law will fly and the largest ḟ of the orbit (at perigee).
//! Between the tidal torques the spin momentum h_s = λ₁λ₂l²(φ̇ + α̇) of Eq 7 is conserved
//! (Eq 6 times l reads d/dt[l²(φ̇ + α̇)] = l·(gravity-gradient torque), which averages
//! out over a spin), so with |α̇| ≫ |φ̇| the spin rate at length L is
//! α̇(L) = α̇(l)·(l/L)² = h_s/(λ₁λ₂L²): the slowest spin is at the longest length L_max
//! the law commands, α̇_slow = α̇·(l/L_max)². The bang-bang laws of Tables 3 and 4
//! command l_max; the keeping laws of Section V.B only the length their force needs at
//! apogee (`controller/averaging.rs`). With no orbit law active the bit refers to l_max.
//!
//! A winch off plan (stalled or slipping, detected by `winch_monitor.rs`) is an over-limit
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
use crate::maneuver::Maneuver;
use crate::mode::{Limit, StopReason};

/// Active fault conditions, one bit each (stable: stored in every log record).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Faults(pub u16);

impl Faults {
    /// α not measured within `alpha_timeout_ticks`.
    pub const STALE_ALPHA: u16 = 1 << 0;
    /// No winch encoder reading within `length_timeout_ticks`.
    pub const STALE_LENGTH: u16 = 1 << 1;
    /// No orbit data within `orbit_timeout_ticks`: no usable orbit, and no update of that
    /// age being converted (while the first one is, the laws are refused for want of an
    /// orbit, but nothing is stale).
    pub const STALE_ORBIT: u16 = 1 << 2;
    /// A NaN or ∞ arrived in an input this tick.
    pub const NON_FINITE: u16 = 1 << 3;
    /// Tension above `tension_max_n`.
    pub const TENSION: u16 = 1 << 4;
    /// |α̇| above `spin_rate_max_rad_s`.
    pub const SPIN_RATE: u16 = 1 << 5;
    /// |α̇| not ≫ |ḟ|: orbit laws refused (judged on a converged spin and a known orbit).
    pub const SPIN_TOO_SLOW: u16 = 1 << 6;
    /// The winch does not follow the planned reel rate (`winch_monitor.rs`).
    pub const WINCH_TRACKING: u16 = 1 << 7;
    /// The winch limiter overrode the law's command this tick to stop inside a length
    /// limit (`Limited::length_override`). Set in law records only, never among the
    /// faults the next tick compares with: it raises no event and has no effect.
    pub const LENGTH_OVERRIDE: u16 = 1 << 8;
    /// Every defined bit: a log record with any other bit set was not written by this
    /// controller.
    pub const DEFINED: u16 = Self::STALE_ALPHA
        | Self::STALE_LENGTH
        | Self::STALE_ORBIT
        | Self::NON_FINITE
        | Self::TENSION
        | Self::SPIN_RATE
        | Self::SPIN_TOO_SLOW
        | Self::WINCH_TRACKING
        | Self::LENGTH_OVERRIDE;

    /// Whether every bit of `bits` is set.
    pub const fn contains(self, bits: u16) -> bool {
        self.0 & bits == bits
    }

    /// Bits set now that were clear in `before`.
    pub const fn newly_set(self, before: Faults) -> Faults {
        Faults(self.0 & !before.0)
    }

    /// The first entry of [`FAULT_PRIORITY`] whose bit is set.
    pub fn first_effect(self) -> Option<Effect> {
        if self.0 & (OVER_LIMIT_BITS | STOP_BITS) == 0 {
            return None;
        }
        FAULT_PRIORITY
            .iter()
            .find(|(bit, _)| self.contains(*bit))
            .map(|&(_, effect)| effect)
    }

    /// The highest-priority over-limit condition among these faults.
    pub fn over_limit(self) -> Option<Limit> {
        if self.0 & OVER_LIMIT_BITS == 0 {
            return None;
        }
        FAULT_PRIORITY
            .iter()
            .find_map(|&(bit, effect)| match effect {
                Effect::OverLimit(l) if self.contains(bit) => Some(l),
                Effect::OverLimit(_) | Effect::Stop(_) => None,
            })
    }
}

/// The bits of [`FAULT_PRIORITY`] whose effect is an over-limit (`true`) or a stop
/// (`false`): with none of them set a search of the table finds nothing, so the searches
/// below return at once in the common tick without a fault (the same answers, fewer
/// instructions).
const fn priority_bits(table: &[(u16, Effect)], over_limit: bool) -> u16 {
    match table {
        [] => 0,
        [(bit, effect), rest @ ..] => {
            let own = if matches!(effect, Effect::OverLimit(_)) == over_limit {
                *bit
            } else {
                0
            };
            own | priority_bits(rest, over_limit)
        }
    }
}

/// The over-limit bits of [`FAULT_PRIORITY`].
const OVER_LIMIT_BITS: u16 = priority_bits(&FAULT_PRIORITY, true);
/// The stop bits of [`FAULT_PRIORITY`].
const STOP_BITS: u16 = priority_bits(&FAULT_PRIORITY, false);

/// What a fault condition does to the mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Effect {
    /// Safe mode: no law until the ground clears it.
    OverLimit(Limit),
    /// Stops the active law (the mode goes to hold) and refuses new ones.
    Stop(StopReason),
}

/// Every fault bit that is a mode event, with its effect, highest priority first: the one
/// table the controller reads. [`Faults::SPIN_TOO_SLOW`] is not an event but a law
/// admission condition, checked after these when a law is admitted or flown.
pub const FAULT_PRIORITY: [(u16, Effect); 7] = [
    (Faults::TENSION, Effect::OverLimit(Limit::Tension)),
    (Faults::SPIN_RATE, Effect::OverLimit(Limit::SpinRate)),
    (
        Faults::WINCH_TRACKING,
        Effect::OverLimit(Limit::WinchTracking),
    ),
    (Faults::NON_FINITE, Effect::Stop(StopReason::NonFinite)),
    (Faults::STALE_ALPHA, Effect::Stop(StopReason::StaleAlpha)),
    (Faults::STALE_LENGTH, Effect::Stop(StopReason::StaleLength)),
    (Faults::STALE_ORBIT, Effect::Stop(StopReason::StaleOrbit)),
];

/// The first reason that stops (or refuses) `maneuver`, if any, in priority order: the
/// stop bits of [`FAULT_PRIORITY`] among `faults`; then, for a law that uses α or α̇, a spin
/// estimate still settling ([`StopReason::NotConverged`]); then, for an orbit law,
/// `averaging` false ([`StopReason::SpinTooSlow`], see [`spin_fast_enough`]).
/// A reel-to uses neither α nor α̇: it flies while the tracker settles.
pub fn stopping_fault(
    maneuver: &Maneuver,
    faults: Faults,
    spin: Freshness,
    averaging: bool,
) -> Option<StopReason> {
    let generic = if faults.0 & STOP_BITS == 0 {
        None
    } else {
        FAULT_PRIORITY
            .iter()
            .find_map(|&(bit, effect)| match effect {
                Effect::Stop(r) if faults.contains(bit) => Some(r),
                Effect::Stop(_) | Effect::OverLimit(_) => None,
            })
    };
    let settling = (maneuver.uses_spin_estimate() && spin == Freshness::Settling)
        .then_some(StopReason::NotConverged);
    let slow = (maneuver.is_orbit_law() && !averaging).then_some(StopReason::SpinTooSlow);
    generic.or(settling).or(slow)
}

/// The averaging condition of the orbit laws (Section III: |α̇| ≫ |ḟ|) for a law whose
/// longest commanded length is `longest_m`, the tether now at `length_m`: the spin
/// estimate is fresh, an orbit is known and α̇·(l/L_max)² ≥ `averaging_ratio_min`·ḟ_max
/// (module doc). False on any NaN. Not inlined: it has three callers (the safety check,
/// the laws' admission and the averaging snapshot), and inlining it into them put the `controller/no-panic` text
/// 8 bytes over its 24 KiB budget (24 584 B); out of line it is 24 552 B, for 17
/// instructions on the Table 2 maximum (2 966 → 2 983 of 3 000).
#[inline(never)]
pub fn spin_fast_enough(
    spin: SpinEstimate,
    length_m: f32,
    longest_m: f32,
    orbit: Option<OrbitState>,
    cfg: &ValidConfig,
) -> bool {
    let c = cfg.config();
    let ratio = length_m / longest_m;
    let slowest = spin.rate_rad_s.abs() * ratio * ratio;
    let fast_enough =
        orbit.is_some_and(|o| slowest >= c.averaging_ratio_min * o.max_true_anomaly_rate_rad_s());
    spin.freshness == Freshness::Fresh && fast_enough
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
    /// Whether an orbit update younger than `orbit_timeout_ticks` is being converted
    /// (`kepler/staged.rs`): without a usable orbit, the orbit data is still not stale.
    pub orbit_arriving: bool,
    /// Whether the winch monitor finds the winch off plan (`winch_monitor.rs`).
    pub winch_off_plan: bool,
    /// The longest length the active orbit law commands, m (l_max when none is
    /// active): the reference of the averaging condition.
    pub longest_length_m: f32,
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
    if s.orbit.is_none() && !s.orbit_arriving {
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
    // Judged on a converged spin and a known orbit only: a settling tracker (every boot)
    // or a missing orbit is its own condition (`NotConverged`, `STALE_*`), not a spin found
    // too slow.
    let measured = fresh_spin && s.orbit.is_some();
    if measured && !spin_fast_enough(s.spin, s.tether.length_m, s.longest_length_m, s.orbit, cfg) {
        bits |= Faults::SPIN_TOO_SLOW;
    }
    Faults(bits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    /// An orbit update is non-finite when any of its numbers is NaN or ∞, a position and
    /// velocity fix as much as elements; finite ones are not. Catches the fix's test
    /// inverted (a mutation run deleted its `!` with every test green: every good fix
    /// would have stopped the law, and a NaN fix passed).
    #[test]
    fn any_nan_or_infinity_in_an_orbit_update_is_non_finite() {
        let fix = |position_m: [f64; 2], velocity_m_s: [f64; 2]| Inputs {
            orbit: Some(OrbitUpdate::Fix(crate::input::StateFix {
                position_m,
                velocity_m_s,
                epoch: Tick::new(0),
            })),
            ..Inputs::default()
        };
        let (r, v) = ([7.0e6, 1.0e5], [-100.0, 7.5e3]);
        assert!(!any_non_finite(&fix(r, v)));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for i in 0..4 {
                let (mut r, mut v) = (r, v);
                if i < 2 {
                    r[i] = bad;
                } else {
                    v[i - 2] = bad;
                }
                assert!(any_non_finite(&fix(r, v)), "component {i} = {bad}");
            }
        }
        let elements = |a: f64, m: f64| Inputs {
            orbit: Some(OrbitUpdate::Elements(Elements {
                semi_major_axis_m: a,
                eccentricity: 0.01,
                argument_of_perigee_rad: 0.0,
                mean_anomaly_rad: m,
                epoch: Tick::new(0),
            })),
            ..Inputs::default()
        };
        assert!(!any_non_finite(&elements(7.0e6, 0.2)));
        assert!(any_non_finite(&elements(f64::NAN, 0.2)));
        assert!(any_non_finite(&elements(7.0e6, f64::INFINITY)));
        assert!(!any_non_finite(&Inputs::default()));
    }

    /// The fault bits are the log format's (`docs/log-format.md`): each constant is its
    /// documented bit and `DEFINED` is exactly bits 0–8, so a record with any of them
    /// decodes and one with bits 9–15 does not. Catches a bit moved or dropped from
    /// `DEFINED` (a mutation run turned its last `|` into `&`, which drops bits 6 and 7,
    /// with every test green). `1 << 0` read as `1 >> 0` is the same value.
    #[test]
    fn fault_bits_are_the_documented_ones() {
        let bits = [
            Faults::STALE_ALPHA,
            Faults::STALE_LENGTH,
            Faults::STALE_ORBIT,
            Faults::NON_FINITE,
            Faults::TENSION,
            Faults::SPIN_RATE,
            Faults::SPIN_TOO_SLOW,
            Faults::WINCH_TRACKING,
            Faults::LENGTH_OVERRIDE,
        ];
        assert_eq!(bits, [1, 2, 4, 8, 16, 32, 64, 128, 256]);
        assert_eq!(Faults::DEFINED, 0x01FF);
    }
    use crate::input::{Elements, Reading};
    use crate::kepler::fixture::orbit_7000_km;
    use crate::time::Tick;

    /// The searches of the priority table with their early return agree with the plain
    /// search on every 16-bit fault word: the masks hold exactly the table's bits of
    /// each kind. Catches a bit left out of a mask (that fault would then be ignored).
    #[test]
    fn priority_searches_match_the_table_on_every_fault_word() {
        assert_eq!(
            OVER_LIMIT_BITS,
            Faults::TENSION | Faults::SPIN_RATE | Faults::WINCH_TRACKING
        );
        for word in 0..=u16::MAX {
            let f = Faults(word);
            let first = FAULT_PRIORITY
                .iter()
                .find(|(bit, _)| f.contains(*bit))
                .map(|&(_, e)| e);
            assert_eq!(f.first_effect(), first, "{word:#06x}");
            let limit = first.and_then(|_| {
                FAULT_PRIORITY.iter().find_map(|&(bit, e)| match e {
                    Effect::OverLimit(l) if f.contains(bit) => Some(l),
                    Effect::OverLimit(_) | Effect::Stop(_) => None,
                })
            });
            assert_eq!(f.over_limit(), limit, "{word:#06x}");
            let stop = FAULT_PRIORITY.iter().find_map(|&(bit, e)| match e {
                Effect::Stop(r) if f.contains(bit) => Some(r),
                Effect::Stop(_) | Effect::OverLimit(_) => None,
            });
            let got = stopping_fault(
                &Maneuver::ReelTo { length_m: 1.0 },
                f,
                Freshness::Fresh,
                true,
            );
            assert_eq!(got, stop, "{word:#06x}");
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
            orbit: Some(orbit_7000_km()),
            orbit_arriving: false,
            longest_length_m: 10_000.0,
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
        // The limit itself is allowed ("above `tension_max_n`"); the next f32 is not (a
        // mutation run made the comparison `>=` with every test green).
        let at = |value: f32| Inputs {
            tension_n: Some(Reading {
                value,
                age_ticks: 0,
            }),
            ..Inputs::default()
        };
        let limit = cfg.config().tension_max_n;
        let (at_limit, above) = (at(limit), at(f32::from_bits(limit.to_bits() + 1)));
        assert_eq!(
            check(
                &SafetyInputs {
                    inputs: &at_limit,
                    ..ok
                },
                &cfg
            ),
            Faults(0)
        );
        assert_eq!(
            check(
                &SafetyInputs {
                    inputs: &above,
                    ..ok
                },
                &cfg
            ),
            Faults(Faults::TENSION)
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
        assert_eq!(check(&stale, &cfg), Faults(Faults::STALE_ORBIT));
        // An update being converted is orbit data: not stale; the averaging condition is
        // judged only once an orbit is known.
        let arriving = SafetyInputs {
            orbit_arriving: true,
            ..stale
        };
        assert_eq!(check(&arriving, &cfg), Faults(0));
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
        assert_eq!(f, Faults(Faults::STALE_ALPHA));
        assert_eq!(
            Faults(Faults::STALE_ALPHA | Faults::STALE_ORBIT).newly_set(f),
            Faults(Faults::STALE_ORBIT)
        );
    }

    /// A settling spin estimate (measured, not converged: the first ticks of every boot)
    /// is no stale-α fault, and no spin-too-slow either: the orbit laws wait for it as
    /// `NotConverged`. Catches the spin-too-slow bit every log carried at t = 0.
    #[test]
    fn settling_spin_is_not_stale() {
        let cfg = Config::default().validate().unwrap();
        let (spin, tether) = fresh(0.5, 10_000.0);
        let inputs = Inputs::default();
        let settling = SafetyInputs {
            inputs: &inputs,
            spin: SpinEstimate {
                freshness: Freshness::Settling,
                ..spin
            },
            tether,
            orbit: Some(orbit_7000_km()),
            orbit_arriving: false,
            winch_off_plan: false,
            longest_length_m: 10_000.0,
        };
        assert_eq!(check(&settling, &cfg), Faults(0));
    }

    /// The averaging condition refers the spin to the law's longest length: 0.02 rad/s
    /// at 10 km is 18.4·ḟ_max (too slow against 20) referred to 10 km, but referred to
    /// 9 km it is 0.02·(10/9)² = 0.0247 rad/s = 22.7·ḟ_max: fast enough.
    #[test]
    fn averaging_refers_to_the_longest_length() {
        let cfg = Config::default().validate().unwrap();
        let (spin, _) = fresh(0.02, 10_000.0);
        let o = Some(orbit_7000_km());
        assert!(!spin_fast_enough(spin, 10_000.0, 10_000.0, o, &cfg));
        assert!(spin_fast_enough(spin, 10_000.0, 9_000.0, o, &cfg));
        assert!(!spin_fast_enough(spin, 10_000.0, 9_000.0, None, &cfg));
        assert!(!spin_fast_enough(spin, f32::NAN, 9_000.0, o, &cfg));
    }

    /// The one priority order: over-limit before stops, tension first; a stop bit before
    /// a settling tracker before the averaging condition; a reel-to flies while the
    /// tracker settles and without the averaging; a spin law needs no averaging.
    #[test]
    fn one_priority_order() {
        let all = Faults(Faults::DEFINED);
        assert_eq!(all.over_limit(), Some(Limit::Tension));
        assert_eq!(
            Faults(Faults::SPIN_RATE | Faults::WINCH_TRACKING).over_limit(),
            Some(Limit::SpinRate)
        );
        assert_eq!(Faults(Faults::STALE_ORBIT).over_limit(), None);
        assert_eq!(
            Faults(Faults::STALE_ALPHA | Faults::NON_FINITE).first_effect(),
            Some(Effect::Stop(StopReason::NonFinite))
        );
        let raise = Maneuver::RaiseApsides;
        let reel = Maneuver::ReelTo { length_m: 5_000.0 };
        let spin_up = Maneuver::SpinUp {
            target_rate_rad_s: 0.3,
        };
        let none = Faults(0);
        let stale = Faults(Faults::STALE_LENGTH);
        let settling = Freshness::Settling;
        assert_eq!(
            stopping_fault(&raise, stale, settling, false),
            Some(StopReason::StaleLength)
        );
        assert_eq!(
            stopping_fault(&raise, none, settling, false),
            Some(StopReason::NotConverged)
        );
        assert_eq!(
            stopping_fault(&raise, none, Freshness::Fresh, false),
            Some(StopReason::SpinTooSlow)
        );
        assert_eq!(stopping_fault(&raise, none, Freshness::Fresh, true), None);
        assert_eq!(stopping_fault(&reel, none, settling, false), None);
        assert_eq!(
            stopping_fault(&spin_up, none, settling, false),
            Some(StopReason::NotConverged)
        );
        assert_eq!(
            stopping_fault(&spin_up, none, Freshness::Fresh, false),
            None
        );
    }
}
