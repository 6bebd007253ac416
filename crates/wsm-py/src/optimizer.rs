//! `wsm._native.Optimizer`: the ask/tell state machine of a campaign (the same
//! `AnyOptimizer<EvalMeta>` and the same per-batch log as `mtme::run_campaign`), driven
//! from Python. A loop `ask → evaluate_batch → tell` until `ask` returns an empty batch
//! reproduces `run_campaign` with the same seed exactly.

use std::time::Instant;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use wsm_core::campaign::{Campaign, CampaignOptimizer, EvalMeta};
use wsm_core::mtme::{CampaignState, Candidate, Evaluation, Optimizer};

use crate::args::{bool_vector, f64_vector, optional_strings, rows_out, value_error};
use crate::campaign::{CampaignData, algorithm_arg, archive_out, log_out, new_campaign};
use crate::scenario::{N_PARAMS, PyScenario};

/// `Some(x)` for a finite `x` (the campaign evaluator's convention for optional costs).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// A batch as numpy arrays: genomes (n, 10) and task indices (n,).
type Batch<'py> = (Bound<'py, numpy::PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// An optimiser of a scenario's population grid with an evaluation budget.
#[pyclass(name = "Optimizer", module = "wsm._native")]
pub struct PyOptimizer {
    /// Evaluator (resolved scenario), optimiser state, log.
    campaign: Campaign,
    /// The batch returned by the last `ask` (truncated to the remaining budget).
    pending: Vec<Candidate>,
    /// Creation time (for the wall time of the campaign).
    start: Instant,
}

impl PyOptimizer {
    fn remaining(&self) -> u64 {
        let s = &self.campaign.state;
        s.budget.saturating_sub(s.optimizer.evaluations())
    }
}

#[pymethods]
impl PyOptimizer {
    /// A fresh optimiser: `algorithm` is a name (`mtme`, `random`, `cma-single`,
    /// `cma-all`) or a dict of settings with an `algorithm` key; `budget` is the number of
    /// evaluations of the campaign (CMA-single splits it between the tasks).
    #[new]
    fn new(
        scenario: &PyScenario,
        algorithm: &Bound<'_, PyAny>,
        seed: u64,
        budget: u64,
    ) -> PyResult<Self> {
        let config = algorithm_arg(algorithm)?;
        Ok(PyOptimizer {
            campaign: new_campaign(scenario.scenario(), &config, budget, seed)?,
            pending: Vec::new(),
            start: Instant::now(),
        })
    }

    /// The next batch: genomes (n, 10) in [0, 1] and task indices (n,). The same batch
    /// again until it is told; an empty batch when the budget is spent (or the optimiser
    /// has nothing left to propose). The last batch is truncated to the budget.
    fn ask<'py>(&mut self, py: Python<'py>) -> PyResult<Batch<'py>> {
        if self.pending.is_empty() && !self.campaign.state.finished {
            let remaining = self.remaining();
            if remaining == 0 {
                self.campaign.state.finished = true;
            } else {
                let mut batch = self.campaign.state.optimizer.ask();
                if batch.is_empty() {
                    self.campaign.state.finished = true;
                }
                batch.truncate(usize::try_from(remaining).unwrap_or(usize::MAX));
                self.pending = batch;
            }
        }
        let genomes: Vec<Vec<f64>> = self.pending.iter().map(|c| c.genome.clone()).collect();
        let tasks: Vec<i64> = self.pending.iter().map(|c| c.task as i64).collect();
        Ok((
            rows_out(py, &genomes, N_PARAMS)?,
            PyArray1::from_vec(py, tasks),
        ))
    }

    /// Records the results of the pending batch (or of its first n candidates), in batch
    /// order; returns what the tell did (`evaluations`, `improvements`, `errors`,
    /// `t_size`). Non-finite `f_perf`, `eps_p`, `eps_r` mean "not measured"; `f_ergo`
    /// and `simulated` must be finite (they are stored as numbers in checkpoints).
    #[allow(clippy::too_many_arguments)]
    fn tell<'py>(
        &mut self,
        py: Python<'py>,
        f_suit: &Bound<'py, PyAny>,
        feasible: &Bound<'py, PyAny>,
        f_perf: &Bound<'py, PyAny>,
        f_ergo: &Bound<'py, PyAny>,
        eps_p: &Bound<'py, PyAny>,
        eps_r: &Bound<'py, PyAny>,
        simulated: &Bound<'py, PyAny>,
        termination: &Bound<'py, PyAny>,
        error: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if self.pending.is_empty() {
            return Err(value_error(
                "tell() without a pending batch: call ask() first (an empty ask() means the \
                 campaign is finished)",
            ));
        }
        let cost = f64_vector(f_suit, None, "f_suit", true)?;
        let n = cost.len();
        if n == 0 || n > self.pending.len() {
            return Err(value_error(format!(
                "tell() needs the results of the pending batch of {} candidates (or of its \
                 first candidates, in order), got {n}",
                self.pending.len()
            )));
        }
        let feasible = bool_vector(feasible, n, "feasible")?;
        let f_perf = f64_vector(f_perf, Some(n), "f_perf", true)?;
        let f_ergo = f64_vector(f_ergo, Some(n), "f_ergo", false)?;
        let eps_p = f64_vector(eps_p, Some(n), "eps_p", true)?;
        let eps_r = f64_vector(eps_r, Some(n), "eps_r", true)?;
        let simulated = f64_vector(simulated, Some(n), "simulated", false)?;
        let termination = optional_strings(termination, n, "termination")?;
        let error = optional_strings(error, n, "error")?;
        let results: Vec<Evaluation<EvalMeta>> = (0..n)
            .map(|i| {
                let mut e = Evaluation::new(
                    cost[i],
                    feasible[i],
                    EvalMeta {
                        f_perf: finite(f_perf[i]),
                        f_ergo: f_ergo[i],
                        eps_p: finite(eps_p[i]),
                        eps_r: finite(eps_r[i]),
                        termination: termination[i].clone(),
                        simulated: simulated[i],
                        belt_contact_time: 0.0,
                        belt_peak_force: 0.0,
                    },
                )
                .with_secondary(-simulated[i]);
                e.error = error[i].clone();
                e
            })
            .collect();
        let told: Vec<Candidate> = self.pending[..n].to_vec();
        let state = &mut self.campaign.state;
        let report = state
            .optimizer
            .tell(told, results)
            .map_err(|e| value_error(e.to_string()))?;
        self.pending.clear();
        state.record_batch(&report);
        if state.evaluations >= state.budget {
            state.finished = true;
        }
        let d = PyDict::new(py);
        d.set_item("evaluations", report.evaluations)?;
        d.set_item("improvements", report.improvements)?;
        d.set_item("errors", report.errors)?;
        d.set_item("t_size", report.t_size)?;
        Ok(d)
    }

    /// Algorithm name.
    #[getter]
    fn name(&self) -> &'static str {
        self.campaign.state.optimizer.name()
    }

    /// Evaluations told so far.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.campaign.state.optimizer.evaluations()
    }

    /// Evaluation budget.
    #[getter]
    fn budget(&self) -> u64 {
        self.campaign.state.budget
    }

    /// Whether the campaign is over (budget spent or nothing left to propose).
    #[getter]
    fn finished(&self) -> bool {
        self.campaign.state.finished
    }

    /// Number of candidates asked and not told yet.
    #[getter]
    fn pending(&self) -> usize {
        self.pending.len()
    }

    /// Number of tasks (morphologies).
    #[getter]
    fn n_tasks(&self) -> usize {
        self.campaign.state.optimizer.archive().n_tasks()
    }

    /// The resolved scenario (`[campaign]` set to this optimiser's algorithm, budget and
    /// seed) as TOML text.
    #[getter]
    fn scenario_toml(&self) -> String {
        self.campaign.evaluator.scenario().to_toml_string()
    }

    /// The current archive (dict of arrays, genomes included).
    fn archive<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let genomes: Vec<Option<Vec<f64>>> = self
            .campaign
            .state
            .optimizer
            .archive()
            .elites()
            .iter()
            .map(|e| e.as_ref().map(|e| e.genome.clone()))
            .collect();
        archive_out(
            py,
            &wsm_core::campaign::results(&self.campaign),
            Some(&genomes),
        )
    }

    /// The per-batch log so far (dict of arrays).
    fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        log_out(py, &self.campaign.state.log)
    }

    /// The campaign so far (archive, log, curve, resolved scenario).
    fn campaign(&self) -> CampaignData {
        CampaignData::from_campaign(&self.campaign, self.start.elapsed().as_secs_f64())
    }

    /// The optimiser's complete state (generator, archive, log) as JSON text — the
    /// `checkpoint.json` format of `wsm campaign`.
    fn checkpoint(&self) -> PyResult<String> {
        serde_json::to_string(&self.campaign.state)
            .map_err(|e| value_error(format!("cannot serialise the optimiser: {e}")))
    }

    /// Restores an optimiser from `checkpoint` text (`checkpoint()` or a run directory's
    /// `checkpoint.json`) for `scenario` (the run's `resolved_scenario.toml`).
    #[staticmethod]
    fn from_checkpoint(scenario: &PyScenario, checkpoint: &str) -> PyResult<Self> {
        let state: CampaignState<CampaignOptimizer> = serde_json::from_str(checkpoint)
            .map_err(|e| value_error(format!("invalid checkpoint: {e}")))?;
        if state.format != wsm_core::mtme::campaign::CHECKPOINT_FORMAT {
            return Err(value_error(format!(
                "checkpoint format {} (expected {})",
                state.format,
                wsm_core::mtme::campaign::CHECKPOINT_FORMAT
            )));
        }
        let evaluator = wsm_core::campaign::ActivityEvaluator::new(scenario.scenario().clone());
        let n_tasks = evaluator.morphologies().len();
        if state.optimizer.archive().n_tasks() != n_tasks
            || state.optimizer.genome_dim() != N_PARAMS
            || state.evaluations != state.optimizer.evaluations()
        {
            return Err(value_error(format!(
                "the checkpoint ({} tasks, {} genes) does not belong to this scenario ({n_tasks} \
                 morphologies)",
                state.optimizer.archive().n_tasks(),
                state.optimizer.genome_dim()
            )));
        }
        Ok(PyOptimizer {
            campaign: Campaign {
                evaluator,
                state,
                wall_time: 0.0,
            },
            pending: Vec::new(),
            start: Instant::now(),
        })
    }

    /// Pickle support: the resolved scenario and the checkpoint (a pending batch is asked
    /// again, identically, after unpickling).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let scenario = PyScenario::new(this.campaign.evaluator.scenario().clone(), "<pickle>");
        let ctor = slf.get_type().getattr("from_checkpoint")?;
        (ctor, (scenario, this.checkpoint()?)).into_pyobject(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Optimizer(algorithm={:?}, evaluations={}/{}, pending={})",
            self.name(),
            self.evaluations(),
            self.budget(),
            self.pending.len()
        )
    }
}
