//! Byte codes of the record's enums: one exhaustive `match` each way (the codes of the
//! modes, stop reasons and limits are theirs, in `mode.rs`), so a new variant cannot be
//! written without a code nor read back as another; codes no writer produces decode to
//! `None` (and `Record::decode` refuses any record that does not encode back to its own
//! bytes, which covers the bytes a reason leaves unused).

use super::{CommandKind, Reason, Verdict};
use crate::mode::{Limit, Rejection, StopReason};

/// (verdict, rejection, detail) bytes.
pub(super) fn verdict_bytes(v: Verdict) -> [u8; 3] {
    match v {
        Verdict::Accepted => [1, 0, 0],
        Verdict::Rejected(Rejection::InSafe) => [2, 0, 0],
        Verdict::Rejected(Rejection::NotInSafe) => [2, 1, 0],
        Verdict::Rejected(Rejection::LawRefused(r)) => [2, 2, r.code()],
        Verdict::Rejected(Rejection::LimitActive(l)) => [2, 3, l.code()],
        Verdict::Rejected(Rejection::BadOrbit) => [2, 4, 0],
        Verdict::Rejected(Rejection::Superseded) => [2, 5, 0],
    }
}

pub(super) fn verdict_from(b: [u8; 3]) -> Option<Verdict> {
    let [verdict, rejection, detail] = b;
    match (verdict, rejection, detail) {
        (1, 0, 0) => Some(Verdict::Accepted),
        (2, 0, 0) => Some(Verdict::Rejected(Rejection::InSafe)),
        (2, 1, 0) => Some(Verdict::Rejected(Rejection::NotInSafe)),
        (2, 2, d) => StopReason::from_code(d).map(|r| Verdict::Rejected(Rejection::LawRefused(r))),
        (2, 3, d) => Limit::from_code(d).map(|l| Verdict::Rejected(Rejection::LimitActive(l))),
        (2, 4, 0) => Some(Verdict::Rejected(Rejection::BadOrbit)),
        (2, 5, 0) => Some(Verdict::Rejected(Rejection::Superseded)),
        _ => None,
    }
}

/// (kind, code, verdict, rejection, detail, maneuver): the reason field, bytes 18..24.
pub(super) fn reason_bytes(r: Reason) -> [u8; 6] {
    let none = [0u8; 3];
    let (kind, code, v, maneuver) = match r {
        Reason::Law => (0, 0, none, 0),
        Reason::Telecommand(c, verdict) => (1, c.code(), verdict_bytes(verdict), c.maneuver_code()),
        Reason::Stop(s) => (2, s.code(), none, 0),
        Reason::OverLimit(l) => (3, l.code(), none, 0),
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
        1 => Reason::Telecommand(CommandKind::from_code(code, maneuver)?, verdict()?),
        2 => Reason::Stop(StopReason::from_code(code)?),
        3 => Reason::OverLimit(Limit::from_code(code)?),
        4 => Reason::TargetReached,
        5 => Reason::OrbitUpdate(verdict()?),
        _ => return None,
    })
}
