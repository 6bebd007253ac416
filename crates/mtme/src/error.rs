//! Errors of the crate.

use std::path::PathBuf;

/// Everything that can go wrong when driving an optimiser or a campaign.
///
/// Evaluation failures are *not* errors: a panicking or non-finite evaluation is recorded
/// as the worst cost (see [`crate::Evaluation`]).
#[derive(Debug, thiserror::Error)]
pub enum MtmeError {
    /// `tell` received candidates that are not a prefix of the batch returned by `ask`.
    #[error("tell does not match the pending batch: {0}")]
    TellMismatch(String),
    /// A parameter is out of its domain (empty task set, zero dimension, ...).
    #[error("invalid configuration: {0}")]
    InvalidConfig(String),
    /// Reading or writing a checkpoint failed.
    #[error("checkpoint I/O on {path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A checkpoint could not be (de)serialised.
    #[error("checkpoint (de)serialisation: {0}")]
    Serde(#[from] serde_json::Error),
    /// A checkpoint file could not be read back (truncated, edited, another format).
    #[error("{path}: not a readable checkpoint: {message}")]
    BadCheckpoint {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The rayon thread pool could not be built.
    #[error("thread pool: {0}")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
}
