//! Plant state in the paper's polar coordinates (Fig. 1, Eqs 4–6).
//!
//! Conventions (also in the crate docs):
//! - ρ, φ: polar radius and polar angle of the mass center in the inertial orbit plane,
//!   φ counter-clockwise from the inertial X axis.
//! - α: tether azimuth, measured from the **outward** local radial (the unit vector from
//!   the central body to the mass center) to the vector from mass 1 to mass 2,
//!   counter-clockwise (same sense as φ). Mass 1 sits at ρ r̂ − λ2 l û and mass 2 at
//!   ρ r̂ + λ1 l û with û = cos α r̂ + sin α t̂, which is what makes
//!   |OS1|² = ρ² − 2ρλ2 l cos α + (λ2 l)² in Eq 4 hold. The paper's Fig. 1 draws Cx
//!   toward the centre; with that axis Eq 4 would carry the opposite sign of cos α, so
//!   the equations as printed use the outward radial.
//! - Angles are bounded: the plant keeps φ and α in [0, 2π) and counts the whole turns it
//!   takes out of them in [`crate::dynamics::state::Turns`] (see [`crate::Plant::turns`]). An angle that grew without
//!   bound would lose precision with run length: at α ≈ 1e6 rad (a 30-day run at a fast spin)
//!   the spacing of `f64` values is 1.2e-10 rad, the integrator's whole tolerance on α.
//!   [`crate::dynamics::state::wrap_angle`] wraps any other angle for display.

/// Number of integrated components: the six of [`State`] plus the winch work.
pub(crate) const DIM: usize = 7;

/// Names of the time derivatives of the integrated components, in integration order.
pub(crate) const RATE_NAMES: [&str; DIM] = [
    "rho_dot_m_s",
    "rho_ddot_m_s2",
    "phi_dot_rad_s",
    "phi_ddot_rad_s2",
    "alpha_dot_rad_s",
    "alpha_ddot_rad_s2",
    "winch_work_rate_w_kg",
];

/// Mass-center and spin state (ρ, ρ̇, φ, φ̇, α, α̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Polar radius ρ of the mass center, m.
    pub rho_m: f64,
    /// Radial velocity ρ̇, m/s.
    pub rho_dot_m_s: f64,
    /// Polar angle φ of the mass center, rad. Any value on input; in [0, 2π) as the
    /// plant reports it ([`crate::Plant::turns`] counts the whole turns).
    pub phi_rad: f64,
    /// Polar angle rate φ̇, rad/s.
    pub phi_dot_rad_s: f64,
    /// Tether azimuth α from the outward local radial, rad. Any value on input; in [0, 2π)
    /// as the plant reports it ([`crate::Plant::turns`] counts the whole turns).
    pub alpha_rad: f64,
    /// Spin rate α̇ relative to the local radial, rad/s. The inertial spin rate is φ̇ + α̇.
    pub alpha_dot_rad_s: f64,
}

impl State {
    /// Circular-orbit start: mass center at radius `rho_m` on the X axis with the local
    /// circular speed √(μ/ρ), tether at azimuth `alpha_rad` spinning at inertial rate
    /// `spin_rate_rad_s` (= φ̇ + α̇).
    pub fn circular(mu_m3_s2: f64, rho_m: f64, alpha_rad: f64, spin_rate_rad_s: f64) -> Self {
        let n = (mu_m3_s2 / (rho_m * rho_m * rho_m)).sqrt();
        Self {
            rho_m,
            rho_dot_m_s: 0.0,
            phi_rad: 0.0,
            phi_dot_rad_s: n,
            alpha_rad,
            alpha_dot_rad_s: spin_rate_rad_s - n,
        }
    }

    /// Start at the perigee of a Kepler ellipse of perigee radius `perigee_m` and
    /// eccentricity `e` (mass center treated as a point mass), perigee on the X axis.
    pub fn at_perigee(
        mu_m3_s2: f64,
        perigee_m: f64,
        e: f64,
        alpha_rad: f64,
        spin_rate_rad_s: f64,
    ) -> Self {
        let h = (mu_m3_s2 * perigee_m * (1.0 + e)).sqrt();
        let phi_dot = h / (perigee_m * perigee_m);
        Self {
            rho_m: perigee_m,
            rho_dot_m_s: 0.0,
            phi_rad: 0.0,
            phi_dot_rad_s: phi_dot,
            alpha_rad,
            alpha_dot_rad_s: spin_rate_rad_s - phi_dot,
        }
    }

    /// Inertial spin rate φ̇ + α̇ of the tether, rad/s.
    pub fn spin_rate_rad_s(&self) -> f64 {
        self.phi_dot_rad_s + self.alpha_dot_rad_s
    }

    /// The components in integration order.
    pub(crate) fn to_array(self, work: f64) -> [f64; DIM] {
        [
            self.rho_m,
            self.rho_dot_m_s,
            self.phi_rad,
            self.phi_dot_rad_s,
            self.alpha_rad,
            self.alpha_dot_rad_s,
            work,
        ]
    }

    /// Inverse of [`State::to_array`] (drops the work component).
    pub(crate) fn from_array(y: &[f64; DIM]) -> Self {
        Self {
            rho_m: y[0],
            rho_dot_m_s: y[1],
            phi_rad: y[2],
            phi_dot_rad_s: y[3],
            alpha_rad: y[4],
            alpha_dot_rad_s: y[5],
        }
    }

    /// Name of the first non-finite component, if any.
    pub(crate) fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("rho_m", self.rho_m),
            ("rho_dot_m_s", self.rho_dot_m_s),
            ("phi_rad", self.phi_rad),
            ("phi_dot_rad_s", self.phi_dot_rad_s),
            ("alpha_rad", self.alpha_rad),
            ("alpha_dot_rad_s", self.alpha_dot_rad_s),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

/// Whole turns the plant has taken out of φ and α to keep them in [0, 2π): the continuous
/// angle is the reported one plus 2π times the count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Turns {
    /// Whole turns of the polar angle φ (orbits of the mass center, counter-clockwise).
    pub phi: i64,
    /// Whole turns of the tether azimuth α relative to the local radial.
    pub alpha: i64,
}

impl Turns {
    /// The continuous angles (φ, α) of `state`, rad: its angles plus these turns. For counting
    /// and display: as `f64` they lose resolution as they grow, which is why the plant does
    /// not integrate them.
    pub fn continuous_rad(&self, state: &State) -> (f64, f64) {
        (
            add_turns(state.phi_rad, self.phi),
            add_turns(state.alpha_rad, self.alpha),
        )
    }

    /// Wraps the angles of the integrated components `y` into [0, 2π) and adds the turns
    /// taken out. Returns true if an angle moved (exact no-op otherwise).
    pub(crate) fn take_from(&mut self, y: &mut [f64; DIM]) -> bool {
        let (phi, phi_turns) = split_turns(y[2]);
        let (alpha, alpha_turns) = split_turns(y[4]);
        y[2] = phi;
        y[4] = alpha;
        self.phi = self.phi.saturating_add(phi_turns);
        self.alpha = self.alpha.saturating_add(alpha_turns);
        phi_turns != 0 || alpha_turns != 0
    }
}

/// The rounding error of `TAU`: 2π = `TAU` + `TAU_LO` to about 1e-32 rad. Subtracting a turn
/// as the two parts keeps N wraps from adding N × 2.4e-16 rad of bias.
const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;

/// Splits `angle` (finite) into its part in [0, 2π) and the whole turns removed:
/// `angle = wrapped + 2π·turns`, the wrapped part exact to rounding (one turn out of an angle
/// in [2π, 4π) is exact, then `TAU_LO` rounds once). Non-finite angles are returned as they
/// are with no turns (the plant refuses or stops on them).
pub(crate) fn split_turns(angle: f64) -> (f64, i64) {
    use core::f64::consts::TAU;
    if !angle.is_finite() || (0.0..TAU).contains(&angle) {
        return (angle, 0);
    }
    let mut turns = (angle / TAU).floor();
    let mut wrapped = (-turns).mul_add(TAU, angle) - turns * TAU_LO;
    // The quotient can round across a turn boundary; one correction each way suffices.
    if wrapped < 0.0 {
        turns -= 1.0;
        wrapped = (-turns).mul_add(TAU, angle) - turns * TAU_LO;
    } else if wrapped >= TAU {
        turns += 1.0;
        wrapped = (-turns).mul_add(TAU, angle) - turns * TAU_LO;
    }
    // An angle a hair below a turn boundary can round to exactly 2π (or −0 to 0): that is
    // the next turn's zero.
    if wrapped >= TAU {
        (0.0, (turns as i64).saturating_add(1))
    } else {
        (wrapped.max(0.0), turns as i64)
    }
}

/// `wrapped + 2π·turns`, with 2π in two parts like [`split_turns`].
fn add_turns(wrapped: f64, turns: i64) -> f64 {
    let n = turns as f64;
    n.mul_add(core::f64::consts::TAU, wrapped) + n * TAU_LO
}

/// `angle_rad.rem_euclid(2π)`, the same bits, without the remainder's division where the
/// angle already lies in [0, 2π) (there the remainder is exact: the angle itself, −0.0
/// included). Most angles a run wraps are there already.
pub fn rem_tau(angle_rad: f64) -> f64 {
    if (0.0..core::f64::consts::TAU).contains(&angle_rad) {
        angle_rad
    } else {
        angle_rad.rem_euclid(core::f64::consts::TAU)
    }
}

/// Wraps an angle to [0, 2π).
pub fn wrap_angle(angle_rad: f64) -> f64 {
    let w = rem_tau(angle_rad);
    // rem_euclid can round up to exactly 2π for tiny negative inputs.
    if w >= core::f64::consts::TAU { 0.0 } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::TAU;

    /// `rem_tau` is `rem_euclid(2π)` bit for bit, inside [0, 2π) (both ends and −0.0),
    /// outside it and for NaN. Catches a shortcut that changes a bit (e.g. taken up to and
    /// including 2π, which rem_euclid maps to 0).
    #[test]
    fn rem_tau_is_rem_euclid() {
        let below_tau = f64::from_bits(TAU.to_bits() - 1);
        for a in [
            0.0,
            -0.0,
            1e-300,
            1.0,
            below_tau,
            TAU,
            -1e-18,
            -7.0,
            7.0,
            1e6,
            -1e6,
            f64::NAN,
        ] {
            assert_eq!(rem_tau(a).to_bits(), a.rem_euclid(TAU).to_bits(), "{a}");
        }
    }

    #[test]
    fn wrap_angle_lands_in_range() {
        for a in [-1e-18, -7.0, 0.0, TAU, 3.0 * TAU + 0.5, 1e6] {
            let w = wrap_angle(a);
            assert!((0.0..TAU).contains(&w), "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
    }

    /// A split angle lands in [0, 2π) and puts the turns back to within a few ulps of the
    /// input (the input's own resolution): whole turns, negative angles, a hair below a
    /// boundary, and 2^30 turns.
    #[test]
    fn split_turns_round_trips() {
        let big = 0.3 + TAU * f64::from(1u32 << 30);
        for a in [0.0, 0.3, TAU, -1e-18, -TAU, 3.0 * TAU + 0.5, -7.0, 1e6, big] {
            let (w, n) = split_turns(a);
            assert!((0.0..TAU).contains(&w), "{a} -> {w}");
            let back = add_turns(w, n);
            assert!(
                (back - a).abs() <= 4.0 * f64::EPSILON * a.abs().max(TAU),
                "{a}: {back}"
            );
        }
        let bits = |(w, n): (f64, i64)| (w.to_bits(), n);
        assert_eq!(bits(split_turns(TAU)), (0, 1));
        assert_eq!(split_turns(-TAU).1, -1);
        assert_eq!(bits(split_turns(2.0)), (2.0_f64.to_bits(), 0));
    }

    /// One turn out of an angle just past 2π is 2π itself, not `TAU`: the remainder is
    /// `angle − TAU − TAU_LO`, so 10⁶ single wraps leave no 2.4e-10 rad bias.
    #[test]
    fn a_turn_is_exactly_two_pi() {
        let a = TAU + 0.25;
        let (w, n) = split_turns(a);
        assert_eq!(n, 1);
        assert_eq!(w.to_bits(), ((a - TAU) - TAU_LO).to_bits());
        assert!(w < a - TAU);
    }

    #[test]
    fn circular_start_has_inertial_spin_rate() {
        let s = State::circular(3.986e14, 6.778e6, 0.3, 0.051);
        assert!((s.spin_rate_rad_s() - 0.051).abs() < 1e-15);
        assert!(
            (s.rho_m * s.rho_m * s.phi_dot_rad_s - (3.986e14 * 6.778e6_f64).sqrt()).abs() < 1e-3
        );
    }
}
