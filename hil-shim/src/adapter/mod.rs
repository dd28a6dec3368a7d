//! Adapters between the controller and the winch hardware, over embedded-hal 1.0 traits.

/// Tether length and rate from the winch encoder count.
pub mod encoder;
/// Motor duty, direction and brake from the winch command, with rate and acceleration
/// limits.
pub mod winch;

pub use encoder::{Encoder, EncoderConfig, EncoderConfigError};
pub use winch::{
    ValidWinchConfig, WinchConfig, WinchConfigError, WinchDriver, WinchError, WinchState,
};
