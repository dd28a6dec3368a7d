//! What the controller must not forget across a reset: a checksummed, versioned snapshot.
//!
//! Summary: [`Controller::save`] writes, after a step, everything resuming needs into at
//! most [`SNAPSHOT_MAX_LEN`] bytes; [`Controller::restore`] reads them back after a
//! reset, checks them and tells what it found ([`Restored`]). The controller stays
//! sans-IO: where the bytes live (NOR flash through `embedded-storage`, see
//! `flash.rs` with the `flash` feature) is the caller's business, and neither
//! call is on the path of [`Controller::step`].
//!
//! Saved: the mode with its maneuver and target; the orbit with its receipt tick (so its
//! age keeps counting on the tick clock); the α tracker (phase, rate, measurements, last
//! measurement tick) and the encoder tracker (last reading and its tick); the fault bits
//! of the last step; the length the winch limiter acted on; the command log's ring,
//! next sequence number and dropped count, and the rate it last commanded. The winch
//! drive is taken to brake the reel at `winch_accel_max_m_s2` while the computer is off
//! (what a drive told to stop does), so a restored limiter starts from the saved rate
//! brought toward zero by a·Δt for each tick of the outage (from rest when the age is
//! unknown: a clock that went back, another configuration, a damaged snapshot); the
//! limiter's history of rates and the stall monitor start empty, and the averaging cache
//! is recomputed. Not saved: an orbit update still being converted (`kepler/staged.rs`,
//! at most `FIX_STAGES` ticks). The snapshot holds decided state only; that update has no
//! verdict in the log, the restored controller flies the saved orbit (the orbit in use
//! before it, as it would have until the verdict), and the ground, which sees a verdict
//! for every update it sends, sends it again (test `update_in_conversion_at_save_is_dropped`).
//!
//! Fresh or stale, against the tick clock and the configuration: a snapshot saved at
//! tick s and restored for a first step at tick n is fresh when s ≤ n < s +
//! `alpha_timeout_ticks` and it was saved under the same configuration (a CRC-32 over
//! every field of [`Config`](crate::config::Config)). Within that window the α tracker
//! coasts over the gap (its phase is advanced by α̇ over the missed ticks; the winch was
//! stopped, so α̇ did not change) and every law input is as old as it would be after as
//! many ticks of sensor silence. Outcomes:
//! - fresh: [`Restored::Resumed`], the state as saved, the maneuver flies on;
//! - stale in time: [`Restored::Stale`], the state as saved but a maneuver goes to hold,
//!   logged as `Stop(StaleSnapshot)` (safe and idle stay);
//! - saved under another configuration: [`Restored::Stale`], only the log ring and its
//!   counters are kept (records do not depend on the configuration) and the winch length;
//!   the mode is hold (safe stays safe), logged as `Stop(StaleSnapshot)`;
//! - unreadable: [`Restored::Damaged`], a new controller in hold at the caller's length,
//!   logged as `Stop(DamagedSnapshot)`.
//!
//! Layout (little-endian), version [`SNAPSHOT_VERSION`]: magic `TTSN`, version u16,
//! total length u16, configuration CRC u32, saved tick u64; mode code u8 and maneuver
//! parameter f32 (0 without one); faults u16; winch length f32 and rate f32; encoder tracker length
//! f32, rate f32, last tick (flag u8, u64); α tracker phase u32, rate f32, measurements
//! u8, last tick (flag u8, u64); orbit (flag u8, receipt tick u64, a, e, ω, n f32, epoch
//! u64, phase at epoch u64, phase per tick u64, √(1+e), √(1−e), ḟ scale, ḟ max f32;
//! zeros without an orbit); log next sequence u32, dropped u32, record count u8, the
//! records (`log` layout, each with its own CRC); CRC-32 of everything before it.

use crate::config::{Config, Field, SafeReaction, ValidConfig};
use crate::estimator::{SpinTracker, TetherTracker};
use crate::fmt::info;
use crate::kepler::{ECCENTRICITY_MAX, Orbit};
use crate::log::{CRC32, CommandLog, DecodeError, LOG_CAPACITY, RECORD_LEN, Reason, Record};
use crate::maneuver::Maneuver;
use crate::mode::{Mode, ModeKind, StopReason};
use crate::output::WinchCommand;
use crate::safety::Faults;
use crate::time::Tick;
use crate::winch::WinchLimiter;

use super::Controller;

/// Version of the snapshot layout (module doc); a snapshot of another version is
/// [`Restored::Damaged`] with [`DecodeError::UnsupportedVersion`].
pub const SNAPSHOT_VERSION: u16 = 1;

const MAGIC: [u8; 4] = *b"TTSN";
/// Bytes before the log records.
const FIXED_LEN: usize = 20 + 5 + 2 + 8 + 17 + 18 + 65 + 9;
/// Bytes of the largest snapshot: a full log ring.
pub const SNAPSHOT_MAX_LEN: usize = FIXED_LEN + LOG_CAPACITY * RECORD_LEN + 4;

/// The snapshot does not fit the buffer given to [`Controller::save`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SaveError {
    /// Bytes the snapshot needs.
    pub needed: usize,
}

impl core::fmt::Display for SaveError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "the snapshot needs {} bytes", self.needed)
    }
}

impl core::error::Error for SaveError {}

/// Why a valid snapshot is not resumed from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Staleness {
    /// The first tick after the reset is before the saved one: the clock went back.
    ClockBack,
    /// `age_ticks` ≥ `alpha_timeout_ticks` passed since the save.
    TooOld {
        /// Ticks from the save to the first step after the reset.
        age_ticks: u64,
    },
    /// Saved under another configuration.
    OtherConfig,
}

/// What [`Controller::restore`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Restored {
    /// Fresh: the controller continues where it stopped.
    Resumed {
        /// Ticks from the save to the first step after the reset.
        age_ticks: u64,
    },
    /// Valid but stale: no maneuver is resumed (logged `Stop(StaleSnapshot)`).
    Stale(Staleness),
    /// Unreadable: a new controller in hold (logged `Stop(DamagedSnapshot)`).
    Damaged(DecodeError),
}

/// CRC-32 of a configuration: every numeric field's `f64` value in [`Field::ALL`] order,
/// then the safe reaction.
fn config_crc(c: &Config) -> u32 {
    let mut digest = CRC32.digest();
    for field in Field::ALL {
        digest.update(&c.value(field).to_le_bytes());
    }
    digest.update(&[match c.safe_reaction {
        SafeReaction::HoldLength => 0,
        SafeReaction::DeployToMax => 1,
    }]);
    digest.finalize()
}

/// The parameter a maneuver carries (0 for none).
fn parameter(mode: &Mode) -> f32 {
    match *mode {
        Mode::Maneuver(
            Maneuver::SpinUp { target_rate_rad_s } | Maneuver::SpinDown { target_rate_rad_s },
        ) => target_rate_rad_s,
        Mode::Maneuver(Maneuver::KeepForce { force_m_s2 }) => force_m_s2,
        Mode::Maneuver(Maneuver::Freeze { amplitude_m_s2 }) => amplitude_m_s2,
        Mode::Maneuver(Maneuver::ReelTo { length_m }) => length_m,
        Mode::Maneuver(
            Maneuver::RaiseApsides
            | Maneuver::LowerApsides
            | Maneuver::AdvancePerigee
            | Maneuver::RegressPerigee,
        )
        | Mode::Idle
        | Mode::Hold
        | Mode::Safe => 0.0,
    }
}

/// The mode of a code and parameter, `None` unless a writer produces them.
fn mode_from(code: u8, p: f32) -> Option<Mode> {
    let mode = match ModeKind::from_code(code)? {
        ModeKind::Idle => Mode::Idle,
        ModeKind::Hold => Mode::Hold,
        ModeKind::Safe => Mode::Safe,
        ModeKind::SpinUp => Mode::Maneuver(Maneuver::SpinUp {
            target_rate_rad_s: p,
        }),
        ModeKind::SpinDown => Mode::Maneuver(Maneuver::SpinDown {
            target_rate_rad_s: p,
        }),
        ModeKind::RaiseApsides => Mode::Maneuver(Maneuver::RaiseApsides),
        ModeKind::LowerApsides => Mode::Maneuver(Maneuver::LowerApsides),
        ModeKind::AdvancePerigee => Mode::Maneuver(Maneuver::AdvancePerigee),
        ModeKind::RegressPerigee => Mode::Maneuver(Maneuver::RegressPerigee),
        ModeKind::KeepForce => Mode::Maneuver(Maneuver::KeepForce { force_m_s2: p }),
        ModeKind::Freeze => Mode::Maneuver(Maneuver::Freeze { amplitude_m_s2: p }),
        ModeKind::ReelTo => Mode::Maneuver(Maneuver::ReelTo { length_m: p }),
    };
    (p.is_finite() && (parameter(&mode).to_bits() == p.to_bits())).then_some(mode)
}

/// Appends little-endian values to a buffer; remembers when one did not fit.
struct Writer<'a> {
    out: &'a mut [u8],
    at: usize,
    overflow: bool,
}

impl Writer<'_> {
    fn bytes(&mut self, b: &[u8]) {
        match self.out.get_mut(self.at..self.at + b.len()) {
            Some(dst) => dst.copy_from_slice(b),
            None => self.overflow = true,
        }
        self.at += b.len();
    }

    fn u8(&mut self, x: u8) {
        self.bytes(&[x]);
    }

    fn u16(&mut self, x: u16) {
        self.bytes(&x.to_le_bytes());
    }

    fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }

    fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }

    fn f32(&mut self, x: f32) {
        self.bytes(&x.to_le_bytes());
    }

    fn tick(&mut self, t: Option<Tick>) {
        self.u8(u8::from(t.is_some()));
        self.u64(t.map_or(0, Tick::count));
    }
}

/// Reads little-endian values; `None` past the end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        let src = self.bytes.get(self.at..self.at + N)?;
        self.at += N;
        let mut out = [0u8; N];
        out.copy_from_slice(src);
        Some(out)
    }

    fn u8(&mut self) -> Option<u8> {
        self.array::<1>().map(|[b]| b)
    }

    fn u16(&mut self) -> Option<u16> {
        self.array().map(u16::from_le_bytes)
    }

    fn u32(&mut self) -> Option<u32> {
        self.array().map(u32::from_le_bytes)
    }

    fn u64(&mut self) -> Option<u64> {
        self.array().map(u64::from_le_bytes)
    }

    /// A finite `f32`; `Err(BadField)` for NaN or ∞.
    fn f32(&mut self) -> Result<f32, DecodeError> {
        let x = self
            .array()
            .map(f32::from_le_bytes)
            .ok_or(DecodeError::Truncated)?;
        x.is_finite().then_some(x).ok_or(DecodeError::BadField)
    }

    fn tick(&mut self) -> Result<Option<Tick>, DecodeError> {
        let (flag, count) = (self.u8(), self.u64());
        match (flag, count) {
            (Some(0), Some(0)) => Ok(None),
            (Some(1), Some(c)) => Ok(Some(Tick::new(c))),
            (Some(_), Some(_)) => Err(DecodeError::BadField),
            _ => Err(DecodeError::Truncated),
        }
    }
}

/// Everything a snapshot holds but its log records, decoded and checked: the records
/// are decoded straight into the restoring controller's ring (a second 3 KB ring here
/// would pass through the stack of a target's restore: BENCHMARKS.md, firmware stack).
struct Saved<'a> {
    config_crc: u32,
    saved_at: Tick,
    mode: Mode,
    faults: Faults,
    winch_length_m: f32,
    winch_rate_m_s: f32,
    tether: (f32, f32, Option<Tick>),
    spin: SpinTracker,
    orbit: Option<(Orbit, Tick)>,
    next_sequence: u32,
    dropped: u32,
    /// The records, `RECORD_LEN` bytes each (their count checked against the length).
    records: &'a [u8],
}

fn orbit_from(r: &mut Reader<'_>) -> Result<Option<(Orbit, Tick)>, DecodeError> {
    let t = DecodeError::Truncated;
    let present = r.u8().ok_or(t)?;
    let received = r.u64().ok_or(t)?;
    let (a, e, w, n) = (r.f32()?, r.f32()?, r.f32()?, r.f32()?);
    let epoch = r.u64().ok_or(t)?;
    let (phase_at_epoch, phase_per_tick) = (r.u64().ok_or(t)?, r.u64().ok_or(t)?);
    let (plus, minus, scale, max) = (r.f32()?, r.f32()?, r.f32()?, r.f32()?);
    let orbit = Orbit {
        semi_major_axis_m: a,
        eccentricity: e,
        argument_of_perigee_rad: w,
        mean_motion_rad_s: n,
        epoch: Tick::new(epoch),
        phase_at_epoch,
        phase_per_tick,
        sqrt_one_plus_e: plus,
        sqrt_one_minus_e: minus,
        rate_scale_rad_s: scale,
        max_true_anomaly_rate_rad_s: max,
    };
    let bound = a > 0.0 && (0.0..=ECCENTRICITY_MAX as f32).contains(&e);
    match present {
        0 => Ok(None),
        1 if bound => Ok(Some((orbit, Tick::new(received)))),
        _ => Err(DecodeError::BadField),
    }
}

fn decode(bytes: &[u8]) -> Result<Saved<'_>, DecodeError> {
    let t = DecodeError::Truncated;
    let mut r = Reader { bytes, at: 0 };
    if r.array::<4>().ok_or(t)? != MAGIC {
        return Err(DecodeError::BadMagic);
    }
    if r.u16().ok_or(t)? != SNAPSHOT_VERSION {
        return Err(DecodeError::UnsupportedVersion);
    }
    let len = usize::from(r.u16().ok_or(t)?);
    let body = bytes.get(..len.checked_sub(4).ok_or(t)?).ok_or(t)?;
    let crc = bytes.get(body.len()..len).ok_or(t)?;
    if CRC32.checksum(body).to_le_bytes() != crc {
        return Err(DecodeError::BadChecksum);
    }
    let mut r = Reader { bytes: body, at: 8 };
    let config_crc = r.u32().ok_or(t)?;
    let saved_at = Tick::new(r.u64().ok_or(t)?);
    let code = r.u8().ok_or(t)?;
    let p = f32::from_le_bytes(r.array().ok_or(t)?);
    let mode = mode_from(code, p).ok_or(DecodeError::BadField)?;
    let faults = Faults(r.u16().ok_or(t)?);
    if faults.0 & !Faults::DEFINED != 0 {
        return Err(DecodeError::BadField);
    }
    let winch_length_m = r.f32()?;
    let winch_rate_m_s = r.f32()?;
    let tether = (r.f32()?, r.f32()?, r.tick()?);
    let spin = SpinTracker {
        phase: r.u32().ok_or(t)?,
        rate_rad_s: r.f32()?,
        measurements: r.u8().ok_or(t)?,
        last_seen: r.tick()?,
    };
    let orbit = orbit_from(&mut r)?;
    let next_sequence = r.u32().ok_or(t)?;
    let dropped = r.u32().ok_or(t)?;
    let count = usize::from(r.u8().ok_or(t)?);
    if count > LOG_CAPACITY || r.at + count * RECORD_LEN != body.len() {
        return Err(DecodeError::BadField);
    }
    Ok(Saved {
        config_crc,
        saved_at,
        mode,
        faults,
        winch_length_m,
        winch_rate_m_s,
        tether,
        spin,
        orbit,
        next_sequence,
        dropped,
        records: body.get(r.at..).ok_or(t)?,
    })
}

/// Decodes `saved`'s records into `log`, which is empty, with its counters; on a record
/// that does not decode, `log` is left empty and the error returned.
fn log_into(log: &mut CommandLog, saved: &Saved<'_>) -> Result<(), DecodeError> {
    for bytes in saved.records.chunks_exact(RECORD_LEN) {
        let pushed = Record::decode(bytes).and_then(|record| {
            log.ring
                .push_back(record)
                .map_err(|_| DecodeError::BadField)
        });
        if let Err(e) = pushed {
            log.ring.clear();
            return Err(e);
        }
    }
    log.next_sequence = saved.next_sequence;
    log.dropped = saved.dropped;
    Ok(())
}

/// The α tracker brought over `ticks` ticks of coasting (no measurement, no length
/// change): the phase advances by α̇·Δt a tick, as `SpinTracker::update` predicts.
fn coast(spin: &mut SpinTracker, ticks: u64, cfg: &ValidConfig) {
    let turns =
        f64::from(spin.rate_rad_s) * (f64::from(cfg.config().tick_period_us) * 1e-6) * ticks as f64
            / core::f64::consts::TAU;
    let fraction = turns - libm::floor(turns);
    // `as` saturates; fraction < 1, so at most 2³² − 1 units.
    let units = (fraction * 4_294_967_296.0) as u64 as u32;
    spin.phase = spin.phase.wrapping_add(units);
}

impl Controller {
    /// Writes the snapshot of the controller after the step of tick `now` into `out`
    /// (layout in the module doc) and returns its length, at most [`SNAPSHOT_MAX_LEN`].
    ///
    /// # Errors
    /// [`SaveError`] when `out` is shorter than the snapshot.
    pub fn save(&self, now: Tick, out: &mut [u8]) -> Result<usize, SaveError> {
        let mut w = Writer {
            out,
            at: 0,
            overflow: false,
        };
        let count = self.log.ring.len();
        let len = FIXED_LEN + count * RECORD_LEN + 4;
        w.bytes(&MAGIC);
        w.u16(SNAPSHOT_VERSION);
        // At most SNAPSHOT_MAX_LEN (3 476) bytes: fits.
        w.u16(len as u16);
        w.u32(config_crc(self.cfg.config()));
        w.u64(now.count());
        w.u8(self.mode.code());
        w.f32(parameter(&self.mode));
        w.u16(self.faults.0);
        w.f32(self.winch.length_m());
        w.f32(self.winch.rate_m_s());
        w.f32(self.tether.length_m);
        w.f32(self.tether.rate_m_s);
        w.tick(self.tether.last_seen);
        w.u32(self.spin.phase);
        w.f32(self.spin.rate_rad_s);
        w.u8(self.spin.measurements);
        w.tick(self.spin.last_seen);
        self.write_orbit(&mut w);
        w.u32(self.log.next_sequence);
        w.u32(self.log.dropped);
        w.u8(count as u8);
        for record in self.log.ring.iter() {
            w.bytes(&record.encode());
        }
        let crc = CRC32.checksum(w.out.get(..w.at).unwrap_or(&[]));
        w.u32(crc);
        if w.overflow {
            return Err(SaveError { needed: len });
        }
        Ok(w.at)
    }

    fn write_orbit(&self, w: &mut Writer<'_>) {
        let (orbit, received) = match self.orbit {
            Some((o, at)) => (o, Some(at)),
            None => (Orbit::ZERO, None),
        };
        w.tick(received);
        let o = orbit;
        for x in [
            o.semi_major_axis_m,
            o.eccentricity,
            o.argument_of_perigee_rad,
        ] {
            w.f32(x);
        }
        w.f32(o.mean_motion_rad_s);
        w.u64(o.epoch.count());
        w.u64(o.phase_at_epoch);
        w.u64(o.phase_per_tick);
        for x in [
            o.sqrt_one_plus_e,
            o.sqrt_one_minus_e,
            o.rate_scale_rad_s,
            o.max_true_anomaly_rate_rad_s,
        ] {
            w.f32(x);
        }
    }

    /// The controller after a reset, put into `slot`, from the snapshot `bytes` (as
    /// [`Controller::save`] wrote them, or anything else) for a first step at tick `now`;
    /// `length_m` is the tether length to assume when the snapshot is unreadable (as for
    /// [`Controller::new`]). Never fails: a snapshot that cannot be resumed from gives a
    /// controller that holds, with the reason logged (module doc).
    ///
    /// Into a slot, not returned: the controller (4 KB) is built where it will live,
    /// and its log is decoded into its own ring, so a target's restore passes no copy of
    /// either through its stack (BENCHMARKS.md, firmware stack).
    pub fn restore(
        slot: &mut Option<Self>,
        cfg: &ValidConfig,
        bytes: &[u8],
        now: Tick,
        length_m: f32,
    ) -> Restored {
        slot.insert(Self::built(*cfg, length_m)).resume(bytes, now)
    }

    /// Restores this controller, as [`Controller::new`] built it, from `bytes` (see
    /// [`Controller::restore`]); unreadable bytes leave it as built, in hold.
    fn resume(&mut self, bytes: &[u8], now: Tick) -> Restored {
        let decoded = decode(bytes).and_then(|saved| {
            log_into(&mut self.log, &saved)?;
            Ok(saved)
        });
        let saved = match decoded {
            Ok(s) => s,
            Err(e) => {
                self.mode = Mode::Hold;
                self.held(now, StopReason::DamagedSnapshot);
                return Restored::Damaged(e);
            }
        };
        self.tether = TetherTracker::new(saved.winch_length_m);
        self.winch = WinchLimiter::new(saved.winch_length_m, &self.cfg);
        if saved.config_crc != config_crc(self.cfg.config()) {
            self.mode = held_mode(saved.mode);
            self.held(now, StopReason::StaleSnapshot);
            return Restored::Stale(Staleness::OtherConfig);
        }
        let (length, rate, last_seen) = saved.tether;
        self.tether.length_m = length;
        self.tether.rate_m_s = rate;
        self.tether.last_seen = last_seen;
        self.spin = saved.spin;
        self.orbit = saved.orbit;
        self.faults = saved.faults;
        self.mode = saved.mode;
        let timeout = u64::from(self.cfg.config().alpha_timeout_ticks);
        let outcome = match now.since(saved.saved_at) {
            None => Restored::Stale(Staleness::ClockBack),
            Some(age) if age >= timeout => Restored::Stale(Staleness::TooOld { age_ticks: age }),
            Some(age) => Restored::Resumed { age_ticks: age },
        };
        if let Some(age) = now.since(saved.saved_at) {
            self.braked(saved.winch_rate_m_s, age.saturating_sub(1));
        }
        match outcome {
            Restored::Resumed { age_ticks } => {
                coast(&mut self.spin, age_ticks.saturating_sub(1), &self.cfg);
                info!("restored: resumed after {} ticks", age_ticks);
            }
            Restored::Stale(_) | Restored::Damaged(_) => {
                self.mode = held_mode(saved.mode);
                self.held(now, StopReason::StaleSnapshot);
            }
        }
        outcome
    }

    /// The limiter's rate after `ticks` of braking from `rate_m_s` at the acceleration
    /// limit (module doc), and the last command that rate continues.
    fn braked(&mut self, rate_m_s: f32, ticks: u64) {
        let c = self.cfg.config();
        let loss = c.winch_accel_max_m_s2 * self.cfg.tick_s() * ticks as f32;
        let speed = (rate_m_s.abs() - loss).max(0.0).min(c.winch_rate_max_m_s);
        let rate = if speed > 0.0 {
            speed.copysign(rate_m_s)
        } else {
            0.0
        };
        self.winch.rate_m_s = rate;
        self.last_command = match rate {
            r if r > 0.0 => WinchCommand::Deploy { rate_m_s: r },
            r if r < 0.0 => WinchCommand::Retrieve { rate_m_s: -r },
            _ => WinchCommand::Hold,
        };
    }

    /// Logs why a restored controller holds.
    fn held(&mut self, now: Tick, reason: StopReason) {
        info!("restored: {}", reason.name());
        let orbit = self.orbit.map(|(o, _)| o.state_at(now));
        self.log.push(Record {
            tick: now,
            sequence: 0,
            mode_code: self.mode.code(),
            command: self.last_command,
            step_m_s: self.profile.step_m_s(),
            reason: Reason::Stop(reason),
            faults: self.faults,
            alpha_rad: self.spin.estimate(now, &self.cfg).alpha_rad,
            true_anomaly_rad: orbit.map_or(f32::NAN, |o| o.true_anomaly_rad),
            length_m: self.winch.length_m(),
        });
    }
}

/// The mode a snapshot that is not resumed from leaves: a maneuver holds, safe stays
/// safe (only the ground clears it), idle stays idle.
fn held_mode(saved: Mode) -> Mode {
    match saved {
        Mode::Maneuver(_) | Mode::Hold => Mode::Hold,
        Mode::Idle => Mode::Idle,
        Mode::Safe => Mode::Safe,
    }
}

impl Orbit {
    /// The all-zero orbit a snapshot writes when none is known.
    const ZERO: Self = Self {
        semi_major_axis_m: 0.0,
        eccentricity: 0.0,
        argument_of_perigee_rad: 0.0,
        mean_motion_rad_s: 0.0,
        epoch: Tick::new(0),
        phase_at_epoch: 0,
        phase_per_tick: 0,
        sqrt_one_plus_e: 0.0,
        sqrt_one_minus_e: 0.0,
        rate_scale_rad_s: 0.0,
        max_true_anomaly_rate_rad_s: 0.0,
    };
}

/// The snapshot in NOR flash through `sequential-storage`.
#[cfg(feature = "flash")]
pub mod flash;

#[cfg(test)]
mod tests;
