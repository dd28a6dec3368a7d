//! `tether-sim`: see `tether-sim --help`. All the work is in the library.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = tether_sim::cli::Cli::parse();
    match tether_sim::app::execute(&cli.command, cli.verbosity.level()) {
        Ok(finished) => ExitCode::from(finished.exit_code()),
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(error.exit_code())
        }
    }
}
