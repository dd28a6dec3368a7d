//! Adaptive eighth-order integration with exact stops: DOP853 from the
//! `differential-equations` crate, driven one step at a time.
//!
//! Why this crate: it exposes a step-by-step API (`init`, `step`, `interpolate`) on a
//! fixed-size `[f64; N]` state, so a step allocates nothing; its DOP853 is Hairer's
//! (8th order, embedded 5th/3rd-order error estimate, 7th-order dense output). The crate's
//! `step` does not know about a stop time, so this wrapper shortens the step that would
//! cross the requested time (`set_h`) and restores the longer step afterwards: the
//! integration lands on each stop (a controller tick, a break of the length profile)
//! with the method's full order, and the stop does not degrade later steps.
//! (`ode_solvers` was also evaluated: its DOP853 integrates whole intervals into a
//! `Vec` of outputs, with no step API.)
//!
//! Error control: Hairer's mixed norm, sk_i = atol_i + rtol_i · |y_i|, with
//! atol_i = rtol · (typical size of component i), see `Tolerances::relative`. The angles φ and α
//! get rtol_i = 0, an absolute tolerance of rtol × 1 rad: a tolerance relative to their
//! size would make the accuracy depend on how many turns they carry (at rtol 1e-10, with α
//! unbounded, that alone made the energy drift 2.6e-9 over 10 orbits at l = 180 km). The
//! plant keeps them in [0, 2π) (`Integrator::restart` after a wrap, see
//! [`crate::dynamics::plant`]), so that absolute tolerance stays far above the spacing of `f64`.
//!
//! Bounded work: `Integrator::step_toward` gives up after a given number of rejections
//! in a row ([`crate::dynamics::integrator::StepError::Rejected`]) and when the step it would take
//! next has collapsed below [`crate::dynamics::integrator::min_step_s`]
//! ([`crate::dynamics::integrator::StepError::StepSize`]); the plant caps the steps of one call.

use differential_equations::interpolate::Interpolation;
use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;

use crate::dynamics::state::{DIM, RATE_NAMES};

/// DOP853 on the plant's state vector.
type Dop853 = ExplicitRungeKutta<Ordinary, DormandPrince, f64, [f64; DIM], 8, 12, 16>;

/// Error tolerances of the integration.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tolerances {
    /// Relative tolerance per component.
    pub rtol: [f64; DIM],
    /// Absolute tolerance per component, in the component's unit.
    pub atol: [f64; DIM],
}

impl Tolerances {
    /// Tolerances for relative error `rtol` (1e-10 for the product's runs), with
    /// absolute floors `rtol` times the component scales in `scale` (ρ in m, ρ̇ in m/s,
    /// φ in rad, φ̇ in rad/s, α, α̇, work in J/kg); the angles φ, α (components 2 and 4)
    /// are controlled absolutely.
    pub fn relative(rtol: f64, scale: [f64; DIM]) -> Self {
        let mut rel = [rtol; DIM];
        rel[2] = 0.0;
        rel[4] = 0.0;
        Self {
            rtol: rel,
            atol: scale.map(|s| rtol * s),
        }
    }
}

/// Failure of a step.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The step size collapsed at `t_s`: the solver's next step after an accepted one fell
    /// below [`min_step_s`] (steps that no longer move time, e.g. creeping up to a point
    /// past which the equations fail), or below 1e-14 of the last accepted step (the
    /// solver's own test).
    #[error("step size collapsed at t = {t_s} s (step {h_s:e} s)")]
    StepSize {
        /// Time reached, s.
        t_s: f64,
        /// The step size the solver was down to, s.
        h_s: f64,
    },
    /// More than [`crate::dynamics::plant::StepLimits::rejections_in_a_row`] steps were rejected in a
    /// row at `t_s`: the solution cannot be continued from there at this tolerance.
    #[error(
        "{rejections} steps rejected in a row at t = {t_s} s (step now {h_s:e} s, limit {limit}){}",
        match non_finite {
            Some(rate) => format!("; the equations gave a non-finite {rate}"),
            None => String::new(),
        }
    )]
    Rejected {
        /// Time of the last accepted step, s.
        t_s: f64,
        /// The step size the rejections had shrunk to, s.
        h_s: f64,
        /// Rejections in a row.
        rejections: u32,
        /// The limit that was exceeded.
        limit: u32,
        /// The first derivative the equations give non-finite at the last accepted state,
        /// at its time or at the time of the next attempt, if any (`rho_dot_m_s`,
        /// `rho_ddot_m_s2`, `phi_dot_rad_s`, `phi_ddot_rad_s2`, `alpha_dot_rad_s`,
        /// `alpha_ddot_rad_s2` or `winch_work_rate_w_kg`); a NaN met only inside a trial
        /// stage is not named.
        non_finite: Option<&'static str>,
    },
    /// The solver refused to go on at `t_s`.
    #[error("the integrator stopped at t = {t_s} s: {reason}")]
    Solver {
        /// Time reached, s.
        t_s: f64,
        /// The solver's diagnosis.
        reason: &'static str,
    },
}

/// A DOP853 integration in progress.
#[derive(Clone)]
pub(crate) struct Integrator {
    solver: Dop853,
    /// Counters: accepted steps, all steps, right-hand side evaluations.
    pub accepted: u64,
    pub attempted: u64,
    pub evaluations: u64,
    /// Most steps rejected in a row so far.
    pub most_rejections: u32,
    /// The derivative at the start and at the end of the last step, `(t, f(t, y))`, when
    /// [`Self::interpolate`] has needed them (evaluated at most once per step end).
    slopes: [Option<(f64, [f64; DIM])>; 2],
}

impl Integrator {
    /// Starts at (`t0`, `y0`). The first step size comes from Hairer's initial guess.
    pub fn new<F: ODE<f64, [f64; DIM]>>(
        ode: &F,
        t0: f64,
        y0: &[f64; DIM],
        tol: &Tolerances,
    ) -> Result<Self, StepError> {
        let mut solver = Dop853::dop853()
            .rtol(tol.rtol.to_vec())
            .atol(tol.atol.to_vec())
            .max_steps(usize::MAX)
            .min_scale(1.0 / 3.0)
            .max_scale(6.0);
        // The horizon only scales the first-step guess; one day is longer than any step.
        let evals = solver
            .init(ode, t0, t0 + 86_400.0, y0)
            .map_err(|_| StepError::Solver {
                t_s: t0,
                reason: "bad initial state or tolerances",
            })?;
        Ok(Self {
            solver,
            accepted: 0,
            attempted: 0,
            evaluations: evals.function as u64,
            most_rejections: 0,
            slopes: [None, None],
        })
    }

    /// Goes on from the last accepted step with the state replaced by `y`, a state the
    /// equations cannot tell from it (the same angles less whole turns), and the step size
    /// the controller had chosen. Only between steps: the dense output of the last step is
    /// dropped (the step is over), and the first stage of the next step is evaluated
    /// afresh at `y` (one evaluation).
    pub fn restart<F: ODE<f64, [f64; DIM]>>(
        &mut self,
        ode: &F,
        y: &[f64; DIM],
    ) -> Result<(), StepError> {
        self.restart_at(ode, self.solver.t(), y)
    }

    /// Goes on from (`t`, `y`) with the step size the controller had chosen: `t` at the
    /// last accepted step (see [`Self::restart`]) or inside it, `y` its dense output there,
    /// when the equations change from `t` on (the winch's motion changed at a tick the
    /// step had run past). The part of the step after `t` is dropped; one evaluation.
    pub fn restart_at<F: ODE<f64, [f64; DIM]>>(
        &mut self,
        ode: &F,
        t: f64,
        y: &[f64; DIM],
    ) -> Result<(), StepError> {
        let h = self.solver.h();
        self.solver.h0 = h;
        let evals = self
            .solver
            .init(ode, t, t + (2.0 * h).max(86_400.0), y)
            .map_err(|_| StepError::Solver {
                t_s: t,
                reason: "could not restart the integration",
            })?;
        self.evaluations += evals.function as u64;
        self.slopes = [None, None];
        Ok(())
    }

    /// Time of the last accepted step, s.
    pub fn t(&self) -> f64 {
        self.solver.t()
    }

    /// State at the last accepted step.
    pub fn y(&self) -> &[f64; DIM] {
        self.solver.y()
    }

    /// State at [`Self::t_prev`], the start of the last step.
    pub fn y_prev(&self) -> &[f64; DIM] {
        self.solver.y_prev()
    }

    /// Time of the step before the last one, s (start of the dense-output interval).
    pub fn t_prev(&self) -> f64 {
        self.solver.t_prev()
    }

    /// Step size the controller proposes for the next step, s.
    pub fn h(&self) -> f64 {
        self.solver.h()
    }

    /// Takes one accepted step that does not pass `t_stop`, landing on it if the natural
    /// step would cross it. Returns true when the integration has reached `t_stop`.
    /// Gives up with [`StepError::Rejected`] after more than `max_rejections` rejected
    /// attempts in a row.
    pub fn step_toward<F: ODE<f64, [f64; DIM]>>(
        &mut self,
        ode: &F,
        t_stop: f64,
        max_rejections: u32,
    ) -> Result<bool, StepError> {
        let t0 = self.solver.t();
        let natural_h = self.solver.h();
        let remaining = t_stop - t0;
        let clamped = natural_h >= remaining;
        if clamped {
            self.solver.set_h(remaining);
        }
        let mut rejections = 0_u32;
        loop {
            self.attempted += 1;
            let evals = self.solver.step(ode).map_err(|e| match e {
                differential_equations::error::Error::StepSize { t, .. } => StepError::StepSize {
                    t_s: t,
                    h_s: self.solver.h(),
                },
                _ => StepError::Solver {
                    t_s: t0,
                    reason: "step failed",
                },
            })?;
            self.evaluations += evals.function as u64;
            if !matches!(self.solver.status(), Status::RejectedStep) {
                break;
            }
            rejections += 1;
            self.most_rejections = self.most_rejections.max(rejections);
            if rejections > max_rejections {
                let h = self.solver.h();
                let y = *self.solver.y();
                return Err(StepError::Rejected {
                    t_s: t0,
                    h_s: h,
                    rejections,
                    limit: max_rejections,
                    non_finite: non_finite_rate(ode, t0, &y)
                        .or_else(|| non_finite_rate(ode, t0 + h, &y)),
                });
            }
        }
        self.accepted += 1;
        let landed = reached(self.solver.t(), t_stop);
        if landed && clamped {
            // The short landing step says nothing about the step size the solution
            // allows: go on with the step the controller had chosen before.
            self.solver.set_h(natural_h);
        }
        let (t, h) = (self.solver.t(), self.solver.h());
        if h.abs() < min_step_s(t) {
            return Err(StepError::StepSize { t_s: t, h_s: h });
        }
        Ok(landed)
    }

    /// Dense output at `t` inside the last step [`Self::t_prev`, `Self::t`]: Hairer's
    /// 7th-order continuous extension of DOP853 (`contd8`).
    ///
    /// The crate's own `interpolate` (0.7.0) evaluates the higher-order part of that
    /// polynomial with s and 1 − s swapped: exact at both ends and mid-step, wrong elsewhere
    /// (measured on the 20 km default case: 1.6e-6 m in ρ and 1.3e-9 of the energy at 0.3
    /// of a 12.8 s step, against 1e-13 at its ends). With s' = 1 − s its value at the
    /// mirrored time is B(s') = H(s') + s²s'²·Q(s), where H is the cubic Hermite part and
    /// Q(s) the true higher-order part, so the true contd8 is
    /// C(s) = H(s) + s²s'²·Q(s) = B(s') + H(s) − H(s')
    ///      = B(s') + (2s − 1)·(Δy + s s'·(2Δy − h(f₀ + f₁))),
    /// with Δy the step's increment and f₀, f₁ the derivatives at its ends (evaluated here
    /// once per step end, the end's reused as the next step's start).
    pub fn interpolate<F: ODE<f64, [f64; DIM]>>(&mut self, ode: &F, t: f64) -> [f64; DIM] {
        let (t0, t1) = (self.solver.t_prev(), self.solver.t());
        let h = t1 - t0;
        if h <= 0.0 {
            return *self.solver.y();
        }
        let t = t.clamp(t0, t1);
        let (y0, y1) = (*self.solver.y_prev(), *self.solver.y());
        let f0 = self.slope(ode, 0, t0, &y0);
        let f1 = self.slope(ode, 1, t1, &y1);
        // In bounds (t0 + t1 − t within the step, clamped against rounding); the solver
        // only fails out of bounds.
        let mirrored = (t0 + t1 - t).clamp(t0, t1);
        let mut y = self.solver.interpolate(mirrored).unwrap_or(y1);
        let s = (t - t0) / h;
        let ss1 = s * (1.0 - s);
        for i in 0..DIM {
            let dy = y1[i] - y0[i];
            y[i] += (2.0 * s - 1.0) * (dy + ss1 * (2.0 * dy - h * (f0[i] + f1[i])));
        }
        y
    }

    /// The derivative at an end of the last step (`end` 0: its start `t`, `y`; 1: its
    /// end), from the cache when it holds that time, else evaluated once.
    fn slope<F: ODE<f64, [f64; DIM]>>(
        &mut self,
        ode: &F,
        end: usize,
        t: f64,
        y: &[f64; DIM],
    ) -> [f64; DIM] {
        #[allow(clippy::float_cmp)] // the same step end, bit for bit
        let cached = self
            .slopes
            .iter()
            .flatten()
            .find(|(at, _)| *at == t)
            .map(|&(_, f)| f);
        let f = cached.unwrap_or_else(|| {
            let mut f = [0.0; DIM];
            ode.diff(t, y, &mut f);
            self.evaluations += 1;
            f
        });
        self.slopes[end] = Some((t, f));
        f
    }
}

/// The name of the first derivative of `ode` at (`t`, `y`) that is not finite, if any.
/// Called only when the integrator gives up: checking every evaluation costs ~5 % of the
/// plant's instructions.
#[cold]
#[inline(never)]
fn non_finite_rate<F: ODE<f64, [f64; DIM]>>(
    ode: &F,
    t: f64,
    y: &[f64; DIM],
) -> Option<&'static str> {
    let mut rates = [0.0; DIM];
    ode.diff(t, y, &mut rates);
    let k = rates.iter().position(|v| !v.is_finite())?;
    RATE_NAMES.get(k).copied()
}

/// Smallest step the controller may propose after an accepted step at time `t`, s:
/// 1e-9 s, or 64 units in the last place of `t` once that is larger (2.4e-7 s after a
/// year). No step the controller proposed was below 0.05 s in any case measured (every
/// built-in scenario over 2 h; free days up to 10 rad/s on a 4 km tether at rtol 1e-13),
/// so a step below this is a collapse, not physics.
pub fn min_step_s(t: f64) -> f64 {
    (64.0 * f64::EPSILON * t.abs()).max(1e-9)
}

/// True if `t` equals `t_stop` up to a few units in the last place (t_prev + h rounds,
/// and a runner's k·Δt differs from a winch's t + Δt by an ulp or two).
pub(crate) fn reached(t: f64, t_stop: f64) -> bool {
    (t - t_stop).abs() <= 4.0 * f64::EPSILON * t_stop.abs().max(1.0)
}
