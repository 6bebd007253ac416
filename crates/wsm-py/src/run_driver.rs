//! `wsm._native.RunDriver`: the campaign of a run directory driven one batch at a time
//! from Python ([`wsm_core::campaign::RunDriver`], the driver of `wsm campaign`), so that
//! `wsm.distributed` evaluates its batches on a Dask cluster and writes the same run
//! directory — lock, `resolved_scenario.toml`, `evaluations.csv`, live archive, map and
//! report, checkpoints, final outputs — that `wsm campaign` writes and resumes.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wsm_core::campaign::{RunDriver, StopRequest};
use wsm_core::mtme::{AlgorithmConfig, Optimizer};
use wsm_core::progress::Reporter;

use crate::args::{rows_out, value_error};
use crate::campaign::{PyCampaign, StderrProgress, campaign_config};
use crate::errors::core_error;
use crate::evaluation::BatchResult;
use crate::scenario::{N_PARAMS, PyScenario};

/// A batch as numpy arrays: genomes (n, 10) and task indices (n,).
type Batch<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// The command that continues a stopped run directory, named in the interruption message.
const RESUME: &str = "python -m wsm campaign --resume";

/// A campaign in its run directory, asked and told one batch at a time (what
/// `wsm.distributed.run_campaign` drives): `RunDriver.create(scenario, out_dir, …)` or
/// `RunDriver.resume(out_dir)`, then `ask()` → `(genomes, tasks)` (empty when over),
/// `tell([BatchResult, …])` with the batch's results in order (each told batch is
/// appended to `evaluations.csv`, the archive outputs and the report rewritten, the
/// checkpoint written), and `finish()`. `request_stop()` makes the next `tell` the last
/// (the campaign stops there with its checkpoint). Holds the directory's lock until
/// `finish()`.
#[pyclass(name = "RunDriver", module = "wsm.distributed")]
pub struct PyRunDriver {
    driver: Option<RunDriver>,
    stop: StopRequest,
    flag: Arc<AtomicBool>,
}

fn stop_request() -> (StopRequest, Arc<AtomicBool>) {
    let flag = Arc::new(AtomicBool::new(false));
    (StopRequest::on_flag(Arc::clone(&flag)), flag)
}

impl PyRunDriver {
    fn get(&self) -> PyResult<&RunDriver> {
        self.driver
            .as_ref()
            .ok_or_else(|| value_error("this campaign is finished (finish() was called)"))
    }

    fn get_mut(&mut self) -> PyResult<&mut RunDriver> {
        self.driver
            .as_mut()
            .ok_or_else(|| value_error("this campaign is finished (finish() was called)"))
    }
}

#[pymethods]
impl PyRunDriver {
    /// Starts a new campaign of `scenario` in run directory `out_dir` (created; one
    /// that holds a campaign is refused: resume it). `algorithm`, `evaluations`, `seed`:
    /// as `wsm.run_campaign` (a run directory needs an algorithm name with its default
    /// settings). `progress`: one line per batch on `sys.stderr`.
    #[staticmethod]
    #[pyo3(signature = (scenario, out_dir, algorithm = None, evaluations = None, seed = None, progress = true))]
    fn create(
        py: Python<'_>,
        scenario: &PyScenario,
        out_dir: PathBuf,
        algorithm: Option<&Bound<'_, PyAny>>,
        evaluations: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        progress: bool,
    ) -> PyResult<Self> {
        let s = scenario.scenario();
        let mut config = campaign_config(s, algorithm, None, evaluations, seed)?;
        let name = config.algorithm.name();
        if config.algorithm
            != AlgorithmConfig::named(name).map_err(|e| value_error(e.to_string()))?
        {
            return Err(value_error(
                "a run directory (out_dir) needs an algorithm name with its default settings",
            ));
        }
        let (stop, flag) = stop_request();
        config.progress = Reporter::new(StderrProgress::new(progress));
        config.stop = stop.clone();
        let s = s.clone();
        let driver = py
            .detach(|| RunDriver::create(s, &config, &out_dir))
            .map_err(core_error)?;
        Ok(PyRunDriver {
            driver: Some(driver),
            stop,
            flag,
        })
    }

    /// Continues the campaign of run directory `out_dir` (written by `wsm campaign` or
    /// by this driver) from its checkpoint, with the budget raised to `evaluations` when
    /// given.
    #[staticmethod]
    #[pyo3(signature = (out_dir, evaluations = None, progress = true))]
    fn resume(
        py: Python<'_>,
        out_dir: PathBuf,
        evaluations: Option<u64>,
        progress: bool,
    ) -> PyResult<Self> {
        if evaluations == Some(0) {
            return Err(value_error("evaluations must be at least 1"));
        }
        let (stop, flag) = stop_request();
        let reporter = Reporter::new(StderrProgress::new(progress));
        let driver = py
            .detach(|| RunDriver::resume(&out_dir, &reporter, evaluations, &stop))
            .map_err(core_error)?;
        Ok(PyRunDriver {
            driver: Some(driver),
            stop,
            flag,
        })
    }

    /// The next batch: `(genomes, tasks)`, shapes (n, 10) and (n,); the same batch until
    /// it is told. Empty when the campaign is over (budget spent, or stopped).
    fn ask<'py>(&mut self, py: Python<'py>) -> PyResult<Batch<'py>> {
        let batch = self.get_mut()?.ask().unwrap_or_default();
        let genomes: Vec<Vec<f64>> = batch.iter().map(|c| c.genome.clone()).collect();
        let tasks: Vec<i64> = batch.iter().map(|c| c.task as i64).collect();
        Ok((
            rows_out(py, &genomes, N_PARAMS)?,
            PyArray1::from_vec(py, tasks),
        ))
    }

    /// Tells the results of the batch asked: `parts`, `BatchResult`s of consecutive
    /// chunks of it in order, together the whole batch. Returns the batch's log row as a
    /// dict (`batch`, `evaluations`, `improvements`, `errors`, `fill_ratio`,
    /// `fail_rate`, and `stopped`: whether the campaign stops here, on request).
    fn tell<'py>(
        &mut self,
        py: Python<'py>,
        parts: Vec<PyRef<'py, BatchResult>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let driver = self.get_mut()?;
        let pending = driver
            .ask()
            .ok_or_else(|| value_error("tell() without a batch to tell: the campaign is over"))?;
        let candidates: Vec<_> = parts.iter().flat_map(|p| p.candidates.iter()).collect();
        if candidates.len() != pending.len() || candidates.iter().zip(pending).any(|(a, b)| *a != b)
        {
            return Err(value_error(format!(
                "these results ({} candidates) are not those of the batch asked ({}): tell \
                 the chunks of ask()'s genomes and tasks, in order",
                candidates.len(),
                pending.len()
            )));
        }
        let results: Vec<_> = parts.iter().flat_map(|p| p.results.clone()).collect();
        drop(parts);
        let flow = py.detach(|| driver.tell(results)).map_err(core_error)?;
        let row = driver
            .state()
            .log
            .last()
            .expect("a told batch is logged")
            .clone();
        let d = PyDict::new(py);
        d.set_item("batch", row.batch)?;
        d.set_item("evaluations", row.evaluations)?;
        d.set_item("improvements", row.improvements)?;
        d.set_item("errors", row.errors)?;
        d.set_item("fill_ratio", row.stats.fill_ratio)?;
        d.set_item("fail_rate", row.stats.fail_rate)?;
        d.set_item("stopped", flow.is_break())?;
        Ok(d)
    }

    /// Asks the campaign to stop after the batch in progress (its `tell`), with its
    /// checkpoint: the next `ask()` is empty. Safe to call from a signal handler.
    fn request_stop(&self) {
        self.flag.store(true, Ordering::SeqCst);
    }

    /// Ends the campaign: writes its checkpoint, then — unless it was stopped before its
    /// budget — its final outputs (recordings, motions, report), warning on `sys.stderr`
    /// about those that cannot be made. Returns `(campaign, interruption, problems)`:
    /// the `wsm.Campaign`; when stopped early, the message saying how far it got and how
    /// to continue (else `None`); the work that could not be saved in the run directory
    /// (a checkpoint or evaluation rows saved elsewhere; empty normally). Releases the
    /// directory's lock.
    fn finish(&mut self, py: Python<'_>) -> PyResult<(PyCampaign, Option<String>, Vec<String>)> {
        let driver = self
            .driver
            .take()
            .ok_or_else(|| value_error("finish() was already called"))?;
        if self.flag.load(Ordering::SeqCst) {
            // Stopped between batches (the cluster lost): the stop is the request's.
            self.stop.requested();
        }
        let stop = self.stop.clone();
        let (campaign, interruption, problems) = py.detach(|| {
            let dir = driver.dir().to_path_buf();
            let c = driver.finish();
            let interruption = stop.interruption(&c, &dir, RESUME);
            if interruption.is_none() {
                for f in wsm_core::campaign::write_outputs(&c, &dir).failures {
                    StderrProgress::warn(&format!("output skipped: {f}"));
                }
            }
            let mut problems: Vec<String> = c.rescued.clone();
            if let Some(e) = &c.state.checkpoint_error {
                problems.push(format!("the checkpoint could not be written: {e}"));
            }
            (PyCampaign::of(&c, c.wall_time), interruption, problems)
        });
        Ok((campaign, interruption, problems))
    }

    /// The scenario as run (`resolved_scenario.toml`), as TOML text: what the workers
    /// evaluate.
    #[getter]
    fn scenario_toml(&self) -> PyResult<String> {
        Ok(self.get()?.evaluator().scenario().to_toml_string())
    }

    /// The run directory.
    #[getter]
    fn out_dir(&self) -> PyResult<PathBuf> {
        Ok(self.get()?.dir().to_path_buf())
    }

    /// Algorithm name.
    #[getter]
    fn algorithm(&self) -> PyResult<&'static str> {
        Ok(self.get()?.state().optimizer.name())
    }

    /// Evaluations told so far (the checkpoint's, for a resumed campaign, included).
    #[getter]
    fn evaluations(&self) -> PyResult<u64> {
        Ok(self.get()?.state().evaluations)
    }

    /// Evaluation budget.
    #[getter]
    fn budget(&self) -> PyResult<u64> {
        Ok(self.get()?.state().budget)
    }

    /// Whether the budget is spent.
    #[getter]
    fn finished(&self) -> PyResult<bool> {
        Ok(self.get()?.state().finished)
    }

    /// Whether a stop was requested (`request_stop`).
    #[getter]
    fn stop_requested(&self) -> bool {
        self.flag.load(Ordering::SeqCst) || self.stop.fired()
    }

    fn __repr__(&self) -> String {
        match &self.driver {
            Some(d) => format!(
                "RunDriver(out_dir={:?}, algorithm={:?}, evaluations={}/{})",
                d.dir().display().to_string(),
                d.state().optimizer.name(),
                d.state().evaluations,
                d.state().budget
            ),
            None => "RunDriver(finished)".to_string(),
        }
    }
}
