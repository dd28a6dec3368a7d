//! How a run ended, as a type: the first thing `tether-sim` shows and what its exit code
//! carries.
//!
//! A run is *nominal* only when every commanded maneuver flew as commanded: each engage
//! telecommand was accepted, no law was stopped by a fault, the controller never went to
//! safe mode, the plant reached the end of the run, and nobody interrupted it. Anything
//! else is the run's [`Outcome`](crate::outcome::Outcome), with what happened, why and when. The outcome is read
//! from the controller's own command log (its records are the decisions it took) and from
//! how the plant and the runner stopped, so it cannot disagree with the log.
//!
//! Precedence when more than one thing happened: an interruption, then how the plant
//! stopped (surface, a plant that could not advance), then the first departure from the
//! commands in time (refusal, stop, safe mode). Every departure is also listed in the
//! summary's timeline of modes.

use serde::{Deserialize, Serialize};
use std::fmt;
use tether_controller::log::{CommandKind, Reason, Record, Verdict};
use tether_controller::{ModeKind, Rejection};

use crate::logbook::mode_name;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Outcome {
    /// Every commanded maneuver flew as commanded, to the end of the run.
    Nominal,
    /// A commanded law was refused at engagement.
    LawRefused {
        /// The maneuver asked for.
        maneuver: String,
        /// The controller's reason.
        reason: String,
        /// When, s.
        t_s: f64,
    },
    /// A law that was flying was stopped by a fault (the mode went to hold).
    LawStopped {
        /// The maneuver that was flying.
        maneuver: String,
        /// The fault that stopped it.
        reason: String,
        /// When, s.
        t_s: f64,
    },
    /// The controller went to safe mode on an over-limit condition.
    SafeMode {
        /// The limit that was exceeded.
        reason: String,
        /// When, s.
        t_s: f64,
    },
    /// An end mass reached the central body's surface: the run ended there.
    SurfaceReached {
        /// Which mass.
        mass: String,
        /// When, s.
        t_s: f64,
    },
    /// The plant could not be advanced (non-finite state, step size collapse): the run
    /// ended there.
    PlantStopped {
        /// The plant's reason.
        reason: String,
        /// When, s.
        t_s: f64,
    },
    /// The averaged model's propagation stopped before the end (`--model averaged`).
    AveragedStopped {
        /// Why.
        reason: String,
        /// When, s.
        t_s: f64,
    },
    /// The run was interrupted (SIGINT or SIGTERM): the outputs hold what was flown.
    Interrupted {
        /// Simulated time reached, s.
        t_s: f64,
    },
}

impl Outcome {
    /// Whether the run flew as commanded.
    pub fn is_nominal(&self) -> bool {
        matches!(self, Self::Nominal)
    }

    /// Stable kebab-case name of the kind, for counting (Monte Carlo) and scripts.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Nominal => "nominal",
            Self::LawRefused { .. } => "law-refused",
            Self::LawStopped { .. } => "law-stopped",
            Self::SafeMode { .. } => "safe-mode",
            Self::SurfaceReached { .. } => "surface-reached",
            Self::PlantStopped { .. } => "plant-stopped",
            Self::AveragedStopped { .. } => "averaged-stopped",
            Self::Interrupted { .. } => "interrupted",
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = |t: &f64| When(*t);
        match self {
            Self::Nominal => write!(f, "NOMINAL: every commanded maneuver flew as commanded"),
            Self::LawRefused {
                maneuver,
                reason,
                t_s,
            } => write!(
                f,
                "LAW REFUSED: {maneuver} refused at {}: {reason}",
                at(t_s)
            ),
            Self::LawStopped {
                maneuver,
                reason,
                t_s,
            } => write!(
                f,
                "LAW STOPPED: {maneuver} stopped at {}: {reason}",
                at(t_s)
            ),
            Self::SafeMode { reason, t_s } => {
                write!(f, "SAFE MODE: entered at {}: over limit {reason}", at(t_s))
            }
            Self::SurfaceReached { mass, t_s } => {
                write!(f, "SURFACE REACHED: {mass} hit the surface at {}", at(t_s))
            }
            Self::PlantStopped { reason, t_s } => {
                write!(f, "PLANT STOPPED: at {}: {reason}", at(t_s))
            }
            Self::AveragedStopped { reason, t_s } => {
                write!(f, "AVERAGED MODEL STOPPED: at {}: {reason}", at(t_s))
            }
            Self::Interrupted { t_s } => {
                write!(f, "INTERRUPTED: stopped by a signal at {}", at(t_s))
            }
        }
    }
}

/// A time for people: seconds, with hours or days beside long ones.
struct When(f64);

impl fmt::Display for When {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = self.0;
        if t >= 2.0 * 86_400.0 {
            write!(f, "t = {t:.1} s ({:.2} d)", t / 86_400.0)
        } else if t >= 7_200.0 {
            write!(f, "t = {t:.1} s ({:.2} h)", t / 3_600.0)
        } else {
            write!(f, "t = {t:.1} s")
        }
    }
}

/// One stretch of the run in one controller mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeSpan {
    /// The mode (`idle`, `hold`, `safe` or a maneuver name).
    pub mode: String,
    /// Start, s.
    pub from_s: f64,
    /// End, s (the end of the run for the last span).
    pub to_s: f64,
    /// Why the mode was entered (the log record's reason; `boot` for the first span).
    pub entered_by: String,
}

impl ModeSpan {
    /// Whether a law flew in this span (a maneuver mode).
    pub fn is_maneuver(&self) -> bool {
        ModeKind::ALL
            .iter()
            .any(|k| k.name() == self.mode && k.is_maneuver())
    }
}

/// The modes actually flown, from the command log's records (mode after each record),
/// starting in idle at t = 0 and closed at `end_s`.
pub fn timeline(records: &[Record], tick_s: f64, end_s: f64) -> Vec<ModeSpan> {
    let mut spans = vec![ModeSpan {
        mode: mode_name(0).to_owned(),
        from_s: 0.0,
        to_s: end_s,
        entered_by: "boot".to_owned(),
    }];
    for r in records {
        let mode = mode_name(r.mode_code);
        let t = r.tick.count() as f64 * tick_s;
        let Some(last) = spans.last_mut() else { break };
        if last.mode == mode {
            continue;
        }
        last.to_s = t;
        spans.push(ModeSpan {
            mode: mode.to_owned(),
            from_s: t,
            to_s: end_s,
            entered_by: crate::logbook::reason_name(&r.reason),
        });
    }
    spans.retain(|s| s.to_s > s.from_s || s.from_s >= end_s);
    spans
}

/// The first departure from the commands in the log: a refused engage, a law stopped by a
/// fault, or safe mode (`None` when the log has none).
pub fn first_departure(records: &[Record], tick_s: f64) -> Option<Outcome> {
    let mut mode_before = 0u8;
    for r in records {
        let t_s = r.tick.count() as f64 * tick_s;
        let flying = is_maneuver_code(mode_before);
        let departure = match r.reason {
            Reason::Telecommand(CommandKind::Engage(code), Verdict::Rejected(why)) => {
                Some(Outcome::LawRefused {
                    maneuver: mode_name(code).to_owned(),
                    reason: rejection_text(why),
                    t_s,
                })
            }
            Reason::Stop(why) if flying => Some(Outcome::LawStopped {
                maneuver: mode_name(mode_before).to_owned(),
                reason: why.name().to_owned(),
                t_s,
            }),
            Reason::OverLimit(limit) => Some(Outcome::SafeMode {
                reason: limit.name().to_owned(),
                t_s,
            }),
            Reason::Law
            | Reason::Telecommand(..)
            | Reason::Stop(_)
            | Reason::TargetReached
            | Reason::OrbitUpdate(_) => None,
        };
        if departure.is_some() {
            return departure;
        }
        mode_before = r.mode_code;
    }
    None
}

fn is_maneuver_code(code: u8) -> bool {
    ModeKind::from_code(code).is_some_and(ModeKind::is_maneuver)
}

fn rejection_text(why: Rejection) -> String {
    match why {
        Rejection::LawRefused(reason) => reason.name().to_owned(),
        Rejection::InSafe => "the controller is in safe mode".to_owned(),
        Rejection::LimitActive(limit) => format!("{}({})", why.name(), limit.name()),
        Rejection::NotInSafe | Rejection::BadOrbit | Rejection::Superseded => why.name().to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tether_controller::Faults;
    use tether_controller::{Limit, StopReason};
    use tether_controller::{Tick, WinchCommand};

    fn record(tick: u64, mode_code: u8, reason: Reason) -> Record {
        Record {
            tick: Tick::new(tick),
            sequence: 0,
            mode_code,
            command: WinchCommand::Hold,
            step_m_s: 0.0,
            reason,
            faults: Faults::default(),
            alpha_rad: 0.0,
            true_anomaly_rad: 0.0,
            length_m: 1.0,
        }
    }

    fn engage(tick: u64, code: u8, verdict: Verdict) -> Record {
        let mode = if verdict == Verdict::Accepted {
            code
        } else {
            0
        };
        record(
            tick,
            mode,
            Reason::Telecommand(CommandKind::Engage(code), verdict),
        )
    }

    /// A refused engage is the outcome, with the law, the reason and the time.
    #[test]
    fn refused_engage_is_law_refused() {
        let log = [engage(
            100,
            4,
            Verdict::Rejected(Rejection::LawRefused(StopReason::PerigeeFloor)),
        )];
        assert_eq!(
            first_departure(&log, 0.1),
            Some(Outcome::LawRefused {
                maneuver: "raise-apsides".into(),
                reason: "PerigeeFloor".into(),
                t_s: 10.0
            })
        );
    }

    /// A stop while a law flies is a stopped law; the same stop raised in idle (no law
    /// flying) is not a departure.
    #[test]
    fn stop_counts_only_while_a_law_flies() {
        let idle_stop = record(0, 0, Reason::Stop(StopReason::StaleAlpha));
        assert_eq!(first_departure(&[idle_stop], 0.1), None);
        let log = [
            idle_stop,
            engage(100, 4, Verdict::Accepted),
            record(5_000, 1, Reason::Stop(StopReason::PerigeeFloor)),
        ];
        assert_eq!(
            first_departure(&log, 0.1),
            Some(Outcome::LawStopped {
                maneuver: "raise-apsides".into(),
                reason: "PerigeeFloor".into(),
                t_s: 500.0
            })
        );
    }

    /// Safe mode is a departure in any mode; a reached target is not.
    #[test]
    fn safe_mode_is_a_departure_target_reached_is_not() {
        let done = [
            engage(0, 2, Verdict::Accepted),
            record(50, 1, Reason::TargetReached),
        ];
        assert_eq!(first_departure(&done, 0.1), None);
        let safe = [record(20, 10, Reason::OverLimit(Limit::Tension))];
        assert_eq!(
            first_departure(&safe, 0.1).map(|o| o.kind()),
            Some("safe-mode")
        );
    }

    /// The timeline starts in idle at boot and follows each mode change to the end.
    #[test]
    fn timeline_follows_mode_changes() {
        let log = [
            engage(100, 4, Verdict::Accepted),
            record(5_000, 1, Reason::Stop(StopReason::PerigeeFloor)),
        ];
        let spans = timeline(&log, 0.1, 1_000.0);
        let modes: Vec<(&str, f64, f64)> = spans
            .iter()
            .map(|s| (s.mode.as_str(), s.from_s, s.to_s))
            .collect();
        assert_eq!(
            modes,
            [
                ("idle", 0.0, 10.0),
                ("raise-apsides", 10.0, 500.0),
                ("hold", 500.0, 1_000.0)
            ]
        );
        assert!(spans[1].is_maneuver() && !spans[2].is_maneuver());
    }
}
