//! Numerical integration of the averaged equations (paper Eqs 9–10) with a fixed tether,
//! and per-orbit means of osculating elements, to check the analytic averaged results.

use differential_equations::methods::ExplicitRungeKutta;
use differential_equations::ode::ODE;
use differential_equations::prelude::IVP;
use tether_sim::averaged::tidal::perturbation_force;
use tether_sim::{Elements, State, ValidParams};

/// Eqs 9–10 on [ρ, ρ̇, φ, φ̇]: ρ̈ = ρφ̇² − μ/ρ² + F_r(ρ, l), φ̈ = −2ρ̇φ̇/ρ.
struct Averaged {
    params: ValidParams,
    length_m: f64,
}

impl ODE<f64, [f64; 4]> for Averaged {
    fn diff(&self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
        let [rho, rho_dot, _phi, phi_dot] = *y;
        let mu = self.params.mu_m3_s2();
        *dydt = [
            rho_dot,
            rho * phi_dot * phi_dot - mu / (rho * rho)
                + perturbation_force(&self.params, rho, self.length_m),
            phi_dot,
            -2.0 * rho_dot * phi_dot / rho,
        ];
    }
}

/// The averaged orbit from `start` at t = 0 with a tether of `length_m`, at each of
/// `times` (increasing, > 0), DOP853 at `rtol`. The spin part of the returned states is
/// that of `start` (the averaged model does not move it).
pub fn integrate(
    params: ValidParams,
    length_m: f64,
    start: &State,
    times: &[f64],
    rtol: f64,
) -> Vec<State> {
    let y0 = [
        start.rho_m,
        start.rho_dot_m_s,
        start.phi_rad,
        start.phi_dot_rad_s,
    ];
    let v = start.rho_m * start.phi_dot_rad_s;
    let atol = vec![
        rtol * start.rho_m,
        rtol * v,
        rtol,
        rtol * start.phi_dot_rad_s,
    ];
    let model = Averaged { params, length_m };
    let method = ExplicitRungeKutta::dop853()
        .rtol(rtol)
        .atol(atol)
        .max_steps(usize::MAX);
    let t_end = *times.last().expect("at least one output time");
    IVP::ode(&model, 0.0, t_end, y0)
        .method(method)
        .t_eval(times)
        .solve()
        .expect("averaged integration")
        .y
        .iter()
        .map(|y| State {
            rho_m: y[0],
            rho_dot_m_s: y[1],
            phi_rad: y[2],
            phi_dot_rad_s: y[3],
            ..*start
        })
        .collect()
}

/// Mean (a, e, ω) of each full window of `samples_per_orbit` consecutive samples, with ω
/// unwrapped along the samples first.
pub fn orbit_means(mu: f64, states: &[State], samples_per_orbit: usize) -> Vec<[f64; 3]> {
    let mut unwrapped = Vec::with_capacity(states.len());
    let mut previous: Option<f64> = None;
    for s in states {
        let el = Elements::from_state(mu, s);
        let mut w = el.arg_perigee_rad;
        if let Some(p) = previous {
            w += core::f64::consts::TAU * ((p - w) / core::f64::consts::TAU).round();
        }
        previous = Some(w);
        unwrapped.push([el.semi_major_axis_m, el.eccentricity, w]);
    }
    unwrapped
        .chunks_exact(samples_per_orbit)
        .map(|chunk| {
            let n = chunk.len() as f64;
            let mut mean = [0.0; 3];
            for s in chunk {
                for (m, v) in mean.iter_mut().zip(s) {
                    *m += v / n;
                }
            }
            mean
        })
        .collect()
}
