use tether_controller::log::{Header, Profile, Reason, Record};

/// The commanded signed rate of every tick `0..ticks`, m/s, rebuilt from the law records
/// alone: a law record gives its tick's rate and the profile's step; every other tick is
/// the previous tick's rate plus that step, in `f32`, as the controller predicted it
/// (`tether_controller::log::Profile`). Before the first law record the winch holds. A
/// law record whose tick is not after the previous one's (a damaged or concatenated log)
/// is skipped.
pub fn commanded_rates(records: &[Record], ticks: u64) -> Vec<f32> {
    let mut laws = records
        .iter()
        .filter(|r| r.reason == Reason::Law)
        .peekable();
    let mut profile = Profile::new();
    let mut out = Vec::with_capacity(usize::try_from(ticks).unwrap_or(0));
    for k in 0..ticks {
        while laws.peek().is_some_and(|r| r.tick.count() < k) {
            laws.next();
        }
        match laws.next_if(|r| r.tick.count() == k) {
            Some(r) => {
                let rate = r.command.signed_rate_m_s();
                profile = Profile::starting(rate, r.step_m_s);
                out.push(rate);
            }
            None => out.push(profile.next_rate()),
        }
    }
    out
}

/// One past the last tick a log's records name (0 for none).
pub fn ticks_covered(records: &[Record]) -> u64 {
    records
        .iter()
        .map(|r| r.tick.count().saturating_add(1))
        .max()
        .unwrap_or(0)
}

/// Ticks of ramps [`RateExtremes`] replays at most, in all (a 30-day raise-apsides log
/// has about 4 × 10⁶).
const REPLAY_BUDGET_TICKS: u64 = 1 << 23;

/// The lowest and highest commanded rate over every tick the law records rebuild, m/s,
/// of records pushed one at a time: each law record's rate, and the last rate of each
/// ramp before the next law record (a ramp is monotonic, so its ends are its extremes),
/// replayed as the controller added it. A writer's ramp lasts at most
/// 2·v_max/(a·Δt) + 2 ticks of the header's winch (then it has reached ±v_max and a law
/// record follows), so a longer one (a damaged or foreign log, whose ticks may be 2⁶⁴
/// apart) is replayed that far only, and ramps beyond `REPLAY_BUDGET_TICKS` (2²³ ticks)
/// in all count by their first rate.
#[derive(Debug, Clone)]
pub struct RateExtremes {
    longest_ramp: u64,
    budget: u64,
    last_law: Option<Record>,
    range: Option<(f32, f32)>,
}

impl RateExtremes {
    /// Extremes of a log of `header`.
    pub fn new(header: &Header) -> Self {
        let longest_ramp = 2.0 * f64::from(header.winch_rate_max_m_s)
            / f64::from(header.accel_step_m_s()).abs()
            + 2.0;
        let longest_ramp = if longest_ramp.is_finite() {
            longest_ramp.min(REPLAY_BUDGET_TICKS as f64) as u64
        } else {
            0
        };
        Self {
            longest_ramp,
            budget: REPLAY_BUDGET_TICKS,
            last_law: None,
            range: None,
        }
    }

    fn include(&mut self, v: f32) {
        self.range = Some(self.range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
    }

    /// Takes the next record of the log.
    pub fn push(&mut self, r: &Record) {
        if r.reason != Reason::Law {
            return;
        }
        if let Some(last) = self.last_law.replace(*r) {
            self.ramp(&last, r.tick.count());
        }
        self.include(r.command.signed_rate_m_s());
    }

    /// The end of the ramp law record `r` starts, which the law record at tick `next`
    /// ends.
    fn ramp(&mut self, r: &Record, next: u64) {
        let Some(span) = next.checked_sub(r.tick.count()) else {
            return;
        };
        if r.step_m_s == 0.0 || span < 2 {
            return;
        }
        let n = (span - 1).min(self.longest_ramp).min(self.budget);
        self.budget -= n;
        let mut profile = Profile::starting(r.command.signed_rate_m_s(), r.step_m_s);
        let mut last = r.command.signed_rate_m_s();
        for _ in 0..n {
            last = profile.next_rate();
        }
        self.include(last);
    }

    /// The range of the records pushed, `None` without a law record.
    pub fn finish(&self) -> Option<(f32, f32)> {
        self.range
    }
}
