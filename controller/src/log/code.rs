//! Byte codes of the record's enums: one exhaustive `match` each way, so a new variant
//! cannot be written without a code nor read back as another.

use super::{CommandKind, Reason, Verdict};
use crate::mode::{Limit, Rejection, StopReason};

pub(super) fn stop_code(r: StopReason) -> u8 {
    match r {
        StopReason::StaleAlpha => 0,
        StopReason::StaleOrbit => 1,
        StopReason::StaleLength => 2,
        StopReason::PerigeeFloor => 3,
        StopReason::SpinTooSlow => 4,
        StopReason::WinchTooSlow => 5,
        StopReason::ForceOutOfRange => 6,
        StopReason::NonFinite => 7,
        StopReason::LengthOutOfRange => 8,
    }
}

pub(super) fn stop_from(code: u8) -> Option<StopReason> {
    Some(match code {
        0 => StopReason::StaleAlpha,
        1 => StopReason::StaleOrbit,
        2 => StopReason::StaleLength,
        3 => StopReason::PerigeeFloor,
        4 => StopReason::SpinTooSlow,
        5 => StopReason::WinchTooSlow,
        6 => StopReason::ForceOutOfRange,
        7 => StopReason::NonFinite,
        8 => StopReason::LengthOutOfRange,
        _ => return None,
    })
}

pub(super) fn limit_code(l: Limit) -> u8 {
    match l {
        Limit::Tension => 0,
        Limit::SpinRate => 1,
        Limit::WinchTracking => 2,
    }
}

pub(super) fn limit_from(code: u8) -> Option<Limit> {
    match code {
        0 => Some(Limit::Tension),
        1 => Some(Limit::SpinRate),
        2 => Some(Limit::WinchTracking),
        _ => None,
    }
}

/// (verdict, rejection, detail) bytes.
pub(super) fn verdict_bytes(v: Verdict) -> [u8; 3] {
    match v {
        Verdict::Accepted => [1, 0, 0],
        Verdict::Rejected(Rejection::InSafe) => [2, 0, 0],
        Verdict::Rejected(Rejection::NotInSafe) => [2, 1, 0],
        Verdict::Rejected(Rejection::LawRefused(r)) => [2, 2, stop_code(r)],
        Verdict::Rejected(Rejection::LimitActive(l)) => [2, 3, limit_code(l)],
        Verdict::Rejected(Rejection::BadOrbit) => [2, 4, 0],
    }
}

pub(super) fn verdict_from(b: [u8; 3]) -> Option<Verdict> {
    let [verdict, rejection, detail] = b;
    match (verdict, rejection) {
        (1, _) => Some(Verdict::Accepted),
        (2, 0) => Some(Verdict::Rejected(Rejection::InSafe)),
        (2, 1) => Some(Verdict::Rejected(Rejection::NotInSafe)),
        (2, 2) => stop_from(detail).map(|r| Verdict::Rejected(Rejection::LawRefused(r))),
        (2, 3) => limit_from(detail).map(|l| Verdict::Rejected(Rejection::LimitActive(l))),
        (2, 4) => Some(Verdict::Rejected(Rejection::BadOrbit)),
        _ => None,
    }
}

/// (kind, code, verdict, rejection, detail, maneuver) bytes 14..20.
pub(super) fn reason_bytes(r: Reason) -> [u8; 6] {
    let none = [0u8; 3];
    let (kind, code, v, maneuver) = match r {
        Reason::Law => (0, 0, none, 0),
        Reason::Telecommand(c, verdict) => {
            let (code, m) = match c {
                CommandKind::Idle => (0, 0),
                CommandKind::Hold => (1, 0),
                CommandKind::Engage(m) => (2, m),
                CommandKind::Abort => (3, 0),
                CommandKind::ClearSafe => (4, 0),
            };
            (1, code, verdict_bytes(verdict), m)
        }
        Reason::Stop(s) => (2, stop_code(s), none, 0),
        Reason::OverLimit(l) => (3, limit_code(l), none, 0),
        Reason::TargetReached => (4, 0, none, 0),
        Reason::OrbitUpdate(verdict) => (5, 0, verdict_bytes(verdict), 0),
    };
    let [a, b, c] = v;
    [kind, code, a, b, c, maneuver]
}

pub(super) fn reason_from(b: [u8; 6]) -> Option<Reason> {
    let [kind, code, v, rej, detail, maneuver] = b;
    let verdict = || verdict_from([v, rej, detail]);
    Some(match kind {
        0 => Reason::Law,
        1 => {
            let c = match code {
                0 => CommandKind::Idle,
                1 => CommandKind::Hold,
                2 => CommandKind::Engage(maneuver),
                3 => CommandKind::Abort,
                4 => CommandKind::ClearSafe,
                _ => return None,
            };
            Reason::Telecommand(c, verdict()?)
        }
        2 => Reason::Stop(stop_from(code)?),
        3 => Reason::OverLimit(limit_from(code)?),
        4 => Reason::TargetReached,
        5 => Reason::OrbitUpdate(verdict()?),
        _ => return None,
    })
}
