//! Reading winch command logs: inspect, export, plot and diff.
//!
//! The bytes are decoded by the flight code's own decoder (`tether_controller::log`), so
//! the ground tool reads exactly the layout the controller writes. A log is read up to
//! its end: a damaged record is skipped and reported by byte range, the reader
//! resynchronises on the next record's sync word and keeps every valid record, never a
//! crash. Every subcommand reads a file a chunk at a time (`Stream`): memory is flat
//! in the log's length.

/// Every tick's commanded rate rebuilt from the law records.
mod commands;
/// `diff`: two logs compared byte for byte.
mod diff;
/// `export`: a record as a CSV row.
mod export;
/// How a sequence gap reads.
mod gaps;
/// `inspect`: the log's header, counts, extremes and decisions as text.
mod inspect;
/// The fields of the header and the record, for comparing and printing their bytes.
mod layout;
/// Names of modes, reasons and faults, and exact times, as the tool prints them.
mod names;
/// A log read a chunk at a time, or a run's log in memory, and how much of it was valid.
mod read;
/// The transitions of the bang-bang laws and their switching-phase errors.
mod switching;

pub use commands::{RateExtremes, commanded_rates, ticks_covered};
pub use diff::{
    Change, Comparison, FieldDifference, RecordDifference, compare, compare_files, diff, diff_json,
};
pub use export::{CSV_HEADER, csv_row};
pub use gaps::Gap;
pub use inspect::{
    Details, Inspection, Inspector, details, inspect, inspect_json, inspect_stream, inspection,
    verdict,
};
pub use names::{fault_names, mode_name, reason_name, seconds};
pub use read::{CHUNK, Item, Log, LogError, Stream, Streamed, describe_damage};
pub use switching::{Switch, SwitchFinder, switches};

#[cfg(test)]
mod tests;
