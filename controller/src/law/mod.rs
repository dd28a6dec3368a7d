//! The control laws: pure functions from estimates to a target tether length.
//!
//! Summary: each law reads the estimates in [`LawInputs`](crate::law::LawInputs) and returns a [`LawOutput`](crate::law::LawOutput)
//! (target length and the efficiency it expects) or the [`StopReason`](crate::mode::StopReason) why it cannot
//! fly now. The same function admits a law at engagement and keeps checking it every
//! tick, so a law that becomes unflyable stops with its reason. Laws never command the
//! winch directly: `winch.rs` moves the length toward the target inside the limits.

use crate::config::ValidConfig;
use crate::estimator::SpinEstimate;
use crate::kepler::OrbitState;
use crate::mode::StopReason;
use crate::tidal::TidalModel;

/// Table 3: raise or lower a and e by switching at f = 0 and π.
pub mod apsides;
/// Section V.B: constant F_r and the frozen orbit.
pub mod keeping;
/// Table 4: advance or regress ω by switching at f = π/2 and 3π/2.
pub mod perigee;
/// Reel to a length and hold: the ordinary deployment or retrieval.
pub mod reel;
/// Table 2: spin angular momentum up or down by α quadrant.
pub mod spin;
/// Finite winch speed: transition time, centring, expected efficiency.
pub mod switching;

/// Which way a law drives its quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Sense {
    /// Increase (spin up, raise a, advance ω).
    Increase,
    /// Decrease (spin down, lower a, regress ω).
    Decrease,
}

impl Sense {
    /// +1 for [`Sense::Increase`], −1 for [`Sense::Decrease`].
    pub const fn sign(self) -> f32 {
        match self {
            Self::Increase => 1.0,
            Self::Decrease => -1.0,
        }
    }
}

/// Everything a law may read.
#[derive(Clone, Copy, Debug)]
pub struct LawInputs<'a> {
    /// The validated configuration.
    pub cfg: &'a ValidConfig,
    /// The averaged force model.
    pub tidal: &'a TidalModel,
    /// Spin estimate (α, α̇).
    pub spin: SpinEstimate,
    /// Tether length estimate, m.
    pub length_m: f32,
    /// Orbit state now.
    pub orbit: OrbitState,
    /// Time since the epoch of the orbit update the state is propagated from, s (≥ 0).
    pub orbit_age_s: f32,
}

/// What a law asks for this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LawOutput {
    /// Length the winch should move to, m, inside [l_min, l_max].
    pub target_length_m: f32,
    /// Expected efficiency against instantaneous switching, in [0, 1].
    pub efficiency: f32,
}

/// A law's verdict this tick.
pub type LawResult = Result<LawOutput, StopReason>;

/// l_max or l_min as the target of a bang-bang law.
fn extreme(cfg: &ValidConfig, long: bool) -> f32 {
    if long {
        cfg.config().tether_max_m
    } else {
        cfg.config().tether_min_m
    }
}

/// Fixtures shared by the law tests.
#[cfg(test)]
pub(crate) mod tests_support {
    use super::LawInputs;
    use crate::config::{Config, ValidConfig};
    use crate::estimator::{Freshness, SpinEstimate};
    use crate::kepler::OrbitState;
    use crate::tidal::TidalModel;

    /// Runs `body` with the default configuration (4–10 km, 50 m/s winch) and its model.
    pub fn with(body: impl FnOnce(&ValidConfig, &TidalModel)) {
        let cfg = Config::default().validate().unwrap();
        let tidal = TidalModel::new(cfg.config().lambda1, cfg.mu_f32());
        body(&cfg, &tidal);
    }

    /// Law inputs on a 7000 km orbit of eccentricity `e` at true anomaly `f`, with a
    /// fast prograde spin (0.5 rad/s) and the tether at 7 km.
    pub fn inputs_at<'a>(
        cfg: &'a ValidConfig,
        tidal: &'a TidalModel,
        f: f32,
        e: f32,
    ) -> LawInputs<'a> {
        let a = 7.0e6f32;
        let mu = cfg.mu_f32();
        let n = libm::sqrtf(mu / (a * a * a));
        let g = 1.0 + e * libm::cosf(f);
        let orbit = OrbitState {
            mean_anomaly_rad: f,
            true_anomaly_rad: f,
            radius_m: a * (1.0 - e * e) / g,
            true_anomaly_rate_rad_s: n * g * g / libm::powf(1.0 - e * e, 1.5),
            semi_major_axis_m: a,
            eccentricity: e,
            argument_of_perigee_rad: 0.0,
            mean_motion_rad_s: n,
            max_true_anomaly_rate_rad_s: n * (1.0 + e) * (1.0 + e) / libm::powf(1.0 - e * e, 1.5),
        };
        let spin = SpinEstimate {
            alpha_rad: 0.0,
            rate_rad_s: 0.5,
            freshness: Freshness::Fresh,
        };
        LawInputs {
            cfg,
            tidal,
            spin,
            length_m: 7_000.0,
            orbit,
            orbit_age_s: 0.0,
        }
    }
}
