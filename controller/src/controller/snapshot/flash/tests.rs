//! The store over a flash whose power is cut at every byte of a save.

use super::*;
use crate::config::Config;
use crate::config::ValidConfig;
use crate::controller::Restored;
use crate::input::{Inputs, Reading, Telecommand, TetherReading};
use crate::mode::Mode;
use std::boxed::Box;
use std::vec::Vec;

/// Four 4 KiB pages.
type Flash = RamFlash<16_384>;

fn cfg() -> ValidConfig {
    Config::default().validate().unwrap()
}

/// A controller after `ticks` steps with a telecommand every third (each one a log
/// record) and an encoder reading `length_m`.
fn flown(ticks: u64, length_m: f32) -> Controller {
    let mut ctl = Controller::new(cfg(), length_m);
    for k in 0..ticks {
        let telecommand = match k % 3 {
            0 => Some(Telecommand::Hold),
            1 => Some(Telecommand::Idle),
            _ => None,
        };
        let inputs = Inputs {
            tether: Some(Reading {
                value: TetherReading {
                    length_m,
                    rate_m_s: 0.0,
                },
                age_ticks: 0,
            }),
            telecommand,
            ..Inputs::default()
        };
        ctl.step(Tick::new(k), &inputs);
    }
    ctl
}

fn store(flash: Flash) -> SnapshotStore<Flash> {
    SnapshotStore::new(flash, 0..16_384).unwrap()
}

fn bytes_of(ctl: &Controller, now: u64) -> Vec<u8> {
    let mut b = [0u8; SNAPSHOT_MAX_LEN];
    let n = ctl.save(Tick::new(now), &mut b).unwrap();
    b[..n].to_vec()
}

/// What `s` restores for a first step at tick `now` (the tether at 1 m when nothing is
/// readable): the controller and what it found.
fn restore(s: &mut SnapshotStore<Flash>, now: u64) -> (Controller, Restored) {
    let mut slot = None;
    let restored = Controller::restore(&mut slot, &cfg(), block_on(s.load()), Tick::new(now), 1.0);
    (slot.expect("restore fills the slot"), restored)
}

/// The snapshot a store restores for tick `now`, as bytes (saved again at `now`).
fn restored_bytes(flash: Flash, now: u64) -> (Vec<u8>, Restored) {
    let mut s = store(flash);
    let (ctl, restored) = restore(&mut s, now);
    (bytes_of(&ctl, now), restored)
}

/// A stored snapshot comes back byte for byte, and an empty flash is a damaged one.
#[test]
fn stored_snapshot_comes_back() {
    let a = flown(40, 7_000.0);
    let mut s = store(Flash::new());
    block_on(s.save(&a, Tick::new(39))).unwrap();
    let (bytes, restored) = restored_bytes(s.into_flash(), 39);
    assert_eq!(restored, Restored::Resumed { age_ticks: 0 });
    assert_eq!(bytes, bytes_of(&a, 39));
    let (_, empty) = restored_bytes(Flash::new(), 0);
    assert_eq!(empty, Restored::Damaged(crate::log::DecodeError::Truncated));
}

/// Power cut at every byte of a save, erases included (18 680 cuts): after 1, 3 and 6
/// earlier saves of full snapshots (the new item goes to a fresh page; the oldest page
/// is erased first; the ring of four pages has wrapped), the flash is
/// powered again and a new store restores either the previous snapshot or the new one,
/// complete, never a damaged or mixed one. Catches a store that overwrites the old item
/// in place or erases before the new item is complete (planted: erase the whole range
/// before each store; the first cut then restores nothing).
#[test]
fn a_cut_save_leaves_the_previous_snapshot() {
    let controllers: Vec<Controller> = (0..9)
        .map(|k| flown(90 + 7 * k, 7_000.0 + k as f32))
        .collect();
    let snapshots: Vec<Vec<u8>> = controllers
        .iter()
        .enumerate()
        .map(|(k, c)| bytes_of(c, k as u64))
        .collect();
    let mut cuts = 0;
    for earlier in [1, 3, 6] {
        let mut s = store(Flash::new());
        for (k, c) in controllers.iter().enumerate().take(earlier) {
            block_on(s.save(c, Tick::new(k as u64))).unwrap();
        }
        let before = Box::new(s.into_flash());
        // The bytes the next save changes, from a run without a cut.
        let mut s = store((*before).clone());
        let start = before.changed();
        block_on(s.save(&controllers[earlier], Tick::new(earlier as u64))).unwrap();
        let total = s.into_flash().changed() - start;
        for cut in 0..total {
            let mut flash = (*before).clone();
            flash.cut_after(cut);
            let mut s = store(flash);
            let saved = block_on(s.save(&controllers[earlier], Tick::new(earlier as u64)));
            assert!(saved.is_err(), "cut at {cut} of {total}");
            let mut flash = s.into_flash();
            assert!(flash.is_cut());
            flash.power_on();
            let mut s = store(flash);
            let now = earlier as u64;
            let (back, restored) = restore(&mut s, now);
            let ok = match restored {
                Restored::Resumed { age_ticks: 1 } => {
                    bytes_of(&back, now - 1) == snapshots[earlier - 1]
                }
                Restored::Resumed { age_ticks: 0 } => bytes_of(&back, now) == snapshots[earlier],
                Restored::Stale(_) | Restored::Resumed { .. } | Restored::Damaged(_) => false,
            };
            assert!(
                ok,
                "cut at {cut} of {total} after {earlier} saves: {restored:?}"
            );
            cuts += 1;
        }
    }
    // Every byte a save changes is a cut point: a full snapshot and the store's 20-byte
    // item overhead, plus the erase of a 4 KiB page after 3 and 6 saves.
    let item = SNAPSHOT_MAX_LEN + 20;
    assert_eq!(cuts, item + 2 * (item + 4_096));
}

/// The store's flash holds what a restored controller needs across a reset: mode and
/// log (here after a safe-mode entry, which a reset must not leave).
#[test]
fn safe_mode_survives_a_stored_reset() {
    let mut ctl = flown(10, 7_000.0);
    let inputs = Inputs {
        tension_n: Some(Reading {
            value: 1e6,
            age_ticks: 0,
        }),
        ..Inputs::default()
    };
    ctl.step(Tick::new(10), &inputs);
    assert_eq!(ctl.mode(), Mode::Safe);
    let mut s = store(Flash::new());
    block_on(s.save(&ctl, Tick::new(10))).unwrap();
    let mut s = store(s.into_flash());
    let (back, restored) = restore(&mut s, 500);
    assert_eq!(back.mode(), Mode::Safe);
    assert!(matches!(restored, Restored::Stale(_)));
}
