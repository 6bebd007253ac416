//! Atomic checkpoint files.
//!
//! A checkpoint is written to a temporary file in the destination's directory, flushed to
//! disk (`fsync`), then renamed over the destination, and the directory is synced, so that a
//! crash leaves either the previous checkpoint or the new one, never a torn file.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::MtmeError;

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> MtmeError + '_ {
    move |source| MtmeError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename).
///
/// # Errors
/// [`MtmeError::Io`] if any step fails (the temporary file is then removed).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), MtmeError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // Unique per process and call, so concurrent writers never share a temporary file.
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.tmp-{}-{unique}", std::process::id()));
    let result = (|| {
        let mut file = File::create(&tmp).map_err(io_err(&tmp))?;
        file.write_all(bytes).map_err(io_err(&tmp))?;
        file.sync_all().map_err(io_err(&tmp))?;
        drop(file);
        fs::rename(&tmp, path).map_err(io_err(path))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result?;
    // Persist the rename itself; not supported everywhere (e.g. Windows), hence ignored.
    if let Ok(d) = File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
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
/// [`MtmeError::Io`] or [`MtmeError::Serde`].
pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T, MtmeError> {
    let bytes = fs::read(path).map_err(io_err(path))?;
    Ok(serde_json::from_slice(&bytes)?)
}
