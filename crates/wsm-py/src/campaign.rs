//! `run_campaign` (the `wsm campaign` driver, with or without a run directory) and
//! `CampaignData` (a finished campaign: archive, log, progress curve; saved and loaded as
//! a run directory).

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wsm_core::campaign::{ActivityEvaluator, Campaign, CampaignConfig, CampaignOptimizer};
use wsm_core::mtme::{AlgorithmConfig, ArchiveStats, CampaignOptions, LogRow, Optimizer};
use wsm_core::outputs;
use wsm_core::results::CampaignResults;
use wsm_core::scenario::Scenario;

use crate::args::{fixed_rows_out, io_error, rows_out, value_error};
use crate::convert::py_to_toml;
use crate::scenario::{N_PARAMS, PyScenario};

/// Algorithm names (the scenario's `campaign.algorithm` values).
pub(crate) const ALGORITHMS: [&str; 6] = wsm_core::mtme::ALGORITHM_NAMES;

use wsm_core::outputs::LOG_COLUMNS;

/// An algorithm given as a name (`mtme`, `random`, `cma-single`, `cma-all`) or as a dict
/// `{"algorithm": name, **settings}` (e.g. `{"algorithm": "mtme", "batch_size": 20}`).
pub(crate) fn algorithm_arg(obj: &Bound<'_, PyAny>) -> PyResult<AlgorithmConfig> {
    if let Ok(name) = obj.extract::<String>() {
        return AlgorithmConfig::named(&name).map_err(|e| value_error(e.to_string()));
    }
    let v = py_to_toml(obj, "algorithm")?;
    if !v.is_table() {
        return Err(value_error(format!(
            "algorithm must be a name ({}) or a dict with an `algorithm` key and the \
                 algorithm's settings",
            ALGORITHMS.join(", ")
        )));
    }
    v.try_into().map_err(|e: toml::de::Error| {
        value_error(format!(
            "invalid algorithm settings: {} (algorithms: {})",
            e.message(),
            ALGORITHMS.join(", ")
        ))
    })
}

/// The scenario as a campaign runs it: `[campaign]` overridden by the run's settings.
pub(crate) fn resolved(s: &Scenario, algorithm: &str, evaluations: u64, seed: u64) -> Scenario {
    let mut r = s.clone();
    r.campaign.algorithm = algorithm.to_string();
    r.campaign.evaluations = evaluations as usize;
    r.campaign.seed = seed;
    r
}

/// Name of an algorithm configuration (`mtme`, `random`, `cma-single`, `cma-all`).
pub(crate) fn algorithm_name(c: &AlgorithmConfig) -> &'static str {
    c.name()
}

/// A new campaign (not started) of `scenario` with `algorithm`.
pub(crate) fn new_campaign(
    scenario: &Scenario,
    algorithm: &AlgorithmConfig,
    evaluations: u64,
    seed: u64,
) -> PyResult<Campaign> {
    if evaluations == 0 {
        return Err(value_error("evaluations must be at least 1"));
    }
    let evaluator = ActivityEvaluator::new(resolved(
        scenario,
        algorithm_name(algorithm),
        evaluations,
        seed,
    ));
    let optimizer: CampaignOptimizer = algorithm
        .build(
            wsm_core::mtme::Evaluator::genome_dim(&evaluator),
            wsm_core::mtme::Evaluator::all_task_coords(&evaluator),
            evaluations,
            seed,
        )
        .map_err(|e| value_error(e.to_string()))?;
    Ok(Campaign {
        evaluator,
        state: wsm_core::mtme::CampaignState::new(optimizer, evaluations),
        wall_time: 0.0,
    })
}

/// Runs a campaign (see `wsm.run_campaign`). With `out_dir`, exactly `wsm campaign`:
/// the run directory with its checkpoint, archive, log, figures and recordings. Without,
/// the same campaign in memory (no file written); Ctrl-C stops it at the next batch.
#[pyfunction]
#[pyo3(signature = (scenario, algorithm, evaluations, seed, out_dir = None, threads = None, progress = true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_campaign(
    py: Python<'_>,
    scenario: &PyScenario,
    algorithm: &Bound<'_, PyAny>,
    evaluations: u64,
    seed: u64,
    out_dir: Option<PathBuf>,
    threads: Option<usize>,
    progress: bool,
) -> PyResult<CampaignData> {
    if threads == Some(0) {
        return Err(value_error(
            "threads must be at least 1 (or None for all cores)",
        ));
    }
    let config = algorithm_arg(algorithm)?;
    let s = scenario.scenario();
    if let Some(dir) = out_dir {
        // The CLI's run directory takes an algorithm name (it is stored in
        // resolved_scenario.toml, which --resume reads).
        let name = algorithm_name(&config);
        if config != AlgorithmConfig::named(name).map_err(|e| value_error(e.to_string()))? {
            return Err(value_error(
                "a run directory (out_dir) needs an algorithm name with its default settings; \
                 run custom settings without out_dir, then Campaign.save(dir)",
            ));
        }
        let cc = CampaignConfig {
            algorithm: name.to_string(),
            evaluations,
            seed,
            threads: threads.unwrap_or(0),
            progress,
            init_from: None,
            seeds_extra: false,
        };
        let run = py.detach(|| {
            let c = wsm_core::campaign::run(s.clone(), &cc, &dir)?;
            for f in wsm_core::campaign::write_outputs(&c, &dir).failures {
                eprintln!("warning: output skipped: {f}");
            }
            Ok::<_, String>(c)
        });
        let c = run.map_err(value_error)?;
        return Ok(CampaignData::from_campaign(&c, c.wall_time));
    }
    let start = Instant::now();
    let campaign = new_campaign(s, &config, evaluations, seed)?;
    let Campaign {
        evaluator, state, ..
    } = campaign;
    let options = CampaignOptions {
        threads: threads.unwrap_or(0),
        ..CampaignOptions::default()
    };
    let bar = wsm_core::campaign::progress_bar(progress, evaluations, 0);
    let mut show = wsm_core::campaign::on_batch(&bar);
    let mut interrupted: Option<PyErr> = None;
    let result = py.detach(|| {
        wsm_core::mtme::run_campaign(
            state.optimizer,
            &evaluator,
            evaluations,
            &options,
            |row: &LogRow| {
                let _ = show(row);
                match Python::attach(|py| py.check_signals()) {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        interrupted = Some(e);
                        ControlFlow::Break(())
                    }
                }
            },
        )
    });
    bar.finish_and_clear();
    if let Some(e) = interrupted {
        return Err(e);
    }
    let state = result.map_err(|e| value_error(e.to_string()))?;
    let c = Campaign {
        evaluator,
        state,
        wall_time: start.elapsed().as_secs_f64(),
    };
    Ok(CampaignData::from_campaign(&c, c.wall_time))
}

/// A finished (or partial) campaign: its archive as [`CampaignResults`], the per-batch
/// log and, when known, the genomes of the elites and the resolved scenario.
#[pyclass(name = "CampaignData", module = "wsm._native", frozen)]
pub struct CampaignData {
    results: CampaignResults,
    log: Vec<LogRow>,
    /// Normalised genome of each task's elite (`None`: no elite); `None` when loaded from
    /// a run directory (archive.json holds the physical parameters only).
    genomes: Option<Vec<Option<Vec<f64>>>>,
    scenario_toml: Option<String>,
    wall_time: Option<f64>,
    evaluations: u64,
    budget: Option<u64>,
    finished: Option<bool>,
}

impl CampaignData {
    /// The data of a campaign run in this process.
    pub(crate) fn from_campaign(c: &Campaign, wall_time: f64) -> Self {
        let archive = c.state.optimizer.archive();
        CampaignData {
            results: wsm_core::campaign::results(c),
            log: c.state.log.clone(),
            genomes: Some(
                archive
                    .elites()
                    .iter()
                    .map(|e| e.as_ref().map(|e| e.genome.clone()))
                    .collect(),
            ),
            scenario_toml: Some(c.evaluator.scenario().to_toml_string()),
            wall_time: Some(wall_time),
            evaluations: c.state.optimizer.evaluations(),
            budget: Some(c.state.budget),
            finished: Some(c.state.finished),
        }
    }
}

/// The archive of `results` as a dict of numpy arrays and lists.
pub(crate) fn archive_out<'py>(
    py: Python<'py>,
    results: &CampaignResults,
    genomes: Option<&[Option<Vec<f64>>]>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = &results.morphologies;
    let col = |f: &dyn Fn(&wsm_core::results::MorphologyResult) -> f64| -> Vec<f64> {
        m.iter().map(f).collect()
    };
    let d = PyDict::new(py);
    d.set_item("height", PyArray1::from_vec(py, col(&|r| r.height_m)))?;
    d.set_item("bmi", PyArray1::from_vec(py, col(&|r| r.bmi)))?;
    d.set_item(
        "status",
        m.iter().map(|r| r.status.as_str()).collect::<Vec<_>>(),
    )?;
    d.set_item("f_suit", PyArray1::from_vec(py, col(&|r| r.f_suit)))?;
    d.set_item("f_perf", PyArray1::from_vec(py, col(&|r| r.f_perf)))?;
    d.set_item("f_ergo", PyArray1::from_vec(py, col(&|r| r.f_ergo)))?;
    d.set_item("eps_p", PyArray1::from_vec(py, col(&|r| r.eps_p)))?;
    d.set_item("eps_r", PyArray1::from_vec(py, col(&|r| r.eps_r)))?;
    d.set_item(
        "termination",
        m.iter().map(|r| r.termination.clone()).collect::<Vec<_>>(),
    )?;
    let n_par = results.parameter_names.len();
    let params: Vec<Vec<f64>> = m.iter().map(|r| r.parameters.clone()).collect();
    d.set_item("parameters", rows_out(py, &params, n_par)?)?;
    d.set_item(
        "found_at",
        PyArray1::from_vec(py, m.iter().map(|r| r.found_at as i64).collect::<Vec<_>>()),
    )?;
    match genomes {
        Some(g) => {
            let rows: Vec<Vec<f64>> = g
                .iter()
                .map(|e| e.clone().unwrap_or_else(|| vec![f64::NAN; N_PARAMS]))
                .collect();
            d.set_item("genomes", rows_out(py, &rows, N_PARAMS)?)?;
        }
        None => d.set_item("genomes", py.None())?,
    }
    Ok(d)
}

/// A per-batch log as a dict of numpy arrays (`None` values as NaN).
pub(crate) fn log_out<'py>(py: Python<'py>, log: &[LogRow]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let int =
        |f: &dyn Fn(&LogRow) -> u64| -> Vec<i64> { log.iter().map(|r| f(r) as i64).collect() };
    let float = |f: &dyn Fn(&LogRow) -> Option<f64>| -> Vec<f64> {
        log.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
    };
    d.set_item("batch", PyArray1::from_vec(py, int(&|r| r.batch)))?;
    d.set_item(
        "evaluations",
        PyArray1::from_vec(py, int(&|r| r.evaluations)),
    )?;
    d.set_item(
        "batch_evaluations",
        PyArray1::from_vec(py, int(&|r| r.batch_evaluations as u64)),
    )?;
    d.set_item(
        "improvements",
        PyArray1::from_vec(py, int(&|r| r.improvements as u64)),
    )?;
    d.set_item("errors", PyArray1::from_vec(py, int(&|r| r.errors as u64)))?;
    d.set_item(
        "t_size",
        PyArray1::from_vec(py, float(&|r| r.t_size.map(|t| t as f64))),
    )?;
    d.set_item(
        "filled",
        PyArray1::from_vec(py, int(&|r| r.stats.filled as u64)),
    )?;
    d.set_item(
        "fill_ratio",
        PyArray1::from_vec(py, float(&|r| Some(r.stats.fill_ratio))),
    )?;
    d.set_item(
        "fail_rate",
        PyArray1::from_vec(py, float(&|r| Some(r.stats.fail_rate))),
    )?;
    d.set_item(
        "mean_cost",
        PyArray1::from_vec(py, float(&|r| r.stats.mean_cost)),
    )?;
    d.set_item(
        "median_cost",
        PyArray1::from_vec(py, float(&|r| r.stats.median_cost)),
    )?;
    d.set_item(
        "p5_cost",
        PyArray1::from_vec(py, float(&|r| r.stats.p5_cost)),
    )?;
    d.set_item(
        "p95_cost",
        PyArray1::from_vec(py, float(&|r| r.stats.p95_cost)),
    )?;
    Ok(d)
}

/// Parses a `log.csv` written by `wsm_core::outputs::write_log_csv`.
fn parse_log_csv(text: &str, path: &Path) -> PyResult<Vec<LogRow>> {
    let err = |line: usize, msg: String| value_error(format!("{}:{line}: {msg}", path.display()));
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim_end().split(',').eq(LOG_COLUMNS) => {}
        Some((_, h)) => {
            return Err(err(
                1,
                format!(
                    "unexpected header `{h}` (expected {})",
                    LOG_COLUMNS.join(",")
                ),
            ));
        }
        None => return Ok(Vec::new()),
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        let line_no = i + 1;
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.trim_end().split(',').collect();
        if cells.len() != LOG_COLUMNS.len() {
            return Err(err(
                line_no,
                format!("{} cells, expected {}", cells.len(), LOG_COLUMNS.len()),
            ));
        }
        let int = |k: usize| -> PyResult<u64> {
            cells[k].parse().map_err(|_| {
                err(
                    line_no,
                    format!("`{}` is not an integer ({})", cells[k], LOG_COLUMNS[k]),
                )
            })
        };
        let opt = |k: usize| -> PyResult<Option<f64>> {
            if cells[k].is_empty() {
                return Ok(None);
            }
            cells[k].parse().map(Some).map_err(|_| {
                err(
                    line_no,
                    format!("`{}` is not a number ({})", cells[k], LOG_COLUMNS[k]),
                )
            })
        };
        let num = |k: usize| -> PyResult<f64> { Ok(opt(k)?.unwrap_or(f64::NAN)) };
        rows.push(LogRow {
            batch: int(0)?,
            evaluations: int(1)?,
            batch_evaluations: int(2)? as usize,
            improvements: int(3)? as usize,
            errors: int(4)? as usize,
            t_size: if cells[5].is_empty() {
                None
            } else {
                Some(int(5)? as usize)
            },
            stats: ArchiveStats {
                filled: int(6)? as usize,
                fill_ratio: num(7)?,
                fail_rate: num(8)?,
                mean_cost: opt(9)?,
                median_cost: opt(10)?,
                p5_cost: opt(11)?,
                p95_cost: opt(12)?,
            },
        });
    }
    Ok(rows)
}

#[pymethods]
impl CampaignData {
    /// Reads a run directory written by `wsm campaign` or `save` (`archive.json`, plus
    /// `log.csv` and `resolved_scenario.toml` when present). `path` may also be the
    /// `archive.json` file itself.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        py.detach(|| {
            let (dir, archive) = if path.is_dir() {
                (path.clone(), path.join("archive.json"))
            } else {
                (
                    path.parent().map_or_else(PathBuf::new, Path::to_path_buf),
                    path.clone(),
                )
            };
            if !archive.exists() {
                return Err(io_error(
                    &archive,
                    &std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "no archive.json (not a run directory)",
                    ),
                ));
            }
            let results = outputs::read_archive_json(&archive)
                .map_err(|e| value_error(format!("{}: {e}", archive.display())))?;
            let log_path = dir.join("log.csv");
            let log = match std::fs::read_to_string(&log_path) {
                Ok(text) => parse_log_csv(&text, &log_path)?,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
                Err(e) => return Err(io_error(&log_path, &e)),
            };
            let scenario_path = dir.join("resolved_scenario.toml");
            let scenario_toml = match std::fs::read_to_string(&scenario_path) {
                Ok(t) => Some(t),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
                Err(e) => return Err(io_error(&scenario_path, &e)),
            };
            let evaluations = results
                .curve
                .last()
                .map(|c| c.evaluations)
                .or_else(|| log.last().map(|r| r.evaluations))
                .unwrap_or(0);
            Ok(CampaignData {
                results,
                log,
                genomes: None,
                scenario_toml,
                wall_time: None,
                evaluations,
                budget: None,
                finished: None,
            })
        })
    }

    /// Writes `archive.csv`, `archive.json`, `log.csv`, the figures (suitability map PNG
    /// and SVG, fail-rate curve, parameter maps) and `resolved_scenario.toml` (when the
    /// scenario is known) into `dir` (created); returns the paths written.
    fn save(&self, py: Python<'_>, dir: PathBuf) -> PyResult<Vec<String>> {
        py.detach(|| {
            std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, &e))?;
            let r = &self.results;
            let e = |x: outputs::OutputError| PyOSError::new_err(x.to_string());
            let f = |n: &str| dir.join(n);
            let mut files = Vec::new();
            if let Some(t) = &self.scenario_toml {
                outputs::write_atomic(&f("resolved_scenario.toml"), t.as_bytes()).map_err(e)?;
                files.push(f("resolved_scenario.toml"));
            }
            outputs::write_archive_csv(r, &f("archive.csv")).map_err(e)?;
            outputs::write_archive_json(r, &f("archive.json")).map_err(e)?;
            outputs::write_log_csv(&self.log, &f("log.csv")).map_err(e)?;
            outputs::suitability_map(r, &f("suitability_map.png"), &f("suitability_map.svg"))
                .map_err(e)?;
            outputs::fail_rate_plot(
                &[(r.algorithm.clone(), vec![r.curve.clone()])],
                &f("fail_rate.png"),
            )
            .map_err(e)?;
            outputs::parameter_maps(r, &f("parameter_maps.png")).map_err(e)?;
            files.extend(
                [
                    "archive.csv",
                    "archive.json",
                    "log.csv",
                    "suitability_map.png",
                    "suitability_map.svg",
                    "fail_rate.png",
                    "parameter_maps.png",
                ]
                .iter()
                .map(|n| f(n)),
            );
            Ok(files.iter().map(|p| p.display().to_string()).collect())
        })
    }

    /// The archive: one entry per morphology (dict of arrays and lists).
    fn archive<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        archive_out(py, &self.results, self.genomes.as_deref())
    }

    /// The per-batch log (dict of arrays; empty arrays when no log was found).
    fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        log_out(py, &self.log)
    }

    /// The progress curve (`evaluations`, `fail_rate`, `mean_f_suit`), one point per batch.
    fn curve<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.results.curve;
        let d = PyDict::new(py);
        d.set_item(
            "evaluations",
            PyArray1::from_vec(
                py,
                c.iter().map(|p| p.evaluations as i64).collect::<Vec<_>>(),
            ),
        )?;
        d.set_item(
            "fail_rate",
            PyArray1::from_vec(py, c.iter().map(|p| p.fail_rate).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "mean_f_suit",
            PyArray1::from_vec(py, c.iter().map(|p| p.mean_f_suit).collect::<Vec<_>>()),
        )?;
        Ok(d)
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

    /// Grid statures [m].
    #[getter]
    fn heights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.results.heights)
    }

    /// Grid BMIs [kg/m²].
    #[getter]
    fn bmis<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.results.bmis)
    }

    /// Names of the optimised parameters.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.results.parameter_names.clone()
    }

    /// Physical ranges of the optimised parameters, shape (10, 2).
    #[getter]
    fn parameter_bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        fixed_rows_out(py, &self.results.parameter_ranges)
    }

    /// The resolved scenario's TOML text, when known.
    #[getter]
    fn scenario_toml(&self) -> Option<String> {
        self.scenario_toml.clone()
    }

    /// Wall time of the run [s] (None when loaded).
    #[getter]
    fn wall_time(&self) -> Option<f64> {
        self.wall_time
    }

    /// Evaluations done.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Evaluation budget (None when loaded).
    #[getter]
    fn budget(&self) -> Option<u64> {
        self.budget
    }

    /// Whether the budget was spent (None when loaded).
    #[getter]
    fn finished(&self) -> Option<bool> {
        self.finished
    }

    fn __repr__(&self) -> String {
        format!(
            "CampaignData(scenario={:?}, algorithm={:?}, morphologies={}, evaluations={})",
            self.results.scenario,
            self.results.algorithm,
            self.results.morphologies.len(),
            self.evaluations
        )
    }
}
