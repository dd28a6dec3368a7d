//! Independent formulation of the plant: the two end masses in inertial Cartesian
//! coordinates, the tether as a length constraint with its tension as a Lagrange
//! multiplier, integrated with Verner's 9(8) method.
//!
//! The masses are carried as their mass center R_c and separation d = R2 − R1 (both
//! inertial Cartesian; R1 = R_c − λ2 d, R2 = R_c + λ1 d). Carrying R1 and R2 themselves
//! was tried first: the spin then lives in the difference of two 6,800 km vectors, and a
//! step error of rtol·|R| dephases a 20 km tether's spin by ~rtol·|R|/l per step (4e-5 rad
//! after 10 orbits at rtol 1e-12), so that reference was the weaker side of the comparison.
//!
//! Per unit total mass, with u = d/|d|, g_i = −μR_i/|R_i|³ and τ the tension:
//! R̈_c = λ1 g1 + λ2 g2 (paper Eq 2), d̈ = g2 − g1 − τ u/(λ1λ2) (Eq 16). The constraint
//! C = ½(|d|² − l(t)²) = 0 differentiated twice, C̈ = d·d̈ + |ḋ|² − l l̈ − l̇² = 0, gives
//! τ = λ1λ2 [d·(g2 − g1) + |ḋ|² − l l̈ − l̇²]/|d|. Integrating C̈ = 0 alone lets C drift
//! (linearly and quadratically in time with the step errors), so the multiplier imposes
//! Baumgarte's stabilized C̈ + 2βĊ + β²C = 0 instead (adding 2βĊ + β²C inside the
//! bracket), which changes nothing on the exact solution, where C = Ċ = 0; β =
//! [`crate::cartesian::BAUMGARTE_RATE_RAD_S`] damps C in tens of seconds while β·h ≲ 1 for the steps.
//! Nothing here shares code with the polar equations of `tether_sim`: only the length
//! profile (the input) and the conversion of the initial state.

use differential_equations::methods::ExplicitRungeKutta;
use differential_equations::ode::ODE;
use differential_equations::prelude::IVP;
use tether_sim::{LengthProfile, State};

/// Rate β of the Baumgarte constraint stabilization, rad/s.
pub const BAUMGARTE_RATE_RAD_S: f64 = 0.05;

/// [c_x, c_y, d_x, d_y, ċ_x, ċ_y, ḋ_x, ḋ_y]: mass center and separation, m and m/s.
pub type Masses = [f64; 8];

/// The constrained two-mass model.
pub struct TwoMasses<'a, L> {
    /// μ, m³/s².
    pub mu: f64,
    /// λ1.
    pub lambda1: f64,
    /// Tether length source.
    pub length: &'a L,
}

/// Point-mass gravity −μ r/|r|³ at (x, y).
fn gravity(mu: f64, x: f64, y: f64) -> (f64, f64) {
    let r2 = x * x + y * y;
    let k = -mu / (r2 * r2.sqrt());
    (k * x, k * y)
}

impl<L: LengthProfile> TwoMasses<'_, L> {
    /// The gravity of the two masses, (g1, g2), at the state `y`.
    fn gravities(&self, y: &Masses) -> ((f64, f64), (f64, f64)) {
        let (l1, l2) = (self.lambda1, 1.0 - self.lambda1);
        let [cx, cy, dx, dy, ..] = *y;
        (
            gravity(self.mu, cx - l2 * dx, cy - l2 * dy),
            gravity(self.mu, cx + l1 * dx, cy + l1 * dy),
        )
    }

    /// The bracket of the multiplier, τ/(λ1λ2)·|d| (module doc), stabilized.
    fn bracket(&self, t: f64, y: &Masses) -> f64 {
        let [_, _, dx, dy, _, _, dvx, dvy] = *y;
        let ((g1x, g1y), (g2x, g2y)) = self.gravities(y);
        let tether = self.length.at(t);
        let (l, l_dot) = (tether.length_m, tether.rate_m_s);
        let c = 0.5 * (dx * dx + dy * dy - l * l);
        let c_dot = dx * dvx + dy * dvy - l * l_dot;
        let beta = BAUMGARTE_RATE_RAD_S;
        dx * (g2x - g1x) + dy * (g2y - g1y) + dvx * dvx + dvy * dvy
            - l * tether.accel_m_s2
            - l_dot * l_dot
            + 2.0 * beta * c_dot
            + beta * beta * c
    }

    /// The tether tension per unit total mass at time `t` and state `y`: the Lagrange
    /// multiplier τ = λ1λ2·bracket/|d| of the length constraint (module doc), N/kg.
    pub fn tension_n_kg(&self, t: f64, y: &Masses) -> f64 {
        let (l1, l2) = (self.lambda1, 1.0 - self.lambda1);
        l1 * l2 * self.bracket(t, y) / y[2].hypot(y[3])
    }

    /// The mechanical energy per unit total mass of the two masses at `y`: ½|Ṙc|² +
    /// ½λ1λ2|ḋ|² − μλ1/|R1| − μλ2/|R2|, J/kg (no tether model enters it).
    pub fn energy_j_kg(&self, y: &Masses) -> f64 {
        let (l1, l2) = (self.lambda1, 1.0 - self.lambda1);
        let [cx, cy, dx, dy, cvx, cvy, dvx, dvy] = *y;
        let r1 = (cx - l2 * dx).hypot(cy - l2 * dy);
        let r2 = (cx + l1 * dx).hypot(cy + l1 * dy);
        0.5 * (cvx * cvx + cvy * cvy) + 0.5 * l1 * l2 * (dvx * dvx + dvy * dvy)
            - self.mu * l1 / r1
            - self.mu * l2 / r2
    }
}

impl<L: LengthProfile> ODE<f64, Masses> for TwoMasses<'_, L> {
    fn diff(&self, t: f64, y: &Masses, dydt: &mut Masses) {
        let (l1, l2) = (self.lambda1, 1.0 - self.lambda1);
        let [_, _, dx, dy, cvx, cvy, dvx, dvy] = *y;
        let ((g1x, g1y), (g2x, g2y)) = self.gravities(y);
        let dist = dx.hypot(dy);
        // τ/(λ1λ2) u = bracket/|d| · d/|d|
        let k = self.bracket(t, y) / (dist * dist);
        *dydt = [
            cvx,
            cvy,
            dvx,
            dvy,
            l1 * g1x + l2 * g2x,
            l1 * g1y + l2 * g2y,
            g2x - g1x - k * dx,
            g2y - g1y - k * dy,
        ];
    }
}

/// The mass center and separation of polar `state` with tether sample (l, l̇)
/// (`tether_sim::dynamics::state` convention: d along θ = φ + α from the inertial X axis).
pub fn masses(state: &State, length_m: f64, rate_m_s: f64) -> Masses {
    let (sp, cp) = state.phi_rad.sin_cos();
    let (st, ct) = (state.phi_rad + state.alpha_rad).sin_cos();
    let vr = state.rho_dot_m_s;
    let vt = state.rho_m * state.phi_dot_rad_s;
    let w = length_m * state.spin_rate_rad_s();
    [
        state.rho_m * cp,
        state.rho_m * sp,
        length_m * ct,
        length_m * st,
        vr * cp - vt * sp,
        vr * sp + vt * cp,
        rate_m_s * ct - w * st,
        rate_m_s * st + w * ct,
    ]
}

/// Integrates the two-mass model from `y0` at t = 0 and returns the state at each of
/// `times` (increasing, > 0), with relative tolerance `rtol` (absolute floors `rtol`
/// times the initial size of each vector).
pub fn integrate<L: LengthProfile>(
    model: &TwoMasses<'_, L>,
    y0: Masses,
    times: &[f64],
    rtol: f64,
) -> Vec<Masses> {
    let t_end = *times.last().expect("at least one output time");
    let size = |i: usize| y0[i].hypot(y0[i + 1]);
    let scales = [size(0), size(2), size(4), size(6)];
    let atol: Vec<f64> = (0..8).map(|i| rtol * scales[i / 2]).collect();
    let method = ExplicitRungeKutta::rkv988e()
        .rtol(rtol)
        .atol(atol)
        .max_steps(usize::MAX);
    IVP::ode(model, 0.0, t_end, y0)
        .method(method)
        .t_eval(times)
        .solve()
        .expect("two-mass integration")
        .y
}
