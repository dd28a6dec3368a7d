//! Processor in the loop: the flight controller on the Cortex-M4F, driven over UART0 by
//! the host. Each good sensor frame steps the controller once and is answered with one
//! command frame (`tether_hil::link::TargetLink`); bad frames are counted in the health
//! the answers carry. The target clock is SysTick at the controller's tick period; a link
//! silent for more than 20 ticks makes the winch command `Hold`.
//!
//! Configuration: `tether_controller::Config::default()` and an initial tether length of
//! 5 000 m; the host must use the same for its twin. Run by the host, not by
//! `run-checks`: `cargo run --release -p tether-hil --features std --example pil_twin -- <this ELF>`
//! starts QEMU with UART0 on a local TCP socket and checks every answer against a
//! controller stepped on the host. QEMU is stopped by the host at the end.
#![no_std]
#![no_main]

use cortex_m::peripheral::{Peripherals, syst::SystClkSource};
use cortex_m_rt::entry;
use panic_semihosting as _;
use tether_controller::{Config, Controller};
use tether_hil::link::{ENCODED_LEN_MAX, TargetLink};
use tether_hil_firmware::{exit::exit, uart::Uart};

/// Target ticks without a good frame before the link is stale.
const STALE_TIMEOUT_TICKS: u64 = 20;
/// Initial tether length, m (the host's twin uses the same).
const INITIAL_LENGTH_M: f32 = 5_000.0;
/// Core clock of the mps2-an386 image, Hz (SysTick counts it).
const CORE_CLOCK_HZ: u64 = 25_000_000;

#[entry]
fn main() -> ! {
    let (Some(mut uart), Some(peripherals)) = (Uart::take(), Peripherals::take()) else {
        exit(100)
    };
    let Ok(config) = Config::default().validate() else {
        exit(101)
    };
    let reload = CORE_CLOCK_HZ * u64::from(config.config().tick_period_us) / 1_000_000;
    let mut systick = peripherals.SYST;
    systick.set_clock_source(SystClkSource::Core);
    systick.set_reload(
        u32::try_from(reload.saturating_sub(1))
            .unwrap_or(0x00FF_FFFF)
            .min(0x00FF_FFFF),
    );
    systick.clear_current();
    systick.enable_counter();

    let mut controller = Controller::new(config, INITIAL_LENGTH_M);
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
        if let Some(Ok(len)) = link.serve(byte, now_tick, &mut controller, &mut out) {
            uart.write_all(out.get(..len).unwrap_or(&[]));
        }
    }
}
