//! Kinematics of a winch move within the rate and acceleration limits: how long it takes.
//!
//! Summary: a move of Δl from rest to rest at rate limit v and acceleration limit a is a
//! trapezoid (accelerate, cruise, brake) when Δl ≥ v²/a, taking Δl/v + v/a, else a
//! triangle, taking 2√(Δl/a). The laws plan their switching with it (Tables 2–4: the
//! transition is centred on the switching point) and the configuration keeps the time of
//! the full swing l_min ↔ l_max.
//!
//! I/O: in, Δl and the two limits; out, the time, s.

/// Time for a rate- and acceleration-limited move of `delta_m`, s (0 for non-positive or
/// non-finite input; ∞ when the limits are not positive).
pub fn transition_time_s(delta_m: f32, rate_max_m_s: f32, accel_max_m_s2: f32) -> f32 {
    if !(delta_m > 0.0 && delta_m.is_finite()) {
        return 0.0;
    }
    if !(rate_max_m_s > 0.0 && accel_max_m_s2 > 0.0) {
        return f32::INFINITY;
    }
    let v = rate_max_m_s;
    if delta_m >= v * v / accel_max_m_s2 {
        delta_m / v + v / accel_max_m_s2
    } else {
        2.0 * libm::sqrtf(delta_m / accel_max_m_s2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Trapezoid and triangle profiles, exact to f32 rounding (1e-5 relative).
    #[test]
    fn transition_time_profiles() {
        assert!((transition_time_s(6000.0, 10.0, 1.0) - 610.0).abs() < 1e-3);
        assert!((transition_time_s(50.0, 10.0, 1.0) - 2.0 * 50.0f32.sqrt()).abs() < 1e-4);
        assert_eq!(transition_time_s(0.0, 10.0, 1.0), 0.0);
        assert_eq!(transition_time_s(f32::NAN, 10.0, 1.0), 0.0);
        assert_eq!(transition_time_s(1.0, 0.0, 1.0), f32::INFINITY);
    }
}
