//! The log header (configuration snapshot) and the reader that stops at damage.

use super::{
    BUILD_ID, CRC32, DecodeError, FORMAT_VERSION, HEADER_LEN, MAGIC, RECORD_LEN, Record, f32_at,
    put, take,
};
use crate::config::Config;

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
