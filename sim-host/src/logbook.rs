//! Reading winch command logs: inspect, export, plot and diff.
//!
//! The bytes are decoded by the flight code's own decoder (`tether_controller::log`), so
//! the ground tool reads exactly the layout the controller writes. A log is read up to
//! its last valid record: a truncated or corrupted file is reported with the byte offset
//! where the damage starts, never a crash.

/// `diff`: two logs compared byte for byte.
mod diff;
/// `export`: every record as CSV.
mod export;
/// Sequence gaps and ticks that go back.
mod gaps;
/// `inspect`: the log's header, counts, extremes and decisions as text.
mod inspect;
/// Names of modes and reasons as the tool prints them.
mod names;
/// A log file read into memory, and how much of it was valid.
mod read;
/// The transitions of the bang-bang laws and their switching-phase errors.
mod switching;

pub use diff::diff;
pub use export::export_csv;
pub use gaps::{Gap, gaps, tick_steps_back};
pub use inspect::inspect;
pub use names::{mode_name, reason_name};
pub use read::{Completeness, Log, LogError};
pub use switching::{Switch, switches};

#[cfg(test)]
mod tests;
