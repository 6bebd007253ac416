//! Atomic file writes for the outputs ([`mtme::atomic`]: temporary file in the same
//! directory, `fsync`, `rename`; only regular files or new paths are replaced).

use std::fs::File;
use std::io::Write;
use std::path::Path;

use mtme::atomic::AtomicWriteError;

use super::error::OutputError;

/// Writes `bytes` to `path` atomically: `.NAME.PID-N.tmp` is written in the same
/// directory, synced to disk and renamed over `path` (the directory is synced too, best
/// effort). Missing parent directories are created. A destination that exists and is not
/// a regular file (a device, a pipe, a directory, a link) is refused untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    mtme::atomic::replace_with(path, ".tmp", |tmp| {
        File::create_new(tmp)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(|e| OutputError::io(tmp, e))
    })
    .map_err(|e| from_atomic(path, e))
}

/// The output error of a failed atomic write of `path`.
pub(crate) fn from_atomic(path: &Path, e: AtomicWriteError<OutputError>) -> OutputError {
    match e {
        // The temporary file's failure is the destination's: name the file the user asked.
        AtomicWriteError::Io { path: p, source } if p.parent() == path.parent() => {
            OutputError::Io {
                path: path.to_path_buf(),
                source,
            }
        }
        AtomicWriteError::Io { path, source } => OutputError::Io { path, source },
        AtomicWriteError::Fill(OutputError::Io { path: p, source })
            if p.parent() == path.parent() =>
        {
            OutputError::Io {
                path: path.to_path_buf(),
                source,
            }
        }
        AtomicWriteError::Fill(e) => e,
        AtomicWriteError::NotARegularFile(e) => OutputError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(format!(
                "not a regular file ({}); refusing to replace it",
                e.kind
            )),
        },
    }
}
