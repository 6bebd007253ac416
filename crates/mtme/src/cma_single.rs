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
use crate::emitters::Told;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::optimizer::{
    Base, Optimizer, Strategy, TaskGroup, TellReport, budget_shares, round_robin, within_budget,
};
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

/// One CMA-ES per task (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CmaSingle<M> {
    config: CmaSingleConfig,
    #[serde(flatten)]
    base: Base<M>,
    rng: ChaCha8Rng,
    runs: Vec<TaskRun>,
    cursor: usize,
    groups: Vec<TaskGroup>,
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
        let base = Base::with_batches(genome_dim, n_tasks, config.batch_size)?;
        let es = CmaEs::new(genome_dim, &config.cma)?;
        let runs = budget_shares(total_budget, n_tasks)
            .map(|budget_left| TaskRun {
                es: es.clone(),
                budget_left,
            })
            .collect();
        Ok(Self {
            base,
            config,
            rng: rng_from_seed(seed),
            runs,
            cursor: 0,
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

impl<M: Meta> Strategy<M> for CmaSingle<M> {
    const NAME: &'static str = "cma-single";
    const SPLITS_BUDGET: bool = true;

    fn base_mut(&mut self) -> &mut Base<M> {
        &mut self.base
    }

    fn next_batch(&mut self) -> Vec<Candidate> {
        let (rng, runs) = (&mut self.rng, &mut self.runs);
        let (batch, groups, cursor) =
            round_robin(runs.len(), self.cursor, self.config.batch_size, |task| {
                let run = &mut runs[task];
                if run.budget_left == 0 {
                    return None;
                }
                within_budget(run.es.ask(rng), run.budget_left)
            });
        self.cursor = cursor;
        self.groups = groups;
        batch
    }

    fn learn(
        &mut self,
        candidates: &[Candidate],
        told: &[Told<'_>],
        _: &mut TellReport,
        _: bool,
    ) -> Result<(), MtmeError> {
        let costs: Vec<f64> = told.iter().map(|t| t.cost).collect();
        for g in core::mem::take(&mut self.groups) {
            let told = g.told(candidates.len());
            let run = &mut self.runs[g.task];
            run.budget_left -= told as u64;
            if told == run.es.lambda() {
                run.es.tell(&costs[g.start..g.start + told])?;
            } else {
                run.es.discard();
            }
        }
        Ok(())
    }
}

impl<M: Meta> Optimizer<M> for CmaSingle<M> {
    crate::optimizer::base_methods!();
}
