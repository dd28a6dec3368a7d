use super::{fault_names, mode_name};
use std::ops::Range;
use tether_controller::Faults;
use tether_controller::log::field::{header as h, record as r};

/// How a field's bytes read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Raw bytes, printed in hex.
    Bytes,
    /// ASCII, zero padded.
    Text,
    /// Unsigned little-endian integer.
    Unsigned,
    /// `f32`, printed at its own precision.
    F32,
    /// `f64`.
    F64,
    /// A mode code, printed with its name.
    Mode,
    /// A command direction code.
    Command,
    /// Fault bits, printed with their names.
    Faults,
}

/// A field: its name, bytes and kind.
pub type Field = (&'static str, Range<usize>, Kind);

fn one(at: usize) -> Range<usize> {
    at..at + 1
}

/// Every byte of the header, by field (the CRC included).
pub fn header_fields() -> [Field; 17] {
    [
        ("magic", h::MAGIC, Kind::Text),
        ("version", h::VERSION, Kind::Unsigned),
        ("record_len", h::RECORD_LEN, Kind::Unsigned),
        ("build_id", h::BUILD_ID, Kind::Text),
        ("lambda1", h::LAMBDA1, Kind::F32),
        ("tether_min_m", h::TETHER_MIN, Kind::F32),
        ("tether_max_m", h::TETHER_MAX, Kind::F32),
        ("winch_rate_max_m_s", h::WINCH_RATE_MAX, Kind::F32),
        ("winch_accel_max_m_s2", h::WINCH_ACCEL_MAX, Kind::F32),
        ("tick_period_us", h::TICK_PERIOD, Kind::Unsigned),
        ("mu_m3_s2", h::MU, Kind::F64),
        ("body_radius_m", h::BODY_RADIUS, Kind::F32),
        ("perigee_floor_altitude_m", h::PERIGEE_FLOOR, Kind::F32),
        ("spin_rate_max_rad_s", h::SPIN_RATE_MAX, Kind::F32),
        ("tension_max_n", h::TENSION_MAX, Kind::F32),
        ("dropped_before", h::DROPPED_BEFORE, Kind::Unsigned),
        ("crc", h::CRC, Kind::Bytes),
    ]
}

/// Every byte of a record, by field (sync word, reserved bytes and CRC included).
pub fn record_fields() -> [Field; 14] {
    [
        ("sync", r::SYNC, Kind::Text),
        ("tick", r::TICK, Kind::Unsigned),
        ("sequence", r::SEQUENCE, Kind::Unsigned),
        ("mode", one(r::MODE), Kind::Mode),
        ("command", one(r::COMMAND), Kind::Command),
        ("reason", r::REASON, Kind::Bytes),
        ("faults", r::FAULTS, Kind::Faults),
        ("reserved", r::RESERVED, Kind::Bytes),
        ("rate_m_s", r::RATE, Kind::F32),
        ("step_m_s", r::STEP, Kind::F32),
        ("alpha_rad", r::ALPHA, Kind::F32),
        ("f_rad", r::ANOMALY, Kind::F32),
        ("length_m", r::LENGTH, Kind::F32),
        ("crc", r::CRC, Kind::Bytes),
    ]
}

/// A field's bytes as its value reads (`-12.5`, `4 (raise-apsides)`, `1 (stale-alpha)`,
/// `0x00 0x01`).
pub fn value(kind: Kind, bytes: &[u8]) -> String {
    let mut wide = [0u8; 8];
    if let Some(dst) = wide.get_mut(..bytes.len()) {
        dst.copy_from_slice(bytes);
    }
    let n = u64::from_le_bytes(wide);
    match kind {
        Kind::Bytes => bytes
            .iter()
            .map(|b| format!("0x{b:02x}"))
            .collect::<Vec<_>>()
            .join(" "),
        Kind::Text => format!(
            "{:?}",
            String::from_utf8_lossy(bytes).trim_end_matches('\0')
        ),
        Kind::Unsigned => n.to_string(),
        Kind::F32 => format!("{}", f32::from_bits(n as u32)),
        Kind::F64 => format!("{}", f64::from_bits(n)),
        Kind::Mode => format!("{n} ({})", mode_name(n as u8)),
        Kind::Command => {
            let name = ["hold", "deploy", "retrieve"]
                .get(n as usize)
                .copied()
                .unwrap_or("unknown");
            format!("{n} ({name})")
        }
        Kind::Faults => format!("{n} ({})", fault_names(Faults(n as u16))),
    }
}
