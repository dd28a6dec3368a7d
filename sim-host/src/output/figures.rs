//! The figures a run and a command log produce (SVG, drawn by [`crate::output::plot`]).
//!
//! Every time plot marks the controller's decisions (mode changes, refusals, faults, safe
//! mode) as vertical lines; long series are drawn as bucket means inside their min/max
//! envelope ([`crate::output::decimate`]).

use crate::averaged::mean_elements::MeanElements;
use crate::averaged::prediction::Prediction;
use crate::logbook;
use crate::outcome::{self, ModeSpan};
use crate::output::decimate::{self, Decimator};
use crate::output::events::{self, Event, EventKind};
use crate::output::plot::{self, Figure, Level, Marker, Panel, PlotError, Series, Style};
use crate::scenario::Scenario;
use crate::sil::{self, Flight, Row};
use std::path::Path;
use tether_controller::log::Record;

/// The figure files a run writes, in the order the report shows them.
pub const RUN_FIGURES: [&str; 4] = ["elements.svg", "tether.svg", "loads.svg", "switching.svg"];

/// What the run figures are drawn from.
#[derive(Clone, Copy)]
pub struct RunData<'a> {
    /// The scenario flown (its limits).
    pub scenario: &'a Scenario,
    /// The closed-loop flight, when the full model ran.
    pub flight: Option<&'a Flight>,
    /// The averaged prediction, when it ran.
    pub prediction: Option<&'a Prediction>,
}

/// The figures of a run: `elements.svg` (mean a, e, ω of the full model against the
/// averaged model), `tether.svg` (mode, length, reel rate, spin rate, drift of the orbit
/// mean of h_s), `loads.svg` (tension and its limit, energy against the winch's work)
/// and `switching.svg` (the phase of every length transition against its ideal point).
///
/// # Errors
/// [`PlotError`] when a file cannot be drawn.
pub fn of_run(dir: &Path, run: RunData<'_>) -> Result<(), PlotError> {
    let events = run
        .flight
        .map_or_else(Vec::new, |f| events::of_records(&f.records, f.tick_s));
    let end_s = match (run.flight, run.prediction) {
        (Some(f), _) => f.end_s,
        (None, Some(p)) => p.history.last().map_or(0.0, |h| h.0),
        (None, None) => 0.0,
    };
    let frame = Frame {
        markers: markers(&events),
        x_range: Some((0.0, hours(end_s))),
    };
    elements_figure(dir, run, &frame)?;
    if let Some(fl) = run.flight {
        tether_figure(dir, fl, &frame)?;
        loads_figure(dir, run.scenario, fl, &frame)?;
        switching_figure(dir, fl, &frame)?;
    }
    Ok(())
}

/// What every time plot of a run shares: the event markers and the run's time span.
struct Frame {
    markers: Vec<Marker>,
    x_range: Option<(f64, f64)>,
}

fn hours(t_s: f64) -> f64 {
    t_s / 3_600.0
}

/// The event markers, in hours, at most one per kind and bucket of the time axis (so a
/// log of millions of refusals still draws in bounded size).
fn markers(events: &[Event]) -> Vec<Marker> {
    let end = events.iter().map(|e| e.t_s).fold(0.0, f64::max).max(1.0);
    let mut seen = std::collections::BTreeSet::new();
    events
        .iter()
        .filter(|e| seen.insert((e.kind, (e.t_s / end * decimate::BUCKETS as f64) as u64)))
        .map(|e| Marker {
            x: hours(e.t_s),
            kind: e.kind,
        })
        .collect()
}

/// A line series of `points` (decimated when long).
fn line(label: &str, points: &[(f64, f64)]) -> Series {
    Series {
        label: label.to_owned(),
        samples: decimate::samples(points),
        style: Style::Line,
    }
}

/// A dot series of `points`: each drawn, or (more than [`decimate::BUCKETS`]) the
/// smallest and largest of each bucket, labelled so.
fn dots(label: &str, points: &[(f64, f64)]) -> Series {
    let label = if points.len() > decimate::BUCKETS {
        format!("{label} (min, max per bucket)")
    } else {
        label.to_owned()
    };
    Series {
        label,
        samples: decimate::samples(points),
        style: Style::Dots,
    }
}

/// `elements.svg`: mean a, e, ω of the full model (orbit means) and of the averaged
/// model. A model that did not run gets no legend entry: an averaged-only run claims no
/// full model.
fn elements_figure(dir: &Path, run: RunData<'_>, frame: &Frame) -> Result<(), PlotError> {
    type Of<T> = fn(&T) -> f64;
    let curves = |full: Of<sil::WindowMean>, avg: Of<MeanElements>| {
        let means: Vec<(f64, f64)> = run.flight.map_or_else(Vec::new, |fl| {
            fl.means.iter().map(|m| (hours(m.t_s), full(m))).collect()
        });
        let averaged: Vec<(f64, f64)> = run.prediction.map_or_else(Vec::new, |p| {
            p.history
                .iter()
                .map(|(t, el)| (hours(*t), avg(el)))
                .collect()
        });
        [
            line("full model (orbit means)", &means),
            line("averaged model", &averaged),
        ]
        .into_iter()
        .filter(|s| !s.samples.is_empty())
        .collect::<Vec<_>>()
    };
    let empty = "shorter than one orbit: no orbit means, and no averaged model";
    let panels = vec![
        Panel::new(
            "a (km)",
            curves(|m| m.a_m / 1e3, |el| el.semi_major_axis_m / 1e3),
            1e-6,
            empty,
        ),
        Panel::new("e", curves(|m| m.e, |el| el.eccentricity), 1e-9, empty),
        Panel::new(
            "ω (deg)",
            curves(
                |m| m.omega_rad.to_degrees(),
                |el| el.arg_perigee_rad.to_degrees(),
            ),
            1e-6,
            empty,
        ),
    ];
    let title = match (run.flight, run.prediction) {
        (Some(_), Some(_)) => "Mean elements: full dynamics in the loop against the averaged model",
        (Some(_), None) => "Mean elements: full dynamics in the loop",
        (None, _) => "Mean elements: averaged model only (the controller did not fly)",
    };
    let figure = Figure {
        title,
        x_label: "t (h)",
        panels,
        markers: frame.markers.clone(),
        x_range: frame.x_range,
    };
    plot::draw(&dir.join("elements.svg"), &figure)
}

/// The mode as a named step line: one category per mode flown, in order of first use
/// (decimated, with the modes of each bucket as its band, when it changes very often).
fn mode_panel(timeline: &[ModeSpan]) -> Panel {
    let mut categories: Vec<String> = Vec::new();
    let mut points = Vec::new();
    for span in timeline {
        let i = categories
            .iter()
            .position(|c| *c == span.mode)
            .unwrap_or_else(|| {
                categories.push(span.mode.clone());
                categories.len() - 1
            });
        points.push((hours(span.from_s), i as f64));
        points.push((hours(span.to_s), i as f64));
    }
    // Decimated, a bucket's mean mode means nothing: its dots are the modes it spans.
    let series = if points.len() > decimate::BUCKETS {
        dots("mode", &points)
    } else {
        line("mode", &points)
    };
    let mut panel = Panel::new("mode", vec![series], 0.0, "no records in the log");
    panel.categories = categories;
    panel
}

/// A row column against time, in hours.
fn column(rows: &[Row], f: impl Fn(&Row) -> f64) -> Vec<(f64, f64)> {
    rows.iter().map(|r| (hours(r.t_s), f(r))).collect()
}

/// The spin momentum's secular change: the orbit means minus the first (the spin
/// oscillation within an orbit hides it in the samples), or the samples' drift from the
/// start when the run has fewer than three orbit means.
fn spin_momentum_panel(fl: &Flight) -> Panel {
    let h0 = fl.rows.first().map_or(0.0, |r| r.spin_momentum_m2_s);
    let resolution = 1e-9 * h0.abs().max(1e-9);
    if fl.means.len() >= 3 {
        let m0 = fl.means[0].spin_momentum_m2_s;
        let pts: Vec<(f64, f64)> = fl
            .means
            .iter()
            .map(|m| (hours(m.t_s), m.spin_momentum_m2_s - m0))
            .collect();
        let series = line("orbit mean − first orbit's", &pts);
        return Panel::new("Δh_s orbit means (m²/s)", vec![series], resolution, "");
    }
    let pts = column(&fl.rows, |r| r.spin_momentum_m2_s - h0);
    let series = line("sample − first sample", &pts);
    Panel::new("Δh_s (m²/s)", vec![series], resolution, "no samples")
}

/// `tether.svg`: mode, length, reel rate, spin rate and the change of the spin momentum.
fn tether_figure(dir: &Path, fl: &Flight, frame: &Frame) -> Result<(), PlotError> {
    let rows = &fl.rows;
    let panel = |y_label, label, points: Vec<(f64, f64)>, resolution| {
        Panel::new(
            y_label,
            vec![line(label, &points)],
            resolution,
            "no samples",
        )
    };
    let panels = vec![
        mode_panel(&fl.timeline),
        panel("l (km)", "length", column(rows, |r| r.length_m / 1e3), 1e-9),
        panel(
            "dl/dt (m/s)",
            "reel rate",
            column(rows, |r| r.length_rate_m_s),
            1e-9,
        ),
        panel(
            "φ̇+α̇ (rad/s)",
            "spin rate",
            column(rows, |r| r.spin_rate_rad_s),
            1e-12,
        ),
        spin_momentum_panel(fl),
    ];
    let figure = Figure {
        title: "Mode, tether length, reel rate, spin rate and the change of spin momentum",
        x_label: "t (h)",
        panels,
        markers: frame.markers.clone(),
        x_range: frame.x_range,
    };
    plot::draw(&dir.join("tether.svg"), &figure)
}

/// The winch's work −∫T dl per unit total mass from the samples (trapezoid rule), J/kg.
fn sampled_work(rows: &[Row], total_mass_kg: f64) -> Vec<(f64, f64)> {
    let mut work = 0.0;
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        if let Some(p) = i.checked_sub(1).map(|j| &rows[j]) {
            let tension = 0.5 * (p.tension_n + r.tension_n) / total_mass_kg;
            work -= tension * (r.length_m - p.length_m);
        }
        out.push((hours(r.t_s), work));
    }
    out
}

/// `loads.svg`: tension against its limit, and the energy change against the winch's
/// work (Eqs 16–19: they must agree).
fn loads_figure(dir: &Path, s: &Scenario, fl: &Flight, frame: &Frame) -> Result<(), PlotError> {
    let rows = &fl.rows;
    let limit = s.controller.tension_max_n;
    let mut tension = Panel::new(
        "T (N)",
        vec![line("tension", &column(rows, |r| r.tension_n))],
        1e-9,
        "no samples",
    );
    if limit.is_finite() && limit < 1e6 {
        tension.levels.push(Level {
            label: format!("limit {} N", crate::output::ticks::short(limit)),
            y: limit,
        });
    }
    let e0 = rows.first().map_or(0.0, |r| r.energy_j_kg);
    let energy_series = vec![
        line("E − E0", &column(rows, |r| r.energy_j_kg - e0)),
        line(
            "winch work −∫T dl (samples)",
            &sampled_work(rows, s.tether.total_mass_kg),
        ),
    ];
    let mut energy = Panel::new(
        "energy (J/kg)",
        energy_series,
        1e-9 * e0.abs().max(1.0),
        "no samples",
    );
    energy.levels.push(Level {
        label: format!(
            "work, every tick: {}",
            crate::output::ticks::short(fl.energy.winch_work_j_kg)
        ),
        y: fl.energy.winch_work_j_kg,
    });
    let figure = Figure {
        title: "Tether tension against its limit; energy change against the winch's work",
        x_label: "t (h)",
        panels: vec![tension, energy],
        markers: frame.markers.clone(),
        x_range: frame.x_range,
    };
    plot::draw(&dir.join("loads.svg"), &figure)
}

/// Points (hours, value).
type Points = Vec<(f64, f64)>;

/// The switching transitions as (hours, midpoint deg) and (hours, error deg).
fn switch_points(records: &[Record], tick_s: f64) -> (Points, Points) {
    logbook::switches(records)
        .iter()
        .map(|sw| {
            let t = hours(sw.start_tick as f64 * tick_s);
            ((t, sw.mid_rad.to_degrees()), (t, sw.error_rad.to_degrees()))
        })
        .unzip()
}

/// `switching.svg`: the phase of every length transition's midpoint and its error
/// against the ideal switching point, on a scale set by the bulk of the transitions (the
/// engage transition, far from any switching point, is drawn on the edge and counted).
fn switching_figure(dir: &Path, fl: &Flight, frame: &Frame) -> Result<(), PlotError> {
    let (mids, errors) = switch_points(&fl.records, fl.tick_s);
    let empty = "no length transition of a bang-bang law in this run";
    let mut error = Panel::new(
        "error (deg)",
        vec![dots("midpoint − ideal", &errors)],
        1e-3,
        empty,
    );
    error.robust = true;
    let figure = Figure {
        title: "Switching phases of the length transitions (midpoint against the ideal point)",
        x_label: "t (h)",
        panels: vec![
            Panel::new(
                "midpoint phase (deg)",
                vec![dots("f or α at mid-transition", &mids)],
                1e-3,
                empty,
            ),
            error,
        ],
        markers: frame.markers.clone(),
        x_range: frame.x_range,
    };
    plot::draw(&dir.join("switching.svg"), &figure)
}

/// The figure of a command log, `log.svg` (mode, commanded rate, length acted on and
/// switching errors against time, the log's decisions marked), built from the records
/// pushed one at a time in file order: a log of any length is drawn in bounded memory
/// (the rate and length decimated as they come, the transitions' end records, the mode
/// changes and at most one marker per kind and bucket kept).
pub struct LogFigure {
    tick_h: f64,
    end_s: f64,
    records: usize,
    rate: Decimator,
    rate_before: Option<f64>,
    length: Decimator,
    switches: logbook::SwitchFinder,
    events: events::EventFinder,
    marked: std::collections::BTreeSet<(EventKind, u64)>,
    markers: Vec<Marker>,
    mode_changes: Vec<Record>,
    mode_before: u8,
}

impl LogFigure {
    /// A figure for a log of ticks of `tick_s` seconds whose first and last records are
    /// at `ticks` (`None`: a log without a valid record).
    pub fn new(tick_s: f64, ticks: Option<(u64, u64)>) -> Self {
        let tick_h = tick_s / 3_600.0;
        let (first, last) =
            ticks.map_or((0.0, 1.0), |(a, b)| (a as f64 * tick_h, b as f64 * tick_h));
        Self {
            tick_h,
            end_s: ticks.map_or(0.0, |(_, b)| b as f64 * tick_s),
            records: 0,
            rate: Decimator::new(first, last),
            rate_before: None,
            length: Decimator::new(first, last),
            switches: logbook::SwitchFinder::default(),
            events: events::EventFinder::new(tick_s),
            marked: std::collections::BTreeSet::new(),
            markers: Vec::new(),
            mode_changes: Vec::new(),
            mode_before: 0,
        }
    }

    /// Takes the next record of the log.
    pub fn push(&mut self, r: &Record) {
        self.records += 1;
        let t = r.tick.count() as f64 * self.tick_h;
        // A command holds until the next record: a step, not a ramp between records.
        let rate = f64::from(r.command.signed_rate_m_s());
        if let Some(held) = self.rate_before {
            self.rate.push(t, held);
        }
        self.rate.push(t, rate);
        self.rate_before = Some(rate);
        self.length.push(t, f64::from(r.length_m) / 1e3);
        self.switches.push(r);
        if let Some(e) = self.events.push(r) {
            let bucket = (e.t_s / self.end_s.max(1.0) * decimate::BUCKETS as f64) as u64;
            if self.marked.insert((e.kind, bucket)) {
                self.markers.push(Marker {
                    x: hours(e.t_s),
                    kind: e.kind,
                });
            }
        }
        if self.mode_changes.is_empty() || r.mode_code != self.mode_before {
            self.mode_changes.push(*r);
        }
        self.mode_before = r.mode_code;
    }

    /// Draws `log.svg` into `out`.
    ///
    /// # Errors
    /// [`PlotError`] when the file cannot be drawn.
    pub fn draw(self, out: &Path) -> Result<(), PlotError> {
        let tick_s = self.tick_h * 3_600.0;
        let none = "the log holds no valid record";
        let errors: Points = self
            .switches
            .finish()
            .iter()
            .map(|sw| {
                (
                    hours(sw.start_tick as f64 * tick_s),
                    sw.error_rad.to_degrees(),
                )
            })
            .collect();
        let mut error = Panel::new(
            "switch error (deg)",
            vec![dots("midpoint − ideal", &errors)],
            1e-3,
            "no length transition of a bang-bang law in the log",
        );
        error.robust = true;
        let series = |label: &str, d: Decimator| Series {
            label: label.to_owned(),
            samples: d.finish(),
            style: Style::Line,
        };
        let panels = vec![
            if self.records == 0 {
                Panel::new("mode", Vec::new(), 0.0, none)
            } else {
                // The mode spans need only the records where the mode changes.
                mode_panel(&outcome::timeline(&self.mode_changes, tick_s, self.end_s))
            },
            Panel::new(
                "commanded rate (m/s)",
                vec![series("commanded rate", self.rate)],
                1e-6,
                none,
            ),
            Panel::new(
                "l acted on (km)",
                vec![series("length", self.length)],
                1e-9,
                none,
            ),
            error,
        ];
        let figure = Figure {
            title: "Winch command log",
            x_label: "t (h)",
            panels,
            markers: self.markers,
            x_range: Some((0.0, hours(self.end_s))),
        };
        plot::draw(&out.join("log.svg"), &figure)
    }
}
