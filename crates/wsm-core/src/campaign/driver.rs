//! A campaign over its run directory, one batch at a time: [`RunDriver`]. `wsm campaign`
//! ([`super::run`], [`super::resume_to`]) is this driver evaluating every batch on this
//! machine's threads ([`RunDriver::evaluate_locally`]); the Python bindings drive the
//! same one with the batches evaluated on a Dask cluster. Both write the same run
//! directory (lock, `resolved_scenario.toml`, `evaluations.csv`, the live archive, map and
//! report after every batch, checkpoints), so either resumes the other's.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use mtme::{CampaignDriver, CampaignOptions, CampaignState, Candidate, Evaluation, Optimizer};

use super::SettleRule;
use super::{
    ActivityEvaluator, Campaign, CampaignConfig, CampaignOptimizer, RESOLVED_SCENARIO, RunLock,
    RunWriter, StopRequest, checkpoint_path, load, new_campaign, parameter_names,
    reconcile_evaluations, rescue, take, thread_count,
};
use crate::Error;
use crate::outputs;
use crate::progress::Reporter;
use crate::scenario::Scenario;
use crate::statics::StaticMap;

/// What an evaluation of the activity records.
pub type ActivityMeta = <ActivityEvaluator as mtme::Evaluator>::Meta;

/// A campaign in progress in its run directory, whose lock it holds: [`RunDriver::ask`]
/// the next batch, evaluate it anywhere, [`RunDriver::tell`] the results in batch order
/// (the evaluations are appended to `evaluations.csv`, the archive outputs and the report
/// rewritten, the checkpoint written when due), then [`RunDriver::finish`].
pub struct RunDriver {
    evaluator: Arc<ActivityEvaluator>,
    driver: CampaignDriver<CampaignOptimizer, RunWriter>,
    dir: PathBuf,
    lock: RunLock,
    rescued: Arc<Mutex<Vec<String>>>,
    /// Why the campaign stopped settled, when it did (written by the writer).
    settled: Arc<Mutex<Option<String>>>,
    /// The campaign's static map (`reach.json`), when it has one.
    statics: Option<StaticMap>,
    progress: Reporter,
    start: Instant,
}

impl RunDriver {
    /// Starts a new campaign of `scenario` into `dir` (created; an existing campaign or
    /// sweep there is an error: resume it with [`RunDriver::resume`]). `config.threads`
    /// is [`RunDriver::evaluate_locally`]'s business, not the driver's.
    pub fn create(scenario: Scenario, config: &CampaignConfig, dir: &Path) -> Result<Self, Error> {
        let start = Instant::now();
        let campaign = new_campaign(&scenario, config)?;
        let lock = RunLock::acquire(dir)?;
        if checkpoint_path(dir).exists() {
            return Err(Error::RunDirectory(format!(
                "{} already holds a campaign; use --resume {} or another --out",
                dir.display(),
                dir.display()
            )));
        }
        if dir.join(crate::sweep::MANIFEST).exists() {
            return Err(Error::RunDirectory(format!(
                "{} holds a sweep ({}); use another --out",
                dir.display(),
                crate::sweep::MANIFEST
            )));
        }
        // A log without a checkpoint is a start killed before its first checkpoint: anew.
        reconcile_evaluations(dir, None, &parameter_names())?;
        let scenario = campaign.evaluator.scenario();
        let resolved = scenario.to_toml_string();
        outputs::write_atomic(&dir.join(RESOLVED_SCENARIO), resolved.as_bytes())?;
        if let Some(map) = &campaign.statics {
            outputs::write_reach_outputs(map, scenario, dir)?;
        }
        let progress = config.progress.clone();
        progress.start(campaign.state.budget, 0);
        Self::start(campaign, dir, lock, progress, &config.stop, start)
    }

    /// Continues the campaign of run directory `dir` from its checkpoint, exactly as if it
    /// had never stopped, with the budget raised to `budget` first when given (see
    /// `mtme::CampaignState::extend_budget`). `stop` is asked after every batch.
    pub fn resume(
        dir: &Path,
        progress: &Reporter,
        budget: Option<u64>,
        stop: &StopRequest,
    ) -> Result<Self, Error> {
        let start = Instant::now();
        if !dir.is_dir() {
            return Err(Error::RunDirectory(format!(
                "{}: no such run directory",
                dir.display()
            )));
        }
        let lock = RunLock::acquire(dir)?;
        let mut campaign = load(dir)?;
        let state = &mut campaign.state;
        if let Some(b) = budget {
            state
                .extend_budget(b)
                .map_err(|e| Error::Campaign(e.to_string()))?;
        }
        // The evaluations past the checkpoint are regenerated exactly: drop their rows.
        reconcile_evaluations(dir, Some(state.evaluations), &parameter_names())?;
        progress.start(state.budget, state.evaluations);
        Self::start(campaign, dir, lock, progress.clone(), stop, start)
    }

    /// The driver of `campaign` in `dir` (locked by `lock`), reporting to `progress`.
    fn start(
        campaign: Campaign,
        dir: &Path,
        lock: RunLock,
        progress: Reporter,
        stop: &StopRequest,
        start: Instant,
    ) -> Result<Self, Error> {
        let Campaign {
            evaluator,
            state,
            statics,
            ..
        } = campaign;
        let evaluator = Arc::new(evaluator);
        let settle = SettleRule::of(evaluator.scenario(), statics.as_ref());
        let writer = RunWriter::new(
            dir,
            Arc::clone(&evaluator),
            state.optimizer.name(),
            progress.clone(),
        )
        .with_budget(state.budget)
        .with_stop(stop.clone())
        .with_settle(settle)
        .with_statics(statics.clone());
        let rescued = writer.rescues();
        let settled = writer.settled();
        let options = CampaignOptions {
            threads: 0,
            checkpoint_every: Some(evaluator.scenario().campaign.checkpoint_every.max(1) as u64),
            checkpoint_path: Some(checkpoint_path(dir)),
            stop_after: None,
        };
        let n_tasks = evaluator.morphologies().len();
        let genome_dim = mtme::Evaluator::genome_dim(&*evaluator);
        let driver = CampaignDriver::new(state, n_tasks, genome_dim, &options, writer)?;
        Ok(RunDriver {
            evaluator,
            driver,
            dir: dir.to_path_buf(),
            lock,
            rescued,
            settled,
            statics,
            progress,
            start,
        })
    }

    /// The evaluator (the scenario as run, its morphologies).
    pub fn evaluator(&self) -> &ActivityEvaluator {
        &self.evaluator
    }

    /// The campaign's state so far (archive, log, counts).
    pub fn state(&self) -> &CampaignState<CampaignOptimizer> {
        self.driver.state()
    }

    /// The run directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Whether the stop request stopped the campaign (after a batch).
    pub fn stopped(&self) -> bool {
        self.driver.stopped()
    }

    /// The next batch (the same one until it is told); `None` when the campaign is over
    /// (budget spent, or stopped).
    pub fn ask(&mut self) -> Option<&[Candidate]> {
        self.driver.ask()
    }

    /// Records the results of the batch asked, in batch order, and writes the run
    /// directory's live outputs and, when due, its checkpoint.
    /// [`ControlFlow::Break`]: the stop request asked to stop.
    pub fn tell(
        &mut self,
        results: Vec<Evaluation<ActivityMeta>>,
    ) -> Result<ControlFlow<()>, Error> {
        Ok(self.driver.tell(results)?)
    }

    /// Evaluates every remaining batch on `threads` threads of this machine (0: all
    /// cores; capped at the cores).
    pub fn evaluate_locally(&mut self, threads: usize) -> Result<(), Error> {
        let threads = thread_count(threads).0;
        Ok(mtme::evaluate_locally(
            &mut self.driver,
            &*self.evaluator,
            threads,
        )?)
    }

    /// Ends the campaign (finished or stopped): the checkpoint (saved to a rescue file
    /// when it cannot be written in the run directory), the progress closed. The
    /// [`Campaign`] keeps the directory's lock for its final outputs
    /// ([`super::write_outputs`]).
    pub fn finish(self) -> Campaign {
        let mut state = self.driver.finish();
        rescue(&mut state, &self.dir);
        self.progress.finish();
        let evaluator = Arc::try_unwrap(self.evaluator)
            .unwrap_or_else(|shared| ActivityEvaluator::new(shared.scenario().clone()));
        Campaign {
            evaluator,
            state,
            wall_time: self.start.elapsed().as_secs_f64(),
            rescued: take(&self.rescued),
            lock: Some(self.lock),
            statics: self.statics,
            settled: self
                .settled
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .take(),
        }
    }
}
