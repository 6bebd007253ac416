//! `run_campaign` (the `wsm campaign` driver, with or without a run directory), the
//! [`PyCampaign`] it returns (archive, log, progress curve; saved and loaded as a run
//! directory by wsm-core) and its [`Archive`]. The algorithm of a campaign is resolved
//! here once for `run_campaign` and the ask/tell `Optimizer`.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyAttributeError, PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyMapping, PyString};
use wsm_core::campaign::{Campaign, CampaignConfig, RunRecord};
use wsm_core::mtme::{AlgorithmConfig, CampaignOptions, LogRow};
use wsm_core::outputs::{LOG_COLUMNS, OutputError, status_counts};
use wsm_core::progress::{BatchClock, Progress, Reporter};
use wsm_core::results::{CampaignResults, EvaluationRecord, MorphologyResult, Status, Value};
use wsm_core::scenario::{Scenario, Search};

use crate::args::{column, count, fixed_rows_out, object_array, rows_out, str_array, value_error};
use crate::convert::py_to_toml;
use crate::errors::{CampaignError, RunDirectoryError, core_error};
use crate::scenario::{N_PARAMS, PyScenario};

/// The algorithm of a campaign of `scenario`: `algorithm` is a name, a mapping of settings
/// with an `"algorithm"` key, or `None` for the scenario's `[campaign]` algorithm;
/// `settings` are added to it.
pub(crate) fn algorithm_config(
    scenario: &Scenario,
    algorithm: Option<&Bound<'_, PyAny>>,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<AlgorithmConfig> {
    let names = wsm_core::mtme::ALGORITHM_NAMES.join(", ");
    let mut table = toml::Table::new();
    match algorithm.filter(|a| !a.is_none()) {
        None => {
            table.insert(
                "algorithm".into(),
                scenario.campaign.algorithm.clone().into(),
            );
        }
        Some(a) if a.is_instance_of::<PyString>() => {
            table.insert("algorithm".into(), a.extract::<String>()?.into());
        }
        Some(a) if a.cast::<PyMapping>().is_ok() => {
            if let toml::Value::Table(t) = py_to_toml(a, "algorithm")? {
                table = t;
            }
        }
        Some(a) => {
            return Err(value_error(format!(
                "algorithm must be a name ({names}) or a dict of settings, got {a}"
            )));
        }
    }
    if let Some(s) = settings
        && let toml::Value::Table(t) = py_to_toml(s, "")?
    {
        table.extend(t);
    }
    if table.len() == 1
        && let Some(toml::Value::String(name)) = table.get("algorithm")
    {
        return AlgorithmConfig::named(name).map_err(|e| value_error(e.to_string()));
    }
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| {
            value_error(format!(
                "invalid algorithm settings: {} (algorithms: {names})",
                e.message()
            ))
        })
}

/// What a campaign runs: the scenario's `[campaign]` defaults overridden by the
/// arguments given (`evaluations` must be at least 1, `threads` None or at least 1).
pub(crate) fn campaign_config(
    scenario: &Scenario,
    algorithm: Option<&Bound<'_, PyAny>>,
    settings: Option<&Bound<'_, PyDict>>,
    evaluations: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
) -> PyResult<CampaignConfig> {
    let mut c = CampaignConfig::from_scenario(scenario);
    c.algorithm = algorithm_config(scenario, algorithm, settings)?;
    c.evaluations = count(evaluations, "evaluations")?.unwrap_or(c.evaluations);
    c.seed = count(seed, "seed")?.unwrap_or(c.seed);
    if c.evaluations == 0 {
        return Err(CampaignError::new_err("evaluations must be at least 1"));
    }
    Ok(c)
}

/// Runs a campaign (see `wsm.run_campaign`). With `out_dir`, exactly `wsm campaign`:
/// the run directory with its checkpoint, archive, log, figures and recordings; Ctrl-C
/// stops it after the batch in progress, with its checkpoint, and raises
/// `KeyboardInterrupt`. Without, the same campaign in memory (no file written); Ctrl-C
/// stops it at the next batch.
#[pyfunction]
#[pyo3(signature = (scenario, algorithm = None, evaluations = None, seed = None, out_dir = None, threads = None, progress = true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_campaign(
    py: Python<'_>,
    scenario: &PyScenario,
    algorithm: Option<&Bound<'_, PyAny>>,
    evaluations: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    out_dir: Option<PathBuf>,
    threads: Option<usize>,
    progress: bool,
) -> PyResult<PyCampaign> {
    if threads == Some(0) {
        return Err(value_error(
            "threads must be at least 1 (or None for all cores)",
        ));
    }
    let s = scenario.scenario();
    let mut config = campaign_config(s, algorithm, None, evaluations, seed)?;
    config.threads = threads.unwrap_or(0);
    config.progress = Reporter::new(StderrProgress::new(progress));
    match out_dir {
        Some(dir) => campaign_in_dir(py, s, config, &dir),
        None => campaign_in_memory(py, s, &config),
    }
}

/// [`run_campaign`] with a run directory `dir`: exactly `wsm campaign`.
fn campaign_in_dir(
    py: Python<'_>,
    s: &Scenario,
    mut config: CampaignConfig,
    dir: &Path,
) -> PyResult<PyCampaign> {
    // resolved_scenario.toml (which --resume reads) stores the algorithm's name only.
    let name = config.algorithm.name();
    if config.algorithm != AlgorithmConfig::named(name).map_err(|e| value_error(e.to_string()))? {
        return Err(value_error(
            "a run directory (out_dir) needs an algorithm name with its default settings; \
             run custom settings without out_dir, then Campaign.save(dir)",
        ));
    }
    // Ctrl-C (Python's signal check, asked after every batch) stops the campaign
    // after that batch with its checkpoint; `wsm campaign --resume` continues it.
    config.stop =
        wsm_core::campaign::StopRequest::new(|| Python::attach(|py| check_interrupt(py).is_err()));
    let stop = config.stop.clone();
    let c = py.detach(|| {
        let c = wsm_core::campaign::run(s.clone(), &config, dir)?;
        if !stop.fired() {
            for f in wsm_core::campaign::write_outputs(&c, dir).failures {
                config.progress.warning(&format!("output skipped: {f}"));
            }
        }
        Ok::<_, wsm_core::Error>(c)
    });
    let c = c.map_err(core_error)?;
    if let Some(message) = stop.interruption(&c, dir, "wsm campaign --resume") {
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(message));
    }
    Ok(PyCampaign::of(&c, c.wall_time))
}

/// [`run_campaign`] without a run directory: no file written; Ctrl-C stops it at the
/// next batch and raises `KeyboardInterrupt`.
fn campaign_in_memory(
    py: Python<'_>,
    s: &Scenario,
    config: &CampaignConfig,
) -> PyResult<PyCampaign> {
    let start = Instant::now();
    let Campaign {
        evaluator,
        state,
        statics,
        ..
    } = wsm_core::campaign::new_campaign(s, config).map_err(core_error)?;
    let options = CampaignOptions {
        threads: config.threads,
        ..CampaignOptions::default()
    };
    let progress = &config.progress;
    progress.start(state.budget, 0);
    let mut interrupted: Option<PyErr> = None;
    let result = py.detach(|| {
        wsm_core::mtme::continue_campaign(state, &evaluator, &options, |row: &LogRow| {
            progress.batch(row);
            match Python::attach(check_interrupt) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    interrupted = Some(e);
                    ControlFlow::Break(())
                }
            }
        })
    });
    progress.finish();
    if let Some(e) = interrupted {
        return Err(e);
    }
    let state = result.map_err(|e| core_error(e.into()))?;
    let c = Campaign {
        wall_time: start.elapsed().as_secs_f64(),
        ..Campaign::new(evaluator, state, statics)
    };
    Ok(PyCampaign::of(&c, c.wall_time))
}

/// A Ctrl-C whose `KeyboardInterrupt` was raised inside a progress write
/// ([`StderrProgress::write`]) and has not been acted on yet.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Python's signal check (Ctrl-C), including an interrupt caught by a progress write.
fn check_interrupt(py: Python<'_>) -> PyResult<()> {
    py.check_signals()?;
    if INTERRUPTED.swap(false, Ordering::SeqCst) {
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "interrupted",
        ));
    }
    Ok(())
}

/// A campaign's progress on Python's `sys.stderr` (so that a notebook shows it): one line
/// per batch ([`BatchClock::line`]) when `lines`, and the warnings in any case.
pub(crate) struct StderrProgress {
    lines: bool,
    clock: Mutex<Option<BatchClock>>,
}

impl StderrProgress {
    pub(crate) fn new(lines: bool) -> Self {
        StderrProgress {
            lines,
            clock: Mutex::new(None),
        }
    }

    /// Writes `line` to `sys.stderr` (a failure to write is ignored: it must not stop
    /// the campaign). Running Python code runs a pending Ctrl-C handler: its
    /// `KeyboardInterrupt` is kept for [`check_interrupt`], not lost with the write.
    /// Writes `warning: message` to `sys.stderr`.
    pub(crate) fn warn(message: &str) {
        Self::write(&format!("warning: {message}"));
    }

    fn write(line: &str) {
        Python::attach(|py| {
            let written = py.import("sys").and_then(|sys| {
                let err = sys.getattr("stderr")?;
                err.call_method1("write", (format!("{line}\n"),))?;
                err.call_method0("flush")
            });
            if let Err(e) = written
                && e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py)
            {
                INTERRUPTED.store(true, Ordering::SeqCst);
            }
        });
    }
}

impl Progress for StderrProgress {
    fn start(&self, budget: u64, done: u64) {
        *self.clock.lock().expect("the clock's lock") = Some(BatchClock::start(budget, done));
    }

    fn batch(&self, row: &LogRow) {
        let clock = *self.clock.lock().expect("the clock's lock");
        if let Some(clock) = clock.filter(|_| self.lines) {
            Self::write(&clock.line(row));
        }
    }

    fn warning(&self, message: &str) {
        Self::write(&format!("warning: {message}"));
    }
}

/// Each task's elite genome (`None`: no elite) of a campaign's archive.
pub(crate) fn elite_genomes(c: &Campaign) -> Vec<Option<Vec<f64>>> {
    wsm_core::mtme::Optimizer::archive(&c.state.optimizer)
        .elites()
        .iter()
        .map(|e| e.as_ref().map(|e| e.genome.clone()))
        .collect()
}

/// A finished (or partial) campaign: its `archive`, per-batch `log`, progress `curve`,
/// and the resolved `scenario` when known.
///
/// Returned by `wsm.run_campaign`, `wsm.distributed.run_campaign` and
/// `Optimizer.campaign()`; `save(dir)` writes a run directory (`archive.json`,
/// `archive.csv`, `log.csv`, figures, `resolved_scenario.toml`) and `Campaign.load(dir)`
/// reads one written by `save` or by `wsm campaign`.
#[pyclass(name = "Campaign", module = "wsm", frozen)]
pub struct PyCampaign {
    results: CampaignResults,
    log: Vec<LogRow>,
    /// Each task's elite genome, exactly as evaluated, when known (a campaign of this
    /// process, or a run directory's checkpoint).
    genomes: Option<Vec<Option<Vec<f64>>>>,
    scenario_toml: Option<String>,
    wall_time: Option<f64>,
    evaluations: u64,
    budget: Option<u64>,
    finished: Option<bool>,
}

impl PyCampaign {
    /// The data of a campaign run in this process.
    pub(crate) fn of(c: &Campaign, wall_time: f64) -> Self {
        PyCampaign {
            results: wsm_core::campaign::results(c),
            log: c.state.log.clone(),
            genomes: Some(elite_genomes(c)),
            scenario_toml: Some(c.evaluator.scenario().to_toml_string()),
            wall_time: Some(wall_time),
            evaluations: wsm_core::mtme::Optimizer::evaluations(&c.state.optimizer),
            budget: Some(c.state.budget),
            finished: Some(c.state.finished),
        }
    }

    fn read(r: RunRecord) -> Self {
        let evaluations = r.checkpoint.as_ref().map(|c| c.evaluations).or_else(|| {
            let curve = r.results.curve.last().map(|c| c.evaluations);
            curve.or_else(|| r.log.last().map(|l| l.evaluations))
        });
        PyCampaign {
            genomes: r.checkpoint.as_ref().map(|c| c.genomes.clone()),
            budget: r.checkpoint.as_ref().map(|c| c.budget),
            finished: r.checkpoint.as_ref().map(|c| c.finished),
            evaluations: evaluations.unwrap_or(0),
            results: r.results,
            log: r.log,
            scenario_toml: r.scenario_toml,
            wall_time: None,
        }
    }
}

/// An error of [`wsm_core::campaign::read_run_dir`] on `dir` as a Python exception
/// (`FileNotFoundError` for a missing file; a JSON error is `archive.json`'s, the only JSON
/// file it parses itself, and is named so).
fn read_error(dir: &std::path::Path, e: OutputError) -> PyErr {
    match &e {
        OutputError::Json(_) => {
            RunDirectoryError::new_err(format!("{}: {e}", dir.join("archive.json").display()))
        }
        OutputError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        OutputError::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => RunDirectoryError::new_err(e.to_string()),
    }
}

/// The per-batch log as a dict of numpy arrays keyed by [`LOG_COLUMNS`] (the columns of
/// `log.csv`): counts as int64, the others float64 (`None` as NaN).
pub(crate) fn log_dict<'py>(py: Python<'py>, log: &[LogRow]) -> PyResult<Bound<'py, PyDict>> {
    enum Col {
        Count(fn(&LogRow) -> usize),
        Value(fn(&LogRow) -> Option<f64>),
    }
    use Col::{Count, Value};
    // In LOG_COLUMNS order.
    let cols: [Col; LOG_COLUMNS.len()] = [
        Count(|r| r.batch as usize),
        Count(|r| r.evaluations as usize),
        Count(|r| r.batch_evaluations),
        Count(|r| r.improvements),
        Count(|r| r.errors),
        Value(|r| r.t_size.map(|t| t as f64)),
        Count(|r| r.stats.filled),
        Value(|r| Some(r.stats.fill_ratio)),
        Value(|r| Some(r.stats.fail_rate)),
        Value(|r| r.stats.mean_cost),
        Value(|r| r.stats.median_cost),
        Value(|r| r.stats.p5_cost),
        Value(|r| r.stats.p95_cost),
    ];
    let d = PyDict::new(py);
    for (name, col) in LOG_COLUMNS.iter().zip(cols) {
        match col {
            Count(f) => d.set_item(name, column(py, log, |r| f(r) as i64))?,
            Value(f) => d.set_item(name, column(py, log, |r| f(r).unwrap_or(f64::NAN)))?,
        }
    }
    Ok(d)
}

/// The attributes of a campaign that are its archive's.
const CAMPAIGN_FROM_ARCHIVE: [&str; 3] = ["heights", "bmis", "parameter_names"];

#[pymethods]
impl PyCampaign {
    /// Reads a run directory (or its `archive.json`) written by `wsm campaign` or `save`:
    /// `archive.json`, plus `log.csv`, `resolved_scenario.toml` and `checkpoint.json`
    /// (exact genomes, budget) when present. Raises `FileNotFoundError` without an
    /// `archive.json`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let dir = if path.is_dir() {
            path
        } else {
            path.parent().map_or_else(PathBuf::new, PathBuf::from)
        };
        let record = py
            .detach(|| wsm_core::campaign::read_run_dir(&dir))
            .map_err(|e| read_error(&dir, e))?;
        Ok(Self::read(record))
    }

    /// Writes the run directory `directory` (created): `archive.json`, `archive.csv`,
    /// `log.csv`, `suitability_map.png`/`.svg`, `fail_rate.png`, `parameter_maps.png`
    /// (the figures of `wsm campaign`) and `resolved_scenario.toml` when the scenario is
    /// known. No checkpoint and no MCAP recordings (record a behaviour with
    /// `wsm.evaluate`). Returns the paths written; `OSError` if any file could not be.
    fn save(&self, py: Python<'_>, directory: PathBuf) -> PyResult<Vec<PathBuf>> {
        let (files, failures) = py.detach(|| {
            std::fs::create_dir_all(&directory)
                .map_err(|e| PyOSError::new_err(format!("{}: {e}", directory.display())))?;
            Ok::<_, PyErr>(wsm_core::campaign::write_run_outputs(
                &self.results,
                &self.log,
                self.scenario_toml.as_deref(),
                &directory,
            ))
        })?;
        if !failures.is_empty() {
            return Err(PyOSError::new_err(failures.join("; ")));
        }
        Ok(files)
    }

    /// The best behaviour of each morphology (see `Archive`).
    #[getter]
    fn archive(&self) -> Archive {
        Archive::new(self.results.clone(), self.genomes.as_deref())
    }

    /// One entry per batch (the columns of `log.csv`): `batch`, `evaluations` (so far),
    /// `batch_evaluations`, `improvements`, `errors`, `t_size` (MTME tournament size, NaN
    /// otherwise), `filled`, `fill_ratio`, `fail_rate`, `mean_cost`, `median_cost`,
    /// `p5_cost`, `p95_cost` (NaN when empty). `pandas.DataFrame(campaign.log)` makes a
    /// table of it.
    #[getter]
    fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        log_dict(py, &self.log)
    }

    /// Progress curve, one point per batch: `evaluations`, `fail_rate`, `mean_f_suit`
    /// (stored in `archive.json`, so also known for loaded runs).
    #[getter]
    fn curve<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.results.curve;
        let d = PyDict::new(py);
        d.set_item("evaluations", column(py, c, |p| p.evaluations as i64))?;
        d.set_item("fail_rate", column(py, c, |p| p.fail_rate))?;
        d.set_item("mean_f_suit", column(py, c, |p| p.mean_f_suit))?;
        Ok(d)
    }

    /// Final fail rate: fraction of morphologies without a suitable behaviour.
    fn fail_rate(&self) -> f64 {
        fail_rate(&self.results)
    }

    /// Scenario name.
    #[getter]
    fn scenario_name(&self) -> String {
        self.results.scenario.clone()
    }

    /// Algorithm name.
    #[getter]
    fn algorithm(&self) -> String {
        self.results.algorithm.clone()
    }

    /// The archive's `heights`, `bmis` and `parameter_names` (the grid and the parameters
    /// of the campaign).
    fn __getattr__<'py>(slf: &Bound<'py, Self>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        if !CAMPAIGN_FROM_ARCHIVE.contains(&name) {
            return Err(PyAttributeError::new_err(format!(
                "'Campaign' object has no attribute '{name}'"
            )));
        }
        slf.getattr("archive")?.getattr(name)
    }

    fn __dir__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let names = slf.py_super()?.call_method0("__dir__")?;
        names.call_method1("extend", (CAMPAIGN_FROM_ARCHIVE,))?;
        Ok(names)
    }

    /// Physical search ranges of the parameters, shape (10, 2).
    #[getter]
    fn parameter_bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        fixed_rows_out(py, &self.results.parameter_ranges)
    }

    /// The resolved scenario (`[campaign]` set to the run's algorithm, budget and seed),
    /// or `None` for a run directory without `resolved_scenario.toml`.
    #[getter]
    fn scenario(&self) -> PyResult<Option<PyScenario>> {
        let origin = wsm_core::campaign::RESOLVED_SCENARIO;
        self.scenario_toml
            .as_deref()
            .map(|t| {
                Scenario::from_written_toml_str(t, origin)
                    .map(|s| PyScenario::new(s, origin))
                    .map_err(crate::scenario::scenario_error)
            })
            .transpose()
    }

    /// Evaluations done.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Evaluation budget (`None` for a loaded run without checkpoint).
    #[getter]
    fn budget(&self) -> Option<u64> {
        self.budget
    }

    /// Whether the budget was spent (`None` for a loaded run without checkpoint).
    #[getter]
    fn finished(&self) -> Option<bool> {
        self.finished
    }

    /// Wall time of the run [s] (`None` for a loaded run).
    #[getter]
    fn wall_time(&self) -> Option<f64> {
        self.wall_time
    }

    fn __repr__(&self) -> String {
        format!(
            "Campaign(scenario={:?}, algorithm={:?}, morphologies={}, evaluations={}, \
             fail_rate={:.3})",
            self.results.scenario,
            self.results.algorithm,
            self.results.morphologies.len(),
            self.evaluations,
            self.fail_rate()
        )
    }
}

/// Fraction of morphologies without a suitable behaviour (1 for an empty grid).
fn fail_rate(results: &CampaignResults) -> f64 {
    let c = status_counts(results);
    match c.total() {
        0 => 1.0,
        n => (n - c.suitable) as f64 / n as f64,
    }
}

/// The search space of an archive's parameter names and ranges.
fn search_of(results: &CampaignResults) -> Option<Search> {
    let table: toml::Table = results
        .parameter_names
        .iter()
        .zip(&results.parameter_ranges)
        .map(|(n, r)| (n.clone(), toml::Value::from(r.to_vec())))
        .collect();
    toml::Value::Table(table).try_into().ok()
}

/// A number column of an archive: its attribute name and value.
type FloatColumn = (&'static str, fn(&MorphologyResult) -> f64);

/// The number columns of an archive besides the record's, by attribute name.
const FLOAT_COLUMNS: [FloatColumn; 4] = [
    ("height", |m| m.height_m),
    ("bmi", |m| m.bmi),
    ("weight", |m| m.weight.unwrap_or(f64::NAN)),
    ("f_suit", |m| m.f_suit),
];

/// The number columns of the evaluation record ([`EvaluationRecord::COLUMNS`]).
fn record_number_columns() -> Vec<&'static str> {
    EvaluationRecord::default()
        .values()
        .into_iter()
        .filter(|(_, v)| matches!(v, Value::Number(_)))
        .map(|(n, _)| n)
        .collect()
}

/// The best behaviour found for each morphology of the grid (heights outer, BMIs
/// inner), as numpy arrays of length `n` (the number of morphologies):
///
/// * `height` [m], `bmi` [kg/m²], `sex` (`"male"`/`"female"`), `weight` (the share of
///   the workforce the morphology stands for; NaN without a reference population);
/// * `status`: `"suitable"` (M_p+: C_perf met), `"inaccurate"` (completed without
///   C_perf), `"terminated"` (every behaviour tried ended early) or `"not_evaluated"`;
/// * `f_suit` of the elite (NaN when not evaluated), and every number of its evaluation
///   record (`wsm_core::results::EvaluationRecord`): `f_perf`, `f_ergo`, `eps_p` [m],
///   `eps_r` [deg], `simulated` [s], `belt_contact_time` [s], `belt_peak_force` [N],
///   `reba_peak`, `reba_mean`, `reba_continuous_peak`, `reba_continuous_mean` (NaN when
///   not evaluated or not measured);
/// * `termination`: object array of the early-termination reason or `None`;
/// * `label`, `why`: why a morphology is not suitable (`"proven_unable"`, `"open"`,
///   `"unable_in_motion"`) and a sentence saying it, `None` when suitable;
/// * `parameters`: shape (n, 10), the elite's controller parameters in physical units
///   (`parameter_names`);
/// * `found_at`: 1-based evaluation index at which the elite was found (0: none);
/// * `settled_at`: evaluations after which the verdict was final (the first suitable
///   evaluation; 0: proven unable before the search), NaN while it can still change;
/// * `genomes`: shape (n, 10), the normalised genomes (exact — `exact_genomes` — for a
///   campaign of this process or a run directory with its checkpoint; otherwise
///   computed from `parameters`).
#[pyclass(name = "Archive", module = "wsm", frozen)]
pub struct Archive {
    results: CampaignResults,
    genomes: Vec<Vec<f64>>,
    exact: bool,
}

impl Archive {
    pub(crate) fn new(results: CampaignResults, exact: Option<&[Option<Vec<f64>>]>) -> Self {
        let nan = || vec![f64::NAN; N_PARAMS];
        let genomes = match (exact, search_of(&results)) {
            (Some(g), _) => g.iter().map(|e| e.clone().unwrap_or_else(nan)).collect(),
            (None, Some(search)) => results
                .morphologies
                .iter()
                .map(
                    |m| match <[f64; N_PARAMS]>::try_from(m.parameters.as_slice()) {
                        Ok(p) => search.to_genome(&p).to_vec(),
                        Err(_) => nan(),
                    },
                )
                .collect(),
            (None, None) => results.morphologies.iter().map(|_| nan()).collect(),
        };
        Archive {
            exact: exact.is_some(),
            results,
            genomes,
        }
    }
}

#[pymethods]
impl Archive {
    fn __len__(&self) -> usize {
        self.results.morphologies.len()
    }

    /// The number columns (`height`, `bmi`, `f_suit`, … `reba_continuous_mean`; see the class
    /// docs).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if let Some((_, f)) = FLOAT_COLUMNS.iter().find(|(n, _)| *n == name) {
            return Ok(column(py, &self.results.morphologies, f));
        }
        if !record_number_columns().contains(&name) {
            return Err(PyAttributeError::new_err(format!(
                "'Archive' object has no attribute '{name}'"
            )));
        }
        let measure =
            |m: &MorphologyResult| match m.record.values().into_iter().find(|(n, _)| *n == name) {
                Some((_, Value::Number(x))) => x.unwrap_or(f64::NAN),
                _ => f64::NAN,
            };
        Ok(column(py, &self.results.morphologies, measure))
    }

    fn __dir__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let names = slf.py_super()?.call_method0("__dir__")?;
        let mut columns: Vec<&str> = FLOAT_COLUMNS.iter().map(|(n, _)| *n).collect();
        columns.extend(record_number_columns());
        names.call_method1("extend", (columns,))?;
        Ok(names)
    }

    /// Sex of each morphology (`"male"` or `"female"`; men first in a campaign of both).
    #[getter]
    fn sex<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s: Vec<&str> = self
            .results
            .morphologies
            .iter()
            .map(|m| wsm_core::outputs::sex_name(m.sex))
            .collect();
        str_array(py, &s)
    }

    /// The share of the workforce that can do the job (in M_p+), from the weights:
    /// `{"overall": …, "male": …, "female": …}` (a sex's entry: the share of that sex; only
    /// the sexes of the campaign), or `None` without a reference population.
    #[getter]
    fn share(&self) -> Option<std::collections::BTreeMap<String, f64>> {
        let s = self.results.share()?;
        let mut out = std::collections::BTreeMap::new();
        out.insert("overall".to_string(), s.overall);
        for (sex, can, _) in s.by_sex {
            out.insert(wsm_core::outputs::sex_name(sex).to_string(), can);
        }
        Some(out)
    }

    /// Outcome class of each morphology's elite.
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s: Vec<&str> = self
            .results
            .morphologies
            .iter()
            .map(|m| m.status.as_str())
            .collect();
        str_array(py, &s)
    }

    /// Mask of the morphologies in M_p+ (C_perf met).
    #[getter]
    fn suitable<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        column(py, &self.results.morphologies, |m| {
            m.status == Status::Suitable
        })
    }

    /// Early-termination reason of the elites (object array of str or None).
    #[getter]
    fn termination<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t: Vec<Option<&str>> = self
            .results
            .morphologies
            .iter()
            .map(|m| m.record.termination.as_deref())
            .collect();
        object_array(py, &t)
    }

    /// Why each morphology is not suitable (object array): `"proven_unable"`, `"open"` or
    /// `"unable_in_motion"`, `None` when suitable (`wsm_core::labels`).
    #[getter]
    fn label<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t: Vec<Option<&str>> = (self.results.morphologies.iter())
            .map(|m| m.label.map(|l| l.as_str()))
            .collect();
        object_array(py, &t)
    }

    /// The label in words, one sentence per morphology that is not suitable (object
    /// array, `None` when suitable).
    #[getter]
    fn why<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t: Vec<Option<&str>> = (self.results.morphologies.iter())
            .map(|m| m.why.as_deref())
            .collect();
        object_array(py, &t)
    }

    /// The elites' parameters in physical units, shape (n, 10).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self
            .results
            .morphologies
            .iter()
            .map(|m| m.parameters.clone())
            .collect();
        rows_out(py, &rows, self.results.parameter_names.len())
    }

    /// 1-based evaluation index at which each elite was found (0: none).
    #[getter]
    fn found_at<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        column(py, &self.results.morphologies, |m| m.found_at as i64)
    }

    /// Evaluations after which each verdict was final: the 1-based index of the first
    /// suitable evaluation, 0 for a cell proven unable before the search, NaN while the
    /// verdict can still change.
    #[getter]
    fn settled_at<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, &self.results.morphologies, |m| {
            m.settled_at.map_or(f64::NAN, |n| n as f64)
        })
    }

    /// The elites' normalised genomes, shape (n, 10) (NaN rows: no elite).
    #[getter]
    fn genomes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows_out(py, &self.genomes, N_PARAMS)
    }

    /// Whether `genomes` are exactly those evaluated (not computed from `parameters`).
    #[getter]
    fn exact_genomes(&self) -> bool {
        self.exact
    }

    /// Names of the optimised parameters (columns of `parameters`).
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.results.parameter_names.clone()
    }

    /// Grid statures [m] (map rows).
    #[getter]
    fn heights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.results.heights)
    }

    /// Grid BMIs [kg/m²] (map columns).
    #[getter]
    fn bmis<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.results.bmis)
    }

    /// Fraction of morphologies without a suitable behaviour (missing or not meeting
    /// C_perf).
    fn fail_rate(&self) -> f64 {
        fail_rate(&self.results)
    }

    /// Per-morphology `values` (length n, or a field name such as `"f_ergo"`) reshaped to
    /// the map's grid, shape `(len(heights), len(bmis), ...)`; for a campaign of both
    /// sexes `(2, len(heights), len(bmis), ...)`, men first (each sex has its own
    /// heights and BMIs with percentile axes: see `Scenario.grid`).
    fn grid<'py>(
        slf: &Bound<'py, Self>,
        values: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let v = match values.extract::<String>() {
            Ok(name) => slf.getattr(name.as_str())?,
            Err(_) => py.import("numpy")?.call_method1("asarray", (values,))?,
        };
        let this = slf.get();
        let shape: Vec<usize> = v.getattr("shape")?.extract()?;
        let grids = this.results.grid_list();
        let mut grid = if grids.len() > 1 {
            vec![grids.len()]
        } else {
            vec![]
        };
        grid.extend([this.results.heights.len(), this.results.bmis.len()]);
        grid.extend(shape.iter().skip(1));
        v.call_method1("reshape", (grid,))
    }

    /// The archive as a `pandas.DataFrame`: one row per morphology, one column per field
    /// and per parameter (physical units).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let cols = PyDict::new(py);
        // Every per-morphology column, then one column per parameter.
        let mut fields = vec!["height", "bmi", "status", "f_suit"];
        fields.extend(EvaluationRecord::COLUMNS);
        fields.extend(["found_at", "settled_at", "label", "why"]);
        for name in fields {
            cols.set_item(name, slf.getattr(name)?)?;
        }
        let this = slf.get();
        for (k, name) in this.results.parameter_names.iter().enumerate() {
            cols.set_item(
                name,
                column(py, &this.results.morphologies, |m| m.parameters[k]),
            )?;
        }
        py.import("pandas")?.getattr("DataFrame")?.call1((cols,))
    }

    fn __repr__(&self) -> String {
        let c = status_counts(&self.results);
        format!(
            "Archive(morphologies={}, suitable={}, inaccurate={}, terminated={}, \
             not_evaluated={})",
            c.total(),
            c.suitable,
            c.inaccurate,
            c.terminated,
            c.not_evaluated
        )
    }
}
