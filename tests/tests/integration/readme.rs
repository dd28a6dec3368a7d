//! The README's table of built-in scenarios is what `tether-sim run NAME` prints: every
//! built-in is flown for its own duration (full model and averaged prediction, as
//! `run` does) and its figures, at the three significant digits the table shows, must be
//! the table's. Catches a stale table (two figures of it had gone stale: advance-perigee
//! ȧ 0.46 against 0.497 m/h, frozen-orbit ω̇ 8.8e-10 against 9.69e-10 deg/s). On a
//! mismatch the test prints the rows the table should have.

use tether_sim::averaged::prediction::of_scenario;
use tether_sim::output::report::{Rates, Summary, summarize};
use tether_sim::scenario::{self, BUILTIN};
use tether_sim::sil::{RunOptions, fly};

/// `x` at three significant digits: plain between 0.01 and 1 000, else `d.dde±x`.
fn sig3(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    let m = x.abs();
    if (0.01..1_000.0).contains(&m) {
        let decimals = (2 - m.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

/// `x` at three significant digits, or `0` below `noise` (float round-off of a rate the
/// averaged model holds at zero: ȧ of 1e-25 m/h is no change).
fn cell(x: Option<f64>, noise: f64) -> String {
    x.map_or_else(
        || "—".to_owned(),
        |v| {
            if v.abs() < noise {
                "0".to_owned()
            } else {
                sig3(v)
            }
        },
    )
}

fn orbit_cell(r: Option<Rates>) -> String {
    r.map_or_else(
        || "—".to_owned(),
        |r| {
            format!(
                "ȧ {} m/h, ė {}/day, ω̇ {} deg/s",
                cell(r.a_m_per_h, 1e-12),
                cell(r.e_per_day, 1e-14),
                cell(r.omega_deg_per_s, 1e-15)
            )
        },
    )
}

/// The full-model and averaged-model cells of a built-in's row.
fn figures(name: &str, s: &Summary) -> (String, String) {
    match name {
        "spin-up" | "spin-down" => {
            let spin = |r: Option<Rates>| {
                r.map_or_else(
                    || "—".to_owned(),
                    |r| {
                        format!(
                            "Δh_s {} m²/s per orbit",
                            cell(r.spin_momentum_per_orbit_m2_s, 1e-9)
                        )
                    },
                )
            };
            (spin(s.rates_full), spin(s.rates_averaged))
        }
        "retrieval-energy" => {
            let c = s.conservation.expect("conservation");
            (
                format!(
                    "ΔE {} J/kg, winch work {} J/kg",
                    sig3(c.energy_change_j_kg),
                    sig3(c.winch_work_j_kg)
                ),
                "—".to_owned(),
            )
        }
        _ => (orbit_cell(s.rates_full), orbit_cell(s.rates_averaged)),
    }
}

/// The README table's full-model and averaged-model cells of each built-in.
fn readme_cells() -> Vec<(String, String, String)> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
        .expect("README.md");
    text.lines()
        .filter(|l| l.starts_with("| `"))
        .filter_map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            let name = cells.first()?.trim_matches('`').to_owned();
            if !BUILTIN.iter().any(|(n, _)| *n == name) {
                return None;
            }
            let [.., full, averaged] = cells.as_slice() else {
                return None;
            };
            Some((name, full.to_string(), averaged.to_string()))
        })
        .collect()
}

/// Every built-in has a row, and its figures are the ones a run gives today.
#[test]
fn builtin_table_matches_the_runs() {
    let table = readme_cells();
    let mut wrong = Vec::new();
    for (name, _) in BUILTIN {
        let s = scenario::builtin(name).expect("built-in");
        let options = RunOptions {
            sample_period_s: tether_sim::app::sample_period_s(&s, None),
            progress: None,
            interrupt: None,
        };
        let flight = fly(&s, &options).expect("flies");
        let prediction = of_scenario(&s, Some(&flight)).expect("prediction");
        let summary = summarize(&s, Some(&flight), Some(&prediction), 0.0).expect("summary");
        assert!(summary.outcome.is_nominal(), "{name}: {}", summary.outcome);
        let (full, averaged) = figures(name, &summary);
        let row = table.iter().find(|(n, _, _)| n == name);
        if row.map(|(_, f, a)| (f.as_str(), a.as_str())) != Some((&full, &averaged)) {
            wrong.push(format!("`{name}`: ... | {full} | {averaged} |"));
        }
    }
    assert!(
        wrong.is_empty(),
        "README built-in table differs from the runs; its rows should end:\n{}",
        wrong.join("\n")
    );
}
