//! Atomic checkpoint files.
//!
//! A checkpoint is written to a temporary file in the destination's directory, flushed to
//! disk (`fsync`), then renamed over the destination, and the directory is synced, so that a
//! crash leaves either the previous checkpoint or the new one, never a torn file.

use std::fs;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::MtmeError;

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> MtmeError + '_ {
    move |source| MtmeError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` atomically ([`crate::atomic::write_atomic`]).
///
/// # Errors
/// [`MtmeError::Io`] if any step fails, naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MtmeError> {
    crate::atomic::write_atomic(path, bytes).map_err(|e| match e {
        crate::atomic::AtomicWriteError::Io { path, source } => MtmeError::Io { path, source },
        other => MtmeError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(other.to_string()),
        },
    })
}

/// Serialises `value` as JSON and writes it atomically to `path`.
///
/// # Errors
/// [`MtmeError::Serde`] or [`MtmeError::Io`].
pub fn save_json<T: Serialize>(value: &T, path: &Path) -> Result<(), MtmeError> {
    let bytes = serde_json::to_vec(value)?;
    write_atomic(path, &bytes)
}

/// Reads a JSON file written by [`save_json`].
///
/// # Errors
/// [`MtmeError::Io`] or [`MtmeError::BadCheckpoint`] (both name the file).
pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T, MtmeError> {
    let bytes = fs::read(path).map_err(io_err(path))?;
    serde_json::from_slice(&bytes).map_err(|e| MtmeError::BadCheckpoint {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
