//! Cost of `Controller::step` on the Cortex-M4F, for instruction counting under QEMU.
//!
//! Steps the controller through a scripted 1 600 ticks (noisy α turning at 0.5 rad/s
//! with dropouts, a winch that follows the command exactly, a NaN tension now and then,
//! an over-tension burst into safe mode, seven telecommands through the laws) and brackets
//! each step with
//! two marker functions, `step_start` and `step_end`. The QEMU plugin
//! `tools/insn_between.c`, given their addresses, prints the instructions executed between
//! them; this binary prints `tick mode` per step on the console, so the two lists pair up
//! line by line (`tools/step-cost` does it all and prints a table per mode).
#![no_std]
#![no_main]

use core::fmt::Write;
use core::hint::black_box;
use cortex_m_rt::entry;
use panic_semihosting as _;
use tether_controller::input::{
    Elements, Inputs, OrbitUpdate, Reading, Telecommand, TetherReading,
};
use tether_controller::{Config, Controller, Maneuver, Tick};
use tether_hil_firmware::{exit::exit, uart::Uart};

/// Ticks stepped.
const TICKS: u64 = 1_600;

/// Marks the start of a measured step (its entry address is the plugin's `start`).
#[inline(never)]
fn step_start() {
    black_box(0x5354_4152_u32);
}

/// Marks the end of a measured step (its entry address is the plugin's `end`).
#[inline(never)]
fn step_end() {
    black_box(0x454E_4421_u32);
}

/// A deterministic pseudo-random number in [0, 1) (SplitMix64 of tick and stream).
fn noise(k: u64, salt: u64) -> f32 {
    let mut z = k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ salt.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 40) as f32 / (1_u64 << 24) as f32
}

fn inputs(k: u64, length_m: f32, rate_m_s: f32) -> Inputs {
    let age_ticks = (k % 3) as u32;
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
        _ => None,
    };
    let tension = match k {
        1_100..1_105 => 5_000.0,
        _ if k % 97 == 50 => f32::NAN,
        _ => 100.0 + 10.0 * noise(k, 2),
    };
    Inputs {
        alpha_rad: (k % 13 != 7).then_some(Reading {
            value: (k as f32 * 0.05 + 0.002 * noise(k, 1)) % core::f32::consts::TAU,
            age_ticks,
        }),
        tether: Some(Reading {
            value: TetherReading {
                length_m: length_m + 0.01 * (noise(k, 3) - 0.5),
                rate_m_s: rate_m_s + 0.001 * (noise(k, 4) - 0.5),
            },
            age_ticks,
        }),
        tension_n: Some(Reading {
            value: tension,
            age_ticks,
        }),
        orbit: (k == 0).then_some(OrbitUpdate::Elements(Elements {
            semi_major_axis_m: 7_000_000.0,
            eccentricity: 0.01,
            argument_of_perigee_rad: 0.5,
            mean_anomaly_rad: 0.0,
            epoch: Tick::new(0),
        })),
        telecommand,
    }
}

#[entry]
fn main() -> ! {
    let Some(mut uart) = Uart::take() else {
        exit(100)
    };
    let Ok(config) = Config::default().validate() else {
        exit(101)
    };
    let tick_s = config.tick_s();
    let mut controller = Controller::new(config, 5_000.0);
    // The winch follows the command exactly: the encoder reads the integrated length.
    let (mut length_m, mut rate_m_s) = (5_000.0_f32, 0.0_f32);
    for k in 0..TICKS {
        let inputs = black_box(inputs(k, length_m, rate_m_s));
        step_start();
        let output = controller.step(Tick::new(k), &inputs);
        step_end();
        let output = black_box(output);
        rate_m_s = output.command.signed_rate_m_s();
        length_m += rate_m_s * tick_s;
        while controller.log_mut().pop().is_some() {}
        let _ = writeln!(uart, "{k} {}", output.mode.code());
    }
    exit(0)
}
