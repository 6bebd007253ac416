//! The run directory of a campaign: its file names, the outputs rewritten after every
//! batch (so that a long campaign can be watched while it runs) and the evaluation log.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use indicatif::ProgressBar;
use mtme::{BatchReport, CampaignObserver, LogRow};

use super::{ActivityEvaluator, CampaignOptimizer, StopRequest, results_of};
use crate::outputs::{self, EvaluationRow};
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
    let checkpoint_path = dir.join(CHECKPOINT);
    let checkpoint = if checkpoint_path.exists() {
        let state: mtme::CampaignState<CampaignOptimizer> = mtme::load_checkpoint(&checkpoint_path)
            .map_err(|e| {
                outputs::OutputError::Invalid(format!("{}: {e}", checkpoint_path.display()))
            })?;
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
/// batch to `evaluations.csv` and rewrites [`ARCHIVE_OUTPUTS`]; it moves the progress bar
/// per evaluation. A write that fails is reported on stderr and the campaign goes on
/// (evaluation rows that could not be appended are kept and appended with the next batch;
/// the checkpoint holds the archive in any case). It stops the campaign after the batch
/// when its [`StopRequest`] asks to.
pub struct RunWriter<'a> {
    dir: PathBuf,
    evaluator: &'a ActivityEvaluator,
    algorithm: &'static str,
    bar: ProgressBar,
    pending: Vec<EvaluationRow>,
    parameter_names: Vec<String>,
    /// The campaign's budget, shown in the report ([`RunWriter::with_budget`]).
    budget: Option<u64>,
    /// Asked after every batch ([`RunWriter::with_stop`]).
    stop: StopRequest,
    /// Every failed write so far.
    pub failures: Vec<String>,
}

impl<'a> RunWriter<'a> {
    /// A writer into `dir` for a campaign of `algorithm` on `evaluator`.
    pub fn new(
        dir: &Path,
        evaluator: &'a ActivityEvaluator,
        algorithm: &'static str,
        bar: ProgressBar,
    ) -> Self {
        RunWriter {
            dir: dir.to_path_buf(),
            evaluator,
            algorithm,
            bar,
            pending: Vec::new(),
            parameter_names: wbc::OPTIMISED_NAMES.iter().map(|n| n.to_string()).collect(),
            budget: None,
            stop: StopRequest::default(),
            failures: Vec::new(),
        }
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

    fn report(&mut self, message: String) {
        self.bar.suspend(|| eprintln!("warning: {message}"));
        self.failures.push(message);
    }
}

impl CampaignObserver<EvaluationRecord> for RunWriter<'_> {
    fn on_batch(&mut self, batch: &BatchReport<'_, EvaluationRecord>) -> ControlFlow<()> {
        self.pending.extend(evaluation_rows(self.evaluator, batch));
        let path = self.dir.join(EVALUATIONS);
        match outputs::append_evaluations(&path, &self.parameter_names, &self.pending) {
            Ok(()) => self.pending.clear(),
            Err(e) => self.report(format!(
                "{e} ({} evaluations kept in memory, retried after the next batch)",
                self.pending.len()
            )),
        }
        let results = results_of(self.evaluator, self.algorithm, batch.archive, batch.log);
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
        show_row(&self.bar, batch.row);
        if self.stop.requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    fn evaluation_done(&self) -> Option<Arc<dyn Fn() + Send + Sync>> {
        let bar = self.bar.clone();
        Some(Arc::new(move || bar.inc(1)))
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
                    "{n} evaluation rows could not be appended to {}; they were saved to {}",
                    path.display(),
                    rescue.display()
                ),
                Err(e) => format!(
                    "{n} evaluation rows could not be appended to {} nor saved to {} ({e})",
                    path.display(),
                    rescue.display()
                ),
            };
        self.pending.clear();
        self.report(message);
    }
}

/// Moves `bar` to the row's evaluation count and shows its fail rate and mean f_suit.
pub(crate) fn show_row(bar: &ProgressBar, row: &LogRow) {
    bar.set_position(row.evaluations);
    bar.set_message(format!(
        "fail rate {:.0} %, mean f_suit {}",
        100.0 * row.stats.fail_rate,
        row.stats
            .mean_cost
            .map_or("-".to_string(), |c| format!("{c:.3}"))
    ));
}
