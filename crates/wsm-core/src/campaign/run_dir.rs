//! The run directory of a campaign: its file names, the outputs rewritten after every
//! batch (so that a long campaign can be watched while it runs) and the evaluation log.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock, Weak};

use mtme::{BatchReport, CampaignObserver, LogRow};

use super::{ActivityEvaluator, CampaignOptimizer, StopRequest, results_of};
use crate::outputs::{self, EvaluationRow};
use crate::progress::Reporter;
use crate::results::{CampaignResults, EvaluationRecord, Status};

/// The scenario as run (written first; `--resume` reads it).
pub const RESOLVED_SCENARIO: &str = "resolved_scenario.toml";
/// Optimiser state, generator, archive and log.
pub const CHECKPOINT: &str = "checkpoint.json";
/// Every evaluation, one row each ([`outputs::append_evaluations`]).
pub const EVALUATIONS: &str = "evaluations.csv";

/// The files rewritten (atomically) after every batch and at the end, in this order.
pub const ARCHIVE_OUTPUTS: [&str; 8] = [
    "archive.csv",
    "archive.json",
    "log.csv",
    "suitability_map.png",
    "suitability_map.svg",
    "reba_map.png",
    "fail_rate.png",
    "parameter_maps.png",
];

/// Writes [`ARCHIVE_OUTPUTS`] of `results` and `log` into `dir`. Every file is attempted;
/// returns the files written and one message per file that could not be.
pub fn write_archive_outputs(
    results: &CampaignResults,
    log: &[LogRow],
    dir: &Path,
) -> (Vec<PathBuf>, Vec<String>) {
    let f = |n: &str| dir.join(n);
    let attempts: [(&[&str], Result<(), outputs::OutputError>); 7] = [
        (
            &["archive.csv"],
            outputs::write_archive_csv(results, &f("archive.csv")),
        ),
        (
            &["archive.json"],
            outputs::write_archive_json(results, &f("archive.json")),
        ),
        (&["log.csv"], outputs::write_log_csv(log, &f("log.csv"))),
        (
            &["suitability_map.png", "suitability_map.svg"],
            outputs::suitability_map(
                results,
                &f("suitability_map.png"),
                &f("suitability_map.svg"),
            ),
        ),
        (
            &["reba_map.png"],
            outputs::reba_map(results, &f("reba_map.png")),
        ),
        (
            &["fail_rate.png"],
            outputs::fail_rate_plot(
                &[(results.algorithm.clone(), vec![results.curve.clone()])],
                &f("fail_rate.png"),
            ),
        ),
        (
            &["parameter_maps.png"],
            outputs::parameter_maps(results, &f("parameter_maps.png")),
        ),
    ];
    let mut files = Vec::new();
    let mut failures = Vec::new();
    for (names, result) in attempts {
        match result {
            Ok(()) => files.extend(names.iter().map(|n| f(n))),
            Err(e) => failures.push(format!("{}: {e}", names.join(", "))),
        }
    }
    (files, failures)
}

/// Writes `resolved_scenario.toml` (when given) and [`ARCHIVE_OUTPUTS`]: what a campaign
/// saved from memory needs to be a run directory that [`read_run_dir`] reads back.
pub fn write_run_outputs(
    results: &CampaignResults,
    log: &[LogRow],
    scenario_toml: Option<&str>,
    dir: &Path,
) -> (Vec<PathBuf>, Vec<String>) {
    let mut files = Vec::new();
    let mut failures = Vec::new();
    if let Some(t) = scenario_toml {
        let path = dir.join(RESOLVED_SCENARIO);
        match outputs::write_atomic(&path, t.as_bytes()) {
            Ok(()) => files.push(path),
            Err(e) => failures.push(e.to_string()),
        }
    }
    let (f, e) = write_archive_outputs(results, log, dir);
    files.extend(f);
    failures.extend(e);
    (files, failures)
}

/// The lock file of a run directory ([`RunLock`]).
pub const LOCK: &str = ".wsm.lock";

/// Why a run directory cannot be written, or does not hold what it should.
#[derive(Debug, thiserror::Error)]
pub enum RunDirError {
    /// Another process holds the directory's lock.
    #[error(
        "{dir} is being written by another wsm process{}: one writer at a time; wait for it \
         to end, or use another directory",
        pid.map_or(String::new(), |p| format!(" (pid {p})"))
    )]
    Busy {
        /// The run directory.
        dir: PathBuf,
        /// The holder's process id, as it wrote it in the lock file.
        pid: Option<u32>,
    },
    /// A file of the directory could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// `evaluations.csv` does not match the checkpoint and cannot be cut back to it.
    #[error("{path}: {message}")]
    Log {
        /// The evaluation log.
        path: PathBuf,
        /// What is wrong, and what to do.
        message: String,
    },
    /// A file of the run directory does not fit the others (another grid, another
    /// genome length, an edited scenario).
    #[error("{path}: {message}")]
    Mismatch {
        /// The file that does not fit.
        path: PathBuf,
        /// How, and what to do.
        message: String,
    },
}

impl RunDirError {
    fn io(path: &Path, source: std::io::Error) -> Self {
        RunDirError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

struct HeldLock {
    dir: PathBuf,
    // Kept open: the kernel releases the lock when it is closed, or the process dies.
    _file: std::fs::File,
}

/// The one-writer lock of a run directory: an exclusive `flock(2)` on its [`LOCK`] file,
/// which holds the holder's process id. The kernel releases it when the process ends,
/// however it ends, so a lock file left by a killed process never blocks. Taking it again
/// in the process that holds it gives the same lock (a sweep's campaigns, a campaign's
/// outputs after its search); it is released when the last handle is dropped.
#[derive(Clone)]
pub struct RunLock(Arc<HeldLock>);

fn held_locks() -> &'static Mutex<Vec<Weak<HeldLock>>> {
    static HELD: OnceLock<Mutex<Vec<Weak<HeldLock>>>> = OnceLock::new();
    HELD.get_or_init(|| Mutex::new(Vec::new()))
}

impl RunLock {
    /// Takes the lock of `dir` (created when missing), then removes the temporary files
    /// a killed writer left there ([`remove_stale_temporaries`]).
    ///
    /// # Errors
    /// [`RunDirError::Busy`] with the holder's pid when another process holds it;
    /// [`RunDirError::Io`] when the directory or its lock file cannot be made.
    pub fn acquire(dir: &Path) -> Result<RunLock, RunDirError> {
        std::fs::create_dir_all(dir).map_err(|e| RunDirError::io(dir, e))?;
        let canonical = dir.canonicalize().map_err(|e| RunDirError::io(dir, e))?;
        let mut held = held_locks().lock().unwrap_or_else(|p| p.into_inner());
        held.retain(|w| w.strong_count() > 0);
        if let Some(lock) = held
            .iter()
            .filter_map(Weak::upgrade)
            .find(|l| l.dir == canonical)
        {
            return Ok(RunLock(lock));
        }
        let path = canonical.join(LOCK);
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| RunDirError::io(&path, e))?;
        flock_exclusive(&file).map_err(|e| match e.kind() {
            std::io::ErrorKind::WouldBlock => RunDirError::Busy {
                dir: dir.to_path_buf(),
                pid: std::fs::read_to_string(&path)
                    .ok()
                    .and_then(|t| t.trim().parse().ok()),
            },
            _ => RunDirError::io(&path, e),
        })?;
        use std::io::{Seek, Write};
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| writeln!(file, "{}", std::process::id()))
            .map_err(|e| RunDirError::io(&path, e))?;
        remove_stale_temporaries(&canonical).map_err(|e| RunDirError::io(&canonical, e))?;
        let lock = Arc::new(HeldLock {
            dir: canonical,
            _file: file,
        });
        held.push(Arc::downgrade(&lock));
        Ok(RunLock(lock))
    }

    /// The directory locked (canonical).
    pub fn dir(&self) -> &Path {
        &self.0.dir
    }
}

#[cfg(unix)]
fn flock_exclusive(file: &std::fs::File) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a file descriptor this process owns; no memory is involved.
    let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(not(unix))]
fn flock_exclusive(_file: &std::fs::File) -> std::io::Result<()> {
    Ok(()) // no advisory lock: one writer per directory is then the user's care
}

/// Whether `name` is the temporary file of an atomic write ([`mtme::atomic`]:
/// `.NAME.PID-N` then a suffix such as `.tmp` or `.png`).
fn is_temporary(name: &str) -> bool {
    let Some(rest) = name.strip_prefix('.') else {
        return false;
    };
    let parts: Vec<&str> = rest.split('.').collect();
    let tag = |p: &str| {
        p.split_once('-').is_some_and(|(a, b)| {
            !a.is_empty()
                && !b.is_empty()
                && a.bytes().all(|c| c.is_ascii_digit())
                && b.bytes().all(|c| c.is_ascii_digit())
        })
    };
    // The tag follows the destination's name and precedes at most two suffix parts
    // (`.tmp`, `.tmp.png`).
    let n = parts.len();
    (1..n).any(|i| tag(parts[i]) && n - i <= 3)
}

/// Removes the temporary files of atomic writes in `dir` (not below it): files left by a
/// writer killed between creating and renaming them. Only safe under the directory's
/// [`RunLock`] (no live writer). Returns how many were removed.
///
/// # Errors
/// When `dir` cannot be listed or a temporary file cannot be removed.
pub fn remove_stale_temporaries(dir: &Path) -> std::io::Result<usize> {
    let mut removed = 0;
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name();
        if entry.file_type()?.is_file() && name.to_str().is_some_and(is_temporary) {
            std::fs::remove_file(entry.path())?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// What [`reconcile_evaluations`] did to `evaluations.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogRepair {
    /// It matched the checkpoint (or was missing with nothing in the checkpoint).
    None,
    /// Rows past the checkpoint, or a torn last row, were cut (the campaign regenerates
    /// them exactly).
    Cut {
        /// Complete rows beyond the checkpoint.
        extra_rows: u64,
        /// Whether a last row without its newline was cut.
        torn: bool,
    },
    /// A fresh start found a log without a checkpoint (a writer killed before its first
    /// checkpoint): it was removed.
    Restarted,
}

/// Makes `dir/evaluations.csv` follow the checkpoint, which is the truth: a fresh start
/// (`checkpoint` `None`) removes a log left without a checkpoint; a resume from a
/// checkpoint of `n` evaluations cuts complete rows past `n` and a torn last row. A log
/// that cannot be made to match (missing, another header, fewer rows than `n`, a row
/// that is not an evaluation row) is refused with what to do.
///
/// # Errors
/// [`RunDirError::Log`] (the message says what to do), [`RunDirError::Io`].
pub fn reconcile_evaluations(
    dir: &Path,
    checkpoint: Option<u64>,
    parameter_names: &[String],
) -> Result<LogRepair, RunDirError> {
    let path = dir.join(EVALUATIONS);
    let text = match std::fs::read(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return match checkpoint {
                Some(n) if n > 0 => Err(log_error(
                    &path,
                    format!(
                        "missing, while the checkpoint holds {n} evaluations (a checkpoint keeps \
                         the elites, not every evaluation, so the log cannot be rebuilt): \
                         restore the file, or start the campaign again in another directory"
                    ),
                )),
                _ => Ok(LogRepair::None),
            };
        }
        Err(e) => return Err(RunDirError::io(&path, e)),
    };
    let Some(n) = checkpoint else {
        std::fs::remove_file(&path).map_err(|e| RunDirError::io(&path, e))?;
        return Ok(LogRepair::Restarted);
    };
    let keep = checked_rows(&path, &text, n, parameter_names)?;
    let torn = !text.ends_with(b"\n") && !text.is_empty();
    let complete_rows = (text.iter().filter(|&&b| b == b'\n').count() as u64).saturating_sub(1);
    if keep == text.len() {
        return Ok(LogRepair::None);
    }
    outputs::write_atomic(&path, &text[..keep]).map_err(|e| RunDirError::Log {
        path: path.clone(),
        message: format!("could not be cut back to the checkpoint's {n} rows: {e}"),
    })?;
    Ok(LogRepair::Cut {
        extra_rows: complete_rows - n,
        torn,
    })
}

fn log_error(path: &Path, message: String) -> RunDirError {
    RunDirError::Log {
        path: path.to_path_buf(),
        message,
    }
}

/// The byte length of the header and first `n` rows of the log `text`, each checked: the
/// header is this campaign's (today's layout or an older binary's), row `i`
/// has every column and evaluation number `i`.
fn checked_rows(
    path: &Path,
    text: &[u8],
    n: u64,
    parameter_names: &[String],
) -> Result<usize, RunDirError> {
    let mut lines = text.split_inclusive(|&b| b == b'\n');
    let header = lines.next().unwrap_or_default();
    let got = String::from_utf8_lossy(header);
    let got = got.trim_end_matches(['\n', '\r']);
    let columns = if outputs::is_evaluation_header(got.split(','), parameter_names) {
        got.split(',').count()
    } else {
        return Err(log_error(
            path,
            format!(
                "line 1: not this campaign's evaluation log (header `{got}`); restore the file, \
                 or start the campaign again in another directory"
            ),
        ));
    };
    let mut end = header.len();
    for i in 0..n {
        let line_no = i + 2;
        let Some(line) = lines.next().filter(|l| l.ends_with(b"\n")) else {
            return Err(log_error(
                path,
                format!(
                    "{i} evaluation rows, the checkpoint has {n}: the rows of the last batches \
                     are missing; when a warning named a rescue file of evaluation rows, append \
                     its rows (without its header line) to this file, then resume; otherwise \
                     restore the file or start again in another directory"
                ),
            ));
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line);
        let record = reader.records().next().and_then(Result::ok);
        let ok = record.as_ref().is_some_and(|r| {
            r.len() == columns && r.get(0).and_then(|c| c.parse::<u64>().ok()) == Some(i + 1)
        });
        if !ok {
            return Err(log_error(
                path,
                format!(
                    "line {line_no}: not evaluation {} of this campaign (`{}`); restore the \
                     file, or start the campaign again in another directory",
                    i + 1,
                    String::from_utf8_lossy(line).trim_end()
                ),
            ));
        }
        end += line.len();
    }
    Ok(end)
}

/// What a checkpoint adds to a run directory read back.
#[derive(Debug, Clone)]
pub struct CheckpointSummary {
    /// Every morphology's elite genome (`None`: not evaluated yet), exactly as evaluated.
    pub genomes: Vec<Option<Vec<f64>>>,
    /// Evaluations done.
    pub evaluations: u64,
    /// The budget.
    pub budget: u64,
    /// Whether the budget was spent.
    pub finished: bool,
}

/// A run directory read back ([`read_run_dir`]).
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The archive (`archive.json`).
    pub results: CampaignResults,
    /// The per-batch log (`log.csv`; empty when missing).
    pub log: Vec<LogRow>,
    /// `resolved_scenario.toml`, when present.
    pub scenario_toml: Option<String>,
    /// From `checkpoint.json`, when present.
    pub checkpoint: Option<CheckpointSummary>,
}

fn optional<T>(r: Result<T, outputs::OutputError>) -> Result<Option<T>, outputs::OutputError> {
    match r {
        Ok(v) => Ok(Some(v)),
        Err(outputs::OutputError::Io { source, .. })
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            Ok(None)
        }
        Err(outputs::OutputError::Csv(e)) if matches!(e.kind(), csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::NotFound) => {
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

/// Reads a run directory: `archive.json` (required), `log.csv`, `resolved_scenario.toml`
/// and `checkpoint.json` when present.
pub fn read_run_dir(dir: &Path) -> Result<RunRecord, outputs::OutputError> {
    let results = outputs::read_archive_json(&dir.join("archive.json"))?;
    let log = optional(outputs::read_log_csv(&dir.join("log.csv")))?.unwrap_or_default();
    let scenario_path = dir.join(RESOLVED_SCENARIO);
    let scenario_toml = match std::fs::read_to_string(&scenario_path) {
        Ok(t) => Some(t),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(outputs::OutputError::io(&scenario_path, e)),
    };
    let scenario = match &scenario_toml {
        Some(_) => Some(
            crate::scenario::Scenario::from_resolved_file(&scenario_path)
                .map_err(|e| outputs::OutputError::Invalid(e.to_string()))?,
        ),
        None => None,
    };
    if let Some(s) = &scenario {
        check_archive_grid(&results, s, &dir.join("archive.json"))
            .map_err(|e| outputs::OutputError::Invalid(e.to_string()))?;
    }
    let checkpoint_path = dir.join(CHECKPOINT);
    let checkpoint = if checkpoint_path.exists() {
        let state: mtme::CampaignState<CampaignOptimizer> = mtme::load_checkpoint(&checkpoint_path)
            .map_err(|e| outputs::OutputError::Invalid(e.to_string()))?;
        if let Some(s) = &scenario {
            super::check_fingerprint(&state, s, dir)
                .and_then(|()| super::check_state(&state, s, dir))
                .map_err(|e| outputs::OutputError::Invalid(e.to_string()))?;
        }
        let archive = mtme::Optimizer::archive(&state.optimizer);
        Some(CheckpointSummary {
            genomes: archive
                .elites()
                .iter()
                .map(|e| e.as_ref().map(|e| e.genome.clone()))
                .collect(),
            evaluations: state.evaluations,
            budget: state.budget,
            finished: state.finished,
        })
    } else {
        None
    };
    Ok(RunRecord {
        results,
        log,
        scenario_toml,
        checkpoint,
    })
}

/// Checks that `results` (read from `path`, an `archive.json`) is on the grid of
/// `scenario`: one morphology per morphology of the scenario, the same ones in the same
/// order.
///
/// # Errors
/// [`RunDirError::Mismatch`] naming `path`, and how to write it again.
pub fn check_archive_grid(
    results: &CampaignResults,
    scenario: &crate::scenario::Scenario,
    path: &Path,
) -> Result<(), RunDirError> {
    let want = scenario.morphologies();
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    let first_difference =
        results.morphologies.iter().zip(&want).position(|(r, m)| {
            !same(r.height_m, m.height_m) || !same(r.bmi, m.bmi) || r.sex != m.sex
        });
    if results.morphologies.len() == want.len() && first_difference.is_none() {
        return Ok(());
    }
    Err(RunDirError::Mismatch {
        path: path.to_path_buf(),
        message: format!(
            "not this run's archive: {} morphologies{}, while its {RESOLVED_SCENARIO} has {}; \
             `wsm campaign --resume {}` writes it again from the checkpoint",
            results.morphologies.len(),
            first_difference.map_or(String::new(), |i| format!(
                " (morphology {i} is {} m / BMI {}, the scenario's {} m / BMI {})",
                results.morphologies[i].height_m,
                results.morphologies[i].bmi,
                want[i].height_m,
                want[i].bmi
            )),
            want.len(),
            path.parent()
                .map_or(String::new(), |d| d.display().to_string())
        ),
    })
}

/// The rows of `evaluations.csv` for one batch.
pub fn evaluation_rows(
    ev: &ActivityEvaluator,
    batch: &BatchReport<'_, EvaluationRecord>,
) -> Vec<EvaluationRow> {
    let first = batch.row.evaluations - batch.candidates.len() as u64;
    let s = ev.scenario();
    batch
        .candidates
        .iter()
        .zip(batch.results)
        .enumerate()
        .map(|(i, (c, r))| {
            let m = &ev.morphologies()[c.task];
            let failed = r.is_error();
            EvaluationRow {
                evaluation: first + i as u64 + 1,
                batch: batch.row.batch,
                task: c.task,
                height_m: m.height_m,
                bmi: m.bmi,
                status: Status::of(r.feasible && !failed, r.meta.termination.is_some(), failed),
                f_suit: if failed { mtme::WORST_COST } else { r.cost },
                record: r.meta.clone(),
                error: r.error.clone(),
                parameters: s.search.to_physical(&c.genome).to_vec(),
            }
        })
        .collect()
}

/// The observer of a campaign with a run directory: after every batch it appends the
/// batch to `evaluations.csv` and rewrites [`ARCHIVE_OUTPUTS`]; it tells its [`Reporter`]
/// of every evaluation and batch. A write that fails is reported to it as a warning (and
/// kept in [`RunWriter::failures`]) and the campaign goes on
/// (evaluation rows that could not be appended are kept and appended with the next batch;
/// the checkpoint holds the archive in any case). It stops the campaign after the batch
/// when its [`StopRequest`] asks to.
pub struct RunWriter {
    dir: PathBuf,
    evaluator: Arc<ActivityEvaluator>,
    algorithm: &'static str,
    progress: Reporter,
    pending: Vec<EvaluationRow>,
    parameter_names: Vec<String>,
    /// The campaign's budget, shown in the report ([`RunWriter::with_budget`]).
    budget: Option<u64>,
    /// Asked after every batch ([`RunWriter::with_stop`]).
    stop: StopRequest,
    /// When the map is settled ([`RunWriter::with_settle`]).
    settle: Option<super::SettleRule>,
    /// Why the campaign stopped settled ([`RunWriter::settled`]).
    settled: Arc<Mutex<Option<String>>>,
    /// The run's static map: given ([`RunWriter::with_statics`]) or read from `reach.json`
    /// at the first batch.
    statics: Option<Option<crate::statics::StaticMap>>,
    /// Every failed write so far.
    pub failures: Vec<String>,
    /// The work saved outside the run directory ([`RunWriter::rescues`]).
    rescued: Arc<Mutex<Vec<String>>>,
}

impl RunWriter {
    /// A writer into `dir` for a campaign of `algorithm` on `evaluator`.
    pub fn new(
        dir: &Path,
        evaluator: Arc<ActivityEvaluator>,
        algorithm: &'static str,
        progress: Reporter,
    ) -> Self {
        RunWriter {
            dir: dir.to_path_buf(),
            evaluator,
            algorithm,
            progress,
            pending: Vec::new(),
            parameter_names: wbc::OPTIMISED_NAMES.iter().map(|n| n.to_string()).collect(),
            budget: None,
            stop: StopRequest::default(),
            settle: None,
            settled: Arc::default(),
            statics: None,
            failures: Vec::new(),
            rescued: Arc::default(),
        }
    }

    /// Where the writer records, when the campaign ends, the evaluation rows it could not
    /// append and saved elsewhere (one message each time; shared, since the campaign
    /// takes the writer).
    pub fn rescues(&self) -> Arc<Mutex<Vec<String>>> {
        Arc::clone(&self.rescued)
    }

    /// The same writer, with the campaign's budget for the report.
    pub fn with_budget(mut self, budget: u64) -> Self {
        self.budget = Some(budget);
        self
    }

    /// The same writer, stopping the campaign (after its checkpoint) once `stop` asks to.
    pub fn with_stop(mut self, stop: StopRequest) -> Self {
        self.stop = stop;
        self
    }

    /// The same writer, stopping the campaign once its map is settled by `rule` (none:
    /// never).
    pub fn with_settle(mut self, rule: Option<super::SettleRule>) -> Self {
        self.settle = rule;
        self
    }

    /// The same writer, labelling the cells with the campaign's static map (`None`: the
    /// campaign has none); without this call it reads the run directory's `reach.json` at
    /// the first batch.
    pub fn with_statics(mut self, statics: Option<crate::statics::StaticMap>) -> Self {
        self.statics = Some(statics);
        self
    }

    /// Where the writer records why the campaign stopped settled (shared, since the
    /// campaign takes the writer).
    pub fn settled(&self) -> Arc<Mutex<Option<String>>> {
        Arc::clone(&self.settled)
    }

    fn report(&mut self, message: String) {
        self.progress.warning(&message);
        self.failures.push(message);
    }
}

impl CampaignObserver<EvaluationRecord> for RunWriter {
    fn on_batch(&mut self, batch: &BatchReport<'_, EvaluationRecord>) -> ControlFlow<()> {
        self.pending.extend(evaluation_rows(&self.evaluator, batch));
        let path = self.dir.join(EVALUATIONS);
        match outputs::append_evaluations(&path, &self.parameter_names, &self.pending) {
            Ok(()) => self.pending.clear(),
            Err(e) => self.report(format!(
                "{e} ({} evaluations kept in memory, retried after the next batch)",
                self.pending.len()
            )),
        }
        let mut results = results_of(&self.evaluator, self.algorithm, batch.archive, batch.log);
        if self.statics.is_none() {
            self.statics = Some(super::read_statics(&self.dir));
        }
        let statics = self.statics.as_ref().and_then(Option::as_ref);
        crate::labels::apply(&mut results, statics, false, self.evaluator.scenario());
        let (_, failures) = write_archive_outputs(&results, batch.log, &self.dir);
        for f in failures {
            self.report(f);
        }
        let progress = crate::report::Progress {
            evaluations: batch.row.evaluations,
            budget: self.budget,
            finished: false,
        };
        if let Err(e) = crate::report::write_run_report(
            &results,
            self.evaluator.scenario(),
            progress,
            &self.dir,
        ) {
            self.report(format!("{}: {e}", crate::report::REPORT));
        }
        self.progress.batch(batch.row);
        if self.stop.requested() {
            return ControlFlow::Break(());
        }
        let why = (self.settle.as_ref()).and_then(|r| r.settled(batch.archive, batch.log));
        match why {
            Some(why) => {
                let message = format!("settled after {} evaluations: {why}", batch.row.evaluations);
                *self.settled.lock().unwrap_or_else(|p| p.into_inner()) = Some(message);
                ControlFlow::Break(())
            }
            None => ControlFlow::Continue(()),
        }
    }

    fn evaluation_done(&self) -> Option<Arc<dyn Fn() + Send + Sync>> {
        let progress = self.progress.clone();
        Some(Arc::new(move || progress.evaluation()))
    }

    fn checkpoint_failed(&mut self, error: &mtme::MtmeError) {
        self.report(format!(
            "checkpoint not written ({error}); the campaign goes on and tries again after the \
             next batch"
        ));
    }

    /// Evaluation rows still not appended are tried once more, then saved to a rescue
    /// file in the temporary directory.
    fn finished(&mut self) {
        if self.pending.is_empty() {
            return;
        }
        let path = self.dir.join(EVALUATIONS);
        if outputs::append_evaluations(&path, &self.parameter_names, &self.pending).is_ok() {
            self.pending.clear();
            return;
        }
        let rescue =
            std::env::temp_dir().join(format!("wsm-rescue-{}-{EVALUATIONS}", std::process::id()));
        let n = self.pending.len();
        let _ = std::fs::remove_file(&rescue);
        let message =
            match outputs::append_evaluations(&rescue, &self.parameter_names, &self.pending) {
                Ok(()) => format!(
                    "{n} evaluation rows could not be appended to {}; they were saved to {}: \
                     append its rows without its header line (`tail -n +2 {} >> {}`) before \
                     --resume",
                    path.display(),
                    rescue.display(),
                    rescue.display(),
                    path.display()
                ),
                Err(e) => format!(
                    "{n} evaluation rows could not be appended to {} nor saved to {} ({e})",
                    path.display(),
                    rescue.display()
                ),
            };
        self.pending.clear();
        self.rescued
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push(message.clone());
        self.report(message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_temporary_files_of_atomic_writes_are_recognised_and_nothing_else() {
        for t in [
            ".checkpoint.json.123-0.tmp",
            ".suitability_map.png.77-12.tmp.png",
            ".r.html.9-0.tmp",
        ] {
            assert!(is_temporary(t), "{t}");
        }
        for f in [
            "checkpoint.json",
            LOCK,
            ".hidden",
            ".a.1-x.tmp",
            "archive.csv.1-2.tmp",
            ".1-2",
        ] {
            assert!(!is_temporary(f), "{f}");
        }
    }

    #[test]
    fn the_lock_is_shared_within_a_process_and_released_with_its_last_handle() {
        let dir = std::env::temp_dir().join(format!("wsm-lock-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(".checkpoint.json.1-0.tmp"), "").unwrap();
        let a = RunLock::acquire(&dir).unwrap();
        assert!(!dir.join(".checkpoint.json.1-0.tmp").exists(), "removed");
        let b = RunLock::acquire(&dir).unwrap();
        assert!(Arc::ptr_eq(&a.0, &b.0));
        let pid: u32 = std::fs::read_to_string(dir.join(LOCK))
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        assert_eq!(pid, std::process::id());
        drop((a, b));
        assert!(
            held_locks()
                .lock()
                .unwrap()
                .iter()
                .all(|w| w.strong_count() == 0)
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
