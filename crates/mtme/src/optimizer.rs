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

/// The shared body of [`Optimizer::inject`]: checks that nothing is pending, then
/// [`record`]s the results.
pub(crate) fn inject<M: Meta>(
    archive: &mut Archive<M>,
    evaluations: &mut u64,
    pending: &Pending,
    candidates: &[Candidate],
    results: Vec<Evaluation<M>>,
) -> Result<TellReport, MtmeError> {
    if pending.is_active() {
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
    if let Some(c) = candidates.iter().find(|c| c.task >= archive.n_tasks()) {
        return Err(MtmeError::TellMismatch(format!(
            "task {} of an injected candidate (the archive has {})",
            c.task,
            archive.n_tasks()
        )));
    }
    let (improvements, errors) = record(archive, evaluations, candidates, results);
    Ok(TellReport {
        evaluations: candidates.len(),
        improvements,
        errors,
        t_size: None,
    })
}

/// Inserts told results into an archive; returns `(improvements, errors)` and advances the
/// evaluation counter (elites record their 1-based evaluation index).
pub(crate) fn record<M: Meta>(
    archive: &mut Archive<M>,
    evaluations: &mut u64,
    candidates: &[Candidate],
    results: Vec<Evaluation<M>>,
) -> (usize, usize) {
    let (mut improvements, mut errors) = (0, 0);
    for (c, r) in candidates.iter().zip(results) {
        *evaluations += 1;
        errors += usize::from(r.is_error());
        improvements += usize::from(archive.insert(c.task, &c.genome, r, *evaluations));
    }
    (improvements, errors)
}
