//! Atomic file writes: temporary file in the same directory, `fsync`, `rename`.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

use super::error::OutputError;

/// Writes `bytes` to `path` atomically: `.NAME.tmp` is written in the same directory,
/// synced to disk and renamed over `path` (the directory is synced too, best effort).
/// Missing parent directories are created.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temp_path(path, ".tmp")?;
    let result = (|| {
        let mut file = File::create(&tmp).map_err(|e| OutputError::io(&tmp, e))?;
        file.write_all(bytes)
            .map_err(|e| OutputError::io(&tmp, e))?;
        file.sync_all().map_err(|e| OutputError::io(&tmp, e))?;
        Ok(())
    })();
    match result {
        Ok(()) => commit(&tmp, path),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// The temporary sibling `.NAME{suffix}` of `path`, its parent directory created.
/// PNGs use the suffix `.tmp.png`, because the encoder picks the format by extension.
pub(crate) fn temp_path(path: &Path, suffix: &str) -> Result<PathBuf, OutputError> {
    let name = path
        .file_name()
        .ok_or_else(|| OutputError::Invalid(format!("{} has no file name", path.display())))?;
    let parent = parent_dir(path);
    fs::create_dir_all(parent).map_err(|e| OutputError::io(parent, e))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(suffix);
    Ok(parent.join(tmp_name))
}

/// Syncs the finished temporary file `tmp` and renames it to `path`.
pub(crate) fn commit(tmp: &Path, path: &Path) -> Result<(), OutputError> {
    let synced = File::open(tmp).and_then(|f| f.sync_all());
    if let Err(e) = synced.and_then(|()| fs::rename(tmp, path)) {
        let _ = fs::remove_file(tmp);
        return Err(OutputError::io(path, e));
    }
    // Make the rename durable; not every platform lets a directory be opened and synced.
    if let Ok(dir) = File::open(parent_dir(path)) {
        let _ = dir.sync_all();
    }
    Ok(())
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}
