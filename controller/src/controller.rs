//! The controller: one fixed-work step per tick, sans-IO.
//!
//! Summary: [`Controller::step`](crate::controller::Controller::step) takes the tick and this tick's [`Inputs`](crate::input::Inputs) and returns
//! the [`Output`](crate::output::Output) (winch command and telemetry). It never reads a clock or touches
//! hardware. One step: estimator and winch monitor → orbit update → fault checks (once,
//! with the new orbit) → telecommand → fault events → active law → winch limiter → log
//! records. A law engaged this step is flown once, at its admission, and that output is
//! the step's target.
//!
//! Orbit updates are converted a stage a tick (`kepler/staged.rs`: at most about 300
//! instructions a stage on the Cortex-M4F, so that every step stays within its budget):
//! the tick an update arrives only keeps it; each following tick runs one stage, the
//! last of which ([`ELEMENTS_STAGES`](crate::ELEMENTS_STAGES) ticks after the
//! arrival for elements, [`FIX_STAGES`](crate::FIX_STAGES) for a fix) decides it.
//! The verdict (accepted, or rejected as a bad orbit at the stage that finds it) is
//! logged at that tick, and an accepted orbit is used from that tick's fault check on;
//! until then the orbit in use before stays in use, and a refused update never touches
//! it. The new orbit takes effect with the arrival tick as its receipt tick, so its age
//! is the age of the data: it goes stale `orbit_timeout_ticks` after it arrived, as it
//! would had it been converted at once, and propagating it from its own epoch is exact
//! whatever the delay (the phase is integer arithmetic from the epoch). Laws decide on
//! the old orbit for those few ticks (0.6 s and 1.7 s at 10 Hz), as they did before the
//! update arrived. A newer update arriving while one is converted replaces it; the
//! replaced one is logged as rejected, `Superseded`, at that tick (so of updates sent
//! closer together than a conversion, only the last of the burst is ever accepted). While the first orbit
//! is converted there is no orbit to fly on (laws are refused with `StaleOrbit`), but the
//! orbit data is not stale (no `STALE_ORBIT` fault: `safety.rs`).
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
use crate::kepler::{Conversion, Orbit, OrbitState, Progress};
use crate::law::{self, LawInputs, LawOutput, LawResult, Sense};
use crate::log::{CommandKind, CommandLog, Profile, Reason, Record, Verdict};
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
    /// The orbit in use and the tick its update arrived (its age counts from there).
    orbit: Option<(Orbit, Tick)>,
    /// An orbit update being converted, a stage a tick (`kepler/staged.rs`), and the tick
    /// it arrived: the orbit in use stays until it is accepted.
    pending: Option<(Conversion, Tick)>,
    winch: WinchLimiter,
    monitor: WinchMonitor,
    log: CommandLog,
    faults: Faults,
    last_command: WinchCommand,
    /// The rate profile of the last law record: a command it does not predict is logged.
    profile: Profile,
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
    /// until the encoder reports. A target that keeps its controller in a static builds
    /// it there with [`Controller::configure`] instead.
    pub fn new(cfg: ValidConfig, initial_length_m: f32) -> Self {
        Self::built(cfg, initial_length_m)
    }

    /// [`Controller::new`] into `slot`, built there: a controller returned by value
    /// passes through the caller's frame, 4 KB of a target's 2 KiB stack
    /// (BENCHMARKS.md, firmware stack). Returns the controller in its slot.
    #[inline(never)]
    pub fn configure<'a>(
        slot: &'a mut Option<Self>,
        cfg: &ValidConfig,
        initial_length_m: f32,
    ) -> &'a mut Self {
        slot.insert(Self::built(*cfg, initial_length_m))
    }

    /// The body of [`Controller::new`], always inlined so that a caller writing it
    /// into a place ([`Controller::configure`], [`Controller::restore`]) builds it
    /// there (`new` itself is inlined or not as the optimiser chooses: forcing it
    /// grew the flight text by 64 bytes).
    #[inline(always)]
    fn built(cfg: ValidConfig, initial_length_m: f32) -> Self {
        let c = cfg.config();
        Self {
            tidal: TidalModel::new(c.lambda1, cfg.mu_f32()),
            mode: Mode::Idle,
            spin: SpinTracker::new(),
            tether: TetherTracker::new(initial_length_m),
            orbit: None,
            pending: None,
            winch: WinchLimiter::new(initial_length_m, &cfg),
            monitor: WinchMonitor::new(),
            log: CommandLog::new(),
            faults: Faults::default(),
            last_command: WinchCommand::Hold,
            profile: Profile::new(),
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
        // The orbit conversion advances before the one fault check of the step, so the
        // check sees an orbit accepted this tick; the records follow, with the faults of
        // that check.
        let (superseded, orbit_verdict) = match inputs.orbit {
            Some(update) => (self.stage_orbit(&update, now), None),
            None => (false, self.advance_orbit()),
        };
        let snap = self.snapshot(now, inputs);
        let orbit_epoch = self.orbit_epoch(&snap);
        self.longest = snap.longest.map(|(maneuver, length_m)| Longest {
            maneuver,
            orbit_epoch,
            length_m,
        });
        if superseded {
            let verdict = Verdict::Rejected(Rejection::Superseded);
            self.record(&snap, self.last_command, Reason::OrbitUpdate(verdict));
        }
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
        let rate = command.signed_rate_m_s();
        if !self.profile.follows(rate) || !same_direction(command, self.last_command) {
            let c = self.cfg.config();
            self.profile = Profile::restart(
                self.last_command.signed_rate_m_s(),
                rate,
                c.winch_accel_max_m_s2 * self.cfg.tick_s(),
                c.winch_rate_max_m_s,
            );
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
            orbit_arriving: self
                .pending
                .is_some_and(|(_, at)| now.since(at).is_some_and(|age| age < timeout)),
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

    /// Keeps an orbit update that arrived at `now` for conversion from the next tick on
    /// (the tick of its arrival does no more: its cost is the copy); a conversion still in
    /// progress is dropped for it (`true`: logged as superseded by the caller).
    fn stage_orbit(&mut self, update: &OrbitUpdate, now: Tick) -> bool {
        let c = self.cfg.config();
        let conversion = Conversion::new(update, c.mu_m3_s2, c.tick_period_us);
        self.pending.replace((conversion, now)).is_some()
    }

    /// Runs one stage of the pending conversion; when it ends, its verdict. An accepted
    /// orbit replaces the one in use with the arrival tick of its update as its receipt
    /// tick, so its age (and `orbit_timeout_ticks`) counts from when the data arrived,
    /// not from when the conversion ended; a refused one leaves the orbit in use alone.
    fn advance_orbit(&mut self) -> Option<Verdict> {
        let (conversion, received) = self.pending.as_mut()?;
        let Progress::Done(result) = conversion.advance() else {
            return None;
        };
        let received = *received;
        self.pending = None;
        Some(match result {
            Ok(orbit) => {
                self.orbit = Some((orbit, received));
                Verdict::Accepted
            }
            Err(_) => Verdict::Rejected(Rejection::BadOrbit),
        })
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
        // Without an orbit in use and none stale (the first one still being converted),
        // the averaging condition fails for want of ḟ: the reason is the missing orbit.
        let stop = safety::stopping_fault(maneuver, snap.faults, snap.spin.freshness, averaging);
        if stop == Some(StopReason::SpinTooSlow) && snap.orbit.is_none() {
            return Some(StopReason::StaleOrbit);
        }
        stop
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
            step_m_s: self.profile.step_m_s(),
            reason,
            // The limiter's override of the law is a decision too: the law record of its
            // tick takes the bit (the faults the next tick compares with never have it).
            faults: if self.winch.take_override() {
                Faults(snap.faults.0 | Faults::LENGTH_OVERRIDE)
            } else {
                snap.faults
            },
            alpha_rad: snap.spin.alpha_rad,
            true_anomaly_rad: snap.orbit.map_or(f32::NAN, |o| o.true_anomaly_rad),
            length_m: self.winch.length_m(),
        });
    }
}

#[cfg(test)]
mod tests;
