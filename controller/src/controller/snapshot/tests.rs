//! Snapshot tests: a reset mid-maneuver resumes and finishes, a stale or damaged snapshot
//! holds with its reason logged, the log survives.

use super::*;
use crate::config::Config;
use crate::input::{Elements, Inputs, OrbitUpdate, Reading, Telecommand, TetherReading};
use crate::log::CommandLog;
use proptest::prelude::*;
use std::vec::Vec;

/// [`Controller::restore`] into an empty slot: the controller and what it found.
fn restore(cfg: ValidConfig, bytes: &[u8], now: Tick, length_m: f32) -> (Controller, Restored) {
    let mut slot = None;
    let restored = Controller::restore(&mut slot, &cfg, bytes, now, length_m);
    (slot.expect("restore fills the slot"), restored)
}

/// A plant around the controller: a 7000 km orbit (e = 0.01) uplinked at tick 0, a spin
/// of 0.5 rad/s measured every tick, a winch that follows the commands with an encoder
/// reading the true length, a tension of 100 N.
struct Plant {
    tick: u64,
    length_m: f32,
    rate_m_s: f32,
    alpha_rad: f64,
    /// Spin α̇·Δt, rad a tick.
    spin_per_tick: f64,
}

impl Plant {
    fn new() -> Self {
        Self {
            tick: 0,
            length_m: 7_000.0,
            rate_m_s: 0.0,
            alpha_rad: 0.0,
            spin_per_tick: 0.05,
        }
    }

    fn inputs(&self, telecommand: Option<Telecommand>) -> Inputs {
        Inputs {
            alpha_rad: Some(Reading {
                value: self.alpha_rad as f32,
                age_ticks: 0,
            }),
            tether: Some(Reading {
                value: TetherReading {
                    length_m: self.length_m,
                    rate_m_s: self.rate_m_s,
                },
                age_ticks: 0,
            }),
            tension_n: Some(Reading {
                value: 100.0,
                age_ticks: 0,
            }),
            orbit: (self.tick == 0).then_some(OrbitUpdate::Elements(Elements {
                semi_major_axis_m: 7.0e6,
                eccentricity: 0.01,
                argument_of_perigee_rad: 0.0,
                mean_anomaly_rad: 0.2,
                epoch: Tick::new(0),
            })),
            telecommand,
        }
    }

    /// One step of `ctl` and a tick of the plant.
    fn step(&mut self, ctl: &mut Controller, telecommand: Option<Telecommand>) -> Output {
        let out = ctl.step(Tick::new(self.tick), &self.inputs(telecommand));
        self.rate_m_s = out.command.signed_rate_m_s();
        self.pass(1);
        out
    }

    /// `ticks` of outage: the drive brakes the reel by `step_m_s` a tick (a·Δt).
    fn brake(&mut self, ticks: u64, step_m_s: f32) {
        for _ in 0..ticks {
            self.rate_m_s = self.rate_m_s.signum() * (self.rate_m_s.abs() - step_m_s).max(0.0);
            self.pass(1);
        }
    }

    /// `ticks` of time with the winch at its rate.
    fn pass(&mut self, ticks: u64) {
        for _ in 0..ticks {
            self.length_m += self.rate_m_s * 0.1;
            self.alpha_rad =
                (self.alpha_rad + self.spin_per_tick).rem_euclid(core::f64::consts::TAU);
            self.tick += 1;
        }
    }
}

use crate::output::Output;

fn cfg() -> ValidConfig {
    Config::default().validate().unwrap()
}

const REEL: Telecommand = Telecommand::Engage(Maneuver::ReelTo { length_m: 9_000.0 });

/// A controller reeling from 7 km to 9 km, `ticks` after the engage at tick 30.
fn mid_maneuver(ticks: u64) -> (Controller, Plant) {
    let mut ctl = Controller::new(cfg(), 7_000.0);
    let mut plant = Plant::new();
    for _ in 0..30 {
        plant.step(&mut ctl, None);
    }
    plant.step(&mut ctl, Some(REEL));
    for _ in 0..ticks {
        plant.step(&mut ctl, None);
    }
    (ctl, plant)
}

fn saved(ctl: &Controller, tick: u64) -> Vec<u8> {
    let mut buf = [0u8; SNAPSHOT_MAX_LEN];
    let n = ctl.save(Tick::new(tick), &mut buf).unwrap();
    buf[..n].to_vec()
}

fn records(log: &mut CommandLog) -> Vec<Record> {
    core::iter::from_fn(|| log.pop()).collect()
}

/// Mid-maneuver power loss: the snapshot of the last step, the reel braked by its drive
/// at a·Δt a tick over 5 ticks of outage, the controller rebuilt from the snapshot. It resumes
/// (same mode, same log), the maneuver finishes at its target (TargetReached logged),
/// and the log's sequence numbers run on without a gap across the reset. Catches a
/// restore that loses the mode, the log, the orbit (the reel-to stops StaleOrbit) or
/// the α tracker (a reset restarts it: nothing uses α here, but `resumed_spin_law`),
/// or that starts the limiter from rest under a braking reel (a 38 m/s rate step: 40 → 2).
#[test]
fn maneuver_reset_resumes_and_finishes() {
    let (ctl, mut plant) = mid_maneuver(100);
    let bytes = saved(&ctl, plant.tick - 1);
    let before: Vec<Record> = ctl.log.ring.iter().copied().collect();
    plant.brake(5, 2.0);
    let (mut back, restored) = restore(cfg(), &bytes, Tick::new(plant.tick), 1.0);
    assert_eq!(restored, Restored::Resumed { age_ticks: 6 });
    assert_eq!(back.mode(), ctl.mode());
    let mut log = records(&mut back.log);
    assert_eq!(log, before);
    let mut finished = None;
    let mut prev = plant.rate_m_s;
    for _ in 0..1_000 {
        let out = plant.step(&mut back, None);
        // The restored limiter takes up the braked reel within a·Δt.
        assert!(
            (plant.rate_m_s - prev).abs() <= 2.0 * 1.01,
            "{prev} -> {}",
            plant.rate_m_s
        );
        prev = plant.rate_m_s;
        if out.mode == Mode::Hold {
            finished = Some(plant.length_m);
            break;
        }
    }
    let length = finished.expect("the reel-to finishes");
    assert!((length - 9_000.0).abs() <= 1.0, "{length}");
    log.extend(records(&mut back.log));
    assert!(log.iter().any(|r| r.reason == Reason::TargetReached));
    for pair in log.windows(2) {
        assert_eq!(pair[1].sequence, pair[0].sequence + 1, "{pair:?}");
    }
}

/// A spin law resumes through a short reset: the α tracker is saved and coasted over
/// the outage, so it is still converged and fresh, and the law flies on the next step
/// rather than stopping `NotConverged` or `StaleAlpha`. Catches a restore that rebuilds
/// the tracker or does not advance its phase (the first residual would then be the
/// outage's rotation and the rate estimate would jump by 2e-3 rad/s; coasted it stays
/// within 1e-5).
#[test]
fn resumed_spin_law() {
    // The spin law's regime (as the controller tests fly it): a fast winch, a 0.5 km
    // swing, 0.05 rad/s.
    let spin_cfg = Config {
        tether_min_m: 4_000.0,
        tether_max_m: 4_500.0,
        winch_rate_max_m_s: 1_000.0,
        winch_accel_max_m_s2: 1_000.0,
        transition_fraction_max: 1.0,
        ..Config::default()
    };
    let cfg = || spin_cfg.validate().unwrap();
    let mut ctl = Controller::new(cfg(), 4_200.0);
    let mut plant = Plant::new();
    plant.length_m = 4_200.0;
    plant.spin_per_tick = 0.005;
    for _ in 0..400 {
        plant.step(&mut ctl, None);
    }
    let spin_up = Telecommand::Engage(Maneuver::SpinUp {
        target_rate_rad_s: 1.0,
    });
    plant.step(&mut ctl, Some(spin_up));
    assert!(
        matches!(ctl.mode(), Mode::Maneuver(Maneuver::SpinUp { .. })),
        "{:?}",
        records(&mut ctl.log.clone())
    );
    let rate = ctl
        .spin
        .estimate(Tick::new(plant.tick - 1), &ctl.cfg)
        .rate_rad_s;
    let bytes = saved(&ctl, plant.tick - 1);
    plant.brake(4, 100.0);
    let (mut back, restored) = restore(cfg(), &bytes, Tick::new(plant.tick), 1.0);
    assert_eq!(restored, Restored::Resumed { age_ticks: 5 });
    let out = plant.step(&mut back, None);
    assert_eq!(out.mode, ctl.mode());
    assert!(
        (out.spin.rate_rad_s - rate).abs() < 1e-5,
        "{} {rate}",
        out.spin.rate_rad_s
    );
    assert!(out.target_length_m.is_some());
}

/// Saved at tick s, restored for tick s + `alpha_timeout_ticks` (20): stale. The
/// maneuver holds, `Stop(StaleSnapshot)` is the newest record, the older records are
/// intact, and the orbit is kept (the record carries its true anomaly). A clock that
/// went back is stale too. Catches a stale snapshot resumed (the maneuver would fly on
/// α extrapolated over 2 s).
#[test]
fn stale_snapshot_holds_with_reason() {
    let (ctl, plant) = mid_maneuver(100);
    let s = plant.tick - 1;
    let bytes = saved(&ctl, s);
    let before: Vec<Record> = ctl.log.ring.iter().copied().collect();
    for (now, staleness) in [
        (s + 20, Staleness::TooOld { age_ticks: 20 }),
        (s - 1, Staleness::ClockBack),
    ] {
        let (mut back, restored) = restore(cfg(), &bytes, Tick::new(now), 1.0);
        assert_eq!(restored, Restored::Stale(staleness));
        assert_eq!(back.mode(), Mode::Hold);
        let log = records(&mut back.log);
        let (last, older) = log.split_last().unwrap();
        assert_eq!(older, &before[..]);
        assert_eq!(last.reason, Reason::Stop(StopReason::StaleSnapshot));
        assert_eq!(last.tick, Tick::new(now));
        assert_eq!(last.sequence, before.last().unwrap().sequence + 1);
        assert!(last.true_anomaly_rad.is_finite());
    }
    let (_, fresh) = restore(cfg(), &bytes, Tick::new(s + 19), 1.0);
    assert_eq!(fresh, Restored::Resumed { age_ticks: 19 });
}

/// A snapshot saved under another configuration is stale: the log is kept, the
/// maneuver is not resumed, and safe mode survives any stale restore.
#[test]
fn other_config_and_safe_mode() {
    let (ctl, plant) = mid_maneuver(50);
    let bytes = saved(&ctl, plant.tick - 1);
    let other = Config {
        tether_max_m: 12_000.0,
        ..Config::default()
    };
    let (back, restored) = restore(
        other.validate().unwrap(),
        &bytes,
        Tick::new(plant.tick),
        1.0,
    );
    assert_eq!(restored, Restored::Stale(Staleness::OtherConfig));
    assert_eq!(back.mode(), Mode::Hold);
    assert_eq!(back.log.len(), ctl.log.len() + 1);
    assert!(back.orbit.is_none());
    assert_eq!(back.winch.length_m(), ctl.winch.length_m());
    let mut safe = ctl.clone();
    safe.mode = Mode::Safe;
    let bytes = saved(&safe, plant.tick - 1);
    let (back, _) = restore(cfg(), &bytes, Tick::new(plant.tick + 100), 1.0);
    assert_eq!(back.mode(), Mode::Safe);
}

/// Every truncation and every single-byte change of a snapshot (each byte XOR 0x01,
/// 0x80 and 0xff) is damaged: the controller holds at the caller's length with
/// `Stop(DamagedSnapshot)` as its only record. Catches a missing or partial checksum
/// (a corrupt mode or orbit would be flown).
#[test]
fn damaged_snapshot_holds_with_reason() {
    let (ctl, plant) = mid_maneuver(100);
    let bytes = saved(&ctl, plant.tick - 1);
    let now = Tick::new(plant.tick);
    let check = |b: &[u8]| {
        let (mut back, restored) = restore(cfg(), b, now, 6_500.0);
        assert!(matches!(restored, Restored::Damaged(_)), "{restored:?}");
        assert_eq!(back.mode(), Mode::Hold);
        assert_eq!(back.winch.length_m(), 6_500.0);
        let log = records(&mut back.log);
        assert_eq!(log.len(), 1);
        assert_eq!(log[0].reason, Reason::Stop(StopReason::DamagedSnapshot));
        restored
    };
    for n in 0..bytes.len() {
        check(&bytes[..n]);
    }
    for at in 0..bytes.len() {
        for flip in [0x01, 0x80, 0xff] {
            let mut b = bytes.clone();
            b[at] ^= flip;
            check(&b);
        }
    }
    assert_eq!(check(&[0xff; 64]), Restored::Damaged(DecodeError::BadMagic));
    // Another layout version, checksummed as its writer would: not read.
    let mut b = bytes.clone();
    b[4] = 2;
    let n = b.len() - 4;
    let crc = CRC32.checksum(&b[..n]).to_le_bytes();
    b[n..].copy_from_slice(&crc);
    assert_eq!(
        check(&b),
        Restored::Damaged(DecodeError::UnsupportedVersion)
    );
}

/// A snapshot checksummed as its writer would, whose last log record does not decode
/// (its sync word broken), is damaged, and none of its records reach the new log: the
/// records are decoded straight into the controller's ring, so a restore that kept the
/// ones before the bad one, or the saved sequence counter, would mix two logs.
#[test]
fn snapshot_with_a_bad_record_starts_a_new_log() {
    let (ctl, plant) = mid_maneuver(100);
    assert!(ctl.log.len() >= 2, "{} records", ctl.log.len());
    let mut b = saved(&ctl, plant.tick - 1);
    let n = b.len() - 4;
    b[n - RECORD_LEN] ^= 0xff;
    let crc = CRC32.checksum(&b[..n]).to_le_bytes();
    b[n..].copy_from_slice(&crc);
    let (mut back, restored) = restore(cfg(), &b, Tick::new(plant.tick), 6_500.0);
    assert_eq!(restored, Restored::Damaged(DecodeError::BadSync));
    let log = records(&mut back.log);
    assert_eq!(log.len(), 1);
    assert_eq!(log[0].reason, Reason::Stop(StopReason::DamagedSnapshot));
    assert_eq!(log[0].sequence, 0);
}

/// The largest snapshot (a full log ring) fits [`SNAPSHOT_MAX_LEN`] exactly, and a
/// shorter buffer is refused with the size needed.
#[test]
fn full_ring_fits_the_maximum() {
    let (mut ctl, plant) = mid_maneuver(10);
    for k in 0..LOG_CAPACITY as u64 + 3 {
        ctl.step(
            Tick::new(plant.tick + k),
            &plant.inputs(Some(Telecommand::Hold)),
        );
    }
    assert_eq!(ctl.log.len(), LOG_CAPACITY);
    let mut buf = [0u8; SNAPSHOT_MAX_LEN];
    assert_eq!(
        ctl.save(Tick::new(plant.tick), &mut buf),
        Ok(SNAPSHOT_MAX_LEN)
    );
    let mut short = [0u8; SNAPSHOT_MAX_LEN - 1];
    assert_eq!(
        ctl.save(Tick::new(plant.tick), &mut short),
        Err(SaveError {
            needed: SNAPSHOT_MAX_LEN
        })
    );
}

proptest! {
    /// From any state a script of telecommands, orbit updates, dropouts and NaNs
    /// reaches, a snapshot restored at its own tick resumes, and saving the restored
    /// controller gives the same bytes: nothing saved is lost or altered. Catches a
    /// field written but not read back (or read into the wrong place).
    #[test]
    fn restore_then_save_is_identity(
        script in prop::collection::vec((0u8..16, 0u8..8, any::<bool>()), 1..200),
    ) {
        let mut ctl = Controller::new(cfg(), 7_000.0);
        let mut plant = Plant::new();
        for &(tc, sensor, nan) in &script {
            let telecommand = match tc {
                0 => Some(REEL),
                1 => Some(Telecommand::Hold),
                2 => Some(Telecommand::ClearSafe),
                3 => Some(Telecommand::Engage(Maneuver::RaiseApsides)),
                _ => None,
            };
            let mut inputs = plant.inputs(telecommand);
            match sensor {
                0 => inputs.alpha_rad = None,
                1 => inputs.tether = None,
                2 if nan => inputs.alpha_rad = Some(Reading { value: f32::NAN, age_ticks: 0 }),
                3 => inputs.tension_n = Some(Reading { value: 5_000.0, age_ticks: 0 }),
                _ => {}
            }
            let out = ctl.step(Tick::new(plant.tick), &inputs);
            plant.rate_m_s = out.command.signed_rate_m_s();
            plant.pass(1);
        }
        let s = plant.tick - 1;
        let bytes = saved(&ctl, s);
        let (back, restored) = restore(cfg(), &bytes, Tick::new(s), 1.0);
        prop_assert_eq!(restored, Restored::Resumed { age_ticks: 0 });
        prop_assert_eq!(saved(&back, s), bytes);
        prop_assert_eq!(back.mode(), ctl.mode());
    }
}

/// An orbit update still being converted at the save is not in the snapshot (it holds
/// decided state only: module doc): the restored controller flies the saved orbit and the
/// update gets no verdict, where the controller that was not reset accepts it at the end
/// of its conversion. The ground, which sees a verdict for every update it sends, sends
/// it again. Catches a restore that puts a half-converted orbit in use.
#[test]
fn update_in_conversion_at_save_is_dropped() {
    let (mut ctl, mut plant) = mid_maneuver(10);
    let update = OrbitUpdate::Elements(Elements {
        semi_major_axis_m: 7.1e6,
        eccentricity: 0.01,
        argument_of_perigee_rad: 0.0,
        mean_anomaly_rad: 1.0,
        epoch: Tick::new(plant.tick),
    });
    let inputs = Inputs {
        orbit: Some(update),
        ..plant.inputs(None)
    };
    ctl.step(Tick::new(plant.tick), &inputs);
    plant.pass(1);
    plant.step(&mut ctl, None);
    let bytes = saved(&ctl, plant.tick - 1);
    let mut other = Plant { ..plant };
    let (mut back, restored) = restore(cfg(), &bytes, Tick::new(plant.tick), 1.0);
    assert_eq!(restored, Restored::Resumed { age_ticks: 1 });
    records(&mut back.log);
    records(&mut ctl.log);
    for _ in 0..crate::kepler::ELEMENTS_STAGES + 2 {
        let out = plant.step(&mut back, None);
        assert_eq!(out.orbit.map(|o| o.semi_major_axis_m), Some(7.0e6));
        other.step(&mut ctl, None);
    }
    let verdict = |r: &Record| matches!(r.reason, Reason::OrbitUpdate(_));
    assert!(!records(&mut back.log).iter().any(verdict));
    assert!(records(&mut ctl.log).iter().any(verdict));
    let out = other.step(&mut ctl, None);
    assert_eq!(out.orbit.map(|o| o.semi_major_axis_m), Some(7.1e6));
}
