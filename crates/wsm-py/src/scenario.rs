//! `wsm._native.Scenario` (public as `wsm.Scenario`): a validated scenario, its population
//! grid (the tasks of a campaign) and its search space, shared by every evaluation and
//! optimiser; `ParameterSpace`, the names and ranges of the optimised parameters.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyMapping, PyString, PyTuple};
use wsm_core::campaign::ActivityEvaluator;
use wsm_core::scenario::{Scenario, ScenarioError, Search};

use crate::args::{f64_vector, fixed_rows_out, io_error, require, value_error};
use crate::convert::{py_to_toml, toml_to_py};

/// Number of optimised controller parameters (genome length).
pub(crate) const N_PARAMS: usize = wsm_core::wbc::OPTIMISED_NAMES.len();

/// A scenario error as a Python exception: `FileNotFoundError`/`OSError` for files,
/// `ValueError` (naming the key and its line) for everything else.
pub(crate) fn scenario_error(e: ScenarioError) -> PyErr {
    match &e {
        ScenarioError::Io { path, source } => io_error(std::path::Path::new(path), source),
        _ => crate::errors::ScenarioError::new_err(e.to_string()),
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

/// A scenario from a TOML table (a dict converted by [`py_to_toml`]): written as TOML
/// text, then parsed and validated as a file would be; a parse error names its table.
fn from_table(table: &toml::Table) -> PyResult<Scenario> {
    let text = toml::to_string_pretty(table)
        .map_err(|e| value_error(format!("the scenario dict cannot be written as TOML: {e}")))?;
    Scenario::from_toml_str(&text, "<dict>").map_err(|e| match &e {
        ScenarioError::Parse { .. } => match table_at_error(&text, &e.to_string()) {
            Some(t) => value_error(format!("{e} (in the `{t}` table of the dict)")),
            None => scenario_error(e),
        },
        _ => scenario_error(e),
    })
}

/// A population axis for [`PyScenario::with_population`]: `(min, max, count)`, a mapping
/// `{"min", "max", "count"}` or a sequence of values.
fn axis(spec: &Bound<'_, PyAny>, what: &str) -> PyResult<toml::Value> {
    let bad = || {
        value_error(format!(
            "{what} must be (min, max, count), a dict with min/max/count or a list of values, \
             got {spec}"
        ))
    };
    if spec.cast::<PyMapping>().is_ok() {
        return py_to_toml(spec, &format!("population.{what}"));
    }
    if let Ok(t) = spec.cast::<PyTuple>()
        && t.len() == 3
    {
        let (lo, hi, n): (f64, f64, i64) = t.extract().map_err(|_| bad())?;
        let mut table = toml::Table::new();
        table.insert("min".into(), lo.into());
        table.insert("max".into(), hi.into());
        table.insert("count".into(), n.into());
        return Ok(toml::Value::Table(table));
    }
    if spec.is_instance_of::<PyString>() {
        return Err(bad());
    }
    let values: Vec<f64> = spec.extract().map_err(|_| bad())?;
    Ok(toml::Value::Array(
        values.into_iter().map(Into::into).collect(),
    ))
}

/// A validated scenario: one TOML file (workstation, activity, population, controller,
/// search space, campaign defaults; see `assets/scenario_a.toml`).
///
/// Build one with `Scenario.from_toml(path)`, `Scenario.from_toml_str(text)` or
/// `Scenario.from_dict(d)` (nested dicts with the file's structure, e.g. from `to_dict()`).
/// Invalid scenarios raise `ValueError` naming the key (and its line); a missing file
/// raises `FileNotFoundError`. Scenarios are immutable, compare equal by content and
/// pickle as their TOML text.
#[pyclass(name = "Scenario", module = "wsm", frozen)]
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

    fn search(&self) -> &Search {
        &self.scenario().search
    }

    /// The ten physical values of a mapping by name (see `physical_parameters`).
    fn physical_of(&self, params: &Bound<'_, PyMapping>) -> PyResult<[f64; N_PARAMS]> {
        let mut pairs: Vec<(String, f64)> = Vec::new();
        for item in params.items()? {
            let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            let name: String = k
                .extract()
                .map_err(|_| value_error(format!("parameter names must be str, got {k}")))?;
            let x: f64 = v.extract().map_err(|_| {
                value_error(format!("parameter `{name}` must be a number, got {v}"))
            })?;
            pairs.push((name, x));
        }
        self.search()
            .physical(pairs.iter().map(|(k, x)| (k.as_str(), *x)))
            .map_err(value_error)
    }
}

#[pymethods]
impl PyScenario {
    /// Reads a scenario file; a bare name such as `"scenario_b"` or `"scenario_b.toml"` that
    /// is no file on disk is the scenario of that name built into the package
    /// (`wsm.SCENARIOS`), from any folder. `overrides`: `(key, value)` pairs applied to
    /// the file's text first, each a dotted key and a TOML value, exactly as `wsm
    /// campaign --set KEY=VALUE`.
    #[staticmethod]
    #[pyo3(signature = (path, overrides = None))]
    fn from_toml(
        py: Python<'_>,
        path: &Bound<'_, PyAny>,
        overrides: Option<Vec<(String, String)>>,
    ) -> PyResult<Self> {
        let path: PathBuf = path
            .extract()
            .map_err(|_| value_error(format!("path must be a str or path-like, got {path}")))?;
        let overrides = overrides.unwrap_or_default();
        let s = py
            .detach(|| Scenario::from_file_with(&path, &overrides))
            .map_err(scenario_error)?;
        Ok(PyScenario::new(s, path.display().to_string()))
    }

    /// Parses scenario TOML text; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml_str(text: &Bound<'_, PyAny>, origin: &str) -> PyResult<Self> {
        let text: String = text
            .extract()
            .map_err(|_| value_error(format!("text must be a str, got {}", text.get_type())))?;
        let s = Scenario::from_toml_str(&text, origin).map_err(scenario_error)?;
        Ok(PyScenario::new(s, origin))
    }

    /// Builds a scenario from nested dicts of the TOML file's structure (str keys; values
    /// dicts, lists, tuples, str, bool, int, float or numpy scalars/arrays). Keys left out
    /// take their defaults, as in a file.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        if d.cast::<PyMapping>().is_err() {
            return Err(value_error(format!(
                "a scenario dict must be a mapping, got {}",
                d.get_type().name()?
            )));
        }
        let toml::Value::Table(table) = py_to_toml(d, "")? else {
            unreachable!("a mapping converts to a table")
        };
        Ok(PyScenario::new(from_table(&table)?, "<dict>"))
    }

    /// The scenario as TOML text (every key, defaults included; what
    /// `resolved_scenario.toml` holds).
    fn to_toml(&self) -> String {
        self.scenario().to_toml_string()
    }

    /// The scenario as nested dicts (every key, defaults included); edit and pass to
    /// `from_dict`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        toml_to_py(py, &toml::Value::Table(self.table()?))
    }

    /// A copy with another population grid. `heights` [m] and `bmis` [kg/m²] are each
    /// `(min, max, count)`, a dict `{"min", "max", "count"}` or a list of values; `None`
    /// keeps the current axis (and sex).
    #[pyo3(signature = (heights = None, bmis = None, sex = None))]
    fn with_population(
        &self,
        heights: Option<&Bound<'_, PyAny>>,
        bmis: Option<&Bound<'_, PyAny>>,
        sex: Option<&str>,
    ) -> PyResult<Self> {
        let mut table = self.table()?;
        let Some(toml::Value::Table(pop)) = table.get_mut("population") else {
            return Err(value_error("internal: no [population] table"));
        };
        if let Some(h) = heights {
            pop.insert("heights".into(), axis(h, "heights")?);
        }
        if let Some(b) = bmis {
            pop.insert("bmis".into(), axis(b, "bmis")?);
        }
        if let Some(s) = sex {
            pop.insert("sex".into(), s.into());
        }
        Ok(PyScenario::new(from_table(&table)?, "<dict>"))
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

    /// Where the scenario was read from (path, `<string>`, `<dict>`).
    #[getter]
    fn origin(&self) -> String {
        self.origin.clone()
    }

    /// The population grid, shape (n, 2): (height [m], BMI [kg/m²]) of each task, heights
    /// outer, BMIs inner (task `i` is row `i`).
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

    /// Grid statures [m] of the first sex (rows of the suitability map; `grid(sex)` for
    /// another).
    #[getter]
    fn heights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = &self.scenario().population;
        PyArray1::from_vec(py, p.grid(p.first_sex()).0)
    }

    /// Grid BMIs [kg/m²] of the first sex (columns of the suitability map).
    #[getter]
    fn bmis<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = &self.scenario().population;
        PyArray1::from_vec(py, p.grid(p.first_sex()).1)
    }

    /// The grid of one sex (`"male"` or `"female"`): `(heights, bmis)`.
    fn grid<'py>(&self, py: Python<'py>, sex: &str) -> PyResult<GridArrays<'py>> {
        let sex: dhm::Sex = sex
            .parse()
            .map_err(|e: dhm::MorphologyError| value_error(e.to_string()))?;
        let p = &self.scenario().population;
        if !p.sexes().contains(&sex) {
            return Err(value_error(format!("the population has no {sex:?} grid")));
        }
        let (h, b) = p.grid(sex);
        Ok((PyArray1::from_vec(py, h), PyArray1::from_vec(py, b)))
    }

    /// Sex of the population (`"male"`, `"female"` or `"both"`).
    #[getter]
    fn sex(&self) -> &'static str {
        match self.scenario().population.sex {
            wsm_core::scenario::PopulationSex::Male => "male",
            wsm_core::scenario::PopulationSex::Female => "female",
            wsm_core::scenario::PopulationSex::Both => "both",
        }
    }

    /// Sex of each task (`"male"` or `"female"`), in task order.
    #[getter]
    fn sexes(&self) -> Vec<&'static str> {
        self.evaluator
            .morphologies()
            .iter()
            .map(|m| wsm_core::outputs::sex_name(m.sex))
            .collect()
    }

    /// The share of the workforce each task stands for (sums to 1), or `None` without
    /// `population.reference`.
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.scenario()
            .population
            .weights()
            .map(|w| PyArray1::from_vec(py, w))
    }

    /// Number of morphologies (`len(heights) * len(bmis)`).
    #[getter]
    fn n_tasks(&self) -> usize {
        self.evaluator.morphologies().len()
    }

    /// Index of the task of morphology (`height` [m], `bmi` [kg/m²], `sex`: default the
    /// population's first) in the grid; `ValueError` if it is not a grid point (within
    /// `tol`).
    #[pyo3(signature = (height, bmi, tol = 1e-9, sex = None))]
    fn task_index(&self, height: f64, bmi: f64, tol: f64, sex: Option<&str>) -> PyResult<usize> {
        let sex: dhm::Sex = match sex {
            Some(s) => s
                .parse()
                .map_err(|e: dhm::MorphologyError| value_error(e.to_string()))?,
            None => self.scenario().population.first_sex(),
        };
        self.evaluator
            .morphologies()
            .iter()
            .position(|m| {
                m.sex == sex && (m.height_m - height).abs() <= tol && (m.bmi - bmi).abs() <= tol
            })
            .ok_or_else(|| {
                value_error(format!("({height}, {bmi}) is not a morphology of the grid"))
            })
    }

    /// Names of the 10 optimised parameters, in genome order.
    #[getter]
    fn parameter_names(&self) -> Vec<&'static str> {
        wsm_core::wbc::OPTIMISED_NAMES.to_vec()
    }

    /// Physical search range of each parameter, shape (10, 2).
    #[getter]
    fn parameter_bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        fixed_rows_out(py, &self.search().ranges())
    }

    /// Names and physical search ranges of the optimised parameters.
    #[getter]
    fn parameter_space(&self) -> PyResult<ParameterSpace> {
        Ok(ParameterSpace {
            ranges: self.search().ranges(),
            centre: self.search().physical([]).map_err(value_error)?,
        })
    }

    /// Normalised task coordinates (height, BMI scaled to [0, 1] on the grid's extent),
    /// shape (n, 2): what MTME measures task distances on.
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

    /// The `[campaign]` table: `algorithm`, `evaluations`, `seed`, `checkpoint_every`,
    /// `record`.
    #[getter]
    fn campaign_defaults<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.table()?.get("campaign") {
            Some(t) => toml_to_py(py, t),
            None => Err(value_error("internal: no [campaign] table")),
        }
    }

    /// Physical parameter values of a genome (10 values, clipped to [0, 1]), shape (10,).
    fn to_physical<'py>(
        &self,
        py: Python<'py>,
        genome: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = f64_vector(
            &require(genome, "float64", "genome")?,
            Some(N_PARAMS),
            "genome",
            false,
        )?;
        Ok(PyArray1::from_slice(py, &self.search().to_physical(&g)))
    }

    /// The genome (10 values) of physical parameter values: a dict by name (unset names
    /// take the centre of their range; values must lie in their range) or an array of 10
    /// values in genome order (not clipped).
    fn to_genome<'py>(
        &self,
        py: Python<'py>,
        params: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p: [f64; N_PARAMS] = match params.cast::<PyMapping>() {
            Ok(m) => self.physical_of(m)?,
            Err(_) => {
                let v = f64_vector(
                    &require(params, "float64", "params")?,
                    Some(N_PARAMS),
                    "params",
                    false,
                )?;
                v.try_into().expect("length checked")
            }
        };
        Ok(PyArray1::from_slice(py, &self.search().to_genome(&p)))
    }

    /// The 10 physical values of a dict by name: unset names take the centre of their
    /// range; unknown names and values outside the range raise `ValueError`.
    fn physical_parameters<'py>(
        &self,
        py: Python<'py>,
        params: &Bound<'py, PyMapping>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, &self.physical_of(params)?))
    }

    /// The genome (10 values in [0, 1]) of `params`: `None` (every parameter at the centre
    /// of its range), a dict of physical values by name (unset names at the centre), a
    /// `"name=value,…"` string (as `wsm simulate --params`) or a genome array.
    #[pyo3(signature = (params = None))]
    fn genome_of<'py>(
        &self,
        py: Python<'py>,
        params: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let search = self.search();
        let physical = match params {
            None => Some(search.physical([]).map_err(value_error)?),
            Some(p) if p.is_none() => Some(search.physical([]).map_err(value_error)?),
            Some(p) => match (p.extract::<String>(), p.cast::<PyMapping>()) {
                (Ok(text), _) => Some(search.parse_params(&text).map_err(value_error)?),
                (_, Ok(m)) => Some(self.physical_of(m)?),
                _ => None,
            },
        };
        if let Some(physical) = physical {
            return Ok(PyArray1::from_slice(py, &search.to_genome(&physical)));
        }
        let p = params.expect("None handled above");
        let g = require(p, "float64", "genome")?;
        let shape: Vec<usize> = g.getattr("shape")?.extract()?;
        if shape != [N_PARAMS] {
            return Err(value_error(format!(
                "a genome must have shape ({N_PARAMS},), got {shape:?}; pass physical values \
                 as a dict"
            )));
        }
        let v = f64_vector(&g, Some(N_PARAMS), "genome", true)?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(value_error(format!("the genome must be finite, got {v:?}")));
        }
        if v.iter().any(|x| !(0.0..=1.0).contains(x)) {
            return Err(value_error(
                "genome values are normalised to [0, 1]; pass physical values as a dict by name",
            ));
        }
        Ok(PyArray1::from_vec(py, v))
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

impl PyScenario {
    /// The scenario as a TOML table.
    fn table(&self) -> PyResult<toml::Table> {
        self.scenario()
            .to_toml_string()
            .parse()
            .map_err(|e| value_error(format!("internal: {e}")))
    }
}

/// The 10 optimised controller parameters: `names` (genome order) and their physical
/// search ranges `bounds`, shape (10, 2) (gains in 1/s², weights unitless, `com_x_ref`
/// normalised on the support polygon, feet spacings and positions in m). A genome in
/// [0, 1]^10 maps linearly onto the ranges. Unpacks as `names, bounds = space`.
#[pyclass(name = "ParameterSpace", module = "wsm", frozen)]
pub struct ParameterSpace {
    ranges: [[f64; 2]; N_PARAMS],
    centre: [f64; N_PARAMS],
}

#[pymethods]
impl ParameterSpace {
    /// Parameter names, in genome order.
    #[getter]
    fn names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, wsm_core::wbc::OPTIMISED_NAMES)
    }

    /// Physical ranges, shape (10, 2).
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        fixed_rows_out(py, &self.ranges)
    }

    /// Lower bounds, shape (10,).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.ranges.iter().map(|r| r[0]))
    }

    /// Upper bounds, shape (10,).
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.ranges.iter().map(|r| r[1]))
    }

    /// Centre of each range (the value of a parameter left unset), shape (10,).
    #[getter]
    fn centre<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.centre)
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pair = PyTuple::new(py, [self.names(py)?.into_any(), self.bounds(py).into_any()])?;
        pair.try_iter().map(Bound::into_any)
    }

    fn __repr__(&self) -> String {
        format!("ParameterSpace(names={:?})", wsm_core::wbc::OPTIMISED_NAMES)
    }
}

/// `obj` as a scenario: a `Scenario`, a mapping (`Scenario.from_dict`) or a path
/// (`Scenario.from_toml`).
#[pyfunction]
pub(crate) fn as_scenario<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyScenario>> {
    let py = obj.py();
    if let Ok(s) = obj.cast::<PyScenario>() {
        return Ok(s.clone());
    }
    let s = if obj.cast::<PyMapping>().is_ok() {
        PyScenario::from_dict(obj)?
    } else if obj.extract::<PathBuf>().is_ok() {
        PyScenario::from_toml(py, obj, None)?
    } else {
        return Err(value_error(format!(
            "scenario must be a wsm.Scenario, a path or a dict, got {}",
            obj.get_type().name()?
        )));
    };
    Bound::new(py, s)
}

/// `(heights, bmis)` of one sex's grid.
type GridArrays<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);
