//! Link-time proof that the shim's target side cannot panic: the receiver (every byte
//! path, every rejection, postcard decoding of both message kinds), the transmitter of the
//! target's answers (command and configured frames: header, CRC, COBS and the link's own
//! postcard writer), the staleness monitor, the winch driver and the encoder, linked with
//! `panic-never`, whose panic handler is an undefined symbol. If any panicking branch
//! survived optimisation (release, fat LTO) this binary would not link. Inputs go through
//! `black_box`, so no path is folded away as constant.
//!
//! The transmitter's bodies are written by `link/writer.rs`, not by postcard: postcard
//! 1.2's varint writers (`varint.rs`, `out[i]` in a loop over a value's 7-bit groups) keep
//! bounds checks that cannot fail but that the compiler does not remove. Not covered: the
//! host's messages (`Transmitter::encode` of a sensor or configure message, by postcard),
//! which the target never sends.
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
use tether_controller::{Maneuver, Mode, Problem, Tick};
use tether_hil::adapter::{EncoderConfig, WinchConfig, WinchDriver};
use tether_hil::link::{
    CommandMessage, ConfiguredMessage, Direction, ENCODED_LEN_MAX, Health, LinkMonitor, Receiver,
    Transmitter, Verdict,
};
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

    let mut tx = Transmitter::new();
    let mut out = [0_u8; ENCODED_LEN_MAX];
    let mut log = tether_hil::link::message::LogBytes::new();
    let _ = log.extend_from_slice(black_box(&LINE));
    let answer = CommandMessage {
        tick: Tick::new(black_box(7)),
        winch: black_box(WinchCommand::Retrieve { rate_m_s: 0.25 }),
        mode: black_box(Mode::Maneuver(Maneuver::Freeze {
            amplitude_m_s2: -3e-4,
        })),
        expected_efficiency: black_box(Some(0.9)),
        health: Health {
            rx: *rx.counters(),
            link: black_box(tether_hil::link::LinkState::Fresh),
            stale_episodes: black_box(2),
        },
        log,
    };
    let _ = black_box(tx.encode_command(black_box(&answer), &mut out));
    let refused = ConfiguredMessage {
        verdict: Verdict::refused(tether_controller::ConfigError {
            field: black_box("lambda1"),
            problem: black_box(Problem::OutOfRange),
        }),
        unconfigured_frames: black_box(3),
    };
    let _ = black_box(tx.encode_configured(black_box(&refused), black_box(&mut out[..])));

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
        "no_panic: receiver, transmitter, monitor, winch driver and encoder linked without a panic handler\n"
            .bytes()
            .for_each(|byte| uart.write_byte(byte));
    }
    exit(0)
}
