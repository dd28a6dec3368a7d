//! Hardware-in-the-loop shim of tidal-tether: where the flight controller meets the winch
//! hardware and the serial link to the host simulator or test rig.
//!
//! - [`adapter`]: the winch driver (motor duty, direction and brake from the controller's
//!   winch command, with rate and acceleration limits) and the encoder scale.
//! - `host` (feature `std`): the host's end of the link (configuring the target's
//!   controller, lockstep exchanges, the final drain of log records, corruption
//!   injection), QEMU started on the `pil` firmware with UART0 on a loopback socket, and an
//!   in-process target for tests without QEMU.
//! - [`link`]: the framed, checksummed, sequenced serial protocol (configure and sensor
//!   messages in, command messages out), a byte-at-a-time receiver with health counters, and a
//!   staleness monitor that holds the tether when the link falls silent.
//!
//! `no_std`, no heap, no `unsafe`; every buffer is fixed and every access is checked
//! (clippy denies `unwrap`, `expect`, `panic` and indexing outside tests). The firmware's
//! `no_panic` check (`hil-shim/firmware`) proves at link time that the receiver, the
//! staleness monitor, the winch driver and the encoder have no panic path left; the
//! transmitter keeps postcard's varint bounds checks, which cannot fail but are not
//! optimised away. The host side (the simulator's HIL runner) uses the same code.
//!
//! ```
//! use tether_controller::{Inputs, Reading};
//! use tether_controller::Tick;
//! use tether_hil::link::{
//!     Direction, ENCODED_LEN_MAX, Message, Receiver, SensorMessage, Transmitter,
//! };
//!
//! let alpha = Reading { value: 0.5_f32, age_ticks: 0 };
//! let inputs = Inputs { alpha_rad: Some(alpha), ..Inputs::default() };
//! let sensor = SensorMessage { tick: Tick::new(1), inputs };
//! let mut tx = Transmitter::new();
//! let mut bytes = [0_u8; ENCODED_LEN_MAX];
//! let len = tx.encode(&Message::Sensor(sensor), &mut bytes).unwrap();
//!
//! let mut rx = Receiver::new(Direction::ToTarget);
//! let received: Vec<_> = bytes[..len].iter().filter_map(|&b| rx.push(b)).collect();
//! assert_eq!(received.len(), 1);
//! assert_eq!(received[0].as_ref().unwrap().message, Message::Sensor(sensor));
//! assert_eq!(rx.counters().accepted, 1);
//! ```
#![cfg_attr(not(any(test, feature = "std")), no_std)]
#![forbid(unsafe_code)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

/// Winch driver and encoder over embedded-hal 1.0.
pub mod adapter;
/// The host's end of the link and the QEMU launcher (feature `std`).
#[cfg(feature = "std")]
pub mod host;
/// The serial link protocol: frames, messages, receiver, transmitter, staleness.
pub mod link;
/// Scripted sensor readings for target runs without a plant (PIL twin, step cost).
pub mod script;
