//! The fault matrix: every injected fault kind in every mode, flown in SIL, each ending in
//! its documented, logged state; the table is `docs/fault-matrix.md`, generated here.
//!
//! Each cell is a 40 s run: the mode entered at 10 s (a telecommand, or for safe a
//! tension spike at 5 s), the fault injected at 20 s, and the cell shows the mode at the
//! end and the first reaction logged from 20 s on (records for law direction changes and
//! accepted orbit updates are not reactions). Every run has an orbit update every 5 s
//! and an orbit timeout of 10 s, so `orbit-loss` shows within the run. The test fails
//! when a mode is not reached before its fault, when a cell is not one of the reactions
//! documented for its fault (`documented`, the README's fault paragraph and
//! `safety.rs`'s priority table), or when `docs/fault-matrix.md` is not the table it
//! generates: it then prints the file it expects, and writes it with
//! `TETHER_WRITE_FAULT_MATRIX=1`.

use tether_controller::log::{Reason, Verdict};
use tether_sim::logbook::reason_name;
use tether_sim::scenario::{
    self, FaultKind, Scenario, SelectableMode, TelecommandKind, TimedFault, TimedTelecommand,
};
use tether_sim::sil::{Flight, RunOptions, fly};

/// A column: the mode a run is in when its fault comes.
struct Column {
    name: &'static str,
    builtin: &'static str,
    select: Option<(SelectableMode, Option<f64>)>,
}

const fn col(
    name: &'static str,
    builtin: &'static str,
    select: Option<(SelectableMode, Option<f64>)>,
) -> Column {
    Column {
        name,
        builtin,
        select,
    }
}

const COLUMNS: [Column; 12] = [
    col("idle", "raise-apsides", None),
    col("hold", "raise-apsides", Some((SelectableMode::Hold, None))),
    col("safe", "raise-apsides", None),
    col(
        "spin-up",
        "spin-up",
        Some((SelectableMode::SpinUp, Some(1.0))),
    ),
    col(
        "spin-down",
        "spin-down",
        Some((SelectableMode::SpinDown, Some(0.006))),
    ),
    col(
        "raise-apsides",
        "raise-apsides",
        Some((SelectableMode::RaiseApsides, None)),
    ),
    col(
        "lower-apsides",
        "raise-apsides",
        Some((SelectableMode::LowerApsides, None)),
    ),
    col(
        "advance-perigee",
        "advance-perigee",
        Some((SelectableMode::AdvancePerigee, None)),
    ),
    col(
        "regress-perigee",
        "advance-perigee",
        Some((SelectableMode::RegressPerigee, None)),
    ),
    col(
        "hold-apsides",
        "hold-apsides",
        Some((SelectableMode::HoldApsides, Some(-3.0e-4))),
    ),
    col(
        "frozen-orbit",
        "frozen-orbit",
        Some((SelectableMode::FrozenOrbit, Some(-3.0e-4))),
    ),
    col(
        "reel-to",
        "realistic-winch",
        Some((SelectableMode::ReelTo, Some(21_000.0))),
    ),
];

/// A row: a fault as injected at 20 s (kind, duration s, magnitude) and its label.
const ROWS: [(&str, FaultKind, f64, f64); 11] = [
    ("winch-stall, 5 s", FaultKind::WinchStall, 5.0, 0.0),
    ("winch-slip 50 %, 5 s", FaultKind::WinchSlip, 5.0, 0.5),
    (
        "tension-spike 10 × limit, 1 s",
        FaultKind::TensionSpike,
        1.0,
        SPIKE,
    ),
    ("alpha-dropout, 5 s", FaultKind::AlphaDropout, 5.0, 0.0),
    ("orbit-loss", FaultKind::OrbitLoss, 0.0, 0.0),
    ("encoder-dropout, 5 s", FaultKind::EncoderDropout, 5.0, 0.0),
    ("encoder-nan, 5 s", FaultKind::EncoderNan, 5.0, 0.0),
    (
        "encoder-late 3 ticks, 5 s",
        FaultKind::EncoderLate,
        5.0,
        3.0,
    ),
    (
        "tension-late 3 ticks, 5 s",
        FaultKind::TensionLate,
        5.0,
        3.0,
    ),
    ("reset, off 0.5 s", FaultKind::Reset, 0.5, 1e6),
    ("reset, off 3 s", FaultKind::Reset, 3.0, 1e6),
];

const FAULT_S: f64 = 20.0;

/// A tension spike's magnitude: this times the run's `tension_max_n`.
const SPIKE: f64 = 10.0;

fn scenario_of(column: &Column, fault: Option<TimedFault>) -> Scenario {
    let mut s = scenario::builtin(column.builtin).expect("built-in");
    s.duration_s = 40.0;
    s.sensors.orbit_update_period_s = 5.0;
    // Two update periods and a fix's conversion (`FIX_STAGES` ticks): an update lost in a
    // reset's tick must not leave the orbit in use stale while the next one converts.
    s.controller.orbit_timeout_ticks = 120;
    s.telecommands = column
        .select
        .map(|(mode, target)| TimedTelecommand {
            at_s: 10.0,
            command: TelecommandKind::Select,
            mode: Some(mode),
            target,
        })
        .into_iter()
        .collect();
    if column.builtin == "realistic-winch" {
        s.winch.rate_max_m_s = 50.0;
        s.winch.accel_max_m_s2 = 2.0;
    }
    if column.name == "safe" {
        s.faults.push(TimedFault {
            at_s: 5.0,
            kind: FaultKind::TensionSpike,
            duration_s: 1.0,
            magnitude: SPIKE,
        });
    }
    s.faults.extend(fault);
    let limit = s.controller.tension_max_n;
    for f in &mut s.faults {
        if f.kind == FaultKind::TensionSpike {
            f.magnitude *= limit;
        }
    }
    s.validate().expect("valid scenario");
    s
}

fn flown(s: &Scenario) -> Flight {
    let options = RunOptions {
        sample_period_s: 0.0,
        progress: None,
        interrupt: None,
    };
    fly(s, &options).expect("flies")
}

/// The mode at time `t_s`, from the rows.
fn mode_at(f: &Flight, t_s: f64) -> String {
    f.rows
        .iter()
        .rev()
        .find(|r| r.t_s <= t_s)
        .map_or_else(String::new, |r| r.mode.clone())
}

/// The first reaction logged from the fault on, `—` for none.
fn reaction(f: &Flight) -> String {
    let from = (FAULT_S / f.tick_s).round() as u64;
    f.records
        .iter()
        .filter(|r| r.tick.count() >= from)
        .find(|r| {
            !matches!(
                r.reason,
                Reason::Law | Reason::OrbitUpdate(Verdict::Accepted)
            )
        })
        .map_or_else(|| "—".to_owned(), |r| reason_name(&r.reason))
}

/// The cells the documentation allows for a fault in a mode: (end mode, first reaction).
/// A law stops to hold on a stale or non-finite input (reason `stop: …`), goes safe on
/// an over-limit (`over limit: …`); idle, hold and safe keep their mode and log the
/// newly raised fault; a stalled or slipping drum is detected only while the winch is
/// commanded to move (`WinchTracking`), so a law whose winch holds during the fault flies
/// on; a late encoder reading is not a fault; a reset shorter than `alpha_timeout_ticks`
/// resumes, a longer one holds with `StaleSnapshot`.
fn documented(fault: FaultKind, long_reset: bool, mode: &str) -> Vec<(String, String)> {
    let law = !matches!(mode, "idle" | "hold" | "safe");
    let stays = |reason: &str| (mode.to_owned(), reason.to_owned());
    let stop = |reason: &str| {
        let r = format!("stop: {reason}");
        if law {
            ("hold".to_owned(), r)
        } else {
            (mode.to_owned(), r)
        }
    };
    match fault {
        FaultKind::TensionSpike => vec![("safe".to_owned(), "over limit: Tension".to_owned())],
        FaultKind::WinchStall | FaultKind::WinchSlip => vec![
            stays("—"),
            ("safe".to_owned(), "over limit: WinchTracking".to_owned()),
        ],
        FaultKind::AlphaDropout => vec![stop("StaleAlpha")],
        FaultKind::OrbitLoss => vec![stop("StaleOrbit")],
        FaultKind::EncoderDropout => vec![stop("StaleLength")],
        FaultKind::EncoderNan => vec![stop("NonFinite")],
        FaultKind::EncoderLate | FaultKind::TensionLate => vec![stays("—")],
        FaultKind::Reset if long_reset => {
            let end = if law { "hold" } else { mode };
            vec![(end.to_owned(), "stop: StaleSnapshot".to_owned())]
        }
        FaultKind::Reset => vec![stays("—")],
    }
}

/// The matrix as Markdown rows, after checking every cell against the documentation.
fn matrix() -> String {
    let mut out = String::from("| fault \\ mode |");
    for c in &COLUMNS {
        out.push_str(&format!(" {} |", c.name));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(COLUMNS.len()));
    out.push('\n');
    let mut wrong = Vec::new();
    for (label, kind, duration_s, magnitude) in ROWS {
        out.push_str(&format!("| {label} |"));
        for c in &COLUMNS {
            let fault = TimedFault {
                at_s: FAULT_S,
                kind,
                duration_s,
                magnitude,
            };
            let f = flown(&scenario_of(c, Some(fault)));
            let before = mode_at(&f, FAULT_S - 0.05);
            assert_eq!(before, c.name, "{label}: mode before the fault");
            let end = mode_at(&f, f.end_s);
            let logged = reaction(&f);
            let cell = (end.clone(), logged.clone());
            if !documented(kind, duration_s > 2.0, c.name).contains(&cell) {
                wrong.push(format!(
                    "{label} in {}: ends {end}, logged {logged}",
                    c.name
                ));
            }
            out.push_str(&format!(" {end} · {logged} |"));
        }
        out.push('\n');
    }
    assert!(
        wrong.is_empty(),
        "cells not as documented:\n{}",
        wrong.join("\n")
    );
    out
}

const PREAMBLE: &str = "# Fault matrix\n\n\
Every fault the simulator injects (`[[fault]]` kinds, README), in every mode, flown in \
SIL on the full dynamics. Each cell is a 40 s run: the mode entered at 10 s (safe: by \
a tension spike of ten times `tension_max_n` at 5 s), the fault at 20 s; it shows the mode at the end of the run and \
the first reaction in the command log from 20 s on (`—`: none, the mode flies on). Orbit \
updates come every 5 s and go stale after 12 s, so `orbit-loss` shows within the run. \
A stalled or slipping drum is seen only while the winch is told to move. A short reset \
resumes from the flash; one of `alpha_timeout_ticks` (2 s) or more holds.\n\n\
Processor in the loop: every fault but `reset` acts on the host's sensors and winch, so \
the target steps on the same inputs, bit for bit, and decides as SIL does. The `reset` \
fault resets the target itself (the `pil` firmware: its snapshot save cut at the fault's \
byte, then `SCB::sys_reset`; restored from RAM the reset keeps): `hil-shim/firmware/pil-acceptance` flies \
`hil-shim/firmware/pil-reset.toml` (four resets mid raise-apsides, three resumed and one \
stale) on QEMU and requires `commands.log` and `timeseries.csv` identical to SIL's, and \
`sil::pil::tests::loopback_pil_equals_sil_across_resets` does the same for reel-to on the \
in-process target; this table is SIL's.\n\n\
Generated by `tests/tests/integration/fault_matrix.rs`, which checks every cell against \
the documented reactions and fails when this file is out of date \
(`TETHER_WRITE_FAULT_MATRIX=1` rewrites it).\n\n";

/// The matrix in `docs/fault-matrix.md` is the one the runs give, and every cell is a
/// documented reaction. Catches a fault whose reaction changed (planted: a stale
/// restore that leaves a maneuver idle instead of hold fails the nine law cells of
/// `reset, off 3 s`) and a stale table.
#[test]
fn fault_matrix_is_documented_and_up_to_date() {
    let text = format!("{PREAMBLE}{}", matrix());
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/fault-matrix.md");
    if std::env::var_os("TETHER_WRITE_FAULT_MATRIX").is_some() {
        std::fs::write(path, &text).expect("write docs/fault-matrix.md");
    }
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        on_disk == text,
        "docs/fault-matrix.md is out of date; it should read:\n{text}"
    );
}
