//! The ask/tell interface shared by every optimiser, and the bookkeeping they share.
//!
//! The state machine is explicit so that it can be driven from Rust (the campaign driver)
//! or from another language (Python bindings):
//!
//! 1. `ask()` returns a batch of candidates (drawn sequentially from the optimiser's seeded
//!    generator). Calling `ask()` again before `tell` returns the *same* batch.
//! 2. The caller evaluates the candidates (in any order, in parallel...).
//! 3. `tell(candidates, results)` hands back the results **in the order of the batch**.
//!    `candidates` must be the batch or a prefix of it (a campaign truncates its last batch
//!    to stop exactly at the budget); the untold rest is discarded.
//!
//! Every optimiser keeps an [`Archive`] of per-task elites built from *all* its evaluations,
//! and is `serde`-serialisable, generator included, so that a checkpoint resumes exactly.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::emitters::Told;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};

/// What one `tell` did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TellReport {
    /// Number of evaluations told.
    pub evaluations: usize,
    /// Number of archive improvements (new elites, strict improvements) in the batch.
    pub improvements: usize,
    /// Number of failed evaluations (panic, non-finite cost) in the batch.
    pub errors: usize,
    /// The tournament size used to produce the batch (MTME variation batches only).
    pub t_size: Option<usize>,
}

/// An ask/tell optimiser over genomes in `[0, 1]^d` and tasks `0..n_tasks`.
pub trait Optimizer<M: Meta> {
    /// Short name of the algorithm (`"mtme"`, `"random"`, `"cma-single"`, `"cma-all"`).
    fn name(&self) -> &'static str;

    /// Genome dimension `d`.
    fn genome_dim(&self) -> usize;

    /// Proposes the next batch. Returns the pending batch again if it was not told yet; an
    /// empty batch means the optimiser has nothing left to propose (e.g. `CmaSingle` whose
    /// budget is spent).
    fn ask(&mut self) -> Vec<Candidate>;

    /// Records the results of the batch (or of a prefix of it), in order, and updates the
    /// optimiser's state.
    ///
    /// # Errors
    /// [`MtmeError::TellMismatch`] if `candidates` is not a prefix of the pending batch or if
    /// `results` does not have the same length; the optimiser is then left unchanged.
    fn tell(
        &mut self,
        candidates: Vec<Candidate>,
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError>;

    /// Records the results of candidates this optimiser did not propose (behaviours given
    /// as seeds, the elites of another campaign as a warm start): they enter the archive
    /// as told results do, and count as evaluations.
    ///
    /// # Errors
    /// [`MtmeError::TellMismatch`] if a batch is pending or the lengths differ.
    fn inject(
        &mut self,
        candidates: &[Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError>;

    /// The per-task elites found so far.
    fn archive(&self) -> &Archive<M>;

    /// Number of evaluations told so far.
    fn evaluations(&self) -> u64;

    /// Whether the optimiser planned its work from the campaign's total budget at
    /// construction (CMA-single and CMA-restarts split it between tasks), so that a
    /// campaign running it cannot be given a larger budget later (default false).
    fn splits_budget(&self) -> bool {
        false
    }

    /// Asks the optimiser never to propose a candidate on the tasks marked `true` (one
    /// flag per task; e.g. workers proven unable, whose verdict no evaluation can change).
    /// Returns whether it honours the request (default: no; MT-CMA-ME does). The flags
    /// are part of the optimiser's state (its checkpoint).
    fn exclude_tasks(&mut self, excluded: &[bool]) -> bool {
        let _ = excluded;
        false
    }
}

/// The batch returned by the last `ask`, awaiting its `tell`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Pending {
    pub(crate) candidates: Vec<Candidate>,
}

impl Pending {
    /// Whether a batch is awaiting its results.
    pub(crate) fn is_active(&self) -> bool {
        !self.candidates.is_empty()
    }

    /// Checks that `told` is a prefix of the pending batch and that `n_results` matches.
    pub(crate) fn check(&self, told: &[Candidate], n_results: usize) -> Result<(), MtmeError> {
        if told.len() != n_results {
            return Err(MtmeError::TellMismatch(format!(
                "{} candidates but {} results",
                told.len(),
                n_results
            )));
        }
        if told.len() > self.candidates.len() {
            return Err(MtmeError::TellMismatch(format!(
                "{} candidates told, {} pending",
                told.len(),
                self.candidates.len()
            )));
        }
        if let Some(i) = (0..told.len()).find(|&i| told[i] != self.candidates[i]) {
            return Err(MtmeError::TellMismatch(format!(
                "candidate {i} differs from the asked one"
            )));
        }
        Ok(())
    }
}

/// What makes one optimiser differ from the others: how it proposes a batch and what it
/// learns from the results. The shared bookkeeping (the pending batch, the prefix check, the
/// archive, the evaluation counter) lives in [`Base`]; [`base_methods!`] writes the
/// [`Optimizer`] methods from these (and from its `NAME`), so a new optimiser is a new
/// `Strategy`, not another copy of ask/tell.
pub(crate) trait Strategy<M: Meta> {
    /// The algorithm's name ([`Optimizer::name`]).
    const NAME: &'static str;

    /// Whether the optimiser plans its work from the campaign's total budget
    /// ([`Optimizer::splits_budget`]; default false).
    const SPLITS_BUDGET: bool = false;

    /// The shared bookkeeping.
    fn base_mut(&mut self) -> &mut Base<M>;

    /// Proposes a new batch (called by `ask` when no batch is pending); the strategy keeps
    /// whatever it needs to learn from it (groups, slices, the bandit's arm).
    fn next_batch(&mut self) -> Vec<Candidate>;

    /// Learns from the results of `candidates` (the batch or a prefix of it, `complete`
    /// when the whole batch was told), already recorded in the archive as `told`; may
    /// complete the `report`.
    ///
    /// # Errors
    /// What the strategy's own update returns (a CMA-ES told a wrong number of costs).
    fn learn(
        &mut self,
        candidates: &[Candidate],
        told: &[Told<'_>],
        report: &mut TellReport,
        complete: bool,
    ) -> Result<(), MtmeError>;
}

/// [`Optimizer::ask`] for a [`Strategy`]: the pending batch, or a new one.
pub(crate) fn ask_strategy<M: Meta, S: Strategy<M>>(s: &mut S) -> Vec<Candidate> {
    if !s.base_mut().pending.is_active() {
        let batch = s.next_batch();
        s.base_mut().pending.candidates = batch;
    }
    s.base_mut().pending.candidates.clone()
}

/// [`Optimizer::tell`] for a [`Strategy`]: checks and records the results, then lets the
/// strategy learn from them.
pub(crate) fn tell_strategy<M: Meta, S: Strategy<M>>(
    s: &mut S,
    candidates: &[Candidate],
    results: Vec<Evaluation<M>>,
) -> Result<TellReport, MtmeError> {
    let complete = candidates.len() == s.base_mut().pending.candidates.len();
    let (told, mut report) = s.base_mut().tell(candidates, results)?;
    s.learn(candidates, &told, &mut report, complete)?;
    Ok(report)
}

/// The [`Optimizer`] methods every optimiser writes the same way: `name`, `splits_budget`,
/// `ask` and `tell` from its [`Strategy`], and `genome_dim`, `archive`, `evaluations` and, unless the optimiser
/// passes `custom_inject`, `inject` (results enter the archive and count as evaluations)
/// from its `base: Base<M>` field.
macro_rules! base_methods {
    () => {
        $crate::optimizer::base_methods!(custom_inject);

        fn inject(
            &mut self,
            candidates: &[Candidate],
            results: Vec<Evaluation<M>>,
        ) -> Result<TellReport, MtmeError> {
            Ok(self.base.inject(candidates, results)?.1)
        }
    };
    (custom_inject) => {
        fn name(&self) -> &'static str {
            <Self as $crate::optimizer::Strategy<M>>::NAME
        }

        fn splits_budget(&self) -> bool {
            <Self as $crate::optimizer::Strategy<M>>::SPLITS_BUDGET
        }

        fn ask(&mut self) -> Vec<Candidate> {
            $crate::optimizer::ask_strategy(self)
        }

        fn tell(
            &mut self,
            candidates: Vec<Candidate>,
            results: Vec<Evaluation<M>>,
        ) -> Result<TellReport, MtmeError> {
            $crate::optimizer::tell_strategy(self, &candidates, results)
        }

        fn genome_dim(&self) -> usize {
            self.base.genome_dim
        }

        fn archive(&self) -> &Archive<M> {
            &self.base.archive
        }

        fn evaluations(&self) -> u64 {
            self.base.evaluations
        }
    };
}
pub(crate) use base_methods;

/// The bookkeeping every optimiser shares: the archive of elites, the evaluation counter
/// and the batch awaiting its results. Optimisers embed it with `#[serde(flatten)]`, so a
/// checkpoint keeps the keys `genome_dim`, `archive`, `evaluations` and `pending`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Base<M> {
    /// Genome dimension `d`.
    pub(crate) genome_dim: usize,
    /// Per-task elites of every evaluation told or injected.
    pub(crate) archive: Archive<M>,
    /// Evaluations told or injected so far.
    pub(crate) evaluations: u64,
    /// The batch returned by the last `ask`.
    pub(crate) pending: Pending,
}

impl<M: Meta> Base<M> {
    /// An empty archive of `n_tasks` tasks for genomes in `[0, 1]^genome_dim`.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for a zero genome dimension or no task.
    pub(crate) fn new(genome_dim: usize, n_tasks: usize) -> Result<Self, MtmeError> {
        if genome_dim == 0 {
            return Err(MtmeError::InvalidConfig(
                "genome dimension must be positive".into(),
            ));
        }
        if n_tasks == 0 {
            return Err(MtmeError::InvalidConfig(
                "at least one task is required".into(),
            ));
        }
        Ok(Self {
            genome_dim,
            archive: Archive::new(n_tasks),
            evaluations: 0,
            pending: Pending::default(),
        })
    }

    /// [`Base::new`] for an optimiser that proposes batches of `batch_size` candidates.
    ///
    /// # Errors
    /// As [`Base::new`], and [`MtmeError::InvalidConfig`] for a zero batch size.
    pub(crate) fn with_batches(
        genome_dim: usize,
        n_tasks: usize,
        batch_size: usize,
    ) -> Result<Self, MtmeError> {
        let base = Self::new(genome_dim, n_tasks)?;
        if batch_size == 0 {
            return Err(MtmeError::InvalidConfig(
                "batch size must be positive".into(),
            ));
        }
        Ok(base)
    }

    /// The shared part of [`Optimizer::tell`]: checks that `candidates` is a prefix of the
    /// pending batch, records the results in order and clears the pending batch. Returns
    /// what became of each result (sanitised costs, as the archive keeps them) for the
    /// optimiser's own update.
    ///
    /// # Errors
    /// [`MtmeError::TellMismatch`] as [`Pending::check`]; nothing is recorded then.
    pub(crate) fn tell<'a>(
        &mut self,
        candidates: &'a [Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<(Vec<Told<'a>>, TellReport), MtmeError> {
        self.pending.check(candidates, results.len())?;
        let out = self.record(candidates, results);
        self.pending = Pending::default();
        Ok(out)
    }

    /// The shared part of [`Optimizer::inject`]: checks that nothing is pending and that
    /// the tasks exist, then records the results.
    ///
    /// # Errors
    /// [`MtmeError::TellMismatch`] if a batch is pending, the lengths differ or a task is
    /// out of range; nothing is recorded then.
    pub(crate) fn inject<'a>(
        &mut self,
        candidates: &'a [Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<(Vec<Told<'a>>, TellReport), MtmeError> {
        if self.pending.is_active() {
            return Err(MtmeError::TellMismatch(
                "cannot inject results while a batch is pending".into(),
            ));
        }
        if candidates.len() != results.len() {
            return Err(MtmeError::TellMismatch(format!(
                "{} candidates but {} results",
                candidates.len(),
                results.len()
            )));
        }
        let n_tasks = self.archive.n_tasks();
        if let Some(c) = candidates.iter().find(|c| c.task >= n_tasks) {
            return Err(MtmeError::TellMismatch(format!(
                "task {} of an injected candidate (the archive has {n_tasks})",
                c.task
            )));
        }
        Ok(self.record(candidates, results))
    }

    /// Inserts results into the archive in order, advancing the evaluation counter (elites
    /// record their 1-based evaluation index).
    fn record<'a>(
        &mut self,
        candidates: &'a [Candidate],
        results: Vec<Evaluation<M>>,
    ) -> (Vec<Told<'a>>, TellReport) {
        let mut told = Vec::with_capacity(candidates.len());
        let (mut improvements, mut errors) = (0, 0);
        for (candidate, r) in candidates.iter().zip(results) {
            self.evaluations += 1;
            let r = r.sanitized();
            errors += usize::from(r.is_error());
            let (cost, secondary, feasible) = (r.cost, r.secondary, r.feasible);
            let improved =
                self.archive
                    .insert(candidate.task, &candidate.genome, r, self.evaluations);
            improvements += usize::from(improved);
            told.push(Told {
                candidate,
                cost,
                secondary,
                feasible,
                improved,
            });
        }
        let report = TellReport {
            evaluations: candidates.len(),
            improvements,
            errors,
            t_size: None,
        };
        (told, report)
    }
}

/// Candidates `start..start + len` of a pending batch, proposed for `task` (one CMA-ES
/// generation, or a task's starting points).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct TaskGroup {
    /// The task the group was proposed for.
    pub(crate) task: usize,
    /// Index of its first candidate in the batch.
    pub(crate) start: usize,
    /// Number of candidates.
    pub(crate) len: usize,
}

impl TaskGroup {
    /// How many of the group's candidates are among the first `n_told` of the batch.
    pub(crate) fn told(&self, n_told: usize) -> usize {
        n_told.saturating_sub(self.start).min(self.len)
    }
}

/// A batch of whole groups from successive tasks, the per-task optimisers' way of sharing a
/// batch: tasks are visited round-robin from `cursor` until the batch holds `batch_size`
/// candidates (groups are never split, so the last one may overflow it) or every task was
/// visited once. `propose(task)` returns the task's next group, `None` when the task has
/// nothing left to do (it is skipped). Returns the batch, its groups and the cursor of the
/// next batch (the task after the last one served).
pub(crate) fn round_robin(
    n_tasks: usize,
    cursor: usize,
    batch_size: usize,
    mut propose: impl FnMut(usize) -> Option<Vec<Vec<f64>>>,
) -> (Vec<Candidate>, Vec<TaskGroup>, usize) {
    let (mut batch, mut groups, mut next) = (Vec::new(), Vec::new(), cursor);
    for step in 0..n_tasks {
        if batch.len() >= batch_size {
            break;
        }
        let task = (cursor + step) % n_tasks;
        let Some(points) = propose(task) else {
            continue;
        };
        groups.push(TaskGroup {
            task,
            start: batch.len(),
            len: points.len(),
        });
        batch.extend(points.into_iter().map(|genome| Candidate { genome, task }));
        next = (task + 1) % n_tasks;
    }
    (batch, groups, next)
}

/// Each task's share of a campaign's `total_budget` split evenly between `n_tasks` tasks:
/// `⌊B/T⌋` evaluations, one more for the first `B mod T` tasks (the shares sum to `B`).
pub(crate) fn budget_shares(total_budget: u64, n_tasks: usize) -> impl Iterator<Item = u64> {
    let (share, extra) = (total_budget / n_tasks as u64, total_budget % n_tasks as u64);
    (0..n_tasks as u64).map(move |t| share + u64::from(t < extra))
}

/// `points` cut to what a task's remaining `budget` allows; `None` when nothing is left.
pub(crate) fn within_budget(mut points: Vec<Vec<f64>>, budget: u64) -> Option<Vec<Vec<f64>>> {
    points.truncate(usize::try_from(budget).unwrap_or(usize::MAX));
    (!points.is_empty()).then_some(points)
}
