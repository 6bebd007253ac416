//! CMA-single baseline: one independent [`CmaEs`] per task, the budget split evenly.
//!
//! Task `t` gets `⌊B/T⌋` evaluations, plus one for the first `B mod T` tasks. A batch is
//! formed by taking whole generations from successive tasks (round robin, starting after the
//! last task used) until it holds at least `batch_size` candidates; each task appears at
//! most once per batch. A task's last generation is truncated to its remaining budget; a
//! truncated generation updates the archive but not the CMA-ES. Once every task's budget is
//! spent, `ask` returns an empty batch.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::cmaes::{CmaConfig, CmaEs};
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta, WORST_COST};
use crate::mtme::check_problem;
use crate::optimizer::{Optimizer, Pending, TellReport, record};
use crate::sampling::{ChaCha8Rng, rng_from_seed};

/// Parameters of [`CmaSingle`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaSingleConfig {
    /// Parameters of every per-task CMA-ES.
    pub cma: CmaConfig,
    /// Minimum number of candidates per batch (default 100).
    pub batch_size: usize,
}

impl Default for CmaSingleConfig {
    fn default() -> Self {
        Self {
            cma: CmaConfig::default(),
            batch_size: 100,
        }
    }
}

/// One CMA-ES of the ensemble and its remaining budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct TaskRun {
    es: CmaEs,
    budget_left: u64,
}

/// A generation of one task inside the pending batch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Group {
    task: usize,
    start: usize,
    len: usize,
}

/// One CMA-ES per task (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CmaSingle<M> {
    config: CmaSingleConfig,
    genome_dim: usize,
    rng: ChaCha8Rng,
    archive: Archive<M>,
    evaluations: u64,
    runs: Vec<TaskRun>,
    cursor: usize,
    pending: Pending,
    groups: Vec<Group>,
}

impl<M: Meta> CmaSingle<M> {
    /// An ensemble of `n_tasks` CMA-ES in dimension `genome_dim` sharing `total_budget`
    /// evaluations.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for a zero dimension, no task, a zero batch size or an
    /// invalid CMA-ES configuration.
    pub fn new(
        config: CmaSingleConfig,
        genome_dim: usize,
        n_tasks: usize,
        total_budget: u64,
        seed: u64,
    ) -> Result<Self, MtmeError> {
        check_problem(genome_dim, n_tasks)?;
        if config.batch_size == 0 {
            return Err(MtmeError::InvalidConfig(
                "batch size must be positive".into(),
            ));
        }
        let es = CmaEs::new(genome_dim, &config.cma)?;
        let (share, extra) = (total_budget / n_tasks as u64, total_budget % n_tasks as u64);
        let runs = (0..n_tasks as u64)
            .map(|t| TaskRun {
                es: es.clone(),
                budget_left: share + u64::from(t < extra),
            })
            .collect();
        Ok(Self {
            config,
            genome_dim,
            rng: rng_from_seed(seed),
            archive: Archive::new(n_tasks),
            evaluations: 0,
            runs,
            cursor: 0,
            pending: Pending::default(),
            groups: Vec::new(),
        })
    }

    /// The CMA-ES of `task`.
    pub fn cma(&self, task: usize) -> &CmaEs {
        &self.runs[task].es
    }

    /// Evaluations left for `task`.
    pub fn budget_left(&self, task: usize) -> u64 {
        self.runs[task].budget_left
    }
}

impl<M: Meta> Optimizer<M> for CmaSingle<M> {
    fn name(&self) -> &'static str {
        "cma-single"
    }

    fn genome_dim(&self) -> usize {
        self.genome_dim
    }

    fn ask(&mut self) -> Vec<Candidate> {
        if !self.pending.is_active() {
            let n_tasks = self.runs.len();
            let mut batch = Vec::new();
            let mut groups = Vec::new();
            let start = self.cursor;
            for step in 0..n_tasks {
                if batch.len() >= self.config.batch_size {
                    break;
                }
                let task = (start + step) % n_tasks;
                let run = &mut self.runs[task];
                if run.budget_left == 0 {
                    continue;
                }
                let points = run.es.ask(&mut self.rng);
                let len = points
                    .len()
                    .min(usize::try_from(run.budget_left).unwrap_or(usize::MAX));
                groups.push(Group {
                    task,
                    start: batch.len(),
                    len,
                });
                batch.extend(
                    points
                        .into_iter()
                        .take(len)
                        .map(|genome| Candidate { genome, task }),
                );
                self.cursor = (task + 1) % n_tasks;
            }
            self.pending.candidates = batch;
            self.groups = groups;
        }
        self.pending.candidates.clone()
    }

    fn tell(
        &mut self,
        candidates: Vec<Candidate>,
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        self.pending.check(&candidates, results.len())?;
        let costs: Vec<f64> = results
            .iter()
            .map(|r| {
                if r.cost.is_finite() {
                    r.cost
                } else {
                    WORST_COST
                }
            })
            .collect();
        let (improvements, errors) = record(
            &mut self.archive,
            &mut self.evaluations,
            &candidates,
            results,
        );
        for g in core::mem::take(&mut self.groups) {
            let told = candidates.len().saturating_sub(g.start).min(g.len);
            let run = &mut self.runs[g.task];
            run.budget_left -= told as u64;
            if told == run.es.lambda() {
                run.es.tell(&costs[g.start..g.start + told])?;
            } else {
                run.es.discard();
            }
        }
        self.pending = Pending::default();
        Ok(TellReport {
            evaluations: candidates.len(),
            improvements,
            errors,
            t_size: None,
        })
    }

    fn inject(
        &mut self,
        candidates: &[Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        crate::optimizer::inject(
            &mut self.archive,
            &mut self.evaluations,
            &self.pending,
            candidates,
            results,
        )
    }

    fn archive(&self) -> &Archive<M> {
        &self.archive
    }

    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}
