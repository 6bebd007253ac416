//! Atomic file output ([`mtme::atomic`]): a temporary file in the destination's
//! directory, fsync, rename; only regular files or new paths are replaced.
//!
//! The MCAP writer logs messages through a sink that cannot report I/O errors per message,
//! so [`Sink`] remembers the first write error and [`write_atomically`] fails with it.

use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::Path;

use mtme::atomic::AtomicWriteError;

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

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> RecordingError + '_ {
    move |source| RecordingError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Replaces `path` atomically ([`mtme::atomic::replace_with`]) with what `fill` writes to
/// the sink it is given (returning the sink). The temporary file is removed on failure; a
/// destination that is not a regular file (a device, a pipe, a link) is refused.
pub(super) fn write_atomically(
    path: &Path,
    fill: impl FnOnce(Sink) -> Result<Sink, RecordingError>,
) -> Result<(), RecordingError> {
    mtme::atomic::replace_with(path, ".tmp", |tmp| {
        let file = File::create_new(tmp).map_err(io_err(tmp))?;
        let sink = fill(Sink {
            file: BufWriter::new(file),
            error: None,
        })?;
        if let Some(e) = sink.error {
            return Err(io_err(tmp)(e));
        }
        sink.file
            .into_inner()
            .map_err(|e| io_err(tmp)(e.into_error()))?;
        Ok(())
    })
    .map_err(|e| match e {
        AtomicWriteError::Fill(e) => e,
        AtomicWriteError::Io { path, source } => RecordingError::Io { path, source },
        AtomicWriteError::NotARegularFile(e) => RecordingError::Io {
            path: path.to_path_buf(),
            source: io::Error::other(format!(
                "not a regular file ({}); refusing to replace it",
                e.kind
            )),
        },
    })
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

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
    fn missing_directories_are_created_and_a_device_is_refused() {
        let p = dir().join("no/such/dir/out.bin");
        write_atomically(&p, Ok).unwrap();
        assert!(p.is_file());
        let r = write_atomically(Path::new("/dev/null"), Ok);
        assert!(matches!(r, Err(RecordingError::Io { .. })), "{r:?}");
    }
}
