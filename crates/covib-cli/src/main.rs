//! `covib`: the command-line tool of the covib toolkit (interface: README.md, `covib --help`).
//!
//! Every subcommand runs on the system of `--system FILE` (docs/SYSTEM.md), or on the
//! embedded truck (examples/systems/truck.toml) without it; `--config FILE` names a JSON
//! object of parameter overrides. Errors go to stderr: the lines of the message start with
//! `error:` (clap's usage hints follow them as they are), the exit code is 2, and nothing is
//! written to stdout. Commands that write files (`study`, `sensitivity`, `optimize`, `merge`)
//! write them through [`outdir`]
//! (protected folders, `run.json`), show progress through [`progress`] and end with a summary.

mod analyze;
mod args;
mod check;
mod limits;
mod merge;
mod modes_text;
mod optimize;
mod outdir;
mod output;
mod params;
mod progress;
mod road;
mod sensitivity;
mod simulate;
mod study;
mod summary;
mod sweep;
mod system;

use clap::{Parser, Subcommand};

/// Coupled vibration of road vehicles and other multi-supported systems: modes, coupling and
/// attenuation coefficients, ride response and design studies of any system described in a
/// file (--system FILE; default: the three-axle truck of Zhang et al. 2015).
#[derive(Debug, Parser)]
#[command(name = "covib", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a system file and print what it holds.
    Check(check::Args),
    /// Every parameter: name, meaning, unit, baseline, bounds and role.
    Params(params::Args),
    /// Modes, energy distribution, static state, coupling and attenuation coefficients.
    Analyze(analyze::Args),
    /// One-at-a-time sweep of one or more parameters together.
    Sweep(sweep::Args),
    /// The design study: Latin hypercube, quadratic regression and the BPNN.
    Study(study::Args),
    /// Sobol indices (S1, ST) of every γ and λ over the study parameters.
    Sensitivity(sensitivity::Args),
    /// NSGA-II: the Pareto front of outputs over the study parameters.
    Optimize(optimize::Args),
    /// The single run's files from the shard folders of `study` or `sensitivity --shard`.
    Merge(merge::Args),
    /// An ISO 8608 two-track road profile.
    Road(road::Args),
    /// The ride of a system on an ISO 8608 road: time and frequency-domain response.
    Simulate(simulate::Args),
}

fn main() {
    let cli = match args::parse::<Cli>() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                std::process::exit(0);
            }
            eprint!("{}", args::clap_error_text(&e));
            std::process::exit(2);
        }
    };
    let result = match cli.command {
        Command::Check(a) => check::run(&a),
        Command::Params(a) => params::run(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Study(a) => study::run(&a),
        Command::Sensitivity(a) => sensitivity::run(&a),
        Command::Optimize(a) => optimize::run(&a),
        Command::Merge(a) => merge::run(&a),
        Command::Road(a) => road::run(&a),
        Command::Simulate(a) => simulate::run(&a),
    };
    if let Err(e) = result {
        output::fail(&e);
    }
}

/// DOF names of a body as the file writes them: `z, rx, ry`.
pub(crate) fn read_dof_names(dofs: &[covib_mount::Dof]) -> String {
    dofs.iter()
        .map(|d| covib_system::dof_name(*d))
        .collect::<Vec<_>>()
        .join(", ")
}
