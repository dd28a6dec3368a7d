//! Flight controller of the spinning tether: decides every tick whether the winch deploys,
//! retrieves or holds, and at what rate (paper Tables 2–4 and Section V.B).
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]

/// The winch command produced each tick.
pub mod output;

pub use output::WinchCommand;
