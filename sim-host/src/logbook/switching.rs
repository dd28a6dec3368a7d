use std::f64::consts::{FRAC_PI_2, PI, TAU};
use tether_controller::ModeKind;
use tether_controller::WinchCommand;
use tether_controller::log::{Reason, Record};

/// The ideal switching phases of a mode and which phase they refer to, if it has them:
/// f = 0, π for Table 3; f = π/2, 3π/2 for Table 4; α = 0, α1 ≈ π/2, π, α2 ≈ 3π/2 for
/// Table 2 (Eq 20's boundaries are within l/ρ of the quarter points).
fn ideal_phases(mode_code: u8) -> Option<(&'static str, &'static [f64])> {
    match ModeKind::from_code(mode_code)? {
        ModeKind::SpinUp | ModeKind::SpinDown => {
            Some(("alpha", &[0.0, FRAC_PI_2, PI, 3.0 * FRAC_PI_2]))
        }
        ModeKind::RaiseApsides | ModeKind::LowerApsides => Some(("f", &[0.0, PI])),
        ModeKind::AdvancePerigee | ModeKind::RegressPerigee => {
            Some(("f", &[FRAC_PI_2, 3.0 * FRAC_PI_2]))
        }
        ModeKind::Idle
        | ModeKind::Hold
        | ModeKind::KeepForce
        | ModeKind::Freeze
        | ModeKind::Safe
        | ModeKind::ReelTo => None,
    }
}

/// Signed distance from `phase` to the nearest of `ideal`, wrapped to (−π, π].
fn phase_error(phase: f64, ideal: &[f64]) -> f64 {
    ideal
        .iter()
        .map(|&p| (phase - p + PI).rem_euclid(TAU) - PI)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(f64::NAN)
}

/// One length transition of a bang-bang law: where it started and ended, and the error of
/// its midpoint against the nearest ideal switching phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// Tick the move started.
    pub start_tick: u64,
    /// Mode code.
    pub mode_code: u8,
    /// `alpha` or `f`.
    pub phase: &'static str,
    /// Midpoint phase of the transition, rad.
    pub mid_rad: f64,
    /// Midpoint minus the nearest ideal phase, rad.
    pub error_rad: f64,
}

/// The transitions of the bang-bang laws: from a law record that starts the winch moving
/// after a hold to the next law record that holds again, in one mode (the other records
/// between them, orbit updates among them, are not transition ends). Left out: the
/// engage transition (the one that starts at the tick its mode was entered, which moves
/// the tether from wherever it was to the law's first length, not at a switching point),
/// and trims (moves shorter than a tenth of the longest transition's length change:
/// encoder corrections at the end of a ramp).
pub fn switches(records: &[Record]) -> Vec<Switch> {
    let mut finder = SwitchFinder::default();
    for r in records {
        finder.push(r);
    }
    finder.finish()
}

/// [`switches`] of records pushed one at a time (a log read in bounded memory): keeps
/// the transitions' two end records only.
#[derive(Debug, Clone, Default)]
pub struct SwitchFinder {
    moves: Vec<(Record, Record)>,
    entered_tick: Option<u64>,
    previous_mode: Option<u8>,
    held: bool,
    start: Option<Record>,
}

impl SwitchFinder {
    /// Takes the next record of the log.
    pub fn push(&mut self, r: &Record) {
        if self.previous_mode != Some(r.mode_code) {
            self.entered_tick = Some(r.tick.count());
            self.previous_mode = Some(r.mode_code);
            self.start = None;
            self.held = matches!(r.command, WinchCommand::Hold);
        }
        if r.reason != Reason::Law {
            return;
        }
        let holds = matches!(r.command, WinchCommand::Hold);
        match (self.start, holds) {
            (None, false) if self.held => self.start = Some(*r),
            (Some(s), true) => {
                if Some(s.tick.count()) != self.entered_tick {
                    self.moves.push((s, *r));
                }
                self.start = None;
            }
            _ => {}
        }
        self.held = holds;
    }

    /// The transitions of the records pushed, trims left out.
    pub fn finish(self) -> Vec<Switch> {
        let longest = self
            .moves
            .iter()
            .map(|(s, e)| (e.length_m - s.length_m).abs())
            .fold(0.0f32, f32::max);
        self.moves
            .iter()
            .filter(|(s, e)| (e.length_m - s.length_m).abs() >= 0.1 * longest)
            .filter_map(|(s, e)| switch_of(s, e))
            .collect()
    }
}

/// The switch of a move from `start` to `end`, if its mode has ideal phases.
fn switch_of(start: &Record, end: &Record) -> Option<Switch> {
    let (phase, ideal) = ideal_phases(start.mode_code)?;
    let (a, b) = if phase == "f" {
        (
            f64::from(start.true_anomaly_rad),
            f64::from(end.true_anomaly_rad),
        )
    } else {
        (f64::from(start.alpha_rad), f64::from(end.alpha_rad))
    };
    let mid = (a + 0.5 * ((b - a + PI).rem_euclid(TAU) - PI)).rem_euclid(TAU);
    Some(Switch {
        start_tick: start.tick.count(),
        mode_code: start.mode_code,
        phase,
        mid_rad: mid,
        error_rad: phase_error(mid, ideal),
    })
}
