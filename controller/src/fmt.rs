//! Logging macros: `defmt` when the `defmt` feature is on, nothing otherwise.
//!
//! Summary: one place routes the crate's trace output, so the flight code never names
//! `defmt` directly and host builds (which cannot link defmt) compile the calls away
//! while still type-checking their arguments.

/// Reports a mode transition or a rejected command (`defmt::info!` with the feature).
macro_rules! info {
    ($fmt:literal $(, $arg:expr)* $(,)?) => {{
        #[cfg(feature = "defmt")]
        ::defmt::info!($fmt $(, $arg)*);
        #[cfg(not(feature = "defmt"))]
        let _ = ($(&$arg,)*);
    }};
}

pub(crate) use info;
