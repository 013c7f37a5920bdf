//! `covib`: the command-line tool of the covib toolkit (spec: `shared/spec/CLI.md`).
//!
//! Every subcommand runs on the embedded baseline truck unless `--config FILE` names a JSON
//! object of parameter overrides. Errors go to stderr as lines starting with `error:`, the exit
//! code is 2, and nothing is written to stdout.

mod analyze;
mod output;
mod params;
mod road;
mod simulate;
mod study;
mod sweep;

use clap::{Parser, Subcommand};

/// Coupled vibration of road vehicles: coupling and attenuation coefficients, ride response and
/// design studies for the three-axle truck of Zhang et al. (2015).
#[derive(Debug, Parser)]
#[command(name = "covib", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Every parameter: name, meaning, unit, baseline, bounds and role.
    Params(params::Args),
    /// Coupling and attenuation coefficients and modes.
    Analyze(analyze::Args),
    /// One-at-a-time sweep of one or more parameters together.
    Sweep(sweep::Args),
    /// The design study: Latin hypercube, quadratic regression and the BPNN.
    Study(study::Args),
    /// An ISO 8608 two-track road profile.
    Road(road::Args),
    /// The 15-DOF time response on an ISO 8608 road.
    Simulate(simulate::Args),
}

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                std::process::exit(0);
            }
            output::fail_lines(&e.to_string());
        }
    };
    let result = match cli.command {
        Command::Params(a) => params::run(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Study(a) => study::run(&a),
        Command::Road(a) => road::run(&a),
        Command::Simulate(a) => simulate::run(&a),
    };
    if let Err(e) = result {
        output::fail(&e);
    }
}
