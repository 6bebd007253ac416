//! The campaign driver: ask → parallel evaluation → tell, logging and checkpointing.
//!
//! * Batches are asked sequentially (one seeded generator per optimiser), evaluated in
//!   parallel in a dedicated rayon pool of `threads` threads, and told in batch order, so the
//!   result depends on the seed only, not on the thread count (provided the evaluator is a
//!   pure function).
//! * Seeds ([`CampaignState::with_seeds`]: candidates given by the caller, e.g. known
//!   behaviours or the elites of another campaign) are evaluated first, in batches of
//!   [`SEED_BATCH`], and injected into the optimiser's archive.
//! * The campaign stops exactly at the budget: the last batch is truncated to the remaining
//!   evaluations (its prefix is kept).
//! * After each batch a [`LogRow`] is appended to the log and passed, with the batch's
//!   candidates and results, to the [`CampaignObserver`] (a closure over the log row is
//!   one); returning [`ControlFlow::Break`] stops the campaign after a checkpoint.
//! * A checkpoint ([`CampaignState`] as JSON: optimiser state with its generator, bandit or
//!   CMA-ES states and archive, the budget, the log) is written atomically at the first batch
//!   boundary at or past every multiple of `checkpoint_every` evaluations, when the campaign
//!   stops early, and at the end. [`resume`] continues exactly as if never stopped. A
//!   checkpoint that cannot be written (full disk, read-only directory) is reported to the
//!   observer and tried again after the next batch; the campaign goes on, and the state it
//!   returns says when its last checkpoint failed ([`CampaignState::checkpoint_error`]), so
//!   that the caller can save it elsewhere: no evaluation is lost.
//! * An evaluation that panics is caught and recorded with [`crate::WORST_COST`], infeasible,
//!   default metadata and `error = "panic: ..."` (see [`crate::evaluate_safely`]).

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::archive::{Archive, ArchiveStats};
use crate::checkpoint::load_json;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Evaluator, Meta};
use crate::optimizer::{Optimizer, TellReport};

/// Version of the checkpoint format.
pub const CHECKPOINT_FORMAT: u32 = 1;

/// How to run a campaign (none of these options changes its result).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct CampaignOptions {
    /// Evaluation threads; 0 (default) lets rayon choose (number of cores).
    pub threads: usize,
    /// Write a checkpoint every this many evaluations (at the next batch boundary).
    pub checkpoint_every: Option<u64>,
    /// Checkpoint file; `None` disables checkpoints.
    pub checkpoint_path: Option<PathBuf>,
    /// Stop (with a checkpoint) at the first batch boundary at or past this many evaluations,
    /// leaving the campaign resumable.
    pub stop_after: Option<u64>,
}

/// One row of the evaluation log, written after every batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogRow {
    /// Batch index, from 0.
    pub batch: u64,
    /// Evaluations so far (including this batch).
    pub evaluations: u64,
    /// Evaluations in this batch.
    pub batch_evaluations: usize,
    /// Archive improvements in this batch.
    pub improvements: usize,
    /// Failed evaluations (panic, non-finite cost) in this batch.
    pub errors: usize,
    /// Tournament size of the batch (MTME variation batches only).
    pub t_size: Option<usize>,
    /// Archive statistics after the batch (fill, fail rate, cost mean/median/p5/p95).
    #[serde(flatten)]
    pub stats: ArchiveStats,
}

/// One batch as the campaign driver hands it to its [`CampaignObserver`]: the log row and
/// every candidate with its result, in batch order.
#[derive(Debug, Clone, Copy)]
pub struct BatchReport<'a, M> {
    /// The batch's log row (archive statistics after the batch).
    pub row: &'a LogRow,
    /// The candidates evaluated, in order.
    pub candidates: &'a [Candidate],
    /// Their results, in the same order (as told to the optimiser, before sanitising).
    pub results: &'a [Evaluation<M>],
    /// The archive after the batch.
    pub archive: &'a Archive<M>,
    /// The whole log so far (its last row is `row`).
    pub log: &'a [LogRow],
}

/// What a campaign tells its caller while it runs.
///
/// Closures `FnMut(&LogRow) -> ControlFlow<()>` are observers that only see the log rows.
pub trait CampaignObserver<M> {
    /// Called after every batch has been told to the optimiser (before any checkpoint of
    /// that batch is written); [`ControlFlow::Break`] stops the campaign after a checkpoint.
    fn on_batch(&mut self, batch: &BatchReport<'_, M>) -> ControlFlow<()>;

    /// A function the evaluation threads call after each evaluation (a progress bar that
    /// moves per evaluation); `None` (default) for none.
    fn evaluation_done(&self) -> Option<Arc<dyn Fn() + Send + Sync>> {
        None
    }

    /// A checkpoint could not be written. The campaign goes on and tries again at the next
    /// batch boundary; when the last one fails too, [`CampaignState::checkpoint_error`] is
    /// set on the returned state, which holds everything (default: nothing).
    fn checkpoint_failed(&mut self, _error: &MtmeError) {}

    /// The campaign is over (budget spent, stopped, or nothing left to propose), its last
    /// checkpoint attempted (default: nothing).
    fn finished(&mut self) {}
}

impl<M, F: FnMut(&LogRow) -> ControlFlow<()>> CampaignObserver<M> for F {
    fn on_batch(&mut self, batch: &BatchReport<'_, M>) -> ControlFlow<()> {
        self(batch.row)
    }
}

/// Everything a checkpoint holds; also what a campaign returns.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CampaignState<O> {
    /// [`CHECKPOINT_FORMAT`] of the writer.
    pub format: u32,
    /// Total evaluation budget.
    pub budget: u64,
    /// Evaluations done so far (always equal to `optimizer.evaluations()`).
    pub evaluations: u64,
    /// The optimiser (archive, generator, bandit/CMA-ES states, evaluation count).
    pub optimizer: O,
    /// One row per batch so far.
    pub log: Vec<LogRow>,
    /// Whether the budget is spent (or the optimiser had nothing left to propose).
    pub finished: bool,
    /// Candidates evaluated before the optimiser proposes anything (seed behaviours, a warm
    /// start), in batches of [`SEED_BATCH`], their results injected
    /// ([`Optimizer::inject`]).
    #[serde(default)]
    pub seeds: Vec<Candidate>,
    /// How many of `seeds` have been evaluated.
    #[serde(default)]
    pub seeds_done: usize,
    /// What the caller stored to recognise its problem (`wsm` stores the resolved
    /// scenario): a resume compares it with the problem it is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fingerprint: Option<String>,
    /// Why the last checkpoint of this run could not be written, if it could not (not
    /// saved: it concerns this process only). The state returned is then the only copy of
    /// the work since the last good checkpoint.
    #[serde(skip)]
    pub checkpoint_error: Option<String>,
}

/// Seeds per batch.
pub const SEED_BATCH: usize = 100;

impl<O> CampaignState<O> {
    /// Logs a batch the optimiser has just been told (its [`TellReport`]): appends its
    /// [`LogRow`] (archive statistics after the batch) and updates the evaluation count.
    /// What [`continue_campaign`] does after every batch; for drivers that ask and tell
    /// themselves (the Python bindings) so that their log is the same.
    pub fn record_batch<M: Meta>(&mut self, report: &TellReport) -> LogRow
    where
        O: Optimizer<M>,
    {
        let row = LogRow {
            batch: self.log.len() as u64,
            evaluations: self.optimizer.evaluations(),
            batch_evaluations: report.evaluations,
            improvements: report.improvements,
            errors: report.errors,
            t_size: report.t_size,
            stats: self.optimizer.archive().stats(),
        };
        self.evaluations = row.evaluations;
        self.log.push(row.clone());
        row
    }
}

/// A batch of a campaign ([`CampaignState::next_batch`]): candidates to evaluate, and
/// whether they are seeds (injected when recorded) or the optimiser's (told).
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignBatch {
    /// The candidates, in order.
    pub candidates: Vec<Candidate>,
    /// Whether they are seeds.
    pub seeds: bool,
}

impl<O> CampaignState<O> {
    /// The next batch: the next [`SEED_BATCH`] seeds while some are left, else the
    /// optimiser's `ask`, truncated to the remaining budget. `None` when the campaign is
    /// over (budget spent, or the optimiser has nothing left to propose; `finished` is then
    /// set). Asking again before recording returns the same batch. What
    /// [`continue_campaign`] does at every step, for drivers that evaluate batches
    /// themselves (the Python bindings, a cluster).
    pub fn next_batch<M: Meta>(&mut self) -> Option<CampaignBatch>
    where
        O: Optimizer<M>,
    {
        let done = self.optimizer.evaluations();
        if done >= self.budget {
            self.finished = true;
            return None;
        }
        let seeds = self.seeds_done < self.seeds.len();
        let mut candidates = if seeds {
            let end = (self.seeds_done + SEED_BATCH).min(self.seeds.len());
            self.seeds[self.seeds_done..end].to_vec()
        } else {
            self.optimizer.ask()
        };
        if candidates.is_empty() {
            self.finished = true;
            return None;
        }
        candidates.truncate(usize::try_from(self.budget - done).unwrap_or(usize::MAX));
        Some(CampaignBatch { candidates, seeds })
    }

    /// Records the results of `batch` (from [`Self::next_batch`]), in order: a seed batch
    /// is injected into the optimiser's archive, the optimiser's batch told to it; then
    /// the batch is logged ([`Self::record_batch`]) and `finished` set when the budget is
    /// spent. Returns the log row and the tell report.
    ///
    /// # Errors
    /// As [`Optimizer::tell`] / [`Optimizer::inject`] (a mismatched batch).
    pub fn record_results<M: Meta>(
        &mut self,
        batch: &CampaignBatch,
        results: Vec<Evaluation<M>>,
    ) -> Result<(LogRow, TellReport), MtmeError>
    where
        O: Optimizer<M>,
    {
        let n = results.len().min(batch.candidates.len());
        let report = if batch.seeds {
            let report = self.optimizer.inject(&batch.candidates[..n], results)?;
            self.seeds_done += n;
            report
        } else {
            self.optimizer
                .tell(batch.candidates[..n].to_vec(), results)?
        };
        let row = self.record_batch(&report);
        if self.evaluations >= self.budget {
            self.finished = true;
        }
        Ok((row, report))
    }

    /// Raises the total budget to `budget`, so that a finished (or stopped) campaign goes
    /// on to that many evaluations when continued. The continuation is the campaign that
    /// ran to the old budget and then went on: when the old budget cut a batch short, it
    /// differs from a campaign started with the larger budget (which evaluates that batch
    /// whole); when the old budget ended on a batch boundary, the two are the same.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] when `budget` is below the current budget, or when the
    /// optimiser planned its work from the old budget ([`Optimizer::splits_budget`]).
    pub fn extend_budget<M: Meta>(&mut self, budget: u64) -> Result<(), MtmeError>
    where
        O: Optimizer<M>,
    {
        if budget < self.budget {
            return Err(MtmeError::InvalidConfig(format!(
                "the budget can only grow: {budget} is below the campaign's {}",
                self.budget
            )));
        }
        if budget > self.budget && self.optimizer.splits_budget() {
            return Err(MtmeError::InvalidConfig(format!(
                "{} split its budget of {} between the tasks when it started; \
                 run a new campaign for a larger budget",
                self.optimizer.name(),
                self.budget
            )));
        }
        if budget > self.evaluations {
            self.finished = false;
        }
        self.budget = budget;
        Ok(())
    }

    /// A campaign that has not started.
    pub fn new(optimizer: O, budget: u64) -> Self {
        Self::with_seeds(optimizer, budget, Vec::new())
    }

    /// A campaign that first evaluates `seeds` (in order, within the budget), then lets the
    /// optimiser propose.
    pub fn with_seeds(optimizer: O, budget: u64, seeds: Vec<Candidate>) -> Self {
        Self {
            format: CHECKPOINT_FORMAT,
            budget,
            evaluations: 0,
            optimizer,
            log: Vec::new(),
            finished: false,
            seeds,
            seeds_done: 0,
            fingerprint: None,
            checkpoint_error: None,
        }
    }
}

/// Runs a campaign of `budget` evaluations from a fresh optimiser.
///
/// # Errors
/// Mismatched evaluator/optimiser dimensions, thread-pool or checkpoint failures.
pub fn run_campaign<E, O, P>(
    optimizer: O,
    evaluator: &E,
    budget: u64,
    options: &CampaignOptions,
    progress: P,
) -> Result<CampaignState<O>, MtmeError>
where
    E: Evaluator,
    O: Optimizer<E::Meta> + Serialize,
    P: CampaignObserver<E::Meta>,
{
    continue_campaign(
        CampaignState::new(optimizer, budget),
        evaluator,
        options,
        progress,
    )
}

/// Loads a checkpoint and continues its campaign to the stored budget.
///
/// # Errors
/// As [`load_checkpoint`] and [`continue_campaign`].
pub fn resume<E, O, P>(
    checkpoint_path: &Path,
    evaluator: &E,
    options: &CampaignOptions,
    progress: P,
) -> Result<CampaignState<O>, MtmeError>
where
    E: Evaluator,
    O: Optimizer<E::Meta> + Serialize + DeserializeOwned,
    P: CampaignObserver<E::Meta>,
{
    let state = load_checkpoint(checkpoint_path)?;
    continue_campaign(state, evaluator, options, progress)
}

/// Reads a checkpoint written by a campaign.
///
/// # Errors
/// [`MtmeError::Io`], [`MtmeError::Serde`], or [`MtmeError::InvalidConfig`] for an unknown
/// format version.
pub fn load_checkpoint<O: DeserializeOwned>(path: &Path) -> Result<CampaignState<O>, MtmeError> {
    let state: CampaignState<O> = load_json(path)?;
    if state.format != CHECKPOINT_FORMAT {
        return Err(MtmeError::BadCheckpoint {
            path: path.to_path_buf(),
            message: format!(
                "checkpoint format {} (this version reads {CHECKPOINT_FORMAT})",
                state.format
            ),
        });
    }
    Ok(state)
}

/// Continues a campaign from `state` until its budget is spent, the optimiser has nothing
/// left to propose, `options.stop_after` is reached or `progress` breaks: the
/// [`crate::stepwise::CampaignDriver`] with [`crate::stepwise::evaluate_locally`].
///
/// # Errors
/// [`MtmeError::InvalidConfig`] if the evaluator's dimensions differ from the optimiser's;
/// thread-pool, `tell` or checkpoint failures.
pub fn continue_campaign<E, O, P>(
    state: CampaignState<O>,
    evaluator: &E,
    options: &CampaignOptions,
    progress: P,
) -> Result<CampaignState<O>, MtmeError>
where
    E: Evaluator,
    O: Optimizer<E::Meta> + Serialize,
    P: CampaignObserver<E::Meta>,
{
    let mut driver = crate::stepwise::CampaignDriver::new(
        state,
        evaluator.n_tasks(),
        evaluator.genome_dim(),
        options,
        progress,
    )?;
    crate::stepwise::evaluate_locally(&mut driver, evaluator, options.threads)?;
    Ok(driver.finish())
}
