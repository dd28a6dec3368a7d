//! Tether length as a function of time: the input of the full model.
//!
//! The full model (Eqs 4–6) needs l, l̇ at every instant and the tension (Eq 17) needs
//! l̈. A [`LengthProfile`] gives all three and says where it stops being smooth, so the
//! integrator can stop exactly there instead of stepping across a kink in l̈ (which
//! would cost the high-order method its accuracy). Prescribed profiles for tests live
//! here; the winch model, which is also a profile, is in [`crate::dynamics::winch`].

/// Tether length and its first two time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthSample {
    /// Length l, m.
    pub length_m: f64,
    /// Rate l̇, m/s (> 0 deploying, < 0 retrieving).
    pub rate_m_s: f64,
    /// Acceleration l̈, m/s².
    pub accel_m_s2: f64,
}

/// A source of tether length l(t), smooth between known break times.
pub trait LengthProfile {
    /// l, l̇, l̈ at time `t_s`.
    fn at(&self, t_s: f64) -> LengthSample;

    /// End of the smooth piece that contains `t_s` (the first break time strictly after
    /// `t_s`), or `f64::INFINITY` if the profile is smooth from `t_s` on.
    fn smooth_until(&self, t_s: f64) -> f64;

    /// Called by the plant when integration reaches a break time `t_s`, before it goes on.
    /// A profile that plans its future piece by piece (the winch) plans the next piece
    /// here; the default does nothing.
    fn reached_break(&mut self, t_s: f64) {
        let _ = t_s;
    }

    /// The time the current smooth piece started by a change made to the profile (a
    /// command, or [`Self::reached_break`] planning the next piece): a plant that has
    /// integrated past that time with the profile as it was must go back to it. A profile
    /// that changes this way gives at earlier times (back to the change before) the motion
    /// that held there. `f64::NEG_INFINITY` (the default) for a profile fixed in advance.
    fn changed_at(&self) -> f64 {
        f64::NEG_INFINITY
    }

    /// True when [`Self::at`] past [`Self::smooth_until`] goes on with the current piece's
    /// smooth formula until [`Self::reached_break`] is called: the break is then only where
    /// the profile may change, and a plant may step across it and sample the step's dense
    /// output there. False (the default): the profile has a kink there, and a step must
    /// end on it.
    fn extends_smoothly(&self) -> bool {
        false
    }

    /// The shortest and longest length this profile can produce, m: `(l_min, l_max)`.
    /// The plant checks them against the central body and the orbit when it is built.
    fn range_m(&self) -> (f64, f64);
}

/// A tether of fixed length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantLength {
    /// Length, m.
    pub length_m: f64,
}

impl LengthProfile for ConstantLength {
    fn at(&self, _t_s: f64) -> LengthSample {
        LengthSample {
            length_m: self.length_m,
            rate_m_s: 0.0,
            accel_m_s2: 0.0,
        }
    }

    fn smooth_until(&self, _t_s: f64) -> f64 {
        f64::INFINITY
    }

    fn range_m(&self) -> (f64, f64) {
        (self.length_m, self.length_m)
    }
}

/// One smooth deployment or retrieval: l holds `from_m` until `start_s`, moves to `to_m`
/// along the quintic smoothstep s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ over `duration_s`, then holds.
///
/// l̇ and l̈ are continuous and zero at both ends; the third derivative jumps there, which
/// is why `start_s` and `start_s + duration_s` are reported as break times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothChange {
    /// Length before the change, m.
    pub from_m: f64,
    /// Length after the change, m (larger: deployment; smaller: retrieval).
    pub to_m: f64,
    /// Time the change starts, s.
    pub start_s: f64,
    /// Time the change takes, s (> 0).
    pub duration_s: f64,
}

impl SmoothChange {
    /// Largest |l̇| during the change: 15/8 of the mean rate, m/s.
    pub fn peak_rate_m_s(&self) -> f64 {
        1.875 * (self.to_m - self.from_m).abs() / self.duration_s
    }
}

impl LengthProfile for SmoothChange {
    fn at(&self, t_s: f64) -> LengthSample {
        let tau = ((t_s - self.start_s) / self.duration_s).clamp(0.0, 1.0);
        let delta = self.to_m - self.from_m;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
        let ds = 30.0 * t2 * (1.0 - tau) * (1.0 - tau);
        let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
        LengthSample {
            length_m: self.from_m + delta * s,
            rate_m_s: delta * ds / self.duration_s,
            accel_m_s2: delta * dds / (self.duration_s * self.duration_s),
        }
    }

    fn smooth_until(&self, t_s: f64) -> f64 {
        let end = self.start_s + self.duration_s;
        if t_s < self.start_s {
            self.start_s
        } else if t_s < end {
            end
        } else {
            f64::INFINITY
        }
    }

    fn range_m(&self) -> (f64, f64) {
        (self.from_m.min(self.to_m), self.from_m.max(self.to_m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derivatives are those of the length: central differences with step 1e-3 s agree
    /// to 1e-6 relative of the peak value (difference error ~ h² l⁽⁴⁾/6 ≈ 1e-9 here).
    #[test]
    fn smooth_change_derivatives_are_consistent() {
        let p = SmoothChange {
            from_m: 10e3,
            to_m: 4e3,
            start_s: 5.0,
            duration_s: 60.0,
        };
        let h = 1e-3;
        for k in 1..60 {
            let t = 5.0 + k as f64;
            let (a, b, c) = (p.at(t - h), p.at(t), p.at(t + h));
            let rate = (c.length_m - a.length_m) / (2.0 * h);
            let acc = (c.rate_m_s - a.rate_m_s) / (2.0 * h);
            assert!((rate - b.rate_m_s).abs() < 1e-6 * p.peak_rate_m_s());
            assert!((acc - b.accel_m_s2).abs() < 1e-6 * 6.0e3 * 5.8 / 3600.0);
        }
        assert!((p.at(0.0).length_m - 10e3).abs() < 1e-12);
        assert!((p.at(100.0).length_m - 4e3).abs() < 1e-9);
        assert!((p.at(35.0).rate_m_s.abs() - p.peak_rate_m_s()).abs() < 1e-9);
        assert!((p.smooth_until(0.0) - 5.0).abs() < 1e-12);
        assert!((p.smooth_until(5.0) - 65.0).abs() < 1e-12);
        assert!(p.smooth_until(65.0).is_infinite());
    }
}
