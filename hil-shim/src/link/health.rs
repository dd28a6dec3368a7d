//! Health of the link as the target reports it: receive counters and link state.
//!
//! Summary: [`RxCounters`] counts every frame the receiver accepted and every rejection by
//! kind; [`LinkState`] is the staleness verdict of the monitor; [`Health`] is what the
//! target sends back in each command message.
//!
//! [`RxCounters`]: crate::link::RxCounters
//! [`LinkState`]: crate::link::LinkState
//! [`Health`]: crate::link::Health

use serde::{Deserialize, Serialize};

/// Receive counters of one link endpoint, saturating at `u32::MAX`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RxCounters {
    /// Frames accepted and handed on.
    pub accepted: u32,
    /// Byte runs that are not valid COBS.
    pub framing: u32,
    /// Byte runs longer than the receive buffer.
    pub oversize: u32,
    /// Frames shorter than header plus CRC.
    pub truncated: u32,
    /// Frames whose CRC does not match.
    pub crc: u32,
    /// Frames of another protocol version (good CRC).
    pub version: u32,
    /// Frames of an unknown kind (good CRC).
    pub unknown_kind: u32,
    /// Frames of a known kind meant for the other endpoint.
    pub wrong_direction: u32,
    /// Frames whose payload does not parse as their kind.
    pub malformed: u32,
    /// Frames whose sequence number is not newer than the last accepted (replays,
    /// duplicates, out of order).
    pub replayed: u32,
    /// Sequence numbers skipped between accepted frames (frames lost upstream).
    pub lost: u32,
}

impl RxCounters {
    /// Every counter at zero.
    pub const ZERO: Self = Self {
        accepted: 0,
        framing: 0,
        oversize: 0,
        truncated: 0,
        crc: 0,
        version: 0,
        unknown_kind: 0,
        wrong_direction: 0,
        malformed: 0,
        replayed: 0,
        lost: 0,
    };

    /// Frames rejected so far, every kind of error together (`accepted` and `lost` are
    /// not rejections).
    pub fn rejected(&self) -> u64 {
        [
            self.framing,
            self.oversize,
            self.truncated,
            self.crc,
            self.version,
            self.unknown_kind,
            self.wrong_direction,
            self.malformed,
            self.replayed,
        ]
        .into_iter()
        .map(u64::from)
        .sum()
    }
}

/// State of the link as judged by the staleness monitor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum LinkState {
    /// No good frame yet since start.
    Waiting,
    /// A good frame arrived within the timeout.
    Fresh,
    /// No good frame within the timeout: the tether is held.
    Stale,
}

/// Link health the target reports every tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Health {
    /// The target's receive counters.
    pub rx: RxCounters,
    /// The link state this tick.
    pub link: LinkState,
    /// How many times the link has gone stale since start.
    pub stale_episodes: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `rejected` is the sum of every rejection counter, each counted once, and leaves
    /// out `accepted` and `lost` (a mutation run replaced it with 0 and with 1 with every
    /// test green).
    #[test]
    fn rejected_sums_every_rejection_kind() {
        let c = RxCounters {
            accepted: 1_000,
            framing: 1,
            oversize: 2,
            truncated: 4,
            crc: 8,
            version: 16,
            unknown_kind: 32,
            wrong_direction: 64,
            malformed: 128,
            replayed: 256,
            lost: 2_000,
        };
        assert_eq!(c.rejected(), 511);
        assert_eq!(RxCounters::ZERO.rejected(), 0);
        let max = RxCounters {
            crc: u32::MAX,
            replayed: u32::MAX,
            ..RxCounters::ZERO
        };
        assert_eq!(max.rejected(), 2 * u64::from(u32::MAX));
    }
}
