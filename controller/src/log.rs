//! The winch command log: a fixed-capacity ring of records and its binary encoding.
//!
//! Summary: the controller appends a [`Record`](crate::log::Record) whenever the winch
//! command leaves the rate profile of the last law record (so every tick's command can be
//! rebuilt from the log: [`Profile`](crate::log::Profile)), on every mode transition, every
//! telecommand (accepted or rejected), every orbit update and every newly raised fault.
//! The ring ([`CommandLog`](crate::log::CommandLog), heapless, no heap) keeps the newest
//! [`LOG_CAPACITY`](crate::log::LOG_CAPACITY) records; when full the oldest is dropped and
//! counted (the count goes into the header's `dropped before` field when the ring is
//! drained), and sequence numbers are consecutive, so a reader sees every loss as a gap.
//! The same module encodes and decodes the bytes (no alloc), so the host log tool reads
//! exactly this layout.
//!
//! Byte layout (little-endian; format version [`FORMAT_VERSION`](crate::log::FORMAT_VERSION);
//! the named ranges of `log/field.rs` are this table in code):
//!
//! Header, [`HEADER_LEN`](crate::log::HEADER_LEN) = 72 bytes:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 4 | magic `b"TTLG"` |
//! | 4 | 2 | format version (u16, 2) |
//! | 6 | 2 | record length (u16, 52) |
//! | 8 | 8 | build id (ASCII, zero padded) |
//! | 16 | 4 | λ₁ (f32) |
//! | 20 | 4 | l_min, m (f32) |
//! | 24 | 4 | l_max, m (f32) |
//! | 28 | 4 | winch rate limit, m/s (f32) |
//! | 32 | 4 | winch acceleration limit, m/s² (f32) |
//! | 36 | 4 | tick period, µs (u32) |
//! | 40 | 8 | μ, m³/s² (f64) |
//! | 48 | 4 | body radius, m (f32) |
//! | 52 | 4 | perigee floor altitude, m (f32) |
//! | 56 | 4 | spin rate limit, rad/s (f32) |
//! | 60 | 4 | tension limit, N (f32) |
//! | 64 | 4 | records the ring dropped before the first record that follows (u32) |
//! | 68 | 4 | CRC-32/ISO-HDLC of bytes 0..68 |
//!
//! Record, [`RECORD_LEN`](crate::log::RECORD_LEN) = 52 bytes, each with its own sync word
//! and CRC:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 4 | sync word `b"TTRC"` ([`SYNC`](crate::log::SYNC)) |
//! | 4 | 8 | tick (u64) |
//! | 12 | 4 | sequence number (u32, +1 per record, wrapping) |
//! | 16 | 1 | mode code (0 idle, 1 hold, 2–9 maneuver, 10 safe, 11 reel to length; `Mode::code`) |
//! | 17 | 1 | command (0 hold, 1 deploy, 2 retrieve) |
//! | 18 | 1 | reason kind (0 law, 1 telecommand, 2 stop fault, 3 over limit, 4 target reached, 5 orbit update) |
//! | 19 | 1 | reason code (telecommand 0 idle, 1 hold, 2 engage, 3 abort, 4 clear safe; stop reason 0–9, `StopReason::code`; limit 0–2, `Limit::code`) |
//! | 20 | 1 | verdict (0 none, 1 accepted, 2 rejected) |
//! | 21 | 1 | rejection (0 in safe, 1 not in safe, 2 law refused, 3 limit active, 4 bad orbit, 5 superseded; 0 if none) |
//! | 22 | 1 | rejection detail (stop reason or limit code) |
//! | 23 | 1 | maneuver code of an engage telecommand (`Maneuver::code`, 0 otherwise) |
//! | 24 | 2 | active faults (u16, `Faults` bits) |
//! | 26 | 2 | reserved, zero |
//! | 28 | 4 | commanded rate, m/s, signed (f32) |
//! | 32 | 4 | profile step: the rate's change per tick until the next law record, m/s (f32: 0 or ±a·Δt) |
//! | 36 | 4 | α acted on, rad (f32) |
//! | 40 | 4 | f acted on, rad (f32; NaN when no orbit) |
//! | 44 | 4 | l acted on, m (f32) |
//! | 48 | 4 | CRC-32/ISO-HDLC of bytes 0..48 |
//!
//! A law record is written in the step after the limiter, with that tick's command; the
//! other records are written before it and carry the previous tick's command and step.
//!
//! A reader ([`RecordReader`](crate::log::RecordReader)) decodes the header, then yields
//! each record, or a [`Damage`](crate::log::Damage): the byte range from a record that fails
//! its sync word, CRC or a field check to the next sync word that starts a valid record
//! (or the end of the bytes), so one damaged record loses only itself.
//!
//! Parameters: [`LOG_CAPACITY`](crate::log::LOG_CAPACITY). The `crc` crate computes the CRC bit by bit (`NoTable`:
//! no 1 KiB table in flash; the CRC runs when the log is drained, not in the step).

use crc::{CRC_32_ISO_HDLC, Crc, NoTable};
use heapless::Deque;

use crate::config::Config;
use crate::input::Telecommand;
use crate::mode::{Limit, ModeKind, Rejection, StopReason};

pub use header::Header;
pub use profile::{Profile, step_for, step_is_written};
pub use reader::{Damage, RecordReader};

/// Byte codes of the record enums.
mod code;
/// Byte ranges of the header's and the record's fields (public: a ground tool names the
/// bytes it compares with them).
pub mod field;
/// The header.
mod header;
/// The rate profile that rebuilds every tick's command from the law records.
mod profile;
/// The reader that skips damaged records and resynchronises.
mod reader;
/// Record encoding and decoding.
mod record;
use crate::output::WinchCommand;
use crate::safety::Faults;
use crate::time::Tick;

/// Records kept in the ring.
pub const LOG_CAPACITY: usize = 64;
/// Encoding format version.
pub const FORMAT_VERSION: u16 = 2;
/// Header length, bytes.
pub const HEADER_LEN: usize = 72;
/// Record length, bytes.
pub const RECORD_LEN: usize = 52;
/// Header magic.
pub const MAGIC: [u8; 4] = *b"TTLG";
/// The sync word that starts every record.
pub const SYNC: [u8; 4] = *b"TTRC";
/// Build id written into the header: the crate version, zero padded to 8 bytes.
pub const BUILD_ID: [u8; 8] = build_id(env!("CARGO_PKG_VERSION"));

pub(crate) const CRC32: Crc<u32, NoTable> = Crc::<u32, NoTable>::new(&CRC_32_ISO_HDLC);

/// CRC-32/ISO-HDLC of `bytes`, the checksum of the header and of every record (a tool
/// that builds or repairs a log computes it with this).
pub fn checksum(bytes: &[u8]) -> u32 {
    CRC32.checksum(bytes)
}

const fn build_id(s: &str) -> [u8; 8] {
    let bytes = s.as_bytes();
    let mut out = [0u8; 8];
    let mut i = 0;
    while i < 8 && i < bytes.len() {
        // Const evaluation only: runs in the compiler, never on board.
        #[allow(clippy::indexing_slicing)]
        {
            out[i] = bytes[i];
        }
        i += 1;
    }
    out
}

/// Accepted or rejected, and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Verdict {
    /// Accepted.
    Accepted,
    /// Rejected, with the reason.
    Rejected(Rejection),
}

/// Which telecommand a record is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum CommandKind {
    /// `Telecommand::Idle`.
    Idle,
    /// `Telecommand::Hold`.
    Hold,
    /// `Telecommand::Engage`, with the maneuver code.
    Engage(u8),
    /// `Telecommand::Abort`.
    Abort,
    /// `Telecommand::ClearSafe`.
    ClearSafe,
}

impl CommandKind {
    /// The kind of `tc` (an engage with its maneuver's code).
    pub const fn of(tc: &Telecommand) -> Self {
        match tc {
            Telecommand::Idle => Self::Idle,
            Telecommand::Hold => Self::Hold,
            Telecommand::Engage(m) => Self::Engage(m.code()),
            Telecommand::Abort => Self::Abort,
            Telecommand::ClearSafe => Self::ClearSafe,
        }
    }

    /// Stable one-byte code used in the command log.
    pub const fn code(self) -> u8 {
        match self {
            Self::Idle => 0,
            Self::Hold => 1,
            Self::Engage(_) => 2,
            Self::Abort => 3,
            Self::ClearSafe => 4,
        }
    }

    /// The maneuver code a record carries: an engage's, 0 for the others.
    pub const fn maneuver_code(self) -> u8 {
        match self {
            Self::Engage(m) => m,
            Self::Idle | Self::Hold | Self::Abort | Self::ClearSafe => 0,
        }
    }

    /// The kind of a telecommand code and maneuver byte, `None` unless a writer produces
    /// them: an engage names a maneuver ([`ModeKind::is_maneuver`]), the others carry 0.
    pub fn from_code(code: u8, maneuver: u8) -> Option<Self> {
        let kinds = [
            Self::Idle,
            Self::Hold,
            Self::Engage(maneuver),
            Self::Abort,
            Self::ClearSafe,
        ];
        let kind = kinds.into_iter().find(|k| k.code() == code)?;
        let valid = match kind {
            Self::Engage(m) => ModeKind::from_code(m).is_some_and(ModeKind::is_maneuver),
            Self::Idle | Self::Hold | Self::Abort | Self::ClearSafe => maneuver == 0,
        };
        valid.then_some(kind)
    }

    /// Stable name, as the log tool prints it (an engage without its maneuver).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Idle => "idle",
            Self::Hold => "hold",
            Self::Engage(_) => "engage",
            Self::Abort => "abort",
            Self::ClearSafe => "clear-safe",
        }
    }
}

/// Why a record was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Reason {
    /// The command left the profile of the previous law record (another rate than it
    /// predicts, bit for bit) or changed direction: the record holds this tick's
    /// command and the profile's new step.
    Law,
    /// A telecommand and its verdict.
    Telecommand(CommandKind, Verdict),
    /// A fault that stops a law (or was raised while none flew).
    Stop(StopReason),
    /// An over-limit condition.
    OverLimit(Limit),
    /// The maneuver reached its target.
    TargetReached,
    /// An orbit update and its verdict.
    OrbitUpdate(Verdict),
}

/// One log record.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Record {
    /// Tick of the step that wrote it.
    pub tick: Tick,
    /// Sequence number (consecutive; a gap means lost records).
    pub sequence: u32,
    /// Mode code after the event (`Mode::code`).
    pub mode_code: u8,
    /// The winch command: this tick's in a law record, the previous tick's otherwise.
    pub command: WinchCommand,
    /// The profile's per-tick rate change from this record on, m/s
    /// ([`Profile`]: 0 or ±a·Δt).
    pub step_m_s: f32,
    /// Why it was written.
    pub reason: Reason,
    /// Active fault bits.
    pub faults: Faults,
    /// Spin angle acted on, rad.
    pub alpha_rad: f32,
    /// True anomaly acted on, rad (NaN without an orbit).
    pub true_anomaly_rad: f32,
    /// Tether length acted on, m.
    pub length_m: f32,
}

/// Why bytes could not be decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DecodeError {
    /// Fewer bytes than the structure needs.
    Truncated,
    /// The magic is not `TTLG`.
    BadMagic,
    /// A format version or record length this reader does not know.
    UnsupportedVersion,
    /// A record does not start with the sync word [`SYNC`].
    BadSync,
    /// The checksum does not match.
    BadChecksum,
    /// A field holds a value that no version-2 writer produces: an unknown code, a
    /// rate that is not finite or does not match the command, an undefined fault bit,
    /// a non-zero reserved or unused byte, a length or α that is not finite, a profile
    /// step that is not finite (and, read with its header by [`RecordReader`], a step
    /// other than 0 or ±a·Δt, or a non-zero step in a law record at rest or at ±v_max).
    BadField,
}

impl core::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Truncated => "truncated: fewer bytes than the structure needs",
            Self::BadMagic => "not a command log (the magic is not TTLG)",
            Self::UnsupportedVersion => {
                "a format version or record length this reader does not know"
            }
            Self::BadSync => "no sync word where a record starts",
            Self::BadChecksum => "the CRC does not match",
            Self::BadField => "a field holds a value no writer produces",
        })
    }
}

impl core::error::Error for DecodeError {}

/// The output buffer is too small.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EncodeError;

impl core::fmt::Display for EncodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("the output buffer cannot hold the log header")
    }
}

impl core::error::Error for EncodeError {}

/// Writes `bytes` into the field `at` of `out` (nothing if they do not fit exactly).
fn put(out: &mut [u8], at: core::ops::Range<usize>, bytes: &[u8]) {
    if let Some(dst) = out.get_mut(at).filter(|d| d.len() == bytes.len()) {
        dst.copy_from_slice(bytes);
    }
}

/// The bytes of the field `at` of `bytes` (zeros if `at` is not `N` bytes inside them).
fn take<const N: usize>(bytes: &[u8], at: core::ops::Range<usize>) -> [u8; N] {
    let mut out = [0u8; N];
    if let Some(src) = bytes.get(at).filter(|s| s.len() == N) {
        out.copy_from_slice(src);
    }
    out
}

fn f32_at(b: &[u8], at: core::ops::Range<usize>) -> f32 {
    f32::from_le_bytes(take(b, at))
}

/// The ring of the newest [`LOG_CAPACITY`] records, with overflow counting.
#[derive(Clone, Debug, Default)]
pub struct CommandLog {
    // pub(crate): saved and restored by the controller's snapshot (`controller/snapshot.rs`).
    pub(crate) ring: Deque<Record, LOG_CAPACITY>,
    pub(crate) next_sequence: u32,
    pub(crate) dropped: u32,
}

impl CommandLog {
    /// An empty log.
    pub const fn new() -> Self {
        Self {
            ring: Deque::new(),
            next_sequence: 0,
            dropped: 0,
        }
    }

    /// Appends a record (its sequence number is assigned here), dropping and counting
    /// the oldest if full.
    pub fn push(&mut self, mut record: Record) {
        record.sequence = self.next_sequence;
        self.next_sequence = self.next_sequence.wrapping_add(1);
        if self.ring.is_full() {
            let _ = self.ring.pop_front();
            self.dropped = self.dropped.saturating_add(1);
        }
        // Cannot fail: one slot was just freed if the ring was full.
        let _ = self.ring.push_back(record);
    }

    /// Removes and returns the oldest record.
    pub fn pop(&mut self) -> Option<Record> {
        self.ring.pop_front()
    }

    /// Records currently held.
    pub fn len(&self) -> usize {
        self.ring.len()
    }

    /// Whether no record is held.
    pub fn is_empty(&self) -> bool {
        self.ring.is_empty()
    }

    /// Records dropped because the ring was full, since boot (saturating).
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Drains records into `out` behind a header: writes the header and as many whole
    /// records as fit, removing them from the ring. Returns the bytes written.
    ///
    /// # Errors
    /// [`EncodeError`] when `out` cannot hold the header.
    pub fn drain_into(&mut self, config: &Config, out: &mut [u8]) -> Result<usize, EncodeError> {
        let header = Header::new(config, self.dropped);
        let dst = out.get_mut(..HEADER_LEN).ok_or(EncodeError)?;
        dst.copy_from_slice(&header.encode());
        let mut at = HEADER_LEN;
        while let Some(slot) = out.get_mut(at..at + RECORD_LEN) {
            let Some(r) = self.ring.pop_front() else {
                break;
            };
            slot.copy_from_slice(&r.encode());
            at += RECORD_LEN;
        }
        Ok(at)
    }
}

#[cfg(test)]
mod tests;
