//! The controller: one fixed-work step per tick, sans-IO.
//!
//! Summary: [`Controller::step`](crate::controller::Controller::step) takes the tick and this tick's [`Inputs`](crate::input::Inputs) and returns
//! the [`Output`](crate::output::Output) (winch command and telemetry). It never reads a clock or touches
//! hardware. One step: estimator and winch monitor → orbit update → fault checks (once,
//! with the new orbit) → telecommand → fault events → active law → winch limiter → log
//! records. A law engaged this step is flown once, at its admission, and that output is
//! the step's target.
//!
//! Mode changes go through one function, `set_mode`, which logs each transition with
//! its reason; rejected telecommands and orbit updates are logged too. See `mode.rs` for
//! the transition table and `safety.rs` for the one fault-priority table.
//!
//! Bounded work: every loop in the step has a fixed count (Kepler and tidal Newton
//! steps, the efficiency quadrature, the limiter's history); nothing depends on data.

use crate::config::{SafeReaction, ValidConfig};
use crate::estimator::{Freshness, SpinEstimate, SpinTracker, TetherEstimate, TetherTracker};
use crate::fmt::info;
use crate::input::{Inputs, OrbitUpdate, Reading, Telecommand};
use crate::kepler::{Orbit, OrbitState};
use crate::law::{self, LawInputs, LawOutput, LawResult, Sense};
use crate::log::{CommandKind, CommandLog, Reason, Record, Verdict};
use crate::maneuver::Maneuver;
use crate::mode::{Event, Mode, Rejection, StopReason, next_mode};
use crate::output::{Output, WinchCommand};
use crate::safety::{self, Effect, Faults, SafetyInputs};
use crate::tidal::TidalModel;
use crate::time::Tick;
use crate::winch::WinchLimiter;
use crate::winch_monitor::WinchMonitor;

/// The reference length of the averaging condition for each law.
mod averaging;
/// The snapshot a reset restores from: save, checks, restore.
mod snapshot;

#[cfg(feature = "flash")]
pub use snapshot::flash::{RamFlash, RamFlashError, SnapshotStore, StoreError, block_on};
pub use snapshot::{Restored, SNAPSHOT_MAX_LEN, SNAPSHOT_VERSION, SaveError, Staleness};

/// The flight controller state.
#[derive(Clone, Debug)]
pub struct Controller {
    cfg: ValidConfig,
    tidal: TidalModel,
    mode: Mode,
    spin: SpinTracker,
    tether: TetherTracker,
    orbit: Option<(Orbit, Tick)>,
    winch: WinchLimiter,
    monitor: WinchMonitor,
    log: CommandLog,
    faults: Faults,
    last_command: WinchCommand,
    longest: Option<Longest>,
}

/// The active orbit law's longest length, kept from step to step: it depends only on the
/// law, on the orbit's a and e (constant between updates) and on whether an orbit is
/// known, so it is computed again only when one of those changes (for a keeping law it
/// costs a force inversion).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Longest {
    maneuver: Maneuver,
    /// Receipt tick of the orbit it was computed on (`None`: no orbit known).
    orbit_epoch: Option<Tick>,
    length_m: f32,
}

/// The estimates of one step, shared by its stages.
#[derive(Clone, Copy, Debug)]
struct Snapshot {
    now: Tick,
    spin: SpinEstimate,
    tether: TetherEstimate,
    orbit: Option<OrbitState>,
    faults: Faults,
    /// The orbit law active at the fault check and its longest length, m (computed
    /// once a step: a keeping law's costs a force inversion).
    longest: Option<(Maneuver, f32)>,
    /// Whether the spin is fast enough for the averaging even referred to l_max (then it
    /// is at every law's own longest length): computed once a step.
    fast_at_max: bool,
}

fn same_direction(a: WinchCommand, b: WinchCommand) -> bool {
    core::mem::discriminant(&a) == core::mem::discriminant(&b)
}

/// The record reason for newly raised fault bits while no law stops on them: the first
/// of `safety::FAULT_PRIORITY` among them.
fn reason_for(bits: Faults) -> Option<Reason> {
    bits.first_effect().map(|effect| match effect {
        Effect::OverLimit(l) => Reason::OverLimit(l),
        Effect::Stop(r) => Reason::Stop(r),
    })
}

/// Whether a maneuver's target is a finite number.
fn target_is_finite(m: &Maneuver) -> bool {
    match *m {
        Maneuver::SpinUp { target_rate_rad_s } | Maneuver::SpinDown { target_rate_rad_s } => {
            target_rate_rad_s.is_finite()
        }
        Maneuver::KeepForce { force_m_s2 } => force_m_s2.is_finite(),
        Maneuver::Freeze { amplitude_m_s2 } => amplitude_m_s2.is_finite(),
        Maneuver::ReelTo { length_m } => length_m.is_finite(),
        Maneuver::RaiseApsides
        | Maneuver::LowerApsides
        | Maneuver::AdvancePerigee
        | Maneuver::RegressPerigee => true,
    }
}

impl Controller {
    /// A controller in [`Mode::Idle`] with the tether believed at `initial_length_m`
    /// until the encoder reports.
    pub fn new(cfg: ValidConfig, initial_length_m: f32) -> Self {
        let c = cfg.config();
        Self {
            tidal: TidalModel::new(c.lambda1, cfg.mu_f32()),
            mode: Mode::Idle,
            spin: SpinTracker::new(),
            tether: TetherTracker::new(initial_length_m),
            orbit: None,
            winch: WinchLimiter::new(initial_length_m, &cfg),
            monitor: WinchMonitor::new(),
            log: CommandLog::new(),
            faults: Faults::default(),
            last_command: WinchCommand::Hold,
            longest: None,
            cfg,
        }
    }

    /// The active mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The validated configuration.
    pub fn config(&self) -> &ValidConfig {
        &self.cfg
    }

    /// The command log (drain it with [`CommandLog::pop`] or [`CommandLog::drain_into`]).
    pub fn log_mut(&mut self) -> &mut CommandLog {
        &mut self.log
    }

    /// One tick: decide the winch command from this tick's inputs.
    pub fn step(&mut self, now: Tick, inputs: &Inputs) -> Output {
        self.tether.update(now, inputs);
        self.monitor.check(now, inputs.tether, &self.cfg);
        let tether = self.tether.estimate(now, &self.cfg);
        let length_rate = match tether.freshness {
            Freshness::Fresh => tether.rate_m_s,
            Freshness::Settling | Freshness::Stale => self.winch.rate_m_s(),
        };
        let relative_rate = length_rate / self.winch.length_m().max(self.cfg.config().tether_min_m);
        self.spin
            .update(now, inputs.alpha_rad, relative_rate, &self.cfg);
        // The orbit update is taken before the one fault check of the step, so the check
        // sees the new orbit; its record follows, with the faults of that check.
        let orbit_verdict = inputs.orbit.map(|update| self.take_orbit(&update, now));
        let snap = self.snapshot(now, inputs);
        let orbit_epoch = self.orbit_epoch(&snap);
        self.longest = snap.longest.map(|(maneuver, length_m)| Longest {
            maneuver,
            orbit_epoch,
            length_m,
        });
        if let Some(verdict) = orbit_verdict {
            self.record(&snap, self.last_command, Reason::OrbitUpdate(verdict));
        }
        let admitted = inputs
            .telecommand
            .and_then(|tc| self.telecommand(tc, &snap));
        self.fault_events(&snap);
        let (target, efficiency) = self.active_target(&snap, admitted);
        let timeout = self.cfg.config().length_timeout_ticks;
        let reading = inputs
            .tether
            .filter(|r| r.age_ticks < timeout)
            .map(|r| Reading {
                value: r.value.length_m,
                age_ticks: r.age_ticks,
            });
        let (command, limited) = self.winch.step(reading, target, &self.cfg);
        self.monitor.planned(now, self.winch.rate_m_s());
        if !same_direction(command, self.last_command) {
            self.record(&snap, command, Reason::Law);
        }
        self.last_command = command;
        self.faults = snap.faults;
        Output {
            command,
            mode: self.mode,
            faults: snap.faults,
            target_length_m: target,
            expected_efficiency: efficiency,
            spin: snap.spin,
            orbit: snap.orbit,
            limited,
            log_dropped: self.log.dropped(),
        }
    }

    fn snapshot(&self, now: Tick, inputs: &Inputs) -> Snapshot {
        let timeout = u64::from(self.cfg.config().orbit_timeout_ticks);
        let orbit = self
            .orbit
            .filter(|(_, at)| now.since(*at).is_some_and(|age| age < timeout))
            .map(|(o, _)| o.state_at(now));
        let mut snap = Snapshot {
            now,
            spin: self.spin.estimate(now, &self.cfg),
            tether: self.tether.estimate(now, &self.cfg),
            orbit,
            faults: Faults::default(),
            longest: None,
            fast_at_max: false,
        };
        // Referred to l_max the spin is at its slowest: when it is fast enough there it is
        // fast enough at any shorter reference (the check is monotonic in the length,
        // under f32 rounding too), and the law's own longest length is not needed.
        snap.fast_at_max = safety::spin_fast_enough(
            snap.spin,
            snap.tether.length_m,
            self.cfg.config().tether_max_m,
            snap.orbit,
            &self.cfg,
        );
        let epoch = self.orbit_epoch(&snap);
        snap.longest = match self.mode {
            Mode::Maneuver(_) if snap.fast_at_max => None,
            Mode::Maneuver(m) if m.is_orbit_law() => match self.longest {
                Some(kept) if kept.maneuver == m && kept.orbit_epoch == epoch => {
                    Some((m, kept.length_m))
                }
                Some(_) | None => Some((m, self.longest_length_m(&m, &snap))),
            },
            Mode::Maneuver(_) | Mode::Idle | Mode::Hold | Mode::Safe => None,
        };
        let longest_length_m = snap
            .longest
            .map_or(self.cfg.config().tether_max_m, |(_, l)| l);
        let s = SafetyInputs {
            inputs,
            spin: snap.spin,
            tether: snap.tether,
            orbit: snap.orbit,
            winch_off_plan: self.monitor.off_plan(&self.cfg),
            longest_length_m,
        };
        snap.faults = safety::check(&s, &self.cfg);
        snap
    }

    /// The receipt tick of the orbit the snapshot uses (`None` when it has none).
    fn orbit_epoch(&self, snap: &Snapshot) -> Option<Tick> {
        snap.orbit.and(self.orbit.map(|(_, at)| at))
    }

    /// The longest length `maneuver` commands on the snapshot's orbit, m.
    fn longest_length_m(&self, maneuver: &Maneuver, snap: &Snapshot) -> f32 {
        let epoch = self.orbit_epoch(snap);
        match (snap.longest, self.longest) {
            (Some((active, l)), _) if active == *maneuver => l,
            (_, Some(kept)) if kept.maneuver == *maneuver && kept.orbit_epoch == epoch => {
                kept.length_m
            }
            _ => averaging::longest_length_m(maneuver, snap.orbit, &self.tidal, &self.cfg),
        }
    }

    /// Computes the longest length of a maneuver about to be admitted once, for the
    /// admission and for this step's fault events (only when the spin is too slow at
    /// l_max: otherwise it is not needed).
    fn keep_longest(&mut self, maneuver: &Maneuver, snap: &Snapshot) {
        if maneuver.is_orbit_law() && !snap.fast_at_max {
            self.longest = Some(Longest {
                maneuver: *maneuver,
                orbit_epoch: self.orbit_epoch(snap),
                length_m: self.longest_length_m(maneuver, snap),
            });
        }
    }

    /// Takes an orbit update (the orbit is kept from `now` when it converts).
    fn take_orbit(&mut self, update: &OrbitUpdate, now: Tick) -> Verdict {
        let (mu, dt) = (self.cfg.config().mu_m3_s2, self.cfg.config().tick_period_us);
        let orbit = match update {
            OrbitUpdate::Elements(e) => Orbit::from_elements(e, mu, dt),
            OrbitUpdate::Fix(f) => Orbit::from_fix(f, mu, dt),
        };
        match orbit {
            Ok(o) => {
                self.orbit = Some((o, now));
                Verdict::Accepted
            }
            Err(_) => Verdict::Rejected(Rejection::BadOrbit),
        }
    }

    fn law_inputs(&self, snap: &Snapshot) -> Option<LawInputs<'_>> {
        let length_m = match snap.tether.freshness {
            Freshness::Fresh => snap.tether.length_m,
            Freshness::Settling | Freshness::Stale => self.winch.length_m(),
        };
        let orbit_age_s = self.orbit.map_or(0.0, |(o, _)| {
            snap.now.saturating_since(o.epoch()) as f32 * self.cfg.tick_s()
        });
        snap.orbit.map(|orbit| LawInputs {
            cfg: &self.cfg,
            tidal: &self.tidal,
            spin: snap.spin,
            length_m,
            orbit,
            orbit_age_s,
        })
    }

    /// The first fault that stops (or refuses) `maneuver` (`safety::stopping_fault`, with
    /// the averaging condition referred to this law's longest length).
    fn fault_stop(&self, maneuver: &Maneuver, snap: &Snapshot) -> Option<StopReason> {
        let averaging = maneuver.is_orbit_law()
            && (snap.fast_at_max
                || safety::spin_fast_enough(
                    snap.spin,
                    snap.tether.length_m,
                    self.longest_length_m(maneuver, snap),
                    snap.orbit,
                    &self.cfg,
                ));
        safety::stopping_fault(maneuver, snap.faults, snap.spin.freshness, averaging)
    }

    /// The law of `maneuver` this tick, after the fault checks.
    fn fly(&self, maneuver: &Maneuver, snap: &Snapshot) -> LawResult {
        if let Some(r) = self.fault_stop(maneuver, snap) {
            return Err(r);
        }
        let inputs = self.law_inputs(snap).ok_or(StopReason::StaleOrbit)?;
        match *maneuver {
            Maneuver::SpinUp { .. } => law::spin::fly(Sense::Increase, &inputs),
            Maneuver::SpinDown { .. } => law::spin::fly(Sense::Decrease, &inputs),
            Maneuver::RaiseApsides => law::apsides::fly(Sense::Increase, &inputs),
            Maneuver::LowerApsides => law::apsides::fly(Sense::Decrease, &inputs),
            Maneuver::AdvancePerigee => law::perigee::fly(Sense::Increase, &inputs),
            Maneuver::RegressPerigee => law::perigee::fly(Sense::Decrease, &inputs),
            Maneuver::KeepForce { force_m_s2 } => law::keeping::fly_constant(force_m_s2, &inputs),
            Maneuver::Freeze { amplitude_m_s2 } => {
                law::keeping::fly_frozen(amplitude_m_s2, &inputs)
            }
            Maneuver::ReelTo { length_m } => law::reel::fly(length_m, &self.cfg),
        }
    }

    fn target_reached(&self, maneuver: &Maneuver, snap: &Snapshot) -> bool {
        let Some(inputs) = self.law_inputs(snap) else {
            return false;
        };
        let rate = law::spin::rate_at_full_length_rad_s(&inputs);
        match *maneuver {
            Maneuver::SpinUp { target_rate_rad_s } => rate >= target_rate_rad_s,
            Maneuver::SpinDown { target_rate_rad_s } => rate <= target_rate_rad_s,
            Maneuver::ReelTo { length_m } => {
                law::reel::arrived(length_m, inputs.length_m, self.winch.rate_m_s(), &self.cfg)
            }
            Maneuver::RaiseApsides
            | Maneuver::LowerApsides
            | Maneuver::AdvancePerigee
            | Maneuver::RegressPerigee
            | Maneuver::KeepForce { .. }
            | Maneuver::Freeze { .. } => false,
        }
    }

    /// Decides a telecommand; returns the law's output of this tick when an engage was
    /// admitted (so the law is not flown a second time in the same step).
    fn telecommand(&mut self, tc: Telecommand, snap: &Snapshot) -> Option<LawOutput> {
        let kind = CommandKind::of(&tc);
        let admitted = match tc {
            Telecommand::Engage(m) if !target_is_finite(&m) => {
                Err(Rejection::LawRefused(StopReason::NonFinite))
            }
            Telecommand::Engage(m) if self.mode != Mode::Safe => {
                self.keep_longest(&m, snap);
                self.fly(&m, snap).map(Some).map_err(Rejection::LawRefused)
            }
            Telecommand::ClearSafe => snap
                .faults
                .over_limit()
                .map_or(Ok(None), |l| Err(Rejection::LimitActive(l))),
            Telecommand::Engage(_) | Telecommand::Idle | Telecommand::Hold | Telecommand::Abort => {
                Ok(None)
            }
        };
        let outcome =
            admitted.and_then(|law| next_mode(self.mode, Event::Command(tc)).map(|m| (m, law)));
        match outcome {
            Ok((mode, law)) => {
                self.set_mode(snap, mode, Reason::Telecommand(kind, Verdict::Accepted));
                law
            }
            Err(r) => {
                info!("telecommand rejected: {}", r);
                self.record(
                    snap,
                    self.last_command,
                    Reason::Telecommand(kind, Verdict::Rejected(r)),
                );
                None
            }
        }
    }

    /// Applies a fault or target event; logs it only when it changes the mode (a
    /// persisting condition is logged once, when its fault bit is raised).
    fn apply(&mut self, snap: &Snapshot, event: Event, reason: Reason) {
        if let Ok(mode) = next_mode(self.mode, event)
            && mode != self.mode
        {
            self.set_mode(snap, mode, reason);
        }
    }

    fn fault_events(&mut self, snap: &Snapshot) {
        let before = self.mode;
        if let Some(limit) = snap.faults.over_limit() {
            self.apply(snap, Event::OverLimit(limit), Reason::OverLimit(limit));
        } else if let Mode::Maneuver(m) = self.mode
            && let Some(r) = self.fault_stop(&m, snap)
        {
            self.apply(snap, Event::Stop(r), Reason::Stop(r));
        }
        let unchanged = before == self.mode;
        if unchanged && let Some(reason) = reason_for(snap.faults.newly_set(self.faults)) {
            self.record(snap, self.last_command, reason);
        }
    }

    /// The target length and efficiency of the active mode (a maneuver that cannot fly
    /// or reached its target is stopped here). `admitted` is the output of a law engaged
    /// this step, already flown on this snapshot.
    fn active_target(
        &mut self,
        snap: &Snapshot,
        admitted: Option<LawOutput>,
    ) -> (Option<f32>, Option<f32>) {
        match self.mode {
            Mode::Idle | Mode::Hold => (None, None),
            Mode::Safe => match self.cfg.config().safe_reaction {
                SafeReaction::HoldLength => (None, None),
                SafeReaction::DeployToMax => (Some(self.cfg.config().tether_max_m), None),
            },
            Mode::Maneuver(m) => {
                if self.target_reached(&m, snap) {
                    self.apply(snap, Event::TargetReached, Reason::TargetReached);
                    return (None, None);
                }
                match admitted.map_or_else(|| self.fly(&m, snap), Ok) {
                    Ok(LawOutput {
                        target_length_m,
                        efficiency,
                    }) => (Some(target_length_m), Some(efficiency)),
                    Err(r) => {
                        self.apply(snap, Event::Stop(r), Reason::Stop(r));
                        (None, None)
                    }
                }
            }
        }
    }

    /// The only place the mode changes: logs the transition with its reason.
    fn set_mode(&mut self, snap: &Snapshot, mode: Mode, reason: Reason) {
        if mode != self.mode {
            info!("mode {} -> {}: {}", self.mode, mode, reason);
        }
        self.mode = mode;
        self.record(snap, self.last_command, reason);
    }

    fn record(&mut self, snap: &Snapshot, command: WinchCommand, reason: Reason) {
        self.log.push(Record {
            tick: snap.now,
            sequence: 0,
            mode_code: self.mode.code(),
            command,
            reason,
            faults: snap.faults,
            alpha_rad: snap.spin.alpha_rad,
            true_anomaly_rad: snap.orbit.map_or(f32::NAN, |o| o.true_anomaly_rad),
            length_m: self.winch.length_m(),
        });
    }
}

#[cfg(test)]
mod tests;
