//! `evaluate` (one behaviour: costs, time series, optional MCAP recording) and its
//! [`EvaluationResult`]; `evaluate_batch` (many genomes × tasks in parallel) and its
//! [`BatchResult`], which holds the evaluations exactly as a campaign records them, so
//! that `Optimizer.tell(batch)` passes them on untouched.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyAttributeError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use wsm_core::activity::TimeSeries;
use wsm_core::activity::evaluate::{Outcome, params_from_genome};
use wsm_core::mtme::{Candidate, Evaluation, evaluate_safely};
use wsm_core::recording::{EvaluateError, evaluate_and_record};
use wsm_core::results::Status;
use wsm_core::results::{EvaluationRecord, Value};

use crate::args::{
    bool_vector, column, f64_rows, f64_vector, fixed_rows_out, i64_vector, object_array,
    optional_strings, require, rows_out, str_array, value_error,
};
use crate::scenario::{N_PARAMS, PyScenario};

/// A rayon pool of `threads` threads (`None`: one per core).
pub(crate) fn pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    if threads == Some(0) {
        return Err(value_error(
            "threads must be at least 1 (or None for all cores)",
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| value_error(format!("cannot start {threads:?} threads: {e}")))
}

/// The outcome of one evaluation of the activity (`wsm.evaluate`).
///
/// Costs (docs/method.md §6): `eps_p` [m] and `eps_r` [deg] are the mean tool-tip position
/// and axis errors over the hold phases (∞ when no hold was reached); `c_perf` is
/// `eps_p ≤ ε_p*` and `eps_r ≤ ε_r*`; `f_perf` the normalised excess error; `f_ergo` the
/// mean normalised joint effort; `f_suit` = p1 on an early termination, `f_perf + p2`
/// without C_perf, `f_ergo` otherwise.
///
/// `status` is `"suitable"` (completed, C_perf met), `"inaccurate"` (completed without
/// C_perf) or `"terminated"` (ended early: `termination` gives the reason,
/// `termination_time` [s] and `termination_detail` the circumstances). `foot_slide` [m]
/// and `foot_tilt_deg` [deg] are the largest horizontal slide and tilt from flat of
/// either sole; `max_torque_ratio` the largest |τ|/τ_max applied; `belt_contact_time`
/// [s] and `belt_peak_force` [N] how long and how hard the upper body or the tool rested
/// on the conveyor belt; `reba_peak`, `reba_mean` the peak and time-weighted mean REBA
/// score of the postures (every `simulation.record_every` control steps, the tool's mass
/// as load) and `reba_continuous_peak`, `reba_continuous_mean` those of the continuous
/// REBA variant (NaN when no posture was sampled).
///
/// Time series (`None` when evaluated with `series=False`), one row per recorded sample
/// (every `simulation.record_every` control steps): `t` [s], `q` (n, 53) configuration,
/// `tau` (n, 46) joint torques [N·m], `tau_normalised` (n, 46) τ/τ_max, `joint_effort`
/// (n, 20) per anatomical joint max |τ|/τ_max, `lumbar` (n, 3) normalised L5/S1 torques
/// (flexion, lateral bending, axial rotation), `com` (n, 3) centre of mass [m],
/// `back_flexion` (n,) [deg], `com_margin` (n,) CoM distance to the support polygon's
/// front edge [m], `tracking_error` (n,) hand/tool tracking error [m], `belt_force` (n,)
/// belt normal force on the upper body or the tool [N]; `dof_names`, `joint_names`,
/// `body_names` label the columns.
#[pyclass(name = "EvaluationResult", module = "wsm", frozen)]
pub struct EvaluationResult {
    outcome: Outcome,
    genome: Vec<f64>,
    parameters: [f64; N_PARAMS],
    recording: Option<String>,
}

impl EvaluationResult {
    fn feasible_(&self) -> bool {
        self.outcome.costs.c_perf && self.outcome.ended.is_none()
    }

    fn series<T>(&self, f: impl FnOnce(&TimeSeries) -> T) -> Option<T> {
        self.outcome.series.as_ref().map(f)
    }

    fn series_rows<'py>(
        &self,
        py: Python<'py>,
        f: impl FnOnce(&TimeSeries) -> (&[Vec<f64>], usize),
    ) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.series(|ts| {
            let (rows, cols) = f(ts);
            rows_out(py, rows, cols)
        })
        .transpose()
    }
}

#[pymethods]
impl EvaluationResult {
    /// `"suitable"`, `"inaccurate"` or `"terminated"`.
    #[getter]
    fn status(&self) -> &'static str {
        Status::of(self.feasible_(), self.outcome.ended.is_some(), false).as_str()
    }

    /// C_perf met and the activity completed.
    #[getter]
    fn feasible(&self) -> bool {
        self.feasible_()
    }

    /// C_perf: `eps_p ≤ ε_p*` and `eps_r ≤ ε_r*`.
    #[getter]
    fn c_perf(&self) -> bool {
        self.outcome.costs.c_perf
    }

    /// The cost (lower is better).
    #[getter]
    fn f_suit(&self) -> f64 {
        self.outcome.costs.f_suit
    }

    /// Normalised excess position/axis error.
    #[getter]
    fn f_perf(&self) -> f64 {
        self.outcome.costs.f_perf
    }

    /// Mean normalised joint effort.
    #[getter]
    fn f_ergo(&self) -> f64 {
        self.outcome.costs.f_ergo
    }

    /// Mean tool-tip position error over the holds [m].
    #[getter]
    fn eps_p(&self) -> f64 {
        self.outcome.costs.eps_p
    }

    /// Mean tool axis error over the holds [deg].
    #[getter]
    fn eps_r(&self) -> f64 {
        self.outcome.costs.eps_r
    }

    /// Early-termination reason (`None`: completed).
    #[getter]
    fn termination(&self) -> Option<&'static str> {
        self.outcome.ended.as_ref().map(|e| e.reason.as_str())
    }

    /// Simulated time of the early termination [s].
    #[getter]
    fn termination_time(&self) -> Option<f64> {
        self.outcome.ended.as_ref().map(|e| e.time)
    }

    /// Circumstances of the early termination.
    #[getter]
    fn termination_detail(&self) -> Option<String> {
        self.outcome.ended.as_ref().map(|e| e.detail.clone())
    }

    /// Whether the activity ran to its end (no early termination).
    #[getter]
    fn completed(&self) -> bool {
        self.outcome.ended.is_none()
    }

    /// Simulated time [s].
    #[getter]
    fn simulated(&self) -> f64 {
        self.outcome.simulated
    }

    /// Control steps simulated.
    #[getter]
    fn steps(&self) -> usize {
        self.outcome.steps
    }

    /// Largest horizontal slide of either sole [m].
    #[getter]
    fn foot_slide(&self) -> f64 {
        self.outcome.foot_slide
    }

    /// Largest tilt of either sole from flat [deg].
    #[getter]
    fn foot_tilt_deg(&self) -> f64 {
        self.outcome.foot_tilt_deg
    }

    /// Largest |τ|/τ_max applied.
    #[getter]
    fn max_torque_ratio(&self) -> f64 {
        self.outcome.max_torque_ratio
    }

    /// How long the upper body or the tool touched the conveyor belt [s].
    #[getter]
    fn belt_contact_time(&self) -> f64 {
        self.outcome.belt_contact_time
    }

    /// Largest normal force between the belt and the upper body or the tool [N].
    #[getter]
    fn belt_peak_force(&self) -> f64 {
        self.outcome.belt_peak_force
    }

    /// Peak REBA score of the sampled postures (1–15; NaN: no sample).
    #[getter]
    fn reba_peak(&self) -> f64 {
        self.outcome.reba.peak
    }

    /// Time-weighted mean REBA score of the sampled postures.
    #[getter]
    fn reba_mean(&self) -> f64 {
        self.outcome.reba.mean
    }

    /// Peak continuous REBA (1–15) of the sampled postures.
    #[getter]
    fn reba_continuous_peak(&self) -> f64 {
        self.outcome.reba.continuous_peak
    }

    /// Time-weighted mean continuous REBA of the sampled postures.
    #[getter]
    fn reba_continuous_mean(&self) -> f64 {
        self.outcome.reba.continuous_mean
    }

    /// Wall time [s] by part: `controller`, `physics`, `other`.
    #[getter]
    fn timing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.outcome.timing;
        let d = PyDict::new(py);
        d.set_item("controller", t.controller)?;
        d.set_item("physics", t.physics)?;
        d.set_item("other", t.other)?;
        Ok(d)
    }

    /// Wall time of the evaluation [s] (controller + physics + other).
    #[getter]
    fn wall_time(&self) -> f64 {
        let t = &self.outcome.timing;
        t.controller + t.physics + t.other
    }

    /// The genome evaluated, shape (10,).
    #[getter]
    fn genome<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.genome)
    }

    /// The controller parameters evaluated, physical units, by name.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, x) in wsm_core::wbc::OPTIMISED_NAMES.iter().zip(self.parameters) {
            d.set_item(name, x)?;
        }
        Ok(d)
    }

    /// Path of the MCAP recording written, if any.
    #[getter]
    fn recording(&self) -> Option<String> {
        self.recording.clone()
    }

    /// Sample times [s], shape (n,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.series(|ts| PyArray1::from_slice(py, &ts.t))
    }

    /// Configurations, shape (n, 53).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.series_rows(py, |ts| (&ts.q, 7 + ts.dof_names.len()))
    }

    /// Joint torques [N·m], shape (n, 46).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.series_rows(py, |ts| (&ts.tau, ts.dof_names.len()))
    }

    /// τ/τ_max per DoF, shape (n, 46).
    #[getter]
    fn tau_normalised<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.series_rows(py, |ts| (&ts.tau_normalised, ts.dof_names.len()))
    }

    /// Per anatomical joint max |τ|/τ_max, shape (n, 20).
    #[getter]
    fn joint_effort<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.series_rows(py, |ts| (&ts.joint_effort, ts.joint_names.len()))
    }

    /// Normalised L5/S1 torques (flexion, lateral bending, axial rotation), shape (n, 3).
    #[getter]
    fn lumbar<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.series(|ts| fixed_rows_out(py, &ts.lumbar))
    }

    /// Centre of mass [m], shape (n, 3).
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.series(|ts| fixed_rows_out(py, &ts.com))
    }

    /// Back flexion [deg], shape (n,).
    #[getter]
    fn back_flexion<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.series(|ts| PyArray1::from_slice(py, &ts.back_flexion))
    }

    /// CoM distance to the support polygon's front edge [m], shape (n,).
    #[getter]
    fn com_margin<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.series(|ts| PyArray1::from_slice(py, &ts.com_margin))
    }

    /// Hand/tool tracking error [m], shape (n,).
    #[getter]
    fn tracking_error<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.series(|ts| PyArray1::from_slice(py, &ts.tracking_error))
    }

    /// Belt normal force on the upper body or the tool [N], shape (n,).
    #[getter]
    fn belt_force<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.series(|ts| PyArray1::from_slice(py, &ts.belt_force))
    }

    /// Names of the 46 DoFs (columns of `tau`, `q[:, 7:]`).
    #[getter]
    fn dof_names(&self) -> Option<Vec<String>> {
        self.series(|ts| ts.dof_names.clone())
    }

    /// Names of the 20 anatomical joints (columns of `joint_effort`).
    #[getter]
    fn joint_names(&self) -> Option<Vec<String>> {
        self.series(|ts| ts.joint_names.clone())
    }

    /// Names of the 21 bodies.
    #[getter]
    fn body_names(&self) -> Option<Vec<String>> {
        self.series(|ts| ts.body_names.clone())
    }

    /// Rebuilds a result from its TOML text (pickle support).
    #[staticmethod]
    fn _from_toml(text: &str) -> PyResult<Self> {
        let bad = |e: String| value_error(format!("invalid EvaluationResult state: {e}"));
        let mut t: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| bad(e.to_string()))?;
        let mut take = |k: &str| t.remove(k).ok_or_else(|| bad(format!("no `{k}`")));
        let (outcome, genome, parameters) =
            (take("outcome")?, take("genome")?, take("parameters")?);
        let recording = t
            .remove("recording")
            .and_then(|r| r.as_str().map(str::to_string));
        Ok(EvaluationResult {
            outcome: outcome
                .try_into()
                .map_err(|e: toml::de::Error| bad(e.to_string()))?,
            genome: genome
                .try_into()
                .map_err(|e: toml::de::Error| bad(e.to_string()))?,
            parameters: parameters
                .try_into()
                .map_err(|e: toml::de::Error| bad(e.to_string()))?,
            recording,
        })
    }

    /// Pickle support: the result as TOML text (exact floats, ∞ and NaN included).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let this = slf.get();
        let value = |v: Result<toml::Value, toml::ser::Error>| {
            v.map_err(|e| value_error(format!("cannot serialise the result: {e}")))
        };
        let mut t = toml::Table::new();
        t.insert(
            "outcome".into(),
            value(toml::Value::try_from(&this.outcome))?,
        );
        t.insert("genome".into(), value(toml::Value::try_from(&this.genome))?);
        t.insert(
            "parameters".into(),
            value(toml::Value::try_from(this.parameters))?,
        );
        if let Some(r) = &this.recording {
            t.insert("recording".into(), r.clone().into());
        }
        let ctor = slf.get_type().getattr("_from_toml")?;
        (ctor, (t.to_string(),)).into_pyobject(slf.py())
    }

    fn __repr__(&self) -> String {
        format!(
            "EvaluationResult(status={:?}, f_suit={}, eps_p={}, eps_r={}, termination={:?})",
            self.status(),
            self.f_suit(),
            self.eps_p(),
            self.eps_r(),
            self.termination()
        )
    }
}

/// One evaluation of the activity for a worker of `height` [m] and `bmi` [kg/m²] (the
/// scenario's sex) with the genome `genome` (10 values, clipped to [0, 1]); `record`
/// writes an MCAP recording. See `wsm.evaluate`.
#[pyfunction]
#[pyo3(signature = (scenario, height, bmi, genome, series = true, record = None))]
pub(crate) fn evaluate(
    py: Python<'_>,
    scenario: &PyScenario,
    height: f64,
    bmi: f64,
    genome: &Bound<'_, PyAny>,
    series: bool,
    record: Option<PathBuf>,
) -> PyResult<EvaluationResult> {
    let s = scenario.scenario();
    let morph = dhm::Morphology::new(height, bmi, s.population.first_sex())
        .map_err(|e| value_error(e.to_string()))?;
    let genome = f64_vector(genome, Some(N_PARAMS), "genome", false)?;
    let params = params_from_genome(s, &genome);
    let mut outcome = py
        .detach(|| evaluate_and_record(s, &morph, &params, series, record.as_deref()))
        .map_err(|e| match e {
            EvaluateError::Invalid(m) => value_error(m),
            e @ EvaluateError::Recording { .. } => PyOSError::new_err(e.to_string()),
        })?;
    if series {
        if let Some(ts) = outcome.series.as_mut() {
            // The poses are for recordings only (not exposed): free them.
            ts.body_poses = Vec::new();
            ts.tool_pose = Vec::new();
        }
    } else {
        outcome.series = None;
    }
    Ok(EvaluationResult {
        parameters: s.search.to_physical(&genome),
        outcome,
        genome,
        recording: record.map(|p| p.display().to_string()),
    })
}

/// Names of the per-candidate columns of a [`BatchResult`] besides genomes, tasks, f_suit,
/// feasible and status (what `Optimizer.tell(costs, feasible, metadata)` accepts): the
/// evaluation record's columns ([`EvaluationRecord::COLUMNS`]), then `error` and
/// `secondary`.
pub(crate) fn metadata_names() -> Vec<&'static str> {
    let mut names = EvaluationRecord::COLUMNS.to_vec();
    names.extend(["error", "secondary"]);
    names
}

/// The evaluations of `n` candidates from columns: costs `f_suit` (non-finite: a failed
/// evaluation), `feasible` flags, and the optional `metadata` columns ([`metadata_names`]:
/// the record's numbers non-finite or missing = not measured, its text and `error` str or
/// None; `secondary` finite, default 0).
pub(crate) fn evaluations_of(
    f_suit: &Bound<'_, PyAny>,
    feasible: &Bound<'_, PyAny>,
    metadata: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<Evaluation<EvaluationRecord>>> {
    let cost = f64_vector(&require(f_suit, "float64", "f_suit")?, None, "f_suit", true)?;
    let n = cost.len();
    let feasible = bool_vector(&require(feasible, "bool", "feasible")?, n, "feasible")?;
    let get = |name: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        Ok(match metadata {
            Some(d) => d.get_item(name)?.filter(|v| !v.is_none()),
            None => None,
        })
    };
    let known = metadata_names();
    if let Some(d) = metadata {
        let mut unknown: Vec<String> = Vec::new();
        for k in d.keys() {
            let k: String = k.extract()?;
            if !known.contains(&k.as_str()) {
                unknown.push(k);
            }
        }
        if !unknown.is_empty() {
            return Err(value_error(format!(
                "unknown metadata {unknown:?}; known: {}",
                known.join(", ")
            )));
        }
    }
    let floats = |name: &str, default: f64, measured: bool| -> PyResult<Vec<f64>> {
        match get(name)? {
            None => Ok(vec![default; n]),
            Some(v) => f64_vector(&require(&v, "float64", name)?, Some(n), name, measured),
        }
    };
    let strings = |name: &str| -> PyResult<Vec<Option<String>>> {
        match get(name)? {
            None => Ok(vec![None; n]),
            Some(v) => optional_strings(&v, n, name),
        }
    };
    let mut records = vec![EvaluationRecord::default(); n];
    for (name, kind) in EvaluationRecord::default().values() {
        match kind {
            Value::Number(_) => {
                for (r, x) in records.iter_mut().zip(floats(name, f64::NAN, true)?) {
                    r.set(name, Value::Number(Some(x))).map_err(value_error)?;
                }
            }
            Value::Text(_) => {
                for (r, x) in records.iter_mut().zip(strings(name)?) {
                    r.set(name, Value::Text(x.as_deref()))
                        .map_err(value_error)?;
                }
            }
        }
    }
    let secondary = floats("secondary", 0.0, false)?;
    let error = strings("error")?;
    Ok(records
        .into_iter()
        .enumerate()
        .map(|(i, meta)| {
            let mut e = Evaluation::new(cost[i], feasible[i], meta).with_secondary(secondary[i]);
            e.error = error[i].clone();
            e
        })
        .collect())
}

/// Checked candidates of `genomes` (n, 10) and `tasks` (n,) for a grid of `n_tasks`
/// morphologies.
pub(crate) fn candidates(
    n_tasks: usize,
    genomes: &Bound<'_, PyAny>,
    tasks: &Bound<'_, PyAny>,
) -> PyResult<Vec<Candidate>> {
    let g = f64_rows(genomes, N_PARAMS, "genomes")?;
    let t = i64_vector(tasks, "tasks")?;
    if g.len() != t.len() {
        return Err(value_error(format!(
            "genomes has {} rows but tasks {} entries",
            g.len(),
            t.len()
        )));
    }
    g.into_iter()
        .zip(t)
        .enumerate()
        .map(|(i, (genome, task))| match usize::try_from(task) {
            Ok(task) if task < n_tasks => Ok(Candidate { genome, task }),
            _ => Err(value_error(format!(
                "tasks[{i}] = {task} is out of range: the scenario has {n_tasks} morphologies \
                 (0..{n_tasks})"
            ))),
        })
        .collect()
}

/// Results of `evaluate_batch`, one entry per candidate, in order — what
/// `Optimizer.tell` takes back. Holds the evaluations exactly as a campaign records them.
///
/// Columns (numpy arrays of length n): `genomes` (n, 10), `tasks`; `f_suit` the cost
/// (failed evaluations — a panic, a non-finite cost — get the largest float and `error`
/// set); `feasible` C_perf met and completed; `status` as `EvaluationResult.status`;
/// the evaluation record's numbers (`wsm_core::results::EvaluationRecord`, NaN when not
/// measured): `f_perf`, `f_ergo` (mean normalised joint effort), `eps_p` [m], `eps_r`
/// [deg], `simulated` [s] the simulated time, `belt_contact_time` [s],
/// `belt_peak_force` [N], `reba_peak`, `reba_mean`, `reba_continuous_peak`,
/// `reba_continuous_mean` the REBA summary; `secondary` the
/// tie-break cost among equal costs (minus the
/// simulated time for the activity); `termination` the early-termination reason (`None`
/// if completed) and `error` the failure message (`None` normally), object arrays.
///
/// `BatchResult(genomes, tasks, f_suit, feasible, status=None, **metadata)` builds one
/// from columns (metadata: any of the columns above after `feasible`; `status`, when
/// given, must agree with the others). Picklable (what Dask workers send back).
#[pyclass(name = "BatchResult", module = "wsm", frozen)]
pub struct BatchResult {
    pub(crate) candidates: Vec<Candidate>,
    pub(crate) results: Vec<Evaluation<EvaluationRecord>>,
}

fn status_of(e: &Evaluation<EvaluationRecord>) -> Status {
    Status::of(e.feasible, e.meta.termination.is_some(), e.error.is_some())
}

/// The value of metadata column `name` of `e` ([`metadata_names`]).
fn column_value<'e>(e: &'e Evaluation<EvaluationRecord>, name: &str) -> Option<Value<'e>> {
    match name {
        "error" => Some(Value::Text(e.error.as_deref())),
        "secondary" => Some(Value::Number(Some(e.secondary))),
        _ => e
            .meta
            .values()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v),
    }
}

impl BatchResult {
    /// The metadata column `name` ([`metadata_names`]), if it is one.
    fn column<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let number = match name {
            "error" => false,
            "secondary" => true,
            _ => match EvaluationRecord::default()
                .values()
                .into_iter()
                .find(|(n, _)| *n == name)
            {
                Some((_, v)) => matches!(v, Value::Number(_)),
                None => return Ok(None),
            },
        };
        if number {
            let f = |e: &Evaluation<EvaluationRecord>| match column_value(e, name) {
                Some(Value::Number(x)) => x.unwrap_or(f64::NAN),
                _ => f64::NAN,
            };
            return Ok(Some(column(py, &self.results, f).into_any()));
        }
        let v: Vec<Option<&str>> = self
            .results
            .iter()
            .map(|e| match column_value(e, name) {
                Some(Value::Text(x)) => x,
                _ => None,
            })
            .collect();
        object_array(py, &v).map(Some)
    }

    /// The columns after `feasible`, by [`metadata_names`] name (what [`evaluations_of`] reads
    /// back exactly).
    fn metadata<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in metadata_names() {
            d.set_item(name, self.column(py, name)?)?;
        }
        Ok(d)
    }

    fn from_columns(
        genomes: &Bound<'_, PyAny>,
        tasks: &Bound<'_, PyAny>,
        f_suit: &Bound<'_, PyAny>,
        feasible: &Bound<'_, PyAny>,
        metadata: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let genomes = require(genomes, "float64", "genomes")?;
        let tasks = require(tasks, "int64", "tasks")?;
        let candidates = candidates(usize::MAX, &genomes, &tasks)?;
        let results = evaluations_of(f_suit, feasible, metadata)?;
        if results.len() != candidates.len() {
            return Err(value_error(format!(
                "f_suit has {} entries but genomes {} rows",
                results.len(),
                candidates.len()
            )));
        }
        Ok(BatchResult {
            candidates,
            results,
        })
    }
}

#[pymethods]
impl BatchResult {
    #[new]
    #[pyo3(signature = (genomes, tasks, f_suit, feasible, status = None, **metadata))]
    fn new(
        genomes: &Bound<'_, PyAny>,
        tasks: &Bound<'_, PyAny>,
        f_suit: &Bound<'_, PyAny>,
        feasible: &Bound<'_, PyAny>,
        status: Option<&Bound<'_, PyAny>>,
        metadata: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let b = Self::from_columns(genomes, tasks, f_suit, feasible, metadata)?;
        if let Some(s) = status.filter(|s| !s.is_none()) {
            let given: Vec<String> = s.extract()?;
            let derived: Vec<&str> = b.results.iter().map(|e| status_of(e).as_str()).collect();
            if given != derived {
                return Err(value_error(format!(
                    "status {given:?} disagrees with feasible, termination and error \
                     ({derived:?})"
                )));
            }
        }
        Ok(b)
    }

    /// The results of consecutive batches as one (in order).
    #[staticmethod]
    fn concatenate(parts: Vec<PyRef<'_, BatchResult>>) -> PyResult<Self> {
        if parts.is_empty() {
            return Err(value_error("nothing to concatenate"));
        }
        Ok(BatchResult {
            candidates: parts.iter().flat_map(|p| p.candidates.clone()).collect(),
            results: parts.iter().flat_map(|p| p.results.clone()).collect(),
        })
    }

    fn __len__(&self) -> usize {
        self.results.len()
    }

    /// Genomes evaluated, shape (n, 10).
    #[getter]
    fn genomes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self.candidates.iter().map(|c| c.genome.clone()).collect();
        rows_out(py, &rows, N_PARAMS)
    }

    /// Task (morphology) index of each genome, shape (n,).
    #[getter]
    fn tasks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        column(py, &self.candidates, |c| c.task as i64)
    }

    /// Costs, shape (n,).
    #[getter]
    fn f_suit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.results, |e| e.cost)
    }

    /// Alias of `f_suit`.
    #[getter]
    fn costs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.f_suit(py)
    }

    /// C_perf met and completed, shape (n,).
    #[getter]
    fn feasible<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        column(py, &self.results, |e| e.feasible)
    }

    /// Outcome class of each evaluation, shape (n,).
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s: Vec<&str> = self.results.iter().map(|e| status_of(e).as_str()).collect();
        str_array(py, &s)
    }

    /// The metadata columns (`f_perf`, `f_ergo`, … `error`; see the class docs).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.column(py, name)?.ok_or_else(|| {
            PyAttributeError::new_err(format!("'BatchResult' object has no attribute '{name}'"))
        })
    }

    fn __dir__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let names = slf.py_super()?.call_method0("__dir__")?;
        names.call_method1("extend", (metadata_names(),))?;
        Ok(names)
    }

    /// The results as a `pandas.DataFrame` (one row per candidate: `task`, `f_suit`,
    /// `feasible`, `status` and the metadata columns).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cols = PyDict::new(py);
        cols.set_item("task", self.tasks(py))?;
        cols.set_item("f_suit", self.f_suit(py))?;
        cols.set_item("feasible", self.feasible(py))?;
        cols.set_item("status", self.status(py)?)?;
        for (k, v) in self.metadata(py)? {
            cols.set_item(k, v)?;
        }
        py.import("pandas")?.getattr("DataFrame")?.call1((cols,))
    }

    /// Rebuilds a batch from its columns (pickle support).
    #[staticmethod]
    fn _from_columns(
        genomes: &Bound<'_, PyAny>,
        tasks: &Bound<'_, PyAny>,
        f_suit: &Bound<'_, PyAny>,
        feasible: &Bound<'_, PyAny>,
        metadata: &Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        Self::from_columns(genomes, tasks, f_suit, feasible, Some(metadata))
    }

    /// Pickle support: the columns (exact: every value travels as a numpy array).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let ctor = slf.get_type().getattr("_from_columns")?;
        let args = (
            this.genomes(py)?,
            this.tasks(py),
            this.f_suit(py),
            this.feasible(py),
            this.metadata(py)?,
        );
        (ctor, args).into_pyobject(py)
    }

    fn __repr__(&self) -> String {
        let suitable = self
            .results
            .iter()
            .filter(|e| status_of(e) == Status::Suitable)
            .count();
        format!(
            "BatchResult(evaluations={}, suitable={suitable})",
            self.results.len()
        )
    }
}

/// Evaluates `genomes[i]` (10 values; clipped to [0, 1]) on morphology `tasks[i]` for
/// every i, in parallel on `threads` threads (None: all cores) with the GIL released,
/// exactly as a campaign evaluates a batch. See `wsm.evaluate_batch`.
#[pyfunction]
#[pyo3(signature = (scenario, genomes, tasks, threads = None))]
pub(crate) fn evaluate_batch(
    py: Python<'_>,
    scenario: &PyScenario,
    genomes: &Bound<'_, PyAny>,
    tasks: &Bound<'_, PyAny>,
    threads: Option<usize>,
) -> PyResult<BatchResult> {
    let ev = scenario.evaluator();
    let batch = candidates(ev.morphologies().len(), genomes, tasks)?;
    let pool = pool(threads)?;
    let results = py.detach(|| {
        pool.install(|| {
            batch
                .par_iter()
                .map(|c| evaluate_safely(ev, c))
                .collect::<Vec<_>>()
        })
    });
    Ok(BatchResult {
        candidates: batch,
        results,
    })
}
