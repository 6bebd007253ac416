//! The `wsm` command-line tool: argument parsing (clap) and logging (tracing-subscriber);
//! every subcommand is a function of [`commands`] over the library, crates/wsm-core.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use wsm_core::dhm::{self, Morphology, Sex, build_human};

mod commands;
mod interrupt;

#[derive(Parser)]
#[command(name = "wsm", version, about = "Workstation Suitability Maps")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Every subcommand allows negative numbers: `--height -1` is a (wrong) height, not an
// unknown flag, and gets the domain error.
#[derive(Subcommand)]
enum Command {
    /// Build the scaled human of one morphology, print its summary, optionally export URDF.
    #[command(allow_negative_numbers = true)]
    Human {
        /// Stature [m].
        #[arg(long, default_value_t = 1.75)]
        height: f64,
        /// Body-mass index [kg/m²].
        #[arg(long, default_value_t = 24.0)]
        bmi: f64,
        /// `male` or `female`.
        #[arg(long, default_value = "male")]
        sex: String,
        /// Write the model as URDF to this file.
        #[arg(long)]
        urdf: Option<PathBuf>,
    },
    /// Optimise the behaviour of every morphology of a scenario's population (MTME or a
    /// baseline) and write the run directory: archive, log, suitability map, recordings.
    #[command(allow_negative_numbers = true)]
    Campaign {
        /// Scenario TOML (a bare name is looked up in assets/). Not needed with --resume.
        scenario: Option<PathBuf>,
        /// mt-cma-me, mtme, random, cma-single, cma-all or cma-restarts (default: the
        /// scenario's).
        #[arg(long)]
        algorithm: Option<String>,
        /// Evaluation budget (default: the scenario's), at least 1. With --resume: raise
        /// the campaign's budget to this many evaluations (a finished campaign goes on).
        #[arg(long, value_parser = at_least_one)]
        evaluations: Option<u64>,
        /// RNG seed (default: the scenario's).
        #[arg(long)]
        seed: Option<u64>,
        /// Evaluation threads (default: all cores). The archive does not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Run directory (default: runs/<scenario file stem>-<algorithm>-<seed>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue the campaign of this run directory from its checkpoint.
        #[arg(long, conflicts_with_all = ["scenario", "algorithm", "seed", "out", "init_from", "set"])]
        resume: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Warm start: evaluate this run directory's elites first, each morphology getting
        /// those of the source's nearest morphology (a new workstation reuses what was
        /// learnt on the previous one).
        #[arg(long, value_name = "RUN_DIR")]
        init_from: Option<PathBuf>,
        /// Override a scenario value, `KEY=VALUE` with a dotted key and a TOML value
        /// (repeatable), e.g. `--set conveyor.depth=0.9` or
        /// `--set 'population.heights={min=1.5,max=1.95,count=5}'`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Reference verdicts: an intensive search (CMA-ES restarts) on each morphology of a
    /// panel alone; writes one CSV row per morphology with its best behaviour.
    #[command(allow_negative_numbers = true)]
    Reference {
        /// Scenario TOML (a bare name is looked up in assets/). Not needed with --resume.
        scenario: Option<PathBuf>,
        /// The reference CSV to write.
        #[arg(long)]
        out: PathBuf,
        /// Run directory of the search (default runs/reference-<scenario file stem>).
        #[arg(long)]
        run_dir: Option<PathBuf>,
        /// Evaluations per morphology (besides the scenario's seeds), at least 1.
        #[arg(long, default_value_t = 400, value_parser = at_least_one)]
        evaluations_per_morphology: u64,
        /// Panel heights [m], comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = wsm_core::reference::PANEL_HEIGHTS)]
        heights: Vec<f64>,
        /// Panel BMIs, comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = wsm_core::reference::PANEL_BMIS)]
        bmis: Vec<f64>,
        /// RNG seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Evaluation threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Also start from this run directory's elites (nearest morphology).
        #[arg(long, value_name = "RUN_DIR")]
        init_from: Option<PathBuf>,
        /// Continue the search of this run directory, then write --out.
        #[arg(long, conflicts_with_all = ["scenario", "run_dir", "init_from", "set"])]
        resume: Option<PathBuf>,
        /// Write --out from this run directory as it stands (any campaign, finished or
        /// not: its elites and the evaluations spent so far), without evaluating.
        /// Repeatable: each morphology then gets the best behaviour any run found.
        #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["scenario", "run_dir", "init_from", "set", "resume"])]
        from_run: Vec<PathBuf>,
        /// Start the merge of --from-run from this reference file's rows (repeatable),
        /// each re-evaluated on the runs' activity first: an existing reference is
        /// improved by newer runs, and a file made before a model change is re-scored.
        #[arg(long, value_name = "FILE", requires = "from_run")]
        from_reference: Vec<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Override a scenario value, `KEY=VALUE` with a dotted key and a TOML value
        /// (repeatable), e.g. `--set conveyor.depth=0.9` or
        /// `--set 'population.heights={min=1.5,max=1.95,count=5}'`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Convergence of several campaigns: fail rate and mean f_suit against evaluations
    /// (median and min–max band per algorithm), agreement with reference verdicts.
    Curves {
        /// Run directories, each `DIR` (labelled by its algorithm) or `LABEL=DIR`.
        #[arg(required = true)]
        runs: Vec<String>,
        /// Output directory (curves.png, curves.csv).
        #[arg(long, default_value = "curves")]
        out: PathBuf,
        /// Reference verdicts (`wsm reference`) to check the maps against.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// Evaluation counts of the table, comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = [100, 250, 500, 1000, 2000, 4000, 8000, 16000])]
        at: Vec<u64>,
    },
    /// A design sweep: one campaign per value of a scenario key, each warm-started from
    /// the previous value's archive, then the sweep report (fail rate against the value,
    /// the values at which every morphology can do the job, the maps side by side).
    /// Running the same sweep again continues it.
    #[command(allow_negative_numbers = true)]
    Sweep {
        /// Scenario TOML (a bare name is looked up in assets/).
        scenario: PathBuf,
        /// The swept key as `KEY=START:STOP:N` (e.g. `conveyor.depth=0.60:1.00:5`), once;
        /// other `KEY=VALUE` items override the scenario for every campaign.
        #[arg(
            long = "set",
            value_name = "KEY=START:STOP:N | KEY=VALUE",
            required = true
        )]
        set: Vec<String>,
        /// Evaluations per campaign (default: the scenario's).
        #[arg(long, value_parser = at_least_one)]
        evaluations: Option<u64>,
        /// RNG seed (default: the scenario's).
        #[arg(long)]
        seed: Option<u64>,
        /// Evaluation threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Sweep directory (default runs/sweep-<scenario stem>-<key>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Write the campaign report of a run directory: one self-contained HTML file (map
    /// with the numbers of every cell, curves, parameter maps, workstation, recordings);
    /// with two run directories, their comparison.
    Report {
        /// Run directory.
        run_dir: PathBuf,
        /// A second run directory on the same grid: write their comparison instead.
        other: Option<PathBuf>,
        /// The HTML file to write (default RUN_DIR/report.html, or OTHER/compare.html).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Compare two campaigns on the same grid: side-by-side and difference maps, summary.
    Compare {
        /// Run directory A.
        run_a: PathBuf,
        /// Run directory B.
        run_b: PathBuf,
        /// Output directory (default: RUN_B/compare).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Simulate one behaviour of one morphology on a scenario and print its costs.
    #[command(allow_negative_numbers = true)]
    Simulate {
        /// Scenario TOML (a bare name is looked up in assets/).
        scenario: PathBuf,
        /// Stature [m].
        #[arg(long)]
        height: f64,
        /// Body-mass index [kg/m²].
        #[arg(long)]
        bmi: f64,
        /// `male` or `female` (default: the scenario population's first sex).
        #[arg(long)]
        sex: Option<String>,
        /// Controller parameters in physical units, `name=value,…` (Table I names, e.g.
        /// `posture_gain=800,feet_x_root=0.1`); unset ones are the centre of their range.
        #[arg(long, default_value = "")]
        params: String,
        /// Write an MCAP recording (Foxglove) of the behaviour.
        #[arg(long)]
        record: Option<PathBuf>,
        /// Draw the time series as PNG into this directory.
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Override a scenario value, `KEY=VALUE` with a dotted key and a TOML value
        /// (repeatable), e.g. `--set conveyor.depth=0.9` or
        /// `--set 'population.heights={min=1.5,max=1.95,count=5}'`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
}

/// A count of at least 1 (`-5` and `0` get that message, not a parser's).
fn at_least_one(text: &str) -> Result<u64, String> {
    match text.trim().parse::<i128>() {
        Ok(n) if n >= 1 && n <= u64::MAX as i128 => Ok(n as u64),
        Ok(n) => Err(format!("{n}: must be at least 1")),
        Err(_) => Err(format!("`{text}` is not a whole number")),
    }
}

// long: one match arm per subcommand, each only moving clap's fields into the command's arguments.
fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Campaign {
            scenario,
            algorithm,
            evaluations,
            seed,
            threads,
            out,
            resume,
            quiet,
            init_from,
            set,
        } => commands::campaign(commands::CampaignArgs {
            scenario,
            algorithm,
            evaluations,
            seed,
            threads,
            out,
            resume,
            progress: !quiet,
            init_from,
            overrides: commands::parse_overrides(&set)?,
        }),
        Command::Reference {
            out,
            from_run,
            from_reference,
            ..
        } if !from_run.is_empty() => {
            commands::reference_from_runs(&from_reference, &from_run, &out)
        }
        Command::Reference {
            scenario,
            out,
            run_dir,
            evaluations_per_morphology,
            heights,
            bmis,
            seed,
            threads,
            init_from,
            resume,
            from_run: _,
            from_reference: _,
            quiet,
            set,
        } => commands::reference(commands::ReferenceArgs {
            scenario,
            out,
            run_dir,
            per_morphology: evaluations_per_morphology,
            heights,
            bmis,
            seed,
            threads,
            init_from,
            resume,
            progress: !quiet,
            overrides: commands::parse_overrides(&set)?,
        }),
        Command::Curves {
            runs,
            out,
            reference,
            at,
        } => commands::curves(&runs, &out, reference.as_deref(), &at),
        Command::Compare { run_a, run_b, out } => commands::compare(&run_a, &run_b, out.as_deref()),
        Command::Sweep {
            scenario,
            set,
            evaluations,
            seed,
            threads,
            out,
            quiet,
        } => commands::sweep(&scenario, &set, evaluations, seed, threads, out, !quiet),
        Command::Report {
            run_dir,
            other,
            out,
        } => {
            let path = match other {
                None => wsm_core::report::write_report(&run_dir, out.as_deref()),
                Some(b) => {
                    let out = out.unwrap_or_else(|| b.join("compare.html"));
                    wsm_core::report::write_comparison_report(&run_dir, &b, &out)
                }
            }
            .map_err(|e| e.to_string())?;
            println!("report written to {}", path.display());
            Ok(())
        }
        Command::Simulate {
            scenario,
            height,
            bmi,
            sex,
            params,
            record,
            plots,
            set,
        } => commands::simulate(
            &commands::parse_overrides(&set)?,
            &scenario,
            (height, bmi, sex.as_deref()),
            &params,
            record.as_deref(),
            plots.as_deref(),
        ),
        Command::Human {
            height,
            bmi,
            sex,
            urdf,
        } => {
            let sex: Sex = sex
                .parse()
                .map_err(|e: dhm::MorphologyError| e.to_string())?;
            let morph = Morphology::new(height, bmi, sex).map_err(|e| e.to_string())?;
            let model = build_human(&morph).map_err(|e| e.to_string())?;
            print!("{}", wsm_core::human_summary::summarize(&model));
            if let Some(path) = urdf {
                wsm_core::outputs::write_atomic(&path, model.to_urdf().as_bytes())
                    .map_err(|e| e.to_string())?;
                println!("URDF written to {}", path.display());
            }
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_env("WSM_LOG"))
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .init();
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
