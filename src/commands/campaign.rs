//! `wsm campaign`: runs (or resumes) a campaign and writes its run directory.

use std::path::{Path, PathBuf};

use wsm_core::campaign::{CampaignConfig, CampaignOptimizer};
use wsm_core::scenario::Scenario;

use super::{Overrides, at_least_one};

/// Arguments of `wsm campaign`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML, or the bare name of a built-in one (`wsm scenarios`). Not needed
    /// with --resume.
    pub scenario: Option<PathBuf>,
    /// mt-cma-me, mtme, random, cma-single, cma-all or cma-restarts (default: the
    /// scenario's).
    #[arg(long)]
    pub algorithm: Option<String>,
    /// Evaluation budget (default: the scenario's), at least 1. With --resume: raise
    /// the campaign's budget to this many evaluations (a finished campaign goes on).
    #[arg(long, value_parser = at_least_one)]
    pub evaluations: Option<u64>,
    /// RNG seed (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Evaluation threads (default: all cores). The archive does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Run directory (default: runs/<scenario file stem>-<algorithm>-<seed>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the campaign of this run directory from its checkpoint.
    #[arg(long, conflicts_with_all = ["scenario", "algorithm", "seed", "out", "init_from", "set"])]
    pub resume: Option<PathBuf>,
    /// No progress bar (or, when standard error is not a terminal, no progress line per
    /// batch); warnings still show.
    #[arg(long)]
    pub quiet: bool,
    /// Warm start: evaluate this run directory's elites first, each morphology getting
    /// those of the source's nearest morphology (a new workstation reuses what was
    /// learnt on the previous one).
    #[arg(long, value_name = "RUN_DIR")]
    pub init_from: Option<PathBuf>,
    /// Stop at the budget (`budget`) or as soon as the map is settled (`settled`: every
    /// cell suitable or proven unable, or the archive's update rate below 5 % for
    /// `campaign.settle_batches` batches); default: the scenario's `campaign.until`.
    #[arg(long, value_parser = ["budget", "settled"], conflicts_with = "resume")]
    pub until: Option<String>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Runs `wsm campaign`.
pub fn run(args: &Args) -> Result<(), String> {
    super::warn_about_threads(args.threads);
    let progress = crate::progress::on_stderr(args.quiet);
    let stop = crate::interrupt::stop_on_signal();
    let (run, dir, done_before) = match &args.resume {
        Some(dir) => {
            let before = evaluations_in_checkpoint(dir);
            let run = wsm_core::campaign::resume_to(
                dir,
                args.threads,
                &progress,
                args.evaluations,
                &stop,
            )
            .map_err(|e| e.to_string())?;
            (run, dir.clone(), before)
        }
        None => {
            let path = args
                .scenario
                .as_ref()
                .ok_or("a scenario file is needed (or --resume DIR)")?;
            let mut set = args.overrides.set.clone();
            if let Some(u) = &args.until {
                set.push(("campaign.until".into(), format!("\"{u}\"")));
            }
            let scenario = Scenario::from_file_with(path, &set).map_err(|e| e.to_string())?;
            let mut config = CampaignConfig::from_scenario(&scenario);
            if let Some(a) = &args.algorithm {
                config.algorithm =
                    wsm_core::mtme::AlgorithmConfig::named(a).map_err(|e| e.to_string())?;
            }
            if let Some(n) = args.evaluations {
                config.evaluations = n;
            }
            if let Some(s) = args.seed {
                config.seed = s;
            }
            config.threads = args.threads;
            config.progress = progress;
            config.init_from = args.init_from.clone();
            config.stop = stop.clone();
            let dir = args.out.clone().unwrap_or_else(|| {
                let suffix = format!("-{}-{}", config.algorithm.name(), config.seed);
                super::default_dir(path, &suffix)
            });
            let run =
                wsm_core::campaign::run(scenario, &config, &dir).map_err(|e| e.to_string())?;
            (run, dir, 0)
        }
    };
    super::conclude(&run, &dir, &stop, "campaign", done_before)
}

/// Evaluations in the checkpoint of run directory `dir` (0 when it cannot be read: the
/// resume will say why).
fn evaluations_in_checkpoint(dir: &Path) -> u64 {
    wsm_core::mtme::load_checkpoint::<CampaignOptimizer>(&dir.join(wsm_core::campaign::CHECKPOINT))
        .map_or(0, |s| s.evaluations)
}
