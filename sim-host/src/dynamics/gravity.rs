//! Exact gravity on the two end masses, resolved as the paper's Eqs 4–6 and 17 need it.
//!
//! With û = cos α r̂ + sin α t̂ (see [`crate::dynamics::state`] for the convention) the end masses
//! are at distances |OS1| = √(ρ² − 2ρλ2 l cos α + (λ2 l)²) and
//! |OS2| = √(ρ² + 2ρλ1 l cos α + (λ1 l)²) from the centre. The torque terms of Eqs 5, 6
//! and the tether-axis term of Eq 17 contain 1/|OS1|³ − 1/|OS2|³, a difference of two
//! numbers equal to about l/ρ: it is computed here from the exact identity
//! |OS2|² − |OS1|² = l (2ρ cos α + (λ1 − λ2) l), so no digits are lost to cancellation.

/// Gravity terms at one instant (all per unit total mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityTerms {
    /// |OS1|, distance of end mass 1 from the centre, m.
    pub r1_m: f64,
    /// |OS2|, distance of end mass 2 from the centre, m.
    pub r2_m: f64,
    /// Right-hand side of Eq 4: radial acceleration of the mass center, m/s².
    pub radial_m_s2: f64,
    /// Right-hand side of Eq 5: transverse acceleration of the mass center, m/s².
    pub transverse_m_s2: f64,
    /// Right-hand side of Eq 6 (= Eq 21's V, times 1): transverse relative acceleration
    /// of mass 2 with respect to mass 1, m/s².
    pub spin_m_s2: f64,
    /// Gravity part of the right-hand side of Eq 17: relative acceleration along the
    /// tether, m/s².
    pub axial_m_s2: f64,
    /// Exact potential energy −μλ1/|OS1| − μλ2/|OS2|, J/kg.
    pub potential_j_kg: f64,
}

impl GravityTerms {
    /// Evaluates the terms for polar radius `rho`, azimuth `alpha`, length `l`.
    pub fn new(mu: f64, lambda1: f64, rho: f64, alpha: f64, l: f64) -> Self {
        let lambda2 = 1.0 - lambda1;
        let (sin_a, cos_a) = alpha.sin_cos();
        let r1_sq = rho * rho - 2.0 * rho * lambda2 * l * cos_a + lambda2 * lambda2 * l * l;
        let r2_sq = rho * rho + 2.0 * rho * lambda1 * l * cos_a + lambda1 * lambda1 * l * l;
        let (r1, r2) = (r1_sq.sqrt(), r2_sq.sqrt());
        let inv_r1_3 = 1.0 / (r1_sq * r1);
        let inv_r2_3 = 1.0 / (r2_sq * r2);
        // 1/r1³ − 1/r2³ = (r2³ − r1³)/(r1³ r2³) = (r2² − r1²)(r1² + r1 r2 + r2²)/((r1 + r2) r1³ r2³)
        let d_sq = l * (2.0 * rho * cos_a + (lambda1 - lambda2) * l);
        let diff = d_sq * (r1_sq + r1 * r2 + r2_sq) / (r1 + r2) * inv_r1_3 * inv_r2_3;
        Self {
            r1_m: r1,
            r2_m: r2,
            radial_m_s2: -mu * lambda1 * (rho - lambda2 * l * cos_a) * inv_r1_3
                - mu * lambda2 * (rho + lambda1 * l * cos_a) * inv_r2_3,
            transverse_m_s2: mu * lambda1 * lambda2 * l * sin_a * diff,
            spin_m_s2: -mu * rho * sin_a * diff,
            axial_m_s2: mu * (rho * cos_a - lambda2 * l) * inv_r1_3
                - mu * (rho * cos_a + lambda1 * l) * inv_r2_3,
            potential_j_kg: -mu * lambda1 / r1 - mu * lambda2 / r2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cancellation-free form equals the printed Eq 5/6 expressions to 1e-9 relative
    /// (the printed difference loses about log10(ρ/l) ≈ 2.5 digits, so ~1e-13 agreement
    /// is expected; 1e-9 leaves room while still catching a wrong sign or factor).
    #[test]
    fn torque_terms_match_printed_equations() {
        let (mu, l1, rho, l) = (3.986e14, 0.3, 6.8e6, 50e3);
        for k in 0..12 {
            let a = 0.1 + k as f64 * 0.5;
            let g = GravityTerms::new(mu, l1, rho, a, l);
            let printed6 =
                -mu * rho * a.sin() / g.r1_m.powi(3) + mu * rho * a.sin() / g.r2_m.powi(3);
            assert!(
                (g.spin_m_s2 - printed6).abs() <= 1e-9 * printed6.abs(),
                "{k}"
            );
            let printed5 =
                mu * l1 * (1.0 - l1) * l * a.sin() * (1.0 / g.r1_m.powi(3) - 1.0 / g.r2_m.powi(3));
            assert!((g.transverse_m_s2 - printed5).abs() <= 1e-9 * printed5.abs());
        }
    }

    /// First order in l/ρ, the torque term of Eq 6 is −(3μ/ρ²) l sin α cos α (a 2.5 %
    /// relative tolerance covers the next order, ~ 3 l/ρ = 2.2 % at l = 50 km).
    #[test]
    fn torque_matches_gravity_gradient_limit() {
        let (mu, rho, l) = (3.986e14, 6.8e6, 50e3);
        let a: f64 = 0.6;
        let g = GravityTerms::new(mu, 0.5, rho, a, l);
        let gg = -3.0 * mu / rho.powi(2) * (l / rho) * a.sin() * a.cos();
        assert!(
            (g.spin_m_s2 - gg).abs() < 0.025 * gg.abs(),
            "{} vs {gg}",
            g.spin_m_s2
        );
    }
}
