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

/// Ticks of ramps [`rate_extremes`] replays at most, in all (a 30-day raise-apsides log
/// has about 4 × 10⁶).
const REPLAY_BUDGET_TICKS: u64 = 1 << 23;

/// The lowest and highest commanded rate over every tick the law records rebuild, m/s:
/// each law record's rate, and the last rate of each ramp before the next law record
/// (a ramp is monotonic, so its ends are its extremes), replayed as the controller
/// added it. A writer's ramp lasts at most 2·v_max/(a·Δt) + 2 ticks of the header's
/// winch (then it has reached ±v_max and a law record follows), so a longer one (a
/// damaged or foreign log, whose ticks may be 2⁶⁴ apart) is replayed that far only, and
/// ramps beyond `REPLAY_BUDGET_TICKS` (2²³ ticks) in all count by their first rate.
pub fn rate_extremes(records: &[Record], header: &Header) -> Option<(f32, f32)> {
    let longest_ramp =
        2.0 * f64::from(header.winch_rate_max_m_s) / f64::from(header.accel_step_m_s()).abs() + 2.0;
    let longest_ramp = if longest_ramp.is_finite() {
        longest_ramp.min(REPLAY_BUDGET_TICKS as f64) as u64
    } else {
        0
    };
    let laws: Vec<&Record> = records.iter().filter(|r| r.reason == Reason::Law).collect();
    let mut budget = REPLAY_BUDGET_TICKS;
    let mut range: Option<(f32, f32)> = None;
    let mut include = |v: f32| {
        range = Some(range.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
    };
    for (i, r) in laws.iter().enumerate() {
        let rate = r.command.signed_rate_m_s();
        include(rate);
        let next = laws.get(i + 1).map(|n| n.tick.count());
        let Some(span) = next.and_then(|n| n.checked_sub(r.tick.count())) else {
            continue;
        };
        if r.step_m_s == 0.0 || span < 2 {
            continue;
        }
        let n = (span - 1).min(longest_ramp).min(budget);
        budget -= n;
        let mut profile = Profile::starting(rate, r.step_m_s);
        let mut last = rate;
        for _ in 0..n {
            last = profile.next_rate();
        }
        include(last);
    }
    range
}
