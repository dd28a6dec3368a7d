//! Link-time proof that saving and restoring the controller's snapshot have no panicking
//! path: steps, saves into a buffer, damages a byte the optimiser cannot predict and
//! restores, on inputs it cannot see (`black_box`), with a panic handler that cannot
//! link. Its own binary, so the step's size figures (`main.rs`) do not include it.
#![no_std]
#![no_main]
#![forbid(unsafe_code)]

use core::hint::black_box;

use cortex_m_rt::entry;
use panic_never as _;
use tether_controller::{Config, Controller, Inputs, SNAPSHOT_MAX_LEN, Tick};

#[entry]
fn main() -> ! {
    let Ok(cfg) = black_box(Config::default()).validate() else {
        loop {
            core::hint::spin_loop();
        }
    };
    let mut slot = Some(Controller::new(cfg, black_box(7_000.0)));
    let mut bytes = [0u8; SNAPSHOT_MAX_LEN];
    let mut tick = black_box(0u64);
    loop {
        if let Some(controller) = slot.as_mut() {
            let inputs: Inputs = black_box(Inputs::default());
            black_box(controller.step(Tick::new(tick), &inputs));
            if let Ok(n) = controller.save(Tick::new(tick), &mut bytes) {
                let at = black_box(n);
                if let Some(b) = bytes.get_mut(at % SNAPSHOT_MAX_LEN) {
                    *b ^= black_box(0u8);
                }
            }
        }
        let outcome = Controller::restore(
            &mut slot,
            &cfg,
            black_box(&bytes),
            Tick::new(tick),
            black_box(7_000.0),
        );
        black_box(outcome);
        tick = tick.wrapping_add(1);
    }
}
