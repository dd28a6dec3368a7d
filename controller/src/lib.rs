//! Flight controller of the spinning tether: decides every tick whether the winch deploys,
//! retrieves or holds, and at what rate (paper Tables 2–4 and Section V.B).
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::indexing_slicing)
)]

/// Mission configuration and its validation.
pub mod config;
/// Spin, tether and staleness estimates.
pub mod estimator;
/// One sensor and telecommand snapshot per step.
pub mod input;
/// The control laws of Tables 2–4 and Section V.B.
pub mod law;
/// Keplerian propagation of the mass-center orbit.
pub mod kepler;
/// Command log ring and its binary encoding.
pub mod log;
/// Angle wrapping and guarded arithmetic.
pub mod math;
/// Modes and the exhaustive transition table.
pub mod mode;
/// The winch command.
pub mod output;
/// Fault checks: stale, non-finite, over-limit, averaging.
pub mod safety;
/// Averaged tidal force F_r(ρ, l) and its inverse.
pub mod tidal;
/// The integer tick clock.
pub mod time;
/// Winch command limiter: length, rate and acceleration limits.
pub mod winch;

pub use output::WinchCommand;
