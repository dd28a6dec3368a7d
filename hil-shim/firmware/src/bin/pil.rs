//! Processor in the loop: the flight controller on the Cortex-M4F, driven over UART0 by
//! the host (`tether_hil::link::TargetLink`). The host first sends the configuration and
//! initial tether length: the target validates it with `Config::validate` and builds the
//! controller, or answers with the refused field. Each good sensor frame then steps the
//! controller once and is answered with one command frame; sensor frames before a valid
//! configuration are answered with `Hold` and counted; bad frames are counted in the
//! health the answers carry. The target clock is SysTick at 10 Hz (the default tick);
//! a link silent for more than 20 ticks makes the winch command `Hold`.
//!
//! Run by the host: `tether-sim pil` (the scenario's plant in the loop) and
//! `cargo run --release -p tether-hil --features std --example pil_twin -- <this ELF>`
//! (scripted inputs, checked against a controller stepped on the host) start QEMU with
//! UART0 on a local TCP socket and stop it at the end.
#![no_std]
#![no_main]

use cortex_m::peripheral::{Peripherals, syst::SystClkSource};
use cortex_m_rt::entry;
use panic_semihosting as _;
use tether_controller::Config;
use tether_hil::link::{ENCODED_LEN_MAX, TargetLink};
use tether_hil_firmware::{exit::exit, uart::Uart};

/// Target ticks without a good frame before the link is stale.
const STALE_TIMEOUT_TICKS: u64 = 20;
/// Core clock of the mps2-an386 image, Hz (SysTick counts it).
const CORE_CLOCK_HZ: u64 = 25_000_000;

#[entry]
fn main() -> ! {
    let (Some(mut uart), Some(peripherals)) = (Uart::take(), Peripherals::take()) else {
        exit(100)
    };
    // The staleness clock runs before any configuration arrives, at the default tick.
    let reload = CORE_CLOCK_HZ * u64::from(Config::default().tick_period_us) / 1_000_000;
    let mut systick = peripherals.SYST;
    systick.set_clock_source(SystClkSource::Core);
    systick.set_reload(
        u32::try_from(reload.saturating_sub(1))
            .unwrap_or(0x00FF_FFFF)
            .min(0x00FF_FFFF),
    );
    systick.clear_current();
    systick.enable_counter();

    let mut link = TargetLink::new(STALE_TIMEOUT_TICKS);
    let mut out = [0_u8; ENCODED_LEN_MAX];
    let mut now_tick: u64 = 0;
    loop {
        if systick.has_wrapped() {
            now_tick += 1;
            // No winch on this rig: the guarded command only shows in the link state.
            let _ = link.guard(now_tick);
        }
        let Some(byte) = uart.read_byte() else {
            continue;
        };
        if let Some(Ok(len)) = link.serve(byte, now_tick, &mut out) {
            uart.write_all(out.get(..len).unwrap_or(&[]));
        }
    }
}
