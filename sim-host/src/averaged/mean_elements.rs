//! Mean-element rates under a tether-length schedule l(f) (paper Eqs 27–29) and a
//! propagator of the mean elements for months of simulated time.
//!
//! Summary: F_r (Eq 22) is radial, so in Gauss's equations only its radial terms act
//! (Eqs 23–25); averaged over one orbit with dt = (1 − e²)^{3/2}/(n(1 + e cos f)²) df:
//! - ȧ = e(1 − e²)/(πn) · I_s                 (Eq 27)
//! - ė = (1 − e²)²/(2πna) · I_s               (Eq 28)
//! - ω̇ = (1 − e²)²/(2πnae) · I_c              (Eq 29)
//!
//! with I_s = ∫₀^{2π} sin f F_r/(1 + e cos f)² df, I_c = ∫₀^{2π} −cos f F_r/(1 + e cos f)² df
//! and F_r evaluated at ρ = p/(1 + e cos f), l = l(f). So ȧ/ė = 2ea/(1 − e²) for every
//! schedule, and p = a(1 − e²) is constant (ṗ = ȧ(1 − e²) − 2aeė = 0).
//!
//! Algorithm: I_s and I_c together, one F_r per node, by 48-point Gauss–Legendre on each arc between the schedule's
//! switch anomalies (so a bang-bang schedule like Table 3 is integrated exactly piece by
//! piece, not across its jumps). The propagator carries (a, e cos ω, e sin ω), which stay
//! regular as e → 0, with fixed-step classical Runge–Kutta (written here: four stages on
//! a 3-component state whose rates change over weeks; a step of a quarter day is ~4 orbits
//! and the rates move by ~1e-3 of themselves over it).
//!
//! Assumptions: the spin is fast (the averaged model holds) and the length changes are
//! instantaneous at the switch anomalies (Table 3's idealization); F_r ≪ μ/ρ².

use core::f64::consts::{PI, TAU};
use core::num::NonZeroUsize;

use gauss_quad::GaussLegendre;

use crate::averaged::tidal::perturbation_force;
use crate::dynamics::params::ValidParams;
use crate::dynamics::state::wrap_angle;

/// Tether length as a function of the true anomaly of the mass center.
pub trait LengthSchedule {
    /// Length at true anomaly `f_rad` ∈ [0, 2π), m.
    fn length_m(&self, f_rad: f64) -> f64;

    /// True anomalies in [0, 2π), increasing, where the length jumps (empty if smooth).
    fn switches_rad(&self) -> &[f64] {
        &[]
    }
}

/// Any smooth function of f is a schedule (e.g. `|_f| 20e3` for a fixed tether).
impl<F: Fn(f64) -> f64> LengthSchedule for F {
    fn length_m(&self, f_rad: f64) -> f64 {
        self(f_rad)
    }
}

/// Which way a Table 3 schedule moves a and e.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Apsides {
    /// \[ȧ\]_max: retrieve to l_min at perigee (f = 0), deploy to l_max at apogee (f = π).
    Raise,
    /// \[ȧ\]_min: deploy to l_max at perigee, retrieve to l_min at apogee.
    Lower,
}

/// The Table 3 schedule: the length switches between l_min and l_max at f = 0 and π.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApsidesSchedule {
    /// Shortest length, m.
    pub length_min_m: f64,
    /// Longest length, m.
    pub length_max_m: f64,
    /// Raise or lower a (and e).
    pub direction: Apsides,
}

/// Switch anomalies of Table 3.
const APSIDES: [f64; 2] = [0.0, PI];

impl LengthSchedule for ApsidesSchedule {
    fn length_m(&self, f_rad: f64) -> f64 {
        let outbound = wrap_angle(f_rad) < PI;
        match (self.direction, outbound) {
            (Apsides::Raise, true) | (Apsides::Lower, false) => self.length_min_m,
            (Apsides::Raise, false) | (Apsides::Lower, true) => self.length_max_m,
        }
    }

    fn switches_rad(&self) -> &[f64] {
        &APSIDES
    }
}

/// Mean Keplerian elements of the mass center.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanElements {
    /// Semi-major axis a, m.
    pub semi_major_axis_m: f64,
    /// Eccentricity e, in [0, 1).
    pub eccentricity: f64,
    /// Argument of perigee ω, rad.
    pub arg_perigee_rad: f64,
}

impl MeanElements {
    /// Semi-latus rectum p = a(1 − e²), m.
    pub fn semi_latus_rectum_m(&self) -> f64 {
        self.semi_major_axis_m * (1.0 - self.eccentricity * self.eccentricity)
    }

    /// Perigee radius a(1 − e), m.
    pub fn perigee_m(&self) -> f64 {
        self.semi_major_axis_m * (1.0 - self.eccentricity)
    }
}

/// Orbit-averaged rates of the mean elements (Eqs 27–29).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanRates {
    /// ȧ, m/s.
    pub semi_major_axis_m_s: f64,
    /// ė, 1/s.
    pub eccentricity_per_s: f64,
    /// e·ω̇, rad/s (finite as e → 0).
    pub e_times_arg_perigee_rad_s: f64,
}

impl MeanRates {
    /// ω̇ = (e·ω̇)/e, rad/s (infinite or NaN for a circular orbit).
    pub fn arg_perigee_rad_s(&self, eccentricity: f64) -> f64 {
        self.e_times_arg_perigee_rad_s / eccentricity
    }
}

/// Gauss–Legendre rule of the rates.
fn rule() -> GaussLegendre {
    GaussLegendre::new(NonZeroUsize::new(48).unwrap_or(NonZeroUsize::MIN))
}

/// The rates of Eqs 27–29 at `elements` under `schedule`.
pub fn mean_rates<S: LengthSchedule + ?Sized>(
    params: &ValidParams,
    elements: &MeanElements,
    schedule: &S,
) -> MeanRates {
    mean_rates_with(params, elements, schedule, &rule())
}

/// [`mean_rates`] with a prepared quadrature rule.
fn mean_rates_with<S: LengthSchedule + ?Sized>(
    params: &ValidParams,
    elements: &MeanElements,
    schedule: &S,
    quad: &GaussLegendre,
) -> MeanRates {
    let (a, e) = (elements.semi_major_axis_m, elements.eccentricity);
    let p = elements.semi_latus_rectum_m();
    let n = (params.mu_m3_s2() / (a * a * a)).sqrt();
    let (mut i_s, mut i_c) = (0.0, 0.0);
    let switches = schedule.switches_rad();
    let first = switches.first().copied().unwrap_or(0.0);
    for k in 0..switches.len().max(1) {
        let start = switches.get(k).copied().unwrap_or(0.0);
        let end = switches.get(k + 1).copied().unwrap_or(first + TAU);
        // Gauss nodes are interior, so each arc sees only its own length. One pass over
        // the nodes gives both integrals: F_r is evaluated once per node.
        let (half, mid) = (0.5 * (end - start), 0.5 * (end + start));
        let (mut arc_s, mut arc_c) = (0.0, 0.0);
        for &(node, weight) in quad.as_node_weight_pairs() {
            let f = mid + half * node;
            let (sin_f, cos_f) = f.sin_cos();
            let denom = 1.0 + e * cos_f;
            let length = schedule.length_m(wrap_angle(f));
            let term = weight * perturbation_force(params, p / denom, length) / (denom * denom);
            arc_s += sin_f * term;
            arc_c -= cos_f * term;
        }
        i_s += half * arc_s;
        i_c += half * arc_c;
    }
    let q = 1.0 - e * e;
    MeanRates {
        semi_major_axis_m_s: e * q / (PI * n) * i_s,
        eccentricity_per_s: q * q / (TAU * n * a) * i_s,
        e_times_arg_perigee_rad_s: q * q / (TAU * n * a) * i_c,
    }
}

/// Why mean-element propagation stopped.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MeanElementsError {
    /// The mean perigee went below the body's surface at `t_s`.
    #[error("mean perigee {perigee_m} m below the surface at t = {t_s} s")]
    PerigeeBelowSurface {
        /// Time, s.
        t_s: f64,
        /// Mean perigee radius, m.
        perigee_m: f64,
    },
    /// The orbit stopped being an ellipse (e ≥ 1 or a ≤ 0) at `t_s`.
    #[error("mean orbit no longer elliptic at t = {t_s} s")]
    NotElliptic {
        /// Time, s.
        t_s: f64,
    },
}

impl MeanElementsError {
    /// The same stop on a clock that started `offset_s` earlier.
    pub fn delayed_by(self, offset_s: f64) -> Self {
        match self {
            Self::PerigeeBelowSurface { t_s, perigee_m } => Self::PerigeeBelowSurface {
                t_s: t_s + offset_s,
                perigee_m,
            },
            Self::NotElliptic { t_s } => Self::NotElliptic {
                t_s: t_s + offset_s,
            },
        }
    }

    /// When the propagation stopped, s.
    pub fn t_s(&self) -> f64 {
        match *self {
            Self::PerigeeBelowSurface { t_s, .. } | Self::NotElliptic { t_s } => t_s,
        }
    }
}

/// Propagates mean elements under a schedule with fixed-step Runge–Kutta 4.
pub struct MeanElementPropagator<'a, S: ?Sized> {
    params: ValidParams,
    schedule: &'a S,
    step_s: f64,
    stop_step_s: f64,
    quad: GaussLegendre,
}

/// The regular variables (a, k = e cos ω, h = e sin ω).
type Regular = [f64; 3];

impl<'a, S: LengthSchedule + ?Sized> MeanElementPropagator<'a, S> {
    /// A propagator with time step `step_s` (a quarter day, 21,600 s, keeps p constant to
    /// 1e-12 over a year in the default case).
    pub fn new(params: ValidParams, schedule: &'a S, step_s: f64) -> Self {
        Self {
            params,
            schedule,
            step_s,
            stop_step_s: step_s,
            quad: rule(),
        }
    }

    /// The same propagator locating a stop (the perigee reaching the surface, the orbit
    /// ceasing to be an ellipse) to within `stop_step_s` instead of a whole step: the
    /// step that fails is taken again from its start in steps of at most `stop_step_s`.
    pub fn locating_stops_within(mut self, stop_step_s: f64) -> Self {
        self.stop_step_s = stop_step_s.min(self.step_s);
        self
    }

    /// Rates of (a, k, h).
    fn derivative(&self, y: &Regular) -> Regular {
        let el = from_regular(y);
        let r = mean_rates_with(&self.params, &el, self.schedule, &self.quad);
        let (s, c) = el.arg_perigee_rad.sin_cos();
        [
            r.semi_major_axis_m_s,
            r.eccentricity_per_s * c - r.e_times_arg_perigee_rad_s * s,
            r.eccentricity_per_s * s + r.e_times_arg_perigee_rad_s * c,
        ]
    }

    /// Propagates `start` for `duration_s`, calling `observe(t, elements)` after every step.
    pub fn propagate(
        &self,
        start: MeanElements,
        duration_s: f64,
        mut observe: impl FnMut(f64, &MeanElements),
    ) -> Result<MeanElements, MeanElementsError> {
        let mut y = to_regular(&start);
        let mut t = 0.0;
        let mut step_s = self.step_s;
        while t < duration_s {
            let h = step_s.min(duration_s - t);
            let next = self.rk4(&y, h);
            let el = from_regular(&next);
            if let Err(stop) = self.check(t + h, &el) {
                if h > self.stop_step_s {
                    step_s = self.stop_step_s;
                    continue;
                }
                return Err(stop);
            }
            (y, t) = (next, t + h);
            observe(t, &el);
        }
        Ok(from_regular(&y))
    }

    /// One classical Runge–Kutta step of length `h` from `y`.
    fn rk4(&self, y: &Regular, h: f64) -> Regular {
        let add =
            |y: &Regular, k: &Regular, s: f64| [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]];
        let k1 = self.derivative(y);
        let k2 = self.derivative(&add(y, &k1, 0.5 * h));
        let k3 = self.derivative(&add(y, &k2, 0.5 * h));
        let k4 = self.derivative(&add(y, &k3, h));
        let mut out = *y;
        for i in 0..3 {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    /// Refuses a non-elliptic orbit or a perigee below the surface.
    fn check(&self, t_s: f64, el: &MeanElements) -> Result<(), MeanElementsError> {
        if !(el.semi_major_axis_m > 0.0 && el.eccentricity < 1.0) {
            return Err(MeanElementsError::NotElliptic { t_s });
        }
        if el.perigee_m() <= self.params.body_radius_m() {
            return Err(MeanElementsError::PerigeeBelowSurface {
                t_s,
                perigee_m: el.perigee_m(),
            });
        }
        Ok(())
    }
}

/// (a, e, ω) → (a, e cos ω, e sin ω).
fn to_regular(el: &MeanElements) -> Regular {
    let (s, c) = el.arg_perigee_rad.sin_cos();
    [
        el.semi_major_axis_m,
        el.eccentricity * c,
        el.eccentricity * s,
    ]
}

/// (a, e cos ω, e sin ω) → (a, e, ω).
fn from_regular(y: &Regular) -> MeanElements {
    MeanElements {
        semi_major_axis_m: y[0],
        eccentricity: y[1].hypot(y[2]),
        arg_perigee_rad: wrap_angle(y[2].atan2(y[1])),
    }
}
