//! The controller: one fixed-work step per tick, sans-IO.
//!
//! Summary: [`Controller::step`](crate::controller::Controller::step) takes the tick and this tick's [`Inputs`](crate::input::Inputs) and returns
//! the [`Output`](crate::output::Output) (winch command and telemetry). It never reads a clock or touches
//! hardware. One step: estimator and winch monitor → orbit update → fault checks →
//! telecommand → fault events → active law → winch limiter → log records.
//!
//! Mode changes go through one function, `set_mode`, which logs each transition with
//! its reason; rejected telecommands and orbit updates are logged too. See `mode.rs` for
//! the transition table and `safety.rs` for the fault priorities.
//!
//! Bounded work: every loop in the step has a fixed count (Kepler and tidal Newton
//! steps, the efficiency quadrature); nothing depends on data.

use crate::config::{SafeReaction, ValidConfig};
use crate::estimator::{Freshness, SpinEstimate, SpinTracker, TetherEstimate, TetherTracker};
use crate::fmt::info;
use crate::input::{Inputs, OrbitUpdate, Telecommand};
use crate::kepler::{Orbit, OrbitState};
use crate::law::{self, LawInputs, LawOutput, LawResult, Sense};
use crate::log::{CommandKind, CommandLog, Reason, Record, Verdict};
use crate::mode::{Event, Limit, Maneuver, Mode, Rejection, StopReason, next_mode};
use crate::output::{Output, WinchCommand};
use crate::safety::{self, Faults, SafetyInputs};
use crate::tidal::TidalModel;
use crate::time::Tick;
use crate::tracking::WinchMonitor;
use crate::winch::WinchLimiter;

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
}

/// The estimates of one step, shared by its stages.
#[derive(Clone, Copy, Debug)]
struct Snapshot {
    now: Tick,
    spin: SpinEstimate,
    tether: TetherEstimate,
    orbit: Option<OrbitState>,
    faults: Faults,
}

fn command_kind(tc: &Telecommand) -> CommandKind {
    match tc {
        Telecommand::Idle => CommandKind::Idle,
        Telecommand::Hold => CommandKind::Hold,
        Telecommand::Engage(m) => CommandKind::Engage(m.code()),
        Telecommand::Abort => CommandKind::Abort,
        Telecommand::ClearSafe => CommandKind::ClearSafe,
    }
}

fn same_direction(a: WinchCommand, b: WinchCommand) -> bool {
    core::mem::discriminant(&a) == core::mem::discriminant(&b)
}

/// The first fault (in priority order) that stops `maneuver`, if any.
fn stopping_fault(maneuver: &Maneuver, faults: Faults) -> Option<StopReason> {
    let checks = [
        (Faults::NON_FINITE, StopReason::NonFinite),
        (Faults::STALE_ALPHA, StopReason::StaleAlpha),
        (Faults::STALE_LENGTH, StopReason::StaleLength),
        (Faults::STALE_ORBIT, StopReason::StaleOrbit),
    ];
    let generic = checks
        .iter()
        .find(|(bit, _)| faults.contains(*bit))
        .map(|&(_, r)| r);
    let averaging = (maneuver.is_orbit_law() && faults.contains(Faults::SPIN_TOO_SLOW))
        .then_some(StopReason::SpinTooSlow);
    generic.or(averaging)
}

/// The over-limit condition among `faults`, if any.
fn over_limit(faults: Faults) -> Option<Limit> {
    if faults.contains(Faults::TENSION) {
        Some(Limit::Tension)
    } else if faults.contains(Faults::SPIN_RATE) {
        Some(Limit::SpinRate)
    } else if faults.contains(Faults::WINCH_TRACKING) {
        Some(Limit::WinchTracking)
    } else {
        None
    }
}

/// The stop reason reported for a newly raised fault bit while no law flies.
fn reason_for(bits: Faults) -> Option<Reason> {
    let table = [
        (Faults::TENSION, Reason::OverLimit(Limit::Tension)),
        (Faults::SPIN_RATE, Reason::OverLimit(Limit::SpinRate)),
        (
            Faults::WINCH_TRACKING,
            Reason::OverLimit(Limit::WinchTracking),
        ),
        (Faults::NON_FINITE, Reason::Stop(StopReason::NonFinite)),
        (Faults::STALE_ALPHA, Reason::Stop(StopReason::StaleAlpha)),
        (Faults::STALE_LENGTH, Reason::Stop(StopReason::StaleLength)),
        (Faults::STALE_ORBIT, Reason::Stop(StopReason::StaleOrbit)),
    ];
    table
        .iter()
        .find(|(bit, _)| bits.contains(*bit))
        .map(|&(_, r)| r)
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
            Freshness::Stale => self.winch.rate_m_s(),
        };
        let relative_rate = length_rate / self.winch.length_m().max(self.cfg.config().tether_min_m);
        self.spin
            .update(now, inputs.alpha_rad, relative_rate, &self.cfg);
        // The update first, so the snapshot propagates (and checks) only the orbit in use.
        let orbit_verdict = inputs.orbit.map(|update| self.take_orbit(&update, now));
        let snap = self.snapshot(now, inputs);
        if let Some(verdict) = orbit_verdict {
            self.record(&snap, self.last_command, Reason::OrbitUpdate(verdict));
        }
        let engaged = inputs
            .telecommand
            .and_then(|tc| self.telecommand(tc, &snap));
        self.fault_events(&snap);
        let (target, efficiency) = self.active_target(&snap, engaged);
        let measured = (snap.tether.freshness == Freshness::Fresh).then_some(snap.tether.length_m);
        let command = self.winch.command(measured, target, &self.cfg);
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
            log_dropped: self.log.dropped(),
        }
    }

    fn snapshot(&self, now: Tick, inputs: &Inputs) -> Snapshot {
        let timeout = u64::from(self.cfg.config().orbit_timeout_ticks);
        let orbit = self
            .orbit
            .filter(|(_, at)| now.saturating_since(*at) < timeout)
            .map(|(o, _)| o.state_at(now));
        let mut snap = Snapshot {
            now,
            spin: self.spin.estimate(now, &self.cfg),
            tether: self.tether.estimate(now, &self.cfg),
            orbit,
            faults: Faults::default(),
        };
        snap.faults = self.check(&snap, inputs);
        snap
    }

    fn check(&self, snap: &Snapshot, inputs: &Inputs) -> Faults {
        let s = SafetyInputs {
            inputs,
            spin: snap.spin,
            tether: snap.tether,
            orbit: snap.orbit,
            winch_off_plan: self.monitor.off_plan(&self.cfg),
        };
        safety::check(&s, &self.cfg)
    }

    /// Takes an orbit update received at `now` (kept when valid); its verdict.
    fn take_orbit(&mut self, update: &OrbitUpdate, now: Tick) -> Verdict {
        let (mu, dt) = (self.cfg.config().mu_m3_s2, self.cfg.tick_s_f64());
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
            Freshness::Stale => self.winch.length_m(),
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

    /// The law of `maneuver` this tick, after the generic fault checks.
    fn fly(&self, maneuver: &Maneuver, snap: &Snapshot) -> LawResult {
        if let Some(r) = stopping_fault(maneuver, snap.faults) {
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

    /// Applies a telecommand; returns the maneuver it engaged with the law's output of
    /// this tick (the admission flew it on this tick's snapshot: not flown twice).
    fn telecommand(&mut self, tc: Telecommand, snap: &Snapshot) -> Option<(Maneuver, LawOutput)> {
        let kind = command_kind(&tc);
        let mut flown = None;
        let admitted = match tc {
            Telecommand::Engage(m) if !target_is_finite(&m) => {
                Err(Rejection::LawRefused(StopReason::NonFinite))
            }
            Telecommand::Engage(m) if self.mode != Mode::Safe => self
                .fly(&m, snap)
                .map(|out| flown = Some((m, out)))
                .map_err(Rejection::LawRefused),
            Telecommand::ClearSafe => {
                over_limit(snap.faults).map_or(Ok(()), |l| Err(Rejection::LimitActive(l)))
            }
            Telecommand::Engage(_) | Telecommand::Idle | Telecommand::Hold | Telecommand::Abort => {
                Ok(())
            }
        };
        let outcome = admitted.and_then(|()| next_mode(self.mode, Event::Command(tc)));
        match outcome {
            Ok(mode) => {
                self.set_mode(snap, mode, Reason::Telecommand(kind, Verdict::Accepted));
                flown.filter(|(m, _)| mode == Mode::Maneuver(*m))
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
        if let Some(limit) = over_limit(snap.faults) {
            self.apply(snap, Event::OverLimit(limit), Reason::OverLimit(limit));
        } else if let Mode::Maneuver(m) = self.mode
            && let Some(r) = stopping_fault(&m, snap.faults)
        {
            self.apply(snap, Event::Stop(r), Reason::Stop(r));
        }
        let unchanged = before == self.mode;
        if unchanged && let Some(reason) = reason_for(snap.faults.newly_set(self.faults)) {
            self.record(snap, self.last_command, reason);
        }
    }

    /// The target length and efficiency of the active mode (a maneuver that cannot fly
    /// or reached its target is stopped here); `engaged`: the law output of a maneuver
    /// engaged this tick, reused while that maneuver is the mode.
    fn active_target(
        &mut self,
        snap: &Snapshot,
        engaged: Option<(Maneuver, LawOutput)>,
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
                let result = match engaged {
                    Some((e, out)) if e == m => Ok(out),
                    _ => self.fly(&m, snap),
                };
                match result {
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
