//! `wsm._native.Scenario`: a validated scenario and its population grid (the tasks of a
//! campaign), shared by every evaluation and optimiser.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use wsm_core::campaign::ActivityEvaluator;
use wsm_core::scenario::{Scenario, ScenarioError};

use crate::args::{f64_vector, fixed_rows_out, io_error, value_error};
use crate::convert::{py_to_toml, toml_to_py};

/// Number of optimised controller parameters (genome length).
pub(crate) const N_PARAMS: usize = 10;

/// A scenario error as a Python exception: `FileNotFoundError`/`OSError` for files,
/// `ValueError` (naming the key and its line) for everything else.
pub(crate) fn scenario_error(e: ScenarioError) -> PyErr {
    match &e {
        ScenarioError::Io { path, source } => io_error(std::path::Path::new(path), source),
        _ => value_error(e.to_string()),
    }
}

/// The dotted name of the TOML table holding the line that a parse error `message`
/// (`... at line N, column M ...`) points to in `text`, if any.
fn table_at_error(text: &str, message: &str) -> Option<String> {
    let rest = &message[message.find("at line ")? + "at line ".len()..];
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    let line: usize = digits.parse().ok()?;
    text.lines()
        .take(line)
        .filter_map(|l| {
            let l = l.trim();
            let inner = l.strip_prefix("[[").and_then(|x| x.strip_suffix("]]"));
            inner.or_else(|| l.strip_prefix('[').and_then(|x| x.strip_suffix(']')))
        })
        .last()
        .map(str::to_string)
}

/// A validated scenario. Python: `wsm._native.Scenario.from_file(path)`,
/// `.from_toml_str(text, origin)`, `.from_dict(d)`; the typed facade is `wsm.Scenario`.
#[pyclass(name = "Scenario", module = "wsm._native", frozen)]
pub struct PyScenario {
    /// The scenario with its population grid (tasks in order: heights outer, BMIs inner).
    evaluator: ActivityEvaluator,
    /// Where it came from (file path, `<string>`, `<dict>`).
    origin: String,
}

impl PyScenario {
    /// Wraps a validated scenario.
    pub(crate) fn new(scenario: Scenario, origin: impl Into<String>) -> Self {
        PyScenario {
            evaluator: ActivityEvaluator::new(scenario),
            origin: origin.into(),
        }
    }

    /// The scenario.
    pub(crate) fn scenario(&self) -> &Scenario {
        self.evaluator.scenario()
    }

    /// The evaluator over the population grid.
    pub(crate) fn evaluator(&self) -> &ActivityEvaluator {
        &self.evaluator
    }
}

#[pymethods]
impl PyScenario {
    /// Reads and validates a scenario file (a bare name such as `scenario_b.toml` is also
    /// looked up in the shipped `assets/`).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let s = py
            .detach(|| Scenario::from_file(&path))
            .map_err(scenario_error)?;
        Ok(PyScenario::new(s, path.display().to_string()))
    }

    /// Parses and validates scenario TOML text; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml_str(text: &str, origin: &str) -> PyResult<Self> {
        let s = Scenario::from_toml_str(text, origin).map_err(scenario_error)?;
        Ok(PyScenario::new(s, origin))
    }

    /// Builds a scenario from nested dicts (the structure of the TOML file): converted to
    /// TOML text, then parsed and validated as a file would be.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        if d.cast::<PyDict>().is_err() {
            return Err(value_error(format!(
                "a scenario dict must be a dict, got a {}",
                d.get_type().name()?
            )));
        }
        let toml::Value::Table(table) = py_to_toml(d, "")? else {
            unreachable!("a dict converts to a table")
        };
        let text = toml::to_string_pretty(&table).map_err(|e| {
            value_error(format!("the scenario dict cannot be written as TOML: {e}"))
        })?;
        let s = Scenario::from_toml_str(&text, "<dict>").map_err(|e| match &e {
            ScenarioError::Parse { .. } => match table_at_error(&text, &e.to_string()) {
                Some(t) => value_error(format!("{e} (in the `{t}` table of the dict)")),
                None => scenario_error(e),
            },
            _ => scenario_error(e),
        })?;
        Ok(PyScenario::new(s, "<dict>"))
    }

    /// The scenario as TOML text (what `resolved_scenario.toml` holds).
    fn to_toml(&self) -> String {
        self.scenario().to_toml_string()
    }

    /// The scenario as nested dicts (every key, defaults included).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let table: toml::Table = self
            .scenario()
            .to_toml_string()
            .parse()
            .map_err(|e| value_error(format!("internal: {e}")))?;
        toml_to_py(py, &toml::Value::Table(table))
    }

    /// Scenario name.
    #[getter]
    fn name(&self) -> String {
        self.scenario().scenario.name.clone()
    }

    /// Scenario description.
    #[getter]
    fn description(&self) -> String {
        self.scenario().scenario.description.clone()
    }

    /// Where the scenario was read from.
    #[getter]
    fn origin(&self) -> String {
        self.origin.clone()
    }

    /// The population grid, shape (n, 2): (height [m], BMI [kg/m²]) per task, heights
    /// outer, BMIs inner.
    #[getter]
    fn morphologies<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 2]> = self
            .evaluator
            .morphologies()
            .iter()
            .map(|m| [m.height_m, m.bmi])
            .collect();
        fixed_rows_out(py, &rows)
    }

    /// Grid statures [m] (map rows).
    #[getter]
    fn heights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.scenario().population.heights.values())
    }

    /// Grid BMIs [kg/m²] (map columns).
    #[getter]
    fn bmis<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.scenario().population.bmis.values())
    }

    /// Sex of the population (`"male"` or `"female"`).
    #[getter]
    fn sex(&self) -> &'static str {
        match self.scenario().population.sex {
            dhm::Sex::Male => "male",
            dhm::Sex::Female => "female",
        }
    }

    /// Number of morphologies (tasks).
    #[getter]
    fn n_tasks(&self) -> usize {
        self.evaluator.morphologies().len()
    }

    /// Names of the 10 optimised parameters, in genome order.
    #[getter]
    fn parameter_names(&self) -> Vec<&'static str> {
        wsm_core::wbc::OPTIMISED_NAMES.to_vec()
    }

    /// Physical search range of each parameter, shape (10, 2) (units: see the names).
    #[getter]
    fn parameter_bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        fixed_rows_out(py, &self.scenario().search.ranges())
    }

    /// Normalised task coordinates (height, BMI on the grid's extent), shape (n, 2).
    #[getter]
    fn task_coords<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 2]> = wsm_core::mtme::Evaluator::all_task_coords(&self.evaluator)
            .into_iter()
            .map(|c| [c[0], c[1]])
            .collect();
        fixed_rows_out(py, &rows)
    }

    /// Duration of the activity [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario().duration()
    }

    /// `[campaign]` defaults: algorithm, evaluations, seed, checkpoint_every, record.
    #[getter]
    fn campaign_defaults<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.scenario().campaign;
        let d = PyDict::new(py);
        d.set_item("algorithm", &c.algorithm)?;
        d.set_item("evaluations", c.evaluations)?;
        d.set_item("seed", c.seed)?;
        d.set_item("checkpoint_every", c.checkpoint_every)?;
        d.set_item("record", &c.record)?;
        Ok(d)
    }

    /// Physical parameter values of a genome (entries clipped to [0, 1]), shape (10,).
    fn to_physical<'py>(
        &self,
        py: Python<'py>,
        genome: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = f64_vector(genome, Some(N_PARAMS), "genome", false)?;
        Ok(PyArray1::from_slice(
            py,
            &self.scenario().search.to_physical(&g),
        ))
    }

    /// Genome of physical parameter values (not clipped), shape (10,).
    fn to_genome<'py>(
        &self,
        py: Python<'py>,
        physical: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = f64_vector(physical, Some(N_PARAMS), "physical", false)?;
        let p: [f64; N_PARAMS] = p.try_into().expect("length checked");
        Ok(PyArray1::from_slice(
            py,
            &self.scenario().search.to_genome(&p),
        ))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .is_ok_and(|o| o.get().scenario() == self.scenario())
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.scenario().to_toml_string().hash(&mut h);
        h.finish()
    }

    /// Pickle support: a scenario travels as its TOML text.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let ctor = slf.get_type().getattr("from_toml_str")?;
        let args = (this.to_toml(), this.origin.clone());
        (ctor, args).into_pyobject(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, morphologies={}, origin={:?})",
            self.scenario().scenario.name,
            self.evaluator.morphologies().len(),
            self.origin
        )
    }
}
