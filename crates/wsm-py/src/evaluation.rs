//! `evaluate` (one behaviour, costs and time series, optional MCAP recording) and
//! `evaluate_batch` (many genomes × tasks in parallel, what an optimiser's `tell` takes).

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use wsm_core::activity::evaluate::params_from_genome;
use wsm_core::campaign::EvalMeta;
use wsm_core::mtme::{Candidate, Evaluation, evaluate_safely};
use wsm_core::recording::{EvaluateError, evaluate_and_record};

use crate::args::{f64_rows, f64_vector, fixed_rows_out, i64_vector, rows_out, value_error};
use crate::scenario::{N_PARAMS, PyScenario};

/// Outcome class of one evaluation, as in a campaign's archive: `suitable` (C_perf met,
/// completed), `inaccurate` (completed without C_perf), `terminated` (ended early or
/// failed).
pub(crate) fn status(
    feasible: bool,
    termination: Option<&str>,
    error: Option<&str>,
) -> &'static str {
    if feasible {
        "suitable"
    } else if termination.is_none() && error.is_none() {
        "inaccurate"
    } else {
        "terminated"
    }
}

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

/// One evaluation of the activity for a worker of `height` [m] and `bmi` [kg/m²] (the
/// scenario's sex) with the controller parameters of `genome` (10 values in [0, 1],
/// clipped). Returns a dict of costs, termination, diagnostics and, with `series`, the
/// time series as numpy arrays; `record` writes an MCAP recording (implies `series`).
#[pyfunction]
#[pyo3(signature = (scenario, height, bmi, genome, series = true, record = None))]
pub(crate) fn evaluate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    height: f64,
    bmi: f64,
    genome: &Bound<'py, PyAny>,
    series: bool,
    record: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario.scenario();
    let morph = dhm::Morphology::new(height, bmi, s.population.sex)
        .map_err(|e| value_error(e.to_string()))?;
    let genome = f64_vector(genome, Some(N_PARAMS), "genome", false)?;
    let params = params_from_genome(s, &genome);
    let want_series = series || record.is_some();
    let o = py
        .detach(|| evaluate_and_record(s, &morph, &params, want_series, record.as_deref()))
        .map_err(|e| match e {
            EvaluateError::Invalid(m) => value_error(m),
            e @ EvaluateError::Recording { .. } => PyOSError::new_err(e.to_string()),
        })?;
    let c = &o.costs;
    let feasible = c.c_perf && o.ended.is_none();
    let termination = o.ended.as_ref().map(|e| e.reason.as_str());
    let d = PyDict::new(py);
    d.set_item("status", status(feasible, termination, None))?;
    d.set_item("feasible", feasible)?;
    d.set_item("c_perf", c.c_perf)?;
    d.set_item("f_suit", c.f_suit)?;
    d.set_item("f_perf", c.f_perf)?;
    d.set_item("f_ergo", c.f_ergo)?;
    d.set_item("eps_p", c.eps_p)?;
    d.set_item("eps_r", c.eps_r)?;
    d.set_item("termination", termination)?;
    d.set_item("termination_time", o.ended.as_ref().map(|e| e.time))?;
    d.set_item(
        "termination_detail",
        o.ended.as_ref().map(|e| e.detail.clone()),
    )?;
    d.set_item("simulated", o.simulated)?;
    d.set_item("steps", o.steps)?;
    d.set_item("foot_slide", o.foot_slide)?;
    d.set_item("foot_tilt_deg", o.foot_tilt_deg)?;
    d.set_item("max_torque_ratio", o.max_torque_ratio)?;
    let timing = PyDict::new(py);
    timing.set_item("controller", o.timing.controller)?;
    timing.set_item("physics", o.timing.physics)?;
    timing.set_item("other", o.timing.other)?;
    d.set_item("timing", timing)?;
    d.set_item("genome", PyArray1::from_slice(py, &genome))?;
    d.set_item(
        "parameters",
        PyArray1::from_slice(py, &s.search.to_physical(&genome)),
    )?;
    d.set_item("recorded", record.as_ref().map(|p| p.display().to_string()))?;
    if let Some(ts) = o.series.as_ref().filter(|_| series) {
        let sd = PyDict::new(py);
        sd.set_item("t", PyArray1::from_slice(py, &ts.t))?;
        sd.set_item("q", rows_out(py, &ts.q, 7 + ts.dof_names.len())?)?;
        sd.set_item("tau", rows_out(py, &ts.tau, ts.dof_names.len())?)?;
        sd.set_item(
            "tau_normalised",
            rows_out(py, &ts.tau_normalised, ts.dof_names.len())?,
        )?;
        sd.set_item(
            "joint_effort",
            rows_out(py, &ts.joint_effort, ts.joint_names.len())?,
        )?;
        sd.set_item("lumbar", fixed_rows_out(py, &ts.lumbar))?;
        sd.set_item("com", fixed_rows_out(py, &ts.com))?;
        sd.set_item("back_flexion", PyArray1::from_slice(py, &ts.back_flexion))?;
        sd.set_item("com_margin", PyArray1::from_slice(py, &ts.com_margin))?;
        sd.set_item(
            "tracking_error",
            PyArray1::from_slice(py, &ts.tracking_error),
        )?;
        sd.set_item("dof_names", &ts.dof_names)?;
        sd.set_item("joint_names", &ts.joint_names)?;
        sd.set_item("body_names", &ts.body_names)?;
        d.set_item("series", sd)?;
    } else {
        d.set_item("series", py.None())?;
    }
    Ok(d)
}

/// Checked candidates of `genomes` (n, 10) and `tasks` (n,) for `scenario`.
pub(crate) fn candidates(
    scenario: &PyScenario,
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
    let n_tasks = scenario.evaluator().morphologies().len();
    g.into_iter()
        .zip(t)
        .enumerate()
        .map(|(i, (genome, task))| {
            if task < 0 || task as u64 >= n_tasks as u64 {
                return Err(value_error(format!(
                    "tasks[{i}] = {task} is out of range: the scenario has {n_tasks} morphologies (0..{n_tasks})"
                )));
            }
            Ok(Candidate {
                genome,
                task: task as usize,
            })
        })
        .collect()
}

/// The evaluations of a batch as a dict of arrays (what `Optimizer.tell` takes back).
pub(crate) fn evaluations_out<'py>(
    py: Python<'py>,
    results: &[Evaluation<EvalMeta>],
) -> PyResult<Bound<'py, PyDict>> {
    let inf = |x: Option<f64>| x.unwrap_or(f64::INFINITY);
    let d = PyDict::new(py);
    let col =
        |f: &dyn Fn(&Evaluation<EvalMeta>) -> f64| -> Vec<f64> { results.iter().map(f).collect() };
    d.set_item("f_suit", PyArray1::from_vec(py, col(&|e| e.cost)))?;
    d.set_item(
        "feasible",
        PyArray1::from_vec(
            py,
            results.iter().map(|e| e.feasible).collect::<Vec<bool>>(),
        ),
    )?;
    d.set_item(
        "status",
        results
            .iter()
            .map(|e| {
                status(
                    e.feasible,
                    e.meta.termination.as_deref(),
                    e.error.as_deref(),
                )
            })
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "f_perf",
        PyArray1::from_vec(py, col(&|e| inf(e.meta.f_perf))),
    )?;
    d.set_item("f_ergo", PyArray1::from_vec(py, col(&|e| e.meta.f_ergo)))?;
    d.set_item("eps_p", PyArray1::from_vec(py, col(&|e| inf(e.meta.eps_p))))?;
    d.set_item("eps_r", PyArray1::from_vec(py, col(&|e| inf(e.meta.eps_r))))?;
    d.set_item(
        "simulated",
        PyArray1::from_vec(py, col(&|e| e.meta.simulated)),
    )?;
    d.set_item(
        "termination",
        results
            .iter()
            .map(|e| e.meta.termination.clone())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "error",
        results.iter().map(|e| e.error.clone()).collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// Evaluates `genomes[i]` (10 values; clipped to [0, 1]) on morphology `tasks[i]` of the
/// scenario's grid for every i, in parallel on `threads` threads (None: all cores) with
/// the GIL released. Exactly what a campaign does with a batch: panics and non-finite
/// costs become failed evaluations (cost = the largest float, `error` set).
#[pyfunction]
#[pyo3(signature = (scenario, genomes, tasks, threads = None))]
pub(crate) fn evaluate_batch<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    genomes: &Bound<'py, PyAny>,
    tasks: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let batch = candidates(scenario, genomes, tasks)?;
    let pool = pool(threads)?;
    let ev = scenario.evaluator();
    let results = py.detach(|| {
        pool.install(|| {
            batch
                .par_iter()
                .map(|c| evaluate_safely(ev, c))
                .collect::<Vec<_>>()
        })
    });
    evaluations_out(py, &results)
}
