//! A run as a ULog file (`run.ulg`), the log format of PX4, so that pyulog (`ulog_info`,
//! `ulog2csv`), PlotJuggler and Flight Review open it.
//!
//! Layout (PX4's ULog file format, version 1, little-endian): a 16-byte header (magic
//! `ULog\x01\x12\x35`, version 1, start time in µs), then the definitions (flag bits,
//! message formats, info, parameters), then the data (subscriptions, data messages,
//! logged strings). Every message is `u16 payload size, u8 type, payload`.
//!
//! What is in it:
//! - `timeseries`: the SIL time series at its sample rate (the columns of
//!   `timeseries.csv`, `f64`, and the mode code);
//! - `winch_command`: every command-log record (tick, sequence, mode, command, rate, the
//!   profile's step per tick, faults, α, f and l acted on);
//! - logged strings: every record that is not a law record (mode changes,
//!   telecommands and their verdicts, stops, over-limit conditions, orbit updates), at
//!   WARNING for refusals and stops and ERROR for safe mode, and the run's outcome;
//! - parameters: the configuration the log header carries;
//! - info: the product, its version, the log's build id, the scenario and the outcome.
//!
//! Timestamps are the simulated time since the start, in µs.

use crate::logbook::{mode_name, reason_name};
use tether_controller::ModeKind;
use tether_controller::log::{Header, Reason, Record, Verdict};

use crate::sil::Row;

const MAGIC: [u8; 7] = [0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35];
const VERSION: u8 = 1;

/// A column: its name and how to read it from a row.
type Column = (&'static str, fn(&Row) -> f64);

/// The columns of `timeseries.csv` in the `timeseries` message, each read from a row.
const SERIES: [Column; 15] = [
    ("rho_m", |r| r.rho_m),
    ("phi_rad", |r| r.phi_rad),
    ("alpha_rad", |r| r.alpha_rad),
    ("spin_rate_rad_s", |r| r.spin_rate_rad_s),
    ("length_m", |r| r.length_m),
    ("length_rate_m_s", |r| r.length_rate_m_s),
    ("a_m", |r| r.a_m),
    ("e", |r| r.e),
    ("omega_rad", |r| r.omega_rad),
    ("f_rad", |r| r.f_rad),
    ("spin_momentum_m2_s", |r| r.spin_momentum_m2_s),
    ("energy_j_kg", |r| r.energy_j_kg),
    ("angular_momentum_m2_s", |r| r.angular_momentum_m2_s),
    ("tension_n", |r| r.tension_n),
    ("command_rate_m_s", |r| r.command_rate_m_s),
];

/// Message ids of the subscriptions.
const TIMESERIES_ID: u16 = 0;
const COMMAND_ID: u16 = 1;

/// Builds a ULog file in memory.
#[derive(Debug, Default)]
struct Writer {
    bytes: Vec<u8>,
}

impl Writer {
    fn new() -> Self {
        let mut bytes = MAGIC.to_vec();
        bytes.push(VERSION);
        bytes.extend_from_slice(&0u64.to_le_bytes());
        let mut w = Self { bytes };
        // Flag bits: no compatibility flags, no incompatible ones, no appended data.
        w.message(b'B', &[0u8; 8 + 8 + 24]);
        w
    }

    fn message(&mut self, kind: u8, payload: &[u8]) {
        let size = u16::try_from(payload.len()).unwrap_or(u16::MAX);
        self.bytes.extend_from_slice(&size.to_le_bytes());
        self.bytes.push(kind);
        self.bytes
            .extend_from_slice(payload.get(..usize::from(size)).unwrap_or(payload));
    }

    fn format(&mut self, definition: &str) {
        self.message(b'F', definition.as_bytes());
    }

    /// An info or parameter message: key `type name`, then the value's bytes.
    fn keyed(&mut self, kind: u8, key: &str, value: &[u8]) {
        let mut payload = vec![u8::try_from(key.len()).unwrap_or(u8::MAX)];
        payload.extend_from_slice(key.as_bytes());
        payload.extend_from_slice(value);
        self.message(kind, &payload);
    }

    fn info(&mut self, name: &str, text: &str) {
        self.keyed(
            b'I',
            &format!("char[{}] {name}", text.len()),
            text.as_bytes(),
        );
    }

    fn param_f32(&mut self, name: &str, value: f32) {
        self.keyed(b'P', &format!("float {name}"), &value.to_le_bytes());
    }

    fn param_i32(&mut self, name: &str, value: i32) {
        self.keyed(b'P', &format!("int32_t {name}"), &value.to_le_bytes());
    }

    fn subscribe(&mut self, id: u16, name: &str) {
        let mut payload = vec![0u8];
        payload.extend_from_slice(&id.to_le_bytes());
        payload.extend_from_slice(name.as_bytes());
        self.message(b'A', &payload);
    }

    fn data(&mut self, id: u16, fields: &[u8]) {
        let mut payload = id.to_le_bytes().to_vec();
        payload.extend_from_slice(fields);
        self.message(b'D', &payload);
    }

    /// A logged string at `level` (syslog: `b'3'` error, `b'4'` warning, `b'6'` info).
    fn logged(&mut self, level: u8, t_us: u64, text: &str) {
        let mut payload = vec![level];
        payload.extend_from_slice(&t_us.to_le_bytes());
        payload.extend_from_slice(text.as_bytes());
        self.message(b'L', &payload);
    }
}

fn micros(t_s: f64) -> u64 {
    (t_s * 1e6).round().max(0.0) as u64
}

/// The mode code of a mode name (the inverse of `ModeKind::name`; 255 if unknown).
fn mode_code(name: &str) -> u8 {
    ModeKind::ALL
        .iter()
        .find(|k| k.name() == name)
        .map_or(u8::MAX, |k| k.code())
}

/// The syslog level of a record's logged string, `None` for a law record (a change of
/// the command's profile).
fn level(reason: &Reason) -> Option<u8> {
    match reason {
        Reason::Law => None,
        Reason::OverLimit(_) => Some(b'3'),
        Reason::Stop(_) | Reason::Telecommand(_, Verdict::Rejected(_)) => Some(b'4'),
        Reason::Telecommand(_, Verdict::Accepted)
        | Reason::TargetReached
        | Reason::OrbitUpdate(_) => Some(b'6'),
    }
}

/// What the file is about.
#[derive(Debug, Clone, Copy)]
pub struct About<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// The run's outcome, in words.
    pub outcome: &'a str,
}

/// A ULog file written as it goes (a command log read in bounded memory): the
/// definitions first, then the data in time order, the outcome last.
#[derive(Debug)]
pub struct Encoder {
    w: Writer,
    last_us: u64,
    tick_s: f64,
    outcome: String,
}

impl Encoder {
    /// The file's definitions (formats, info, parameters, subscriptions) for the command
    /// log's `header` on a clock of `tick_s`.
    pub fn new(about: About<'_>, header: &Header, tick_s: f64) -> Self {
        let mut w = Writer::new();
        let series: String = SERIES.iter().map(|(n, _)| format!("double {n};")).collect();
        w.format(&format!(
            "timeseries:uint64_t timestamp;{series}uint8_t mode_code;"
        ));
        w.format(
            "winch_command:uint64_t timestamp;uint64_t tick;uint32_t sequence;float rate_m_s;\
             float step_m_s;float alpha_rad;float f_rad;float length_m;uint16_t faults;uint8_t mode_code;\
             uint8_t command;",
        );
        w.info("sys_name", "tidal-tether");
        w.info("ver_sw", env!("CARGO_PKG_VERSION"));
        let build = String::from_utf8_lossy(&header.build_id);
        w.info("ver_log_build_id", build.trim_end_matches('\0'));
        w.info("scenario", about.scenario);
        w.info("outcome", about.outcome);
        w.param_f32("LAMBDA1", header.lambda1);
        w.param_f32("TETHER_MIN_M", header.tether_min_m);
        w.param_f32("TETHER_MAX_M", header.tether_max_m);
        w.param_f32("WINCH_RATE_MAX", header.winch_rate_max_m_s);
        w.param_f32("WINCH_ACC_MAX", header.winch_accel_max_m_s2);
        w.param_i32(
            "TICK_US",
            i32::try_from(header.tick_period_us).unwrap_or(i32::MAX),
        );
        w.param_f32("MU_M3_S2", header.mu_m3_s2 as f32);
        w.param_f32("BODY_RADIUS_M", header.body_radius_m);
        w.param_f32("PERIGEE_FLOOR_M", header.perigee_floor_altitude_m);
        w.param_f32("SPIN_MAX_RAD_S", header.spin_rate_max_rad_s);
        w.param_f32("TENSION_MAX_N", header.tension_max_n);
        w.subscribe(TIMESERIES_ID, "timeseries");
        w.subscribe(COMMAND_ID, "winch_command");
        Self {
            w,
            last_us: 0,
            tick_s,
            outcome: about.outcome.to_owned(),
        }
    }

    fn record_us(&self, r: &Record) -> u64 {
        micros(r.tick.count() as f64 * self.tick_s)
    }

    /// Adds a command-log record (and its logged string), at its tick's time.
    pub fn record(&mut self, r: &Record) {
        let t = self.record_us(r);
        self.last_us = self.last_us.max(t);
        emit_record(&mut self.w, Some(r), t);
    }

    fn row(&mut self, r: &Row) {
        let t = micros(r.t_s);
        self.last_us = self.last_us.max(t);
        emit_row(&mut self.w, Some(r), t);
    }

    /// Bytes written and not yet taken.
    pub fn pending(&self) -> usize {
        self.w.bytes.len()
    }

    /// The bytes written since the last call (to write them out as they come).
    pub fn take(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.w.bytes)
    }

    /// The outcome as the last logged string, and the bytes not yet taken.
    pub fn finish(mut self) -> Vec<u8> {
        let text = format!("outcome: {}", self.outcome);
        self.w.logged(b'6', self.last_us, &text);
        self.w.bytes
    }
}

/// The ULog bytes of a run: its sampled `rows` (may be empty: a command log alone), the
/// command log's `header` and `records`, on a clock of `tick_s`.
pub fn encode(
    about: About<'_>,
    header: &Header,
    records: &[Record],
    rows: &[Row],
    tick_s: f64,
) -> Vec<u8> {
    let mut e = Encoder::new(about, header, tick_s);
    // Data in time order: rows and records merged by timestamp (records first at a tie:
    // the decision, then the state sampled at that tick).
    let (mut rows, mut records) = (rows.iter().peekable(), records.iter().peekable());
    loop {
        let row_t = rows.peek().map(|r| micros(r.t_s));
        let record_t = records.peek().map(|r| e.record_us(r));
        match (row_t, record_t) {
            (None, None) => break,
            (Some(t), Some(u)) if t < u => rows.next().into_iter().for_each(|r| e.row(r)),
            (Some(_), None) => rows.next().into_iter().for_each(|r| e.row(r)),
            (_, Some(_)) => records.next().into_iter().for_each(|r| e.record(r)),
        }
    }
    e.finish()
}

fn emit_row(w: &mut Writer, row: Option<&Row>, t_us: u64) {
    let Some(r) = row else { return };
    let mut fields = t_us.to_le_bytes().to_vec();
    for (_, get) in SERIES {
        fields.extend_from_slice(&get(r).to_le_bytes());
    }
    fields.push(mode_code(&r.mode));
    w.data(TIMESERIES_ID, &fields);
}

fn emit_record(w: &mut Writer, record: Option<&Record>, t_us: u64) {
    let Some(r) = record else { return };
    let mut fields = t_us.to_le_bytes().to_vec();
    fields.extend_from_slice(&r.tick.count().to_le_bytes());
    fields.extend_from_slice(&r.sequence.to_le_bytes());
    for x in [
        r.command.signed_rate_m_s(),
        r.step_m_s,
        r.alpha_rad,
        r.true_anomaly_rad,
        r.length_m,
    ] {
        fields.extend_from_slice(&x.to_le_bytes());
    }
    fields.extend_from_slice(&r.faults.0.to_le_bytes());
    fields.push(r.mode_code);
    fields.push(r.command.code());
    w.data(COMMAND_ID, &fields);
    if let Some(level) = level(&r.reason) {
        let text = format!(
            "tick {}: mode {}: {}",
            r.tick.count(),
            mode_name(r.mode_code),
            reason_name(&r.reason)
        );
        w.logged(level, t_us, &text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every message is `size, type, payload` with the size of the payload: walking the
    /// file from the header lands exactly on its end.
    #[test]
    fn messages_are_framed_to_the_end() {
        let header = Header::new(&tether_controller::Config::default(), 0);
        let bytes = encode(
            About {
                scenario: "s",
                outcome: "nominal",
            },
            &header,
            &[],
            &[],
            0.1,
        );
        assert_eq!(&bytes[..7], &MAGIC);
        let mut at = 16;
        let mut kinds = Vec::new();
        while at < bytes.len() {
            let size = usize::from(u16::from_le_bytes([bytes[at], bytes[at + 1]]));
            kinds.push(bytes[at + 2]);
            at += 3 + size;
        }
        assert_eq!(at, bytes.len());
        assert_eq!(kinds.first(), Some(&b'B'), "flag bits first");
        assert_eq!(kinds.iter().filter(|&&k| k == b'P').count(), 11);
    }
}
