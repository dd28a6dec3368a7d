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
//! get rtol_i = 0: they grow without bound (α by ~300 rad per orbit at a fast spin), and
//! a tolerance relative to their size would loosen their control as the run goes on
//! (at rtol 1e-10 that alone made the energy drift 2.6e-9 over 10 orbits at l = 180 km).

use differential_equations::interpolate::Interpolation;
use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;

use crate::state::DIM;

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
    /// The step size collapsed (the equations became singular or stiff) at `t_s`.
    #[error("step size collapsed at t = {t_s} s")]
    StepSize {
        /// Time reached, s.
        t_s: f64,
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
        })
    }

    /// Time of the last accepted step, s.
    pub fn t(&self) -> f64 {
        self.solver.t()
    }

    /// State at the last accepted step.
    pub fn y(&self) -> &[f64; DIM] {
        self.solver.y()
    }

    /// Time of the step before the last one, s (start of the dense-output interval).
    pub fn t_prev(&self) -> f64 {
        self.solver.t_prev()
    }

    /// Takes one accepted step that does not pass `t_stop`, landing on it if the natural
    /// step would cross it. Returns true when the integration has reached `t_stop`.
    pub fn step_toward<F: ODE<f64, [f64; DIM]>>(
        &mut self,
        ode: &F,
        t_stop: f64,
    ) -> Result<bool, StepError> {
        let t0 = self.solver.t();
        let natural_h = self.solver.h();
        let remaining = t_stop - t0;
        let clamped = natural_h >= remaining;
        if clamped {
            self.solver.set_h(remaining);
        }
        loop {
            self.attempted += 1;
            let evals = self.solver.step(ode).map_err(|e| match e {
                differential_equations::error::Error::StepSize { t, .. } => {
                    StepError::StepSize { t_s: t }
                }
                _ => StepError::Solver {
                    t_s: t0,
                    reason: "step failed",
                },
            })?;
            self.evaluations += evals.function as u64;
            if !matches!(self.solver.status(), Status::RejectedStep) {
                break;
            }
        }
        self.accepted += 1;
        let landed = reached(self.solver.t(), t_stop);
        if landed && clamped {
            // The short landing step says nothing about the step size the solution
            // allows: go on with the step the controller had chosen before.
            self.solver.set_h(natural_h);
        }
        Ok(landed)
    }

    /// Dense output at `t` inside the last step [`Self::t_prev`, `Self::t`].
    pub fn interpolate(&mut self, t: f64) -> [f64; DIM] {
        let t = t.clamp(self.solver.t_prev(), self.solver.t());
        // In bounds by the clamp; the solver only fails out of bounds.
        self.solver.interpolate(t).unwrap_or(*self.solver.y())
    }
}

/// True if `t` equals `t_stop` up to a few units in the last place (t_prev + h rounds,
/// and a runner's k·Δt differs from a winch's t + Δt by an ulp or two).
pub(crate) fn reached(t: f64, t_stop: f64) -> bool {
    (t - t_stop).abs() <= 4.0 * f64::EPSILON * t_stop.abs().max(1.0)
}
