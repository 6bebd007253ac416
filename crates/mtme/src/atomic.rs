//! Atomic file replacement, the one implementation behind every file `wsm` writes
//! (checkpoints here; archives, logs, figures and recordings in wsm-core): the new content
//! goes to a temporary file in the destination's directory, is flushed to disk (`fsync`)
//! and renamed over the destination, and the directory is synced — a crash leaves the old
//! file or the new one, never a torn one.
//!
//! Only a regular file (or a path that does not exist yet) is replaced: a rename over a
//! device (`/dev/null`, `/dev/full`), a named pipe, a directory or a symbolic link would
//! replace *that* with a regular file, so such destinations are refused before anything is
//! written.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A destination that exists and is not a regular file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: not a regular file ({kind}); refusing to replace it")]
pub struct NotARegularFile {
    /// The destination.
    pub path: PathBuf,
    /// What it is (`a character device`, `a named pipe`, `a directory`, `a symbolic link`).
    pub kind: &'static str,
}

/// Why an atomic write failed.
#[derive(Debug, thiserror::Error)]
pub enum AtomicWriteError<E> {
    /// The destination exists and is not a regular file.
    #[error(transparent)]
    NotARegularFile(#[from] NotARegularFile),
    /// A file-system operation failed (on the temporary file or the destination).
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The content could not be produced.
    #[error(transparent)]
    Fill(E),
}

/// Refuses a destination that exists and is not a regular file.
///
/// # Errors
/// [`NotARegularFile`] naming what the path is.
pub fn check_destination(path: &Path) -> Result<(), NotARegularFile> {
    let Ok(meta) = fs::symlink_metadata(path) else {
        return Ok(()); // does not exist (or cannot be inspected: the write will say why)
    };
    let ft = meta.file_type();
    if ft.is_file() {
        return Ok(());
    }
    let kind = if ft.is_dir() {
        "a directory"
    } else if ft.is_symlink() {
        "a symbolic link"
    } else {
        special_kind(&ft)
    };
    Err(NotARegularFile {
        path: path.to_path_buf(),
        kind,
    })
}

#[cfg(unix)]
fn special_kind(ft: &fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_fifo() {
        "a named pipe"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &fs::FileType) -> &'static str {
    "not a regular file"
}

/// Replaces `path` atomically with what `fill` writes to the temporary path it is given
/// (`.NAME.PID-N<suffix>` in the same directory; `suffix` lets writers that choose the format
/// by extension, like image encoders, see the right one). Missing parent directories are
/// created. The temporary file is removed on any failure.
///
/// # Errors
/// [`AtomicWriteError`]: a destination that is not a regular file, an I/O failure, or
/// `fill`'s own error.
pub fn replace_with<E>(
    path: &Path,
    suffix: &str,
    fill: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), AtomicWriteError<E>> {
    check_destination(path)?;
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| AtomicWriteError::Io { path: p, source }
    };
    let name = path.file_name().ok_or_else(|| AtomicWriteError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file path"),
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir).map_err(io(&dir))?;
    // Unique per process and call, so concurrent writers never share a temporary file.
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(
        ".{}.{}-{n}{suffix}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        fill(&tmp).map_err(AtomicWriteError::Fill)?;
        File::open(&tmp)
            .and_then(|f| f.sync_all())
            .map_err(io(&tmp))?;
        fs::rename(&tmp, path).map_err(io(path))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        return result;
    }
    // Persist the rename itself; not supported everywhere (e.g. Windows), hence ignored.
    if let Ok(d) = File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Replaces `path` atomically with `bytes` ([`replace_with`]).
///
/// # Errors
/// As [`replace_with`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AtomicWriteError<std::io::Error>> {
    replace_with(path, ".tmp", |tmp| {
        let mut f = File::create_new(tmp)?;
        f.write_all(bytes)
    })
    .map_err(|e| match e {
        AtomicWriteError::Fill(source) => AtomicWriteError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mtme-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn replaces_a_file_and_leaves_no_temporary_file() {
        let d = dir("replace");
        let p = d.join("out.json");
        fs::write(&p, b"old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"new");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
    }

    #[test]
    fn a_failing_fill_keeps_the_old_file() {
        let d = dir("fail");
        let p = d.join("out.json");
        fs::write(&p, b"old").unwrap();
        let r = replace_with(&p, ".tmp", |tmp| {
            fs::write(tmp, b"half").unwrap();
            Err("boom")
        });
        assert!(matches!(r, Err(AtomicWriteError::Fill("boom"))));
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn devices_pipes_directories_and_links_are_refused_untouched() {
        let d = dir("special");
        let target = d.join("target");
        fs::write(&target, b"keep").unwrap();
        let link = d.join("link");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let sub = d.join("sub");
        fs::create_dir(&sub).unwrap();
        let fifo = d.join("fifo");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        let mut refused = vec![
            (PathBuf::from("/dev/null"), "a character device"),
            (link.clone(), "a symbolic link"),
            (sub.clone(), "a directory"),
        ];
        if made {
            refused.push((fifo.clone(), "a named pipe"));
        }
        for (p, kind) in refused {
            match write_atomic(&p, b"x") {
                Err(AtomicWriteError::NotARegularFile(e)) => assert_eq!(e.kind, kind),
                other => panic!("{}: {other:?}", p.display()),
            }
        }
        use std::os::unix::fs::FileTypeExt;
        assert!(
            fs::symlink_metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
        assert_eq!(fs::read(&target).unwrap(), b"keep");
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(sub.is_dir());
    }
}
