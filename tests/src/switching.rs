//! A time-scheduled Table 3 length profile for the full model: l_min on the way out
//! (f from 0 to π) and l_max on the way back, switched by smooth transitions centred on
//! the perigee and apogee passage times of a fixed period.

use tether_sim::{LengthProfile, LengthSample, SmoothChange};

/// Table 3's \[ȧ\]_max law flown open-loop in time.
#[derive(Debug, Clone, PartialEq)]
pub struct ApsisSwitching {
    /// Shortest length, m (held from perigee to apogee).
    pub length_min_m: f64,
    /// Longest length, m (held from apogee to perigee).
    pub length_max_m: f64,
    /// Orbital period, s; perigee passages at t = kT, apogee at (k + ½)T.
    pub period_s: f64,
    /// Duration of each length change, s, centred on the passage.
    pub transition_s: f64,
}

impl ApsisSwitching {
    /// The transition around passage number `k` (even: perigee, odd: apogee).
    fn transition(&self, k: i64) -> SmoothChange {
        let centre = k as f64 * 0.5 * self.period_s;
        let (from_m, to_m) = if k % 2 == 0 {
            (self.length_max_m, self.length_min_m)
        } else {
            (self.length_min_m, self.length_max_m)
        };
        SmoothChange {
            from_m,
            to_m,
            start_s: centre - 0.5 * self.transition_s,
            duration_s: self.transition_s,
        }
    }

    /// Index of the passage nearest to `t_s`.
    fn nearest(&self, t_s: f64) -> i64 {
        (t_s / (0.5 * self.period_s)).round() as i64
    }
}

impl LengthProfile for ApsisSwitching {
    fn at(&self, t_s: f64) -> LengthSample {
        self.transition(self.nearest(t_s)).at(t_s)
    }

    fn smooth_until(&self, t_s: f64) -> f64 {
        let k = self.nearest(t_s);
        let here = self.transition(k).smooth_until(t_s);
        if here.is_finite() {
            here
        } else {
            self.transition(k + 1).start_s
        }
    }

    fn range_m(&self) -> (f64, f64) {
        (self.length_min_m, self.length_max_m)
    }
}
