//! What a run leaves behind: `timeseries.csv` and `summary.json`, the SVG figures, the
//! ULog file, all written into an output folder that is complete or absent.

/// Long series reduced to bucket means with their min/max envelope, for drawing.
pub mod decimate;
/// The controller's decisions a reader looks for: mode changes, refusals, faults.
pub mod events;
/// The figures of a run and of a command log.
pub mod figures;
/// Output folders that are complete or absent: staged, then moved into place.
pub mod output_folder;
/// SVG plots.
pub mod plot;
/// `timeseries.csv` rows, `summary.json`, secular rates.
pub mod report;
/// `report.html`: one self-contained page per run.
pub mod report_page;
/// Tick labels for people.
pub mod ticks;
/// A run or a command log as a ULog file (PX4's log format: pyulog, PlotJuggler).
pub mod ulog;
