//! The figures a run and a command log produce (SVG, drawn by [`crate::output::plot`]).

use crate::averaged::mean_elements::MeanElements;
use crate::averaged::prediction::Prediction;
use crate::logbook::{self, Log};
use crate::output::plot::{self, Panel, PlotError, Series};
use crate::sil::Row;
use crate::sil::{self, Flight};
use std::path::Path;

/// The figures of a run: `elements.svg` (mean a, e, ω of the full model against the
/// averaged model), `tether.svg` (length, reel rate, spin rate, h_s) and `switching.svg`
/// (the phase of every length transition against its ideal switching point).
///
/// # Errors
/// [`PlotError`] when a file cannot be drawn.
pub fn of_run(
    dir: &Path,
    flight: Option<&Flight>,
    prediction: Option<&Prediction>,
) -> Result<(), PlotError> {
    elements_figure(dir, flight, prediction)?;
    if let Some(fl) = flight {
        tether_figure(dir, fl)?;
        switching_figure(dir, fl)?;
    }
    Ok(())
}

fn hours(t_s: f64) -> f64 {
    t_s / 3_600.0
}

/// One line series.
fn line<'a>(label: &'static str, points: &'a [(f64, f64)]) -> Series<'a> {
    Series {
        label,
        points,
        dots: false,
    }
}

/// `elements.svg`: mean a, e, ω of the full model (orbit means) and of the averaged
/// model. A model that did not run gets no legend entry: an averaged-only run claims no
/// full model.
fn elements_figure(
    dir: &Path,
    flight: Option<&Flight>,
    prediction: Option<&Prediction>,
) -> Result<(), PlotError> {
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
    let a = (
        means(|m| m.a_m / 1e3),
        averaged(|el| el.semi_major_axis_m / 1e3),
    );
    let e = (means(|m| m.e), averaged(|el| el.eccentricity));
    let w = (
        means(|m| m.omega_rad.to_degrees()),
        averaged(|el| el.arg_perigee_rad.to_degrees()),
    );
    type Curves = (Vec<(f64, f64)>, Vec<(f64, f64)>);
    fn pair(curves: &Curves) -> Vec<Series<'_>> {
        let (full, avg) = curves;
        [
            line("full model (orbit means)", full),
            line("averaged model", avg),
        ]
        .into_iter()
        .filter(|s| !s.points.is_empty())
        .collect()
    }
    let title = match (flight, prediction) {
        (Some(_), Some(_)) => "Mean elements: full dynamics in the loop against the averaged model",
        (Some(_), None) => "Mean elements: full dynamics in the loop",
        (None, _) => "Mean elements: averaged model only (the controller did not fly)",
    };
    let panels = [
        Panel {
            y_label: "a (km)",
            series: pair(&a),
        },
        Panel {
            y_label: "e",
            series: pair(&e),
        },
        Panel {
            y_label: "ω (deg)",
            series: pair(&w),
        },
    ];
    plot::stacked(&dir.join("elements.svg"), title, "t (h)", &panels)
}

/// `tether.svg`: length, reel rate, spin rate and spin angular momentum.
fn tether_figure(dir: &Path, fl: &Flight) -> Result<(), PlotError> {
    let rows = |f: fn(&Row) -> f64| -> Vec<(f64, f64)> {
        fl.rows.iter().map(|r| (hours(r.t_s), f(r))).collect()
    };
    let (length, rate) = (rows(|r| r.length_m / 1e3), rows(|r| r.length_rate_m_s));
    let (spin, h) = (rows(|r| r.spin_rate_rad_s), rows(|r| r.spin_momentum_m2_s));
    let panel = |y_label, label, points| Panel {
        y_label,
        series: vec![line(label, points)],
    };
    plot::stacked(
        &dir.join("tether.svg"),
        "Tether length, reel rate, spin rate and spin angular momentum",
        "t (h)",
        &[
            panel("l (km)", "length", &length),
            panel("dl/dt (m/s)", "reel rate", &rate),
            panel("φ̇+α̇ (rad/s)", "spin rate", &spin),
            panel("h_s (m²/s)", "spin momentum", &h),
        ],
    )
}

/// `switching.svg`: the phase of every length transition's midpoint and its error
/// against the ideal switching point.
fn switching_figure(dir: &Path, fl: &Flight) -> Result<(), PlotError> {
    type Points = Vec<(f64, f64)>;
    let (mids, errors): (Points, Points) = logbook::switches(&fl.records)
        .iter()
        .map(|sw| {
            let t = hours(sw.start_tick as f64 * fl.tick_s);
            ((t, sw.mid_rad.to_degrees()), (t, sw.error_rad.to_degrees()))
        })
        .unzip();
    let dots = |label, points| Series {
        label,
        points,
        dots: true,
    };
    plot::stacked(
        &dir.join("switching.svg"),
        "Switching phases of the length transitions (midpoint against the ideal point)",
        "t (h)",
        &[
            Panel {
                y_label: "midpoint phase (deg)",
                series: vec![dots("f or α at mid-transition", &mids)],
            },
            Panel {
                y_label: "error (deg)",
                series: vec![dots("midpoint − ideal", &errors)],
            },
        ],
    )
}

/// The figure of a command log, `log.svg`: commanded rates, lengths acted on, modes and
/// switching errors against time.
///
/// # Errors
/// [`PlotError`] when the file cannot be drawn.
pub fn of_log(out: &Path, log: &Log) -> Result<(), PlotError> {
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
