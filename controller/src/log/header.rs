//! The log header: the configuration snapshot a reader needs.

use super::field::header as field;
use super::{
    BUILD_ID, CRC32, DecodeError, FORMAT_VERSION, HEADER_LEN, MAGIC, RECORD_LEN, f32_at, put, take,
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
        put(&mut b, field::MAGIC, &MAGIC);
        put(&mut b, field::VERSION, &FORMAT_VERSION.to_le_bytes());
        put(
            &mut b,
            field::RECORD_LEN,
            &(RECORD_LEN as u16).to_le_bytes(),
        );
        put(&mut b, field::BUILD_ID, &self.build_id);
        let floats = [
            (field::LAMBDA1, self.lambda1),
            (field::TETHER_MIN, self.tether_min_m),
            (field::TETHER_MAX, self.tether_max_m),
            (field::WINCH_RATE_MAX, self.winch_rate_max_m_s),
            (field::WINCH_ACCEL_MAX, self.winch_accel_max_m_s2),
            (field::BODY_RADIUS, self.body_radius_m),
            (field::PERIGEE_FLOOR, self.perigee_floor_altitude_m),
            (field::SPIN_RATE_MAX, self.spin_rate_max_rad_s),
            (field::TENSION_MAX, self.tension_max_n),
        ];
        for (at, v) in floats {
            put(&mut b, at, &v.to_le_bytes());
        }
        put(
            &mut b,
            field::TICK_PERIOD,
            &self.tick_period_us.to_le_bytes(),
        );
        put(&mut b, field::MU, &self.mu_m3_s2.to_le_bytes());
        put(
            &mut b,
            field::DROPPED_BEFORE,
            &self.dropped_before.to_le_bytes(),
        );
        let crc = CRC32.checksum(b.get(field::CHECKED).unwrap_or(&[]));
        put(&mut b, field::CRC, &crc.to_le_bytes());
        b
    }

    /// Decodes a header from the start of `bytes`.
    ///
    /// # Errors
    /// Any [`DecodeError`].
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let b = bytes.get(..HEADER_LEN).ok_or(DecodeError::Truncated)?;
        if take::<4>(b, field::MAGIC) != MAGIC {
            return Err(DecodeError::BadMagic);
        }
        let version = u16::from_le_bytes(take(b, field::VERSION));
        let record_len = u16::from_le_bytes(take(b, field::RECORD_LEN));
        if version != FORMAT_VERSION || usize::from(record_len) != RECORD_LEN {
            return Err(DecodeError::UnsupportedVersion);
        }
        let crc = u32::from_le_bytes(take(b, field::CRC));
        if CRC32.checksum(b.get(field::CHECKED).unwrap_or(&[])) != crc {
            return Err(DecodeError::BadChecksum);
        }
        Ok(Self {
            build_id: take(b, field::BUILD_ID),
            lambda1: f32_at(b, field::LAMBDA1),
            tether_min_m: f32_at(b, field::TETHER_MIN),
            tether_max_m: f32_at(b, field::TETHER_MAX),
            winch_rate_max_m_s: f32_at(b, field::WINCH_RATE_MAX),
            winch_accel_max_m_s2: f32_at(b, field::WINCH_ACCEL_MAX),
            tick_period_us: u32::from_le_bytes(take(b, field::TICK_PERIOD)),
            mu_m3_s2: f64::from_le_bytes(take(b, field::MU)),
            body_radius_m: f32_at(b, field::BODY_RADIUS),
            perigee_floor_altitude_m: f32_at(b, field::PERIGEE_FLOOR),
            spin_rate_max_rad_s: f32_at(b, field::SPIN_RATE_MAX),
            tension_max_n: f32_at(b, field::TENSION_MAX),
            dropped_before: u32::from_le_bytes(take(b, field::DROPPED_BEFORE)),
        })
    }

    /// The writer's slew per tick a·Δt, m/s, as the controller computes it (the one
    /// non-zero step magnitude a record may carry).
    pub fn accel_step_m_s(&self) -> f32 {
        self.winch_accel_max_m_s2 * (self.tick_period_us as f32 * 1e-6)
    }
}
