//! Flight controller of the spinning tether: decides every tick whether the winch deploys,
//! retrieves or holds, and at what rate (paper Tables 2–4 and Section V.B).
//!
//! Heads up: the physics is in the paper (Baoyin, Yu, Li, "Orbit Maneuver of Spinning
//! Tether via Tidal Force") and the repository's `docs/physics.md`; each module cites the equations it
//! implements. `no_std`, no heap, no `unsafe`, no panicking path in
//! [`Controller::step`] (proved at link time by `controller/no-panic`), fixed work per
//! tick.
//!
//! One tick: measurements in → estimator → mode manager (telecommands, faults, limits)
//! → active law → winch limiter → log record.
//!
//! ```
//! use tether_controller::{Config, Controller, Inputs, Tick, WinchCommand};
//!
//! let cfg = Config::default().validate().expect("defaults are valid");
//! let mut controller = Controller::new(cfg, 7_000.0);
//! let out = controller.step(Tick::new(0), &Inputs::default());
//! // Nothing engaged and nothing measured: the winch holds.
//! assert_eq!(out.command, WinchCommand::Hold);
//! ```
//!
//! Dependencies and where each earns its place:
//! - `libm`: the transcendental functions off the tick's hot path (`acosf`, `powf`,
//!   `sqrtf`…), the same bits on the host and the Cortex-M; `core` has none of them. On the
//!   tick path sin, cos and atan2 are `math.rs`'s `f32` functions (libm's `f32` ones compute
//!   in soft-float `f64` on the M4F), and orbit updates use the double-`f32` arithmetic of
//!   `kepler/wide.rs`, so no `f64` code is linked.
//! - `heapless`: the fixed-capacity ring of the command log (`log.rs`); its `Deque` needs
//!   no atomics, so it builds for thumbv6m.
//! - `crc`: the CRC-32 of the log header and records, computed bit by bit (`NoTable`): it
//!   runs when the log is drained, not in the step, and a table would cost 1 KiB of flash.
//! - `defmt` (optional feature): `Format` on the public types and the trace macros of
//!   `fmt.rs`.
//! - `nalgebra` is no longer used: the fix-to-elements conversion is written in
//!   double-`f32` components, which nalgebra's `f32`/`f64` vectors do not carry.
//! - `micromath` is not used: its `f32` sine (maximum error 1.1e-3) changed the laws'
//!   decisions; `math.rs`'s functions stay within 8e-8 at the cost of a few dozen
//!   instructions.
#![no_std]
#![forbid(unsafe_code)]
#![warn(unnameable_types)]
// `!(x > y)` is deliberate throughout: it is true when x is NaN, so a NaN input takes the
// refusing branch. The lint's suggested `partial_cmp` form hides that.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Tests compare exact sentinels the code assigns (0, 1, l_min, l_max, ±1 signs) with `==`;
// computed quantities are compared with stated tolerances.
#![cfg_attr(test, allow(clippy::float_cmp))]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

// Host unit tests use std (the harness, Vec, format!); the library never does.
#[cfg(test)]
#[macro_use]
extern crate std;
/// Mission configuration and its validation.
mod config;
/// The controller step: estimator, modes, laws, limiter, log.
mod controller;
/// Spin, tether and staleness estimates.
mod estimator;
/// Logging macros routed to defmt when enabled.
mod fmt;
/// One sensor and telecommand snapshot per step.
mod input;
/// Keplerian propagation of the mass-center orbit.
mod kepler;
/// How long a rate- and acceleration-limited winch move takes.
mod kinematics;
/// The control laws of Tables 2–4 and Section V.B.
mod law;
/// Command log ring and its binary encoding. The one public module: the log's bytes are an
/// interface of their own (ground tools decode them with `log::RecordReader`), so its
/// records, reasons and layout constants keep their own namespace.
pub mod log;
/// A maneuver: the law to fly and its target.
mod maneuver;
/// Angle wrapping and guarded arithmetic.
mod math;
/// Modes and the exhaustive transition table.
mod mode;
/// The winch command and the step's telemetry.
mod output;
/// Fault checks: stale, non-finite, over-limit, averaging.
mod safety;
/// Averaged tidal force F_r(ρ, l) and its inverse.
mod tidal;
/// The integer tick clock.
mod time;
/// Winch command limiter: length, rate and acceleration limits.
mod winch;
/// Winch stall and slip detection: measured against planned reel rate.
mod winch_monitor;

pub use config::{
    Config, ConfigError, Field, Problem, Range, SafeReaction, TETHER_MIN_FLOOR_M, ValidConfig,
    WINCH_LIMIT_MAX, WINCH_LIMIT_MIN,
};
pub use controller::{
    Controller, Restored, SNAPSHOT_MAX_LEN, SNAPSHOT_VERSION, SaveError, Staleness,
};
#[cfg(feature = "flash")]
pub use controller::{RamFlash, RamFlashError, SnapshotStore, StoreError, block_on};
pub use estimator::{Freshness, SETTLE_MEASUREMENTS, SpinEstimate};
pub use input::{Elements, Inputs, OrbitUpdate, Reading, StateFix, Telecommand, TetherReading};
pub use kepler::{ANGLE_MAX_RAD, ELEMENTS_STAGES, FIX_STAGES, OrbitState};
pub use kinematics::transition_time_s;
pub use maneuver::Maneuver;
pub use mode::{Limit, Mode, ModeKind, Rejection, StopReason};
pub use output::{Limited, Output, WinchCommand};
pub use safety::{Effect, FAULT_PRIORITY, Faults};
pub use time::Tick;
pub use winch::{LENGTH_MARGIN_M, rate_rounding_m_s};
