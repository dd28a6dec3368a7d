use tether_controller::log::{Profile, Reason, Record};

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
