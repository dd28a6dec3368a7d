//! Link-time proof that the shim's receive path cannot panic: the receiver (every byte
//! path, every rejection, postcard decoding of both message kinds), the staleness
//! monitor, the winch driver and the encoder, linked with `panic-never`, whose panic
//! handler is an undefined symbol. If any panicking branch survived optimisation (release,
//! fat LTO) this binary would not link. Inputs go through `black_box`, so no path is
//! folded away as constant.
//!
//! Not covered: the transmitter. postcard 1.2's varint writers (`varint.rs`, `out[i]` in
//! a loop over a value's 7-bit groups) keep bounds checks that cannot fail (at most
//! ⌈bits/7⌉ groups into an array of exactly that length) but that the compiler does not
//! remove, so a binary that encodes does not link here. The transmitter only encodes
//! messages the target built itself, never line input.
//!
//! Run under QEMU it prints one line and exits 0 (expected output: `no_panic.out`).
#![no_std]
#![no_main]

use core::convert::Infallible;
use core::hint::black_box;
use cortex_m_rt::entry;
use embedded_hal::digital::{ErrorType, OutputPin, PinState};
use embedded_hal::pwm::{self, SetDutyCycle};
use panic_never as _;
use tether_controller::WinchCommand;
use tether_hil::adapter::{EncoderConfig, WinchConfig, WinchDriver};
use tether_hil::link::{Direction, LinkMonitor, Receiver};
use tether_hil_firmware::{exit::exit, uart::Uart};

/// An output pin whose level goes nowhere the optimiser can see.
struct OpaquePin;

impl ErrorType for OpaquePin {
    type Error = Infallible;
}

impl OutputPin for OpaquePin {
    fn set_low(&mut self) -> Result<(), Infallible> {
        black_box(false);
        Ok(())
    }

    fn set_high(&mut self) -> Result<(), Infallible> {
        black_box(true);
        Ok(())
    }
}

/// A PWM channel with an opaque maximum duty and opaque writes.
struct OpaqueMotor;

impl pwm::ErrorType for OpaqueMotor {
    type Error = Infallible;
}

impl SetDutyCycle for OpaqueMotor {
    fn max_duty_cycle(&self) -> u16 {
        black_box(1_000)
    }

    fn set_duty_cycle(&mut self, duty: u16) -> Result<(), Infallible> {
        black_box(duty);
        Ok(())
    }
}

/// Bytes the optimiser must treat as arbitrary line input.
static LINE: [u8; 64] = [0x5A; 64];

#[entry]
fn main() -> ! {
    let mut rx = Receiver::new(Direction::ToTarget);
    for &byte in black_box(&LINE) {
        if let Some(verdict) = rx.push(byte) {
            let _ = black_box(verdict);
        }
    }
    black_box(rx.counters());

    let mut monitor = LinkMonitor::new(black_box(3));
    monitor.frame_received(black_box(1));
    black_box(monitor.update(black_box(5)));
    let command = monitor.guard(black_box(WinchCommand::Deploy {
        rate_m_s: black_box(0.5),
    }));

    let config = WinchConfig {
        full_duty_rate_m_s: black_box(2.0),
        max_rate_m_s: black_box(1.0),
        max_accel_m_s2: black_box(0.5),
        tick_s: black_box(0.1),
        deploy_level: PinState::High,
        brake_engaged_level: PinState::Low,
    };
    if let Ok(config) = config.validate() {
        let (mut driver, started) = WinchDriver::new(OpaqueMotor, OpaquePin, OpaquePin, config);
        let _ = black_box((started, driver.apply(command), driver.fault()));
        driver.clear_fault();
        black_box(driver.rate_m_s());
    }

    let encoder = EncoderConfig {
        metres_per_count: black_box(1e-4),
        zero_count: black_box(0),
        length_at_zero_m: black_box(10.0),
        tick_s: black_box(0.1),
    };
    if let Ok(mut encoder) = encoder.validate() {
        black_box(encoder.update(black_box(12_345)));
    }

    if let Some(mut uart) = Uart::take() {
        "no_panic: receiver, monitor, winch driver and encoder linked without a panic handler\n"
            .bytes()
            .for_each(|byte| uart.write_byte(byte));
    }
    exit(0)
}
