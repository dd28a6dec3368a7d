use tether_controller::log::{CommandKind, Reason, Verdict};
use tether_controller::{ModeKind, Rejection};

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
        Rejection::InSafe | Rejection::NotInSafe | Rejection::BadOrbit => why.name().to_owned(),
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
