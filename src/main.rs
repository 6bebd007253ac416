//! The `wsm` command-line tool. This file only parses the arguments (clap) and hands them
//! to the subcommand's module in [`commands`], one file per subcommand, each with its own
//! clap `Args`; everything the subcommands compute is in the library, crates/wsm-core.
//! Logging goes to standard error (`WSM_LOG=info`, tracing-subscriber); the progress of a
//! campaign too ([`progress`]).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commands;
mod interrupt;
mod progress;

use commands::{campaign, compare, curves, human, reference, report, scenarios, simulate, sweep};

#[derive(Parser)]
#[command(name = "wsm", version, about = "Workstation Suitability Maps")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// The subcommands taking numbers allow negative ones: `--height -1` is a (wrong) height,
// not an unknown flag, and gets the domain error.
#[derive(Subcommand)]
enum Command {
    /// Build the scaled human of one morphology, print its summary, optionally export URDF.
    #[command(allow_negative_numbers = true)]
    Human(human::Args),
    /// Optimise the behaviour of every morphology of a scenario's population (MTME or a
    /// baseline) and write the run directory: archive, log, suitability map, recordings.
    #[command(allow_negative_numbers = true)]
    Campaign(campaign::Args),
    /// Reference verdicts: an intensive search (CMA-ES restarts) on each morphology of a
    /// panel alone; writes one CSV row per morphology with its best behaviour.
    #[command(allow_negative_numbers = true)]
    Reference(reference::Args),
    /// Convergence of several campaigns: fail rate and mean f_suit against evaluations
    /// (median and min–max band per algorithm), agreement with reference verdicts.
    Curves(curves::Args),
    /// A design sweep: one campaign per value of a scenario key, each warm-started from
    /// the previous value's archive, then the sweep report (fail rate against the value,
    /// the values at which every morphology can do the job, the maps side by side).
    /// Running the same sweep again continues it.
    #[command(allow_negative_numbers = true)]
    Sweep(sweep::Args),
    /// Write the campaign report of a run directory: one self-contained HTML file (map
    /// with the numbers of every cell, curves, parameter maps, workstation, recordings);
    /// with two run directories, their comparison.
    Report(report::Args),
    /// Compare two campaigns on the same grid: side-by-side and difference maps, summary.
    Compare(compare::Args),
    /// Simulate one behaviour of one morphology on a scenario and print its costs.
    #[command(allow_negative_numbers = true)]
    Simulate(simulate::Args),
    /// List the scenarios built into wsm (a bare name such as `scenario_a` finds them from
    /// any folder), or print one of them.
    Scenarios(scenarios::Args),
}

fn run(command: Command) -> Result<(), String> {
    match command {
        Command::Human(args) => human::run(&args),
        Command::Campaign(args) => campaign::run(&args),
        Command::Reference(args) => reference::run(&args),
        Command::Curves(args) => curves::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Scenarios(args) => scenarios::run(&args),
    }
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_env("WSM_LOG"))
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .init();
    match run(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
