//! # `wsm._native` — Python bindings of wsm
//!
//! The private extension module behind the `wsm` Python package (`python/wsm/`). The
//! classes are the public ones (the package re-exports them; their docstrings, written
//! here, are the documentation):
//!
//! * [`human::HumanModel`]: a scaled [`dhm`] human (height × BMI × sex) and the
//!   rigid-body algorithms on it (subclassed by `wsm.HumanModel` to take array-likes);
//! * `Scenario`, `ParameterSpace` ([`scenario`]): a validated scenario, its population
//!   grid and its search space;
//! * `evaluate` → `EvaluationResult`, `evaluate_batch` → `BatchResult` ([`evaluation`]):
//!   the activity for one behaviour (costs, time series, MCAP recording) or for a batch
//!   of genomes × morphologies in parallel;
//! * `run_campaign` → `Campaign`, `Archive` ([`campaign`]): a whole campaign, as
//!   `wsm campaign`, and its archive/log, saved and loaded as a run directory;
//! * `Optimizer`, `TellReport` ([`optimizer`]): the campaign's ask/tell state machine, so
//!   that a Python driver (a Dask cluster, say) reproduces `run_campaign` exactly;
//! * `colour_scale`: the colour scales of the Rust figures, for `wsm.plot`.
//!
//! Everything a campaign does — scenario resolution, optimiser construction, seeds,
//! evaluation, outcome status, run-directory writing and reading — is wsm-core's; these
//! bindings only convert arguments and results.
//!
//! Contract of every function taking arrays:
//! * the Python facade and most functions here pass array arguments through
//!   `np.require(x, dtype, ["C", "A"])`; `wsm._native.HumanModel` (the bare class) takes
//!   only numpy arrays of dtype `float64`, C-contiguous and aligned (rust-numpy's
//!   `as_slice()` would silently read a Fortran-ordered array, so contiguity is checked
//!   explicitly). Values must be finite unless documented otherwise; anything else
//!   raises `ValueError`;
//! * the pelvis quaternion q[3..7] (x, y, z, w) must be of unit norm within 1e-6: the
//!   algorithms (like Pinocchio's) assume a normalised quaternion;
//! * the computation itself runs with the GIL released (`py.detach`), so threads of a
//!   Dask or `concurrent.futures` pool evaluate models in parallel;
//! * nothing panics on user input; a panic inside the model (a bug) surfaces as
//!   `pyo3_runtime.PanicException`, never as an interpreter crash (a panic inside an
//!   evaluation of a batch is a failed evaluation, as in a campaign).

mod args;
mod campaign;
mod convert;
mod evaluation;
mod human;
mod optimizer;
mod scenario;

use numpy::PyArray2;
use pyo3::prelude::*;

use args::value_error;

/// The colour scale `name` of the Rust figures (`"green"`: f_ergo over M_p+, `"red"`:
/// f_perf over M_p−, `"viridis"`: parameter maps) sampled at `n` evenly spaced points of
/// [0, 1], as an (n, 3) array of 8-bit RGB values.
#[pyfunction]
fn colour_scale<'py>(py: Python<'py>, name: &str, n: usize) -> PyResult<Bound<'py, PyArray2<u8>>> {
    use wsm_core::outputs::{green_scale, red_scale, viridis};
    let scale = match name {
        "green" => green_scale,
        "red" => red_scale,
        "viridis" => viridis,
        _ => {
            return Err(value_error(format!(
                "unknown colour scale {name:?} (green, red, viridis)"
            )));
        }
    };
    let rows: Vec<Vec<u8>> = (0..n)
        .map(|i| {
            let c = scale(if n > 1 {
                i as f64 / (n - 1) as f64
            } else {
                0.0
            });
            vec![c.0, c.1, c.2]
        })
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| value_error(e.to_string()))
}

/// Writes the report of run directory `run_dir` (one self-contained HTML page: map with
/// every cell's numbers, curves, parameter maps, workstation, recordings) to `out`
/// (default `run_dir/report.html`); returns the path written.
#[pyfunction]
#[pyo3(signature = (run_dir, out = None))]
fn write_report(run_dir: std::path::PathBuf, out: Option<std::path::PathBuf>) -> PyResult<String> {
    wsm_core::campaign::write_report(&run_dir, out.as_deref())
        .map(|p| p.to_string_lossy().to_string())
        .map_err(|e| value_error(e.to_string()))
}

/// The `wsm._native` extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<human::HumanModel>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<scenario::ParameterSpace>()?;
    m.add_class::<evaluation::EvaluationResult>()?;
    m.add_class::<evaluation::BatchResult>()?;
    m.add_class::<campaign::PyCampaign>()?;
    m.add_class::<campaign::Archive>()?;
    m.add_class::<optimizer::PyOptimizer>()?;
    m.add_class::<optimizer::TellReport>()?;
    m.add_function(wrap_pyfunction!(scenario::as_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::run_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(colour_scale, m)?)?;
    m.add_function(wrap_pyfunction!(write_report, m)?)?;
    m.add("PARAMETER_NAMES", wsm_core::wbc::OPTIMISED_NAMES.to_vec())?;
    m.add("ALGORITHMS", wsm_core::mtme::ALGORITHM_NAMES.to_vec())?;
    // The scenarios built into the wheel: `Scenario.from_toml` finds them by bare name.
    m.add(
        "SCENARIOS",
        wsm_core::assets::SCENARIOS.map(|s| s.name).to_vec(),
    )?;
    m.add("METADATA", evaluation::metadata_names())?;
    m.add(
        "QUATERNION_NORM_TOLERANCE",
        human::QUATERNION_NORM_TOLERANCE,
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
