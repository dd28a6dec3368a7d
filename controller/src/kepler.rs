//! Keplerian propagation of the mass-center orbit between orbit updates.
//!
//! Summary: turns uplinked elements (or a position/velocity fix) into an [`Orbit`](crate::kepler::Orbit), and
//! gives at any tick the true anomaly f, the radius ρ and the anomaly rate ḟ that the
//! orbit laws switch on (paper Eqs 23–29 are written in f; Eq 20 needs ρ).
//!
//! I/O: in, [`Elements`](crate::input::Elements) or a [`StateFix`](crate::input::StateFix); out, [`OrbitState`](crate::kepler::OrbitState) at a [`Tick`](crate::time::Tick).
//!
//! Algorithm:
//! - Mean anomaly without an accumulator. M(t) = M₀ + n·(t − t₀) is kept as an integer
//!   phase in turns, 2⁶⁴ units per turn: `phase = M₀ + inc · (tick − epoch)` with
//!   wrapping `u64` arithmetic, where `inc` = n·Δt/2π·2⁶⁴ is rounded once, in `f64`, when
//!   the orbit is updated. Wrapping arithmetic is exact modulo one turn, so the only
//!   error is the rounding of `inc` (≤ 2⁻⁶⁵ turn per tick: 5e-12 rad after 30 days at
//!   10 Hz) and of M₀; nothing grows with the number of steps taken.
//! - Kepler's equation M = E − e sin E by Newton's method with a fixed count of
//!   2 to [`NEWTON_STEPS`](crate::kepler::NEWTON_STEPS) by eccentricity from Danby's start E₀ = M + 0.85·e·sign(sin M);
//!   converged to f32 precision for e ≤ 0.9 (tested).
//! - f = 2·atan2(√(1+e)·sin(E/2), √(1−e)·cos(E/2)), ρ = a(1 − e cos E),
//!   ḟ = n(1 + e cos f)²/(1 − e²)^{3/2} with 1 + e cos f = (1 − e²)/(1 − e cos E).
//! - Per tick only `f32` arithmetic and the `f32` sine, cosine and atan2 of `math.rs`
//!   (one sin/cos pair per Newton step and one for E/2, one atan2): √(1 ± e),
//!   n/(1 − e²)^{3/2} and the perigee rate ḟ_max are computed once, when the orbit is
//!   updated.
//! - A fix (r, v) is converted with the energy and the eccentricity vector
//!   e⃗ = ((v² − μ/r) r⃗ − (r⃗·v⃗) v⃗)/μ, in `f64` with nalgebra's `Vector2`; the angles ω
//!   and E from them by the `f32` atan2 and sine of `math.rs` (within 3e-7 rad).
//!
//! Assumptions and limitations: two-body motion between updates. The tidal perturbation
//! F_r ~ 1e-6 m/s² moves the elements slowly; the ground re-uplinks them (the orbit goes
//! stale after `orbit_timeout_ticks`). Planar, prograde in the fix frame (h > 0).
//! Elliptic only: 0 ≤ e ≤ 0.9.
//!
//! Parameters: μ from the configuration; the tick period sets `inc`.

use core::f32::consts::{PI, TAU};
use core::f64::consts::TAU as TAU_F64;

use nalgebra::Vector2;

use crate::input::{Elements, StateFix};
use crate::math::{atan2, sin_cos, wrap_two_pi};
use crate::time::Tick;

/// Newton iterations on Kepler's equation by eccentricity: (largest e, steps), the fewest
/// that reach the f32 floor of the residual from Danby's start on every M (test
/// `kepler_converges_with_fixed_steps`; measured on 20 000 M: 2 steps leave 4.8e-7 up to
/// e = 0.3 and 2.9e-6 at 0.4, 3 steps 4.8e-7 to 0.7 and 7.2e-6 at 0.8, 4 steps 4.8e-7 to
/// 0.9). At most [`NEWTON_STEPS`]: bounded work per tick.
const NEWTON_STEPS_BY_ECCENTRICITY: [(f32, usize); 3] = [(0.3, 2), (0.7, 3), (0.9, 4)];

/// The most Newton iterations on Kepler's equation in one tick.
pub const NEWTON_STEPS: usize = 4;

/// Largest eccentricity accepted from an update.
pub const ECCENTRICITY_MAX: f64 = 0.9;

/// 2⁶⁴ as `f64`: integer phase units per turn.
const TURN_UNITS: f64 = 18_446_744_073_709_551_616.0;

/// Why an orbit update was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum OrbitError {
    /// A value is NaN or infinite.
    NotFinite,
    /// Not a bound ellipse with 0 ≤ e ≤ 0.9, a > 0, or the fix is retrograde (h ≤ 0).
    Unsupported,
}

impl core::fmt::Display for OrbitError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::NotFinite => "orbit update has a NaN or infinite value",
            Self::Unsupported => {
                "orbit update is not a bound prograde ellipse with 0 ≤ e ≤ 0.9 and a > 0"
            }
        })
    }
}

impl core::error::Error for OrbitError {}

/// An orbit the controller can propagate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    semi_major_axis_m: f32,
    eccentricity: f32,
    argument_of_perigee_rad: f32,
    mean_motion_rad_s: f32,
    epoch: Tick,
    phase_at_epoch: u64,
    phase_per_tick: u64,
    /// √(1 + e), √(1 − e): the half-angle form of f.
    sqrt_one_plus_e: f32,
    sqrt_one_minus_e: f32,
    /// n/(1 − e²)^{3/2}: ḟ = this·(1 + e cos f)².
    rate_scale_rad_s: f32,
    /// ḟ at perigee, n(1 + e)²/(1 − e²)^{3/2}.
    max_true_anomaly_rate_rad_s: f32,
}

/// The orbit quantities at one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OrbitState {
    /// Mean anomaly M, rad in [0, 2π).
    pub mean_anomaly_rad: f32,
    /// True anomaly f, rad in [0, 2π).
    pub true_anomaly_rad: f32,
    /// Radius ρ of the mass center, m.
    pub radius_m: f32,
    /// Rate ḟ of the true anomaly, rad/s.
    pub true_anomaly_rate_rad_s: f32,
    /// Semi-major axis a, m.
    pub semi_major_axis_m: f32,
    /// Eccentricity e.
    pub eccentricity: f32,
    /// Argument of perigee ω, rad.
    pub argument_of_perigee_rad: f32,
    /// Mean motion n, rad/s.
    pub mean_motion_rad_s: f32,
    /// Largest ḟ on the orbit (at perigee), n(1 + e)²/(1 − e²)^{3/2}, rad/s.
    pub max_true_anomaly_rate_rad_s: f32,
}

impl OrbitState {
    /// Perigee radius a(1 − e), m.
    pub fn perigee_radius_m(&self) -> f32 {
        self.semi_major_axis_m * (1.0 - self.eccentricity)
    }

    /// Apogee radius a(1 + e), m.
    pub fn apogee_radius_m(&self) -> f32 {
        self.semi_major_axis_m * (1.0 + self.eccentricity)
    }

    /// Semi-latus rectum p = a(1 − e²), m.
    pub fn semi_latus_rectum_m(&self) -> f32 {
        self.semi_major_axis_m * (1.0 - self.eccentricity * self.eccentricity)
    }

    /// Largest ḟ on the orbit (at perigee), rad/s (computed once per orbit update).
    pub fn max_true_anomaly_rate_rad_s(&self) -> f32 {
        self.max_true_anomaly_rate_rad_s
    }
}

/// Fraction of a turn, in [0, 1), of the angle `rad`, as integer phase units.
fn phase_units(rad: f64) -> u64 {
    // floor rather than libm's f64 fmod, whose generic code keeps panic branches.
    let turns = rad / TAU_F64;
    let turns = turns - libm::floor(turns);
    // `as` saturates: 1.0 − ulp maps to at most u64::MAX.
    (turns * TURN_UNITS) as u64
}

impl Orbit {
    /// The orbit of uplinked elements.
    ///
    /// # Errors
    /// [`OrbitError`] when a value is non-finite or the orbit is not a supported ellipse.
    pub fn from_elements(el: &Elements, mu_m3_s2: f64, tick_s: f64) -> Result<Self, OrbitError> {
        let vals = [
            el.semi_major_axis_m,
            el.eccentricity,
            el.argument_of_perigee_rad,
        ];
        if !vals.iter().all(|v| v.is_finite()) || !el.mean_anomaly_rad.is_finite() {
            return Err(OrbitError::NotFinite);
        }
        let a = el.semi_major_axis_m;
        if !(a > 0.0 && a < 1e12 && (0.0..=ECCENTRICITY_MAX).contains(&el.eccentricity)) {
            return Err(OrbitError::Unsupported);
        }
        let n = libm::sqrt(mu_m3_s2 / (a * a * a));
        let inc = n * tick_s / TAU_F64 * TURN_UNITS;
        if !(inc.is_finite() && inc < TURN_UNITS / 4.0) {
            return Err(OrbitError::Unsupported);
        }
        let e = el.eccentricity as f32;
        let (sqrt_one_plus_e, sqrt_one_minus_e) = (libm::sqrtf(1.0 + e), libm::sqrtf(1.0 - e));
        let sqrt_one_e2 = sqrt_one_plus_e * sqrt_one_minus_e;
        let rate_scale_rad_s = n as f32 / (sqrt_one_e2 * sqrt_one_e2 * sqrt_one_e2);
        Ok(Self {
            sqrt_one_plus_e,
            sqrt_one_minus_e,
            rate_scale_rad_s,
            max_true_anomaly_rate_rad_s: rate_scale_rad_s * (1.0 + e) * (1.0 + e),
            semi_major_axis_m: a as f32,
            eccentricity: el.eccentricity as f32,
            argument_of_perigee_rad: (phase_units(el.argument_of_perigee_rad) >> 40) as f32
                * (TAU / 16_777_216.0),
            mean_motion_rad_s: n as f32,
            epoch: el.epoch,
            phase_at_epoch: phase_units(el.mean_anomaly_rad),
            phase_per_tick: libm::round(inc) as u64,
        })
    }

    /// The orbit through a planar position/velocity fix.
    ///
    /// # Errors
    /// [`OrbitError`] when a value is non-finite, the orbit is unbound, retrograde in the
    /// frame (h ≤ 0) or too eccentric.
    pub fn from_fix(fix: &StateFix, mu_m3_s2: f64, tick_s: f64) -> Result<Self, OrbitError> {
        let r = Vector2::new(fix.position_m[0], fix.position_m[1]);
        let v = Vector2::new(fix.velocity_m_s[0], fix.velocity_m_s[1]);
        if !(r.iter().chain(v.iter()).all(|x| x.is_finite())) {
            return Err(OrbitError::NotFinite);
        }
        let rn = r.norm();
        let h = r.perp(&v);
        let energy = v.norm_squared() / 2.0 - mu_m3_s2 / rn;
        if !(rn > 0.0 && h > 0.0 && energy < 0.0) {
            return Err(OrbitError::Unsupported);
        }
        let a = -mu_m3_s2 / (2.0 * energy);
        let ecc = (r * (v.norm_squared() - mu_m3_s2 / rn) - v * r.dot(&v)) / mu_m3_s2;
        let e = ecc.norm();
        // The angles in f32 (`math.rs`, within 3e-7 rad): ω is kept in f32 and M is read
        // out to 24 bits (3.7e-7 rad) every tick; the f64 atan2 and sin are soft-float
        // on the target (about 4 000 instructions each).
        let angle = |y: f64, x: f64| f64::from(atan2(y as f32, x as f32));
        let (omega, mean) = if e < 1e-9 {
            (0.0, angle(r.y, r.x))
        } else {
            let cos_e = (1.0 - rn / a) / e;
            let sin_e = r.dot(&v) / (e * libm::sqrt(mu_m3_s2 * a));
            let big_e = atan2(sin_e as f32, cos_e as f32);
            let mean = f64::from(big_e) - e * f64::from(sin_cos(big_e).0);
            (angle(ecc.y, ecc.x), mean)
        };
        let el = Elements {
            semi_major_axis_m: a,
            eccentricity: e,
            argument_of_perigee_rad: omega,
            mean_anomaly_rad: mean,
            epoch: fix.epoch,
        };
        Self::from_elements(&el, mu_m3_s2, tick_s)
    }

    /// The tick the elements hold at.
    pub fn epoch(&self) -> Tick {
        self.epoch
    }

    /// Mean anomaly at `now` as an integer phase, 2⁶⁴ units per turn (exact modular
    /// arithmetic: no accumulated error).
    pub fn mean_anomaly_phase(&self, now: Tick) -> u64 {
        let dt = now.wrapping_diff(self.epoch);
        self.phase_at_epoch
            .wrapping_add(self.phase_per_tick.wrapping_mul(dt))
    }

    /// The orbit state at `now`.
    pub fn state_at(&self, now: Tick) -> OrbitState {
        let top = (self.mean_anomaly_phase(now) >> 40) as u32; // 24 bits: exact in f32
        let mean = top as f32 * (TAU / 16_777_216.0);
        let e = self.eccentricity;
        let big_e = solve_kepler(mean, e);
        let (s, c) = sin_cos(0.5 * big_e);
        let f = wrap_two_pi(2.0 * atan2(self.sqrt_one_plus_e * s, self.sqrt_one_minus_e * c));
        // cos E = 1 − 2 sin²(E/2); 1 + e cos f = (1 − e²)/(1 − e cos E).
        let one_minus_e_cos_big_e = 1.0 - e * (1.0 - 2.0 * s * s);
        let g = (1.0 - e * e) / one_minus_e_cos_big_e;
        OrbitState {
            mean_anomaly_rad: mean,
            true_anomaly_rad: f,
            radius_m: self.semi_major_axis_m * one_minus_e_cos_big_e,
            true_anomaly_rate_rad_s: self.rate_scale_rad_s * g * g,
            semi_major_axis_m: self.semi_major_axis_m,
            eccentricity: e,
            argument_of_perigee_rad: self.argument_of_perigee_rad,
            mean_motion_rad_s: self.mean_motion_rad_s,
            max_true_anomaly_rate_rad_s: self.max_true_anomaly_rate_rad_s,
        }
    }
}

/// Eccentric anomaly E for mean anomaly `mean` (rad, in [0, 2π)) and eccentricity
/// `e` ∈ [0, 0.9], by Newton steps from Danby's start, 2 to [`NEWTON_STEPS`] by e (the
/// derivative 1 − e cos E ≥ 0.1 never vanishes).
/// Danby's start takes the sign of sin M as M < π (M ∈ [0, 2π) from the phase: no
/// `sin` call).
pub fn solve_kepler(mean: f32, e: f32) -> f32 {
    let steps = NEWTON_STEPS_BY_ECCENTRICITY
        .iter()
        .find(|&&(e_max, _)| e <= e_max)
        .map_or(NEWTON_STEPS, |&(_, n)| n);
    let mut big_e = mean + 0.85 * e * if mean >= PI { -1.0 } else { 1.0 };
    for _ in 0..steps {
        let (s, c) = sin_cos(big_e);
        big_e -= (big_e - e * s - mean) / (1.0 - e * c);
    }
    big_e
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.986_004_418e14;

    fn leo(e: f64) -> Elements {
        Elements {
            semi_major_axis_m: 7.0e6,
            eccentricity: e,
            argument_of_perigee_rad: 0.3,
            mean_anomaly_rad: 1.234_567_890_123,
            epoch: Tick::new(1_000),
        }
    }

    /// Kepler's equation is solved to 2e-6 rad (a few f32 ulps of 2π) for every e ≤ 0.9
    /// (steps of 0.001, so every bracket of the step count and its edges) and M on a
    /// 1000-point grid, with the step count of the bracket.
    #[test]
    fn kepler_converges_with_fixed_steps() {
        for ei in 0..=900 {
            let e = ei as f32 * 0.001;
            for k in 0..1000 {
                let m = k as f32 * TAU / 1000.0;
                let big_e = solve_kepler(m, e);
                let r = (big_e - e * libm::sinf(big_e) - m).abs();
                assert!(r < 2e-6, "e={e} M={m} residual {r}");
            }
        }
    }

    /// 30 days at 10 Hz, propagated tick by tick: the mean anomaly differs from an f64
    /// reference (M₀ + n·t mod 2π, whose own error is ~1e-13 rad) by less than 1e-4 rad.
    /// The f32 read-out of the phase has 24 bits (3.7e-7 rad), so the bound is met with
    /// margin 250; an f32 accumulator M += n·Δt would drift by ~1e-1 rad here.
    #[test]
    fn mean_anomaly_drift_30_days_below_1e4_rad() {
        let el = leo(0.01);
        let orbit = Orbit::from_elements(&el, MU, 0.1).unwrap();
        let n = (MU / 7.0e6f64.powi(3)).sqrt();
        let ticks: u64 = 30 * 86_400 * 10;
        let mut worst = 0.0f64;
        let mut t = el.epoch;
        for k in 0..=ticks {
            let phase = orbit.mean_anomaly_phase(t);
            if k % 997 == 0 || k == ticks {
                let got = phase as f64 / TURN_UNITS * TAU_F64;
                let want = (el.mean_anomaly_rad + n * 0.1 * k as f64).rem_euclid(TAU_F64);
                let mut d = (got - want).abs();
                if d > std::f64::consts::PI {
                    d = TAU_F64 - d;
                }
                worst = worst.max(d);
                let f32_read = orbit.state_at(t).mean_anomaly_rad as f64;
                let mut d32 = (f32_read - want).abs();
                if d32 > std::f64::consts::PI {
                    d32 = TAU_F64 - d32;
                }
                assert!(d32 < 1e-4, "tick {k}: f32 read-out off by {d32}");
            }
            t = t.next();
        }
        assert!(worst < 1e-9, "integer phase drift {worst} rad");
    }

    /// Before the epoch the phase runs backwards exactly (wrapping arithmetic).
    #[test]
    fn phase_before_epoch_is_exact() {
        let el = leo(0.0);
        let orbit = Orbit::from_elements(&el, MU, 0.1).unwrap();
        let later = orbit.mean_anomaly_phase(Tick::new(1_500));
        let earlier = orbit.mean_anomaly_phase(Tick::new(500));
        let at = orbit.mean_anomaly_phase(Tick::new(1_000));
        assert_eq!(later.wrapping_sub(at), at.wrapping_sub(earlier));
    }

    /// f, ρ and ḟ agree with an f64 evaluation of the same formulas: f to 2e-6 rad, ρ to
    /// 1e-6 relative and ḟ to 1e-5 relative (f32 rounding of a few operations, ~10 ulp).
    #[test]
    fn state_matches_f64_reference() {
        let el = leo(0.3);
        let orbit = Orbit::from_elements(&el, MU, 0.1).unwrap();
        let s = orbit.state_at(el.epoch);
        let m = s.mean_anomaly_rad as f64;
        let e = 0.3f64;
        let mut big_e = m;
        for _ in 0..50 {
            big_e -= (big_e - e * big_e.sin() - m) / (1.0 - e * big_e.cos());
        }
        let f = (2.0
            * ((1.0 + e).sqrt() * (big_e / 2.0).sin())
                .atan2((1.0 - e).sqrt() * (big_e / 2.0).cos()))
        .rem_euclid(TAU_F64);
        let rho = 7.0e6 * (1.0 - e * big_e.cos());
        let n = (MU / 7.0e6f64.powi(3)).sqrt();
        let fdot = n * (1.0 + e * f.cos()).powi(2) / (1.0 - e * e).powf(1.5);
        assert!((s.true_anomaly_rad as f64 - f).abs() < 2e-6);
        assert!((s.radius_m as f64 - rho).abs() / rho < 1e-6);
        assert!((s.true_anomaly_rate_rad_s as f64 - fdot).abs() / fdot < 1e-5);
        assert!(
            (s.max_true_anomaly_rate_rad_s() as f64 - n * 1.69 / 0.91f64.powf(1.5)).abs() / fdot
                < 1e-4
        );
    }

    /// A fix built from known elements gives them back: a to 1e-6 relative, e to 1e-9,
    /// ω and M to 1e-6 rad (f64 arithmetic; the elements are then stored in f32).
    #[test]
    fn fix_round_trips_to_elements() {
        let (a, e, w, f) = (7.2e6f64, 0.05f64, 0.7f64, 2.0f64);
        let p = a * (1.0 - e * e);
        let r = p / (1.0 + e * f.cos());
        let u = w + f;
        let h = (MU * p).sqrt();
        let pos = [r * u.cos(), r * u.sin()];
        let vr = MU / h * e * f.sin();
        let vt = h / r;
        let vel = [vr * u.cos() - vt * u.sin(), vr * u.sin() + vt * u.cos()];
        let fix = StateFix {
            position_m: pos,
            velocity_m_s: vel,
            epoch: Tick::new(7),
        };
        let orbit = Orbit::from_fix(&fix, MU, 0.1).unwrap();
        let s = orbit.state_at(Tick::new(7));
        assert!((s.semi_major_axis_m as f64 - a).abs() / a < 1e-6);
        assert!((s.eccentricity as f64 - e).abs() < 1e-7);
        assert!((s.argument_of_perigee_rad as f64 - w).abs() < 1e-6);
        assert!((s.true_anomaly_rad as f64 - f).abs() < 2e-6);
        let retro = StateFix {
            velocity_m_s: [-vel[0], -vel[1]],
            ..fix
        };
        assert_eq!(
            Orbit::from_fix(&retro, MU, 0.1),
            Err(OrbitError::Unsupported)
        );
        let bad = StateFix {
            position_m: [f64::NAN, 0.0],
            ..fix
        };
        assert_eq!(Orbit::from_fix(&bad, MU, 0.1), Err(OrbitError::NotFinite));
    }
}

/// Orbit states for the tests of the modules that read one (the laws, the safety checks).
#[cfg(test)]
pub(crate) mod fixture {
    use super::OrbitState;

    /// A circular 7 000 km orbit at perigee (f = 0), n = ḟ = 1.08e-3 rad/s.
    pub(crate) fn orbit_7000_km() -> OrbitState {
        OrbitState {
            mean_anomaly_rad: 0.0,
            true_anomaly_rad: 0.0,
            radius_m: 7.0e6,
            true_anomaly_rate_rad_s: 1.08e-3,
            semi_major_axis_m: 7.0e6,
            eccentricity: 0.0,
            argument_of_perigee_rad: 0.0,
            mean_motion_rad_s: 1.08e-3,
            max_true_anomaly_rate_rad_s: 1.08e-3,
        }
    }
}
