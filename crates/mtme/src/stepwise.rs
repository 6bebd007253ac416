//! The campaign driver, one step at a time: [`CampaignDriver::ask`] the next batch,
//! evaluate it anywhere (this process's threads with [`evaluate_locally`], a cluster),
//! [`CampaignDriver::tell`] its results in batch order, and [`CampaignDriver::finish`].
//!
//! [`crate::continue_campaign`] is this driver with [`evaluate_locally`]: a campaign
//! driven step by step from elsewhere logs, checkpoints and tells its observer exactly as
//! the local loop does, so that the two give the same archive, log and checkpoints.

use std::ops::ControlFlow;
use std::path::PathBuf;

use rayon::prelude::*;
use serde::Serialize;

use crate::campaign::CampaignState;
use crate::campaign::{BatchReport, CampaignBatch, CampaignObserver, CampaignOptions};
use crate::checkpoint::save_json;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Evaluator, Meta, evaluate_safely};
use crate::optimizer::Optimizer;

/// A campaign in progress, driven step by step: its state, its observer and its
/// checkpoint schedule ([`CampaignOptions`]: `checkpoint_every`, `checkpoint_path`,
/// `stop_after`; `threads` is [`evaluate_locally`]'s).
pub struct CampaignDriver<O, P> {
    state: CampaignState<O>,
    observer: P,
    checkpoint_path: Option<PathBuf>,
    every: Option<u64>,
    next_checkpoint: Option<u64>,
    stop_after: Option<u64>,
    /// The batch asked and not told yet.
    pending: Option<CampaignBatch>,
    /// Whether the observer asked to stop (no batch is asked after that).
    stopped: bool,
}

impl<O, P> CampaignDriver<O, P> {
    /// A driver continuing `state` on a problem of `n_tasks` tasks and genomes of
    /// `genome_dim` genes.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] when the optimiser's dimensions differ from the
    /// problem's, or its evaluation count from the state's.
    pub fn new<M: Meta>(
        state: CampaignState<O>,
        n_tasks: usize,
        genome_dim: usize,
        options: &CampaignOptions,
        observer: P,
    ) -> Result<Self, MtmeError>
    where
        O: Optimizer<M>,
    {
        let opt = &state.optimizer;
        if opt.archive().n_tasks() != n_tasks || opt.genome_dim() != genome_dim {
            return Err(MtmeError::InvalidConfig(format!(
                "optimiser has {} tasks x {} genes, evaluator {n_tasks} x {genome_dim}",
                opt.archive().n_tasks(),
                opt.genome_dim(),
            )));
        }
        if state.evaluations != opt.evaluations() {
            return Err(MtmeError::InvalidConfig(format!(
                "inconsistent state: {} evaluations recorded, the optimiser has {}",
                state.evaluations,
                opt.evaluations()
            )));
        }
        let every = options.checkpoint_every.filter(|&n| n > 0);
        let next_checkpoint = every.map(|n| (opt.evaluations() / n + 1) * n);
        Ok(CampaignDriver {
            state,
            observer,
            checkpoint_path: options.checkpoint_path.clone(),
            every,
            next_checkpoint,
            stop_after: options.stop_after,
            pending: None,
            stopped: false,
        })
    }

    /// The campaign's state so far.
    pub fn state(&self) -> &CampaignState<O> {
        &self.state
    }

    /// The observer.
    pub fn observer(&self) -> &P {
        &self.observer
    }

    /// Whether the observer asked to stop (the campaign may be unfinished).
    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// The next batch to evaluate: the pending one when it has not been told yet, else
    /// [`CampaignState::next_batch`]. `None` when the campaign is over: budget spent,
    /// nothing left to propose, `stop_after` reached, or stopped by the observer.
    pub fn ask<M: Meta>(&mut self) -> Option<&[Candidate]>
    where
        O: Optimizer<M>,
    {
        if self.pending.is_none() {
            let done = self.state.optimizer.evaluations();
            let stop_after = done < self.state.budget && self.stop_after.is_some_and(|s| done >= s);
            if self.stopped || stop_after {
                return None;
            }
            self.pending = Some(self.state.next_batch()?);
        }
        self.pending.as_ref().map(|b| b.candidates.as_slice())
    }

    /// Records the `results` of the pending batch (all of them, in batch order), tells
    /// the observer, and writes the checkpoint when one is due. Returns
    /// [`ControlFlow::Break`] when the observer asked to stop (the next [`Self::ask`]
    /// gives `None`; [`Self::finish`] writes the checkpoint).
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] without a pending batch or with another number of
    /// results; as [`CampaignState::record_results`].
    pub fn tell<M: Meta>(
        &mut self,
        results: Vec<Evaluation<M>>,
    ) -> Result<ControlFlow<()>, MtmeError>
    where
        O: Optimizer<M> + Serialize,
        P: CampaignObserver<M>,
    {
        let Some(batch) = self.pending.take() else {
            return Err(MtmeError::InvalidConfig(
                "tell without a pending batch (ask first)".into(),
            ));
        };
        if results.len() != batch.candidates.len() {
            let n = batch.candidates.len();
            self.pending = Some(batch);
            return Err(MtmeError::InvalidConfig(format!(
                "{} results told for a batch of {n} candidates",
                results.len()
            )));
        }
        let told = results.clone();
        let (row, _) = self.state.record_results(&batch, results)?;
        let stop = self
            .observer
            .on_batch(&BatchReport {
                row: &row,
                candidates: &batch.candidates,
                results: &told,
                archive: self.state.optimizer.archive(),
                log: &self.state.log,
            })
            .is_break();
        if let (Some(n), Some(next)) = (self.every, self.next_checkpoint)
            && row.evaluations >= next
            && row.evaluations < self.state.budget
            && !stop
        {
            // A failed checkpoint is reported and tried again after the next batch.
            match self.checkpoint() {
                Ok(()) => self.next_checkpoint = Some((row.evaluations / n + 1) * n),
                Err(e) => self.observer.checkpoint_failed(&e),
            }
        }
        self.stopped |= stop;
        Ok(if stop {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        })
    }

    fn checkpoint(&self) -> Result<(), MtmeError>
    where
        O: Serialize,
    {
        match &self.checkpoint_path {
            Some(path) => save_json(&self.state, path),
            None => Ok(()),
        }
    }

    /// Ends the campaign (finished or not): writes the checkpoint (a failure is told to
    /// the observer and kept in [`CampaignState::checkpoint_error`]), tells the observer
    /// it is over, and returns the state. A batch asked and not told is dropped: a
    /// resume asks it again, identically.
    pub fn finish<M: Meta>(mut self) -> CampaignState<O>
    where
        O: Optimizer<M> + Serialize,
        P: CampaignObserver<M>,
    {
        if let Err(e) = self.checkpoint() {
            self.observer.checkpoint_failed(&e);
            self.state.checkpoint_error = Some(e.to_string());
        }
        self.observer.finished();
        self.state
    }
}

/// Asks, evaluates on this process's threads and tells until `driver` has no batch left
/// (the campaign loop of [`crate::continue_campaign`] and `wsm campaign`). Each batch is
/// evaluated in parallel in a pool of `threads` threads (0: one per core), each candidate
/// with [`evaluate_safely`].
///
/// # Errors
/// Thread-pool failures; as [`CampaignDriver::tell`].
pub fn evaluate_locally<E, O, P>(
    driver: &mut CampaignDriver<O, P>,
    evaluator: &E,
    threads: usize,
) -> Result<(), MtmeError>
where
    E: Evaluator,
    O: Optimizer<E::Meta> + Serialize,
    P: CampaignObserver<E::Meta>,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    loop {
        let tick = driver.observer().evaluation_done();
        let Some(batch) = driver.ask() else {
            return Ok(());
        };
        let results = pool.install(|| {
            batch
                .par_iter()
                .map(|c| {
                    let r = evaluate_safely(evaluator, c);
                    if let Some(tick) = &tick {
                        tick();
                    }
                    r
                })
                .collect::<Vec<_>>()
        });
        // A stop asked by the observer shows in the next ask (None).
        let _ = driver.tell(results)?;
    }
}
