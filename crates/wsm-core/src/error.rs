//! The error of the functions that run, load and resume campaigns ([`crate::campaign`]),
//! replay references ([`crate::reference`]), run sweeps ([`crate::sweep`]) and read
//! progress curves ([`crate::convergence`]): one [`Error`], by kind, so that a caller (the
//! Python bindings, a program) can tell a bad scenario from a bad request, a bad run
//! directory and a failed read or write. The message is the whole explanation (what, which
//! file or key, what to do), as the command line prints it.

use crate::campaign::RunDirError;
use crate::outputs::OutputError;
use crate::scenario::ScenarioError;

/// Why a campaign, a reference, a sweep or a curve could not be run, loaded or read.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario that is not valid: a file, a run directory's `resolved_scenario.toml`, a
    /// sweep's value, the scenario's seed behaviours.
    #[error("{0}")]
    Scenario(String),
    /// What was asked cannot be run: an evaluation budget of 0, an empty population grid,
    /// an optimiser's configuration, a budget below the evaluations done, a sweep axis.
    #[error("{0}")]
    Campaign(String),
    /// A run directory that is not one or holds something else, is being written by
    /// another process, or whose files do not fit each other (checkpoint, evaluation log,
    /// archive, a scenario edited since the campaign started).
    #[error("{0}")]
    RunDirectory(String),
    /// A file could not be read or written.
    #[error("{message}")]
    Io {
        /// What could not be done, with the file.
        message: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// The same error, its message prefixed by `context` (`--init-from: …`).
    pub fn context(self, context: &str) -> Self {
        let with = |m: String| format!("{context}: {m}");
        match self {
            Error::Scenario(m) => Error::Scenario(with(m)),
            Error::Campaign(m) => Error::Campaign(with(m)),
            Error::RunDirectory(m) => Error::RunDirectory(with(m)),
            Error::Io { message, source } => Error::Io {
                message: with(message),
                source,
            },
        }
    }
}

impl From<ScenarioError> for Error {
    fn from(e: ScenarioError) -> Self {
        let message = e.to_string();
        match e {
            ScenarioError::Io { source, .. } => Error::Io { message, source },
            _ => Error::Scenario(message),
        }
    }
}

impl From<RunDirError> for Error {
    fn from(e: RunDirError) -> Self {
        let message = e.to_string();
        match e {
            RunDirError::Io { source, .. } => Error::Io { message, source },
            _ => Error::RunDirectory(message),
        }
    }
}

impl From<OutputError> for Error {
    /// An output's I/O failure is I/O; anything else read from a run directory (CSV,
    /// JSON, inconsistent content) is the run directory's.
    fn from(e: OutputError) -> Self {
        let message = e.to_string();
        match e {
            OutputError::Io { source, .. } => Error::Io { message, source },
            _ => Error::RunDirectory(message),
        }
    }
}

impl From<mtme::MtmeError> for Error {
    /// A checkpoint that cannot be read is the run directory's (I/O when the file system
    /// failed); an optimiser's configuration is the campaign's.
    fn from(e: mtme::MtmeError) -> Self {
        use mtme::MtmeError as M;
        let message = e.to_string();
        match e {
            M::Io { source, .. } => Error::Io { message, source },
            M::Serde(_) | M::BadCheckpoint { .. } => Error::RunDirectory(message),
            M::TellMismatch(_) | M::InvalidConfig(_) | M::ThreadPool(_) => Error::Campaign(message),
        }
    }
}
