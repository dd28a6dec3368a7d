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
//!   wrapping `u64` arithmetic, where `inc` = n·Δt/2π·2⁶⁴ is computed once, when the
//!   orbit is updated. Wrapping arithmetic is exact modulo one turn, so the only error is
//!   that of `inc` (2.3e-14 relative: 7e-11 rad after 30 days at 10 Hz) and of M₀;
//!   nothing grows with the number of steps taken.
//! - Kepler's equation M = E − e sin E by Newton's method with a fixed count of
//!   2 to [`NEWTON_STEPS`](crate::kepler::NEWTON_STEPS) by eccentricity from Danby's start E₀ = M + 0.85·e·sign(sin M);
//!   converged to f32 precision for e ≤ 0.9 (tested).
//! - f = 2·atan2(√(1+e)·sin(E/2), √(1−e)·cos(E/2)), ρ = a(1 − e cos E),
//!   ḟ = n(1 + e cos f)²/(1 − e²)^{3/2} with 1 + e cos f = (1 − e²)/(1 − e cos E).
//! - Per tick only `f32` arithmetic and the `f32` sine, cosine and atan2 of `math.rs`
//!   (one sin/cos pair per Newton step and one for E/2, one atan2): √(1 ± e),
//!   n/(1 − e²)^{3/2} and the perigee rate ḟ_max are computed once, when the orbit is
//!   updated.
//! - No `f64` arithmetic (soft-float on the Cortex-M4F, 3.5 KB of code): the `f64`
//!   inputs are converted to double-`f32` ([`wide`], about 48 bits), in which the phase
//!   increment n·Δt/2π·2⁶⁴ with n = √(μ/a³) and the angles' phases are computed (within
//!   2.3e-14 relative and 6.5e-14 rad: tests).
//! - A fix (r, v) is converted with the energy and the eccentricity vector
//!   e⃗ = ((v² − μ/r) r⃗ − (r⃗·v⃗) v⃗)/μ in double-`f32`; the angles ω and E from them by
//!   the `f32` atan2 and sine of `math.rs` (within 3e-7 rad).
//!
//! Assumptions and limitations: two-body motion between updates. The tidal perturbation
//! F_r ~ 1e-6 m/s² moves the elements slowly; the ground re-uplinks them (the orbit goes
//! stale after `orbit_timeout_ticks`). Planar, prograde in the fix frame (h > 0).
//! Elliptic only: 0 ≤ e ≤ 0.9. Angles of elements within ±2²⁰ rad, components of a fix
//! within ±2⁴⁰ (m, m/s); beyond, the update is refused as unsupported.
//!
//! Parameters: μ and the tick period (µs) from the configuration; the tick period sets `inc`.

use core::f32::consts::{PI, TAU};

use crate::math::{atan2, sin_cos, wrap_two_pi};
use crate::time::Tick;

/// An orbit update converted a bounded slice a tick.
mod staged;
/// Double-`f32` arithmetic of the orbit updates.
mod wide;
pub use staged::{Conversion, ELEMENTS_STAGES, FIX_STAGES, Progress};
use wide::Wide;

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
    // pub(crate): saved and restored by the controller's snapshot (`controller/snapshot.rs`).
    pub(crate) semi_major_axis_m: f32,
    pub(crate) eccentricity: f32,
    pub(crate) argument_of_perigee_rad: f32,
    pub(crate) mean_motion_rad_s: f32,
    pub(crate) epoch: Tick,
    pub(crate) phase_at_epoch: u64,
    pub(crate) phase_per_tick: u64,
    /// √(1 + e), √(1 − e): the half-angle form of f.
    pub(crate) sqrt_one_plus_e: f32,
    pub(crate) sqrt_one_minus_e: f32,
    /// n/(1 − e²)^{3/2}: ḟ = this·(1 + e cos f)².
    pub(crate) rate_scale_rad_s: f32,
    /// ḟ at perigee, n(1 + e)²/(1 − e²)^{3/2}.
    pub(crate) max_true_anomaly_rate_rad_s: f32,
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

/// 1/2π in two parts (hi + lo within 5e-16 relative).
const INV_TAU: Wide = Wide::new(1.591_549_4e-1, 6.420_638_2e-9);
/// 10⁻⁶/2π in two parts (turns per µs at 1 rad/s; within 5e-16 relative).
const INV_TAU_PER_US: Wide = Wide::new(1.591_549_4e-7, 6.750_785e-15);

/// Largest |angle| accepted from an update, rad (2²⁰, 167 000 turns): the phase keeps
/// about 28 bits of the fraction of a turn there.
pub const ANGLE_MAX_RAD: f64 = 1_048_576.0;

/// Largest |component| of a fix, m and m/s (2⁴⁰, 1.1e12): keeps the products of the
/// conversion inside the range of [`Wide`].
const FIX_COMPONENT_MAX: f64 = 1_099_511_627_776.0;

/// x·2⁶⁴ modulo 2⁶⁴, truncated toward zero, for finite x (exact from the bits).
fn turns_to_units(x: f32) -> u64 {
    let bits = x.to_bits();
    let exp = ((bits >> 23) & 0xFF) as i32;
    let significand = u64::from(bits & 0x007F_FFFF) | if exp == 0 { 0 } else { 0x0080_0000 };
    // |x|·2⁶⁴ = significand·2^shift.
    let shift = exp.max(1) - 150 + 64;
    let units = match shift {
        64.. => 0,
        0..=63 => significand << shift,
        -63..=-1 => significand >> -shift,
        _ => 0,
    };
    if bits >> 31 == 1 {
        units.wrapping_neg()
    } else {
        units
    }
}

/// A number of turns as integer phase units, 2⁶⁴ per turn, modulo one turn.
fn turns_units(turns: Wide) -> u64 {
    turns_to_units(turns.hi).wrapping_add(turns_to_units(turns.lo))
}

/// The angle `rad` (|rad| ≤ [`ANGLE_MAX_RAD`]) as integer phase units, 2⁶⁴ per turn,
/// modulo one turn (within 190 000 units, 6.5e-14 rad, for |rad| ≤ 2π: test).
fn phase_units(rad: Wide) -> u64 {
    turns_units(rad.mul(INV_TAU))
}

impl Orbit {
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

/// The whole conversion of an update at once, as the tests of this module take it.
#[cfg(test)]
impl Orbit {
    fn from_elements(
        el: &crate::input::Elements,
        mu_m3_s2: f64,
        tick_period_us: u32,
    ) -> Result<Self, OrbitError> {
        Conversion::new(
            &crate::input::OrbitUpdate::Elements(*el),
            mu_m3_s2,
            tick_period_us,
        )
        .finish()
    }

    fn from_fix(
        fix: &crate::input::StateFix,
        mu_m3_s2: f64,
        tick_period_us: u32,
    ) -> Result<Self, OrbitError> {
        Conversion::new(
            &crate::input::OrbitUpdate::Fix(*fix),
            mu_m3_s2,
            tick_period_us,
        )
        .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{Elements, StateFix};
    use core::f64::consts::TAU as TAU_F64;

    const MU: f64 = 3.986_004_418e14;
    /// 2⁶⁴: integer phase units per turn.
    const TURN_UNITS: f64 = 18_446_744_073_709_551_616.0;
    /// The 10 Hz tick, µs.
    const TICK_US: u32 = 100_000;

    /// The apsides and p of an orbit are a(1 ∓ e) and a(1 − e²), exactly as `f32` gives
    /// them (the keeping laws size their longest length at apogee; a mutation run made
    /// the apogee a + (1 + e) with every lib test green).
    #[test]
    fn apsides_and_semi_latus_rectum() {
        let o = OrbitState {
            semi_major_axis_m: 7.0e6,
            eccentricity: 0.25,
            ..fixture::orbit_7000_km()
        };
        assert_eq!(o.perigee_radius_m(), 5.25e6);
        assert_eq!(o.apogee_radius_m(), 8.75e6);
        assert_eq!(o.semi_latus_rectum_m(), 6.5625e6);
    }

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
        let orbit = Orbit::from_elements(&el, MU, TICK_US).unwrap();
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
        let orbit = Orbit::from_elements(&el, MU, TICK_US).unwrap();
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
        let orbit = Orbit::from_elements(&el, MU, TICK_US).unwrap();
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
        let orbit = Orbit::from_fix(&fix, MU, TICK_US).unwrap();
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
            Orbit::from_fix(&retro, MU, TICK_US),
            Err(OrbitError::Unsupported)
        );
        let bad = StateFix {
            position_m: [f64::NAN, 0.0],
            ..fix
        };
        assert_eq!(
            Orbit::from_fix(&bad, MU, TICK_US),
            Err(OrbitError::NotFinite)
        );
    }

    /// The f64 conversion this module did before the double-f32 one: the reference of
    /// the error tests below (its own rounding is ~1e-16 relative).
    fn reference_fix(fix: &StateFix) -> (f64, f64, f64, f64) {
        let [x, y] = fix.position_m;
        let [vx, vy] = fix.velocity_m_s;
        let rn = x.hypot(y);
        let v2 = vx * vx + vy * vy;
        let energy = v2 / 2.0 - MU / rn;
        let a = -MU / (2.0 * energy);
        let rv = x * vx + y * vy;
        let (ex, ey) = (
            ((v2 - MU / rn) * x - rv * vx) / MU,
            ((v2 - MU / rn) * y - rv * vy) / MU,
        );
        let e = ex.hypot(ey);
        let cos_e = (1.0 - rn / a) / e;
        let sin_e = rv / (e * (MU * a).sqrt());
        let big_e = sin_e.atan2(cos_e);
        (a, e, ey.atan2(ex), big_e - e * big_e.sin())
    }

    /// A fix at true anomaly f of the orbit (a, e, ω).
    fn fix_of(a: f64, e: f64, w: f64, f: f64) -> StateFix {
        let p = a * (1.0 - e * e);
        let r = p / (1.0 + e * f.cos());
        let u = w + f;
        let h = (MU * p).sqrt();
        let (vr, vt) = (MU / h * e * f.sin(), h / r);
        StateFix {
            position_m: [r * u.cos(), r * u.sin()],
            velocity_m_s: [vr * u.cos() - vt * u.sin(), vr * u.sin() + vt * u.cos()],
            epoch: Tick::new(0),
        }
    }

    fn angle_diff(x: f64, y: f64) -> f64 {
        let d = (x - y).rem_euclid(TAU_F64);
        d.min(TAU_F64 - d)
    }

    /// The double-f32 fix conversion against the f64 one, over a from 6.6e6 to 4.2e7 m,
    /// e from 1e-4 to 0.9 and every ω and f (20 × 19 × 8 × 24 fixes): the phase
    /// increment (∝ a^-3/2) within 3.6e-13 relative (measured 3.44e-13, at e = 0.9 near
    /// perigee, where v²/2 and μ/r cancel twentyfold), e never beyond the f32 rounding of
    /// the f64 value, ω within 2.6e-7 rad and M within 3.6e-7 rad for e ≥ 1e-3 (measured
    /// 2.52e-7, 3.49e-7: the f32 atan2 of `math.rs` read out of f32 components, as the f64
    /// conversion had it). Catches a dropped low part anywhere in the chain (the
    /// eccentricity vector then loses up to 1e-7).
    #[test]
    fn fix_conversion_error_bounds() {
        let (mut da, mut de, mut dw, mut dm) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for ia in 0..20 {
            let a = 6.6e6 * (4.2e7f64 / 6.6e6).powf(f64::from(ia) / 19.0);
            for ie in 0..19 {
                let e = if ie == 0 {
                    1e-4
                } else {
                    0.05 * f64::from(ie) - 0.05 + 1e-3
                };
                let e = e.min(0.9);
                for iw in 0..8 {
                    let w = f64::from(iw) * TAU_F64 / 8.0 + 0.1;
                    for i_f in 0..24 {
                        let f = f64::from(i_f) * TAU_F64 / 24.0 + 0.05;
                        let fix = fix_of(a, e, w, f);
                        let (ra, re, rw, rm) = reference_fix(&fix);
                        let o = Orbit::from_fix(&fix, MU, TICK_US).unwrap();
                        let want_inc = (MU / (ra * ra * ra)).sqrt() * 0.1 / TAU_F64 * TURN_UNITS;
                        da = da.max(((o.phase_per_tick as f64 - want_inc) / want_inc).abs());
                        de = de.max(
                            (f64::from(o.eccentricity) - re).abs()
                                - (re - f64::from(re as f32)).abs(),
                        );
                        dw = dw.max(angle_diff(f64::from(o.argument_of_perigee_rad), rw));
                        if e >= 1e-3 {
                            let m = o.phase_at_epoch as f64 / TURN_UNITS * TAU_F64;
                            dm = dm.max(angle_diff(m, rm));
                        }
                    }
                }
            }
        }
        // a enters through the phase increment (∝ a^-3/2): the bound is on that.
        assert!(da < 3.6e-13, "a (phase increment) {da:e}");
        assert!(de <= 0.0, "e {de:e}");
        assert!(dw < 2.6e-7, "omega {dw:e}");
        assert!(dm < 3.6e-7, "mean anomaly {dm:e}");
    }

    /// The phase increment n·Δt/2π·2⁶⁴ from elements, against f64, for a from 6.6e6 to
    /// 1e9 m and ticks of 1 ms to 10 s: within 2.3e-14 relative plus the one unit of its
    /// truncation (measured 2.24e-14; the f64 computation's own error is ~5e-16), and n
    /// the f32 rounding of the f64 n. Over 30 days at 10 Hz that is 7e-11 rad, below the
    /// 1e-9 of `mean_anomaly_drift_30_days_below_1e4_rad`. Catches a wrong constant or a
    /// dropped low part (1e-8 or worse).
    #[test]
    fn phase_increment_error_bound() {
        let mut worst = 0.0f64;
        for us in [1_000u32, 10_000, 100_000, 1_000_000, 10_000_000] {
            for k in 0..2_000 {
                let a = 6.6e6
                    * (1e9f64 / 6.6e6).powf(f64::from(k) / 1_999.0)
                    * (1.0 + 1e-7 * f64::from(k % 7));
                let el = Elements {
                    semi_major_axis_m: a,
                    ..leo(0.01)
                };
                let o = Orbit::from_elements(&el, MU, us).unwrap();
                let want = (MU / (a * a * a)).sqrt() * f64::from(us) * 1e-6 / TAU_F64 * TURN_UNITS;
                // The increment is truncated to whole units: one unit besides the relative bound.
                worst = worst.max(((o.phase_per_tick as f64 - want).abs() - 1.0).max(0.0) / want);
                assert_eq!(
                    o.mean_motion_rad_s.to_bits(),
                    ((MU / (a * a * a)).sqrt() as f32).to_bits(),
                    "a = {a}"
                );
            }
        }
        assert!(worst < 2.3e-14, "worst {worst:e}");
    }

    /// Angles to phase units against f64 (whose own error is 2¹¹ units at one turn):
    /// within 190 000 units (6.5e-14 rad) for |x| ≤ 2π, within 1.55e-14·|x| rad up to
    /// ±[`ANGLE_MAX_RAD`] (measured 179 924 units and 1.49e-14·|x|). Negative angles wrap.
    /// Catches a sign or shift error in `turns_to_units` (a whole turn fraction off).
    #[test]
    fn phase_units_error_bound() {
        let units_to_rad = TAU_F64 / TURN_UNITS;
        let (mut near, mut far) = (0.0f64, 0.0f64);
        for k in 0..200_001 {
            let x = -TAU_F64 + f64::from(k) * 2.0 * TAU_F64 / 200_000.0;
            let got = phase_units(Wide::from_f64(x)) as f64 * units_to_rad;
            near = near.max(angle_diff(got, x) / units_to_rad);
            let y = x / TAU_F64 * ANGLE_MAX_RAD;
            let got = phase_units(Wide::from_f64(y)) as f64 * units_to_rad;
            if y.abs() > 1.0 {
                far = far.max(angle_diff(got, y.rem_euclid(TAU_F64)) / y.abs());
            }
        }
        assert!(near < 190_000.0, "near {near}");
        assert!(far < 1.55e-14, "far {far:e}");
        for bad in [ANGLE_MAX_RAD * 1.01, -1e300] {
            let el = Elements {
                mean_anomaly_rad: bad,
                ..leo(0.1)
            };
            assert_eq!(
                Orbit::from_elements(&el, MU, TICK_US),
                Err(OrbitError::Unsupported)
            );
        }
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
