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

/// Checks that a loaded campaign state fits a problem of `n_tasks` tasks and genomes of
/// `genome_dim` genes before anything uses it: the archive's task count, the optimiser's
/// genome dimension, every elite's and every seed's genome length and task, the seed count
/// and the evaluation count. A checkpoint edited by hand, or one of another problem, is
/// then refused naming `path` instead of failing later (an index out of bounds).
///
/// # Errors
/// [`MtmeError::BadCheckpoint`] naming `path` and the first inconsistency.
pub fn check_state<M, O>(
    state: &crate::CampaignState<O>,
    path: &Path,
    n_tasks: usize,
    genome_dim: usize,
) -> Result<(), MtmeError>
where
    M: crate::Meta,
    O: crate::Optimizer<M>,
{
    let bad = |message: String| MtmeError::BadCheckpoint {
        path: path.to_path_buf(),
        message,
    };
    let archive = state.optimizer.archive();
    if archive.n_tasks() != n_tasks {
        return Err(bad(format!(
            "its archive has {} tasks, the problem {n_tasks}",
            archive.n_tasks()
        )));
    }
    if state.optimizer.genome_dim() != genome_dim {
        return Err(bad(format!(
            "its optimiser has genomes of {} genes, the problem {genome_dim}",
            state.optimizer.genome_dim()
        )));
    }
    let fits = |g: &[f64]| g.len() == genome_dim && g.iter().all(|x| x.is_finite());
    for (task, elite) in archive.elites().iter().enumerate() {
        if let Some(e) = elite
            && !fits(&e.genome)
        {
            return Err(bad(format!(
                "the elite of task {task} has {} genes (finite ones expected: {genome_dim})",
                e.genome.len()
            )));
        }
    }
    for (i, s) in state.seeds.iter().enumerate() {
        if !fits(&s.genome) || s.task >= n_tasks {
            return Err(bad(format!(
                "seed {i} has {} genes and task {} ({genome_dim} genes and a task below \
                 {n_tasks} expected)",
                s.genome.len(),
                s.task
            )));
        }
    }
    if state.seeds_done > state.seeds.len() {
        return Err(bad(format!(
            "{} of its {} seeds are said to be done",
            state.seeds_done,
            state.seeds.len()
        )));
    }
    if state.evaluations != state.optimizer.evaluations() {
        return Err(bad(format!(
            "{} evaluations recorded, its optimiser counts {}",
            state.evaluations,
            state.optimizer.evaluations()
        )));
    }
    Ok(())
}
