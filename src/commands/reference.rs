//! `wsm reference`: the intensive per-morphology search of a panel and its CSV of reference
//! verdicts ([`wsm_core::reference`]); or, with `--from-run`, the CSV of run directories
//! as they stand, merged into existing reference files.

use std::path::{Path, PathBuf};

use wsm_core::campaign::CampaignConfig;
use wsm_core::scenario::{Axis, Scenario};

use super::{Overrides, at_least_one};

/// Arguments of `wsm reference`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML, or the bare name of a built-in one (`wsm scenarios`). Not needed
    /// with --resume.
    pub scenario: Option<PathBuf>,
    /// The reference CSV to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Run directory of the search (default runs/reference-<scenario file stem>).
    #[arg(long)]
    pub run_dir: Option<PathBuf>,
    /// Evaluations per morphology (besides the scenario's seeds), at least 1.
    #[arg(long, default_value_t = 400, value_parser = at_least_one)]
    pub evaluations_per_morphology: u64,
    /// Panel heights [m], comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = wsm_core::reference::PANEL_HEIGHTS)]
    pub heights: Vec<f64>,
    /// Panel BMIs, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = wsm_core::reference::PANEL_BMIS)]
    pub bmis: Vec<f64>,
    /// RNG seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Evaluation threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Also start from this run directory's elites (nearest morphology).
    #[arg(long, value_name = "RUN_DIR")]
    pub init_from: Option<PathBuf>,
    /// Continue the search of this run directory, then write --out.
    #[arg(long, conflicts_with_all = ["scenario", "run_dir", "init_from", "set"])]
    pub resume: Option<PathBuf>,
    /// Write --out from this run directory as it stands (any campaign, finished or
    /// not: its elites and the evaluations spent so far), without evaluating.
    /// Repeatable: each morphology then gets the best behaviour any run found.
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["scenario", "run_dir", "init_from", "set", "resume"])]
    pub from_run: Vec<PathBuf>,
    /// Start the merge of --from-run from this reference file's rows (repeatable; a bare
    /// name such as `scenario_b` is a built-in scenario's), each re-evaluated on the runs'
    /// activity first: an existing reference is improved by newer runs, and a file made
    /// before a model change is re-scored.
    #[arg(long, value_name = "FILE", requires = "from_run")]
    pub from_reference: Vec<PathBuf>,
    /// No progress bar (or, when standard error is not a terminal, no progress line per
    /// batch); warnings still show.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Runs `wsm reference`.
pub fn run(args: &Args) -> Result<(), String> {
    if !args.from_run.is_empty() {
        return from_runs(&args.from_reference, &args.from_run, &args.out);
    }
    let progress = crate::progress::on_stderr(args.quiet);
    let stop = crate::interrupt::stop_on_signal();
    let (run, dir) = match &args.resume {
        Some(dir) => (
            wsm_core::campaign::resume_to(dir, args.threads, &progress, None, &stop)
                .map_err(|e| e.to_string())?,
            dir.clone(),
        ),
        None => {
            let path = args
                .scenario
                .as_ref()
                .ok_or("a scenario file is needed (or --resume DIR)")?;
            let scenario = panel_scenario(args, path)?;
            let n = scenario.morphologies().len() as u64;
            let config = CampaignConfig {
                algorithm: wsm_core::mtme::AlgorithmConfig::named("cma-restarts")
                    .map_err(|e| e.to_string())?,
                evaluations: args.evaluations_per_morphology * n,
                seed: args.seed,
                threads: args.threads,
                progress,
                init_from: args.init_from.clone(),
                seeds_extra: true,
                stop: stop.clone(),
            };
            let dir = (args.run_dir.clone())
                .unwrap_or_else(|| Path::new("runs").join(reference_dir_name(path)));
            let run =
                wsm_core::campaign::run(scenario, &config, &dir).map_err(|e| e.to_string())?;
            (run, dir)
        }
    };
    super::conclude(&run, &dir, &stop, "reference", 0)?;
    if !run.state.finished {
        return Ok(());
    }
    from_runs(&[], std::slice::from_ref(&dir), &args.out)
}

/// `reference-<scenario file stem>`.
fn reference_dir_name(path: &Path) -> String {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
    format!("reference-{stem}")
}

/// The scenario of `path` on the panel of `args`: every evaluation run to its end, a
/// checkpoint every 100 evaluations, no recording.
fn panel_scenario(args: &Args, path: &Path) -> Result<Scenario, String> {
    let mut scenario =
        Scenario::from_file_with(path, &args.overrides.set).map_err(|e| e.to_string())?;
    for (key, values) in [("--heights", &args.heights), ("--bmis", &args.bmis)] {
        if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
            return Err(format!("{key}: a comma-separated list of numbers"));
        }
    }
    scenario.population.heights = Axis::List(args.heights.clone());
    scenario.population.bmis = Axis::List(args.bmis.clone());
    scenario.campaign.checkpoint_every = 100;
    scenario.campaign.record.clear();
    // A reference is intensive and exact: every evaluation runs to its end.
    scenario.simulation.stop_when_infeasible = false;
    scenario
        .validate()
        .map_err(|(k, m)| format!("panel: `{k}`: {m}"))?;
    Ok(scenario)
}

/// `wsm reference [--from-reference FILE …] --from-run DIR [--from-run DIR …] --out FILE`:
/// the reference rows of run directories as their checkpoints stand, merged into those of
/// existing reference files ([`wsm_core::reference::merge_sources`]).
fn from_runs(files: &[PathBuf], dirs: &[PathBuf], out: &Path) -> Result<(), String> {
    let (merged, lines) =
        wsm_core::reference::merge_sources(files, dirs).map_err(|e| e.to_string())?;
    for line in &lines {
        println!("{line}");
    }
    wsm_core::reference::write_reference_csv(&merged, out).map_err(|e| e.to_string())?;
    for r in &merged {
        println!(
            "  {:.3} m, BMI {:>4.1}: {:<11} f_suit {:.4} ({} evaluations)",
            r.height_m,
            r.bmi,
            r.verdict.as_str(),
            r.f_suit,
            r.evaluations
        );
    }
    println!("reference verdicts written to {}", out.display());
    Ok(())
}
