//! The scenario's timeline on the tick clock: telecommands due at each tick and the
//! injected fault windows active at each tick.

use crate::scenario::{FaultKind, Scenario};
use crate::sil::sensor::SensorFaults;
use tether_controller::Telecommand;

/// A fault window [from, to) on the tick timeline.
#[derive(Debug, Clone, Copy)]
struct FaultWindow {
    kind: FaultKind,
    from: u64,
    to: u64,
    magnitude: f64,
}

/// What the winch is made to do by injected faults this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchFaults {
    /// The drum does not turn (stall).
    pub stalled: bool,
    /// Fraction of the motor's rate lost to slip, in [0, 1].
    pub slip: f64,
}

/// Telecommands in tick order and the fault windows of a run.
#[derive(Debug)]
pub struct Timeline {
    telecommands: std::iter::Peekable<std::vec::IntoIter<(u64, Telecommand)>>,
    faults: Vec<FaultWindow>,
    not_sent_s: Vec<f64>,
}

impl Timeline {
    /// The timeline of `s` on a clock of `tick_s` for `ticks` ticks: each time rounded to
    /// the nearest tick; an orbit loss lasts to the end.
    pub fn new(s: &Scenario, tick_s: f64, ticks: u64) -> Self {
        let at_tick = |t_s: f64| (t_s / tick_s).round() as u64;
        let mut telecommands: Vec<(u64, Telecommand)> = s
            .telecommands
            .iter()
            .map(|tc| {
                (
                    at_tick(tc.at_s),
                    crate::scenario::telecommand(tc.command, tc.mode, tc.target),
                )
            })
            .collect();
        telecommands.sort_by_key(|(tick, _)| *tick);
        let not_sent_s = telecommands
            .iter()
            .filter(|(tick, _)| *tick >= ticks)
            .map(|(tick, _)| *tick as f64 * tick_s)
            .collect();
        let faults = s
            .faults
            .iter()
            .map(|f| FaultWindow {
                kind: f.kind,
                from: at_tick(f.at_s),
                to: if f.kind == FaultKind::OrbitLoss {
                    u64::MAX
                } else {
                    at_tick(f.at_s + f.duration_s)
                },
                magnitude: f.magnitude,
            })
            .collect();
        Self {
            telecommands: telecommands.into_iter().peekable(),
            faults,
            not_sent_s,
        }
    }

    /// The telecommand due at tick `k`, if any (one per tick; a later one waits).
    pub fn telecommand_due(&mut self, k: u64) -> Option<Telecommand> {
        if self.telecommands.peek().is_some_and(|(tick, _)| *tick <= k) {
            self.telecommands.next().map(|(_, tc)| tc)
        } else {
            None
        }
    }

    /// Times of the telecommands that fall after the run's end, s.
    pub fn not_sent_s(&self) -> &[f64] {
        &self.not_sent_s
    }

    /// Faults injected in the run.
    pub fn fault_count(&self) -> u64 {
        self.faults.len() as u64
    }

    fn active(&self, kind: FaultKind, k: u64) -> Option<&FaultWindow> {
        self.faults
            .iter()
            .find(|w| w.kind == kind && (w.from..w.to).contains(&k))
    }

    /// What the sensor model is told at tick `k`.
    pub fn sensor_faults(&self, k: u64) -> SensorFaults {
        SensorFaults {
            alpha_dropout: self.active(FaultKind::AlphaDropout, k).is_some(),
            tension_spike_n: self.active(FaultKind::TensionSpike, k).map(|w| w.magnitude),
            orbit_lost: self.active(FaultKind::OrbitLoss, k).is_some(),
            encoder_dropout: self.active(FaultKind::EncoderDropout, k).is_some(),
            encoder_nan: self.active(FaultKind::EncoderNan, k).is_some(),
            encoder_late_ticks: self
                .active(FaultKind::EncoderLate, k)
                .map(|w| w.magnitude.round() as u32),
            tension_late_ticks: self
                .active(FaultKind::TensionLate, k)
                .map(|w| w.magnitude.round() as u32),
        }
    }

    /// The reset starting at tick `k`, if any: the bytes of the tick's snapshot save that
    /// reach the flash and the ticks the computer stays off after tick `k`.
    pub fn reset_at(&self, k: u64) -> Option<(usize, u64)> {
        self.faults
            .iter()
            .find(|w| w.kind == FaultKind::Reset && w.from == k)
            .map(|w| (w.magnitude.round() as usize, w.to.saturating_sub(w.from)))
    }

    /// What the winch is made to do at tick `k`.
    pub fn winch_faults(&self, k: u64) -> WinchFaults {
        WinchFaults {
            stalled: self.active(FaultKind::WinchStall, k).is_some(),
            slip: self
                .active(FaultKind::WinchSlip, k)
                .map_or(0.0, |w| w.magnitude.clamp(0.0, 1.0)),
        }
    }
}
