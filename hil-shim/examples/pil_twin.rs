//! Processor-in-the-loop check of the controller on the emulated Cortex-M4F, without the
//! plant: starts QEMU (`mps2-an386`) on the `pil` firmware with UART0 on a local TCP
//! socket, sends a scripted sensor frame each tick (with corrupted frames injected), and
//! checks that every answer equals, bit for bit, what the same controller stepped on the
//! host (the twin) decides: command, mode, expected efficiency, tick and log records. Corrupted frames must get
//! no answer and leave the controller untouched. At the end, the firmware's defmt log
//! (QEMU's stdout, decoded against the ELF's table) must hold the accepted configuration
//! and exactly one line per change of the answered mode and of the winch direction.
//!
//! `cargo run --release -p tether-hil --features std --example pil_twin -- ELF [TICKS]` (ELF: the `pil`
//! binary of `hil-shim/firmware`, TICKS default 2000 = 200 s of flight at 10 Hz).
//! Prints one summary line; exits non-zero on the first mismatch.

use std::error::Error;
use std::path::Path;
use std::time::{Duration, Instant};
use tether_controller::log::Record;
use tether_controller::{Config, Controller, Maneuver, Mode, Tick, WinchCommand};
use tether_controller::{Elements, Inputs, OrbitUpdate, StateFix, Telecommand};
use tether_hil::host::{HostLink, Qemu, defmt_log};
use tether_hil::link::records::records;
use tether_hil::script::{self, World};

/// Initial tether length both controllers start from, m (sent to the target).
const INITIAL_LENGTH_M: f32 = 5_000.0;
/// Every this many ticks, one corrupted copy of the frame goes first.
const CORRUPT_EVERY: u64 = 25;
/// Longest wait for QEMU to connect or answer.
const TIMEOUT: Duration = Duration::from_secs(10);

/// Scripted inputs of tick `k`, meant to take the controller through many paths on both
/// processors: α turning at about 0.5 rad/s with noise and one dropout in 13 ticks; the
/// tether length and rate of a winch that follows the last command exactly (`length_m`,
/// `rate_m_s`), with encoder noise; readings 0–2 ticks old; tension mostly nominal, NaN
/// once in 97 ticks and over the limit at ticks 1100..1105 (safe mode); elements at tick 0
/// and a position/velocity fix every 250 ticks (the `f64` paths); telecommands through the
/// laws (spin up, raise apsides, advance perigee, constant force, idle, abort, clear safe).
fn inputs(k: u64, length_m: f32, rate_m_s: f32) -> Inputs {
    let telecommand = match k {
        100 => Some(Telecommand::Engage(Maneuver::SpinUp {
            target_rate_rad_s: 0.6,
        })),
        300 => Some(Telecommand::Abort),
        400 => Some(Telecommand::Engage(Maneuver::RaiseApsides)),
        600 => Some(Telecommand::Engage(Maneuver::AdvancePerigee)),
        800 => Some(Telecommand::Engage(Maneuver::KeepForce {
            force_m_s2: -1e-6,
        })),
        1_000 => Some(Telecommand::Idle),
        1_300 => Some(Telecommand::ClearSafe),
        1_700 => Some(Telecommand::Engage(Maneuver::LowerApsides)),
        _ => None,
    };
    let tension = match k {
        1_100..1_105 => Some(5_000.0),
        _ if k % 97 == 50 => Some(f32::NAN),
        _ => None,
    };
    let orbit = if k == 0 {
        Some(OrbitUpdate::Elements(Elements {
            semi_major_axis_m: 7_000_000.0,
            eccentricity: 0.01,
            argument_of_perigee_rad: 0.5,
            mean_anomaly_rad: 0.0,
            epoch: Tick::new(0),
        }))
    } else if k.is_multiple_of(250) {
        let angle = k as f64 * 1.1e-4;
        Some(OrbitUpdate::Fix(StateFix {
            position_m: [6_930_000.0 * angle.cos(), 6_930_000.0 * angle.sin()],
            velocity_m_s: [-7_660.0 * angle.sin(), 7_660.0 * angle.cos()],
            epoch: Tick::new(k),
        }))
    } else {
        None
    };
    script::inputs(
        k,
        World {
            alpha_rad: k as f32 * 0.05,
            length_m,
            rate_m_s,
            tension_override_n: tension,
            orbit,
            telecommand,
        },
    )
}

/// The controller's tick period, s, from the configuration both sides use.
fn config_tick_s() -> Result<f32, Box<dyn Error>> {
    let config = Config::default().validate().map_err(|e| format!("{e:?}"))?;
    Ok(config.tick_s())
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let elf = args.next().ok_or("usage: pil_twin ELF [TICKS]")?;
    let ticks: u64 = args.next().map(|t| t.parse()).transpose()?.unwrap_or(2_000);

    let (qemu, stream) = Qemu::start(Path::new(&elf), TIMEOUT)?;
    let mut link = HostLink::new(stream);
    link.configure(&Config::default(), INITIAL_LENGTH_M)?;
    let config = Config::default().validate().map_err(|e| format!("{e:?}"))?;
    let mut twin = Controller::new(config, INITIAL_LENGTH_M);
    let (mut corrupted, mut records_checked, mut moving) = (0_u64, 0_usize, 0_u64);
    let mut ticks_in_mode = std::collections::BTreeMap::<u8, u64>::new();
    // The winch follows the last command exactly: the encoder reads the integrated length.
    let tick_s = config_tick_s()?;
    let (mut length_m, mut rate_m_s) = (INITIAL_LENGTH_M, 0.0_f32);
    // What the firmware's log last said: it starts from `Hold`, `Hold`.
    let (mut last_mode, mut last_winch) = (Mode::Hold, std::mem::discriminant(&WinchCommand::Hold));
    let (mut mode_changes, mut winch_changes) = (0_usize, 0_usize);
    let started = Instant::now();
    for k in 0..ticks {
        let tick = Tick::new(k);
        if k % CORRUPT_EVERY == CORRUPT_EVERY - 1 {
            let mut damaged = link.encode_next(tick, &inputs(k, length_m, rate_m_s))?;
            let middle = damaged.len() / 2;
            damaged[middle] ^= 0x10;
            link.send_raw(&damaged)?;
            corrupted += 1;
        }
        let inputs = inputs(k, length_m, rate_m_s);
        let got = link.exchange(tick, &inputs)?;
        let expected = twin.step(tick, &inputs);
        let twin_records: Vec<Record> = std::iter::from_fn(|| twin.log_mut().pop())
            .take(5)
            .collect();
        let sent: Vec<Record> = records(&got.log)
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{e:?}"))?;
        if got.winch.signed_rate_m_s().to_bits() != expected.command.signed_rate_m_s().to_bits()
            || got.winch != expected.command
            || got.mode != expected.mode
            || got.expected_efficiency.map(f32::to_bits)
                != expected.expected_efficiency.map(f32::to_bits)
            || sent != twin_records
        {
            return Err(format!(
                "tick {k}: target {:?} {:?} {sent:?}, host {:?} {:?} {twin_records:?}",
                got.winch, got.mode, expected.command, expected.mode
            )
            .into());
        }
        records_checked += sent.len();
        mode_changes += usize::from(got.mode != last_mode);
        last_mode = got.mode;
        let winch = std::mem::discriminant(&got.winch);
        winch_changes += usize::from(winch != last_winch);
        last_winch = winch;
        *ticks_in_mode.entry(got.mode.code()).or_default() += 1;
        rate_m_s = got.winch.signed_rate_m_s();
        length_m += rate_m_s * tick_s;
        moving += u64::from(got.winch.signed_rate_m_s() != 0.0);
        let rejected = got.health.rx.crc + got.health.rx.framing;
        if u64::from(rejected) != corrupted {
            return Err(format!("tick {k}: {rejected} rejections, {corrupted} injected").into());
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    let log = defmt_log::decode(&std::fs::read(&elf)?, &qemu.stop()?)?;
    let count = |what: &str| log.lines.iter().filter(|l| l.contains(what)).count();
    if log.malformed != 0
        || count("configure #1: accepted") != 1
        || count(": mode code ") != mode_changes
        || count(": winch ") != winch_changes
    {
        return Err(format!(
            "defmt log: {} malformed frames; {mode_changes} mode and {winch_changes} winch \
             changes answered; lines: {:#?}",
            log.malformed, log.lines
        )
        .into());
    }
    println!(
        "pil_twin: {ticks} ticks ({moving} with the winch moving; ticks by mode code \
         {ticks_in_mode:?}), {records_checked} log records, {corrupted} corrupted frames \
         rejected, 0 mismatches; {:.0} ticks/s; defmt log: {} lines, {mode_changes} mode \
         and {winch_changes} winch changes, as answered",
        ticks as f64 / seconds,
        log.lines.len()
    );
    Ok(())
}
