//! The plant: full model, length source and integrator, advanced to requested times.
//!
//! A lockstep runner builds a [`Plant`] once, then every tick commands the winch
//! ([`Plant::length_mut`] and [`crate::Winch::command`]), calls [`Plant::advance_to`] with
//! the next tick time and reads [`Plant::state`], [`Plant::tether`],
//! [`Plant::diagnostics`] and [`Plant::elements`]. The integration stops exactly at the
//! requested time and at every break of the length profile (see [`crate::length`]), so
//! no step spans a kink of the winch motion.
//!
//! Events: an end mass reaching the body's surface ends the run with
//! [`AdvanceError::Surface`] at the located instant (state interpolated there), never
//! with a NaN; every later call returns the same error.

use crate::diagnostics::Diagnostics;
use crate::elements::Elements;
use crate::equations::FullModel;
use crate::gravity::GravityTerms;
use crate::integrator::{Integrator, StepError, Tolerances, reached};
use crate::length::{LengthProfile, LengthSample};
use crate::params::{Field, ParamError, Problem, ValidParams, finite, positive};
use crate::state::{DIM, State};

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
    /// The integrator failed.
    #[error(transparent)]
    Step(#[from] StepError),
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
    /// l̇ at the start, for W = W̃ + ½λ1λ2(l̇² − l̇₀²) (see [`crate::equations`]).
    initial_rate_m_s: f64,
    ended: Option<AdvanceError>,
}

impl<L: LengthProfile> Plant<L> {
    /// Builds a plant at `state` and time `t0_s`, integrating with relative tolerance `rtol`.
    ///
    /// Refuses (naming field and value): a non-finite state or time; ρ or an end mass at or
    /// below the body's radius; a length range with l_min ≤ 0, l_min > l_max, or l_max above
    /// `max_length_fraction` of the initial perigee radius; rtol outside (0, 1e-3].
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
        let y = state.to_array(0.0);
        let tol = Tolerances::relative(rtol, component_scales(&params, &state, tether.length_m));
        let model = FullModel {
            params,
            length: &length,
        };
        let integrator = Integrator::new(&model, t0_s, &y, &tol)
            .map_err(|_| ParamError::new(Field::Integrator("rtol"), rtol, Problem::NotPositive))?;
        Ok(Self {
            params,
            initial_rate_m_s: tether.rate_m_s,
            length,
            integrator,
            time_s: t0_s,
            y,
            ended: None,
        })
    }

    /// Integrates to `t_s`, stopping exactly there (and at every break of the length profile
    /// on the way). On [`AdvanceError::Surface`] the plant holds the contact state.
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
        while self.time_s < t_s {
            let piece_end = self.length.smooth_until(self.time_s);
            let at_break = piece_end <= t_s;
            let stop = if at_break { piece_end } else { t_s };
            if reached(self.time_s, stop) {
                // A stop within a few ulps (e.g. the runner's k·Δt against the winch's
                // t + Δt): no step that short is meaningful, the state moves by ~1e-16 s.
                self.time_s = stop;
            } else {
                self.integrate_piece(stop)
                    .inspect_err(|e| self.ended = Some(*e))?;
            }
            if at_break {
                self.length.reached_break(stop);
            }
        }
        Ok(())
    }

    /// Integrates to `stop` inside one smooth piece of the length profile.
    fn integrate_piece(&mut self, stop: f64) -> Result<(), AdvanceError> {
        loop {
            let model = FullModel {
                params: self.params,
                length: &self.length,
            };
            let landed = self.integrator.step_toward(&model, stop)?;
            let t = if landed { stop } else { self.integrator.t() };
            self.check_step(t)?;
            self.time_s = t;
            self.y = *self.integrator.y();
            if landed {
                return Ok(());
            }
        }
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
        let (mut lo, mut hi) = (self.integrator.t_prev(), t_after);
        while hi - lo > 1e-9 {
            let mid = 0.5 * (lo + hi);
            let y = self.integrator.interpolate(mid);
            if self.below_surface(&y, mid).is_some() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.y = self.integrator.interpolate(hi);
        self.time_s = hi;
        hi
    }

    /// Plant time, s.
    pub const fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Truth state at [`Self::time_s`].
    pub fn state(&self) -> State {
        State::from_array(&self.y)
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
