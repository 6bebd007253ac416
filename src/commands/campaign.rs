//! `wsm campaign`: runs (or resumes) a campaign and writes its run directory.

use std::path::{Path, PathBuf};

use wsm_core::campaign::{CampaignConfig, CampaignOptimizer};
use wsm_core::scenario::Scenario;

use super::{Overrides, SearchArgs};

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
    #[command(flatten)]
    pub search: SearchArgs,
    /// Run directory (default: runs/<scenario file stem>-<algorithm>-<seed>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the campaign of this run directory from its checkpoint.
    #[arg(long, conflicts_with_all = ["scenario", "algorithm", "seed", "out", "init_from", "set"])]
    pub resume: Option<PathBuf>,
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
    super::warn_about_threads(args.search.threads);
    let progress = crate::progress::on_stderr(args.search.quiet);
    let stop = crate::interrupt::stop_on_signal();
    let (run, dir, done_before) = match &args.resume {
        Some(dir) => {
            let before = evaluations_in_checkpoint(dir);
            let run = wsm_core::campaign::resume_to(
                dir,
                args.search.threads,
                &progress,
                args.search.evaluations,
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
            if let Some(n) = args.search.evaluations {
                config.evaluations = n;
            }
            if let Some(s) = args.search.seed {
                config.seed = s;
            }
            config.threads = args.search.threads;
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
