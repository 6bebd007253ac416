//! The Python exception classes of wsm-core's errors, one per kind of
//! [`wsm_core::Error`]: `wsm.ScenarioError`, `wsm.CampaignError` and
//! `wsm.RunDirectoryError` (each a `ValueError`, so that code catching `ValueError` keeps
//! working), and `OSError` (`FileNotFoundError` for a missing file) for I/O.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    wsm,
    ScenarioError,
    PyValueError,
    "A scenario that is not valid: a file, a dict, a run directory's \
     resolved_scenario.toml (the message names the file, the key and its line)."
);
pyo3::create_exception!(
    wsm,
    CampaignError,
    PyValueError,
    "A campaign that cannot be run as asked: an evaluation budget of 0, an optimiser's \
     settings, a budget below the evaluations done."
);
pyo3::create_exception!(
    wsm,
    RunDirectoryError,
    PyValueError,
    "A run directory that is not one or holds something else, is being written by another \
     process, or whose files do not fit each other (checkpoint, evaluation log, archive, a \
     scenario edited since the campaign started)."
);

/// The Python exception of a wsm-core error, by kind.
pub(crate) fn core_error(e: wsm_core::Error) -> PyErr {
    use wsm_core::Error as E;
    match e {
        E::Scenario(m) => ScenarioError::new_err(m),
        E::Campaign(m) => CampaignError::new_err(m),
        E::RunDirectory(m) => RunDirectoryError::new_err(m),
        E::Io { message, source } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        E::Io { message, .. } => PyOSError::new_err(message),
    }
}

/// Adds the exception classes to module `m`.
pub(crate) fn add(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("CampaignError", py.get_type::<CampaignError>())?;
    m.add("RunDirectoryError", py.get_type::<RunDirectoryError>())?;
    Ok(())
}
