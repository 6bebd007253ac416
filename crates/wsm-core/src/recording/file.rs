//! Atomic file output: a temporary file in the destination's directory, fsync, rename.
//!
//! The MCAP writer logs messages through a sink that cannot report I/O errors per message,
//! so [`Sink`] remembers the first write error and [`write_atomically`] fails with it.

use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::RecordingError;

/// A buffered file that remembers its first write error.
pub(super) struct Sink {
    file: BufWriter<File>,
    error: Option<io::Error>,
}

impl Sink {
    fn record<T>(&mut self, r: io::Result<T>) -> io::Result<T> {
        if let (Err(e), true) = (&r, self.error.is_none()) {
            self.error = Some(io::Error::new(e.kind(), e.to_string()));
        }
        r
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.file.write(buf);
        self.record(r)
    }

    fn flush(&mut self) -> io::Result<()> {
        let r = self.file.flush();
        self.record(r)
    }
}

impl Seek for Sink {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        let r = self.file.seek(pos);
        self.record(r)
    }
}

/// Distinguishes concurrent writes from one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> RecordingError + '_ {
    move |source| RecordingError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A temporary path next to `path`.
fn temp_path(path: &Path) -> Result<PathBuf, RecordingError> {
    let name = path.file_name().ok_or_else(|| RecordingError::Io {
        path: path.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidInput, "not a file path"),
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = format!(".{}.{}-{n}.tmp", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp))
}

/// Creates a temporary file next to `path`, lets `fill` write it (returning the sink), then
/// flushes, fsyncs and renames it to `path`. The temporary file is removed on failure.
pub(super) fn write_atomically(
    path: &Path,
    fill: impl FnOnce(Sink) -> Result<Sink, RecordingError>,
) -> Result<(), RecordingError> {
    let tmp = temp_path(path)?;
    let result = (|| {
        let file = File::create_new(&tmp).map_err(io_err(&tmp))?;
        let sink = fill(Sink {
            file: BufWriter::new(file),
            error: None,
        })?;
        if let Some(e) = sink.error {
            return Err(io_err(&tmp)(e));
        }
        let file = sink
            .file
            .into_inner()
            .map_err(|e| io_err(&tmp)(e.into_error()))?;
        file.sync_all().map_err(io_err(&tmp))?;
        drop(file);
        std::fs::rename(&tmp, path).map_err(io_err(path))?;
        sync_dir(path);
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Makes the rename durable (best effort: directories cannot be opened everywhere).
fn sync_dir(path: &Path) {
    #[cfg(unix)]
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    #[cfg(not(unix))]
    let _ = path;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("wsm-rec-file-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn replaces_the_destination_and_leaves_no_temporary_file() {
        let d = dir().join("a");
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("out.bin");
        std::fs::write(&p, b"old").unwrap();
        write_atomically(&p, |mut s| {
            s.write_all(b"new").unwrap();
            Ok(s)
        })
        .unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    }

    #[test]
    fn a_failure_keeps_the_old_file_and_removes_the_temporary_one() {
        let d = dir().join("b");
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("out.bin");
        std::fs::write(&p, b"old").unwrap();
        let r = write_atomically(&p, |_| Err(RecordingError::InvalidSeries("boom".into())));
        assert!(r.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    }

    #[test]
    fn a_missing_directory_is_an_io_error() {
        let p = dir().join("no/such/dir/out.bin");
        let r = write_atomically(&p, Ok);
        assert!(matches!(r, Err(RecordingError::Io { .. })));
    }
}
