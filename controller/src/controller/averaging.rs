//! The reference length of the averaging condition: the longest length a law commands.
//!
//! Summary: the orbit laws need |α̇| ≫ |ḟ| (Section III's averaging) at every length they
//! fly. The spin is slowest at the longest of them, α̇(L) = α̇(l)·(l/L)² (Eq 7's spin
//! momentum, `safety.rs`), so the check refers the measured spin to that length:
//! - Tables 3 and 4 (apsides, perigee): bang-bang between l_min and l_max, so l_max;
//! - Section V.B, constant F_r = C: l solves F_r(ρ, l) = C (Eq 22). F_r·ρ² is a function
//!   of l/ρ alone whose magnitude grows with l/ρ (`law/keeping.rs`), and |C·ρ²| grows
//!   with ρ, so l/ρ, hence l, grows with ρ: the longest length is at apogee, l(r_a, C);
//! - the frozen orbit F_r = A(1 + e cos f)² = A·p²/ρ²: F_r·ρ² = A·p² is constant, so l/ρ
//!   is constant and l ∝ ρ: again longest at apogee, l(r_a, A(1 − e)²).
//!
//! Each is clamped into [l_min, l_max] as the law clamps its target; a force the model
//! cannot invert, or no orbit, gives l_max (the conservative reference; the law itself
//! refuses such a force).
//!
//! I/O: in, the maneuver, the orbit now, the averaged force model and the
//! configuration; out, the reference length, m.

use crate::config::ValidConfig;
use crate::kepler::OrbitState;
use crate::maneuver::Maneuver;
use crate::math::clamp;
use crate::tidal::TidalModel;

/// The longest length `maneuver` commands on `orbit`, m (module doc).
pub(super) fn longest_length_m(
    maneuver: &Maneuver,
    orbit: Option<OrbitState>,
    tidal: &TidalModel,
    cfg: &ValidConfig,
) -> f32 {
    let c = cfg.config();
    let apogee_force = match *maneuver {
        Maneuver::KeepForce { force_m_s2 } => force_m_s2,
        Maneuver::Freeze { amplitude_m_s2 } => {
            let g = orbit.map_or(f32::NAN, |o| 1.0 - o.eccentricity);
            amplitude_m_s2 * g * g
        }
        Maneuver::SpinUp { .. }
        | Maneuver::SpinDown { .. }
        | Maneuver::RaiseApsides
        | Maneuver::LowerApsides
        | Maneuver::AdvancePerigee
        | Maneuver::RegressPerigee
        | Maneuver::ReelTo { .. } => return c.tether_max_m,
    };
    orbit
        .and_then(|o| tidal.length_for_force_m(o.apogee_radius_m(), apogee_force))
        .filter(|l| l.is_finite())
        .map_or(c.tether_max_m, |l| clamp(l, c.tether_min_m, c.tether_max_m))
}
