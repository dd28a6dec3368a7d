use tether_controller::log::{CommandKind, Reason, Verdict};
use tether_controller::{Faults, ModeKind, Rejection};

/// Stable short name of a mode code (`ModeKind::name`), `unknown` for a code no writer
/// produces.
pub fn mode_name(code: u8) -> &'static str {
    ModeKind::from_code(code).map_or("unknown", ModeKind::name)
}

/// A rejection with its detail, as the log tool prints it: `LawRefused(StaleAlpha)`.
fn rejection_name(why: &Rejection) -> String {
    match why {
        Rejection::LawRefused(r) => format!("{}({})", why.name(), r.name()),
        Rejection::LimitActive(l) => format!("{}({})", why.name(), l.name()),
        Rejection::InSafe | Rejection::NotInSafe | Rejection::BadOrbit | Rejection::Superseded => {
            why.name().to_owned()
        }
    }
}

/// Short name of a reason, with the telecommand or fault and the verdict.
pub fn reason_name(reason: &Reason) -> String {
    let verdict = |v: &Verdict| match v {
        Verdict::Accepted => "accepted".to_owned(),
        Verdict::Rejected(why) => format!("rejected: {}", rejection_name(why)),
    };
    match reason {
        Reason::Law => "law".to_owned(),
        Reason::Telecommand(kind, v) => {
            let what = match kind {
                CommandKind::Engage(code) => format!("{} {}", kind.name(), mode_name(*code)),
                CommandKind::Idle
                | CommandKind::Hold
                | CommandKind::Abort
                | CommandKind::ClearSafe => kind.name().to_owned(),
            };
            format!("telecommand {what} ({})", verdict(v))
        }
        Reason::Stop(why) => format!("stop: {}", why.name()),
        Reason::OverLimit(limit) => format!("over limit: {}", limit.name()),
        Reason::TargetReached => "target reached".to_owned(),
        Reason::OrbitUpdate(v) => format!("orbit update ({})", verdict(v)),
    }
}

/// The fault bits and their names, in bit order.
const FAULT_NAMES: [(u16, &str); 9] = [
    (Faults::STALE_ALPHA, "stale-alpha"),
    (Faults::STALE_LENGTH, "stale-length"),
    (Faults::STALE_ORBIT, "stale-orbit"),
    (Faults::NON_FINITE, "non-finite"),
    (Faults::TENSION, "tension"),
    (Faults::SPIN_RATE, "spin-rate"),
    (Faults::SPIN_TOO_SLOW, "spin-too-slow"),
    (Faults::WINCH_TRACKING, "winch-tracking"),
    (Faults::LENGTH_OVERRIDE, "length-override"),
];

/// The names of the set fault bits, `+` separated (`none` when clear; an undefined bit
/// as `bit N`).
pub fn fault_names(faults: Faults) -> String {
    let names: Vec<String> = (0..16)
        .map(|bit| 1u16 << bit)
        .filter(|&b| faults.0 & b != 0)
        .map(|b| {
            FAULT_NAMES.iter().find(|(x, _)| *x == b).map_or_else(
                || format!("bit {}", b.trailing_zeros()),
                |(_, n)| (*n).to_owned(),
            )
        })
        .collect();
    if names.is_empty() {
        "none".to_owned()
    } else {
        names.join("+")
    }
}

/// The time of `tick` on a clock of `period_us`, s, exact in decimal (`2613.9`, never
/// `2613.8999999999996`): the whole µs count divided once.
pub fn seconds(tick: u64, period_us: u32) -> f64 {
    (u128::from(tick) * u128::from(period_us)) as f64 / 1e6
}
