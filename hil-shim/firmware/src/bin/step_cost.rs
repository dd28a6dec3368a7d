//! Cost of `Controller::step` on the Cortex-M4F, for instruction counting under QEMU.
//!
//! Two scripted flights, each with its own controller, bracket every step with two
//! marker functions, `step_start` and `step_end`:
//! - *orbit laws* (default configuration, 50 m/s winch, a 0.5 rad/s spin): every orbit law
//!   of Tables 3 and 4 both ways, constant force, frozen orbit, reel-to, an over-tension
//!   burst into safe mode and its clearing, idle and hold between them;
//! - *Table 2* (the `spin-up` scenario's winch and limits: 1 000 m/s, 1 000 m/s², half a
//!   quarter spin per transition): spin-up, then spin-down, with α integrated from the
//!   conserved spin momentum (α̇ ∝ 1/l²) of a winch that follows the command exactly.
//!
//! Both fly through the whole orbit: every 20th tick brings an orbit update (elements and
//! position/velocity fixes in turn) whose mean anomaly steps by 2π·7/15, so each maneuver
//! sees true anomalies all round the orbit. An update is converted a stage a tick
//! (`tether_controller::FIX_STAGES` ticks for a fix, fewer than 20), so every update is
//! decided before the next arrives and every stage of both kinds is measured. α readings
//! drop out now and then, carry noise and ages of 0–2 ticks, and a NaN tension arrives
//! once in each hold. The QEMU plugin `tools/insn_between.c`, given the markers'
//! addresses, prints the instructions executed between them; this binary prints `tick
//! mode update` per step on the console (update: 0 none, 1 elements arrived, 2
//! position/velocity fix arrived, 3 an update's verdict logged), so the two lists pair up
//! line by line (`tools/step-cost` does it all and prints a table per mode).
#![no_std]
#![no_main]

use core::f32::consts::TAU;
use core::fmt::Write;
use core::hint::black_box;
use cortex_m_rt::entry;
use panic_semihosting as _;
use tether_controller::log::Reason;
use tether_controller::{Config, Controller, Maneuver, Tick};
use tether_controller::{Elements, Inputs, OrbitUpdate, StateFix, Telecommand};
use tether_hil::script::{self, World};
use tether_hil_firmware::{exit::exit, uart::Uart};

/// μ of the Earth, m³/s² (the default configuration's).
const MU: f64 = 3.986_004_418e14;

/// Ticks between orbit updates (more than `tether_controller::FIX_STAGES`).
const UPDATE_EVERY: u64 = 20;
const _: () = assert!(UPDATE_EVERY > tether_controller::FIX_STAGES as u64);

/// The tick of each period of [`UPDATE_EVERY`] that brings the update (away from the
/// telecommands, which come on multiples of 50: an update and an engagement in the same
/// tick would cost both).
const UPDATE_PHASE: u64 = 5;

/// One scripted flight.
struct Flight {
    /// Ticks stepped.
    ticks: u64,
    /// Telecommands, by tick.
    script: &'static [(u64, Telecommand)],
    /// Ticks with a NaN tension.
    nan_tension: &'static [u64],
    /// Ticks with an over-limit tension.
    over_tension: core::ops::Range<u64>,
    /// Orbit eccentricity.
    eccentricity: f64,
    /// Spin rate at the full length l_max, rad/s (α̇ = this·(l_max/l)²); `None`: a
    /// constant 0.5 rad/s.
    spin_at_full_length_rad_s: Option<f32>,
    /// Initial tether length, m.
    initial_length_m: f32,
}

/// The orbit laws on the default configuration.
const ORBIT_LAWS: Flight = Flight {
    ticks: 2_400,
    script: &[
        (100, Telecommand::Engage(Maneuver::RaiseApsides)),
        (250, Telecommand::Hold),
        (300, Telecommand::Engage(Maneuver::LowerApsides)),
        (450, Telecommand::Engage(Maneuver::AdvancePerigee)),
        (600, Telecommand::Engage(Maneuver::RegressPerigee)),
        (
            750,
            Telecommand::Engage(Maneuver::KeepForce { force_m_s2: -1e-6 }),
        ),
        (
            900,
            Telecommand::Engage(Maneuver::Freeze {
                amplitude_m_s2: -1e-6,
            }),
        ),
        (
            1_050,
            Telecommand::Engage(Maneuver::ReelTo { length_m: 8_000.0 }),
        ),
        (1_350, Telecommand::Idle),
        (1_400, Telecommand::Engage(Maneuver::RaiseApsides)),
        (1_600, Telecommand::ClearSafe),
        (1_650, Telecommand::Engage(Maneuver::AdvancePerigee)),
        (
            2_200,
            Telecommand::Engage(Maneuver::ReelTo { length_m: 5_000.0 }),
        ),
    ],
    nan_tension: &[275, 1_370],
    over_tension: 1_500..1_505,
    eccentricity: 0.01,
    spin_at_full_length_rad_s: None,
    initial_length_m: 5_000.0,
};

/// Table 2 on the `spin-up` scenario's winch and limits.
const TABLE_2: Flight = Flight {
    ticks: 1_600,
    script: &[
        (
            200,
            Telecommand::Engage(Maneuver::SpinUp {
                target_rate_rad_s: 1.0,
            }),
        ),
        (800, Telecommand::Hold),
        (
            850,
            Telecommand::Engage(Maneuver::SpinDown {
                target_rate_rad_s: 0.001,
            }),
        ),
    ],
    nan_tension: &[820],
    over_tension: 0..0,
    eccentricity: 0.024,
    spin_at_full_length_rad_s: Some(0.011),
    initial_length_m: 10_000.0,
};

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

/// The orbit update of the flight's tick `k` (controller tick `now`), if any: elements at
/// a = 7 000 km with the mean anomaly stepped by 2π·7/15 per update, or (every other
/// update) the same orbit as a fix.
fn orbit_update(k: u64, now: u64, e: f64) -> Option<OrbitUpdate> {
    if k % UPDATE_EVERY != UPDATE_PHASE {
        return None;
    }
    let n = k / UPDATE_EVERY;
    let a = 7_000_000.0_f64;
    let w = 0.5_f64;
    let mean = (n * 7 % 15) as f64 * core::f64::consts::TAU / 15.0;
    if n.is_multiple_of(2) {
        return Some(OrbitUpdate::Elements(Elements {
            semi_major_axis_m: a,
            eccentricity: e,
            argument_of_perigee_rad: w,
            mean_anomaly_rad: mean,
            epoch: Tick::new(now),
        }));
    }
    // The same orbit as a fix: E from M by Newton, then r and v in the perifocal frame
    // turned by ω.
    let mut big_e = mean;
    for _ in 0..8 {
        big_e -= (big_e - e * libm::sin(big_e) - mean) / (1.0 - e * libm::cos(big_e));
    }
    let (s, c) = (libm::sin(big_e), libm::cos(big_e));
    let b = a * libm::sqrt(1.0 - e * e);
    let (x, y) = (a * (c - e), b * s);
    let r = a * (1.0 - e * c);
    let rate = libm::sqrt(MU / a) / r;
    let (vx, vy) = (-a * s * rate, b * c * rate);
    let (sw, cw) = (libm::sin(w), libm::cos(w));
    Some(OrbitUpdate::Fix(StateFix {
        position_m: [cw * x - sw * y, sw * x + cw * y],
        velocity_m_s: [cw * vx - sw * vy, sw * vx + cw * vy],
        epoch: Tick::new(now),
    }))
}

/// The inputs of the flight's tick `k` (controller tick `now`).
fn inputs(flight: &Flight, k: u64, now: u64, alpha: f32, length_m: f32, rate_m_s: f32) -> Inputs {
    let telecommand = flight
        .script
        .iter()
        .find(|(at, _)| *at == k)
        .map(|&(_, tc)| tc);
    let tension_override_n = if flight.over_tension.contains(&k) {
        Some(5_000.0)
    } else if flight.nan_tension.contains(&k) {
        Some(f32::NAN)
    } else {
        None
    };
    script::inputs(
        k,
        World {
            alpha_rad: alpha,
            length_m,
            rate_m_s,
            tension_override_n,
            orbit: orbit_update(k, now, flight.eccentricity),
            telecommand,
        },
    )
}

/// Flies `flight` with `config`, printing `tick mode update` per step (update: 0 none,
/// 1 elements arrived, 2 fix arrived, 3 a verdict logged).
fn fly(uart: &mut Uart, flight: &Flight, config: Config, first_tick: u64) {
    let Ok(config) = config.validate() else {
        exit(101)
    };
    let tick_s = config.tick_s();
    let l_max = config.config().tether_max_m;
    let mut controller = Controller::new(config, flight.initial_length_m);
    // The winch follows the command exactly: the encoder reads the integrated length.
    let (mut length_m, mut rate_m_s) = (flight.initial_length_m, 0.0_f32);
    let mut alpha = 0.3_f32;
    for k in first_tick..first_tick + flight.ticks {
        let inputs = black_box(inputs(flight, k - first_tick, k, alpha, length_m, rate_m_s));
        step_start();
        let output = controller.step(Tick::new(k), &inputs);
        step_end();
        let output = black_box(output);
        rate_m_s = output.command.signed_rate_m_s();
        length_m += rate_m_s * tick_s;
        let spin = match flight.spin_at_full_length_rad_s {
            Some(full) => full * (l_max / length_m) * (l_max / length_m),
            None => 0.5,
        };
        alpha = (alpha + spin * tick_s) % TAU;
        let mut verdict = false;
        while let Some(record) = controller.log_mut().pop() {
            verdict |= matches!(record.reason, Reason::OrbitUpdate(_));
        }
        let update = match inputs.orbit {
            None if verdict => 3,
            None => 0,
            Some(OrbitUpdate::Elements(_)) => 1,
            Some(OrbitUpdate::Fix(_)) => 2,
        };
        let _ = writeln!(uart, "{k} {} {update}", output.mode.code());
    }
}

#[entry]
fn main() -> ! {
    let Some(mut uart) = Uart::take() else {
        exit(100)
    };
    fly(&mut uart, &ORBIT_LAWS, Config::default(), 0);
    let table_2 = Config {
        winch_rate_max_m_s: 1_000.0,
        winch_accel_max_m_s2: 1_000.0,
        tension_max_n: 1.0e9,
        spin_rate_max_rad_s: 10.0,
        transition_fraction_max: 0.5,
        efficiency_min: 0.3,
        ..Config::default()
    };
    fly(&mut uart, &TABLE_2, table_2, ORBIT_LAWS.ticks);
    exit(0)
}
