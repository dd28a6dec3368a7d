//! What a run leaves behind: `timeseries.csv` and `summary.json`, the SVG figures, the
//! ULog file, all written into an output folder that is complete or absent.

/// The figures of a run and of a command log.
pub mod figures;
/// Output folders that are complete or absent: staged, then moved into place.
pub mod output_folder;
/// SVG plots.
pub mod plot;
/// `timeseries.csv` rows, `summary.json`, secular rates.
pub mod report;
/// A run or a command log as a ULog file (PX4's log format: pyulog, PlotJuggler).
pub mod ulog;
