//! The decisions of a run a reader looks for, from the command log: mode changes,
//! refusals, safe mode and faults. The plots mark them, the report lists them and `-v`
//! prints them.

use crate::logbook::{fault_names, mode_name, reason_name};
use tether_controller::Faults;
use tether_controller::log::{Reason, Record};

/// What kind of decision an event is (the plots colour their markers by it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum EventKind {
    /// The mode changed (a telecommand accepted, a target reached).
    Mode,
    /// A telecommand or an orbit update was refused.
    Refusal,
    /// A fault was raised or stopped a law.
    Fault,
    /// The controller went to safe mode.
    Safe,
}

impl EventKind {
    /// Every kind, in the order of the plots' legend.
    pub const ALL: [Self; 4] = [Self::Mode, Self::Refusal, Self::Fault, Self::Safe];

    /// The name the legend and the report use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mode => "mode change",
            Self::Refusal => "refusal",
            Self::Fault => "fault",
            Self::Safe => "safe mode",
        }
    }
}

/// One decision of the controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// When, s.
    pub t_s: f64,
    /// What kind.
    pub kind: EventKind,
    /// The mode after it.
    pub mode: &'static str,
    /// What happened, as the log tool names it.
    pub text: String,
}

/// The fault bits that are events when raised: every bit but the averaging condition
/// (`Faults::SPIN_TOO_SLOW`), which the controller keeps as a law admission condition,
/// not a fault (its `FAULT_PRIORITY`): a spin law flies with it set from boot to the end
/// (`spin-up`), and the refusals and stops it causes are events by their own reasons.
const EVENT_FAULTS: u16 = !(Faults::SPIN_TOO_SLOW | Faults::LENGTH_OVERRIDE);

/// The kind of one record's decision, or `None` for a record that decides nothing a
/// reader looks for (a law's direction change, an accepted orbit update).
fn kind_of(r: &Record, mode_changed: bool, new_faults: Faults) -> Option<EventKind> {
    let refused = matches!(r.reason, Reason::Telecommand(_, v) | Reason::OrbitUpdate(v)
        if v != tether_controller::log::Verdict::Accepted);
    if matches!(r.reason, Reason::OverLimit(_)) {
        Some(EventKind::Safe)
    } else if matches!(r.reason, Reason::Stop(_)) || new_faults.0 != 0 {
        Some(EventKind::Fault)
    } else if refused {
        Some(EventKind::Refusal)
    } else if mode_changed || matches!(r.reason, Reason::Telecommand(..)) {
        Some(EventKind::Mode)
    } else {
        None
    }
}

/// The events of a log's records, in order (the controller boots in idle without faults).
pub fn of_records(records: &[Record], tick_s: f64) -> Vec<Event> {
    let mut finder = EventFinder::new(tick_s);
    records.iter().filter_map(|r| finder.push(r)).collect()
}

/// [`of_records`] of records pushed one at a time (a log read in bounded memory).
#[derive(Debug, Clone, Copy)]
pub struct EventFinder {
    tick_s: f64,
    mode_before: u8,
    faults_before: Faults,
}

impl EventFinder {
    /// Before the first record: idle, no faults, ticks of `tick_s` seconds.
    pub fn new(tick_s: f64) -> Self {
        Self {
            tick_s,
            mode_before: 0,
            faults_before: Faults::default(),
        }
    }

    /// The event of the next record, if it is one.
    pub fn push(&mut self, r: &Record) -> Option<Event> {
        let changed = r.mode_code != self.mode_before;
        let new_faults = Faults(r.faults.newly_set(self.faults_before).0 & EVENT_FAULTS);
        (self.mode_before, self.faults_before) = (r.mode_code, r.faults);
        let kind = kind_of(r, changed, new_faults)?;
        let mut text = reason_name(&r.reason);
        if changed {
            text += &format!(" → {}", mode_name(r.mode_code));
        }
        if new_faults.0 != 0 {
            text += &format!(" (fault raised: {})", fault_names(new_faults));
        }
        Some(Event {
            t_s: r.tick.count() as f64 * self.tick_s,
            kind,
            mode: mode_name(r.mode_code),
            text,
        })
    }
}

/// The events of a log's records, one line each (`t = 10 s  mode change  …`), under a
/// title line with the counts (what `-v` prints).
pub fn listing(records: &[Record], tick_s: f64) -> String {
    listing_of(records.len(), &of_records(records, tick_s))
}

/// [`listing`] of the `events` found in a log of `records` records.
pub fn listing_of(records: usize, events: &[Event]) -> String {
    let mut s = format!(
        "{records} log records, {} decisions (mode changes, refusals, faults, safe mode):\n",
        events.len()
    );
    for e in events {
        s += &format!(
            "  t = {:>12} s  {:<11}  {}\n",
            crate::output::report::round_us(e.t_s),
            e.kind.name(),
            e.text
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use tether_controller::log::{CommandKind, Verdict};
    use tether_controller::{Limit, Rejection, StopReason, Tick, WinchCommand};

    fn record(tick: u64, mode_code: u8, reason: Reason, faults: u16) -> Record {
        Record {
            tick: Tick::new(tick),
            sequence: 0,
            mode_code,
            command: WinchCommand::Hold,
            step_m_s: 0.0,
            reason,
            faults: Faults(faults),
            alpha_rad: 0.0,
            true_anomaly_rad: 0.0,
            length_m: 1.0,
        }
    }

    /// An engage, a refused engage, a fault that stops the law and safe mode are four
    /// events of their kinds; a law's own direction change is none. Catches a refusal
    /// drawn as a mode change, or the law's hundreds of reversals drowning the markers.
    #[test]
    fn decisions_become_events_of_their_kind() {
        let engage = |v| Reason::Telecommand(CommandKind::Engage(4), v);
        let refused = Verdict::Rejected(Rejection::LawRefused(StopReason::PerigeeFloor));
        let log = [
            record(10, 0, engage(refused), 0),
            record(20, 4, engage(Verdict::Accepted), 0),
            record(30, 4, Reason::Law, 0),
            record(
                40,
                1,
                Reason::Stop(StopReason::StaleAlpha),
                Faults::STALE_ALPHA,
            ),
            record(50, 10, Reason::OverLimit(Limit::Tension), Faults::TENSION),
        ];
        let events = of_records(&log, 0.1);
        let kinds: Vec<EventKind> = events.iter().map(|e| e.kind).collect();
        assert_eq!(
            kinds,
            [
                EventKind::Refusal,
                EventKind::Mode,
                EventKind::Fault,
                EventKind::Safe
            ]
        );
        assert!((events[1].t_s - 2.0).abs() < 1e-12);
        assert!(events[2].text.contains("stale-alpha"), "{}", events[2].text);
        assert_eq!(events[3].mode, "safe");
    }
}
