//! `wsm campaign`: a population-wide optimisation of the activity (SPEC §5–6) and its
//! run directory.
//!
//! Data flow: scenario → [`ActivityEvaluator`] (crates/mtme's `Evaluator`) → optimiser
//! (`mtme::AlgorithmConfig`) → `mtme::run_campaign` (batches generated sequentially,
//! evaluated in parallel, inserted in order; checkpoints) → [`CampaignResults`] →
//! outputs. A run directory holds:
//!
//! | file | content |
//! |---|---|
//! | `resolved_scenario.toml` | the scenario as run (written first; `--resume` reads it) |
//! | `checkpoint.json` | optimiser, RNG, archive, log (atomic, every `campaign.checkpoint_every` evaluations and at the end) |
//! | `archive.csv`, `archive.json` | per morphology: status, f_suit, f_perf, f_ergo, ε_p, ε_r, termination, parameters (physical units) |
//! | `log.csv` | per batch: evaluations, fill, fail rate, cost statistics, t_size |
//! | `suitability_map.png`, `.svg`, `fail_rate.png`, `parameter_maps.png` | SPEC §6 figures |
//! | `best_<which>.mcap` | recordings of the best behaviour of the smallest / largest / middle morphology |

mod evaluator;

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use mtme::{AlgorithmConfig, AnyOptimizer, CampaignOptions, CampaignState, LogRow, Optimizer};

pub use evaluator::{ActivityEvaluator, EvalMeta};

use crate::activity::evaluate::{EvalOptions, evaluate, params_from_genome};
use crate::activity::world::{recording_world, tool_geometry};
use crate::outputs;
use crate::results::{CampaignResults, CurvePoint, MorphologyResult, Status};
use crate::scenario::Scenario;

/// The optimiser type of a campaign.
pub type CampaignOptimizer = AnyOptimizer<EvalMeta>;

/// What to run.
#[derive(Debug, Clone)]
pub struct CampaignConfig {
    /// `mtme`, `random`, `cma-single` or `cma-all`.
    pub algorithm: String,
    /// Evaluation budget.
    pub evaluations: u64,
    /// RNG seed.
    pub seed: u64,
    /// Evaluation threads (0: all cores).
    pub threads: usize,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

impl CampaignConfig {
    /// The scenario's `[campaign]` defaults.
    pub fn from_scenario(s: &Scenario) -> Self {
        CampaignConfig {
            algorithm: s.campaign.algorithm.clone(),
            evaluations: s.campaign.evaluations as u64,
            seed: s.campaign.seed,
            threads: 0,
            progress: true,
        }
    }
}

/// A finished (or stopped) campaign.
pub struct Campaign {
    /// The evaluator (scenario and morphologies).
    pub evaluator: ActivityEvaluator,
    /// Optimiser state, log and counts.
    pub state: CampaignState<CampaignOptimizer>,
    /// Wall time of this invocation [s].
    pub wall_time: f64,
}

/// The optimiser configuration of an algorithm name, with its default settings.
pub fn algorithm_config(name: &str) -> Result<AlgorithmConfig, String> {
    serde_json::from_value(serde_json::json!({ "algorithm": name })).map_err(|_| {
        format!("unknown algorithm `{name}`; known: mtme, random, cma-single, cma-all")
    })
}

fn checkpoint_path(dir: &Path) -> PathBuf {
    dir.join("checkpoint.json")
}

fn options(s: &Scenario, dir: &Path, threads: usize) -> CampaignOptions {
    CampaignOptions {
        threads,
        checkpoint_every: Some(s.campaign.checkpoint_every.max(1) as u64),
        checkpoint_path: Some(checkpoint_path(dir)),
        stop_after: None,
    }
}

/// A progress bar (evaluations, evaluations/s, ETA, fail rate, mean f_suit) fed by the
/// campaign's per-batch log ([`on_batch`]); hidden unless `show`. `done` evaluations are
/// already counted (a resumed campaign).
pub fn progress_bar(show: bool, budget: u64, done: u64) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(budget);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} evals, {per_sec}, ETA {eta} | {msg}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_position(done);
    bar.reset_eta();
    bar
}

/// The per-batch callback of a campaign that moves `bar` and shows the fail rate and the
/// mean f_suit.
pub fn on_batch(bar: &ProgressBar) -> impl FnMut(&LogRow) -> ControlFlow<()> + '_ {
    move |row: &LogRow| {
        bar.set_position(row.evaluations);
        bar.set_message(format!(
            "fail rate {:.0} %, mean f_suit {}",
            100.0 * row.stats.fail_rate,
            row.stats
                .mean_cost
                .map_or("-".to_string(), |c| format!("{c:.3}"))
        ));
        ControlFlow::Continue(())
    }
}

/// Runs a new campaign of `scenario` into `dir` (created; an existing checkpoint there is
/// an error: use [`resume`]).
pub fn run(scenario: Scenario, config: &CampaignConfig, dir: &Path) -> Result<Campaign, String> {
    let start = Instant::now();
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    if checkpoint_path(dir).exists() {
        return Err(format!(
            "{} already holds a campaign; use --resume {} or another --out",
            dir.display(),
            dir.display()
        ));
    }
    if config.evaluations == 0 {
        return Err("--evaluations must be at least 1".into());
    }
    let algorithm = algorithm_config(&config.algorithm)?;
    let mut resolved = scenario.clone();
    resolved.campaign.algorithm = config.algorithm.clone();
    resolved.campaign.evaluations = config.evaluations as usize;
    resolved.campaign.seed = config.seed;
    outputs::write_atomic(
        &dir.join("resolved_scenario.toml"),
        resolved.to_toml_string().as_bytes(),
    )
    .map_err(|e| e.to_string())?;
    let evaluator = ActivityEvaluator::new(resolved);
    if mtme::Evaluator::n_tasks(&evaluator) == 0 {
        return Err("the population grid has no morphology".into());
    }
    let optimizer: CampaignOptimizer = algorithm
        .build(
            mtme::Evaluator::genome_dim(&evaluator),
            mtme::Evaluator::all_task_coords(&evaluator),
            config.evaluations,
            config.seed,
        )
        .map_err(|e| e.to_string())?;
    let bar = progress_bar(config.progress, config.evaluations, 0);
    let state = mtme::run_campaign(
        optimizer,
        &evaluator,
        config.evaluations,
        &options(evaluator.scenario(), dir, config.threads),
        on_batch(&bar),
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    Ok(Campaign {
        evaluator,
        state,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// Continues the campaign of run directory `dir` from its checkpoint, exactly as if it
/// had never stopped.
pub fn resume(dir: &Path, threads: usize, progress: bool) -> Result<Campaign, String> {
    let start = Instant::now();
    let scenario =
        Scenario::from_file(&dir.join("resolved_scenario.toml")).map_err(|e| e.to_string())?;
    let evaluator = ActivityEvaluator::new(scenario);
    let state: CampaignState<CampaignOptimizer> =
        mtme::load_checkpoint(&checkpoint_path(dir)).map_err(|e| e.to_string())?;
    let bar = progress_bar(progress, state.budget, state.evaluations);
    let state = mtme::continue_campaign(
        state,
        &evaluator,
        &options(evaluator.scenario(), dir, threads),
        on_batch(&bar),
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    Ok(Campaign {
        evaluator,
        state,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// The archive of a campaign as [`CampaignResults`] (what every output reads).
pub fn results(campaign: &Campaign) -> CampaignResults {
    let ev = &campaign.evaluator;
    let s = ev.scenario();
    let archive = campaign.state.optimizer.archive();
    let morphologies = ev
        .morphologies()
        .iter()
        .enumerate()
        .map(|(task, m)| match archive.get(task) {
            None => MorphologyResult {
                height_m: m.height_m,
                bmi: m.bmi,
                status: Status::NotEvaluated,
                f_suit: f64::NAN,
                f_perf: f64::NAN,
                f_ergo: f64::NAN,
                eps_p: f64::NAN,
                eps_r: f64::NAN,
                termination: None,
                parameters: vec![f64::NAN; wbc::OPTIMISED_NAMES.len()],
                found_at: 0,
            },
            Some(e) => {
                let status = if e.feasible {
                    Status::Suitable
                } else if e.meta.termination.is_none() && e.error.is_none() {
                    Status::Inaccurate
                } else {
                    Status::Terminated
                };
                MorphologyResult {
                    height_m: m.height_m,
                    bmi: m.bmi,
                    status,
                    f_suit: e.cost,
                    f_perf: e.meta.f_perf.unwrap_or(f64::INFINITY),
                    f_ergo: e.meta.f_ergo,
                    eps_p: e.meta.eps_p.unwrap_or(f64::INFINITY),
                    eps_r: e.meta.eps_r.unwrap_or(f64::INFINITY),
                    termination: e
                        .meta
                        .termination
                        .clone()
                        .or_else(|| e.error.clone().map(|_| "numerical".to_string())),
                    parameters: s.search.to_physical(&e.genome).to_vec(),
                    found_at: e.found_at,
                }
            }
        })
        .collect();
    CampaignResults {
        scenario: s.scenario.name.clone(),
        algorithm: campaign.state.optimizer.name().to_string(),
        heights: s.population.heights.values(),
        bmis: s.population.bmis.values(),
        morphologies,
        parameter_names: wbc::OPTIMISED_NAMES.iter().map(|n| n.to_string()).collect(),
        parameter_ranges: s.search.ranges().to_vec(),
        curve: campaign
            .state
            .log
            .iter()
            .map(|r| CurvePoint {
                evaluations: r.evaluations,
                fail_rate: r.stats.fail_rate,
                mean_f_suit: r.stats.mean_cost.unwrap_or(f64::NAN),
            })
            .collect(),
    }
}

/// Task index of the `smallest` (shortest, lightest), `largest` or `middle` morphology.
fn pick(ev: &ActivityEvaluator, which: &str) -> Option<usize> {
    let m = ev.morphologies();
    let key = |i: &usize| (m[*i].height_m, m[*i].bmi);
    let cmp = |a: &usize, b: &usize| key(a).partial_cmp(&key(b)).expect("finite morphologies");
    match which {
        "smallest" => (0..m.len()).min_by(cmp),
        "largest" => (0..m.len()).max_by(cmp),
        "middle" => (!m.is_empty()).then_some(m.len() / 2),
        _ => None,
    }
}

/// Writes every output of a campaign into `dir`; returns the files written.
pub fn write_outputs(campaign: &Campaign, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let r = results(campaign);
    let e = |x: outputs::OutputError| x.to_string();
    let f = |n: &str| dir.join(n);
    outputs::write_archive_csv(&r, &f("archive.csv")).map_err(e)?;
    outputs::write_archive_json(&r, &f("archive.json")).map_err(e)?;
    outputs::write_log_csv(&campaign.state.log, &f("log.csv")).map_err(e)?;
    outputs::suitability_map(&r, &f("suitability_map.png"), &f("suitability_map.svg"))
        .map_err(e)?;
    outputs::fail_rate_plot(
        &[(r.algorithm.clone(), vec![r.curve.clone()])],
        &f("fail_rate.png"),
    )
    .map_err(e)?;
    outputs::parameter_maps(&r, &f("parameter_maps.png")).map_err(e)?;
    let mut files: Vec<PathBuf> = [
        "archive.csv",
        "archive.json",
        "log.csv",
        "suitability_map.png",
        "suitability_map.svg",
        "fail_rate.png",
        "parameter_maps.png",
    ]
    .iter()
    .map(|n| f(n))
    .collect();
    let ev = &campaign.evaluator;
    let s = ev.scenario();
    let archive = campaign.state.optimizer.archive();
    let mut recorded = Vec::new();
    for which in &s.campaign.record {
        let Some(task) = pick(ev, which) else {
            return Err(format!(
                "campaign.record: unknown `{which}` (smallest, largest, middle)"
            ));
        };
        let Some(elite) = archive.get(task) else {
            continue;
        };
        if recorded.contains(&task) {
            continue;
        }
        recorded.push(task);
        let morph = &ev.morphologies()[task];
        let params = params_from_genome(s, &elite.genome);
        let o = evaluate(s, morph, &params, EvalOptions { series: true })?;
        let model = dhm::build_human(morph).map_err(|e| e.to_string())?;
        let path = f(&format!("best_{which}.mcap"));
        if let Some(series) = &o.series {
            crate::recording::write_mcap(
                &path,
                &model,
                &recording_world(s),
                Some(&tool_geometry(s)),
                series,
            )
            .map_err(|e| format!("{}: {e}", path.display()))?;
            files.push(path);
        }
    }
    Ok(files)
}
