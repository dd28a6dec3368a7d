//! SVG plots of a run: stacked panels sharing the time axis, each with its legend beside
//! the data, the run's events marked as vertical lines, long series drawn as a line of
//! bucket means inside their min/max envelope.
//!
//! Plots are drawn with `plotters` (SVG backend only: no font files or system libraries
//! are needed, the text is left to the SVG viewer).

use crate::output::decimate::Sample;
use crate::output::events::EventKind;
use crate::output::ticks;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A line through the samples, inside the band of their min/max envelope.
    Line,
    /// One dot per sample (events such as switching transitions).
    Dots,
}

/// One curve of a panel.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// The samples (already decimated: see [`crate::output::decimate`]).
    pub samples: Vec<Sample>,
    /// Line or dots.
    pub style: Style,
}

/// A horizontal reference line: a limit, a threshold.
pub struct Level {
    /// Legend label.
    pub label: String,
    /// Its value.
    pub y: f64,
}

/// One panel: a y quantity against the shared x axis.
pub struct Panel {
    /// Y axis label with its unit.
    pub y_label: String,
    /// Curves drawn in the panel.
    pub series: Vec<Series>,
    /// Reference lines (drawn dashed).
    pub levels: Vec<Level>,
    /// Names for the integer y values 0, 1, …: the y axis is categorical (modes).
    pub categories: Vec<String>,
    /// The smallest change of y that means something: a panel whose data span less is
    /// drawn flat at its mean, with the threshold stated, not float noise at full scale.
    pub resolution: f64,
    /// Scale the y axis on the bulk of the data (2nd–98th percentile, widened); points
    /// beyond are drawn on the edge and counted in the legend.
    pub robust: bool,
    /// Why the panel can be empty, shown in place of the data when it is.
    pub empty_note: String,
}

impl Panel {
    /// A panel of `series` with no levels or categories, resolution `resolution`.
    pub fn new(y_label: &str, series: Vec<Series>, resolution: f64, empty_note: &str) -> Self {
        Self {
            y_label: y_label.to_owned(),
            series,
            levels: Vec::new(),
            categories: Vec::new(),
            resolution,
            robust: false,
            empty_note: empty_note.to_owned(),
        }
    }

    fn is_empty(&self) -> bool {
        self.series.iter().all(|s| s.samples.is_empty())
    }
}

/// One event marker: a vertical line on every panel at `x`.
#[derive(Debug, Clone, Copy)]
pub struct Marker {
    /// Where, in x units.
    pub x: f64,
    /// What kind (its colour).
    pub kind: EventKind,
}

/// A figure: its title, x axis, panels and event markers.
pub struct Figure<'a> {
    /// Title above the panels.
    pub title: &'a str,
    /// X axis label with its unit.
    pub x_label: &'a str,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Events marked on every panel.
    pub markers: Vec<Marker>,
    /// The x range, when it is known (a run's duration); else that of the data.
    pub x_range: Option<(f64, f64)>,
}

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw {path}: {message}")]
pub struct PlotError {
    /// The file being drawn.
    pub path: String,
    /// What the drawing backend reported.
    pub message: String,
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// The colour of an event kind's markers.
fn marker_color(kind: EventKind) -> RGBColor {
    match kind {
        EventKind::Mode => RGBColor(120, 120, 120),
        EventKind::Refusal => RGBColor(230, 120, 0),
        EventKind::Fault => RGBColor(200, 0, 160),
        EventKind::Safe => RGBColor(220, 0, 0),
    }
}

/// Width of the figure and of the legend column beside the panels, px.
const WIDTH: u32 = 1100;
const LEGEND_W: u32 = 250;
const PANEL_H: u32 = 230;

type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// Draws `figure` into an SVG file.
///
/// # Errors
/// [`PlotError`] when the file cannot be written.
pub fn draw(path: &Path, figure: &Figure<'_>) -> Result<(), PlotError> {
    let fail = |e: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let n = u32::try_from(figure.panels.len().max(1)).unwrap_or(1);
    let root = SVGBackend::new(path, (WIDTH, 40 + PANEL_H * n)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let root = root
        .titled(figure.title, ("sans-serif", 20))
        .map_err(|e| fail(&e))?;
    let x_range = figure
        .x_range
        .filter(|(a, b)| b > a)
        .unwrap_or_else(|| x_extent(&figure.panels, &figure.markers));
    let scales: Vec<YScale> = figure.panels.iter().map(YScale::of).collect();
    // One left margin for every panel, wide enough for the widest y labels of any: the
    // panels share the time axis, so t = 0 must sit at the same x in each.
    let label_w = figure
        .panels
        .iter()
        .zip(&scales)
        .map(|(p, scale)| y_label_chars(p, scale))
        .max()
        .unwrap_or(0);
    let areas = root.split_evenly((n as usize, 1));
    for ((panel, scale), area) in figure.panels.iter().zip(&scales).zip(areas) {
        let (plot_area, legend_area) = area.split_horizontally(WIDTH - LEGEND_W);
        let frame = PanelFrame {
            x_range,
            label_w,
            figure,
        };
        let legend = draw_panel(&plot_area, panel, scale, &frame).map_err(|e| fail(&e))?;
        draw_legend(&legend_area, &legend).map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}

/// One legend entry: a swatch and a label.
struct Entry {
    label: String,
    color: RGBColor,
    swatch: Swatch,
}

#[derive(Clone, Copy)]
enum Swatch {
    Line,
    Dot,
    Dashed,
    Band,
    Note,
}

type DrawResult<T> = Result<T, DrawingAreaErrorKind<std::io::Error>>;

/// What every panel of a figure shares: the x range, the width of the y labels'
/// column (characters), the markers and the x label.
struct PanelFrame<'f, 'a> {
    x_range: (f64, f64),
    label_w: usize,
    figure: &'f Figure<'a>,
}

/// Characters of a panel's widest y label on `scale`.
fn y_label_chars(panel: &Panel, scale: &YScale) -> usize {
    match panel.categories.iter().map(|c| c.chars().count()).max() {
        Some(widest) => widest,
        None => {
            ticks::Ticks::new(scale.range.0, scale.range.1).widest(scale.range.0, scale.range.1)
        }
    }
}

/// Draws one panel's axes, data, levels and markers; returns its legend entries.
fn draw_panel(
    area: &Area<'_>,
    panel: &Panel,
    scale: &YScale,
    frame: &PanelFrame<'_, '_>,
) -> DrawResult<Vec<Entry>> {
    let mut chart = axes(area, panel, scale, frame)?;
    let mut legend = draw_markers(&mut chart, &frame.figure.markers, scale.range)?;
    if panel.is_empty() {
        let (w, h) = area.dim_in_pixel();
        let text = format!("no data: {}", panel.empty_note);
        let at = (
            i32::try_from(w / 4).unwrap_or(0),
            i32::try_from(h / 2).unwrap_or(0),
        );
        let font = ("sans-serif", 16).into_font().color(&BLACK);
        area.draw(&Text::new(text, at, font))?;
        return Ok(legend);
    }
    legend.splice(0..0, draw_data(&mut chart, panel, scale)?);
    legend.extend(draw_levels(&mut chart, panel, scale)?);
    if let Some(note) = &scale.note {
        legend.push(Entry {
            label: note.clone(),
            color: BLACK,
            swatch: Swatch::Note,
        });
    }
    Ok(legend)
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The panel's chart with its axes drawn: the figure's shared y label column, the names
/// of a categorical axis at its integers.
fn axes<'a, 'b>(
    area: &'a Area<'b>,
    panel: &Panel,
    scale: &YScale,
    frame: &PanelFrame<'_, '_>,
) -> DrawResult<Chart<'a, 'b>> {
    let x_range = frame.x_range;
    let (y0, y1) = scale.range;
    let (y_ticks, x_ticks) = (
        ticks::Ticks::new(y0, y1),
        ticks::Ticks::new(x_range.0, x_range.1),
    );
    let categories = &panel.categories;
    let y_label_of = |v: &f64| {
        if categories.is_empty() {
            y_ticks.label(*v)
        } else {
            category_label(categories, *v)
        }
    };
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(28 + 7 * u32::try_from(frame.label_w).unwrap_or(12))
        .build_cartesian_2d(x_range.0..x_range.1, y0..y1)?;
    let x_label_of = |v: &f64| x_ticks.label(*v);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(frame.figure.x_label)
        .y_desc(panel.y_label.as_str())
        .x_labels(8)
        .x_label_formatter(&x_label_of)
        .y_label_formatter(&y_label_of)
        .y_labels(if categories.is_empty() {
            6
        } else {
            categories.len() * 2 + 1
        });
    mesh.draw()?;
    Ok(chart)
}

/// Draws the series of a panel, clamped to the scale; returns their legend entries.
fn draw_data(chart: &mut Chart<'_, '_>, panel: &Panel, scale: &YScale) -> DrawResult<Vec<Entry>> {
    let mut legend = Vec::new();
    let clamp = |y: f64| scale.clamp(y);
    for (i, series) in panel.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts = &series.samples;
        let banded = series.style == Style::Line && pts.iter().any(|s| s.lo < s.hi);
        if banded {
            let mut band: Vec<(f64, f64)> = pts.iter().map(|s| (s.x, clamp(s.hi))).collect();
            band.extend(pts.iter().rev().map(|s| (s.x, clamp(s.lo))));
            let fill = color.mix(0.25).filled();
            chart.draw_series(std::iter::once(Polygon::new(band, fill)))?;
        }
        // A line of one sample (a run of one orbit mean) is drawn as its dot.
        let swatch = if series.style == Style::Dots || pts.len() == 1 {
            // A decimated dot stands for its bucket's extremes, not their mean.
            let dots = pts.iter().flat_map(|s| extremes(s).map(|y| (s.x, y)));
            chart.draw_series(dots.map(|(x, y)| Circle::new((x, clamp(y)), 2, color.filled())))?;
            Swatch::Dot
        } else {
            let line = pts.iter().map(|s| (s.x, clamp(s.y)));
            chart.draw_series(LineSeries::new(line, color))?;
            Swatch::Line
        };
        let label = series.label.clone();
        legend.push(Entry {
            label,
            color,
            swatch,
        });
        if banded {
            let label = "min–max envelope".to_owned();
            legend.push(Entry {
                label,
                color,
                swatch: Swatch::Band,
            });
        }
    }
    Ok(legend)
}

/// Draws the reference lines within the scale (dashed); one beyond it is only named.
fn draw_levels(chart: &mut Chart<'_, '_>, panel: &Panel, scale: &YScale) -> DrawResult<Vec<Entry>> {
    let mut legend = Vec::new();
    let (x0, x1) = (chart.x_range().start, chart.x_range().end);
    for level in &panel.levels {
        if !scale.shows(level.y) {
            let label = format!("{} (off scale)", level.label);
            legend.push(Entry {
                label,
                color: BLACK,
                swatch: Swatch::Note,
            });
            continue;
        }
        let y = level.y;
        let style = BLACK.stroke_width(1);
        chart.draw_series(DashedLineSeries::new([(x0, y), (x1, y)], 6, 4, style))?;
        let label = level.label.clone();
        legend.push(Entry {
            label,
            color: BLACK,
            swatch: Swatch::Dashed,
        });
    }
    Ok(legend)
}

/// Draws the event markers; returns a legend entry per kind drawn, with its count.
fn draw_markers(
    chart: &mut Chart<'_, '_>,
    markers: &[Marker],
    (y0, y1): (f64, f64),
) -> DrawResult<Vec<Entry>> {
    let mut legend = Vec::new();
    for kind in EventKind::ALL {
        let color = marker_color(kind);
        let xs: Vec<f64> = markers
            .iter()
            .filter(|m| m.kind == kind)
            .map(|m| m.x)
            .collect();
        if xs.is_empty() {
            continue;
        }
        chart.draw_series(
            xs.iter()
                .map(|&x| PathElement::new([(x, y0), (x, y1)], color.mix(0.7).stroke_width(1))),
        )?;
        legend.push(Entry {
            label: format!("{} ({})", kind.name(), xs.len()),
            color,
            swatch: Swatch::Line,
        });
    }
    Ok(legend)
}

/// Draws the legend column beside a panel.
fn draw_legend(area: &Area<'_>, entries: &[Entry]) -> DrawResult<()> {
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    for (i, e) in entries.iter().enumerate() {
        let y = 20 + 18 * i32::try_from(i).unwrap_or(0);
        let style = e.color.stroke_width(2);
        match e.swatch {
            Swatch::Line => area.draw(&PathElement::new([(4, y), (24, y)], style))?,
            Swatch::Dot => area.draw(&Circle::new((14, y), 3, e.color.filled()))?,
            Swatch::Band => area.draw(&Rectangle::new(
                [(4, y - 5), (24, y + 5)],
                e.color.mix(0.25).filled(),
            ))?,
            Swatch::Dashed => {
                area.draw(&PathElement::new([(4, y), (10, y)], style))?;
                area.draw(&PathElement::new([(16, y), (24, y)], style))?;
            }
            Swatch::Note => {}
        }
        area.draw(&Text::new(e.label.clone(), (30, y - 7), font.clone()))?;
    }
    Ok(())
}

/// The values a dot sample stands for: itself, or its bucket's smallest and largest.
fn extremes(s: &Sample) -> impl Iterator<Item = f64> {
    let both = s.lo < s.hi;
    [if both { s.lo } else { s.y }, s.hi]
        .into_iter()
        .take(if both { 2 } else { 1 })
}

/// The label of a categorical axis at `v`: the name at integer positions only.
fn category_label(categories: &[String], v: f64) -> String {
    let i = v.round();
    if (v - i).abs() > 1e-6 || i < 0.0 {
        return String::new();
    }
    categories.get(i as usize).cloned().unwrap_or_default()
}

/// The x range of the data and of the markers.
fn x_extent(panels: &[Panel], markers: &[Marker]) -> (f64, f64) {
    let xs = panels
        .iter()
        .flat_map(|p| p.series.iter())
        .flat_map(|s| s.samples.iter().map(|p| p.x))
        .chain(markers.iter().map(|m| m.x));
    let (lo, hi) = min_max(xs).unwrap_or((0.0, 1.0));
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

/// Min and max of the finite values.
fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    lo.is_finite().then_some((lo, hi))
}

/// A panel's y range and what it says about data it does not show at full scale.
struct YScale {
    range: (f64, f64),
    note: Option<String>,
}

impl YScale {
    fn of(panel: &Panel) -> Self {
        if !panel.categories.is_empty() {
            let n = panel.categories.len() as f64;
            return Self {
                range: (-0.5, n - 0.5),
                note: None,
            };
        }
        let data = panel
            .series
            .iter()
            .flat_map(|s| s.samples.iter().flat_map(|p| [p.lo, p.y, p.hi]));
        let Some((lo, hi)) = min_max(data) else {
            return Self {
                range: (0.0, 1.0),
                note: None,
            };
        };
        // A level near the data is shown; one far from it (a limit never approached) is
        // only named, so it does not flatten the data.
        let reach = (hi - lo).max(lo.abs().max(hi.abs()));
        let near = panel
            .levels
            .iter()
            .map(|l| l.y)
            .filter(|y| *y >= lo - reach && *y <= hi + reach);
        let (lo, hi) = min_max(near.chain([lo, hi])).unwrap_or((lo, hi));
        if hi - lo < panel.resolution {
            let mid = 0.5 * (lo + hi);
            let r = panel.resolution;
            let note = format!("flat: varies by < {} (drawn at its mean)", ticks::short(r));
            return Self {
                range: (mid - r, mid + r),
                note: Some(note),
            };
        }
        if panel.robust {
            return Self::robust(panel, (lo, hi));
        }
        let pad = 0.05 * (hi - lo);
        Self {
            range: (lo - pad, hi + pad),
            note: None,
        }
    }

    /// The 2nd–98th percentile range widened by half its span either side; the points
    /// beyond are counted.
    fn robust(panel: &Panel, (lo, hi): (f64, f64)) -> Self {
        let mut ys: Vec<f64> = panel
            .series
            .iter()
            .flat_map(|s| s.samples.iter().flat_map(extremes))
            .filter(|v| v.is_finite())
            .collect();
        ys.sort_by(f64::total_cmp);
        let at = |q: f64| ys[((ys.len() - 1) as f64 * q).round() as usize];
        let (q0, q1) = (at(0.02), at(0.98));
        let pad = (0.5 * (q1 - q0)).max(panel.resolution);
        let range = (
            (q0 - pad).max(lo - 0.05 * (hi - lo)),
            (q1 + pad).min(hi + 0.05 * (hi - lo)),
        );
        let off = ys.iter().filter(|&&y| y < range.0 || y > range.1).count();
        let note = (off > 0).then(|| {
            let worst = if hi.abs() > lo.abs() { hi } else { lo };
            format!(
                "{off} off scale, on the edge (extreme {})",
                ticks::short(worst)
            )
        });
        Self { range, note }
    }

    /// Whether `y` is within the range.
    fn shows(&self, y: f64) -> bool {
        (self.range.0..=self.range.1).contains(&y)
    }

    /// `y` within the range (off-scale points drawn on its edge).
    fn clamp(&self, y: f64) -> f64 {
        y.clamp(self.range.0, self.range.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dots(ys: &[f64]) -> Series {
        let samples = ys
            .iter()
            .enumerate()
            .map(|(i, &y)| Sample::exact(i as f64, y))
            .collect();
        Series {
            label: "d".to_owned(),
            samples,
            style: Style::Dots,
        }
    }

    /// The engage transition (20° off) does not set the scale of switching errors of
    /// about ±0.04°: the axis spans the bulk, the outlier is counted. Catches the scale
    /// that put the real errors flat on zero.
    #[test]
    fn an_outlier_does_not_set_a_robust_scale() {
        let mut ys: Vec<f64> = (0..40)
            .map(|i| if i % 2 == 0 { 0.04 } else { -0.03 })
            .collect();
        ys[0] = 20.0;
        let mut panel = Panel::new("error (deg)", vec![dots(&ys)], 1e-3, "");
        panel.robust = true;
        let scale = YScale::of(&panel);
        assert!(
            scale.range.1 < 0.2 && scale.range.0 > -0.2,
            "{:?}",
            scale.range
        );
        let note = scale.note.unwrap_or_default();
        assert!(note.starts_with("1 off scale"), "{note}");
    }

    /// The x of every x tick label `0` in an SVG (the label is on the line after its
    /// `<text … text-anchor="middle">`; y labels are anchored at their end).
    fn x_of_zero_labels(svg: &str) -> Vec<String> {
        let lines: Vec<&str> = svg.lines().collect();
        lines
            .windows(2)
            .filter(|w| w[0].contains("text-anchor=\"middle\"") && w[1].trim() == "0")
            .filter_map(|w| w[0].split('"').nth(1).map(str::to_owned))
            .collect()
    }

    /// Panels whose y labels differ in width (mode names, six-digit values, one digit)
    /// put t = 0 at the same x: the time axes line up. Catches the left margin that
    /// followed each panel's own labels (t = 0 between 55 and 120 px in `tether.svg`).
    #[test]
    fn every_panel_puts_t0_at_the_same_x() {
        let dir = std::env::temp_dir().join(format!("tether-plot-x0-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let series = |ys: &[f64]| {
            let samples = ys
                .iter()
                .enumerate()
                .map(|(i, &y)| Sample::exact(i as f64, y))
                .collect();
            vec![Series {
                label: "s".to_owned(),
                samples,
                style: Style::Line,
            }]
        };
        let mut mode = Panel::new("mode", series(&[0.0, 1.0, 1.0]), 0.0, "");
        mode.categories = vec!["idle".to_owned(), "raise-apsides".to_owned()];
        let figure = Figure {
            title: "t",
            x_label: "t (h)",
            panels: vec![
                mode,
                Panel::new("h", series(&[0.0, -300_000.0, -150_000.0]), 1e-9, ""),
                Panel::new("w", series(&[0.0, 4.0, 1.0]), 1e-9, ""),
            ],
            markers: Vec::new(),
            x_range: Some((0.0, 2.0)),
        };
        let path = dir.join("x0.svg");
        draw(&path, &figure).unwrap();
        let xs = x_of_zero_labels(&std::fs::read_to_string(&path).unwrap());
        assert_eq!(xs.len(), 3, "one t = 0 label per panel: {xs:?}");
        assert!(xs.iter().all(|x| *x == xs[0]), "{xs:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Float noise (an e that varies by 1e-21) is drawn flat at its mean on a scale of
    /// the panel's resolution, with the threshold stated, not at full scale.
    #[test]
    fn float_noise_is_drawn_flat() {
        let panel = Panel::new("e", vec![dots(&[0.024, 0.024 + 1e-21, 0.024])], 1e-9, "");
        let scale = YScale::of(&panel);
        assert!((scale.range.1 - scale.range.0 - 2e-9).abs() < 1e-15);
        assert!(scale.note.unwrap_or_default().contains("< 1e-9"));
    }

    /// An empty panel says why it is empty, and a figure of a long series stays small
    /// once decimated (a 30-day run's tether.svg was 8 MB of every sample). Catches a
    /// figure that draws every point or leaves an empty frame unexplained.
    #[test]
    fn empty_panels_say_why_and_long_series_stay_small() {
        let dir = std::env::temp_dir().join(format!("tether-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let points: Vec<(f64, f64)> = (0..200_000)
            .map(|i| (f64::from(i), (f64::from(i) / 50.0).sin()))
            .collect();
        let long = Series {
            label: "long".to_owned(),
            samples: crate::output::decimate::samples(&points),
            style: Style::Line,
        };
        let figure = Figure {
            title: "t",
            x_label: "x",
            panels: vec![
                Panel::new("y", vec![long], 1e-9, ""),
                Panel::new("z", vec![], 1e-9, "nothing flew"),
            ],
            markers: vec![Marker {
                x: 10.0,
                kind: EventKind::Safe,
            }],
            x_range: None,
        };
        let path = dir.join("f.svg");
        draw(&path, &figure).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("no data: nothing flew"));
        assert!(svg.contains("safe mode (1)"));
        assert!(svg.len() < 250_000, "{} bytes", svg.len());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
