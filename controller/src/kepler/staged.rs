//! An orbit update converted in bounded slices, one a tick.
//!
//! Summary: a [`Conversion`] holds an uplinked update (elements or a position/velocity
//! fix) and the values computed from it so far; each [`Conversion::advance`] runs one
//! stage and says whether the conversion is over ([`Progress`]). The stages are the
//! double-`f32` computation of `kepler.rs`'s module doc cut at fixed points, each a few
//! [`Wide`] operations (at most one division or square root and a few products), so a
//! tick that advances a conversion stays within the step budget (BENCHMARKS.md: about
//! 300 instructions a stage on the Cortex-M4F, against 1 600 for a whole elements
//! update and 3 800 for a whole fix). The operations and their order are those of the
//! one-tick conversion they replace: the orbit is the same to the bit.
//!
//! Stages (each a tick), [`ELEMENTS_STAGES`] for elements: the checks (finite, a, e and
//! the angles' range, by integer comparisons of the bits: [`ordered`]); a, e widened and
//! ω to its phase; M to its phase; then the three shared ones. [`FIX_STAGES`] for a fix: the checks (finite, components within 2⁴⁰);
//! the components widened; |r| and h; v² and μ/r; the energy, its check and a; r⃗·v⃗,
//! v² − μ/r and eₓ's numerator; eₓ and e_y's numerator; e_y; e and the a, e check; r/a;
//! cos E; sin E; E, M and ω (`f32` atan2 and sine); ω and M to their phases; then the
//! three shared ones: n² = μ/a³; n, the phase increment and its check, √(1 ± e); the ḟ
//! scale and the [`Orbit`] (the lightest, as its tick also swaps the orbit in and logs
//! the verdict). A circular fix (e < 1e-9) skips from e to the phases (M
//! from the position angle, ω = 0). A refusal ends the conversion at the stage that
//! finds it.
//!
//! Assumptions and limitations: the inputs' domains as in `kepler.rs` (checked by the
//! first stage before any arithmetic). μ and the tick period are taken when the update
//! arrives (the configuration does not change while the controller runs).

use core::f32::consts::TAU;

use super::wide::Wide;
use super::{
    ANGLE_MAX_RAD, ECCENTRICITY_MAX, FIX_COMPONENT_MAX, INV_TAU_PER_US, Orbit, OrbitError,
    phase_units, turns_units,
};
use crate::input::OrbitUpdate;
use crate::math::{atan2, sin_cos};
use crate::time::Tick;

/// Ticks from an elements update's arrival to its verdict: its conversion runs one stage
/// a tick from the tick after it arrives (`kepler/staged.rs`), and the accepted orbit is
/// in use from the verdict tick (a refusal may come at an earlier stage).
pub const ELEMENTS_STAGES: u32 = 6;
/// Ticks from a position/velocity fix's arrival to its verdict, as [`ELEMENTS_STAGES`]
/// (a circular fix, e < 10⁻⁹, takes four fewer).
pub const FIX_STAGES: u32 = 17;

/// The stage a conversion runs next (module doc: what each computes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    ElementsCheck,
    ElementsPerigee,
    ElementsMean,
    FixCheck,
    FixWiden,
    FixRadius,
    FixSpeed,
    FixEnergy,
    FixAxis,
    FixEccX,
    FixEccY,
    FixEcc,
    FixRatio,
    FixCosE,
    FixSinE,
    FixAnomaly,
    FixPhases,
    Motion,
    Rate,
    Shape,
}

/// What one stage ended with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Progress {
    /// More stages to run.
    Working,
    /// The conversion is over: the orbit, or why the update is refused.
    Done(Result<Orbit, OrbitError>),
}

/// An orbit update and what has been computed from it (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conversion {
    next: Stage,
    /// The update's four numbers: a, e, ω, M (elements) or x, y, vx, vy (a fix).
    raw: [f64; 4],
    epoch: Tick,
    /// μ as configured, then widened by the first stage.
    mu_m3_s2: f64,
    mu: Wide,
    tick_period_us: u32,
    /// Position and velocity components of a fix.
    r: [Wide; 2],
    v: [Wide; 2],
    /// |r|, h, v², μ/r, r⃗·v⃗, v² − μ/r of a fix.
    radius: Wide,
    momentum: Wide,
    speed2: Wide,
    mu_over_r: Wide,
    rv: Wide,
    c1: Wide,
    /// The eccentricity vector of a fix, and a numerator or ratio between stages.
    ecc: [Wide; 2],
    scratch: Wide,
    cos_e: Wide,
    /// The converted elements: a, e (wide for a fix), ω (a fix's `f32` angle), M.
    a: Wide,
    e: Wide,
    omega: f32,
    mean: Wide,
    eccentricity: f32,
    perigee_units: u64,
    mean_units: u64,
    /// n² then n, the phase increment in turns a tick, √(1 + e) and √(1 − e).
    motion: Wide,
    turns: Wide,
    sqrt_one_pm_e: [f32; 2],
}

/// A key of finite `x` with the order of the values: x ≤ y exactly when
/// `ordered(x) <= ordered(y)`, −0 and +0 equal (the magnitude's bits, negated for a
/// negative x). An `f64` comparison is a software routine on the Cortex-M4F (about 30
/// instructions); this is a few integer ones (test: the same answers as `f64`).
const fn ordered(x: f64) -> i64 {
    let bits = x.to_bits();
    let magnitude = (bits & !(1 << 63)) as i64;
    if bits >> 63 == 1 {
        -magnitude
    } else {
        magnitude
    }
}

/// Whether finite `x` is within ±`bound` (|x| ≤ bound, `bound` ≥ 0), by the bits of |x|.
const fn within(x: f64, bound: f64) -> bool {
    x.to_bits() & !(1 << 63) <= bound.to_bits()
}

impl Conversion {
    /// The conversion of `update` with the configuration's μ (m³/s²) and tick period
    /// (µs); nothing is computed yet.
    pub fn new(update: &OrbitUpdate, mu_m3_s2: f64, tick_period_us: u32) -> Self {
        let (next, raw, epoch) = match update {
            OrbitUpdate::Elements(e) => (
                Stage::ElementsCheck,
                [
                    e.semi_major_axis_m,
                    e.eccentricity,
                    e.argument_of_perigee_rad,
                    e.mean_anomaly_rad,
                ],
                e.epoch,
            ),
            OrbitUpdate::Fix(f) => (
                Stage::FixCheck,
                [
                    f.position_m[0],
                    f.position_m[1],
                    f.velocity_m_s[0],
                    f.velocity_m_s[1],
                ],
                f.epoch,
            ),
        };
        let zero = Wide::from_f32(0.0);
        Self {
            next,
            raw,
            epoch,
            mu_m3_s2,
            mu: zero,
            tick_period_us,
            r: [zero; 2],
            v: [zero; 2],
            radius: zero,
            momentum: zero,
            speed2: zero,
            mu_over_r: zero,
            rv: zero,
            c1: zero,
            ecc: [zero; 2],
            scratch: zero,
            cos_e: zero,
            a: zero,
            e: zero,
            omega: 0.0,
            mean: zero,
            eccentricity: 0.0,
            perigee_units: 0,
            mean_units: 0,
            motion: zero,
            turns: zero,
            sqrt_one_pm_e: [0.0; 2],
        }
    }

    /// Runs the next stage (bounded work: module doc).
    pub fn advance(&mut self) -> Progress {
        let (next, done) = match self.next {
            Stage::ElementsCheck => (Stage::ElementsPerigee, self.check_elements()),
            Stage::ElementsPerigee => {
                let [a, e, w, _] = self.raw;
                self.a = Wide::from_f64(a);
                self.eccentricity = e as f32;
                self.perigee_units = phase_units(Wide::from_f64(w));
                (Stage::ElementsMean, None)
            }
            Stage::ElementsMean => {
                self.mean_units = phase_units(Wide::from_f64(self.raw[3]));
                (Stage::Motion, None)
            }
            Stage::FixCheck => (Stage::FixWiden, self.check_fix()),
            Stage::FixWiden => {
                let [rx, ry, vx, vy] = self.raw.map(Wide::from_f64);
                (self.r, self.v) = ([rx, ry], [vx, vy]);
                (Stage::FixRadius, None)
            }
            Stage::FixRadius => {
                let ([rx, ry], [vx, vy]) = (self.r, self.v);
                self.radius = rx.mul(rx).add(ry.mul(ry)).sqrt();
                self.momentum = rx.mul(vy).sub(ry.mul(vx));
                (Stage::FixSpeed, None)
            }
            Stage::FixSpeed => {
                let [vx, vy] = self.v;
                self.speed2 = vx.mul(vx).add(vy.mul(vy));
                self.mu_over_r = self.mu.div(self.radius);
                (Stage::FixEnergy, None)
            }
            Stage::FixEnergy => (Stage::FixAxis, self.energy()),
            Stage::FixAxis => {
                let ([rx, ry], [vx, vy]) = (self.r, self.v);
                self.rv = rx.mul(vx).add(ry.mul(vy));
                self.c1 = self.speed2.sub(self.mu_over_r);
                // e⃗ = ((v² − μ/r) r⃗ − (r⃗·v⃗) v⃗)/μ
                self.scratch = self.c1.mul(rx).sub(self.rv.mul(vx));
                (Stage::FixEccX, None)
            }
            Stage::FixEccX => {
                let ([_, ry], [_, vy]) = (self.r, self.v);
                self.ecc[0] = self.scratch.div(self.mu);
                self.scratch = self.c1.mul(ry).sub(self.rv.mul(vy));
                (Stage::FixEccY, None)
            }
            Stage::FixEccY => {
                self.ecc[1] = self.scratch.div(self.mu);
                (Stage::FixEcc, None)
            }
            Stage::FixEcc => self.eccentricity_of_fix(),
            Stage::FixRatio => {
                self.scratch = self.radius.div(self.a);
                (Stage::FixCosE, None)
            }
            Stage::FixCosE => {
                self.cos_e = Wide::from_f32(1.0).sub(self.scratch).div(self.e);
                (Stage::FixSinE, None)
            }
            Stage::FixSinE => {
                self.scratch = self.rv.div(self.e.mul(self.mu.mul(self.a).sqrt()));
                (Stage::FixAnomaly, None)
            }
            Stage::FixAnomaly => {
                // The angles in f32 (`math.rs`, within 3e-7 rad): ω is kept in f32 and M
                // is read out to 24 bits (3.7e-7 rad) every tick.
                let big_e = atan2(self.scratch.hi, self.cos_e.hi);
                self.mean = Wide::from_f32(big_e).sub(self.e.mul(Wide::from_f32(sin_cos(big_e).0)));
                self.omega = atan2(self.ecc[1].hi, self.ecc[0].hi);
                (Stage::FixPhases, None)
            }
            Stage::FixPhases => {
                self.perigee_units = phase_units(Wide::from_f32(self.omega));
                self.mean_units = phase_units(self.mean);
                self.eccentricity = self.e.hi;
                (Stage::Motion, None)
            }
            Stage::Motion => {
                let a = self.a;
                self.motion = self.mu.div(a.mul(a).mul(a));
                (Stage::Rate, None)
            }
            Stage::Rate => (Stage::Shape, self.rate()),
            Stage::Shape => (Stage::Shape, Some(Ok(self.shape()))),
        };
        self.next = next;
        match done {
            Some(result) => Progress::Done(result),
            None => Progress::Working,
        }
    }

    /// Elements: finite, a bound ellipse with 0 < a < 10¹² m and 0 ≤ e ≤ 0.9, the angles
    /// within ±[`ANGLE_MAX_RAD`]; μ widened.
    fn check_elements(&mut self) -> Option<Result<Orbit, OrbitError>> {
        let [a, e, w, m] = self.raw;
        if !self.raw.iter().all(|v| v.is_finite()) {
            return Some(Err(OrbitError::NotFinite));
        }
        let angles_ok = [w, m].iter().all(|&x| within(x, ANGLE_MAX_RAD));
        let in_range = ordered(a) > 0
            && ordered(a) < ordered(1e12)
            && ordered(e) >= 0
            && ordered(e) <= ordered(ECCENTRICITY_MAX);
        if !(in_range && angles_ok) {
            return Some(Err(OrbitError::Unsupported));
        }
        self.mu = Wide::from_f64(self.mu_m3_s2);
        None
    }

    /// A fix: finite, every component within ±2⁴⁰ (m, m/s); μ widened.
    fn check_fix(&mut self) -> Option<Result<Orbit, OrbitError>> {
        if !self.raw.iter().all(|x| x.is_finite()) {
            return Some(Err(OrbitError::NotFinite));
        }
        if !self.raw.iter().all(|&x| within(x, FIX_COMPONENT_MAX)) {
            return Some(Err(OrbitError::Unsupported));
        }
        self.mu = Wide::from_f64(self.mu_m3_s2);
        None
    }

    /// A fix: the energy v²/2 − μ/r, refused unless bound, prograde and off the origin;
    /// then a = −μ/(2·energy).
    fn energy(&mut self) -> Option<Result<Orbit, OrbitError>> {
        let energy = self.speed2.scale(0.5).sub(self.mu_over_r);
        if !(self.radius.hi > 0.0 && self.momentum.hi > 0.0 && energy.hi < 0.0) {
            return Some(Err(OrbitError::Unsupported));
        }
        self.a = self.mu.div(energy.scale(-2.0));
        None
    }

    /// A fix: e = |e⃗|, refused unless a and e are in range; a circular orbit goes
    /// straight to the phases (M the position angle, ω = 0).
    fn eccentricity_of_fix(&mut self) -> (Stage, Option<Result<Orbit, OrbitError>>) {
        let [ex, ey] = self.ecc;
        self.e = ex.mul(ex).add(ey.mul(ey)).sqrt();
        let (a, e) = (self.a.hi, self.e.hi);
        if !(a > 0.0 && a < 1e12 && e <= ECCENTRICITY_MAX as f32) {
            return (Stage::FixEcc, Some(Err(OrbitError::Unsupported)));
        }
        if e < 1e-9 {
            let [rx, ry] = self.r;
            self.omega = 0.0;
            self.mean = Wide::from_f32(atan2(ry.hi, rx.hi));
            (Stage::FixPhases, None)
        } else {
            (Stage::FixRatio, None)
        }
    }

    /// n = √(μ/a³) and the phase increment n·Δt/2π in turns, refused unless within
    /// (0, ¼) turn a tick (and not NaN); √(1 ± e).
    fn rate(&mut self) -> Option<Result<Orbit, OrbitError>> {
        self.motion = self.motion.sqrt();
        self.turns = self
            .motion
            .mul(Wide::from_u32(self.tick_period_us))
            .mul(INV_TAU_PER_US);
        if !(self.turns.hi < 0.25 && self.turns.hi > 0.0) {
            return Some(Err(OrbitError::Unsupported));
        }
        let e = self.eccentricity;
        self.sqrt_one_pm_e = [libm::sqrtf(1.0 + e), libm::sqrtf(1.0 - e)];
        None
    }

    /// The orbit: n/(1 − e²)^{3/2} and ḟ at perigee in `f32`, the phases (the last
    /// stage, the tick of the verdict: the lightest).
    fn shape(&self) -> Orbit {
        let e = self.eccentricity;
        let [sqrt_one_plus_e, sqrt_one_minus_e] = self.sqrt_one_pm_e;
        let sqrt_one_e2 = sqrt_one_plus_e * sqrt_one_minus_e;
        let n = self.motion.hi;
        let rate_scale_rad_s = n / (sqrt_one_e2 * sqrt_one_e2 * sqrt_one_e2);
        Orbit {
            sqrt_one_plus_e,
            sqrt_one_minus_e,
            rate_scale_rad_s,
            max_true_anomaly_rate_rad_s: rate_scale_rad_s * (1.0 + e) * (1.0 + e),
            semi_major_axis_m: self.a.hi,
            eccentricity: e,
            // The top 24 bits of the phase: exact in f32 through u32.
            argument_of_perigee_rad: ((self.perigee_units >> 40) as u32) as f32
                * (TAU / 16_777_216.0),
            mean_motion_rad_s: n,
            epoch: self.epoch,
            phase_at_epoch: self.mean_units,
            phase_per_tick: turns_units(self.turns),
        }
    }

    /// Every remaining stage at once (tests: the orbit of the whole conversion).
    #[cfg(test)]
    pub fn finish(mut self) -> Result<Orbit, OrbitError> {
        for _ in 0..FIX_STAGES {
            if let Progress::Done(result) = self.advance() {
                return result;
            }
        }
        Err(OrbitError::Unsupported)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The integer range tests answer as the `f64` comparisons they replace, for every
    /// pair of a set of values that holds each bound and its neighbours one ulp away,
    /// ±0, subnormals and the largest finite values. Catches a sign or an off-by-one in
    /// the bits (−0 against 0, a bound itself).
    #[test]
    fn integer_range_tests_match_f64_comparisons() {
        let next = |x: f64, d: i64| f64::from_bits((x.to_bits() as i64 + d) as u64);
        let mut values = vec![0.0, -0.0, 5e-324, -5e-324, f64::MAX, f64::MIN, 1.0, -1.0];
        for bound in [1e12, ECCENTRICITY_MAX, ANGLE_MAX_RAD, FIX_COMPONENT_MAX] {
            for d in -2..=2 {
                values.push(next(bound, d));
                values.push(-next(bound, d));
            }
        }
        for &x in &values {
            for &y in &values {
                assert_eq!(ordered(x) <= ordered(y), x <= y, "{x:e} <= {y:e}");
                assert_eq!(ordered(x) < ordered(y), x < y, "{x:e} < {y:e}");
            }
            assert_eq!(ordered(x) > 0, x > 0.0, "{x:e} > 0");
            assert_eq!(ordered(x) >= 0, x >= 0.0, "{x:e} >= 0");
            for bound in [ANGLE_MAX_RAD, FIX_COMPONENT_MAX] {
                assert_eq!(within(x, bound), (-bound..=bound).contains(&x), "{x:e}");
            }
        }
    }
}
