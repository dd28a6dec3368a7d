//! Byte ranges of the header's and the record's fields: one named range per field, the
//! one place the layout of the module doc is written in code (as the link's frame does).

use core::ops::Range;

/// Header fields ([`HEADER_LEN`](crate::log::HEADER_LEN) bytes).
pub mod header {
    use super::Range;

    /// Magic `b"TTLG"`.
    pub const MAGIC: Range<usize> = 0..4;
    /// Format version (u16).
    pub const VERSION: Range<usize> = 4..6;
    /// Record length (u16).
    pub const RECORD_LEN: Range<usize> = 6..8;
    /// Build id (ASCII, zero padded).
    pub const BUILD_ID: Range<usize> = 8..16;
    /// λ₁ (f32).
    pub const LAMBDA1: Range<usize> = 16..20;
    /// l_min, m (f32).
    pub const TETHER_MIN: Range<usize> = 20..24;
    /// l_max, m (f32).
    pub const TETHER_MAX: Range<usize> = 24..28;
    /// Winch rate limit, m/s (f32).
    pub const WINCH_RATE_MAX: Range<usize> = 28..32;
    /// Winch acceleration limit, m/s² (f32).
    pub const WINCH_ACCEL_MAX: Range<usize> = 32..36;
    /// Tick period, µs (u32).
    pub const TICK_PERIOD: Range<usize> = 36..40;
    /// μ, m³/s² (f64).
    pub const MU: Range<usize> = 40..48;
    /// Body radius, m (f32).
    pub const BODY_RADIUS: Range<usize> = 48..52;
    /// Perigee floor altitude, m (f32).
    pub const PERIGEE_FLOOR: Range<usize> = 52..56;
    /// Spin rate limit, rad/s (f32).
    pub const SPIN_RATE_MAX: Range<usize> = 56..60;
    /// Tension limit, N (f32).
    pub const TENSION_MAX: Range<usize> = 60..64;
    /// Records the ring dropped before the first record that follows (u32).
    pub const DROPPED_BEFORE: Range<usize> = 64..68;
    /// The bytes the CRC covers.
    pub const CHECKED: Range<usize> = 0..68;
    /// CRC-32/ISO-HDLC of [`CHECKED`].
    pub const CRC: Range<usize> = 68..72;
}

/// Record fields ([`RECORD_LEN`](crate::log::RECORD_LEN) bytes).
pub mod record {
    use super::Range;

    /// Sync word [`SYNC`](crate::log::SYNC): where a reader finds the next record after
    /// damage.
    pub const SYNC: Range<usize> = 0..4;
    /// Tick (u64).
    pub const TICK: Range<usize> = 4..12;
    /// Sequence number (u32).
    pub const SEQUENCE: Range<usize> = 12..16;
    /// Mode code (u8).
    pub const MODE: usize = 16;
    /// Command direction (u8).
    pub const COMMAND: usize = 17;
    /// Reason: kind, code, verdict, rejection, detail, maneuver (6 × u8).
    pub const REASON: Range<usize> = 18..24;
    /// Active faults (u16).
    pub const FAULTS: Range<usize> = 24..26;
    /// Reserved, zero.
    pub const RESERVED: Range<usize> = 26..28;
    /// Commanded rate, m/s, signed (f32).
    pub const RATE: Range<usize> = 28..32;
    /// Per-tick change of the rate until the next law record, m/s (f32).
    pub const STEP: Range<usize> = 32..36;
    /// α acted on, rad (f32).
    pub const ALPHA: Range<usize> = 36..40;
    /// f acted on, rad (f32).
    pub const ANOMALY: Range<usize> = 40..44;
    /// l acted on, m (f32).
    pub const LENGTH: Range<usize> = 44..48;
    /// The bytes the CRC covers.
    pub const CHECKED: Range<usize> = 0..48;
    /// CRC-32/ISO-HDLC of [`CHECKED`].
    pub const CRC: Range<usize> = 48..52;
}
