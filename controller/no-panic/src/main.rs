//! Calls `Controller::step`, drains and re-reads the command log, on inputs the
//! optimiser cannot see (`black_box`), with a panic handler that cannot link. If this
//! binary links in release (fat LTO), no panic path survives in the step.
//!
//! Build: `cargo build --release --target thumbv7em-none-eabihf` in `controller/no-panic`.
#![no_std]
#![no_main]
#![forbid(unsafe_code)]

use core::hint::black_box;

use cortex_m_rt::entry;
use panic_never as _;
use tether_controller::log::{HEADER_LEN, RECORD_LEN, RecordReader};
use tether_controller::{Config, Controller, Inputs, Tick};

#[entry]
fn main() -> ! {
    let Ok(cfg) = black_box(Config::default()).validate() else {
        loop {
            core::hint::spin_loop();
        }
    };
    let config = *cfg.config();
    let mut slot = None;
    let controller = Controller::configure(&mut slot, &cfg, black_box(7_000.0));
    let mut tick = black_box(0u64);
    let mut bytes = [0u8; HEADER_LEN + 8 * RECORD_LEN];
    loop {
        let inputs: Inputs = black_box(Inputs::default());
        black_box(controller.step(Tick::new(tick), &inputs));
        if let Ok(n) = controller.log_mut().drain_into(&config, &mut bytes) {
            black_box(n);
        }
        if let Ok((header, records)) = RecordReader::new(black_box(&bytes)) {
            black_box(header);
            for record in records {
                let _ = black_box(record);
            }
        }
        tick = tick.wrapping_add(1);
    }
}
