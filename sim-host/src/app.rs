//! What each `tether-sim` command does; `main.rs` only parses and reports errors.

use crate::cli::{Command, LogCommand, ModelChoice, MonteCarloArgs, PilArgs, RunArgs};
use crate::logbook::{self, Log};
use crate::mean_elements::MeanElements;
use crate::montecarlo::{self, Shard, ShardResult};
use crate::plot::{self, Panel, Series};
use crate::prediction::{self, Prediction};
use crate::report::{self, Conservation, MeanElements as MeanRow, Rates, Row, Summary};
use crate::scenario::{self, Maneuver, Scenario};
use crate::sil::{self, Flight, RunOptions};
use crate::{PlantParams, ValidParams};
use std::collections::BTreeMap;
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

fn params_of(s: &Scenario) -> Result<ValidParams, AppError> {
    let params = PlantParams {
        lambda1: s.tether.lambda1,
        mu_m3_s2: s.body.mu_m3_s2,
        body_radius_m: s.body.radius_m,
        ..PlantParams::default()
    };
    params
        .validate()
        .map_err(|e| AppError::Run(sil::RunError::Plant(e)))
}

/// The averaged model's prediction for a scenario. It starts from the full run's first
/// orbit mean when there is one (at that window's mid-time), so both curves start
/// together; otherwise from the scenario's initial osculating elements at t = 0.
pub fn predict(s: &Scenario, flight: Option<&Flight>) -> Result<Prediction, AppError> {
    let params = params_of(s)?;
    let (t0, start) = match flight.and_then(|f| f.means.first()) {
        Some(m) => (
            m.t_s,
            MeanElements {
                semi_major_axis_m: m.a_m,
                eccentricity: m.e,
                arg_perigee_rad: m.omega_rad,
            },
        ),
        None => (
            0.0,
            MeanElements {
                semi_major_axis_m: s.perigee_radius_m() / (1.0 - s.orbit.eccentricity),
                eccentricity: s.orbit.eccentricity,
                arg_perigee_rad: s.orbit.argument_of_perigee_rad,
            },
        ),
    };
    let a = start.semi_major_axis_m;
    let period = std::f64::consts::TAU * (a * a * a / s.body.mu_m3_s2).sqrt();
    let schedule = prediction::schedule_of(s, params);
    let mut p = prediction::predict(
        params,
        &schedule,
        start,
        (s.duration_s - t0).max(0.0),
        period,
    );
    for (t, _) in &mut p.history {
        *t += t0;
    }
    Ok(p)
}

/// Element rates from the orbit means; the spin-momentum rate from every sampled row
/// (a spin law can finish within one orbit).
fn rates_of(flight: &Flight) -> Rates {
    let pts = |f: fn(&sil::WindowMean) -> f64| {
        flight
            .means
            .iter()
            .map(|m| (m.t_s, f(m)))
            .collect::<Vec<_>>()
    };
    let spin: Vec<(f64, f64)> = flight
        .rows
        .iter()
        .map(|r| (r.t_s, r.spin_momentum_m2_s))
        .collect();
    Rates {
        a_m_per_h: report::slope(&pts(|m| m.a_m)).map(|r| r * 3_600.0),
        e_per_day: report::slope(&pts(|m| m.e)).map(|r| r * 86_400.0),
        omega_deg_per_s: report::slope(&pts(|m| m.omega_rad.to_degrees())),
        spin_momentum_per_orbit_m2_s: report::slope(&spin).map(|r| r * flight.period_s),
    }
}

/// The averaged model's rates: slopes of its history over the same span as the full run's
/// orbit means (`window`), or its initial rates when the run is shorter than two orbits;
/// for Table 2, the first-order torque average.
fn averaged_rates(
    s: &Scenario,
    params: &ValidParams,
    p: &Prediction,
    window: Option<(f64, f64)>,
) -> Rates {
    let inside: Vec<&(f64, MeanElements)> = match window {
        Some((t0, t1)) if t1 > t0 => p
            .history
            .iter()
            .filter(|(t, _)| (t0..=t1).contains(t))
            .collect(),
        _ => Vec::new(),
    };
    let slope_of = |f: fn(&MeanElements) -> f64| {
        let pts: Vec<(f64, f64)> = inside.iter().map(|(t, el)| (*t, f(el))).collect();
        report::slope(&pts)
    };
    let (a0, e0, w0) = p.initial_rates;
    let sense = match s.telecommands.iter().find_map(|tc| tc.mode) {
        Some(Maneuver::SpinUp) => 1.0,
        Some(Maneuver::SpinDown) => -1.0,
        _ => 0.0,
    };
    let spin = p.history.first().map(|(_, el)| {
        let (a, e) = (el.semi_major_axis_m, el.eccentricity);
        let period = std::f64::consts::TAU * (a.powi(3) / s.body.mu_m3_s2).sqrt();
        let lengths = (s.tether.length_min_m, s.tether.length_max_m);
        let l = s.tether.length_m;
        let h_s = params.reduced_mass() * l * l * s.tether.spin_rate_rad_s;
        sense * prediction::spin_momentum_rate(params, a, e, lengths, h_s) * period
    });
    Rates {
        a_m_per_h: Some(slope_of(|el| el.semi_major_axis_m).unwrap_or(a0) * 3_600.0),
        e_per_day: Some(slope_of(|el| el.eccentricity).unwrap_or(e0) * 86_400.0),
        omega_deg_per_s: Some(slope_of(|el| el.arg_perigee_rad).unwrap_or(w0).to_degrees()),
        spin_momentum_per_orbit_m2_s: spin,
    }
}

/// The summary of a run (either model may be absent).
pub fn summarize(
    s: &Scenario,
    flight: Option<&Flight>,
    prediction: Option<&Prediction>,
    wall_s: f64,
) -> Result<Summary, AppError> {
    let params = params_of(s)?;
    let mean_row = |m: &sil::WindowMean| MeanRow {
        t_s: m.t_s,
        a_m: m.a_m,
        e: m.e,
        omega_deg: m.omega_rad.to_degrees(),
    };
    let mut commands = BTreeMap::new();
    let mut reasons = BTreeMap::new();
    if let Some(f) = flight {
        for r in &f.records {
            *commands
                .entry(sil::command_name(r.command).to_owned())
                .or_insert(0) += 1;
            *reasons.entry(logbook::reason_name(&r.reason)).or_insert(0) += 1;
        }
    }
    let window = flight.and_then(|f| Some((f.means.first()?.t_s, f.means.last()?.t_s)));
    let rates_averaged = prediction.map(|p| averaged_rates(s, &params, p, window));
    Ok(Summary {
        scenario: s.name.clone(),
        seed: s.seed,
        duration_s: s.duration_s,
        ticks: flight.map_or(0, |f| f.ticks),
        ended: flight.map_or_else(|| "averaged model only".to_owned(), |f| f.ended.clone()),
        initial: flight.and_then(|f| f.means.first()).map(mean_row),
        final_: flight.and_then(|f| f.means.last()).map(mean_row),
        rates_full: flight.map(rates_of),
        rates_averaged,
        commands,
        reasons,
        expected_efficiency: flight.and_then(|f| f.expected_efficiency),
        faults_injected: flight.map_or(0, |f| f.faults_injected),
        conservation: flight.map(|f| {
            let (e0, e1, work) = f.energy;
            Conservation {
                angular_momentum_rel: f.angular_momentum_drift,
                energy_minus_work_rel: ((e1 - e0 - work) / e0).abs(),
                energy_change_j_kg: e1 - e0,
                winch_work_j_kg: work,
            }
        }),
        wall_time_s: wall_s,
    })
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
        Some(predict(&s, flight.as_ref())?)
    };
    let summary = summarize(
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
    print!("{}", summary_table(&summary));
    println!("report written to {}", args.out.display());
    Ok(())
}

/// `tether-sim pil`: the full model in the loop with the controller on QEMU; the outputs
/// of `run --model full` plus `pil.json` (the target's link health, the corruption
/// injected, the drained records, the lockstep rate).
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
    let summary = summarize(&s, Some(&run.flight), None, run.link.wall_s)?;
    write_outputs(&args.out, &s, Some(&run.flight), None, &summary)?;
    write_json(&args.out.join("pil.json"), &run.link)?;
    print!("{}", summary_table(&summary));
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
    plots(dir, flight, prediction)
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), AppError> {
    let mut writer = csv::Writer::from_path(path).map_err(encoding(path))?;
    for row in rows {
        writer.serialize(row).map_err(encoding(path))?;
    }
    writer.flush().map_err(io(path))
}

fn plots(
    dir: &Path,
    flight: Option<&Flight>,
    prediction: Option<&Prediction>,
) -> Result<(), AppError> {
    let hours = |t: f64| t / 3_600.0;
    let means = |f: fn(&sil::WindowMean) -> f64| -> Vec<(f64, f64)> {
        flight
            .map(|fl| fl.means.iter().map(|m| (hours(m.t_s), f(m))).collect())
            .unwrap_or_default()
    };
    let averaged = |f: fn(&MeanElements) -> f64| -> Vec<(f64, f64)> {
        prediction
            .map(|p| p.history.iter().map(|(t, el)| (hours(*t), f(el))).collect())
            .unwrap_or_default()
    };
    let rows = |f: fn(&Row) -> f64| -> Vec<(f64, f64)> {
        flight
            .map(|fl| fl.rows.iter().map(|r| (hours(r.t_s), f(r))).collect())
            .unwrap_or_default()
    };
    let (a_full, e_full, w_full) = (
        means(|m| m.a_m / 1e3),
        means(|m| m.e),
        means(|m| m.omega_rad.to_degrees()),
    );
    let (a_avg, e_avg, w_avg) = (
        averaged(|el| el.semi_major_axis_m / 1e3),
        averaged(|el| el.eccentricity),
        averaged(|el| el.arg_perigee_rad.to_degrees()),
    );
    fn pair<'a>(full: &'a [(f64, f64)], avg: &'a [(f64, f64)]) -> Vec<Series<'a>> {
        vec![
            Series {
                label: "full model (orbit means)",
                points: full,
                dots: false,
            },
            Series {
                label: "averaged model",
                points: avg,
                dots: false,
            },
        ]
    }
    plot::stacked(
        &dir.join("elements.svg"),
        "Mean elements: full dynamics in the loop against the averaged model",
        "t (h)",
        &[
            Panel {
                y_label: "a (km)",
                series: pair(&a_full, &a_avg),
            },
            Panel {
                y_label: "e",
                series: pair(&e_full, &e_avg),
            },
            Panel {
                y_label: "ω (deg)",
                series: pair(&w_full, &w_avg),
            },
        ],
    )?;
    let Some(fl) = flight else { return Ok(()) };
    let (length, rate) = (rows(|r| r.length_m / 1e3), rows(|r| r.length_rate_m_s));
    let (spin, h) = (rows(|r| r.spin_rate_rad_s), rows(|r| r.spin_momentum_m2_s));
    plot::stacked(
        &dir.join("tether.svg"),
        "Tether length, reel rate, spin rate and spin angular momentum",
        "t (h)",
        &[
            Panel {
                y_label: "l (km)",
                series: vec![Series {
                    label: "length",
                    points: &length,
                    dots: false,
                }],
            },
            Panel {
                y_label: "dl/dt (m/s)",
                series: vec![Series {
                    label: "reel rate",
                    points: &rate,
                    dots: false,
                }],
            },
            Panel {
                y_label: "φ̇+α̇ (rad/s)",
                series: vec![Series {
                    label: "spin rate",
                    points: &spin,
                    dots: false,
                }],
            },
            Panel {
                y_label: "h_s (m²/s)",
                series: vec![Series {
                    label: "spin momentum",
                    points: &h,
                    dots: false,
                }],
            },
        ],
    )?;
    type Points = Vec<(f64, f64)>;
    let (mids, errors): (Points, Points) = logbook::switches(&fl.records)
        .iter()
        .map(|sw| {
            let t = hours(sw.start_tick as f64 * fl.tick_s);
            ((t, sw.mid_rad.to_degrees()), (t, sw.error_rad.to_degrees()))
        })
        .unzip();
    plot::stacked(
        &dir.join("switching.svg"),
        "Switching phases of the length transitions (midpoint against the ideal point)",
        "t (h)",
        &[
            Panel {
                y_label: "midpoint phase (deg)",
                series: vec![Series {
                    label: "f or α at mid-transition",
                    points: &mids,
                    dots: true,
                }],
            },
            Panel {
                y_label: "error (deg)",
                series: vec![Series {
                    label: "midpoint − ideal",
                    points: &errors,
                    dots: true,
                }],
            },
        ],
    )?;
    Ok(())
}

/// The summary as a small table for stdout.
pub fn summary_table(s: &Summary) -> String {
    let mut out = format!(
        "scenario {}  seed {}  {} ticks  {}\n",
        s.scenario, s.seed, s.ticks, s.ended
    );
    if let (Some(i), Some(f)) = (s.initial, s.final_) {
        out += &format!(
            "mean a {:.1} → {:.1} m   e {:.6} → {:.6}   ω {:.5} → {:.5} deg\n",
            i.a_m, f.a_m, i.e, f.e, i.omega_deg, f.omega_deg
        );
    }
    out += &format!(
        "{:<26}{:>16}{:>16}\n",
        "rate", "full model", "averaged model"
    );
    let cell = |r: Option<Rates>, f: fn(&Rates) -> Option<f64>| {
        r.and_then(|r| f(&r))
            .map_or("—".to_owned(), |v| format!("{v:.4e}"))
    };
    let lines: [(&str, report::RateOf); 4] = [
        ("da/dt (m/h)", |r| r.a_m_per_h),
        ("de/dt (1/day)", |r| r.e_per_day),
        ("dω/dt (deg/s)", |r| r.omega_deg_per_s),
        ("Δh_s per orbit (m²/s)", |r| {
            r.spin_momentum_per_orbit_m2_s
        }),
    ];
    for (name, f) in lines {
        out += &format!(
            "{name:<26}{:>16}{:>16}\n",
            cell(s.rates_full, f),
            cell(s.rates_averaged, f)
        );
    }
    if let Some(c) = s.conservation {
        out += &format!(
            "energy: ΔE {:.6e} J/kg, winch work {:.6e} J/kg\nconservation: |ΔM|/M {:.2e}   |ΔE − W|/|E0| {:.2e}\n",
            c.energy_change_j_kg,
            c.winch_work_j_kg,
            c.angular_momentum_rel,
            c.energy_minus_work_rel
        );
    }
    out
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
            log_plots(out, &log)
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

fn log_plots(out: &Path, log: &Log) -> Result<(), AppError> {
    let tick_h = log.tick_s() / 3_600.0;
    let at = |r: &tether_controller::log::Record| r.tick.count() as f64 * tick_h;
    let rate: Vec<(f64, f64)> = log
        .records
        .iter()
        .map(|r| (at(r), f64::from(r.command.signed_rate_m_s())))
        .collect();
    let length: Vec<(f64, f64)> = log
        .records
        .iter()
        .map(|r| (at(r), f64::from(r.length_m) / 1e3))
        .collect();
    let mode: Vec<(f64, f64)> = log
        .records
        .iter()
        .map(|r| (at(r), f64::from(r.mode_code)))
        .collect();
    let switches = logbook::switches(&log.records);
    let errors: Vec<(f64, f64)> = switches
        .iter()
        .map(|sw| (sw.start_tick as f64 * tick_h, sw.error_rad.to_degrees()))
        .collect();
    plot::stacked(
        &out.join("log.svg"),
        "Winch command log",
        "t (h)",
        &[
            Panel {
                y_label: "commanded rate (m/s)",
                series: vec![Series {
                    label: "rate",
                    points: &rate,
                    dots: true,
                }],
            },
            Panel {
                y_label: "l acted on (km)",
                series: vec![Series {
                    label: "length",
                    points: &length,
                    dots: true,
                }],
            },
            Panel {
                y_label: "mode code",
                series: vec![Series {
                    label: "mode",
                    points: &mode,
                    dots: true,
                }],
            },
            Panel {
                y_label: "switch error (deg)",
                series: vec![Series {
                    label: "midpoint − ideal",
                    points: &errors,
                    dots: true,
                }],
            },
        ],
    )?;
    Ok(())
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
        summarize(s, Some(&flight), None, started.elapsed().as_secs_f64())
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
