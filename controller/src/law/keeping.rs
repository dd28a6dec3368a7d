//! Section V.B: orbit keeping with a prescribed averaged force.
//!
//! Summary: two laws that solve the length from the force every tick, since F_r depends on
//! ρ as well as l (Eq 22), so a constant force is not a constant length:
//! - constant F_r = C < 0: by Eqs 27–28 (∫ sin f·C/(1 + e cos f)² df = 0 by symmetry) the
//!   mean a and e do not change, while ω drifts (Eq 29's integral of −cos f·C/(1+e cos f)²
//!   is not zero);
//! - the frozen orbit F_r = A(1 + e cos f)², A < 0: then Eq 29's integrand −A cos f
//!   integrates to zero as well, so a, e and ω stay put.
//!
//! Algorithm: each tick the force target F(ρ, f) is turned into l with the inverse of the
//! series (`tidal.rs`, fixed Newton count). The target is checked against the
//! achievable range on the whole orbit, not only here: since every term of
//! F_r(ρ, l)·ρ² ∝ −(l/ρ)^{2n} shrinks in magnitude with ρ, the extremes over the orbit
//! are at perigee r_p and apogee r_a:
//! - constant C is achievable iff F_r(r_a, l_max) ≤ C ≤ F_r(r_p, l_min);
//! - A is achievable iff g(r_a, l_max) ≤ A ≤ g(r_p, l_min), g(ρ, l) = F_r(ρ, l)·ρ²/p²,
//!   because A(1 + e cos f)² = A·p²/ρ².
//!
//! (The paper writes the range as −F_max < F_r < −F_min.) Outside it the law refuses
//! with [`StopReason::ForceOutOfRange`](crate::mode::StopReason::ForceOutOfRange); it re-checks every tick, so a new orbit update
//! that makes the target unreachable stops it.
//!
//! I/O: in, [`LawInputs`](crate::law::LawInputs): the orbit's radius and true anomaly and
//! the averaged force model; out, a [`LawOutput`](crate::law::LawOutput) (the length
//! that gives the force, efficiency 1) or
//! [`StopReason::ForceOutOfRange`](crate::mode::StopReason::ForceOutOfRange) when no
//! length in [l_min, l_max] gives it.
//!
//! Parameters: `tether_min_m`, `tether_max_m`; μ and λ1 from the configuration (the
//! force model).
//!
//! Assumptions and limitations: averaged model; the winch tracks l(t) (the required
//! rate, ~2l·ρ̇/ρ, is mm/s in LEO); expected efficiency reported as 1 (continuous law).

use super::{LawInputs, LawOutput, LawResult};
use crate::mode::StopReason;

/// The achievable range [most negative, least negative] of a constant F_r, m/s².
pub fn constant_force_range_m_s2(inputs: &LawInputs<'_>) -> (f32, f32) {
    let c = inputs.cfg.config();
    let t = inputs.tidal;
    let o = &inputs.orbit;
    (
        t.radial_force_m_s2(o.apogee_radius_m(), c.tether_max_m),
        t.radial_force_m_s2(o.perigee_radius_m(), c.tether_min_m),
    )
}

/// The achievable range of the frozen-orbit amplitude A, m/s².
pub fn frozen_amplitude_range_m_s2(inputs: &LawInputs<'_>) -> (f32, f32) {
    let c = inputs.cfg.config();
    let t = inputs.tidal;
    let o = &inputs.orbit;
    let p = o.semi_latus_rectum_m();
    let g = |rho: f32, l: f32| t.radial_force_m_s2(rho, l) * (rho / p) * (rho / p);
    (
        g(o.apogee_radius_m(), c.tether_max_m),
        g(o.perigee_radius_m(), c.tether_min_m),
    )
}

fn length_for(inputs: &LawInputs<'_>, force_m_s2: f32) -> LawResult {
    let c = inputs.cfg.config();
    let l = inputs
        .tidal
        .length_for_force_m(inputs.orbit.radius_m, force_m_s2)
        .ok_or(StopReason::ForceOutOfRange)?;
    let target_length_m = crate::math::clamp(l, c.tether_min_m, c.tether_max_m);
    Ok(LawOutput {
        target_length_m,
        efficiency: 1.0,
    })
}

fn inside(x: f32, (lo, hi): (f32, f32)) -> bool {
    x >= lo && x <= hi
}

/// Constant-F_r keeping this tick.
///
/// # Errors
/// [`StopReason::ForceOutOfRange`] when `force_m_s2` is not achievable on this orbit.
pub fn fly_constant(force_m_s2: f32, inputs: &LawInputs<'_>) -> LawResult {
    if !inside(force_m_s2, constant_force_range_m_s2(inputs)) {
        return Err(StopReason::ForceOutOfRange);
    }
    length_for(inputs, force_m_s2)
}

/// Frozen-orbit keeping this tick: F_r = A(1 + e cos f)².
///
/// # Errors
/// [`StopReason::ForceOutOfRange`] when A is not achievable on this orbit.
pub fn fly_frozen(amplitude_m_s2: f32, inputs: &LawInputs<'_>) -> LawResult {
    if !inside(amplitude_m_s2, frozen_amplitude_range_m_s2(inputs)) {
        return Err(StopReason::ForceOutOfRange);
    }
    let o = &inputs.orbit;
    let g = 1.0 + o.eccentricity * crate::math::sin_cos(o.true_anomaly_rad).1;
    length_for(inputs, amplitude_m_s2 * g * g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::tests_support::{inputs_at, with};
    use core::f32::consts::TAU;

    /// A constant force in the middle of its range is met at every f (the length solved
    /// here gives back the force to 5e-6 relative, f32 inverse and forward roundings) and
    /// the length follows ρ (longer at apogee, where the field is weaker).
    #[test]
    fn constant_force_held_around_the_orbit() {
        with(|cfg, tidal| {
            let base = inputs_at(cfg, tidal, 0.0, 0.05);
            let (lo, hi) = constant_force_range_m_s2(&base);
            assert!(lo < hi);
            let target = 0.5 * (lo + hi);
            let mut lengths = [0.0f32; 2];
            for (k, f) in [0.0f32, core::f32::consts::PI].into_iter().enumerate() {
                let inputs = inputs_at(cfg, tidal, f, 0.05);
                let out = fly_constant(target, &inputs).unwrap();
                let got = tidal.radial_force_m_s2(inputs.orbit.radius_m, out.target_length_m);
                assert!(((got - target) / target).abs() < 5e-6);
                lengths[k] = out.target_length_m;
            }
            assert!(lengths[1] > lengths[0], "{lengths:?}");
            assert_eq!(
                fly_constant(hi * 0.5, &base),
                Err(StopReason::ForceOutOfRange)
            );
            assert_eq!(
                fly_constant(lo * 2.0, &base),
                Err(StopReason::ForceOutOfRange)
            );
        });
    }

    /// The frozen law makes F_r/(1 + e cos f)² = A at 24 points of the orbit (5e-6
    /// relative), and A outside the perigee/apogee range is refused.
    #[test]
    fn frozen_amplitude_held_and_range_checked() {
        with(|cfg, tidal| {
            let e = 0.02;
            let base = inputs_at(cfg, tidal, 0.0, e);
            let (lo, hi) = frozen_amplitude_range_m_s2(&base);
            assert!(lo < hi);
            let a = 0.5 * (lo + hi);
            for k in 0..24 {
                let f = k as f32 * TAU / 24.0;
                let inputs = inputs_at(cfg, tidal, f, e);
                let out = fly_frozen(a, &inputs).unwrap();
                let fr = tidal.radial_force_m_s2(inputs.orbit.radius_m, out.target_length_m);
                let g = 1.0 + e * libm::cosf(f);
                assert!(((fr / (g * g) - a) / a).abs() < 5e-6, "f={f}");
                let c = cfg.config();
                assert!(
                    out.target_length_m >= c.tether_min_m && out.target_length_m <= c.tether_max_m
                );
            }
            assert_eq!(
                fly_frozen(lo * 1.01, &base),
                Err(StopReason::ForceOutOfRange)
            );
            assert_eq!(
                fly_frozen(hi * 0.99, &base),
                Err(StopReason::ForceOutOfRange)
            );
        });
    }
}
