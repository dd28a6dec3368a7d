//! Table 4: advance or regress the argument of perigee ω by switching the tether length
//! at f = π/2 and f = 3π/2.
//!
//! Summary: by Eq 29, ω̇_avg ∝ ∫ −cos f · F_r/(1 + e cos f)² df with F_r < 0 growing in
//! magnitude with l. To advance ω, make F_r least negative (short) where −cos f > 0,
//! f ∈ (π/2, 3π/2), and most negative (long) where cos f > 0. So advance: at f = π/2
//! l_max → l_min, at f = 3π/2 l_min → l_max — the paper's Table 4 \[ω̇\]max rows; regress is
//! the reverse. The integrand is orthogonal to Eq 27's, so a and e stay put on average.
//!
//! Finite winch: as in Table 3 (`apsides.rs`), centred with ḟ and with the same
//! expected efficiency.
//!
//! I/O: in, [`LawInputs`](crate::law::LawInputs): the orbit state (true anomaly and its
//! rate, radius, e); out, a [`LawOutput`](crate::law::LawOutput) (l_max or l_min, and the
//! expected efficiency) or the [`StopReason`](crate::mode::StopReason) that refuses or
//! stops the law (`ForceOutOfRange` below `eccentricity_min`, `WinchTooSlow`).
//!
//! Parameters: `tether_min_m`, `tether_max_m`, `winch_rate_max_m_s`,
//! `winch_accel_max_m_s2`, `efficiency_min`, `eccentricity_min`.
//!
//! Assumptions and limitations: averaged model; e ≥ `eccentricity_min` (ω̇ ∝ 1/e and ω is
//! undefined on a circle: [`StopReason::ForceOutOfRange`](crate::mode::StopReason::ForceOutOfRange) below it).

use super::apsides::orbit_law_plan;
use super::switching::lookahead_phase_rad;
use super::{LawInputs, LawOutput, LawResult, Sense, extreme};
use crate::mode::StopReason;

/// Table 4 this tick.
///
/// # Errors
/// [`StopReason::ForceOutOfRange`] on a near-circular orbit; [`StopReason::WinchTooSlow`]
/// when the efficiency is below `efficiency_min`.
pub fn fly(sense: Sense, inputs: &LawInputs<'_>) -> LawResult {
    let c = inputs.cfg.config();
    if inputs.orbit.eccentricity < c.eccentricity_min {
        return Err(StopReason::ForceOutOfRange);
    }
    let (t, efficiency) = orbit_law_plan(inputs);
    if !(efficiency >= c.efficiency_min) {
        return Err(StopReason::WinchTooSlow);
    }
    let f = lookahead_phase_rad(
        inputs.orbit.true_anomaly_rad,
        inputs.orbit.true_anomaly_rate_rad_s,
        t,
    );
    let short = crate::math::cos_is_negative(f) == (sense == Sense::Increase);
    Ok(LawOutput {
        target_length_m: extreme(inputs.cfg, !short),
        efficiency,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::tests_support::{inputs_at, with};
    use core::f32::consts::{FRAC_PI_2, TAU};

    /// Advance: short on (π/2, 3π/2), long elsewhere; regress the reverse. Checked against
    /// the sign of Eq 29's integrand −cos f·F_r at 36 points away from the switches.
    #[test]
    fn advance_and_regress_follow_eq29() {
        with(|cfg, tidal| {
            for k in 0..36 {
                let f = (k as f32 + 0.5) * TAU / 36.0;
                let inputs = inputs_at(cfg, tidal, f, 0.01);
                let rho = inputs.orbit.radius_m;
                let integrand = |l: f32| -libm::cosf(f) * tidal.radial_force_m_s2(rho, l);
                let other = |l: f32| if l == 4_000.0 { 10_000.0 } else { 4_000.0 };
                let d1 = (f - FRAC_PI_2).abs();
                let d2 = (f - 3.0 * FRAC_PI_2).abs();
                if d1 > 0.2 && d2 > 0.2 {
                    let l = fly(Sense::Increase, &inputs).unwrap().target_length_m;
                    assert!(integrand(l) > integrand(other(l)), "advance at f={f}");
                    let l = fly(Sense::Decrease, &inputs).unwrap().target_length_m;
                    assert!(integrand(l) < integrand(other(l)), "regress at f={f}");
                }
            }
        });
    }

    /// Refused on a circular orbit.
    #[test]
    fn perigee_law_refused_on_circular_orbit() {
        with(|cfg, tidal| {
            let inputs = inputs_at(cfg, tidal, 1.0, 0.0);
            assert_eq!(
                fly(Sense::Increase, &inputs),
                Err(StopReason::ForceOutOfRange)
            );
        });
    }
}
