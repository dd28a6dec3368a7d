//! Winch model: rate- and acceleration-limited tracking of a commanded reel rate, inside
//! the length range [l_min, l_max].
//!
//! Summary: the controller commands a reel rate once per tick; the winch accelerates
//! toward it at most at `accel_max_m_s2`, never exceeds `rate_max_m_s`, and brakes in
//! time to stop at the length limits.
//!
//! Algorithm: over each tick [t0, t0 + Δ] the acceleration is constant, a, chosen at the
//! tick start, so the length is the quadratic l0 + v0 τ + ½ a τ² and the integrator
//! (which stops at every tick) never steps across a kink. With A the acceleration limit,
//! a is the wanted a_w = (v_cmd − v0)/Δ clipped to [−A, A] and then to the interval of
//! accelerations after which the winch can still stop before each limit at full braking:
//! l1 + v1²/(2A) ≤ l_max with v1 = v0 + aΔ, l1 = l0 + v0Δ + ½aΔ² (and the mirror
//! condition at l_min). That condition is quadratic in a; a = −A always meets it when the
//! previous tick did (it reduces to l0 + v0²/(2A) ≤ l_max), so the limits are never
//! crossed and the length approaches a limit without overshoot.
//!
//! Phases: a tick whose planned acceleration equals the current piece's continues that
//! piece (the same polynomial, kept from its first tick), so while the command holds and
//! the winch accelerates at ±A or cruises at the commanded rate, l(t) is one quadratic
//! over many ticks and the motion really changes only at a new command that moves the
//! plan, when the winch reaches the commanded rate, and along the braking curves at the
//! limits. A gap between the commanded and the actual rate below rounding (4ε·v_max, left
//! by the tick that reaches the rate) is taken as none, so a cruise does not start a new
//! piece every tick to chase it. [`LengthProfile::changed_at`] reports the start of the
//! current piece, and [`LengthProfile::at`] gives the piece before it before that start: a
//! plant that stepped freely past a change integrates up to it again with the old motion.
//!
//! Assumptions and limitations: the winch starts at rest inside its range; the range must
//! be long enough to brake in (it is, whenever l_max − l_min > v_max²/A). If the runner
//! integrates past the end of a tick without a new command, the winch plans the next tick
//! with the same command and tick length ([`LengthProfile::reached_break`]); past the end
//! of a tick [`LengthProfile::at`] continues the current piece's polynomial until then
//! ([`LengthProfile::extends_smoothly`]).

use crate::dynamics::length::{LengthProfile, LengthSample};
use crate::dynamics::params::{Field, ParamError, Problem, positive};

/// Hard limits of a winch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchLimits {
    /// Shortest tether length, m (> 0).
    pub length_min_m: f64,
    /// Longest tether length, m (≥ `length_min_m`).
    pub length_max_m: f64,
    /// Largest reel speed |l̇|, m/s (> 0).
    pub rate_max_m_s: f64,
    /// Largest reel acceleration |l̈|, m/s² (> 0).
    pub accel_max_m_s2: f64,
}

impl WinchLimits {
    /// Checks the limits: all positive and finite, `length_min_m ≤ length_max_m`.
    pub fn validate(&self) -> Result<Self, ParamError> {
        positive(Field::LengthMin, self.length_min_m)?;
        positive(Field::LengthMax, self.length_max_m)?;
        positive(Field::WinchLimit, self.rate_max_m_s)?;
        positive(Field::WinchLimit, self.accel_max_m_s2)?;
        if self.length_min_m > self.length_max_m {
            return Err(ParamError::new(
                Field::LengthMin,
                self.length_min_m,
                Problem::AboveMax(self.length_max_m),
            ));
        }
        Ok(*self)
    }
}

/// One constant-acceleration piece of the reel motion: from `start_s` the length is
/// `length_m + rate_m_s·τ + ½·accel_m_s2·τ²` (τ = t − `start_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start_s: f64,
    length_m: f64,
    rate_m_s: f64,
    accel_m_s2: f64,
}

impl Piece {
    fn at(&self, t_s: f64) -> LengthSample {
        let tau = t_s - self.start_s;
        LengthSample {
            length_m: self.length_m + self.rate_m_s * tau + 0.5 * self.accel_m_s2 * tau * tau,
            rate_m_s: self.rate_m_s + self.accel_m_s2 * tau,
            accel_m_s2: self.accel_m_s2,
        }
    }
}

/// A winch following reel-rate commands; as a [`LengthProfile`] it drives the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct Winch {
    limits: WinchLimits,
    /// The current piece.
    piece: Piece,
    /// The piece before it, which [`LengthProfile::at`] gives before the current one's
    /// start: a plant that stepped past a change integrates up to it again with the motion
    /// that held there.
    previous: Piece,
    /// End of the current tick's plan, s.
    end_s: f64,
    /// Last commanded rate, m/s, and tick length, s (reused at an unplanned break).
    command_m_s: f64,
    tick_s: f64,
    /// Where the last plan was made, s: a command there with the same rate and tick
    /// length plans the same motion, so it is not planned again.
    planned_at_s: f64,
}

impl Winch {
    /// A winch at rest at `length_m` at time `t_s`, holding until commanded.
    pub fn new(limits: WinchLimits, length_m: f64, t_s: f64) -> Result<Self, ParamError> {
        let limits = limits.validate()?;
        if !(limits.length_min_m..=limits.length_max_m).contains(&length_m) {
            return Err(ParamError::new(
                Field::Length,
                length_m,
                Problem::OutsideRange(limits.length_min_m, limits.length_max_m),
            ));
        }
        let rest = Piece {
            start_s: t_s,
            length_m,
            rate_m_s: 0.0,
            accel_m_s2: 0.0,
        };
        Ok(Self {
            limits,
            piece: rest,
            previous: rest,
            end_s: f64::INFINITY,
            command_m_s: 0.0,
            tick_s: f64::INFINITY,
            planned_at_s: f64::NEG_INFINITY,
        })
    }

    /// The limits this winch obeys.
    pub const fn limits(&self) -> &WinchLimits {
        &self.limits
    }

    /// Commands reel rate `rate_m_s` (clipped to ±`rate_max_m_s`; NaN means hold, 0)
    /// from `t_s` for one tick of `tick_s` seconds: plans the constant acceleration of
    /// [t_s, t_s + tick_s]. `t_s` must lie in the current piece (normally its end).
    ///
    /// When the planned acceleration is the current piece's, the piece goes on (its
    /// origin is kept, its end moves to `t_s + tick_s`): the motion has not changed.
    ///
    /// A command at the time of the last plan with the same rate and tick length (the
    /// runner's command at a tick end where [`LengthProfile::reached_break`] has just
    /// planned with the last command) changes nothing and is not planned again: the plan
    /// would start from the same l0 and v0 to the bit (the piece's value at its own start,
    /// or the same point of a continued piece) and give the same acceleration.
    pub fn command(&mut self, t_s: f64, rate_m_s: f64, tick_s: f64) {
        let rate = if rate_m_s.is_nan() { 0.0 } else { rate_m_s };
        let v_max = self.limits.rate_max_m_s;
        let command_m_s = rate.clamp(-v_max, v_max);
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        if same(t_s, self.planned_at_s)
            && same(command_m_s, self.command_m_s)
            && same(tick_s, self.tick_s)
        {
            return;
        }
        let now = self.at(t_s);
        self.command_m_s = command_m_s;
        self.tick_s = tick_s;
        self.planned_at_s = t_s;
        self.end_s = t_s + tick_s;
        let accel = self.plan_accel(now.length_m, now.rate_m_s, tick_s);
        // Exact equality on purpose: the same acceleration from a point of the piece is the
        // same quadratic, so the piece is continued rather than restarted.
        #[allow(clippy::float_cmp)]
        let same_motion = accel == self.piece.accel_m_s2 && t_s >= self.piece.start_s;
        if !same_motion {
            self.previous = self.piece;
            self.piece = Piece {
                start_s: t_s,
                length_m: now.length_m,
                rate_m_s: now.rate_m_s,
                accel_m_s2: accel,
            };
        }
    }

    /// The acceleration for one tick of length `dt` from (l0, v0), as the module doc says.
    fn plan_accel(&self, l0: f64, v0: f64, dt: f64) -> f64 {
        let big_a = self.limits.accel_max_m_s2;
        let gap = self.command_m_s - v0;
        let wanted = if gap.abs() <= RATE_ROUNDING * self.limits.rate_max_m_s {
            0.0
        } else {
            (gap / dt).clamp(-big_a, big_a)
        };
        let upper = max_accel_before_limit(self.limits.length_max_m - l0, v0, dt, big_a);
        let lower = -max_accel_before_limit(l0 - self.limits.length_min_m, -v0, dt, big_a);
        wanted.min(upper).max(lower).clamp(-big_a, big_a)
    }
}

/// A gap between the commanded and the actual reel rate at most this fraction of the rate
/// limit is rounding (the tick that reaches the rate leaves ~1e-10 m/s after 10⁶ s, the
/// next one ~1e-19 m/s), not a motion to plan.
const RATE_ROUNDING: f64 = 4.0 * f64::EPSILON;

/// Largest a such that, starting at distance `gap` below a limit with speed `v0` toward
/// it, after `dt` at acceleration a the winch can still stop before the limit at full
/// braking `big_a`: largest root of (dt²/2A) a² + (dt²/2 + v0 dt/A) a
/// + (v0 dt + v0²/2A − gap) = 0.
///
/// Far from the limit the root is not computed: when the quadratic is negative at a = 2A
/// (with a relative margin of 1e-9 over its rounding) the largest root lies above 2A, so
/// the computed root lies above A and every caller's clamp to [−A, A] gives what it would
/// with the root; +∞ stands for it. That spares the square root and three divisions in
/// the ticks that are not braking at a limit, and plans the same acceleration to the bit.
fn max_accel_before_limit(gap: f64, v0: f64, dt: f64, big_a: f64) -> f64 {
    // The quadratic at 2A is 3A dt² + 3 v0 dt + v0²/2A − gap; |v0| makes it an upper bound.
    let at_twice_a = 3.0 * big_a * dt * dt + 3.0 * v0.abs() * dt + v0 * v0 / (2.0 * big_a);
    if gap > at_twice_a * (1.0 + 1e-9) + 1e-9 {
        return f64::INFINITY;
    }
    let qa = dt * dt / (2.0 * big_a);
    let qb = dt * dt / 2.0 + v0 * dt / big_a;
    let qc = v0 * dt + v0 * v0 / (2.0 * big_a) - gap;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        // Cannot stop in time whatever a: brake as hard as possible.
        return -big_a;
    }
    // Largest root, written to avoid cancellation when qc is small.
    let sq = disc.sqrt();
    if qb >= 0.0 {
        2.0 * (-qc) / (qb + sq)
    } else {
        (-qb + sq) / (2.0 * qa)
    }
}

impl LengthProfile for Winch {
    fn at(&self, t_s: f64) -> LengthSample {
        if t_s < self.piece.start_s {
            self.previous.at(t_s)
        } else {
            self.piece.at(t_s)
        }
    }

    fn smooth_until(&self, t_s: f64) -> f64 {
        if t_s < self.end_s {
            self.end_s
        } else {
            f64::INFINITY
        }
    }

    fn reached_break(&mut self, t_s: f64) {
        self.command(t_s, self.command_m_s, self.tick_s);
    }

    fn changed_at(&self) -> f64 {
        self.piece.start_s
    }

    fn extends_smoothly(&self) -> bool {
        true
    }

    fn range_m(&self) -> (f64, f64) {
        (self.limits.length_min_m, self.limits.length_max_m)
    }
}

/// The winch's drive between the controller's command and the drum: a motor that
/// follows the commanded rate with a first-order lag (exact for a command held over the
/// tick: the rate closes 1 − e^(−Δ/τ) of its gap each tick), and a drum that may stall
/// (it does not turn) or slip (it loses a fraction of the motor's rate), as injected
/// faults make it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    follow: f64,
    motor_rate_m_s: f64,
}

impl Drive {
    /// A drive with motor time constant `lag_s` (0: the motor follows at once) for ticks
    /// of `tick_s`, starting at rest.
    pub fn new(lag_s: f64, tick_s: f64) -> Self {
        let follow = if lag_s > 0.0 {
            1.0 - (-tick_s / lag_s).exp()
        } else {
            1.0
        };
        Self {
            follow,
            motor_rate_m_s: 0.0,
        }
    }

    /// The reel rate the drum gives this tick, m/s, for the `commanded_m_s` rate, a drum
    /// that is `stalled` or slips by the fraction `slip` (in [0, 1]).
    pub fn rate_m_s(&mut self, commanded_m_s: f64, stalled: bool, slip: f64) -> f64 {
        self.motor_rate_m_s += (commanded_m_s - self.motor_rate_m_s) * self.follow;
        if stalled {
            0.0
        } else {
            self.motor_rate_m_s * (1.0 - slip)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> WinchLimits {
        WinchLimits {
            length_min_m: 4e3,
            length_max_m: 10e3,
            rate_max_m_s: 20.0,
            accel_max_m_s2: 0.5,
        }
    }

    /// Runs `ticks` ticks of 0.1 s at a constant command; returns every sample.
    fn run(w: &mut Winch, cmd: f64, ticks: usize) -> Vec<LengthSample> {
        let mut t = 0.0;
        let mut out = Vec::new();
        for k in 0..ticks {
            w.command(t, cmd, 0.1);
            t = (k + 1) as f64 * 0.1;
            out.push(w.at(t));
        }
        out
    }

    /// Tracking a deploy command: reaches the rate limit (20 m/s) after 40 s at 0.5 m/s²,
    /// never exceeds rate, acceleration or length limits (to 1e-9: rounding of the
    /// quadratic), and ends at rest within 1 mm of l_max.
    #[test]
    fn deploy_respects_all_limits_and_stops_at_the_end() {
        let mut w = Winch::new(limits(), 4e3, 0.0).unwrap();
        let samples = run(&mut w, 1e3, 12_000);
        for s in &samples {
            assert!(s.length_m <= 10e3 + 1e-9 && s.length_m >= 4e3 - 1e-9);
            assert!(s.rate_m_s.abs() <= 20.0 + 1e-9);
            assert!(s.accel_m_s2.abs() <= 0.5 + 1e-12);
        }
        assert!((samples[399].rate_m_s - 20.0).abs() < 1e-9);
        let last = samples.last().unwrap();
        assert!(
            (last.length_m - 10e3).abs() < 1e-3 && last.rate_m_s.abs() < 1e-3,
            "{last:?}"
        );
    }

    #[test]
    fn retrieval_stops_at_the_short_limit() {
        let mut w = Winch::new(limits(), 9e3, 0.0).unwrap();
        let samples = run(&mut w, -5.0, 20_000);
        assert!(samples.iter().all(|s| s.length_m >= 4e3 - 1e-9));
        let last = samples.last().unwrap();
        assert!((last.length_m - 4e3).abs() < 1e-3, "{last:?}");
    }

    /// Within a tick the length is exactly the planned quadratic, continuous across ticks.
    #[test]
    fn length_is_continuous_across_ticks() {
        let mut w = Winch::new(limits(), 5e3, 0.0).unwrap();
        w.command(0.0, 3.0, 0.1);
        let before = w.at(0.1);
        w.command(0.1, -3.0, 0.1);
        let after = w.at(0.1);
        assert!((before.length_m - after.length_m).abs() < 1e-12);
        assert!((before.rate_m_s - after.rate_m_s).abs() < 1e-12);
        assert!((w.smooth_until(0.1) - 0.2).abs() < 1e-12);
    }

    /// The limit's acceleration bound with its far-from-the-limit shortcut clamps to
    /// [−A, A] exactly as the root of the quadratic does, bit for bit, over distances
    /// from 0 to 200 km and speeds of ±400 m/s at A = 2 m/s² and 0.1 s (the Table 3
    /// winch), braking curves included. Catches a shortcut taken where the root is below A
    /// (a margin too small, a term dropped).
    #[test]
    #[allow(clippy::float_cmp)] // bit for bit on purpose
    fn the_far_shortcut_clamps_as_the_root_does() {
        let (dt, big_a) = (0.1, 2.0);
        let root = |gap: f64, v0: f64| {
            let qa = dt * dt / (2.0 * big_a);
            let qb = dt * dt / 2.0 + v0 * dt / big_a;
            let qc = v0 * dt + v0 * v0 / (2.0 * big_a) - gap;
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                -big_a
            } else if qb >= 0.0 {
                2.0 * (-qc) / (qb + disc.sqrt())
            } else {
                (-qb + disc.sqrt()) / (2.0 * qa)
            }
        };
        let mut shortcuts = 0;
        for i in 0..=400 {
            let v0 = -400.0 + 2.0 * f64::from(i);
            for j in 0..=2000 {
                // Distances dense near the braking distance v0²/2A, then out to 200 km.
                let stop = v0 * v0 / (2.0 * big_a);
                let gap =
                    (stop * (0.98 + 0.02 * f64::from(j) / 1000.0) + f64::from(j) * 1e-3).min(2e5);
                let got = max_accel_before_limit(gap, v0, dt, big_a);
                shortcuts += usize::from(got == f64::INFINITY);
                assert_eq!(
                    got.clamp(-big_a, big_a),
                    root(gap, v0).clamp(-big_a, big_a),
                    "gap {gap} v0 {v0}"
                );
            }
        }
        assert!(shortcuts > 100_000, "{shortcuts}");
    }

    /// The runner's command at a tick end where the plant's break has just planned with
    /// the last command: the same rate leaves the winch as it is, bit for bit (the plan is
    /// not made again), a new rate or tick length replans from there. Catches a skipped
    /// plan that ignores a changed command.
    #[test]
    #[allow(clippy::float_cmp)] // bit for bit on purpose
    fn a_repeated_command_keeps_the_plan_and_a_new_one_replans() {
        let mut w = Winch::new(limits(), 5e3, 0.0).unwrap();
        w.command(0.0, 3.0, 0.1);
        w.reached_break(0.1);
        let planned = w.clone();
        w.command(0.1, 3.0, 0.1);
        assert_eq!(w, planned);
        let mut fresh = planned.clone();
        fresh.planned_at_s = f64::NEG_INFINITY;
        fresh.command(0.1, 3.0, 0.1);
        assert_eq!(fresh.at(0.15), w.at(0.15));
        assert_eq!(fresh.changed_at(), w.changed_at());
        w.command(0.1, -3.0, 0.1);
        assert_eq!(w.at(0.2).accel_m_s2, -limits().accel_max_m_s2);
        let mut longer = planned;
        longer.command(0.1, 3.0, 0.2);
        assert!((longer.smooth_until(0.1) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn bad_limits_are_refused() {
        let e = Winch::new(
            WinchLimits {
                length_min_m: 20e3,
                ..limits()
            },
            5e3,
            0.0,
        )
        .unwrap_err();
        assert_eq!(e.field, Field::LengthMin);
        let e = Winch::new(limits(), 50e3, 0.0).unwrap_err();
        assert_eq!(e.field, Field::Length);
    }

    /// The motor closes 1 − e^(−Δ/τ) of its gap each tick, reaches the command in the
    /// limit, gives nothing while stalled and loses the slip fraction.
    #[test]
    // A stalled drum gives exactly 0 and an instant motor exactly the command.
    #[allow(clippy::float_cmp)]
    fn drive_lags_stalls_and_slips() {
        let mut d = Drive::new(1.0, 0.1);
        let first = d.rate_m_s(2.0, false, 0.0);
        assert!((first - 2.0 * (1.0 - (-0.1_f64).exp())).abs() < 1e-15);
        for _ in 0..200 {
            d.rate_m_s(2.0, false, 0.0);
        }
        assert!((d.rate_m_s(2.0, false, 0.0) - 2.0).abs() < 1e-6);
        assert_eq!(d.rate_m_s(2.0, true, 0.0), 0.0);
        assert!((d.rate_m_s(2.0, false, 0.25) - 1.5).abs() < 1e-6);
        let mut instant = Drive::new(0.0, 0.1);
        assert_eq!(instant.rate_m_s(-3.0, false, 0.0), -3.0);
    }
}
