//! What each `tether-sim` command does; `main.rs` only parses and reports errors.

use crate::cli::{Command, LogCommand, ModelChoice, MonteCarloArgs, PilArgs, RunArgs};
use crate::figures;
use crate::logbook::{self, Log};
use crate::montecarlo::{self, Shard, ShardResult};
use crate::plot;
use crate::prediction::{self, Prediction};
use crate::report::{self, Row, Summary};
use crate::scenario::{self, Scenario};
use crate::sil::{self, Flight, RunOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    /// A shard file is not a shard result.
    #[error("{path}: not a shard result: {message}")]
    Shard {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A value could not be encoded (TOML, JSON, CSV) for this file.
    #[error("{path}: cannot encode: {message}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// Two logs differ (`log diff` exits non-zero).
    #[error("logs differ")]
    Differ,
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

fn encoding<E: std::fmt::Display>(path: &Path) -> impl FnOnce(E) -> AppError + '_ {
    move |e| AppError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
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

/// Runs one command.
///
/// # Errors
/// [`AppError`] with the context of the failure.
pub fn execute(command: &Command) -> Result<(), AppError> {
    match command {
        Command::Run(args) => run(args),
        Command::Scenarios => {
            for (name, text) in scenario::BUILTIN {
                let description = Scenario::from_toml(text)
                    .map(|s| s.description)
                    .unwrap_or_default();
                println!("{name:<18} {description}");
            }
            Ok(())
        }
        Command::Scenario { name } => {
            let text = scenario::builtin_text(name).map_err(|error| AppError::Scenario {
                source_name: name.clone(),
                error,
            })?;
            print!("{text}");
            Ok(())
        }
        Command::Log(cmd) => log(cmd),
        Command::Montecarlo(args) => montecarlo_command(args),
        Command::Pil(args) => pil(args),
    }
}

/// A built-in scenario by name, or a scenario file.
///
/// # Errors
/// [`AppError::Scenario`] or [`AppError::Io`].
pub fn load(name_or_file: &str) -> Result<Scenario, AppError> {
    let fail = |error| AppError::Scenario {
        source_name: name_or_file.to_owned(),
        error,
    };
    let path = Path::new(name_or_file);
    if path.extension().is_some_and(|e| e == "toml") || path.exists() {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        Scenario::from_toml(&text).map_err(fail)
    } else {
        scenario::builtin(name_or_file).map_err(fail)
    }
}

fn with_overrides(
    mut s: Scenario,
    duration_s: Option<f64>,
    seed: Option<u64>,
) -> Result<Scenario, AppError> {
    if let Some(d) = duration_s {
        s.duration_s = d;
    }
    if let Some(seed) = seed {
        s.seed = seed;
    }
    s.validate().map_err(|error| AppError::Scenario {
        source_name: s.name.clone(),
        error,
    })?;
    Ok(s)
}

/// Sampling of `timeseries.csv`: every tick for runs up to an hour, else every 10 s.
fn sample_period_s(s: &Scenario) -> f64 {
    if s.duration_s <= 3_600.0 { 0.0 } else { 10.0 }
}

fn progress_bar(s: &Scenario) -> Option<indicatif::ProgressBar> {
    // Runs longer than a few seconds of wall time: about 2 simulated hours and up.
    (s.duration_s > 7_200.0).then(|| {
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

/// `tether-sim run`.
fn run(args: &RunArgs) -> Result<(), AppError> {
    let s = with_overrides(load(&args.scenario)?, args.duration_s, args.seed)?;
    std::fs::create_dir_all(&args.out).map_err(io(&args.out))?;
    let started = Instant::now();
    let flight = if args.model == ModelChoice::Averaged {
        None
    } else {
        let bar = progress_bar(&s);
        let report = |x: f64| {
            if let Some(b) = &bar {
                b.set_position((x * 1000.0) as u64);
            }
        };
        let options = RunOptions {
            sample_period_s: sample_period_s(&s),
            progress: Some(&report),
        };
        let flight = sil::fly(&s, &options)?;
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        Some(flight)
    };
    let prediction = if args.model == ModelChoice::Full {
        None
    } else {
        Some(prediction::of_scenario(&s, flight.as_ref())?)
    };
    let summary = report::summarize(
        &s,
        flight.as_ref(),
        prediction.as_ref(),
        started.elapsed().as_secs_f64(),
    )?;
    write_outputs(
        &args.out,
        &s,
        flight.as_ref(),
        prediction.as_ref(),
        &summary,
    )?;
    print!("{}", report::summary_table(&summary));
    println!("report written to {}", args.out.display());
    Ok(())
}

/// `tether-sim pil`: the full model in the loop with the controller on QEMU; the outputs
/// of `run --model full` plus `pil.json` (the target's link health, the corruption
/// injected, the drained records, the lockstep rate) and `pil-defmt.log` (the firmware's
/// defmt log, decoded against the ELF's defmt table).
fn pil(args: &PilArgs) -> Result<(), AppError> {
    let s = with_overrides(load(&args.scenario)?, args.duration_s, args.seed)?;
    std::fs::create_dir_all(&args.out).map_err(io(&args.out))?;
    let bar = progress_bar(&s);
    let report = |x: f64| {
        if let Some(b) = &bar {
            b.set_position((x * 1000.0) as u64);
        }
    };
    let options = RunOptions {
        sample_period_s: sample_period_s(&s),
        progress: Some(&report),
    };
    let run = crate::pil::fly_on_qemu(&args.firmware, &s, &options, args.corrupt_every)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let summary = report::summarize(&s, Some(&run.flight), None, run.link.wall_s)?;
    write_outputs(&args.out, &s, Some(&run.flight), None, &summary)?;
    write_json(&args.out.join("pil.json"), &run.link)?;
    let defmt_log = args.out.join("pil-defmt.log");
    run.write_defmt_log(&args.out).map_err(io(&defmt_log))?;
    print!("{}", report::summary_table(&summary));
    let (link, rx) = (&run.link, &run.link.end.health.rx);
    println!(
        "pil: {} ticks in {:.1} s ({:.0} ticks/s), {} bad frames injected and rejected, \
         {} frames accepted, {} records drained at the end",
        link.ticks,
        link.wall_s,
        link.ticks_per_wall_s,
        link.end.injected,
        rx.accepted,
        link.end.drained_records
    );
    println!("report written to {}", args.out.display());
    Ok(())
}

/// Writes scenario.toml, timeseries.csv, averaged.csv, summary.json, commands.log and
/// the plots into `dir`.
///
/// # Errors
/// [`AppError::Io`] or [`AppError::Plot`].
pub fn write_outputs(
    dir: &Path,
    s: &Scenario,
    flight: Option<&Flight>,
    prediction: Option<&Prediction>,
    summary: &Summary,
) -> Result<(), AppError> {
    let toml_path = dir.join("scenario.toml");
    let toml = s.to_toml().map_err(encoding(&toml_path))?;
    write(&toml_path, toml)?;
    write_json(&dir.join("summary.json"), summary)?;
    if let Some(f) = flight {
        write(&dir.join("commands.log"), &f.log)?;
        write_csv(&dir.join("timeseries.csv"), &f.rows)?;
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
    Ok(figures::of_run(dir, flight, prediction)?)
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), AppError> {
    let mut writer = csv::Writer::from_path(path).map_err(encoding(path))?;
    for row in rows {
        writer.serialize(row).map_err(encoding(path))?;
    }
    writer.flush().map_err(io(path))
}

/// `tether-sim log ...`.
fn log(cmd: &LogCommand) -> Result<(), AppError> {
    match cmd {
        LogCommand::Inspect { file } => {
            print!("{}", logbook::inspect(&Log::read(file)?));
            Ok(())
        }
        LogCommand::Export { file, .. } => {
            print!("{}", logbook::export_csv(&Log::read(file)?));
            Ok(())
        }
        LogCommand::Plot { file, out } => {
            let log = Log::read(file)?;
            std::fs::create_dir_all(out).map_err(io(out))?;
            Ok(figures::of_log(out, &log)?)
        }
        LogCommand::Diff { a, b } => match logbook::diff(&Log::read(a)?, &Log::read(b)?) {
            None => {
                println!("identical");
                Ok(())
            }
            Some(difference) => {
                println!("{difference}");
                Err(AppError::Differ)
            }
        },
    }
}

/// `tether-sim montecarlo ...` (and `montecarlo merge FILES`).
fn montecarlo_command(args: &MonteCarloArgs) -> Result<(), AppError> {
    std::fs::create_dir_all(&args.out).map_err(io(&args.out))?;
    if args.scenario == "merge" {
        let mut shards = Vec::new();
        for path in &args.shards {
            let text = std::fs::read_to_string(path).map_err(io(path))?;
            let shard: ShardResult = serde_json::from_str(&text).map_err(|e| AppError::Shard {
                path: path.clone(),
                message: e.to_string(),
            })?;
            shards.push(shard);
        }
        let summary = montecarlo::merge(&shards)?;
        return write_campaign(&args.out, &summary);
    }
    let base = with_overrides(load(&args.scenario)?, args.duration_s, None)?;
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or(Shard::WHOLE);
    let indices: Vec<u32> = shard.runs(args.runs).collect();
    let fly = |s: &Scenario| -> Result<Summary, AppError> {
        let started = Instant::now();
        let options = RunOptions {
            sample_period_s: s.duration_s,
            progress: None,
        };
        let flight = sil::fly(s, &options)?;
        Ok(report::summarize(
            s,
            Some(&flight),
            None,
            started.elapsed().as_secs_f64(),
        )?)
    };
    let bar = indicatif::ProgressBar::new(indices.len() as u64);
    let counted = |s: &Scenario| {
        let r = fly(s);
        bar.inc(1);
        r
    };
    let outcomes = montecarlo::run_parallel(&base, args.seed, &indices, &counted)?;
    bar.finish_and_clear();
    let shard_path = args
        .out
        .join(format!("shard-{}-of-{}.json", shard.index, shard.count));
    let text = base.to_toml().map_err(encoding(&shard_path))?;
    let result = ShardResult {
        scenario: base.name.clone(),
        scenario_fingerprint: montecarlo::fingerprint(&text),
        runs: args.runs,
        seed: args.seed,
        shard,
        outcomes,
    };
    write_json(&shard_path, &result)?;
    println!("shard result written to {}", shard_path.display());
    if shard == Shard::WHOLE {
        let summary = montecarlo::merge(std::slice::from_ref(&result))?;
        write_campaign(&args.out, &summary)?;
    }
    Ok(())
}

fn write_campaign(out: &Path, summary: &montecarlo::CampaignSummary) -> Result<(), AppError> {
    let path = out.join("campaign.json");
    write_json(&path, summary)?;
    println!(
        "campaign {} ({} runs, seed {})",
        summary.scenario, summary.runs, summary.seed
    );
    println!(
        "{:<32}{:>6}{:>14}{:>14}{:>14}",
        "quantity", "n", "p05", "p50", "p95"
    );
    for (name, s) in &summary.spreads {
        println!(
            "{name:<32}{:>6}{:>14.4e}{:>14.4e}{:>14.4e}",
            s.n, s.p05, s.p50, s.p95
        );
    }
    for (ended, n) in &summary.ended {
        println!("ended {ended}: {n}");
    }
    println!("campaign summary written to {}", path.display());
    Ok(())
}
