//! `wsm campaign`: a population-wide optimisation of the activity ([method §7](../../../docs/method.md#7-behaviour-adaptation), [§8](../../../docs/method.md#8-outputs)) and its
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
//! | `archive.csv`, `archive.json` | per morphology: status, f_suit, f_perf, f_ergo, ε_p, ε_r, termination, belt contact, parameters (physical units), REBA peak and mean |
//! | `log.csv` | per batch: evaluations, fill, fail rate, cost statistics, t_size |
//! | `suitability_map.png`, `.svg`, `reba_map.png`, `fail_rate.png`, `parameter_maps.png` | the figures of [method §8](../../../docs/method.md#8-outputs) |
//! | `best_<which>.mcap` | recordings of the best behaviour of the smallest / largest / middle morphology |
//! | `motions.json.gz` | the motion of every cell's best behaviour, replayed at the end, for the report's 3D viewer (`report::motion`) |

mod driver;
mod evaluator;
pub mod run_dir;
mod settle;
mod stop;

use std::path::{Path, PathBuf};

use mtme::{AlgorithmConfig, AnyOptimizer, CampaignState, Candidate, LogRow, Optimizer};

pub use driver::{ActivityMeta, RunDriver};
pub use evaluator::ActivityEvaluator;
pub use run_dir::{
    ARCHIVE_OUTPUTS, CHECKPOINT, CheckpointSummary, EVALUATIONS, LOCK, LogRepair,
    RESOLVED_SCENARIO, RunDirError, RunLock, RunRecord, RunWriter, read_run_dir,
    reconcile_evaluations, write_run_outputs,
};
pub use settle::{SettleRule, UPDATE_RATE};
pub use stop::StopRequest;

use crate::activity::evaluate::params_from_genome;
use crate::error::Error;
use crate::outputs;
use crate::progress::Reporter;
use crate::results::{
    CampaignResults, CurvePoint, EvaluationRecord, Grid, MorphologyResult, Status, Workforce,
};
use crate::scenario::Scenario;
use crate::statics::{CellStatics, StaticMap, StaticVerdict};
use run_dir::write_archive_outputs;

/// The optimiser type of a campaign.
pub type CampaignOptimizer = AnyOptimizer<EvaluationRecord>;

/// What to run.
#[derive(Debug, Clone)]
pub struct CampaignConfig {
    /// The algorithm and its settings (a run directory needs the default settings of a
    /// named algorithm: `resolved_scenario.toml` stores the name only).
    pub algorithm: AlgorithmConfig,
    /// Evaluation budget.
    pub evaluations: u64,
    /// RNG seed.
    pub seed: u64,
    /// Evaluation threads (0: all cores).
    pub threads: usize,
    /// Told of the campaign's progress (default: silent).
    pub progress: Reporter,
    /// Warm start: a run directory whose elites are evaluated first, each target
    /// morphology getting the elites of the source's nearest morphology
    /// ([`warm_start_candidates`]).
    pub init_from: Option<PathBuf>,
    /// Whether the seed and warm-start evaluations come on top of `evaluations` (the
    /// budget of the search proper) instead of out of it.
    pub seeds_extra: bool,
    /// Asked after every batch whether to stop there (after a checkpoint); see
    /// [`StopRequest`]. Default: never.
    pub stop: StopRequest,
}

impl CampaignConfig {
    /// The scenario's `[campaign]` defaults (its algorithm name was validated with the
    /// scenario; an unknown one falls back to the default algorithm).
    pub fn from_scenario(s: &Scenario) -> Self {
        CampaignConfig {
            algorithm: AlgorithmConfig::named(&s.campaign.algorithm).unwrap_or_default(),
            evaluations: s.campaign.evaluations as u64,
            seed: s.campaign.seed,
            threads: 0,
            progress: Reporter::silent(),
            init_from: None,
            seeds_extra: false,
            stop: StopRequest::default(),
        }
    }
}

/// The file of the static map a campaign computes at its start (`campaign.statics`).
pub const REACH_JSON: &str = "reach.json";

/// Per task, whether the statics prove it unable in every motion (no evaluation can change
/// its verdict); all false without statics.
pub fn excluded_tasks(statics: Option<&StaticMap>, n_tasks: usize) -> Vec<bool> {
    match statics {
        Some(m) => m
            .cells
            .iter()
            .map(CellStatics::proven_in_every_motion)
            .collect(),
        None => vec![false; n_tasks],
    }
}

/// The stance seeds of the statics: for every cell reachable at rest, the scenario's first
/// seed standing where the cell's static posture stands fore-aft (`feet_dx`,
/// `feet_x_root`), with the seed's own lateral stance (`feet_dy`, `feet_y_root`), on that
/// cell, unless a seed behaviour already stands there (every feet parameter within 2 cm).
/// The lateral stance stays the seed's because the statics check balance at rest only: the
/// posture search settles on narrow stances (feet 10–13 cm apart on B's short workers) that
/// balance at rest and roll a foot over its edge in motion, while the fore-aft placement is
/// what reaching the holes needs.
pub fn stance_seed_candidates(ev: &ActivityEvaluator, statics: &StaticMap) -> Vec<Candidate> {
    let s = &ev.scenario().search;
    let Ok(genomes) = s.seed_genomes() else {
        return Vec::new();
    };
    let Some(first) = genomes.first() else {
        return Vec::new();
    };
    let seeds: Vec<[f64; 10]> = genomes.iter().map(|g| s.to_physical(g)).collect();
    let mut out = Vec::new();
    for (task, cell) in statics.cells.iter().enumerate() {
        let Some(p) = cell.posture.as_ref() else {
            continue;
        };
        if cell.verdict != StaticVerdict::ReachableAtRest {
            continue;
        }
        let mut physical = s.to_physical(first);
        // feet = [feet_dx, feet_dy, feet_x_root, feet_y_root]: the fore-aft ones.
        physical[6] = p.feet[0];
        physical[8] = p.feet[2];
        let known = seeds
            .iter()
            .any(|q| (6..10).all(|k| (q[k] - physical[k]).abs() <= 0.02));
        if known {
            continue;
        }
        out.push(Candidate {
            genome: s.to_genome(&physical).map(|g| g.clamp(0.0, 1.0)).to_vec(),
            task,
        });
    }
    out
}

/// The scenario's seed behaviours ([`crate::scenario::Search::seeds`]) as candidates:
/// every seed on every morphology, seed after seed.
pub fn seed_candidates(ev: &ActivityEvaluator) -> Result<Vec<Candidate>, Error> {
    let genomes = ev
        .scenario()
        .search
        .seed_genomes()
        .map_err(Error::Scenario)?;
    let n = mtme::Evaluator::n_tasks(ev);
    Ok(genomes
        .iter()
        .flat_map(|g| {
            (0..n).map(|task| Candidate {
                genome: g.to_vec(),
                task,
            })
        })
        .collect())
}

/// The warm start from run directory `source`: for every morphology of `ev` (in task
/// order), the elite of the source's nearest morphology (height and BMI each normalised on
/// the extent of both grids together), and when that elite does not meet C_perf, also the
/// nearest source elite that does. Parameters are carried over in physical units and clipped into
/// the target's ranges.
pub fn warm_start_candidates(
    ev: &ActivityEvaluator,
    source: &Path,
) -> Result<Vec<Candidate>, Error> {
    let context = |e: Error| e.context("--init-from");
    let scenario = Scenario::from_resolved_file(&source.join(RESOLVED_SCENARIO))
        .map_err(|e| context(e.into()))?;
    let state: CampaignState<CampaignOptimizer> =
        mtme::load_checkpoint(&checkpoint_path(source)).map_err(|e| context(e.into()))?;
    check_fingerprint(&state, &scenario, source).map_err(context)?;
    let src_morph = scenario.morphologies();
    check_state(&state, &scenario, source).map_err(context)?;
    let archive = state.optimizer.archive();
    let all: Vec<&dhm::Morphology> = src_morph.iter().chain(ev.morphologies()).collect();
    let extent = |f: fn(&dhm::Morphology) -> f64| {
        let lo = all.iter().map(|m| f(m)).fold(f64::INFINITY, f64::min);
        let hi = all.iter().map(|m| f(m)).fold(f64::NEG_INFINITY, f64::max);
        (lo, if hi > lo { hi - lo } else { 1.0 })
    };
    let (h0, hs) = extent(|m| m.height_m);
    let (b0, bs) = extent(|m| m.bmi);
    let coords = |m: &dhm::Morphology| [(m.height_m - h0) / hs, (m.bmi - b0) / bs];
    let target = ev.scenario();
    let mut out = Vec::new();
    for (task, m) in ev.morphologies().iter().enumerate() {
        let here = coords(m);
        let mut order: Vec<usize> = (0..src_morph.len())
            .filter(|&s| archive.get(s).is_some())
            .collect();
        let d2 = |s: usize| {
            let c = coords(&src_morph[s]);
            (c[0] - here[0]).powi(2) + (c[1] - here[1]).powi(2)
        };
        order.sort_by(|&a, &b| d2(a).total_cmp(&d2(b)).then(a.cmp(&b)));
        let nearest = order.first().copied();
        let feasible = order
            .iter()
            .copied()
            .find(|&s| archive.get(s).is_some_and(|e| e.feasible));
        for s in nearest
            .into_iter()
            .chain(feasible.filter(|f| Some(*f) != nearest))
        {
            let e = archive.get(s).expect("filtered on elites");
            let physical = scenario.search.to_physical(&e.genome);
            let genome = target
                .search
                .to_genome(&physical)
                .map(|g| g.clamp(0.0, 1.0));
            out.push(Candidate {
                genome: genome.to_vec(),
                task,
            });
        }
    }
    Ok(out)
}

/// A finished (or stopped) campaign.
pub struct Campaign {
    /// The evaluator (scenario and morphologies).
    pub evaluator: ActivityEvaluator,
    /// Optimiser state, log and counts.
    pub state: CampaignState<CampaignOptimizer>,
    /// Wall time of this invocation [s].
    pub wall_time: f64,
    /// One message per piece of work that could not be saved in the run directory and was
    /// saved elsewhere (evaluation rows in a rescue file): the run directory is then
    /// incomplete until the message's advice is followed, and the command fails.
    pub rescued: Vec<String>,
    /// The run directory's lock, held while the campaign's outputs are written
    /// (`None`: a campaign without a run directory).
    pub lock: Option<RunLock>,
    /// The static map computed at the start (`campaign.statics`; `reach.json` of the run
    /// directory).
    pub statics: Option<StaticMap>,
    /// Why the campaign stopped before its budget because its map was settled
    /// (`campaign.until = "settled"`), if it did.
    pub settled: Option<String>,
}

impl Campaign {
    /// A campaign of `evaluator` in `state` with the static map `statics`, outside any run
    /// directory (no lock), nothing rescued, not settled, no wall time yet.
    pub fn new(
        evaluator: ActivityEvaluator,
        state: CampaignState<CampaignOptimizer>,
        statics: Option<StaticMap>,
    ) -> Self {
        Campaign {
            evaluator,
            state,
            wall_time: 0.0,
            rescued: Vec::new(),
            lock: None,
            statics,
            settled: None,
        }
    }
}

fn checkpoint_path(dir: &Path) -> PathBuf {
    dir.join(CHECKPOINT)
}

/// The number of evaluation threads to use for `requested` (0: one per core), capped at
/// the machine's cores: more threads than cores only add contention (and creating
/// thousands of them takes minutes). Returns the count and, when capped, a warning.
pub fn thread_count(requested: usize) -> (usize, Option<String>) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if requested == 0 {
        (cores, None)
    } else if requested > cores {
        (
            cores,
            Some(format!(
                "{requested} threads requested: capped at the {cores} cores of this machine"
            )),
        )
    } else {
        (requested, None)
    }
}

/// A campaign that has not started: the evaluator of the scenario as run
/// ([`Scenario::resolved`]), the optimiser built from `config.algorithm`, and its seeds
/// (the scenario's, then the warm start's) evaluated first.
pub fn new_campaign(scenario: &Scenario, config: &CampaignConfig) -> Result<Campaign, Error> {
    if config.evaluations == 0 {
        return Err(Error::Campaign(
            "the evaluation budget must be at least 1".into(),
        ));
    }
    let resolved = scenario.resolved(config.algorithm.name(), config.evaluations, config.seed);
    let evaluator = ActivityEvaluator::new(resolved);
    if mtme::Evaluator::n_tasks(&evaluator) == 0 {
        return Err(Error::Campaign(
            "the population grid has no morphology".into(),
        ));
    }
    let mut optimizer: CampaignOptimizer = config
        .algorithm
        .build(
            mtme::Evaluator::genome_dim(&evaluator),
            mtme::Evaluator::all_task_coords(&evaluator),
            config.evaluations,
            config.seed,
        )
        .map_err(|e| Error::Campaign(e.to_string()))?;
    let statics = if evaluator.scenario().campaign.statics {
        let map = StaticMap::compute(evaluator.scenario(), config.threads)
            .map_err(|e| Error::Campaign(format!("the statics: {e}")))?;
        Some(map)
    } else {
        None
    };
    let n_tasks = mtme::Evaluator::n_tasks(&evaluator);
    let excluded = excluded_tasks(statics.as_ref(), n_tasks);
    // Every task proven unable: nothing to exclude from (the search has nothing else).
    if excluded.iter().any(|&e| e) && !excluded.iter().all(|&e| e) {
        optimizer.exclude_tasks(&excluded);
    }
    let allowed = |c: &Candidate| !excluded[c.task] || excluded.iter().all(|&e| e);
    let mut seeds: Vec<Candidate> = seed_candidates(&evaluator)?;
    if let Some(map) = &statics {
        seeds.extend(stance_seed_candidates(&evaluator, map));
    }
    if let Some(source) = &config.init_from {
        seeds.extend(warm_start_candidates(&evaluator, source)?);
    }
    seeds.retain(allowed);
    let budget = config.evaluations
        + if config.seeds_extra {
            seeds.len() as u64
        } else {
            0
        };
    let mut state = CampaignState::with_seeds(optimizer, budget, seeds);
    state.fingerprint = Some(evaluator.scenario().to_toml_string());
    Ok(Campaign::new(evaluator, state, statics))
}

/// Checks that a checkpoint loaded from run directory `dir` fits the morphologies and
/// genome of `scenario` ([`mtme::checkpoint::check_state`]).
pub(crate) fn check_state(
    state: &CampaignState<CampaignOptimizer>,
    scenario: &Scenario,
    dir: &Path,
) -> Result<(), Error> {
    mtme::checkpoint::check_state::<EvaluationRecord, _>(
        state,
        &checkpoint_path(dir),
        scenario.morphologies().len(),
        wbc::OPTIMISED_NAMES.len(),
    )
    .map_err(|e| Error::RunDirectory(e.to_string()))
}

/// Refuses to resume a campaign whose `resolved_scenario.toml` no longer says what the
/// checkpoint was run with (its fingerprint): one archive must not mix two rules. Names
/// the keys that changed.
pub(crate) fn check_fingerprint(
    state: &CampaignState<CampaignOptimizer>,
    now: &Scenario,
    dir: &Path,
) -> Result<(), Error> {
    let Some(stored) = &state.fingerprint else {
        return Ok(()); // a checkpoint from before fingerprints: nothing to compare
    };
    let then = Scenario::from_written_toml_str(stored, "the checkpoint's scenario")
        .map_err(|e| Error::RunDirectory(format!("{}: {e}", checkpoint_path(dir).display())))?;
    if &then == now {
        return Ok(());
    }
    let mut changed = Vec::new();
    let a = toml::Value::try_from(&then).expect("a scenario serialises");
    let b = toml::Value::try_from(now).expect("a scenario serialises");
    diff_keys(&a, &b, "", &mut changed);
    Err(Error::RunDirectory(format!(
        "{} was edited since the campaign started ({}): resuming would mix two rules in one \
         archive; restore it, or start a new campaign with --out",
        dir.join(RESOLVED_SCENARIO).display(),
        if changed.is_empty() {
            "a value changed".to_string()
        } else {
            format!("changed: {}", changed.join(", "))
        }
    )))
}

/// The dotted keys whose values differ between two TOML values.
fn diff_keys(a: &toml::Value, b: &toml::Value, prefix: &str, out: &mut Vec<String>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match (a, b) {
        (toml::Value::Table(ta), toml::Value::Table(tb)) => {
            let keys: std::collections::BTreeSet<&String> = ta.keys().chain(tb.keys()).collect();
            for k in keys {
                match (ta.get(k), tb.get(k)) {
                    (Some(x), Some(y)) => diff_keys(x, y, &key(k), out),
                    _ => out.push(key(k)),
                }
            }
        }
        (toml::Value::Array(xa), toml::Value::Array(xb)) if xa.len() == xb.len() => {
            for (i, (x, y)) in xa.iter().zip(xb).enumerate() {
                diff_keys(x, y, &format!("{prefix}[{i}]"), out);
            }
        }
        _ if a != b => out.push(prefix.to_string()),
        _ => {}
    }
}

/// When the last checkpoint of `state` could not be written into the run directory, saves
/// the state to a rescue file in the temporary directory and records where in
/// `state.checkpoint_error`; nothing of the work is lost.
fn rescue(state: &mut CampaignState<CampaignOptimizer>, dir: &Path) {
    let Some(error) = state.checkpoint_error.take() else {
        return;
    };
    let rescue = std::env::temp_dir().join(format!(
        "wsm-rescue-{}-{}.json",
        std::process::id(),
        dir.file_name()
            .map_or("run".into(), |n| n.to_string_lossy().to_string())
    ));
    let saved = mtme::checkpoint::save_json(&*state, &rescue);
    state.checkpoint_error = Some(match saved {
        Ok(()) => format!(
            "{error}; the campaign's state ({} evaluations) was saved to {} instead: copy it to \
             {} to --resume",
            state.evaluations,
            rescue.display(),
            checkpoint_path(dir).display()
        ),
        Err(e) => format!("{error}; saving it to {} failed too: {e}", rescue.display()),
    });
}

/// Runs a new campaign of `scenario` into `dir` (created; an existing checkpoint there is
/// an error: use [`resume`]).
pub fn run(scenario: Scenario, config: &CampaignConfig, dir: &Path) -> Result<Campaign, Error> {
    let mut driver = RunDriver::create(scenario, config, dir)?;
    driver.evaluate_locally(config.threads)?;
    Ok(driver.finish())
}

/// The static map of run directory `dir` (`reach.json`), when it has one that reads.
pub fn read_statics(dir: &Path) -> Option<StaticMap> {
    let path = dir.join(REACH_JSON);
    path.exists()
        .then(|| outputs::read_reach_json(&path).ok())
        .flatten()
}

/// The optimised parameters' names (the parameter columns of `evaluations.csv`).
fn parameter_names() -> Vec<String> {
    wbc::OPTIMISED_NAMES.iter().map(|n| n.to_string()).collect()
}

fn take(shared: &std::sync::Mutex<Vec<String>>) -> Vec<String> {
    std::mem::take(&mut *shared.lock().unwrap_or_else(|p| p.into_inner()))
}

/// The campaign of run directory `dir` as its checkpoint holds it, without evaluating
/// (finished or not): its scenario, archive, log and evaluation count, consistent with
/// each other (unlike `archive.json`, which is written after every batch and may be newer).
pub fn load(dir: &Path) -> Result<Campaign, Error> {
    let scenario = Scenario::from_resolved_file(&dir.join(RESOLVED_SCENARIO))?;
    let state: CampaignState<CampaignOptimizer> = mtme::load_checkpoint(&checkpoint_path(dir))?;
    check_fingerprint(&state, &scenario, dir)?;
    check_state(&state, &scenario, dir)?;
    Ok(Campaign::new(
        ActivityEvaluator::new(scenario),
        state,
        read_statics(dir),
    ))
}

/// Continues the campaign of run directory `dir` from its checkpoint, exactly as if it
/// had never stopped.
pub fn resume(dir: &Path, threads: usize, progress: &Reporter) -> Result<Campaign, Error> {
    resume_to(dir, threads, progress, None, &StopRequest::default())
}

/// [`resume`], with the budget raised to `budget` evaluations first when given (a
/// finished campaign then goes on; see `mtme::CampaignState::extend_budget` for how that
/// compares with a campaign started with the larger budget), and `stop` asked after every
/// batch.
pub fn resume_to(
    dir: &Path,
    threads: usize,
    progress: &Reporter,
    budget: Option<u64>,
    stop: &StopRequest,
) -> Result<Campaign, Error> {
    let mut driver = RunDriver::resume(dir, progress, budget, stop)?;
    driver.evaluate_locally(threads)?;
    Ok(driver.finish())
}

/// The archive of a campaign as [`CampaignResults`] (what every output reads).
pub fn results(campaign: &Campaign) -> CampaignResults {
    let mut r = results_of(
        &campaign.evaluator,
        campaign.state.optimizer.name(),
        campaign.state.optimizer.archive(),
        &campaign.state.log,
    );
    let over = campaign.state.finished || campaign.settled.is_some();
    crate::labels::apply(
        &mut r,
        campaign.statics.as_ref(),
        over,
        campaign.evaluator.scenario(),
    );
    r
}

/// An archive and its log as [`CampaignResults`].
pub fn results_of(
    ev: &ActivityEvaluator,
    algorithm: &str,
    archive: &mtme::Archive<EvaluationRecord>,
    log: &[LogRow],
) -> CampaignResults {
    let s = ev.scenario();
    let weights = s.population.weights();
    let morphologies: Vec<MorphologyResult> = ev
        .morphologies()
        .iter()
        .enumerate()
        .map(|(task, m)| match archive.get(task) {
            None => MorphologyResult {
                height_m: m.height_m,
                bmi: m.bmi,
                sex: m.sex,
                weight: weights.as_ref().map(|w| w[task]),
                status: Status::NotEvaluated,
                f_suit: f64::NAN,
                record: EvaluationRecord::default(),
                parameters: vec![f64::NAN; wbc::OPTIMISED_NAMES.len()],
                found_at: 0,
                label: None,
                why: None,
                settled_at: None,
            },
            Some(e) => MorphologyResult {
                height_m: m.height_m,
                bmi: m.bmi,
                sex: m.sex,
                weight: weights.as_ref().map(|w| w[task]),
                status: Status::of(e.feasible, e.meta.termination.is_some(), e.error.is_some()),
                f_suit: e.cost,
                record: EvaluationRecord {
                    termination: e
                        .meta
                        .termination
                        .clone()
                        .or_else(|| e.error.clone().map(|_| "numerical".to_string())),
                    ..e.meta.clone()
                },
                parameters: s.search.to_physical(&e.genome).to_vec(),
                found_at: e.found_at,
                label: None,
                why: None,
                settled_at: e.feasible_since,
            },
        })
        .collect();
    let grids: Vec<Grid> = s
        .population
        .sexes()
        .into_iter()
        .map(|sex| {
            let (heights, bmis) = s.population.grid(sex);
            Grid { sex, heights, bmis }
        })
        .collect();
    let workforce = workforce(s, &grids, &morphologies);
    CampaignResults {
        scenario: s.scenario.name.clone(),
        algorithm: algorithm.to_string(),
        heights: grids[0].heights.clone(),
        bmis: grids[0].bmis.clone(),
        morphologies,
        grids,
        workforce,
        parameter_names: wbc::OPTIMISED_NAMES.iter().map(|n| n.to_string()).collect(),
        parameter_ranges: s.search.ranges().to_vec(),
        curve: log
            .iter()
            .map(|r| CurvePoint {
                evaluations: r.evaluations,
                fail_rate: r.stats.fail_rate,
                mean_f_suit: r.stats.mean_cost.unwrap_or(f64::NAN),
            })
            .collect(),
    }
}

/// The workforce of `s` and the share of it in M_p+ (`None` without a reference
/// population).
fn workforce(s: &Scenario, grids: &[Grid], morphologies: &[MorphologyResult]) -> Option<Workforce> {
    let r = s.population.reference_population()?;
    let share = crate::population::Share::of(
        morphologies
            .iter()
            .map(|m| (m.sex, m.weight.unwrap_or(0.0), m.status == Status::Suitable)),
    );
    let cells: Vec<String> = grids
        .iter()
        .map(|g| {
            format!(
                "{} × {} cells for {}",
                g.heights.len(),
                g.bmis.len(),
                crate::results::sex_plural(g.sex)
            )
        })
        .collect();
    Some(Workforce {
        reference: r.name.clone(),
        title: r.title.clone(),
        source: r.source.clone(),
        share,
        resolution: format!(
            "{}; each cell stands for the workers nearest its morphology, the outer cells \
             for everyone beyond",
            cells.join(", ")
        ),
    })
}

/// Task index of the `smallest` (shortest, lightest), `largest` or `middle` (nearest the
/// grid's centre) morphology.
fn pick(ev: &ActivityEvaluator, which: &str) -> Option<usize> {
    let m = ev.morphologies();
    let key = |i: &usize| (m[*i].height_m, m[*i].bmi);
    let cmp = |a: &usize, b: &usize| key(a).partial_cmp(&key(b)).expect("finite morphologies");
    match which {
        "smallest" => (0..m.len()).min_by(cmp),
        "largest" => (0..m.len()).max_by(cmp),
        // The morphology nearest the centre of the grid (normalised height × BMI; ties:
        // the one nearest the middle of the task order, e.g. 1.75 m / BMI 24 on the
        // 10 × 10 grid).
        "middle" => {
            let d = |t: usize| {
                let c = mtme::Evaluator::task_coords(ev, t);
                (c[0] - 0.5).powi(2) + (c[1] - 0.5).powi(2)
            };
            let half = m.len() / 2;
            (0..m.len()).min_by(|&a, &b| {
                let (da, db) = (d(a), d(b));
                if (da - db).abs() < 1e-12 {
                    a.abs_diff(half).cmp(&b.abs_diff(half))
                } else {
                    da.total_cmp(&db)
                }
            })
        }
        _ => None,
    }
}

/// What [`write_outputs`] wrote, and what it could not.
#[derive(Debug, Clone, Default)]
pub struct WrittenOutputs {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// One message per output that could not be made (reported, skipped).
    pub failures: Vec<String>,
}

/// Writes every output of a campaign into `dir`: [`ARCHIVE_OUTPUTS`] and the recordings of
/// the best behaviours named by `campaign.record`. An output that cannot be made is
/// reported in [`WrittenOutputs::failures`] and skipped; the others are still written.
pub fn write_outputs(campaign: &Campaign, dir: &Path) -> WrittenOutputs {
    let r = results(campaign);
    let (mut files, mut failures) = write_archive_outputs(&r, &campaign.state.log, dir);
    let ev = &campaign.evaluator;
    let s = ev.scenario();
    let archive = campaign.state.optimizer.archive();
    let mut recorded = Vec::new();
    for which in &s.campaign.record {
        let Some(task) = pick(ev, which) else {
            failures.push(format!(
                "campaign.record: unknown `{which}` (smallest, largest, middle)"
            ));
            continue;
        };
        let Some(elite) = archive.get(task) else {
            continue;
        };
        if recorded.contains(&task) {
            continue;
        }
        recorded.push(task);
        let path = dir.join(format!("best_{which}.mcap"));
        match record_best(s, &ev.morphologies()[task], &elite.genome, &path) {
            Ok(series) => {
                files.push(path);
                let csv = dir.join(crate::report::series_file(&format!("best_{which}")));
                match crate::report::write_series_csv(&series, s.tool.mass, &csv) {
                    Ok(()) => files.push(csv),
                    Err(e) => failures.push(format!("{}: {e}", csv.display())),
                }
            }
            Err(e) => failures.push(format!("{}: {e}", path.display())),
        }
    }
    // The motion of every cell's best behaviour, for the report's viewer.
    if s.campaign.motions {
        let elites: Vec<(usize, dhm::Morphology, Vec<f64>)> = (0..ev.morphologies().len())
            .filter_map(|t| {
                let e = archive.get(t)?;
                Some((t, ev.morphologies()[t], e.genome.clone()))
            })
            .collect();
        match crate::report::motion::keep_motions(s, &elites, dir) {
            Ok((path, stats, _)) => {
                files.push(path);
                failures.extend(stats.failures);
            }
            Err(e) => failures.push(format!("{}: {e}", crate::report::motion::MOTIONS)),
        }
    } else {
        // A motions file of an earlier run with motions would no longer match the elites.
        let stale = dir.join(crate::report::motion::MOTIONS);
        match std::fs::remove_file(&stale) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                failures.push(format!("{}: {e}", stale.display()))
            }
            _ => {}
        }
    }
    let progress = crate::report::Progress {
        evaluations: campaign.state.evaluations,
        budget: Some(campaign.state.budget),
        finished: campaign.state.finished,
    };
    match crate::report::write_run_report(&r, s, progress, dir) {
        Ok(path) => files.push(path),
        Err(e) => failures.push(format!("{}: {e}", crate::report::REPORT)),
    }
    WrittenOutputs { files, failures }
}

/// Re-evaluates `genome` on `morph` with its time series and writes the MCAP recording;
/// returns the time series.
fn record_best(
    s: &Scenario,
    morph: &dhm::Morphology,
    genome: &[f64],
    path: &Path,
) -> Result<crate::activity::series::TimeSeries, String> {
    let params = params_from_genome(s, genome);
    crate::recording::evaluate_and_record(s, morph, &params, true, Some(path))
        .map_err(|e| e.to_string())?
        .series
        .ok_or_else(|| "the evaluation kept no time series".to_string())
}

/// Writes the report of run directory `dir` (its archive, scenario and checkpoint) to
/// `out` (default `dir/report.html`; [`crate::report::write_report_of`]).
pub fn write_report(dir: &Path, out: Option<&Path>) -> Result<PathBuf, outputs::OutputError> {
    let run = read_run_dir(dir)?;
    let toml = run.scenario_toml.ok_or_else(|| {
        outputs::OutputError::Invalid(format!(
            "{}: no {RESOLVED_SCENARIO} (not a run directory?)",
            dir.display()
        ))
    })?;
    let scenario = Scenario::from_written_toml_str(&toml, RESOLVED_SCENARIO)
        .map_err(|e| outputs::OutputError::Invalid(format!("{}: {e}", dir.display())))?;
    let progress = match &run.checkpoint {
        Some(c) => crate::report::Progress {
            evaluations: c.evaluations,
            budget: Some(c.budget),
            finished: c.finished,
        },
        None => crate::report::Progress {
            evaluations: run.results.curve.last().map_or(0, |p| p.evaluations),
            budget: None,
            finished: false,
        },
    };
    crate::report::write_report_of(&run.results, &scenario, progress, dir, out)
}

/// The comparison of run directories `a` and `b` as one HTML page written to `out`
/// ([`crate::report::write_comparison_of`]).
pub fn write_comparison_report(
    a: &Path,
    b: &Path,
    out: &Path,
) -> Result<PathBuf, outputs::OutputError> {
    let (run_a, run_b) = (read_run_dir(a)?, read_run_dir(b)?);
    let unreadable = format!("no readable {RESOLVED_SCENARIO}");
    let scenario = |run: &RunRecord| {
        run.scenario_toml
            .as_deref()
            .and_then(|t| Scenario::from_written_toml_str(t, RESOLVED_SCENARIO).ok())
    };
    let (sa, sb) = (scenario(&run_a), scenario(&run_b));
    let side =
        [(a, &run_a, &sa), (b, &run_b, &sb)].map(|(dir, run, s)| crate::report::ComparedRun {
            dir,
            results: &run.results,
            scenario: s.as_ref().ok_or(unreadable.as_str()),
        });
    crate::report::write_comparison_of(&side[0], &side[1], out)
}
