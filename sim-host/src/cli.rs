//! The `tether-sim` command line: the shape users script against.
//!
//! `main.rs` parses these types and calls [`crate::app`]; everything a command does lives
//! in the library so the cross-crate tests run the same code.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Software-in-the-loop simulator, log inspector and Monte Carlo driver of the tidal-tether
/// flight controller.
#[derive(Debug, Parser)]
#[command(name = "tether-sim", version = crate::VERSION, about, long_about = None, after_help = EXIT_CODES)]
pub struct Cli {
    /// How much to print.
    #[command(flatten)]
    pub verbosity: VerbosityArgs,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// `-q` and `-v`, accepted before or after the subcommand.
#[derive(Debug, Args)]
pub struct VerbosityArgs {
    /// Quiet: print only errors and the outcome line (for `log`: the verdict line;
    /// `log export` still writes its records).
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Verbose: also print progress and every decision of the controller (on stderr);
    /// `log inspect` adds every decision, gap, transition and damaged span, `log diff`
    /// every differing field.
    #[arg(short, long, global = true)]
    pub verbose: bool,
}

/// How much a command prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Verbosity {
    /// Errors and the outcome line only (`-q`).
    Quiet,
    /// The summary, notes and a progress bar for long runs (the default).
    Normal,
    /// Also progress of every stage and the controller's decisions (`-v`).
    Verbose,
}

impl VerbosityArgs {
    /// The level the flags ask for.
    pub fn level(&self) -> Verbosity {
        match (self.quiet, self.verbose) {
            (true, _) => Verbosity::Quiet,
            (false, true) => Verbosity::Verbose,
            (false, false) => Verbosity::Normal,
        }
    }
}

/// The exit codes, as `--help` shows them (the values are `app::exit_code`'s).
pub const EXIT_CODES: &str = "\
Exit codes:
  0    nominal: the command did what was asked; every commanded maneuver flew as commanded
  1    ran, outcome not nominal: a law refused or stopped, safe mode, the surface reached,
       an averaged propagation stopped, a campaign with such a run; `log diff`: logs differ
  2    usage error (the command line could not be parsed)
  3    invalid input: scenario, log, shard file, option value, a non-empty --out;
       `log export` of a damaged log (the valid records are written, the damage on stderr)
  4    I/O failure: a file or the link to the target could not be read or written
  5    internal error (please report it)
  130  interrupted by SIGINT or SIGTERM: what was flown is written, marked interrupted";

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Fly a scenario closed-loop: plant, sensors, the real controller, winch; write the
    /// report into DIR.
    Run(RunArgs),
    /// List the built-in scenarios, one line each.
    Scenarios {
        /// Print a JSON array of `{name, description}` instead.
        #[arg(long)]
        json: bool,
    },
    /// Print a built-in scenario as TOML, to copy and edit.
    Scenario {
        /// Name of the built-in scenario.
        name: String,
    },
    /// Read a winch command log written by a run or downlinked from orbit.
    #[command(subcommand)]
    Log(LogCommand),
    /// Monte Carlo campaign over a scenario's dispersions (`montecarlo merge` joins the
    /// shards of one).
    Montecarlo(MonteCarloArgs),
    /// Rebuild `report.html` of an output folder from the files in it.
    Report {
        /// The output folder of a `run` or `pil`.
        dir: PathBuf,
    },
    /// Print a shell completion script: `tether-sim completions bash > tether-sim.bash`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Fly a scenario processor-in-the-loop: the controller on the `pil` firmware under
    /// QEMU (mps2-an386), the plant here; the same report as `run` plus `pil.json`.
    Pil(PilArgs),
}

/// Which models a run integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelChoice {
    /// The full dynamics (Eqs 4–6) in the loop with the controller.
    Full,
    /// The averaged model (Eqs 27–29) under the same tether schedule, open loop.
    Averaged,
    /// Both: the closed-loop full run and the averaged prediction beside it.
    Both,
}

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// A built-in scenario name or a scenario TOML file.
    pub scenario: String,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Override the scenario's duration, s.
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Which models to run.
    #[arg(long, value_enum, default_value_t = ModelChoice::Both)]
    pub model: ModelChoice,
    /// One `timeseries.csv` row every this many seconds (0: every tick). Default: the
    /// finest of every tick, 0.1, 1, 10, 60, 600 or 3 600 s that keeps the file within
    /// 50 000 rows (every tick for an hour at 10 Hz, 10 s for a day, 60 s for a month).
    #[arg(long)]
    pub sample_s: Option<f64>,
    /// Replace the contents of a non-empty `--out` (refused otherwise).
    #[arg(long)]
    pub replace: bool,
    /// Print the summary as JSON (`summary.json`'s content) instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Fly run K of a Monte Carlo campaign bit for bit: the campaign's seed (with
    /// `--campaign-run`).
    #[arg(long, requires = "campaign_run", conflicts_with = "seed")]
    pub campaign_seed: Option<u64>,
    /// Fly run K (0-based) of the campaign seeded `--campaign-seed`, with its dispersions.
    #[arg(long, requires = "campaign_seed")]
    pub campaign_run: Option<u32>,
}

/// Arguments of `pil`.
#[derive(Debug, Args)]
pub struct PilArgs {
    /// A built-in scenario name or a scenario TOML file.
    pub scenario: String,
    /// The `pil` firmware ELF (`hil-shim/firmware`,
    /// `target/thumbv7em-none-eabihf/release/pil`).
    #[arg(long)]
    pub firmware: PathBuf,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Override the scenario's duration, s.
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Put one bad frame on the line before every N-th tick's frame (flipped bit, cut
    /// frame, garbage burst in turn); the run fails unless the target rejects each.
    #[arg(long)]
    pub corrupt_every: Option<u64>,
    /// One `timeseries.csv` row every this many seconds (0: every tick); default as `run`.
    #[arg(long)]
    pub sample_s: Option<f64>,
    /// Replace the contents of a non-empty `--out` (refused otherwise).
    #[arg(long)]
    pub replace: bool,
}

/// `log` subcommands.
#[derive(Debug, Subcommand)]
pub enum LogCommand {
    /// Header, configuration, counts, extremes, switching-phase errors, gaps, overflow,
    /// every damaged byte range.
    Inspect {
        /// The command log file.
        file: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Every record on stdout: as CSV, or as a ULog file (pyulog, PlotJuggler, Flight
    /// Review).
    #[command(group = clap::ArgGroup::new("format").required(true).args(["csv", "ulog"]))]
    Export {
        /// The command log file.
        file: PathBuf,
        /// Write CSV, one line per record.
        #[arg(long)]
        csv: bool,
        /// Write ULog (binary): every record as a `winch_command` message, the
        /// configuration as parameters, every decision as a logged string.
        #[arg(long)]
        ulog: bool,
    },
    /// SVG plots of the commands, modes and switching phases.
    Plot {
        /// The command log file.
        file: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Every byte of two logs compared: the header by field, the records aligned by
    /// sequence number (inserted, missing, changed, damaged), exit 1 if they differ.
    Diff {
        /// First log.
        a: PathBuf,
        /// Second log.
        b: PathBuf,
        /// Print the comparison as JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Arguments of `montecarlo`: a campaign, or the `merge` subcommand.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct MonteCarloArgs {
    /// `merge`: join shard results (its own options, see `montecarlo merge --help`).
    #[command(subcommand)]
    pub merge: Option<MonteCarloCommand>,
    /// The campaign to fly.
    #[command(flatten)]
    pub campaign: CampaignArgs,
}

/// Subcommands of `montecarlo`.
#[derive(Debug, Subcommand)]
pub enum MonteCarloCommand {
    /// Join the shard results of one campaign (every run exactly once) into its
    /// `campaign.json`.
    Merge(MergeArgs),
}

/// Arguments of `montecarlo merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard result files (`shard-K-of-N.json`), every shard of the campaign.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder for `campaign.json`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of a Monte Carlo campaign.
#[derive(Debug, Args)]
pub struct CampaignArgs {
    /// A built-in scenario name or a scenario file (`./merge` for a file named so).
    #[arg(required = true)]
    pub scenario: Option<String>,
    /// Number of runs in the whole campaign.
    #[arg(long, default_value_t = 16)]
    pub runs: u32,
    /// Campaign seed: run i draws from a stream derived from (seed, i).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run only shard K of N (1-based), e.g. `--shard 3/8` for a batch array job.
    #[arg(long)]
    pub shard: Option<String>,
    /// Override the scenario's duration, s.
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Output folder for the campaign summary and shard result; finished runs are kept
    /// in its `runs/` as they finish, and the same command resumes an interrupted
    /// campaign.
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
}
