//! `report.html`: one self-contained page per run, for a reader with a browser and
//! nothing else (no network, no other file): the outcome first, the summary table, the
//! figures inline, the controller's decisions from the command log, the scenario.
//!
//! The page is built from the files of the output folder, so `tether-sim report DIR`
//! rebuilds it for any folder a run wrote.

use crate::logbook::Log;
use crate::output::events::{self, Event};
use crate::output::figures::RUN_FIGURES;
use crate::output::report::{self, Summary};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The page's file name in an output folder.
pub const FILE: &str = "report.html";

/// Most events the page lists (the rest are counted).
const MAX_EVENTS: usize = 1_000;

/// Why the page could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file of the folder could not be read, or the page not written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The folder has no `summary.json`: it is not a finished run's output folder.
    #[error("{0}: no summary.json: not the output folder of a finished run")]
    NotARun(PathBuf),
    /// `summary.json` is not a run summary.
    #[error("{path}: not a run summary: {source}")]
    Summary {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
}

fn read(path: &Path) -> Result<Option<Vec<u8>>, ReportError> {
    match std::fs::read(path) {
        Ok(bytes) => Ok(Some(bytes)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(ReportError::Io {
            path: path.to_owned(),
            source,
        }),
    }
}

/// Rebuilds `DIR/report.html` from the folder's `summary.json` and other files.
///
/// # Errors
/// [`ReportError::NotARun`] without `summary.json`, [`ReportError::Summary`] when it is
/// not a summary, [`ReportError::Io`] when a file cannot be read or written.
pub fn rebuild(dir: &Path) -> Result<PathBuf, ReportError> {
    let path = dir.join("summary.json");
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ReportError::NotARun(dir.to_owned()));
        }
        Err(source) => return Err(ReportError::Io { path, source }),
    };
    let summary: Summary =
        serde_json::from_str(&text).map_err(|source| ReportError::Summary { path, source })?;
    write(dir, &summary)
}

/// Writes `DIR/report.html` for `summary` and the files beside it.
///
/// # Errors
/// [`ReportError::Io`] when a file cannot be read or the page written.
pub fn write(dir: &Path, summary: &Summary) -> Result<PathBuf, ReportError> {
    let scenario = read(&dir.join("scenario.toml"))?;
    let log = read(&dir.join("commands.log"))?;
    let mut figures = Vec::new();
    for name in RUN_FIGURES {
        if let Some(svg) = read(&dir.join(name))? {
            figures.push((name, svg));
        }
    }
    let page = page(summary, scenario.as_deref(), log.as_deref(), &figures);
    let path = dir.join(FILE);
    std::fs::write(&path, page).map_err(|source| ReportError::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1150px;margin:1em auto;padding:0 1em;color:#222}\
#outcome{font-size:1.3em;font-weight:bold;padding:.6em;border-radius:4px}\
.nominal{background:#dff0d8;border:2px solid #3c763d}.departure{background:#f2dede;border:2px solid #a94442}\
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}\
th{background:#eee}td.l,th.l{text-align:left}img{max-width:100%;display:block;margin:1em 0;border:1px solid #ddd}\
pre{background:#f6f6f6;padding:.5em;overflow-x:auto}.note{color:#555}";

/// The whole page.
fn page(
    s: &Summary,
    scenario: Option<&[u8]>,
    log: Option<&[u8]>,
    figures: &[(&str, Vec<u8>)],
) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>{} — tether-sim report</title><style>{STYLE}</style></head><body>\n",
        escape(&s.scenario)
    );
    let class = if s.outcome.is_nominal() {
        "nominal"
    } else {
        "departure"
    };
    let _ = writeln!(
        out,
        "<p id=\"outcome\" class=\"{class}\">{}</p>",
        escape(&s.outcome.to_string())
    );
    let _ = writeln!(
        out,
        "<p>scenario <b>{}</b>, seed {}, {} ticks, {} s simulated; written by tether-sim {}</p>",
        escape(&s.scenario),
        s.seed,
        s.ticks,
        crate::output::ticks::short(s.duration_s),
        escape(&s.version)
    );
    out += &timeline_section(s);
    out += &summary_section(s);
    out += "<h2>Plots</h2>\n";
    if figures.is_empty() {
        out += "<p class=\"note\">no figures in this folder</p>\n";
    }
    for (name, svg) in figures {
        let _ = writeln!(
            out,
            "<img alt=\"{name}\" src=\"data:image/svg+xml;base64,{}\">",
            base64(svg)
        );
    }
    out += &events_section(log);
    out += "<h2>Scenario</h2>\n";
    match scenario {
        Some(text) => {
            let _ = writeln!(out, "<pre>{}</pre>", escape(&String::from_utf8_lossy(text)));
        }
        None => out += "<p class=\"note\">no scenario.toml in this folder</p>\n",
    }
    out + IMAGE_CHECK + "</body></html>\n"
}

/// Marks every image `data-state="loaded"` or `"broken"` once the page has loaded, so a
/// headless browser's DOM dump shows whether each figure was drawn.
const IMAGE_CHECK: &str = "<script>window.addEventListener('load',function(){\
for(const i of document.images){i.dataset.state=(i.complete&&i.naturalWidth>0)?'loaded':'broken';}\
document.body.dataset.images='checked';});</script>\n";

/// The modes flown.
fn timeline_section(s: &Summary) -> String {
    let mut out = String::from("<h2>Modes flown</h2>\n");
    if s.timeline.is_empty() {
        return out + "<p class=\"note\">the controller did not fly (averaged model only)</p>\n";
    }
    out += "<table><tr><th>from (s)</th><th>to (s)</th><th class=\"l\">mode</th><th class=\"l\">entered by</th></tr>\n";
    for sp in &s.timeline {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
            sp.from_s,
            sp.to_s,
            escape(&sp.mode),
            escape(&sp.entered_by)
        );
    }
    out + "</table>\n"
}

/// The summary table: full model against the averaged prediction over the compared span.
fn summary_section(s: &Summary) -> String {
    let mut out = String::from("<h2>Summary</h2>\n");
    out += &match s.compared_span_s {
        Some((a, b)) if b <= a => {
            format!("<p class=\"note\">{}</p>\n", report::single_mean_note(a))
        }
        Some((a, b)) => {
            format!("<p>rates over the span where the law flew: {a:.1} – {b:.1} s</p>\n")
        }
        None => "<p class=\"note\">no law flew: no averaged prediction to compare</p>\n".to_owned(),
    };
    for line in &s.averaged_schedules {
        let _ = writeln!(
            out,
            "<p class=\"note\">averaged schedule: {}</p>",
            escape(line)
        );
    }
    out += "<table><tr><th class=\"l\">rate</th><th>full model</th><th>averaged model</th></tr>\n";
    for row in report::rate_rows(s) {
        let _ = writeln!(
            out,
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td></tr>",
            escape(row.name),
            escape(&row.full),
            escape(&row.averaged)
        );
    }
    out += "</table>\n";
    if report::rate_rows(s)
        .iter()
        .any(|r| r.full.starts_with("0 (") || r.averaged.starts_with("0 ("))
    {
        let _ = writeln!(out, "<p class=\"note\">{}</p>", escape(report::ZERO_NOTE));
    }
    out + &elements_and_counts(s)
}

/// The mean elements, the energy account and the command counts.
fn elements_and_counts(s: &Summary) -> String {
    let mut out = String::new();
    if let (Some(i), Some(f)) = (s.initial, s.final_) {
        let _ = writeln!(
            out,
            "<p>mean a {:.1} → {:.1} m, e {:.6} → {:.6}, ω {:.5} → {:.5} deg</p>",
            i.a_m, f.a_m, i.e, f.e, i.omega_deg, f.omega_deg
        );
    }
    if let Some(c) = s.conservation {
        let _ = writeln!(
            out,
            "<p>energy change {:.6e} J/kg, winch work {:.6e} J/kg; |ΔM|/M {:.2e}, |ΔE − W|/|E0| {:.2e}</p>",
            c.energy_change_j_kg,
            c.winch_work_j_kg,
            c.angular_momentum_rel,
            c.energy_minus_work_rel
        );
    }
    let counts = |m: &std::collections::BTreeMap<String, u64>| {
        m.iter()
            .map(|(k, v)| format!("{} {v}", escape(k)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        out,
        "<p>winch commands: {}<br>log records by reason: {}</p>",
        counts(&s.commands),
        counts(&s.reasons)
    );
    out
}

/// The controller's decisions from the command log.
fn events_section(log: Option<&[u8]>) -> String {
    let mut out = String::from("<h2>Events (from commands.log)</h2>\n");
    let Some(bytes) = log else {
        return out
            + "<p class=\"note\">no commands.log in this folder (averaged model only)</p>\n";
    };
    let log = match Log::parse(bytes) {
        Ok(log) => log,
        Err(e) => {
            return out
                + &format!(
                    "<p class=\"note\">commands.log cannot be read: {}</p>\n",
                    escape(&e.to_string())
                );
        }
    };
    if !log.damage.is_empty() {
        out += "<p class=\"note\">commands.log is damaged: only its valid records are listed \
                (<code>tether-sim log inspect</code> says where)</p>\n";
    }
    let events: Vec<Event> = events::of_records(&log.records, log.tick_s());
    if events.is_empty() {
        return out + "<p class=\"note\">no mode change, refusal, fault or safe mode</p>\n";
    }
    out += "<table><tr><th>t (s)</th><th class=\"l\">kind</th><th class=\"l\">mode after</th><th class=\"l\">decision</th></tr>\n";
    for e in events.iter().take(MAX_EVENTS) {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
            report::round_us(e.t_s),
            e.kind.name(),
            e.mode,
            escape(&e.text)
        );
    }
    out += "</table>\n";
    if events.len() > MAX_EVENTS {
        let _ = writeln!(
            out,
            "<p class=\"note\">… and {} more (`tether-sim log inspect`)</p>",
            events.len() - MAX_EVENTS
        );
    }
    out
}

/// Text for HTML: `&`, `<`, `>` and `"` escaped.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out += "&amp;",
            '<' => out += "&lt;",
            '>' => out += "&gt;",
            '"' => out += "&quot;",
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 (RFC 4648, with padding), for the inline images.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(char::from(ALPHABET[(n >> (18 - 6 * i) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The encoder gives RFC 4648's test vectors (a wrong padding or bit order would not
    /// load as an image).
    #[test]
    fn base64_of_the_rfc_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
    }
}
