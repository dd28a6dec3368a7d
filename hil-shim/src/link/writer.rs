//! The bodies the target sends, written in postcard's encoding without postcard, so that
//! the transmitter has no panicking path.
//!
//! Summary: [`write_command`], [`write_configured`] and [`write_restored`] produce exactly
//! the bytes that `postcard::to_slice` produces for a [`CommandMessage`], a
//! [`ConfiguredMessage`] and a [`RestoredMessage`]
//! through the serde mirrors (tests below compare them on random messages); every write
//! goes through `slice::get_mut`, so a full buffer is an error, never a panic.
//! postcard 1.2's varint writers index an array in a loop the compiler cannot bound
//! (`varint.rs`), which kept a bounds check in every binary that encoded.
//!
//! Encoding (postcard 1): unsigned integers as LEB128 varints, `f32` as 4 little-endian
//! bytes, `Option` as a 0/1 tag, an enum as its variant index (varint) then its fields, a
//! byte sequence or string as its length (varint) then its bytes, struct fields in
//! declaration order.

use super::health::{Health, LinkState};
use super::message::{CommandMessage, ConfiguredMessage, RestoredMessage, Verdict};
use tether_controller::log::DecodeError;
use tether_controller::{Maneuver, Mode, Problem, Restored, Staleness, WinchCommand};

/// The output buffer is too small for the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Full;

/// Appends to a byte buffer; remembers when a byte did not fit.
struct Writer<'a> {
    out: &'a mut [u8],
    len: usize,
    full: bool,
}

impl Writer<'_> {
    fn byte(&mut self, byte: u8) {
        match self.out.get_mut(self.len) {
            Some(slot) => {
                *slot = byte;
                self.len += 1;
            }
            None => self.full = true,
        }
    }

    fn varint(&mut self, mut value: u64) {
        while value >= 0x80 {
            self.byte((value as u8 & 0x7F) | 0x80);
            value >>= 7;
        }
        self.byte(value as u8);
    }

    fn f32(&mut self, value: f32) {
        for byte in value.to_le_bytes() {
            self.byte(byte);
        }
    }

    fn bytes(&mut self, bytes: &[u8]) {
        self.varint(bytes.len() as u64);
        for &byte in bytes {
            self.byte(byte);
        }
    }

    fn finish(self) -> Result<usize, Full> {
        if self.full { Err(Full) } else { Ok(self.len) }
    }

    fn winch(&mut self, command: WinchCommand) {
        match command {
            WinchCommand::Hold => self.varint(0),
            WinchCommand::Deploy { rate_m_s } => {
                self.varint(1);
                self.f32(rate_m_s);
            }
            WinchCommand::Retrieve { rate_m_s } => {
                self.varint(2);
                self.f32(rate_m_s);
            }
        }
    }

    fn maneuver(&mut self, maneuver: Maneuver) {
        let (index, value) = match maneuver {
            Maneuver::SpinUp { target_rate_rad_s } => (0, Some(target_rate_rad_s)),
            Maneuver::SpinDown { target_rate_rad_s } => (1, Some(target_rate_rad_s)),
            Maneuver::RaiseApsides => (2, None),
            Maneuver::LowerApsides => (3, None),
            Maneuver::AdvancePerigee => (4, None),
            Maneuver::RegressPerigee => (5, None),
            Maneuver::KeepForce { force_m_s2 } => (6, Some(force_m_s2)),
            Maneuver::Freeze { amplitude_m_s2 } => (7, Some(amplitude_m_s2)),
            Maneuver::ReelTo { length_m } => (8, Some(length_m)),
        };
        self.varint(index);
        if let Some(value) = value {
            self.f32(value);
        }
    }

    fn mode(&mut self, mode: Mode) {
        match mode {
            Mode::Idle => self.varint(0),
            Mode::Hold => self.varint(1),
            Mode::Maneuver(maneuver) => {
                self.varint(2);
                self.maneuver(maneuver);
            }
            Mode::Safe => self.varint(3),
        }
    }

    fn health(&mut self, health: &Health) {
        let rx = &health.rx;
        for count in [
            rx.accepted,
            rx.framing,
            rx.oversize,
            rx.truncated,
            rx.crc,
            rx.version,
            rx.unknown_kind,
            rx.wrong_direction,
            rx.malformed,
            rx.replayed,
            rx.lost,
        ] {
            self.varint(u64::from(count));
        }
        self.varint(match health.link {
            LinkState::Waiting => 0,
            LinkState::Fresh => 1,
            LinkState::Stale => 2,
        });
        self.varint(u64::from(health.stale_episodes));
    }
}

/// Writes the body of `command` into `out`; returns its length.
pub(crate) fn write_command(command: &CommandMessage, out: &mut [u8]) -> Result<usize, Full> {
    let mut w = Writer {
        out,
        len: 0,
        full: false,
    };
    w.varint(command.tick.count());
    w.winch(command.winch);
    w.mode(command.mode);
    match command.expected_efficiency {
        None => w.byte(0),
        Some(efficiency) => {
            w.byte(1);
            w.f32(efficiency);
        }
    }
    w.health(&command.health);
    w.bytes(&command.log);
    w.finish()
}

/// Writes the body of `configured` into `out`; returns its length.
pub(crate) fn write_configured(
    configured: &ConfiguredMessage,
    out: &mut [u8],
) -> Result<usize, Full> {
    let mut w = Writer {
        out,
        len: 0,
        full: false,
    };
    match &configured.verdict {
        Verdict::Accepted => w.varint(0),
        Verdict::Refused { field, problem } => {
            w.varint(1);
            w.bytes(field.as_bytes());
            w.varint(match problem {
                Problem::NotFinite => 0,
                Problem::OutOfRange => 1,
            });
        }
    }
    w.varint(u64::from(configured.unconfigured_frames));
    w.finish()
}

/// Writes the body of `restored` into `out`; returns its length.
pub(crate) fn write_restored(restored: &RestoredMessage, out: &mut [u8]) -> Result<usize, Full> {
    let mut w = Writer {
        out,
        len: 0,
        full: false,
    };
    match restored.restored {
        Restored::Resumed { age_ticks } => {
            w.varint(0);
            w.varint(age_ticks);
        }
        Restored::Stale(staleness) => {
            w.varint(1);
            match staleness {
                Staleness::ClockBack => w.varint(0),
                Staleness::TooOld { age_ticks } => {
                    w.varint(1);
                    w.varint(age_ticks);
                }
                Staleness::OtherConfig => w.varint(2),
            }
        }
        Restored::Damaged(error) => {
            w.varint(2);
            w.varint(match error {
                DecodeError::Truncated => 0,
                DecodeError::BadMagic => 1,
                DecodeError::UnsupportedVersion => 2,
                DecodeError::BadSync => 3,
                DecodeError::BadChecksum => 4,
                DecodeError::BadField => 5,
            });
        }
    }
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::link::fixture;
    use crate::link::health::RxCounters;
    use crate::link::message::{LOG_BYTES_MAX, PAYLOAD_LEN_MAX};
    use proptest::prelude::*;
    use tether_controller::{ConfigError, Tick};

    fn maneuver() -> impl Strategy<Value = Maneuver> {
        let x = any::<f32>();
        prop_oneof![
            x.prop_map(|v| Maneuver::SpinUp {
                target_rate_rad_s: v
            }),
            x.prop_map(|v| Maneuver::SpinDown {
                target_rate_rad_s: v
            }),
            Just(Maneuver::RaiseApsides),
            Just(Maneuver::LowerApsides),
            Just(Maneuver::AdvancePerigee),
            Just(Maneuver::RegressPerigee),
            x.prop_map(|v| Maneuver::KeepForce { force_m_s2: v }),
            x.prop_map(|v| Maneuver::Freeze { amplitude_m_s2: v }),
            x.prop_map(|v| Maneuver::ReelTo { length_m: v }),
        ]
    }

    fn command() -> impl Strategy<Value = CommandMessage> {
        let mode = prop_oneof![
            Just(Mode::Idle),
            Just(Mode::Hold),
            Just(Mode::Safe),
            maneuver().prop_map(Mode::Maneuver),
        ];
        let winch = prop_oneof![
            Just(WinchCommand::Hold),
            any::<f32>().prop_map(|r| WinchCommand::Deploy { rate_m_s: r }),
            any::<f32>().prop_map(|r| WinchCommand::Retrieve { rate_m_s: r }),
        ];
        (
            any::<u64>(),
            winch,
            mode,
            proptest::option::of(any::<f32>()),
            proptest::array::uniform11(any::<u32>()),
            0..3u8,
            any::<u32>(),
            proptest::collection::vec(any::<u8>(), 0..=LOG_BYTES_MAX),
        )
            .prop_map(|(tick, winch, mode, efficiency, c, link, episodes, log)| {
                let mut body = fixture::command_body(tick);
                body.tick = Tick::new(tick);
                body.winch = winch;
                body.mode = mode;
                body.expected_efficiency = efficiency;
                body.health.rx = RxCounters {
                    accepted: c[0],
                    framing: c[1],
                    oversize: c[2],
                    truncated: c[3],
                    crc: c[4],
                    version: c[5],
                    unknown_kind: c[6],
                    wrong_direction: c[7],
                    malformed: c[8],
                    replayed: c[9],
                    lost: c[10],
                };
                body.health.link =
                    [LinkState::Waiting, LinkState::Fresh, LinkState::Stale][usize::from(link)];
                body.health.stale_episodes = episodes;
                body.log.clear();
                body.log.extend_from_slice(&log).unwrap();
                body
            })
    }

    proptest! {
        /// The command body is postcard's, byte for byte, on any message (every variant,
        /// every varint length, NaN bits, 0 to 220 log bytes); a buffer one byte short is
        /// refused. Catches a field out of order or a wrong variant index.
        #[test]
        fn command_matches_postcard(body in command()) {
            let mut want = [0_u8; PAYLOAD_LEN_MAX];
            let want = postcard::to_slice(&body, &mut want).unwrap();
            let mut got = [0_u8; PAYLOAD_LEN_MAX];
            let len = write_command(&body, &mut got).unwrap();
            prop_assert_eq!(&got[..len], &*want);
            prop_assert_eq!(write_command(&body, &mut got[..len - 1]), Err(Full));
        }

        /// The configured body likewise, accepted and refused with any field name.
        #[test]
        fn configured_matches_postcard(
            refused in any::<bool>(),
            name in "[a-z_]{0,40}",
            out_of_range in any::<bool>(),
            frames in any::<u32>(),
        ) {
            let field: &'static str = Box::leak(name.into_boxed_str());
            let body = ConfiguredMessage {
                verdict: if refused {
                    Verdict::refused(ConfigError {
                        field,
                        problem: if out_of_range { Problem::OutOfRange } else { Problem::NotFinite },
                    })
                } else {
                    Verdict::Accepted
                },
                unconfigured_frames: frames,
            };
            let mut want = [0_u8; PAYLOAD_LEN_MAX];
            let want = postcard::to_slice(&body, &mut want).unwrap();
            let mut got = [0_u8; PAYLOAD_LEN_MAX];
            let len = write_configured(&body, &mut got).unwrap();
            prop_assert_eq!(&got[..len], &*want);
        }

        /// The restored body likewise, every outcome with any age.
        #[test]
        fn restored_matches_postcard(variant in 0_usize..11, age_ticks in any::<u64>()) {
            let errors = [
                DecodeError::Truncated,
                DecodeError::BadMagic,
                DecodeError::UnsupportedVersion,
                DecodeError::BadSync,
                DecodeError::BadChecksum,
                DecodeError::BadField,
            ];
            let restored = match variant {
                0 => Restored::Resumed { age_ticks },
                1 => Restored::Stale(Staleness::ClockBack),
                2 => Restored::Stale(Staleness::TooOld { age_ticks }),
                3 => Restored::Stale(Staleness::OtherConfig),
                n => Restored::Damaged(errors[(n - 4) % errors.len()]),
            };
            let body = RestoredMessage { restored };
            let mut want = [0_u8; PAYLOAD_LEN_MAX];
            let want = postcard::to_slice(&body, &mut want).unwrap();
            let mut got = [0_u8; PAYLOAD_LEN_MAX];
            let len = write_restored(&body, &mut got).unwrap();
            prop_assert_eq!(&got[..len], &*want);
        }
    }
}
