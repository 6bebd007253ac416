//! `wsm.optimizers.Optimizer`: the ask/tell state machine of a campaign (the campaign
//! that `wsm_core::campaign::new_campaign` builds: seeds first, then the optimiser's
//! batches; the same per-batch log as `mtme::continue_campaign`), driven from Python. A
//! loop `ask → evaluate_batch → tell` until `ask` returns an empty batch reproduces
//! `run_campaign` with the same seed exactly.

use std::time::Instant;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use rayon::prelude::*;
use wsm_core::campaign::{Campaign, CampaignOptimizer};
use wsm_core::mtme::{
    CampaignBatch, CampaignState, Candidate, Evaluation, Optimizer, evaluate_safely,
};
use wsm_core::results::EvaluationRecord;

use crate::args::{rows_out, value_error};
use crate::campaign::{Archive, PyCampaign, campaign_config, elite_genomes, log_dict};
use crate::evaluation::{BatchResult, evaluations_of, pool};
use crate::scenario::{N_PARAMS, PyScenario, as_scenario};

/// A batch as numpy arrays: genomes (n, 10) and task indices (n,).
type Batch<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// What one `Optimizer.tell` did.
#[pyclass(name = "TellReport", module = "wsm.optimizers", frozen)]
pub struct TellReport {
    /// Evaluations told.
    #[pyo3(get)]
    evaluations: usize,
    /// Archive improvements (new elites, strict improvements).
    #[pyo3(get)]
    improvements: usize,
    /// Failed evaluations (error set or non-finite cost).
    #[pyo3(get)]
    errors: usize,
    /// Tournament size used to produce the batch (MTME variation batches only).
    #[pyo3(get)]
    t_size: Option<usize>,
}

#[pymethods]
impl TellReport {
    fn __repr__(&self) -> String {
        format!(
            "TellReport(evaluations={}, improvements={}, errors={}, t_size={:?})",
            self.evaluations, self.improvements, self.errors, self.t_size
        )
    }
}

/// An ask/tell optimiser of `algorithm` over the population grid of `scenario`, with RNG
/// `seed` and an evaluation `budget` (`None`: the scenario's `[campaign]` defaults).
/// `algorithm` is a name (`wsm.ALGORITHMS`) or a dict of settings with an `"algorithm"`
/// key; keyword `settings` are added to it (e.g. `batch_size=20`).
///
/// `ask()` proposes a batch of candidates (genomes in [0, 1]^10 × morphology indices) —
/// the scenario's seed behaviours first, as in a campaign — you evaluate them any way you
/// like (`wsm.evaluate_batch`, a Dask cluster, your own cost) and `tell()` hands back the
/// results in batch order. The state is deterministic: the same seed and the same told
/// results give the same batches. Optimisers pickle (their complete state, generator
/// included).
#[pyclass(name = "Optimizer", module = "wsm.optimizers", subclass)]
pub struct PyOptimizer {
    /// Evaluator (resolved scenario), optimiser state (seeds included), log.
    campaign: Campaign,
    /// The batch returned by the last `ask` (truncated to the remaining budget).
    pending: Vec<Candidate>,
    /// Whether `pending` holds seeds (injected when told, not told to the optimiser).
    seeding: bool,
    /// Creation time (for the wall time of the campaign).
    start: Instant,
}

impl PyOptimizer {
    fn state(&self) -> &CampaignState<CampaignOptimizer> {
        &self.campaign.state
    }

    /// Fills `pending` with the next batch when nothing is pending
    /// ([`CampaignState::next_batch`]: the next seeds, or the optimiser's batch, truncated
    /// to the remaining budget).
    fn next_batch(&mut self) {
        if !self.pending.is_empty() || self.campaign.state.finished {
            return;
        }
        match self.campaign.state.next_batch() {
            Some(batch) => {
                self.seeding = batch.seeds;
                self.pending = batch.candidates;
            }
            None => self.pending.clear(),
        }
    }

    /// Records `results` of the first `results.len()` pending candidates
    /// ([`CampaignState::record_results`]).
    fn record(&mut self, results: Vec<Evaluation<EvaluationRecord>>) -> PyResult<TellReport> {
        let batch = CampaignBatch {
            candidates: std::mem::take(&mut self.pending),
            seeds: self.seeding,
        };
        let (_, report) = self
            .campaign
            .state
            .record_results(&batch, results)
            .map_err(|e| value_error(e.to_string()))?;
        Ok(TellReport {
            evaluations: report.evaluations,
            improvements: report.improvements,
            errors: report.errors,
            t_size: report.t_size,
        })
    }

    fn restore(scenario: &PyScenario, checkpoint: &str) -> PyResult<Campaign> {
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
        Ok(Campaign::new(evaluator, state, None))
    }
}

#[pymethods]
impl PyOptimizer {
    #[new]
    #[pyo3(signature = (scenario, algorithm = None, seed = None, budget = None, *, checkpoint = None, **settings))]
    fn new(
        scenario: &Bound<'_, PyAny>,
        algorithm: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        budget: Option<&Bound<'_, PyAny>>,
        checkpoint: Option<&str>,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let scenario = as_scenario(scenario)?;
        let s = scenario.get();
        let campaign = match checkpoint {
            Some(text) => {
                let given = [seed, budget]
                    .iter()
                    .any(|x| x.is_some_and(|x| !x.is_none()));
                if given || settings.is_some_and(|d| !d.is_empty()) {
                    return Err(value_error(
                        "an optimiser restored from a checkpoint takes no seed, budget or settings",
                    ));
                }
                let c = Self::restore(s, text)?;
                let name = c.state.optimizer.name();
                if let Some(a) = algorithm.filter(|a| !a.is_none())
                    && a.extract::<String>().ok().as_deref() != Some(name)
                {
                    return Err(value_error(format!(
                        "the checkpoint is of algorithm {name}, not {a}"
                    )));
                }
                c
            }
            None => {
                let config = campaign_config(s.scenario(), algorithm, settings, budget, seed)?;
                wsm_core::campaign::new_campaign(s.scenario(), &config)
                    .map_err(crate::errors::core_error)?
            }
        };
        Ok(PyOptimizer {
            campaign,
            pending: Vec::new(),
            seeding: false,
            start: Instant::now(),
        })
    }

    /// Restores an optimiser from `checkpoint` text (`checkpoint()`, or the
    /// `checkpoint.json` of a run directory with its `resolved_scenario.toml` as
    /// `scenario`), as an instance of this class.
    #[classmethod]
    fn from_checkpoint<'py>(
        cls: &Bound<'py, PyType>,
        scenario: &Bound<'py, PyAny>,
        checkpoint: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let text: String = checkpoint
            .extract()
            .map_err(|_| value_error("checkpoint must be the JSON text of a checkpoint"))?;
        let kwargs = PyDict::new(cls.py());
        kwargs.set_item("checkpoint", text)?;
        cls.call((scenario,), Some(&kwargs))
    }

    /// The next batch: `(genomes, tasks)`, shapes (n, 10) and (n,) — genome `i` is to be
    /// evaluated on morphology `tasks[i]` of the scenario's grid. Asking again before
    /// `tell` returns the same batch. An empty batch means the campaign is finished
    /// (budget spent); the last batch is truncated to the budget.
    fn ask<'py>(&mut self, py: Python<'py>) -> PyResult<Batch<'py>> {
        self.next_batch();
        let genomes: Vec<Vec<f64>> = self.pending.iter().map(|c| c.genome.clone()).collect();
        let tasks: Vec<i64> = self.pending.iter().map(|c| c.task as i64).collect();
        Ok((
            rows_out(py, &genomes, N_PARAMS)?,
            PyArray1::from_vec(py, tasks),
        ))
    }

    /// Records the results of the pending batch (or of its first n candidates), in batch
    /// order, and returns what the tell did.
    ///
    /// `results` is the `BatchResult` of `wsm.evaluate_batch` on the asked batch (told
    /// exactly as evaluated), or an array of costs f_suit (lower is better; non-finite:
    /// a failed evaluation) with `feasible` the flags of the performance constraint and,
    /// optionally, `metadata`: a dict of per-candidate arrays among the metadata columns
    /// of `BatchResult` (`f_perf`, `f_ergo`, `eps_p` [m], `eps_r` [deg], `simulated` [s],
    /// `termination`, `error`, `belt_contact_time`, `belt_peak_force`, `reba_peak`,
    /// `reba_mean`, `reba_continuous_peak`, `reba_continuous_mean`, `secondary`), kept
    /// with the elites.
    #[pyo3(signature = (results, feasible = None, metadata = None))]
    fn tell(
        &mut self,
        results: &Bound<'_, PyAny>,
        feasible: Option<&Bound<'_, PyAny>>,
        metadata: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<TellReport> {
        if self.pending.is_empty() {
            return Err(value_error(
                "tell() without a pending batch: call ask() first (an empty ask() means the \
                 campaign is finished)",
            ));
        }
        let evaluations = match results.cast::<BatchResult>() {
            Ok(batch) => {
                if feasible.is_some() || metadata.is_some() {
                    return Err(value_error(
                        "tell(batch_result) takes no feasible/metadata arguments",
                    ));
                }
                let b = batch.get();
                let n = b.candidates.len();
                if n > self.pending.len() || b.candidates[..] != self.pending[..n] {
                    return Err(value_error(
                        "these results are not those of the pending batch (evaluate the \
                         genomes and tasks of ask(), in order)",
                    ));
                }
                b.results.clone()
            }
            Err(_) => {
                let feasible = feasible.ok_or_else(|| {
                    value_error("tell(costs, feasible, metadata=None): feasible is required")
                })?;
                evaluations_of(results, feasible, metadata)?
            }
        };
        let n = evaluations.len();
        if n == 0 || n > self.pending.len() {
            return Err(value_error(format!(
                "tell() needs the results of the pending batch of {} candidates (or of its \
                 first candidates, in order), got {n}",
                self.pending.len()
            )));
        }
        self.record(evaluations)
    }

    /// Asks, evaluates and tells until the budget is spent; returns the campaign.
    /// `evaluate(genomes, tasks)` returns the `BatchResult` of the batch; by default the
    /// batch is evaluated on `threads` threads (None: all cores), as `wsm.evaluate_batch`.
    #[pyo3(signature = (evaluate = None, threads = None))]
    fn run(
        &mut self,
        py: Python<'_>,
        evaluate: Option<&Bound<'_, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<PyCampaign> {
        let pool = pool(threads)?;
        loop {
            self.next_batch();
            if self.pending.is_empty() {
                break;
            }
            let results = match evaluate {
                Some(f) => {
                    let (genomes, tasks) = self.ask(py)?;
                    let r = f.call1((genomes, tasks))?;
                    self.tell(&r, None, None)?;
                    continue;
                }
                None => {
                    let (ev, batch) = (&self.campaign.evaluator, &self.pending);
                    py.detach(|| {
                        pool.install(|| {
                            batch
                                .par_iter()
                                .map(|c| evaluate_safely(ev, c))
                                .collect::<Vec<_>>()
                        })
                    })
                }
            };
            self.record(results)?;
        }
        Ok(self.campaign())
    }

    /// Algorithm name.
    #[getter]
    fn name(&self) -> &'static str {
        self.state().optimizer.name()
    }

    /// Evaluations told so far.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.state().optimizer.evaluations()
    }

    /// Evaluation budget.
    #[getter]
    fn budget(&self) -> u64 {
        self.state().budget
    }

    /// Whether the campaign is over (budget spent or nothing left to propose).
    #[getter]
    fn finished(&self) -> bool {
        self.state().finished
    }

    /// Number of candidates asked and not told yet.
    #[getter]
    fn pending(&self) -> usize {
        self.pending.len()
    }

    /// Number of tasks (morphologies).
    #[getter]
    fn n_tasks(&self) -> usize {
        self.state().optimizer.archive().n_tasks()
    }

    /// The resolved scenario (`[campaign]` set to this optimiser's algorithm, budget and
    /// seed): evaluations on it equal those on the original scenario.
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario::new(self.campaign.evaluator.scenario().clone(), "<optimizer>")
    }

    /// The current archive (with the exact genomes).
    #[getter]
    fn archive(&self) -> Archive {
        let c = &self.campaign;
        Archive::new(wsm_core::campaign::results(c), Some(&elite_genomes(c)))
    }

    /// The per-batch log so far (see `wsm.Campaign.log`).
    #[getter]
    fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        log_dict(py, &self.state().log)
    }

    /// The campaign so far as a `wsm.Campaign` (archive, log, save()).
    fn campaign(&self) -> PyCampaign {
        PyCampaign::of(&self.campaign, self.start.elapsed().as_secs_f64())
    }

    /// The complete optimiser state (generator, archive, seeds, log) as JSON text — the
    /// `checkpoint.json` format of `wsm campaign`.
    fn checkpoint(&self) -> PyResult<String> {
        serde_json::to_string(self.state())
            .map_err(|e| value_error(format!("cannot serialise the optimiser: {e}")))
    }

    /// Pickle support: the resolved scenario and the checkpoint (a pending batch is asked
    /// again, identically, after unpickling).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.borrow();
        let ctor = slf.get_type().getattr("from_checkpoint")?;
        (ctor, (this.scenario(), this.checkpoint()?)).into_pyobject(py)
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let this = slf.borrow();
        Ok(format!(
            "{}(algorithm={:?}, evaluations={}/{}, pending={})",
            slf.get_type().name()?,
            this.name(),
            this.evaluations(),
            this.budget(),
            this.pending.len()
        ))
    }
}
