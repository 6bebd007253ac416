//! CMA-restarts: an intensive independent search per task — a Latin hypercube of starting
//! points, then CMA-ES runs from the best distinct starts, then IPOP restarts (population
//! doubled) from the task's best point, the budget split evenly between the tasks.
//!
//! What `wsm reference` runs to establish the reference verdicts of a panel of
//! morphologies: each task is searched alone (no information crosses tasks except through
//! seeds injected by the caller, which become starting points of their task).
//!
//! **Per task**, in order, within its share of the budget (`⌊B/T⌋`, one more for the first
//! `B mod T` tasks): `starts` Latin-hypercube genomes in one group; then CMA-ES runs
//! (σ₀ = `cma.sigma0`, default λ), the k-th from the k-th best start (evaluated starts and
//! injected seeds, ranked by cost then secondary cost, skipping a genome already used),
//! for the first `local_runs` runs; then runs from the task's best point with λ doubled at
//! each restart (capped at `max_population`). Runs stop by [`CmaRun`]'s rule.
//!
//! **Batches**: whole groups (the Latin hypercube or one generation) of successive tasks,
//! round robin, until at least `batch_size` candidates; a task's last group is truncated to
//! its remaining budget (a truncated generation is discarded, not told to its CMA-ES).

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::emitters::{CmaEmitterConfig, CmaRun, Told, latin_hypercube};
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::optimizer::{
    Base, Optimizer, Strategy, TaskGroup, TellReport, budget_shares, round_robin, within_budget,
};
use crate::sampling::{ChaCha8Rng, rng_from_seed};

/// Parameters of [`CmaRestarts`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaRestartsConfig {
    /// Latin-hypercube starting points per task (default 40).
    pub starts: usize,
    /// Runs from the best distinct starts before IPOP restarts (default 4).
    pub local_runs: usize,
    /// Step size and stopping rule of every run (σ₀ default 0.15, patience 5, converged
    /// at a largest standard deviation of 0.002, at most 40 generations).
    pub cma: CmaEmitterConfig,
    /// Largest population of an IPOP restart (default 80).
    pub max_population: usize,
    /// Minimum candidates per batch (default 100).
    pub batch_size: usize,
}

impl Default for CmaRestartsConfig {
    fn default() -> Self {
        CmaRestartsConfig {
            starts: 40,
            local_runs: 4,
            cma: CmaEmitterConfig::default(),
            max_population: 80,
            batch_size: 100,
        }
    }
}

/// A point of a task: genome, cost, secondary cost.
type Point = (Vec<f64>, f64, f64);

fn key(p: &Point) -> (f64, f64) {
    (p.1, p.2)
}

/// The search state of one task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct TaskSearch {
    budget_left: u64,
    /// Evaluated starting points (the Latin hypercube and injected seeds).
    starts: Vec<Point>,
    sampled: bool,
    /// Genomes a run started from.
    used: Vec<Vec<f64>>,
    /// Best point ever evaluated on the task.
    best: Option<Point>,
    run: Option<CmaRun>,
    runs: usize,
    /// Population of the last IPOP restart.
    ipop: Option<usize>,
}

/// What a group of the pending batch is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Group {
    #[serde(flatten)]
    group: TaskGroup,
    /// Whether the group is the task's starting points (else a CMA-ES generation).
    starts: bool,
}

/// The CMA-restarts optimiser (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CmaRestarts<M> {
    config: CmaRestartsConfig,
    #[serde(flatten)]
    base: Base<M>,
    rng: ChaCha8Rng,
    tasks: Vec<TaskSearch>,
    cursor: usize,
    groups: Vec<Group>,
}

impl<M: Meta> CmaRestarts<M> {
    /// A search of `n_tasks` tasks in `[0, 1]^genome_dim` sharing `total_budget`.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for a zero dimension, no task, a zero batch size, no
    /// starts or σ₀ ≤ 0.
    pub fn new(
        config: CmaRestartsConfig,
        genome_dim: usize,
        n_tasks: usize,
        total_budget: u64,
        seed: u64,
    ) -> Result<Self, MtmeError> {
        let base = Base::new(genome_dim, n_tasks)?;
        if config.batch_size == 0
            || config.starts == 0
            || !(config.cma.sigma0 > 0.0 && config.cma.sigma0.is_finite())
        {
            return Err(MtmeError::InvalidConfig(
                "cma-restarts: batch_size > 0, starts > 0 and sigma0 > 0 are required".into(),
            ));
        }
        let tasks = budget_shares(total_budget, n_tasks)
            .map(|budget_left| TaskSearch {
                budget_left,
                starts: Vec::new(),
                sampled: false,
                used: Vec::new(),
                best: None,
                run: None,
                runs: 0,
                ipop: None,
            })
            .collect();
        Ok(CmaRestarts {
            base,
            config,
            rng: rng_from_seed(seed),
            tasks,
            cursor: 0,
            groups: Vec::new(),
        })
    }

    /// Evaluations left for `task`.
    pub fn budget_left(&self, task: usize) -> u64 {
        self.tasks[task].budget_left
    }

    /// CMA-ES runs started on `task`.
    pub fn runs(&self, task: usize) -> usize {
        self.tasks[task].runs
    }

    /// The next group of `task`: its Latin hypercube, or one generation of its run
    /// (starting a run first when none is going).
    fn group(&mut self, task: usize) -> (Vec<Vec<f64>>, bool) {
        let config = &self.config;
        let dim = self.base.genome_dim;
        let t = &mut self.tasks[task];
        if !t.sampled {
            let n = config.starts.min(t.budget_left as usize);
            return (latin_hypercube(&mut self.rng, n, dim), true);
        }
        if t.run.is_none() {
            let mut ranked: Vec<&Point> = t.starts.iter().collect();
            ranked.sort_by(|a, b| {
                key(a)
                    .partial_cmp(&key(b))
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
            let fresh = ranked.into_iter().find(|p| !t.used.contains(&p.0));
            let (mean, population) = match fresh {
                Some(p) if t.runs < config.local_runs => (p.0.clone(), None),
                _ => {
                    let lambda = CmaRun::new(&vec![0.5; dim], 1.0, None).lambda();
                    let next = t
                        .ipop
                        .map_or(2 * lambda, |p| (2 * p).min(config.max_population.max(2)));
                    t.ipop = Some(next);
                    let best = t
                        .best
                        .as_ref()
                        .map_or_else(|| vec![0.5; dim], |b| b.0.clone());
                    (best, Some(next))
                }
            };
            t.used.push(mean.clone());
            t.runs += 1;
            t.run = Some(CmaRun::new(&mean, config.cma.sigma0, population));
        }
        let run = t.run.as_mut().expect("a run was started");
        (run.ask(&mut self.rng), false)
    }

    fn note_point(&mut self, task: usize, genome: &[f64], cost: f64, secondary: f64, start: bool) {
        let t = &mut self.tasks[task];
        let p: Point = (genome.to_vec(), cost, secondary);
        if t.best.as_ref().is_none_or(|b| key(&p) < key(b)) {
            t.best = Some(p.clone());
        }
        if start {
            t.starts.push(p);
        }
    }
}

impl<M: Meta> Strategy<M> for CmaRestarts<M> {
    const NAME: &'static str = "cma-restarts";
    const SPLITS_BUDGET: bool = true;

    fn base_mut(&mut self) -> &mut Base<M> {
        &mut self.base
    }

    fn next_batch(&mut self) -> Vec<Candidate> {
        let mut starts = Vec::new();
        let (batch, groups, cursor) = round_robin(
            self.tasks.len(),
            self.cursor,
            self.config.batch_size,
            |task| {
                let budget = self.tasks[task].budget_left;
                if budget == 0 {
                    return None;
                }
                let (points, are_starts) = self.group(task);
                starts.push(are_starts);
                within_budget(points, budget)
            },
        );
        self.cursor = cursor;
        self.groups = groups
            .into_iter()
            .zip(starts)
            .map(|(group, starts)| Group { group, starts })
            .collect();
        batch
    }

    fn learn(
        &mut self,
        candidates: &[Candidate],
        told: &[Told<'_>],
        _: &mut TellReport,
        _: bool,
    ) -> Result<(), MtmeError> {
        let scores: Vec<(f64, f64)> = told.iter().map(|t| (t.cost, t.secondary)).collect();
        for Group { group: g, starts } in std::mem::take(&mut self.groups) {
            let told = g.told(candidates.len());
            self.tasks[g.task].budget_left -= told as u64;
            for k in g.start..g.start + told {
                let (c, s) = scores[k];
                self.note_point(g.task, &candidates[k].genome, c, s, starts);
            }
            let t = &mut self.tasks[g.task];
            if starts {
                t.sampled = true;
                continue;
            }
            let Some(run) = t.run.as_mut() else { continue };
            if told == run.lambda() {
                let (costs, sec): (Vec<f64>, Vec<f64>) =
                    scores[g.start..g.start + told].iter().copied().unzip();
                if !run.tell(&costs, &sec, &self.config.cma) {
                    t.run = None;
                }
            } else {
                run.discard();
            }
        }
        Ok(())
    }
}

impl<M: Meta> Optimizer<M> for CmaRestarts<M> {
    /// Injected evaluations (seeds) enter the archive and become starting points of their
    /// task; they do not count against the task's share of the budget.
    fn inject(
        &mut self,
        candidates: &[Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        let (told, report) = self.base.inject(candidates, results)?;
        for t in told {
            let c = t.candidate;
            self.note_point(c.task, &c.genome, t.cost, t.secondary, true);
        }
        Ok(report)
    }

    crate::optimizer::base_methods!(custom_inject);
}
