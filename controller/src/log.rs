//! The winch command log: a fixed-capacity ring of records and its binary encoding.
//!
//! Summary: the controller appends a [`Record`](crate::log::Record) on every change of winch command
//! direction, every mode transition, every telecommand (accepted or rejected), every
//! orbit update and every newly raised fault. The ring ([`CommandLog`](crate::log::CommandLog), heapless, no
//! heap) keeps the newest [`LOG_CAPACITY`](crate::log::LOG_CAPACITY) records; when full the oldest is dropped and
//! counted, and sequence numbers are consecutive, so a reader sees every loss as a gap.
//! The same module encodes and decodes the bytes (no alloc), so the host log tool reads
//! exactly this layout.
//!
//! Byte layout (little-endian; format version [`FORMAT_VERSION`](crate::log::FORMAT_VERSION)):
//!
//! Header, [`HEADER_LEN`](crate::log::HEADER_LEN) = 72 bytes:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 4 | magic `b"TTLG"` |
//! | 4 | 2 | format version (u16) |
//! | 6 | 2 | record length (u16, 44) |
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
//! | 64 | 4 | records dropped before the first record that follows (u32) |
//! | 68 | 4 | CRC-32/ISO-HDLC of bytes 0..68 |
//!
//! Record, [`RECORD_LEN`](crate::log::RECORD_LEN) = 44 bytes, each with its own CRC:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | tick (u64) |
//! | 8 | 4 | sequence number (u32, +1 per record, wrapping) |
//! | 12 | 1 | mode code (0 idle, 1 hold, 2–9 maneuver, 10 safe; `Mode::code`) |
//! | 13 | 1 | command (0 hold, 1 deploy, 2 retrieve) |
//! | 14 | 1 | reason kind (0 law, 1 telecommand, 2 stop fault, 3 over limit, 4 target reached, 5 orbit update) |
//! | 15 | 1 | reason code (telecommand 0 idle, 1 hold, 2 engage, 3 abort, 4 clear safe; stop reason 0–7; limit 0–1) |
//! | 16 | 1 | verdict (0 none, 1 accepted, 2 rejected) |
//! | 17 | 1 | rejection (0 in safe, 1 not in safe, 2 law refused, 3 limit active, 4 bad orbit; 0 if none) |
//! | 18 | 1 | rejection detail (stop reason or limit code) |
//! | 19 | 1 | maneuver code of an engage telecommand (`Maneuver::code`, 0 otherwise) |
//! | 20 | 2 | active faults (u16, `Faults` bits) |
//! | 22 | 2 | reserved, zero |
//! | 24 | 4 | commanded rate, m/s, signed (f32) |
//! | 28 | 4 | α acted on, rad (f32) |
//! | 32 | 4 | f acted on, rad (f32; NaN when no orbit) |
//! | 36 | 4 | l acted on, m (f32) |
//! | 40 | 4 | CRC-32/ISO-HDLC of bytes 0..40 |
//!
//! A reader decodes the header, then records until one fails its CRC or a field check,
//! and reports the byte offset where the damage starts ([`RecordReader::damage_offset`](crate::log::RecordReader::damage_offset)).
//!
//! Parameters: [`LOG_CAPACITY`](crate::log::LOG_CAPACITY). The `crc` crate provides the table-driven CRC (1 KiB of
//! table in flash).

use crc::{CRC_32_ISO_HDLC, Crc};
use heapless::Deque;

use crate::config::Config;
use crate::mode::{Limit, Rejection, StopReason};
use crate::output::WinchCommand;
use crate::safety::Faults;
use crate::time::Tick;

/// Records kept in the ring.
pub const LOG_CAPACITY: usize = 64;
/// Encoding format version.
pub const FORMAT_VERSION: u16 = 1;
/// Header length, bytes.
pub const HEADER_LEN: usize = 72;
/// Record length, bytes.
pub const RECORD_LEN: usize = 44;
/// Header magic.
pub const MAGIC: [u8; 4] = *b"TTLG";
/// Build id written into the header: the crate version, zero padded to 8 bytes.
pub const BUILD_ID: [u8; 8] = build_id(env!("CARGO_PKG_VERSION"));

const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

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

/// Why a record was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Reason {
    /// The active law (through the limiter) changed the command direction.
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
    /// The winch command of this step.
    pub command: WinchCommand,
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
    /// The checksum does not match.
    BadChecksum,
    /// A field holds a code that no version-1 writer produces.
    BadField,
}

/// The output buffer is too small.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EncodeError;

fn put(out: &mut [u8], at: usize, bytes: &[u8]) {
    if let Some(dst) = out.get_mut(at..at + bytes.len()) {
        dst.copy_from_slice(bytes);
    }
}

fn take<const N: usize>(bytes: &[u8], at: usize) -> [u8; N] {
    let mut out = [0u8; N];
    if let Some(src) = bytes.get(at..at + N) {
        out.copy_from_slice(src);
    }
    out
}

fn f32_at(b: &[u8], at: usize) -> f32 {
    f32::from_le_bytes(take(b, at))
}

fn stop_code(r: StopReason) -> u8 {
    match r {
        StopReason::StaleAlpha => 0,
        StopReason::StaleOrbit => 1,
        StopReason::StaleLength => 2,
        StopReason::PerigeeFloor => 3,
        StopReason::SpinTooSlow => 4,
        StopReason::WinchTooSlow => 5,
        StopReason::ForceOutOfRange => 6,
        StopReason::NonFinite => 7,
    }
}

fn stop_from(code: u8) -> Option<StopReason> {
    Some(match code {
        0 => StopReason::StaleAlpha,
        1 => StopReason::StaleOrbit,
        2 => StopReason::StaleLength,
        3 => StopReason::PerigeeFloor,
        4 => StopReason::SpinTooSlow,
        5 => StopReason::WinchTooSlow,
        6 => StopReason::ForceOutOfRange,
        7 => StopReason::NonFinite,
        _ => return None,
    })
}

fn limit_code(l: Limit) -> u8 {
    match l {
        Limit::Tension => 0,
        Limit::SpinRate => 1,
    }
}

fn limit_from(code: u8) -> Option<Limit> {
    match code {
        0 => Some(Limit::Tension),
        1 => Some(Limit::SpinRate),
        _ => None,
    }
}

/// (verdict, rejection, detail) bytes.
fn verdict_bytes(v: Verdict) -> [u8; 3] {
    match v {
        Verdict::Accepted => [1, 0, 0],
        Verdict::Rejected(Rejection::InSafe) => [2, 0, 0],
        Verdict::Rejected(Rejection::NotInSafe) => [2, 1, 0],
        Verdict::Rejected(Rejection::LawRefused(r)) => [2, 2, stop_code(r)],
        Verdict::Rejected(Rejection::LimitActive(l)) => [2, 3, limit_code(l)],
        Verdict::Rejected(Rejection::BadOrbit) => [2, 4, 0],
    }
}

fn verdict_from(b: [u8; 3]) -> Option<Verdict> {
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
fn reason_bytes(r: Reason) -> [u8; 6] {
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

fn reason_from(b: [u8; 6]) -> Option<Reason> {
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

impl Record {
    /// The record's bytes (layout in the module doc).
    pub fn encode(&self) -> [u8; RECORD_LEN] {
        let mut b = [0u8; RECORD_LEN];
        put(&mut b, 0, &self.tick.count().to_le_bytes());
        put(&mut b, 8, &self.sequence.to_le_bytes());
        let command = match self.command {
            WinchCommand::Hold => 0u8,
            WinchCommand::Deploy { .. } => 1,
            WinchCommand::Retrieve { .. } => 2,
        };
        put(&mut b, 12, &[self.mode_code, command]);
        put(&mut b, 14, &reason_bytes(self.reason));
        put(&mut b, 20, &self.faults.0.to_le_bytes());
        put(&mut b, 24, &self.command.signed_rate_m_s().to_le_bytes());
        put(&mut b, 28, &self.alpha_rad.to_le_bytes());
        put(&mut b, 32, &self.true_anomaly_rad.to_le_bytes());
        put(&mut b, 36, &self.length_m.to_le_bytes());
        let crc = CRC32.checksum(b.get(..40).unwrap_or(&[]));
        put(&mut b, 40, &crc.to_le_bytes());
        b
    }

    /// Decodes one record from the first [`RECORD_LEN`] bytes of `bytes`.
    ///
    /// # Errors
    /// [`DecodeError::Truncated`], [`DecodeError::BadChecksum`], [`DecodeError::BadField`].
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let b = bytes.get(..RECORD_LEN).ok_or(DecodeError::Truncated)?;
        let crc = u32::from_le_bytes(take(b, 40));
        if CRC32.checksum(b.get(..40).unwrap_or(&[])) != crc {
            return Err(DecodeError::BadChecksum);
        }
        let rate = f32_at(b, 24);
        let command = match (take::<1>(b, 13), rate) {
            ([0], 0.0) => WinchCommand::Hold,
            ([1], r) if r > 0.0 => WinchCommand::Deploy { rate_m_s: r },
            ([2], r) if r < 0.0 => WinchCommand::Retrieve { rate_m_s: -r },
            _ => return Err(DecodeError::BadField),
        };
        let [mode_code] = take::<1>(b, 12);
        if mode_code > 10 {
            return Err(DecodeError::BadField);
        }
        Ok(Self {
            tick: Tick::new(u64::from_le_bytes(take(b, 0))),
            sequence: u32::from_le_bytes(take(b, 8)),
            mode_code,
            command,
            reason: reason_from(take(b, 14)).ok_or(DecodeError::BadField)?,
            faults: Faults(u16::from_le_bytes(take(b, 20))),
            alpha_rad: f32_at(b, 28),
            true_anomaly_rad: f32_at(b, 32),
            length_m: f32_at(b, 36),
        })
    }
}

/// The configuration values a log reader needs to interpret the records.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Header {
    /// Build id of the writer ([`BUILD_ID`]).
    pub build_id: [u8; 8],
    /// λ₁.
    pub lambda1: f32,
    /// l_min, m.
    pub tether_min_m: f32,
    /// l_max, m.
    pub tether_max_m: f32,
    /// Winch rate limit, m/s.
    pub winch_rate_max_m_s: f32,
    /// Winch acceleration limit, m/s².
    pub winch_accel_max_m_s2: f32,
    /// Tick period, µs.
    pub tick_period_us: u32,
    /// μ, m³/s².
    pub mu_m3_s2: f64,
    /// Body radius, m.
    pub body_radius_m: f32,
    /// Perigee floor altitude, m.
    pub perigee_floor_altitude_m: f32,
    /// Spin rate limit, rad/s.
    pub spin_rate_max_rad_s: f32,
    /// Tension limit, N.
    pub tension_max_n: f32,
    /// Records the ring dropped before the records that follow this header.
    pub dropped_before: u32,
}

impl Header {
    /// The header for a configuration, with this build's id.
    pub fn new(c: &Config, dropped_before: u32) -> Self {
        Self {
            build_id: BUILD_ID,
            lambda1: c.lambda1,
            tether_min_m: c.tether_min_m,
            tether_max_m: c.tether_max_m,
            winch_rate_max_m_s: c.winch_rate_max_m_s,
            winch_accel_max_m_s2: c.winch_accel_max_m_s2,
            tick_period_us: c.tick_period_us,
            mu_m3_s2: c.mu_m3_s2,
            body_radius_m: c.body_radius_m,
            perigee_floor_altitude_m: c.perigee_floor_altitude_m,
            spin_rate_max_rad_s: c.spin_rate_max_rad_s,
            tension_max_n: c.tension_max_n,
            dropped_before,
        }
    }

    /// The header's bytes (layout in the module doc).
    pub fn encode(&self) -> [u8; HEADER_LEN] {
        let mut b = [0u8; HEADER_LEN];
        put(&mut b, 0, &MAGIC);
        put(&mut b, 4, &FORMAT_VERSION.to_le_bytes());
        put(&mut b, 6, &(RECORD_LEN as u16).to_le_bytes());
        put(&mut b, 8, &self.build_id);
        let floats = [
            (16, self.lambda1),
            (20, self.tether_min_m),
            (24, self.tether_max_m),
            (28, self.winch_rate_max_m_s),
            (32, self.winch_accel_max_m_s2),
            (48, self.body_radius_m),
            (52, self.perigee_floor_altitude_m),
            (56, self.spin_rate_max_rad_s),
            (60, self.tension_max_n),
        ];
        for (at, v) in floats {
            put(&mut b, at, &v.to_le_bytes());
        }
        put(&mut b, 36, &self.tick_period_us.to_le_bytes());
        put(&mut b, 40, &self.mu_m3_s2.to_le_bytes());
        put(&mut b, 64, &self.dropped_before.to_le_bytes());
        let crc = CRC32.checksum(b.get(..68).unwrap_or(&[]));
        put(&mut b, 68, &crc.to_le_bytes());
        b
    }

    /// Decodes a header from the start of `bytes`.
    ///
    /// # Errors
    /// Any [`DecodeError`].
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let b = bytes.get(..HEADER_LEN).ok_or(DecodeError::Truncated)?;
        if take::<4>(b, 0) != MAGIC {
            return Err(DecodeError::BadMagic);
        }
        let version = u16::from_le_bytes(take(b, 4));
        let record_len = u16::from_le_bytes(take(b, 6));
        if version != FORMAT_VERSION || usize::from(record_len) != RECORD_LEN {
            return Err(DecodeError::UnsupportedVersion);
        }
        if CRC32.checksum(b.get(..68).unwrap_or(&[])) != u32::from_le_bytes(take(b, 68)) {
            return Err(DecodeError::BadChecksum);
        }
        Ok(Self {
            build_id: take(b, 8),
            lambda1: f32_at(b, 16),
            tether_min_m: f32_at(b, 20),
            tether_max_m: f32_at(b, 24),
            winch_rate_max_m_s: f32_at(b, 28),
            winch_accel_max_m_s2: f32_at(b, 32),
            tick_period_us: u32::from_le_bytes(take(b, 36)),
            mu_m3_s2: f64::from_le_bytes(take(b, 40)),
            body_radius_m: f32_at(b, 48),
            perigee_floor_altitude_m: f32_at(b, 52),
            spin_rate_max_rad_s: f32_at(b, 56),
            tension_max_n: f32_at(b, 60),
            dropped_before: u32::from_le_bytes(take(b, 64)),
        })
    }
}

/// Reads records after a header until the bytes end or a record is damaged.
#[derive(Clone, Debug)]
pub struct RecordReader<'a> {
    bytes: &'a [u8],
    offset: usize,
    damage: Option<(usize, DecodeError)>,
}

impl<'a> RecordReader<'a> {
    /// Decodes the header of a log and returns it with a reader of its records.
    ///
    /// # Errors
    /// The header's [`DecodeError`].
    pub fn new(bytes: &'a [u8]) -> Result<(Header, Self), DecodeError> {
        let header = Header::decode(bytes)?;
        Ok((
            header,
            Self {
                bytes,
                offset: HEADER_LEN,
                damage: None,
            },
        ))
    }

    /// Byte offset where the first damaged (or truncated) record starts, and why; `None`
    /// while every record so far was valid.
    pub fn damage_offset(&self) -> Option<(usize, DecodeError)> {
        self.damage
    }
}

impl Iterator for RecordReader<'_> {
    type Item = Record;

    fn next(&mut self) -> Option<Record> {
        if self.damage.is_some() {
            return None;
        }
        let rest = self.bytes.get(self.offset..)?;
        if rest.is_empty() {
            return None;
        }
        match Record::decode(rest) {
            Ok(r) => {
                self.offset += RECORD_LEN;
                Some(r)
            }
            Err(e) => {
                self.damage = Some((self.offset, e));
                None
            }
        }
    }
}

/// The ring of the newest [`LOG_CAPACITY`] records, with overflow counting.
#[derive(Clone, Debug, Default)]
pub struct CommandLog {
    ring: Deque<Record, LOG_CAPACITY>,
    next_sequence: u32,
    dropped: u32,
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
mod tests {
    use super::*;

    fn record(k: u64, reason: Reason) -> Record {
        Record {
            tick: Tick::new(k),
            sequence: 0,
            mode_code: 4,
            command: WinchCommand::Retrieve { rate_m_s: 12.5 },
            reason,
            faults: Faults(Faults::STALE_ALPHA),
            alpha_rad: 1.25,
            true_anomaly_rad: 3.0,
            length_m: 7_000.0,
        }
    }

    /// A known record encodes to fixed bytes (golden vector): the layout is the format.
    static RECORD_BYTES: [u8; RECORD_LEN] = [
        7, 0, 0, 0, 0, 0, 0, 0, // tick
        0, 0, 0, 0, // sequence
        4, 2, // mode, command
        1, 2, 2, 2, 3,
        4, // telecommand engage, rejected, law refused, perigee floor, maneuver 4
        1, 0, 0, 0, // faults, reserved
        0, 0, 0x48, 0xc1, // −12.5
        0, 0, 0xa0, 0x3f, // 1.25
        0, 0, 0x40, 0x40, // 3.0
        0, 0xc0, 0xda, 0x45, // 7000
        0, 0, 0, 0, // crc, patched in the test
    ];

    #[test]
    fn record_layout_matches_golden_bytes() {
        let reason = Reason::Telecommand(
            CommandKind::Engage(4),
            Verdict::Rejected(Rejection::LawRefused(StopReason::PerigeeFloor)),
        );
        let bytes = record(7, reason).encode();
        assert_eq!(bytes[..40], RECORD_BYTES[..40]);
        assert_eq!(
            u32::from_le_bytes(bytes[40..].try_into().unwrap()),
            CRC32.checksum(&bytes[..40])
        );
        assert_eq!(Record::decode(&bytes), Ok(record(7, reason)));
    }

    /// Every reason kind survives the round trip.
    #[test]
    fn all_reasons_round_trip() {
        let reasons = [
            Reason::Law,
            Reason::Telecommand(CommandKind::Idle, Verdict::Accepted),
            Reason::Telecommand(
                CommandKind::ClearSafe,
                Verdict::Rejected(Rejection::LimitActive(Limit::SpinRate)),
            ),
            Reason::Telecommand(CommandKind::Abort, Verdict::Rejected(Rejection::InSafe)),
            Reason::Telecommand(CommandKind::Hold, Verdict::Rejected(Rejection::NotInSafe)),
            Reason::Stop(StopReason::NonFinite),
            Reason::OverLimit(Limit::Tension),
            Reason::TargetReached,
            Reason::OrbitUpdate(Verdict::Rejected(Rejection::BadOrbit)),
        ];
        for r in reasons {
            let rec = record(1, r);
            assert_eq!(Record::decode(&rec.encode()), Ok(rec));
        }
    }

    /// Overflow drops the oldest, counts it, and leaves a sequence gap a reader can see.
    #[test]
    fn ring_overflow_counted_never_silent() {
        let mut log = CommandLog::new();
        for k in 0..(LOG_CAPACITY as u64 + 5) {
            log.push(record(k, Reason::Law));
        }
        assert_eq!(log.len(), LOG_CAPACITY);
        assert_eq!(log.dropped(), 5);
        assert_eq!(log.pop().map(|r| r.sequence), Some(5));
    }

    /// A drained log decodes back; a flipped byte in record 3 stops the reader at that
    /// record's first byte, after the 3 valid ones.
    #[test]
    fn reader_stops_at_damage_and_reports_offset() {
        let mut log = CommandLog::new();
        for k in 0..10 {
            log.push(record(k, Reason::Law));
        }
        let cfg = Config::default();
        let mut buf = [0u8; HEADER_LEN + 10 * RECORD_LEN];
        let n = log.drain_into(&cfg, &mut buf).unwrap();
        assert_eq!(n, buf.len());
        assert!(log.is_empty());
        let (header, reader) = RecordReader::new(&buf).unwrap();
        assert_eq!(header, Header::new(&cfg, 0));
        assert_eq!(reader.count(), 10);

        let at = HEADER_LEN + 3 * RECORD_LEN + 17;
        buf[at] ^= 0x40;
        let (_, mut reader) = RecordReader::new(&buf).unwrap();
        let seqs: Vec<u32> = reader.by_ref().map(|r| r.sequence).collect();
        assert_eq!(seqs, [0, 1, 2]);
        assert_eq!(
            reader.damage_offset(),
            Some((HEADER_LEN + 3 * RECORD_LEN, DecodeError::BadChecksum))
        );

        let (_, mut short) = RecordReader::new(&buf[..HEADER_LEN + RECORD_LEN + 5]).unwrap();
        assert_eq!(short.by_ref().count(), 1);
        assert_eq!(
            short.damage_offset(),
            Some((HEADER_LEN + RECORD_LEN, DecodeError::Truncated))
        );

        buf[2] = b'X';
        assert_eq!(
            RecordReader::new(&buf).map(|_| ()),
            Err(DecodeError::BadMagic)
        );
    }

    /// A partial drain writes whole records only and keeps the rest in the ring.
    #[test]
    fn drain_writes_whole_records_only() {
        let mut log = CommandLog::new();
        for k in 0..4 {
            log.push(record(k, Reason::Law));
        }
        let mut buf = [0u8; HEADER_LEN + 2 * RECORD_LEN + 10];
        assert_eq!(
            log.drain_into(&Config::default(), &mut buf),
            Ok(HEADER_LEN + 2 * RECORD_LEN)
        );
        assert_eq!(log.len(), 2);
        assert_eq!(
            log.drain_into(&Config::default(), &mut [0u8; 10]),
            Err(EncodeError)
        );
    }
}
