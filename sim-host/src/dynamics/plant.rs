//! The plant: full model, length source and integrator, advanced to requested times.
//!
//! A lockstep runner builds a [`Plant`] once, then every tick commands the winch
//! ([`Plant::length_mut`] and [`crate::Winch::command`]), calls [`Plant::advance_to`] with
//! the next tick time and reads [`Plant::state`], [`Plant::tether`],
//! [`Plant::diagnostics`] and [`Plant::elements`]. How the integration meets the requested
//! times is its [`Stepping`]:
//! - [`Stepping::Exact`]: it stops exactly at each requested time and at every break of the
//!   length profile (see [`crate::dynamics::length`]), so no step spans a kink of the winch
//!   motion; a 10 Hz runner then takes at least one step per tick.
//! - [`Stepping::Free`]: it takes the steps its error control chooses, across requested
//!   times, and gives the state at each from the step's 7th-order dense output. A step ends
//!   only where the motion really changes: on a kink of a prescribed profile (landed on,
//!   as in exact stepping), and where the winch's motion changed at a sampled time (a new
//!   command, the rate reached, the braking at a limit: [`LengthProfile::changed_at`]),
//!   where the integration restarts from the dense-output state the runner was given. So
//!   every state a runner reads was integrated with the length profile that really held
//!   up to then, and a tick whose command continues the winch's piece costs no step. The
//!   runner must command a winch at every sampled time, as the SIL runner does (between
//!   commands the winch continues its current piece).
//!
//! Events: an end mass reaching the body's surface ends the run with
//! [`AdvanceError::Surface`] at the located instant (state interpolated there), never
//! with a NaN; every later call returns the same error.
//!
//! Bounded angles: after every accepted step whose φ or α has left [0, 2π), the plant takes
//! the whole turns out ([`Plant::turns`] counts them) and restarts the integrator from the
//! wrapped state with the step size it had chosen. That is safe only between steps: the
//! equations depend on α through sin α and cos α and not on φ, so the wrapped state has the
//! same derivatives, and no dense output spans the change (a contact is located inside the
//! step before the wrap). The error control does not see the angles' size (they are
//! controlled absolutely), so the steps are the ones an unwrapped run takes, to rounding.
//!
//! Bounded work: a plant that cannot advance ends with an error naming the time, the step
//! size and what was exceeded, never a hang. One call of [`Plant::advance_to`] takes at most
//! [`crate::dynamics::plant::StepLimits::steps_per_advance`] steps
//! ([`crate::AdvanceError::TooManySteps`]); the integrator gives up after
//! [`crate::dynamics::plant::StepLimits::rejections_in_a_row`] rejected attempts in a row
//! ([`crate::dynamics::integrator::StepError::Rejected`], naming a derivative that is not finite
//! there) and when the step it proposes falls below
//! [`crate::dynamics::integrator::min_step_s`] ([`crate::dynamics::integrator::StepError::StepSize`]); a
//! non-finite state ends with [`AdvanceError::NonFinite`].

use crate::dynamics::diagnostics::Diagnostics;
use crate::dynamics::elements::Elements;
use crate::dynamics::equations::{FullModel, derivatives};
use crate::dynamics::gravity::GravityTerms;
use crate::dynamics::integrator::{Integrator, StepError, Tolerances, reached};
use crate::dynamics::length::{LengthProfile, LengthSample};
use crate::dynamics::params::{Field, ParamError, Problem, ValidParams, finite, positive};
use crate::dynamics::state::{DIM, RATE_NAMES, State, Turns};

/// How the plant meets the times it is advanced to (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stepping {
    /// Every requested time ends a step: the integration lands on it.
    Exact,
    /// Steps run across requested times, which are sampled from the dense output; a step
    /// ends where the length profile's motion changes.
    #[default]
    Free,
}

/// Free stepping lands on the requested times until this many calls of
/// [`Plant::advance_to`] in a row found the length profile unchanged (see
/// `Plant::follow_profile_change`).
pub const LAND_UNTIL_QUIET_CALLS: u32 = 8;

/// Which end mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndMass {
    /// Mass 1 (normalized mass λ1, at ρ r̂ − λ2 l û).
    One,
    /// Mass 2 (normalized mass λ2, at ρ r̂ + λ1 l û).
    Two,
}

/// Why [`Plant::advance_to`] stopped before the requested time.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum AdvanceError {
    /// An end mass reached the central body's surface at `t_s`: the run is over.
    #[error("end mass {mass:?} reached the surface at t = {t_s} s")]
    Surface {
        /// Time of contact, s (located to 1e-9 s).
        t_s: f64,
        /// The mass that hit.
        mass: EndMass,
    },
    /// The requested time lies before the plant's time.
    #[error("cannot integrate back from t = {now_s} s to {requested_s} s")]
    Backward {
        /// Plant time, s.
        now_s: f64,
        /// Requested time, s.
        requested_s: f64,
    },
    /// The state became NaN or infinite at `t_s` (component named).
    #[error("state.{component} became non-finite at t = {t_s} s")]
    NonFinite {
        /// Time, s.
        t_s: f64,
        /// Offending component.
        component: &'static str,
    },
    /// One call of [`Plant::advance_to`] used up its [`StepLimits::steps_per_advance`]
    /// steps without reaching the requested time.
    #[error(
        "{steps} steps without reaching t = {requested_s} s (limit {limit} per advance): at t = {t_s} s with steps of {h_s:e} s"
    )]
    TooManySteps {
        /// Time reached, s.
        t_s: f64,
        /// Step size the integrator was taking, s.
        h_s: f64,
        /// Steps taken in this call.
        steps: u64,
        /// The limit that was exceeded.
        limit: u64,
        /// The time the call asked for, s.
        requested_s: f64,
    },
    /// The integrator failed.
    #[error(transparent)]
    Step(#[from] StepError),
}

/// Caps on the integrator's work, so that a plant that cannot advance ends with an error
/// instead of running on. [`Self::default`] is far above what a run of the product takes:
/// see its doc for the measured figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepLimits {
    /// Most accepted steps one call of [`Plant::advance_to`] may take.
    pub steps_per_advance: u64,
    /// Most steps the integrator may reject in a row.
    pub rejections_in_a_row: u32,
}

impl Default for StepLimits {
    /// 2²² = 4 194 304 steps per advance and 24 rejections in a row. Measured (rtol 1e-10
    /// unless said): a 0.1 s controller tick takes 1 step (at most 2 in any built-in
    /// scenario over 2 h, 3 at rtol 1e-13) and none is rejected; one free day in a single
    /// call takes 6 615 steps for the default case (20 km, 0.051 rad/s), 204 019 at 4.1
    /// rad/s on 20 km (the Table 3 spin at l_min) and 884 922 at 10 rad/s on 4 km with
    /// rtol 1e-13 (the controller's spin limit, the tightest tolerance tried); no run
    /// rejected more than 1 step in a row. So the cap allows about 4.7 such extreme days, or
    /// 630 default ones, in one call, and bounds the call to about 80 million evaluations of
    /// the equations (19 per step). 24 rejections shrink a step by 3²⁴ ≈ 3e11 at most, more than
    /// any first-step guess is off, and stop before the solver's own collapse test (1e-14 of
    /// the last accepted step, which never fires before a first accepted step).
    fn default() -> Self {
        Self {
            steps_per_advance: 1 << 22,
            rejections_in_a_row: 24,
        }
    }
}

/// Counters of the integration, for benchmarks and reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Steps tried, rejected ones included.
    pub attempted_steps: u64,
    /// Right-hand side evaluations.
    pub evaluations: u64,
    /// Most steps rejected in a row (against [`StepLimits::rejections_in_a_row`]).
    pub most_rejections_in_a_row: u32,
    /// Most accepted steps one call of [`Plant::advance_to`] took (against
    /// [`StepLimits::steps_per_advance`]).
    pub most_steps_per_advance: u64,
}

/// The full-model plant with length source `L` (a [`crate::Winch`] or a prescribed profile).
///
/// Cloning snapshots the whole run (state, integrator, length source) so a runner can
/// branch from it.
#[derive(Clone)]
pub struct Plant<L: LengthProfile> {
    params: ValidParams,
    length: L,
    integrator: Integrator,
    time_s: f64,
    y: [f64; DIM],
    /// Whole turns taken out of φ and α (`y` holds them in [0, 2π)).
    turns: Turns,
    /// Whole turns taken out of the integrator's own state (the start of its last step);
    /// the same as `turns` in exact stepping, while a free step's samples wrap on their own.
    frame_turns: Turns,
    stepping: Stepping,
    /// Free stepping: an end mass below the surface at the end of the last step, located
    /// at this time, later than the sample (the run ends when a sample reaches it).
    contact_ahead: Option<(f64, EndMass)>,
    /// Free stepping: the length profile's [`LengthProfile::changed_at`] when last looked at.
    change_seen: f64,
    /// Free stepping: calls of [`Self::advance_to`] in a row that found the profile as it was.
    quiet_calls: u32,
    /// l̇ at the start, for W = W̃ + ½λ1λ2(l̇² − l̇₀²) (see [`crate::dynamics::equations`]).
    initial_rate_m_s: f64,
    limits: StepLimits,
    most_steps_per_advance: u64,
    ended: Option<AdvanceError>,
}

impl<L: LengthProfile> Plant<L> {
    /// Builds a plant at `state` and time `t0_s`, integrating with relative tolerance `rtol`.
    ///
    /// Refuses (naming field and value): a non-finite state or time; ρ or an end mass at or
    /// below the body's radius; a length range with l_min ≤ 0, l_min > l_max, or l_max above
    /// `max_length_fraction` of the initial perigee radius; rtol outside (0, 1e-3]; a state
    /// where the equations of motion are not finite (e.g. ρ = 1e120 m, where the torque's
    /// 1/r³ factors underflow to 0 and multiply a product that overflows to ∞), naming the
    /// derivative.
    ///
    /// Angles may have any finite value: the plant wraps them into [0, 2π) and starts
    /// [`Self::turns`] from the whole turns it took out. Work per call is capped by
    /// [`StepLimits::default`] ([`Self::with_step_limits`] changes the caps).
    pub fn new(
        params: ValidParams,
        length: L,
        state: State,
        t0_s: f64,
        rtol: f64,
    ) -> Result<Self, ParamError> {
        check_state(&params, &state)?;
        finite(Field::State("t0_s"), t0_s)?;
        check_length_range(&params, &length, &state)?;
        if positive(Field::Integrator("rtol"), rtol)? > 1e-3 {
            return Err(ParamError::new(
                Field::Integrator("rtol"),
                rtol,
                Problem::OutsideRange(0.0, 1e-3),
            ));
        }
        let tether = length.at(t0_s);
        let g = GravityTerms::new(
            params.mu_m3_s2(),
            params.lambda1(),
            state.rho_m,
            state.alpha_rad,
            tether.length_m,
        );
        if g.r1_m.min(g.r2_m) <= params.body_radius_m() {
            return Err(ParamError::new(
                Field::State("rho_m"),
                state.rho_m,
                Problem::BelowSurface(params.body_radius_m()),
            ));
        }
        let mut y = state.to_array(0.0);
        let mut turns = Turns::default();
        turns.take_from(&mut y);
        let rates = derivatives(&params, &length, t0_s, &y);
        if let Some(k) = rates.iter().position(|v| !v.is_finite()) {
            return Err(ParamError::new(
                Field::State(RATE_NAMES[k]),
                rates[k],
                Problem::EquationsNotFinite,
            ));
        }
        let tol = Tolerances::relative(rtol, component_scales(&params, &state, tether.length_m));
        let model = FullModel {
            params,
            length: &length,
        };
        let integrator = Integrator::new(&model, t0_s, &y, &tol)
            .map_err(|_| ParamError::new(Field::Integrator("rtol"), rtol, Problem::NotPositive))?;
        let change_seen = length.changed_at();
        Ok(Self {
            params,
            initial_rate_m_s: tether.rate_m_s,
            length,
            integrator,
            time_s: t0_s,
            y,
            turns,
            frame_turns: turns,
            stepping: Stepping::Exact,
            contact_ahead: None,
            change_seen,
            quiet_calls: LAND_UNTIL_QUIET_CALLS,
            limits: StepLimits::default(),
            most_steps_per_advance: 0,
            ended: None,
        })
    }

    /// The same plant with work caps `limits` instead of [`StepLimits::default`] (e.g. more
    /// steps for one very long [`Self::advance_to`]). Limits of 0 are raised to 1.
    #[must_use]
    pub fn with_step_limits(mut self, limits: StepLimits) -> Self {
        self.limits = StepLimits {
            steps_per_advance: limits.steps_per_advance.max(1),
            rejections_in_a_row: limits.rejections_in_a_row.max(1),
        };
        self
    }

    /// The same plant advancing by `stepping` ([`Stepping::Exact`] when built).
    #[must_use]
    pub const fn with_stepping(mut self, stepping: Stepping) -> Self {
        self.stepping = stepping;
        self
    }

    /// How this plant meets the requested times.
    pub const fn stepping(&self) -> Stepping {
        self.stepping
    }

    /// Advances to `t_s`: in exact stepping the integration stops exactly there (and at
    /// every break of the length profile on the way); in free stepping the state there is
    /// the dense output of the step that covers it. On [`AdvanceError::Surface`] the plant
    /// holds the contact state.
    pub fn advance_to(&mut self, t_s: f64) -> Result<(), AdvanceError> {
        if let Some(e) = self.ended {
            return Err(e);
        }
        if t_s < self.time_s {
            return Err(AdvanceError::Backward {
                now_s: self.time_s,
                requested_s: t_s,
            });
        }
        if self.stepping == Stepping::Free {
            return self
                .advance_free(t_s)
                .inspect_err(|e| self.ended = Some(*e));
        }
        let first_step = self.integrator.accepted;
        while self.time_s < t_s {
            let piece_end = self.length.smooth_until(self.time_s);
            let at_break = piece_end <= t_s;
            let stop = if at_break { piece_end } else { t_s };
            if reached(self.time_s, stop) {
                // A stop within a few ulps (e.g. the runner's k·Δt against the winch's
                // t + Δt): no step that short is meaningful, the state moves by ~1e-16 s.
                self.time_s = stop;
            } else {
                self.integrate_piece(stop, first_step, t_s)
                    .inspect_err(|e| self.ended = Some(*e))?;
            }
            if at_break {
                self.length.reached_break(stop);
            }
        }
        // A break planned at the end changed the profile: follow it now, while the profile's
        // motion before the change is the one the step used (a command may change it next).
        self.follow_profile_change()
    }

    /// Integrates to `stop` inside one smooth piece of the length profile, as part of the
    /// call to [`Self::advance_to`] (`requested_s`) that started at step `first_step`.
    fn integrate_piece(
        &mut self,
        stop: f64,
        first_step: u64,
        requested_s: f64,
    ) -> Result<(), AdvanceError> {
        loop {
            let model = FullModel {
                params: self.params,
                length: &self.length,
            };
            let landed =
                self.integrator
                    .step_toward(&model, stop, self.limits.rejections_in_a_row)?;
            let t = if landed { stop } else { self.integrator.t() };
            self.check_step(t)?;
            self.time_s = t;
            let mut y = *self.integrator.y();
            if self.turns.take_from(&mut y) {
                let model = FullModel {
                    params: self.params,
                    length: &self.length,
                };
                self.integrator.restart(&model, &y)?;
            }
            self.frame_turns = self.turns;
            self.y = y;
            let steps = self.integrator.accepted - first_step;
            self.most_steps_per_advance = self.most_steps_per_advance.max(steps);
            if landed {
                return Ok(());
            }
            if steps >= self.limits.steps_per_advance {
                return Err(AdvanceError::TooManySteps {
                    t_s: t,
                    h_s: self.integrator.h(),
                    steps,
                    limit: self.limits.steps_per_advance,
                    requested_s,
                });
            }
        }
    }

    /// Free stepping to `t_s`: samples every break of the length profile on the way (landing
    /// on a kink, sampling the dense output where the profile extends smoothly) and lets the
    /// profile plan there, then samples `t_s`.
    fn advance_free(&mut self, t_s: f64) -> Result<(), AdvanceError> {
        let first_step = self.integrator.accepted;
        while self.time_s < t_s {
            self.follow_profile_change()?;
            let piece_end = self.length.smooth_until(self.time_s);
            let at_break = piece_end <= t_s;
            let stop = if at_break { piece_end } else { t_s };
            if reached(self.time_s, stop) {
                self.time_s = stop;
            } else {
                let kink = if self.quiet_calls < LAND_UNTIL_QUIET_CALLS {
                    stop
                } else if self.length.extends_smoothly() {
                    f64::INFINITY
                } else {
                    piece_end
                };
                self.sample_free(stop, kink, first_step, t_s)?;
            }
            if at_break {
                self.length.reached_break(stop);
            }
        }
        // A break planned at the end changed the profile: follow it now, while the profile's
        // motion before the change is the one the step used (a command may change it next).
        self.follow_profile_change()
    }

    /// Free stepping: follows a change of the length profile made since the last look (a
    /// command at this tick moved the winch's motion). A step that ran past the sampled time
    /// integrated its rest with the old motion, so it is taken again from its start, landing
    /// on the sampled time (the profile gives the old motion before the change): the
    /// integration goes on from a landed state, as exact stepping's, not from the dense
    /// output (whose error, about the tolerance, would add up over the changes: 2e-8 of E
    /// in 3 h of raise-apsides). Since a motion that changed at one tick tends to change at
    /// the next (the braking curves, the keeping laws), steps then land on the requested
    /// times until [`LAND_UNTIL_QUIET_CALLS`] calls in a row find the profile unchanged:
    /// where the motion changes every tick or two, a free step would be taken twice.
    fn follow_profile_change(&mut self) -> Result<(), AdvanceError> {
        let changed = self.length.changed_at();
        // Bit for bit: the profile reports the same start until it changes.
        #[allow(clippy::float_cmp)]
        let unchanged = changed == self.change_seen;
        self.quiet_calls = if unchanged {
            self.quiet_calls.saturating_add(1)
        } else {
            0
        };
        if unchanged {
            return Ok(());
        }
        self.change_seen = changed;
        if self.integrator.t() > self.time_s && changed > self.integrator.t_prev() {
            let model = FullModel {
                params: self.params,
                length: &self.length,
            };
            let (t0, y0) = (self.integrator.t_prev(), *self.integrator.y_prev());
            self.integrator.restart_at(&model, t0, &y0)?;
            self.contact_ahead = None;
            while !reached(self.integrator.t(), self.time_s) {
                self.integrator.step_toward(
                    &model,
                    self.time_s,
                    self.limits.rejections_in_a_row,
                )?;
            }
            self.y = *self.integrator.y();
            self.turns = self.frame_turns;
            self.turns.take_from(&mut self.y);
        }
        Ok(())
    }

    /// Free stepping: steps (never past `kink`) until a step covers `target`, then holds the
    /// dense output there as the plant's state, as part of the call to [`Self::advance_to`]
    /// (`requested_s`) that started at step `first_step`.
    fn sample_free(
        &mut self,
        target: f64,
        kink: f64,
        first_step: u64,
        requested_s: f64,
    ) -> Result<(), AdvanceError> {
        while self.contact_ahead.is_none()
            && self.integrator.t() < target
            && !reached(self.integrator.t(), target)
        {
            let model = FullModel {
                params: self.params,
                length: &self.length,
            };
            // The last step's end is wrapped only now, before the next step: its dense
            // output served the samples inside it until here.
            let mut y = *self.integrator.y();
            if self.frame_turns.take_from(&mut y) {
                self.integrator.restart(&model, &y)?;
            }
            self.integrator
                .step_toward(&model, kink, self.limits.rejections_in_a_row)?;
            let t = self.integrator.t();
            let y = *self.integrator.y();
            if let Some((component, _)) = State::from_array(&y).first_non_finite() {
                return Err(AdvanceError::NonFinite { t_s: t, component });
            }
            if let Some(mass) = self.below_surface(&y, t) {
                self.contact_ahead = Some((self.contact_time(t), mass));
            }
            let steps = self.integrator.accepted - first_step;
            self.most_steps_per_advance = self.most_steps_per_advance.max(steps);
            if steps >= self.limits.steps_per_advance {
                return Err(AdvanceError::TooManySteps {
                    t_s: t,
                    h_s: self.integrator.h(),
                    steps,
                    limit: self.limits.steps_per_advance,
                    requested_s,
                });
            }
        }
        if let Some((t_hit, mass)) = self.contact_ahead.filter(|&(t_hit, _)| t_hit <= target) {
            self.hold_dense_output(t_hit);
            return Err(AdvanceError::Surface { t_s: t_hit, mass });
        }
        if reached(self.integrator.t(), target) {
            self.y = *self.integrator.y();
            self.turns = self.frame_turns;
            self.turns.take_from(&mut self.y);
            self.time_s = target;
        } else {
            self.hold_dense_output(target);
        }
        Ok(())
    }

    /// Holds the last step's dense output at `t` as the plant's state, its angles wrapped.
    fn hold_dense_output(&mut self, t: f64) {
        let model = FullModel {
            params: self.params,
            length: &self.length,
        };
        self.y = self.integrator.interpolate(&model, t);
        self.turns = self.frame_turns;
        self.turns.take_from(&mut self.y);
        self.time_s = t;
    }

    /// Checks the state after the last step: finite, end masses above the surface.
    fn check_step(&mut self, t: f64) -> Result<(), AdvanceError> {
        let y = *self.integrator.y();
        if let Some((component, _)) = State::from_array(&y).first_non_finite() {
            return Err(AdvanceError::NonFinite { t_s: t, component });
        }
        if let Some(mass) = self.below_surface(&y, t) {
            let t_hit = self.locate_contact(t);
            return Err(AdvanceError::Surface { t_s: t_hit, mass });
        }
        Ok(())
    }

    /// The end mass below the surface in state `y` at time `t`, if any.
    fn below_surface(&self, y: &[f64; DIM], t: f64) -> Option<EndMass> {
        let l = self.length.at(t).length_m;
        let g = GravityTerms::new(self.params.mu_m3_s2(), self.params.lambda1(), y[0], y[4], l);
        let radius = self.params.body_radius_m();
        if g.r1_m <= radius {
            Some(EndMass::One)
        } else if g.r2_m <= radius {
            Some(EndMass::Two)
        } else {
            None
        }
    }

    /// Bisects the dense output of the last step for the first contact; leaves the plant
    /// at the contact state and returns its time.
    fn locate_contact(&mut self, t_after: f64) -> f64 {
        let hi = self.contact_time(t_after);
        let model = FullModel {
            params: self.params,
            length: &self.length,
        };
        self.y = self.integrator.interpolate(&model, hi);
        // The run ends here: no restart, but the reported angles stay in [0, 2π).
        self.turns.take_from(&mut self.y);
        self.time_s = hi;
        hi
    }

    /// The first contact inside the last step (up to `t_after`, below the surface), by
    /// bisection of its dense output to 1e-9 s.
    fn contact_time(&mut self, t_after: f64) -> f64 {
        let (mut lo, mut hi) = (self.integrator.t_prev(), t_after);
        while hi - lo > 1e-9 {
            let mid = 0.5 * (lo + hi);
            let model = FullModel {
                params: self.params,
                length: &self.length,
            };
            let y = self.integrator.interpolate(&model, mid);
            if self.below_surface(&y, mid).is_some() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// Plant time, s.
    pub const fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Truth state at [`Self::time_s`], φ and α in [0, 2π).
    pub fn state(&self) -> State {
        State::from_array(&self.y)
    }

    /// Whole turns taken out of φ and α since the start (those of the initial state
    /// included): [`Turns::continuous_rad`] of [`Self::state`] gives the continuous angles.
    pub const fn turns(&self) -> Turns {
        self.turns
    }

    /// Tether length, rate and acceleration at [`Self::time_s`].
    pub fn tether(&self) -> LengthSample {
        self.length.at(self.time_s)
    }

    /// Conserved quantities and tension at [`Self::time_s`].
    pub fn diagnostics(&self) -> Diagnostics {
        Diagnostics::new(&self.params, &self.state(), &self.tether())
    }

    /// Osculating elements of the mass center at [`Self::time_s`].
    pub fn elements(&self) -> Elements {
        Elements::from_state(self.params.mu_m3_s2(), &self.state())
    }

    /// Work done on the system by the tether tension since the start, −∫τ l̇ dt, J/kg.
    /// The energy of [`Self::diagnostics`] has changed by exactly this much.
    pub fn winch_work_j_kg(&self) -> f64 {
        let rate = self.tether().rate_m_s;
        self.y[6]
            + 0.5
                * self.params.reduced_mass()
                * (rate * rate - self.initial_rate_m_s * self.initial_rate_m_s)
    }

    /// The checked parameters.
    pub const fn params(&self) -> &ValidParams {
        &self.params
    }

    /// The length source (e.g. the winch, to read its limits).
    pub const fn length(&self) -> &L {
        &self.length
    }

    /// The length source, to command it (e.g. [`crate::Winch::command`] each tick).
    /// A change must keep l and l̇ continuous at [`Self::time_s`].
    pub fn length_mut(&mut self) -> &mut L {
        &mut self.length
    }

    /// Step and evaluation counters since the start.
    pub fn stats(&self) -> IntegrationStats {
        IntegrationStats {
            accepted_steps: self.integrator.accepted,
            attempted_steps: self.integrator.attempted,
            evaluations: self.integrator.evaluations,
            most_rejections_in_a_row: self.integrator.most_rejections,
            most_steps_per_advance: self.most_steps_per_advance,
        }
    }
}

impl<L: LengthProfile + core::fmt::Debug> core::fmt::Debug for Plant<L> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Plant")
            .field("time_s", &self.time_s)
            .field("state", &self.state())
            .field("length", &self.length)
            .field("params", &self.params)
            .field("ended", &self.ended)
            .finish_non_exhaustive()
    }
}

/// Non-finite components and a radius at or below the surface are refused.
fn check_state(params: &ValidParams, state: &State) -> Result<(), ParamError> {
    if let Some((name, value)) = state.first_non_finite() {
        return Err(ParamError::new(
            Field::State(name),
            value,
            Problem::NotFinite,
        ));
    }
    if state.rho_m <= params.body_radius_m() {
        return Err(ParamError::new(
            Field::State("rho_m"),
            state.rho_m,
            Problem::BelowSurface(params.body_radius_m()),
        ));
    }
    Ok(())
}

/// l_min > 0, l_min ≤ l_max, l_max ≤ fraction · perigee radius of the initial orbit.
fn check_length_range<L: LengthProfile>(
    params: &ValidParams,
    length: &L,
    state: &State,
) -> Result<(), ParamError> {
    let (l_min, l_max) = length.range_m();
    positive(Field::LengthMin, l_min)?;
    positive(Field::LengthMax, l_max)?;
    if l_min > l_max {
        return Err(ParamError::new(
            Field::LengthMin,
            l_min,
            Problem::AboveMax(l_max),
        ));
    }
    let perigee = Elements::from_state(params.mu_m3_s2(), state).perigee_m;
    let limit = params.max_length_fraction() * perigee;
    if l_max > limit {
        return Err(ParamError::new(
            Field::LengthMax,
            l_max,
            Problem::NotSmallAgainstPerigee(limit),
        ));
    }
    Ok(())
}

/// Typical sizes of the components, for the absolute tolerances: ρ, the circular speed
/// v, 1 rad, the orbit rate n, 1 rad, the spin rate, and for the winch work the spin
/// kinetic energy ½λ1λ2 l²ω² (the work a length change trades is of that order).
fn component_scales(params: &ValidParams, state: &State, length_m: f64) -> [f64; DIM] {
    let v = (params.mu_m3_s2() / state.rho_m).sqrt();
    let n = v / state.rho_m;
    let spin = state.spin_rate_rad_s().abs().max(n);
    let spin_energy = 0.5 * params.reduced_mass() * (length_m * spin).powi(2);
    [state.rho_m, v, 1.0, n, 1.0, spin, spin_energy]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::default_case;
    use crate::dynamics::length::ConstantLength;

    /// A broken length source: 10 km until `fails_after_s`, NaN after.
    #[derive(Debug, Clone, Copy)]
    struct FailsAfter {
        fails_after_s: f64,
    }

    impl LengthProfile for FailsAfter {
        fn at(&self, t_s: f64) -> LengthSample {
            let length_m = if t_s > self.fails_after_s {
                f64::NAN
            } else {
                10e3
            };
            LengthSample {
                length_m,
                rate_m_s: 0.0,
                accel_m_s2: 0.0,
            }
        }

        fn smooth_until(&self, _t_s: f64) -> f64 {
            f64::INFINITY
        }

        fn range_m(&self) -> (f64, f64) {
            (10e3, 10e3)
        }
    }

    fn default_plant<L: LengthProfile>(length: L) -> Plant<L> {
        let params = ValidParams::earth();
        let start = default_case::start_state(&params);
        Plant::new(params, length, start, 0.0, default_case::RTOL).expect("valid plant")
    }

    /// The spin-down scenario with a perigee altitude of 1e120 m validated and then hung
    /// `run` forever: at ρ = 1e120 m the torque's 1/r³ factors underflow to 0 and multiply
    /// a product that overflows to ∞, so the torque is NaN. The plant now refuses that
    /// start, naming the derivative.
    #[test]
    fn a_start_where_the_equations_overflow_is_refused() {
        let params = ValidParams::earth();
        let start = State::at_perigee(params.mu_m3_s2(), 1e120, 0.024, 0.0, 0.015);
        let err = Plant::new(params, ConstantLength { length_m: 10e3 }, start, 0.0, 1e-10)
            .expect_err("the equations are NaN there");
        assert_eq!(err.field, Field::State("phi_ddot_rad_s2"), "{err}");
        assert_eq!(err.problem, Problem::EquationsNotFinite, "{err}");
    }

    /// A plant that cannot take its first step (its length source turns NaN at t > 0, so
    /// every trial stage is NaN) used to loop forever: each rejection shrank the step until
    /// it underflowed to 0, and steps of length 0 (evaluated at t = 0 only) were then
    /// accepted without end; the solver's own collapse test compares with the last accepted
    /// step, of which there was none. Now the 25th rejection in a row ends the run with
    /// `StepError::Rejected` (time, step size, count, limit, the non-finite derivative),
    /// after exactly 25 attempts; later calls return the same error. (Without that cap the
    /// step floor ends it: "step size collapsed at t = 0 s (step 0e0 s)".) The same source failing at 5 s, after
    /// accepted steps, let the steps creep up to 5 s ever shorter, also forever (with the
    /// step cap alone: 4.2 million steps of 2.4e-16 s): it now ends with
    /// `StepError::StepSize` as soon as the proposed step falls below `min_step_s`, after
    /// 26 accepted steps of 62 tried (6.7e-10 s short of 5 s).
    #[test]
    fn a_plant_that_cannot_advance_ends_with_a_step_error() {
        let mut p = default_plant(FailsAfter { fails_after_s: 0.0 });
        let err = p.advance_to(20.0).expect_err("cannot advance");
        let AdvanceError::Step(StepError::Rejected {
            t_s,
            h_s,
            rejections,
            limit,
            non_finite,
        }) = err
        else {
            panic!("{err}");
        };
        assert_eq!((rejections, limit), (25, 24), "{err}");
        assert!(t_s.abs() < 1e-300 && h_s > 0.0 && h_s < 1e-9, "{err}");
        assert_eq!(non_finite, Some("rho_ddot_m_s2"), "{err}");
        let stats = p.stats();
        assert_eq!((stats.accepted_steps, stats.attempted_steps), (0, 25));
        assert_eq!(p.advance_to(30.0), Err(err));

        let mut p = default_plant(FailsAfter { fails_after_s: 5.0 });
        let err = p.advance_to(20.0).expect_err("cannot advance");
        let AdvanceError::Step(StepError::StepSize { t_s, h_s }) = err else {
            panic!("{err}");
        };
        assert!(
            (t_s - 5.0).abs() < 1e-8 && h_s < crate::dynamics::integrator::min_step_s(t_s),
            "{err}"
        );
        let stats = p.stats();
        assert_eq!((stats.accepted_steps, stats.attempted_steps), (26, 62));
    }

    /// One call that needs more steps than `StepLimits::steps_per_advance` ends with
    /// `AdvanceError::TooManySteps` after exactly that many steps, naming time, step size,
    /// count, limit and the requested time. With the default limits the same free day
    /// takes 6 615 steps and never more than 1 rejection in a row (the figures the
    /// defaults are chosen from: 0.16 % and 4 % of the caps).
    #[test]
    fn too_many_steps_for_one_advance_end_the_call() {
        let limits = StepLimits {
            steps_per_advance: 1000,
            rejections_in_a_row: 24,
        };
        let mut p = default_plant(ConstantLength { length_m: 20e3 }).with_step_limits(limits);
        let err = p.advance_to(86_400.0).expect_err("a day needs 6 615 steps");
        let AdvanceError::TooManySteps {
            t_s,
            h_s,
            steps,
            limit,
            requested_s,
        } = err
        else {
            panic!("{err}");
        };
        assert_eq!((steps, limit), (1000, 1000), "{err}");
        assert!((requested_s - 86_400.0).abs() < 1e-9, "{err}");
        assert!(t_s > 0.0 && t_s < 86_400.0 && h_s > 1.0, "{err}");
        assert_eq!(p.stats().accepted_steps, 1000);

        let mut p = default_plant(ConstantLength { length_m: 20e3 });
        p.advance_to(86_400.0).expect("a free day");
        let stats = p.stats();
        assert_eq!(stats.most_steps_per_advance, 6615, "{stats:?}");
        assert!(stats.most_rejections_in_a_row <= 1, "{stats:?}");
    }

    /// Zero limits would stop every call at once: they are raised to 1.
    #[test]
    fn zero_limits_are_raised_to_one() {
        let p = default_plant(ConstantLength { length_m: 20e3 }).with_step_limits(StepLimits {
            steps_per_advance: 0,
            rejections_in_a_row: 0,
        });
        assert_eq!(
            p.limits,
            StepLimits {
                steps_per_advance: 1,
                rejections_in_a_row: 1
            }
        );
    }
}

#[cfg(test)]
mod free_stepping_tests {
    use super::*;
    use crate::dynamics::default_case;
    use crate::dynamics::length::ConstantLength;

    /// The dense output of a free step is the integration's own accuracy: at tenths of a
    /// 12.8 s step of the 20 km default case it agrees with a plant that lands there to
    /// 2e-13 of the energy and 1.6e-10 rad in α (measured 1.5e-13 and 1.50e-10, about the
    /// tolerance's 1e-10 rad). Catches the crate's own `interpolate`, which swaps s and
    /// 1 − s in the higher-order terms (1.3e-9 of E, 6e-8 rad at 0.3 of the step), and
    /// any lower-order interpolation.
    #[test]
    fn dense_output_is_as_accurate_as_a_landed_step() {
        let params = ValidParams::earth();
        let start = default_case::start_state(&params);
        let plant = |stepping| {
            Plant::new(params, ConstantLength { length_m: 20e3 }, start, 0.0, 1e-10)
                .expect("valid plant")
                .with_stepping(stepping)
        };
        let mut free = plant(Stepping::Free);
        free.advance_to(300.0).expect("no event");
        let (t0, t1) = (free.integrator.t_prev(), free.integrator.t());
        assert!(t1 - t0 > 10.0, "a long step: {t0} .. {t1}");
        let (mut worst_e, mut worst_alpha) = (0.0_f64, 0.0_f64);
        for tenth in 1..10 {
            let t = t0 + f64::from(tenth) / 10.0 * (t1 - t0);
            let mut sampled = free.clone();
            sampled.hold_dense_output(t);
            let mut landed = plant(Stepping::Exact);
            landed.advance_to(t).expect("no event");
            let (a, b) = (landed.diagnostics(), sampled.diagnostics());
            worst_e = worst_e.max(((a.energy_j_kg - b.energy_j_kg) / a.energy_j_kg).abs());
            worst_alpha = worst_alpha.max((landed.y[4] - sampled.y[4]).abs());
        }
        eprintln!("E {worst_e:e}, α {worst_alpha:e}");
        assert!(worst_e <= 2e-13, "E {worst_e:e}");
        assert!(worst_alpha <= 1.6e-10, "α {worst_alpha:e}");
    }

    /// Free stepping samples a day of the default case (tether fixed) at every 0.1 s with
    /// exactly the steps a single call for the whole day takes (6 615 at rtol 1e-10,
    /// against 864 001 stopped at each tick), and the energy at every second's sample
    /// stays within 3.1e-12 of the start (measured 2.97e-12: the free integration's own
    /// 2e-13 an orbit over 15 orbits, the dense output adding nothing visible).
    #[test]
    fn a_fixed_tether_day_sampled_at_10_hz_takes_the_free_steps() {
        let params = ValidParams::earth();
        let start = default_case::start_state(&params);
        let mut p = Plant::new(params, ConstantLength { length_m: 20e3 }, start, 0.0, 1e-10)
            .expect("valid plant")
            .with_stepping(Stepping::Free);
        let e0 = p.diagnostics().energy_j_kg;
        let mut worst = 0.0_f64;
        for k in 1..=864_000_u32 {
            p.advance_to(f64::from(k) * 0.1).expect("no event");
            if k % 10 == 0 {
                worst = worst.max(((p.diagnostics().energy_j_kg - e0) / e0).abs());
            }
        }
        let stats = p.stats();
        eprintln!("{stats:?}, E {worst:e}");
        assert_eq!(stats.accepted_steps, 6_615, "{stats:?}");
        assert!(worst <= 3.1e-12, "E {worst:e}");
    }

    /// An orbit whose perigee is 100 km under the surface, sampled at 10 Hz: free stepping
    /// ends with `Surface` at the contact exact stops find (to 1e-6 s; both bisect a step's
    /// dense output to 1e-9 s), in the call whose interval holds it, with the plant at the
    /// contact state, though the step that found it ran past that call's time; later
    /// calls return the same event. Catches a contact found beyond the sampled time ending
    /// the run early, or never.
    #[test]
    fn free_stepping_finds_the_surface_where_exact_stops_do() {
        let params = ValidParams::earth();
        let mu = params.mu_m3_s2();
        let apogee = params.body_radius_m() + 450e3;
        let perigee = params.body_radius_m() - 100e3;
        let a = 0.5 * (apogee + perigee);
        let h = (mu * a * (1.0 - ((apogee - perigee) / (apogee + perigee)).powi(2))).sqrt();
        let start = State {
            rho_m: apogee,
            rho_dot_m_s: 0.0,
            phi_rad: 0.0,
            phi_dot_rad_s: h / (apogee * apogee),
            alpha_rad: 0.0,
            alpha_dot_rad_s: 0.01,
        };
        let contact = |stepping| {
            let mut p = Plant::new(params, ConstantLength { length_m: 20e3 }, start, 0.0, 1e-10)
                .expect("valid start")
                .with_stepping(stepping);
            for k in 1..=60_000_u32 {
                let t = f64::from(k) * 0.1;
                if let Err(err) = p.advance_to(t) {
                    let AdvanceError::Surface { t_s, .. } = err else {
                        panic!("{err}");
                    };
                    assert!(t_s > t - 0.1 && t_s <= t, "{t_s} in the call to {t}");
                    assert!((p.time_s() - t_s).abs() < 1e-12);
                    let lowest = p.diagnostics().r1_m.min(p.diagnostics().r2_m);
                    assert!((lowest - params.body_radius_m()).abs() < 1.0, "{lowest}");
                    assert_eq!(p.advance_to(t + 1.0), Err(err));
                    return t_s;
                }
            }
            panic!("no contact");
        };
        let (exact, free) = (contact(Stepping::Exact), contact(Stepping::Free));
        assert!((exact - free).abs() < 1e-6, "exact {exact}, free {free}");
    }
}
