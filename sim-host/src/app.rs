//! What each `tether-sim` command does; `main.rs` only parses and reports errors.

use crate::averaged::prediction;
use crate::cli::{
    CampaignArgs, Command, LogCommand, MergeArgs, ModelChoice, MonteCarloArgs, MonteCarloCommand,
    PilArgs, RunArgs, Verbosity,
};
use crate::logbook::{self, Log};
use crate::montecarlo::{self, Shard, ShardResult};
use crate::outcome::Outcome;
use crate::output::events;
use crate::output::figures::{self, RunData};
use crate::output::output_folder::{OutputError, OutputFolder};
use crate::output::plot;
use crate::output::report::{self, Summary};
use crate::output::report_page::{self, ReportError};
use crate::output::ulog;
use crate::scenario::{self, Scenario};
use crate::sil::{self, Flight, Row, RunOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use tether_controller::log::Header;

/// Process exit codes of `tether-sim` (the README and `--help` list them).
pub mod exit_code {
    /// The command did what was asked; a run flew every commanded maneuver as commanded.
    pub const NOMINAL: u8 = 0;
    /// The command ran and its answer is "no": a run's outcome is not nominal (a law
    /// refused or stopped, safe mode, the surface, an averaged propagation that stopped),
    /// a Monte Carlo campaign with any such run, two logs that differ.
    pub const NOT_NOMINAL: u8 = 1;
    /// The command line could not be parsed (clap's usage error).
    pub const USAGE: u8 = 2;
    /// The input is invalid: a scenario, a log, a shard file, a `--shard` or `--out`.
    pub const INVALID_INPUT: u8 = 3;
    /// A file or the link to the target could not be read or written.
    pub const IO: u8 = 4;
    /// An internal error: the product failed where it should not (please report it).
    pub const INTERNAL: u8 = 5;
    /// The run was interrupted by SIGINT or SIGTERM (what was flown is written, marked
    /// interrupted).
    pub const INTERRUPTED: u8 = 130;
}

/// What a command that ran to its end reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finished {
    /// Everything as asked (exit 0).
    Nominal,
    /// It ran; the outcome is not nominal (exit 1).
    NotNominal,
    /// Stopped by a signal; the outputs hold what was done (exit 130).
    Interrupted,
}

impl Finished {
    /// The process exit code.
    pub fn exit_code(self) -> u8 {
        match self {
            Self::Nominal => exit_code::NOMINAL,
            Self::NotNominal => exit_code::NOT_NOMINAL,
            Self::Interrupted => exit_code::INTERRUPTED,
        }
    }

    fn of(outcome: &Outcome) -> Self {
        match outcome {
            Outcome::Nominal => Self::Nominal,
            Outcome::Interrupted { .. } => Self::Interrupted,
            Outcome::LawRefused { .. }
            | Outcome::LawStopped { .. }
            | Outcome::SafeMode { .. }
            | Outcome::SurfaceReached { .. }
            | Outcome::PlantStopped { .. }
            | Outcome::AveragedStopped { .. } => Self::NotNominal,
        }
    }
}

/// Set by SIGINT or SIGTERM: runs stop at their next tick and write what was flown.
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Installs the SIGINT/SIGTERM handler once per process (later calls keep the first).
fn catch_signals() -> &'static AtomicBool {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        // A process that cannot install it (a handler already set by an embedding
        // program) still runs; it only cannot be interrupted cleanly.
        let _ = ctrlc::set_handler(|| INTERRUPT.store(true, Ordering::Relaxed));
    });
    &INTERRUPT
}

/// Writes `text` to stdout; a reader that went away (`| head`) ends the output quietly.
fn emit(text: &str) -> Result<(), AppError> {
    emit_bytes(text.as_bytes())
}

/// Writes `bytes` to stdout, as [`emit`].
fn emit_bytes(bytes: &[u8]) -> Result<(), AppError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(AppError::Io {
            path: PathBuf::from("<stdout>"),
            source: e,
        }),
        Ok(()) | Err(_) => Ok(()),
    }
}

/// Any failure of a command, with the context a user needs to fix it.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// The scenario could not be found, parsed or validated.
    #[error("scenario {source_name}: {error}")]
    Scenario {
        /// The name or file given.
        source_name: String,
        /// What was wrong.
        error: scenario::ScenarioError,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The run could not start.
    #[error(transparent)]
    Run(#[from] sil::RunError),
    /// A log could not be read.
    #[error(transparent)]
    Log(#[from] logbook::LogError),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] plot::PlotError),
    /// A campaign or merge was refused.
    #[error(transparent)]
    Campaign(#[from] montecarlo::CampaignError),
    /// The kept runs of a campaign could not be used.
    #[error(transparent)]
    Store(#[from] montecarlo::StoreError),
    /// A shard file is not a shard result.
    #[error("{path}: not a shard result: {source}")]
    Shard {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// A value could not be encoded (TOML, JSON, CSV) for this file.
    #[error("{path}: cannot encode: {source}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's error (TOML, JSON or CSV).
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A command-line option has a value outside its range.
    #[error("{option} = {value}: allowed {allowed}")]
    Option {
        /// The option.
        option: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The output folder could not be prepared or put in place.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `report.html` could not be built.
    #[error(transparent)]
    Report(#[from] ReportError),
}

impl AppError {
    /// The process exit code of this failure ([`exit_code`]).
    pub fn exit_code(&self) -> u8 {
        use exit_code::{INTERNAL, INVALID_INPUT, IO};
        match self {
            Self::Scenario { .. }
            | Self::Campaign(_)
            | Self::Shard { .. }
            | Self::Option { .. } => INVALID_INPUT,
            Self::Io { .. } | Self::Plot(_) => IO,
            Self::Run(e) => match e {
                sil::RunError::FlightComputer(_) => IO,
                sil::RunError::Plant(_) | sil::RunError::Config(_) | sil::RunError::Sensor(_) => {
                    INVALID_INPUT
                }
            },
            Self::Log(e) => match e {
                logbook::LogError::Io { .. } => IO,
                logbook::LogError::Header { .. } | logbook::LogError::Damaged { .. } => {
                    INVALID_INPUT
                }
            },
            Self::Output(e) => match e {
                OutputError::NotEmpty(_) | OutputError::NotAFolder(_) => INVALID_INPUT,
                OutputError::Io { .. } => IO,
            },
            Self::Store(e) => match e {
                montecarlo::StoreError::OtherCampaign(_) => INVALID_INPUT,
                montecarlo::StoreError::File { .. } => IO,
            },
            Self::Report(e) => match e {
                ReportError::Io { .. } => IO,
                ReportError::Summary { .. } | ReportError::NotARun(_) => INVALID_INPUT,
            },
            Self::Encode { .. } => INTERNAL,
        }
    }
}

impl From<crate::ParamError> for AppError {
    fn from(error: crate::ParamError) -> Self {
        Self::Run(sil::RunError::Plant(error))
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> AppError + '_ {
    move |source| AppError::Io {
        path: path.to_owned(),
        source,
    }
}

fn encoding<E: std::error::Error + Send + Sync + 'static>(
    path: &Path,
) -> impl FnOnce(E) -> AppError + '_ {
    move |e| AppError::Encode {
        path: path.to_owned(),
        source: Box::new(e),
    }
}

fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), AppError> {
    std::fs::write(path, bytes).map_err(io(path))
}

/// Writes `value` as pretty JSON with a final newline.
fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), AppError> {
    let json = serde_json::to_string_pretty(value).map_err(encoding(path))?;
    write(path, json + "\n")
}

/// Runs one command, printing as much as `verbosity` asks.
///
/// # Errors
/// [`AppError`] with the context of the failure.
pub fn execute(command: &Command, verbosity: Verbosity) -> Result<Finished, AppError> {
    match command {
        Command::Run(args) => run(args, verbosity),
        Command::Scenarios { json } => {
            let list: Vec<(&str, String)> = scenario::BUILTIN
                .iter()
                .map(|(name, toml)| {
                    let description = Scenario::from_toml(toml)
                        .map(|s| s.description)
                        .unwrap_or_default();
                    (*name, description)
                })
                .collect();
            let text = if *json {
                let items: Vec<serde_json::Value> = list
                    .iter()
                    .map(|(name, description)| {
                        serde_json::json!({ "name": name, "description": description })
                    })
                    .collect();
                serde_json::to_string_pretty(&items).map_err(encoding(Path::new("<stdout>")))?
                    + "\n"
            } else {
                list.iter()
                    .map(|(name, description)| format!("{name:<18} {description}\n"))
                    .collect()
            };
            emit(&text)?;
            Ok(Finished::Nominal)
        }
        Command::Scenario { name } => {
            let text = scenario::builtin_text(name).map_err(|error| AppError::Scenario {
                source_name: name.clone(),
                error,
            })?;
            emit(text)?;
            Ok(Finished::Nominal)
        }
        Command::Log(cmd) => log(cmd, verbosity),
        Command::Montecarlo(args) => montecarlo_command(args, verbosity),
        Command::Pil(args) => pil(args, verbosity),
        Command::Report { dir } => {
            let path = report_page::rebuild(dir)?;
            if verbosity > Verbosity::Quiet {
                emit(&format!("report written to {}\n", path.display()))?;
            }
            Ok(Finished::Nominal)
        }
        Command::Completions { shell } => {
            let mut script = Vec::new();
            let mut cli = <crate::cli::Cli as clap::CommandFactory>::command();
            clap_complete::generate(*shell, &mut cli, "tether-sim", &mut script);
            emit_bytes(&script)?;
            Ok(Finished::Nominal)
        }
    }
}

/// A built-in scenario by name, or a scenario file. A built-in's name always means the
/// built-in, even when a file or folder of that name is in the working directory (write
/// `./NAME` for the file).
///
/// # Errors
/// [`AppError::Scenario`] or [`AppError::Io`].
pub fn load(name_or_file: &str) -> Result<Scenario, AppError> {
    let fail = |error| AppError::Scenario {
        source_name: name_or_file.to_owned(),
        error,
    };
    let is_builtin = scenario::BUILTIN
        .iter()
        .any(|(name, _)| *name == name_or_file);
    let path = Path::new(name_or_file);
    if !is_builtin && (path.extension().is_some_and(|e| e == "toml") || path.exists()) {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        Scenario::from_toml(&text).map_err(fail)
    } else {
        scenario::builtin(name_or_file).map_err(fail)
    }
}

/// The scenario with the command line's overrides; a shorter `--duration-s` drops the
/// telecommands and faults after the new end (returned, so the run can say so).
fn with_overrides(
    mut s: Scenario,
    duration_s: Option<f64>,
    seed: Option<u64>,
    verbosity: Verbosity,
) -> Result<(Scenario, Vec<f64>), AppError> {
    let mut dropped = Vec::new();
    if let Some(d) = duration_s {
        s.duration_s = d;
        dropped = s
            .telecommands
            .iter()
            .map(|tc| tc.at_s)
            .filter(|&t| t >= d)
            .collect();
        s.telecommands.retain(|tc| tc.at_s < d);
        s.faults.retain(|f| f.at_s < d);
    }
    if let Some(seed) = seed {
        s.seed = seed;
    }
    s.validate().map_err(|error| AppError::Scenario {
        source_name: s.name.clone(),
        error,
    })?;
    if !dropped.is_empty() && verbosity > Verbosity::Quiet {
        eprintln!(
            "note: {} telecommand(s) after the end of the run (at {dropped:?} s) not sent",
            dropped.len()
        );
    }
    Ok((s, dropped))
}

/// The sampling periods offered by default, s (0: every tick).
pub const SAMPLE_LADDER_S: [f64; 7] = [0.0, 0.1, 1.0, 10.0, 60.0, 600.0, 3_600.0];
/// Most rows the default sampling writes: a month at 60 s, about 15 MB of CSV.
pub const DEFAULT_MAX_ROWS: f64 = 50_000.0;

/// Sampling of `timeseries.csv`: `--sample-s` when given, else the finest period of
/// [`SAMPLE_LADDER_S`] that keeps the run within [`DEFAULT_MAX_ROWS`] rows (every tick
/// for an hour at 10 Hz, 10 s for a day, 60 s for a month).
pub fn sample_period_s(s: &Scenario, asked: Option<f64>) -> f64 {
    if let Some(p) = asked {
        return p;
    }
    let tick_s = s.tick_s();
    SAMPLE_LADDER_S
        .into_iter()
        .find(|&p| s.duration_s / p.max(tick_s) <= DEFAULT_MAX_ROWS)
        .unwrap_or(3_600.0)
}

/// `--sample-s` must be a finite period ≥ 0 (0: every tick).
fn check_sample(asked: Option<f64>) -> Result<(), AppError> {
    match asked {
        Some(p) if !(p.is_finite() && p >= 0.0) => Err(AppError::Option {
            option: "--sample-s",
            value: p.to_string(),
            allowed: "a finite period ≥ 0 s (0: every tick)",
        }),
        _ => Ok(()),
    }
}

fn progress_bar(s: &Scenario, verbosity: Verbosity) -> Option<indicatif::ProgressBar> {
    // Runs longer than a few seconds of wall time: about 2 simulated hours and up.
    (s.duration_s > 7_200.0 && verbosity > Verbosity::Quiet).then(|| {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {msg} [{bar:40}] {percent}% eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_message(s.name.clone());
        bar
    })
}

/// The scenario a `run` flies: as given, or run K of a campaign (`--campaign-seed`,
/// `--campaign-run`) with that run's dispersions, bit for bit as the campaign flew it.
fn scenario_of_run(args: &RunArgs, verbosity: Verbosity) -> Result<(Scenario, Vec<f64>), AppError> {
    let base = load(&args.scenario)?;
    match (args.campaign_seed, args.campaign_run) {
        (Some(seed), Some(run)) => {
            let (base, dropped) = with_overrides(base, args.duration_s, None, verbosity)?;
            let s = montecarlo::dispersed(&base, seed, run);
            s.validate().map_err(|error| AppError::Scenario {
                source_name: format!("{} run {run} of campaign seed {seed}", s.name),
                error,
            })?;
            Ok((s, dropped))
        }
        _ => with_overrides(base, args.duration_s, args.seed, verbosity),
    }
}

/// A progress line on stderr under `-v`.
fn say(verbosity: Verbosity, text: &str) {
    if verbosity == Verbosity::Verbose {
        eprintln!("{text}");
    }
}

/// Under `-v`: the controller's decisions, one line each, on stderr.
fn say_decisions(verbosity: Verbosity, flight: &Flight) {
    if verbosity == Verbosity::Verbose {
        eprint!("{}", events::listing(&flight.records, flight.tick_s));
    }
}

/// Flies the full model with a progress bar (and `-v`'s progress lines).
fn fly_full(
    s: &Scenario,
    args: &RunArgs,
    verbosity: Verbosity,
    interrupt: &'static AtomicBool,
) -> Result<Flight, AppError> {
    let sample_s = sample_period_s(s, args.sample_s);
    say(
        verbosity,
        &format!(
            "flying {}: {} s in ticks of {} s, one time-series row every {} s",
            s.name,
            s.duration_s,
            s.tick_s(),
            sample_s.max(s.tick_s())
        ),
    );
    let started = Instant::now();
    let bar = progress_bar(s, verbosity);
    let report = |x: f64| {
        if let Some(b) = &bar {
            b.set_position((x * 1000.0) as u64);
        }
    };
    let options = RunOptions {
        sample_period_s: sample_s,
        progress: Some(&report),
        interrupt: Some(interrupt),
    };
    let flight = sil::fly(s, &options)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let wall = started.elapsed().as_secs_f64();
    say(
        verbosity,
        &format!("flown in {wall:.1} s: {} ticks", flight.ticks),
    );
    say_decisions(verbosity, &flight);
    Ok(flight)
}

/// Prints a run's summary: the table, its outcome line alone (`-q`), or JSON.
fn print_summary(
    summary: &Summary,
    out: &Path,
    json: bool,
    verbosity: Verbosity,
) -> Result<(), AppError> {
    if json {
        let json = serde_json::to_string_pretty(summary).map_err(encoding(out))?;
        return emit(&(json + "\n"));
    }
    let table = report::summary_table(summary);
    if verbosity == Verbosity::Quiet {
        let outcome = table.lines().next().unwrap_or_default();
        return emit(&format!("{outcome}\n"));
    }
    emit(&table)?;
    emit(&format!("report written to {}\n", out.display()))
}

/// `tether-sim run`.
fn run(args: &RunArgs, verbosity: Verbosity) -> Result<Finished, AppError> {
    check_sample(args.sample_s)?;
    let (s, dropped) = scenario_of_run(args, verbosity)?;
    // Before anything is simulated: the folder must be writable and replaceable.
    let folder = OutputFolder::prepare(&args.out, args.replace)?;
    let interrupt = catch_signals();
    let started = Instant::now();
    let flight = match args.model {
        ModelChoice::Averaged => None,
        ModelChoice::Full | ModelChoice::Both => Some(fly_full(&s, args, verbosity, interrupt)?),
    };
    let prediction = if args.model == ModelChoice::Full {
        None
    } else {
        say(verbosity, "averaged model: propagating the modes flown");
        Some(prediction::of_scenario(&s, flight.as_ref())?)
    };
    let mut summary = report::summarize(
        &s,
        flight.as_ref(),
        prediction.as_ref(),
        started.elapsed().as_secs_f64(),
    )?;
    summary.telecommands_not_sent = dropped;
    say(
        verbosity,
        &format!("writing the output folder {}", args.out.display()),
    );
    let run = RunData {
        scenario: &s,
        flight: flight.as_ref(),
        prediction: prediction.as_ref(),
    };
    write_outputs(folder.path(), run, &summary)?;
    let out = folder.commit()?;
    print_summary(&summary, &out, args.json, verbosity)?;
    Ok(Finished::of(&summary.outcome))
}

/// `tether-sim pil`: the full model in the loop with the controller on QEMU; the outputs
/// of `run --model full` plus `pil.json` (the target's link health, the corruption
/// injected, the drained records, the lockstep rate) and `pil-defmt.log` (the firmware's
/// defmt log, decoded against the ELF's defmt table).
fn pil(args: &PilArgs, verbosity: Verbosity) -> Result<Finished, AppError> {
    check_sample(args.sample_s)?;
    let (s, dropped) =
        with_overrides(load(&args.scenario)?, args.duration_s, args.seed, verbosity)?;
    let folder = OutputFolder::prepare(&args.out, args.replace)?;
    let bar = progress_bar(&s, verbosity);
    let report = |x: f64| {
        if let Some(b) = &bar {
            b.set_position((x * 1000.0) as u64);
        }
    };
    let options = RunOptions {
        sample_period_s: sample_period_s(&s, args.sample_s),
        progress: Some(&report),
        interrupt: Some(catch_signals()),
    };
    let run = sil::pil::fly_on_qemu(&args.firmware, &s, &options, args.corrupt_every)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut summary = report::summarize(&s, Some(&run.flight), None, run.link.wall_s)?;
    summary.telecommands_not_sent = dropped;
    let dir = folder.path();
    let data = RunData {
        scenario: &s,
        flight: Some(&run.flight),
        prediction: None,
    };
    write_outputs(dir, data, &summary)?;
    write_json(&dir.join("pil.json"), &run.link)?;
    let defmt_log = dir.join("pil-defmt.log");
    run.write_defmt_log(dir).map_err(io(&defmt_log))?;
    let out = folder.commit()?;
    if verbosity == Verbosity::Quiet {
        print_summary(&summary, &out, false, verbosity)?;
        return Ok(Finished::of(&summary.outcome));
    }
    emit(&report::summary_table(&summary))?;
    let (link, rx) = (&run.link, &run.link.end.health.rx);
    emit(&format!(
        "pil: {} ticks in {:.1} s ({:.0} ticks/s), {} bad frames injected and rejected, \
         {} frames accepted, {} records drained at the end\n",
        link.ticks,
        link.wall_s,
        link.ticks_per_wall_s,
        link.end.injected,
        rx.accepted,
        link.end.drained_records
    ))?;
    emit(&format!("report written to {}\n", out.display()))?;
    Ok(Finished::of(&summary.outcome))
}

/// Writes scenario.toml, timeseries.csv, averaged.csv, commands.log, run.ulg, the plots,
/// report.html and (last) summary.json into `dir`.
///
/// # Errors
/// [`AppError::Io`], [`AppError::Plot`] or [`AppError::Report`].
pub fn write_outputs(dir: &Path, run: RunData<'_>, summary: &Summary) -> Result<(), AppError> {
    let (s, flight, prediction) = (run.scenario, run.flight, run.prediction);
    let toml_path = dir.join("scenario.toml");
    let toml = s.to_toml().map_err(encoding(&toml_path))?;
    write(&toml_path, toml)?;
    if let Some(f) = flight {
        write(&dir.join("commands.log"), &f.log)?;
        write_csv(&dir.join("timeseries.csv"), &f.rows)?;
        // The header from the bytes; the records are the run's own, those the bytes encode
        // (decoding them again would hold a second copy of every record).
        let header = Header::decode(&f.log).map_err(|error| logbook::LogError::Header {
            path: "commands.log".into(),
            error,
        })?;
        let outcome = summary.outcome.to_string();
        let about = ulog::About {
            scenario: &s.name,
            outcome: &outcome,
        };
        let bytes = ulog::encode(about, &header, &f.records, &f.rows, f.tick_s);
        write(&dir.join("run.ulg"), bytes)?;
    }
    if let Some(p) = prediction {
        let mut text = String::from("t_s,a_m,e,omega_rad\n");
        for (t, el) in &p.history {
            text += &format!(
                "{t},{},{},{}\n",
                el.semi_major_axis_m, el.eccentricity, el.arg_perigee_rad
            );
        }
        write(&dir.join("averaged.csv"), text)?;
    }
    figures::of_run(dir, run)?;
    report_page::write(dir, summary)?;
    // Last: a summary on disk means every other file was written.
    write_json(&dir.join("summary.json"), summary)
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), AppError> {
    // A CSV error that is an I/O error (a full disk) is reported as one, not as an
    // encoding failure.
    let csv_error = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(source) => AppError::Io {
            path: path.to_owned(),
            source,
        },
        other => AppError::Encode {
            path: path.to_owned(),
            source: format!("CSV: {other:?}").into(),
        },
    };
    let mut writer = csv::Writer::from_path(path).map_err(csv_error)?;
    for row in rows {
        writer.serialize(row).map_err(csv_error)?;
    }
    writer.flush().map_err(io(path))
}

/// Bytes of output `log export` gathers before writing them out.
const OUT_BATCH: usize = 1 << 16;

/// `tether-sim log ...`: `-q` prints errors and the verdict line only, `-v` adds every
/// decision, gap, transition and damaged span (`inspect`), every differing field
/// (`diff`), and what was read and written (`export`, `plot`, on stderr).
fn log(cmd: &LogCommand, verbosity: Verbosity) -> Result<Finished, AppError> {
    match cmd {
        LogCommand::Inspect { file, json } => {
            // In bounded memory: one pass; `-v`'s decisions found as the records pass.
            let mut decisions = Vec::new();
            let stream = logbook::Stream::open(file, logbook::CHUNK)?;
            let mut events =
                events::EventFinder::new(f64::from(stream.header().tick_period_us) * 1e-6);
            let verbose = verbosity == Verbosity::Verbose && !*json;
            let (i, details) = logbook::inspect_stream(stream, |r| {
                if verbose {
                    decisions.extend(events.push(r));
                }
            })?;
            let text = match verbosity {
                _ if *json => logbook::inspect_json(&i),
                Verbosity::Quiet => format!("{}: {}\n", file.display(), logbook::verdict(&i)),
                Verbosity::Normal => logbook::inspect(&i),
                Verbosity::Verbose => {
                    logbook::inspect(&i)
                        + &logbook::details(&details)
                        + &events::listing_of(i.records, &decisions)
                }
            };
            emit(&text)?;
        }
        LogCommand::Export { file, ulog, .. } => {
            // In bounded memory: the records written out a batch at a time as they are read.
            let stream = logbook::Stream::open(file, logbook::CHUNK)?;
            let header = *stream.header();
            let tick_s = f64::from(header.tick_period_us) * 1e-6;
            let name = file.display().to_string();
            let mut encoder = ulog.then(|| {
                let about = ulog::About {
                    scenario: &name,
                    outcome: "command log only (no run outcome)",
                };
                ulog::Encoder::new(about, &header, tick_s)
            });
            let mut csv = String::new();
            if encoder.is_none() {
                csv.push_str(logbook::CSV_HEADER);
            }
            let mut written = Ok(());
            let (i, details) = logbook::inspect_stream(stream, |r| {
                if let Some(e) = encoder.as_mut() {
                    e.record(r);
                } else {
                    logbook::csv_row(&mut csv, r, header.tick_period_us);
                }
                if written.is_ok()
                    && csv.len() + encoder.as_ref().map_or(0, |e| e.pending()) >= OUT_BATCH
                {
                    written = match encoder.as_mut() {
                        Some(e) => emit_bytes(&e.take()),
                        None => emit(&std::mem::take(&mut csv)),
                    };
                }
            })?;
            written?;
            match encoder {
                Some(e) => emit_bytes(&e.finish())?,
                None => emit(&csv)?,
            }
            say(
                verbosity,
                &format!(
                    "exported {} records of {} ({})",
                    i.records,
                    file.display(),
                    logbook::verdict(&i)
                ),
            );
            if !details.damage.is_empty() {
                let damage = details.damage;
                return Err(logbook::LogError::Damaged { path: name, damage }.into());
            }
        }
        LogCommand::Plot { file, out } => {
            // In bounded memory: the time span from the file's ends, then one pass.
            let (header, ticks) = Log::tick_span(file)?;
            let tick_s = f64::from(header.tick_period_us) * 1e-6;
            let mut figure = figures::LogFigure::new(tick_s, ticks);
            let read = Log::for_each(file, |r| figure.push(r))?;
            say(
                verbosity,
                &format!(
                    "{}: {} bytes, {} records, {} damaged spans",
                    file.display(),
                    read.file_bytes,
                    read.records,
                    read.damage.len()
                ),
            );
            std::fs::create_dir_all(out).map_err(io(out))?;
            figure.draw(out)?;
            if verbosity > Verbosity::Quiet {
                emit(&format!(
                    "plot written to {}\n",
                    out.join("log.svg").display()
                ))?;
            }
        }
        LogCommand::Diff { a, b, json } => {
            let all = *json || verbosity == Verbosity::Verbose;
            let c = logbook::compare_files(a, b, all)?;
            if *json {
                emit(&logbook::diff_json(&c))?;
            } else {
                let text = logbook::diff(&c).unwrap_or_else(|| "identical".to_owned());
                match verbosity {
                    Verbosity::Quiet => emit(&format!("{}\n", text.lines().next().unwrap_or("")))?,
                    Verbosity::Normal | Verbosity::Verbose => emit(&format!("{text}\n"))?,
                }
            }
            if !c.identical {
                return Ok(Finished::NotNominal);
            }
        }
    }
    Ok(Finished::Nominal)
}

/// `tether-sim montecarlo merge FILES --out DIR`.
fn merge_command(args: &MergeArgs, verbosity: Verbosity) -> Result<Finished, AppError> {
    let mut shards = Vec::new();
    for path in &args.shards {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        let shard: ShardResult = serde_json::from_str(&text).map_err(|source| AppError::Shard {
            path: path.clone(),
            source,
        })?;
        shards.push(shard);
    }
    let summary = montecarlo::merge(&shards)?;
    std::fs::create_dir_all(&args.out).map_err(io(&args.out))?;
    write_campaign(&args.out, &summary, verbosity)
}

/// One campaign run, as a Monte Carlo worker flies it: the drawn scenario validated like
/// a scenario file, then flown with the full model; any refusal is the run's failure.
fn fly_campaign_run(s: &Scenario, interrupt: &AtomicBool) -> Result<Summary, String> {
    s.validate()
        .map_err(|e| format!("dispersed scenario refused: {e}"))?;
    let started = Instant::now();
    let options = RunOptions {
        sample_period_s: s.duration_s,
        progress: None,
        interrupt: Some(interrupt),
    };
    let flight = sil::fly(s, &options).map_err(|e| e.to_string())?;
    report::summarize(s, Some(&flight), None, started.elapsed().as_secs_f64())
        .map_err(|e| e.to_string())
}

/// Flies `todo` on every core, keeping each finished run in `store` as it finishes;
/// returns the runs flown to their end (an interrupted run is neither kept nor returned)
/// and whether a signal stopped the campaign.
fn fly_and_keep(
    base: &Scenario,
    seed: u64,
    todo: &[u32],
    store: &montecarlo::RunStore,
    verbosity: Verbosity,
) -> Result<(Vec<montecarlo::RunResult>, bool), AppError> {
    let interrupt = catch_signals();
    let fly = |s: &Scenario| fly_campaign_run(s, interrupt);
    let bar = if verbosity == Verbosity::Quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(todo.len() as u64)
    };
    let keep_failure = std::sync::Mutex::new(None);
    let done = |r: &montecarlo::RunResult| {
        bar.inc(1);
        if r.is_interrupted() {
            return;
        }
        if let Err(e) = store.keep(r)
            && let Ok(mut first) = keep_failure.lock()
        {
            first.get_or_insert(e);
        }
    };
    let flown = montecarlo::run_parallel(base, seed, todo, &fly, &done, interrupt);
    bar.finish_and_clear();
    if let Some(e) = keep_failure.into_inner().ok().flatten() {
        return Err(e.into());
    }
    let interrupted =
        flown.iter().any(montecarlo::RunResult::is_interrupted) || flown.len() < todo.len();
    let complete = flown.into_iter().filter(|r| !r.is_interrupted()).collect();
    Ok((complete, interrupted))
}

/// `tether-sim montecarlo ...` (and `montecarlo merge FILES`). Every finished run is
/// kept in `OUT/runs/` as it finishes; the same command again resumes an interrupted
/// campaign, flying only the runs not kept yet.
fn montecarlo_command(args: &MonteCarloArgs, verbosity: Verbosity) -> Result<Finished, AppError> {
    match (&args.merge, &args.campaign) {
        (Some(MonteCarloCommand::Merge(merge)), _) => merge_command(merge, verbosity),
        (
            None,
            CampaignArgs {
                scenario: Some(scenario),
                out: Some(out),
                ..
            },
        ) => campaign_command(&args.campaign, scenario, out, verbosity),
        // clap requires both without a subcommand; a caller that builds the arguments
        // by hand gets the usage error the command line would.
        (None, _) => Err(AppError::Option {
            option: "montecarlo",
            value: "no scenario or no --out".to_owned(),
            allowed: "a scenario and --out DIR, or `montecarlo merge SHARD.json... --out DIR`",
        }),
    }
}

/// A campaign (or one shard of it).
fn campaign_command(
    args: &CampaignArgs,
    scenario: &str,
    out: &Path,
    verbosity: Verbosity,
) -> Result<Finished, AppError> {
    let (base, _) = with_overrides(load(scenario)?, args.duration_s, None, verbosity)?;
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or(Shard::WHOLE);
    let fingerprint = montecarlo::fingerprint(&base.to_toml().map_err(encoding(out))?);
    let store = montecarlo::RunStore::open(out, &fingerprint, args.runs, args.seed)?;
    let indices: Vec<u32> = shard.runs(args.runs).collect();
    let mut results = store.load(&indices)?;
    let todo: Vec<u32> = indices
        .iter()
        .copied()
        .filter(|i| !results.iter().any(|r| r.run == *i))
        .collect();
    if !results.is_empty() && verbosity > Verbosity::Quiet {
        eprintln!(
            "resuming: {} of {} runs of this shard already kept in {}",
            results.len(),
            indices.len(),
            store.path().display()
        );
    }
    say(
        verbosity,
        &format!("flying {} runs of {} on every core", todo.len(), base.name),
    );
    let (flown, interrupted) = fly_and_keep(&base, args.seed, &todo, &store, verbosity)?;
    results.extend(flown);
    results.sort_by_key(|r| r.run);
    if interrupted {
        emit(&format!(
            "INTERRUPTED: {} of {} runs of this shard kept in {}; the same command resumes\n",
            results.len(),
            indices.len(),
            store.path().display()
        ))?;
        return Ok(Finished::Interrupted);
    }
    let result = ShardResult {
        version: crate::VERSION.to_owned(),
        scenario: base.name.clone(),
        scenario_fingerprint: fingerprint,
        runs: args.runs,
        seed: args.seed,
        shard,
        outcomes: results,
    };
    write_shard(out, &result, verbosity)
}

/// Writes `shard-K-of-N.json` (atomically); a whole campaign also gets its summary.
fn write_shard(
    out: &Path,
    result: &ShardResult,
    verbosity: Verbosity,
) -> Result<Finished, AppError> {
    let shard = result.shard;
    let path = out.join(format!("shard-{}-of-{}.json", shard.index, shard.count));
    let json = serde_json::to_string_pretty(result).map_err(encoding(&path))? + "\n";
    crate::output::output_folder::write_atomically(&path, json.as_bytes()).map_err(io(&path))?;
    if shard == Shard::WHOLE {
        if verbosity > Verbosity::Quiet {
            emit(&format!("shard result written to {}\n", path.display()))?;
        }
        let summary = montecarlo::merge(std::slice::from_ref(result))?;
        return write_campaign(out, &summary, verbosity);
    }
    let nominal = result
        .outcomes
        .iter()
        .all(montecarlo::RunResult::is_nominal);
    let line = format!(
        "{}: shard {} of {}, {} runs; result written to {}\n",
        if nominal { "NOMINAL" } else { "NOT NOMINAL" },
        shard.index,
        shard.count,
        result.outcomes.len(),
        path.display()
    );
    emit(&line)?;
    Ok(if nominal {
        Finished::Nominal
    } else {
        Finished::NotNominal
    })
}

fn write_campaign(
    out: &Path,
    summary: &montecarlo::CampaignSummary,
    verbosity: Verbosity,
) -> Result<Finished, AppError> {
    let path = out.join("campaign.json");
    write_json(&path, summary)?;
    if verbosity == Verbosity::Quiet {
        emit(&format!("{}\n", campaign_outcome(summary)))?;
    } else {
        emit(&montecarlo::campaign_table(summary))?;
        emit(&format!("campaign summary written to {}\n", path.display()))?;
    }
    Ok(if summary.all_nominal() {
        Finished::Nominal
    } else {
        Finished::NotNominal
    })
}

/// The campaign's outcome in one line (what `-q` prints).
fn campaign_outcome(summary: &montecarlo::CampaignSummary) -> String {
    let nominal = summary.outcomes.get("nominal").copied().unwrap_or(0);
    let verdict = if summary.all_nominal() {
        "NOMINAL"
    } else {
        "NOT NOMINAL"
    };
    format!(
        "{verdict}: campaign {}, {nominal} of {} runs nominal",
        summary.scenario, summary.runs
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default sampling keeps every run within the row budget and samples as finely
    /// as that allows: every tick for an hour at 10 Hz, 0.1 s for an hour at 1 kHz (it
    /// wrote 988 MB of CSV every tick), 10 s for a day, 60 s for a month.
    #[test]
    // The periods are exact constants of the ladder, returned as they are.
    #[allow(clippy::float_cmp)]
    fn default_sampling_keeps_the_row_budget() {
        let mut s = scenario::builtin("raise-apsides").unwrap();
        let cases = [
            (10, 3_600.0, 0.0),
            (1_000, 3_600.0, 0.1),
            (10, 86_400.0, 10.0),
        ];
        for (hz, duration_s, expected) in cases {
            s.controller.tick_period_us = 1_000_000 / hz;
            s.duration_s = duration_s;
            assert_eq!(
                sample_period_s(&s, None),
                expected,
                "{hz} Hz, {duration_s} s"
            );
        }
        s.controller.tick_period_us = 100_000;
        s.duration_s = 30.0 * 86_400.0;
        let p = sample_period_s(&s, None);
        assert_eq!(p, 60.0);
        assert!(s.duration_s / p <= DEFAULT_MAX_ROWS);
        assert_eq!(sample_period_s(&s, Some(2.5)), 2.5);
    }

    /// The README's table of outcomes is the code's: every outcome the product has is a
    /// row, named by its `kind`, with the exit code it gives, and every row is one of
    /// them; the sentence after the table names the other codes with their values.
    /// Catches a new outcome missing from the table, or a code changed on one side only.
    #[test]
    fn readme_outcome_table_is_the_code() {
        let readme = include_str!("../../README.md");
        let table = readme
            .split("### Outcomes and exit codes")
            .nth(1)
            .and_then(|rest| rest.split("\n\n").find(|p| p.starts_with("| outcome")))
            .expect("the outcome table");
        let rows: Vec<(String, u8)> = table
            .lines()
            .skip(2)
            .map(|line| {
                let cells: Vec<&str> = line.split('|').map(str::trim).collect();
                let kind = cells[1].trim_matches('`').to_owned();
                (kind, cells[3].parse().expect("an exit code"))
            })
            .collect();
        let prose = readme.split_whitespace().collect::<Vec<_>>().join(" ");
        let (text, t_s) = (String::new, 1.0);
        let outcomes = [
            Outcome::Nominal,
            Outcome::LawRefused {
                maneuver: text(),
                reason: text(),
                t_s,
            },
            Outcome::LawStopped {
                maneuver: text(),
                reason: text(),
                t_s,
            },
            Outcome::SafeMode {
                reason: text(),
                t_s,
            },
            Outcome::SurfaceReached { mass: text(), t_s },
            Outcome::PlantStopped {
                reason: text(),
                t_s,
            },
            Outcome::AveragedStopped {
                reason: text(),
                t_s,
            },
            Outcome::Interrupted { t_s },
        ];
        let code: Vec<(String, u8)> = outcomes
            .iter()
            .map(|o| (o.kind().to_owned(), Finished::of(o).exit_code()))
            .collect();
        assert_eq!(rows, code);
        for (value, words) in [
            (exit_code::USAGE, "a usage error"),
            (exit_code::INVALID_INPUT, "invalid input"),
            (exit_code::IO, "an I/O failure"),
            (exit_code::INTERNAL, "an internal error"),
        ] {
            let words = format!("{value} {words}");
            assert!(prose.contains(&words), "{words}");
        }
    }

    /// A failure's exit code says what kind of failure it is: the input, the file
    /// system, or the product itself.
    #[test]
    fn failures_have_their_exit_codes() {
        let scenario_error = load("no-such-built-in").unwrap_err();
        assert_eq!(scenario_error.exit_code(), exit_code::INVALID_INPUT);
        let io = AppError::Io {
            path: "x".into(),
            source: std::io::Error::other("disk"),
        };
        assert_eq!(io.exit_code(), exit_code::IO);
        let encode = AppError::Encode {
            path: "x".into(),
            source: Box::new(std::fmt::Error),
        };
        assert_eq!(encode.exit_code(), exit_code::INTERNAL);
        let not_empty = AppError::Output(OutputError::NotEmpty("x".into()));
        assert_eq!(not_empty.exit_code(), exit_code::INVALID_INPUT);
    }
}
