//! A year of the averaged model for every built-in: the CPU time of the prediction
//! (`prediction::of_scenario`, as `tether-sim run NAME --model averaged` computes it)
//! and the mean elements it ends with, printed at full precision so that two builds can
//! be compared. Figures are recorded in BENCHMARKS.md ("Averaged model").
//!
//! Run: `cargo run --release -p tether-sim --example averaged_year [DAYS]` (365 by
//! default).

use std::time::Instant;

use tether_sim::averaged::prediction;
use tether_sim::scenario::{self, BUILTIN};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let days: f64 = match std::env::args().nth(1) {
        Some(d) => d.parse()?,
        None => 365.0,
    };
    println!("scenario,days,cpu_s,history_points,a_m,e,omega_rad");
    for (name, _) in BUILTIN {
        let mut s = scenario::builtin(name)?;
        s.duration_s = days * 86_400.0;
        let started = Instant::now();
        let p = prediction::of_scenario(&s, None)?;
        let cpu_s = started.elapsed().as_secs_f64();
        let (_, end) = p.history.last().copied().ok_or("empty history")?;
        println!(
            "{name},{days},{cpu_s:.4},{},{:.17e},{:.17e},{:.17e}",
            p.history.len(),
            end.semi_major_axis_m,
            end.eccentricity,
            end.arg_perigee_rad
        );
    }
    Ok(())
}
