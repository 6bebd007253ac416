//! `evaluations.csv`: every evaluation of a campaign, one row each, in the order the
//! optimiser was told them.
//!
//! The file is appended one whole batch at a time (one write, then `fsync`), so a reader
//! sees whole batches, except that a write cut short by a kill may leave a last line
//! without its newline ([`read_evaluations_csv`] ignores it). A resumed campaign first cuts
//! the file back to the rows of its checkpoint ([`truncate_evaluations`]) and then appends
//! again the same rows it regenerates, so the file matches the archive exactly.
//!
//! Columns: [`EVALUATION_COLUMNS`], one per optimised parameter, then [`REBA_COLUMNS`].
//! A log written before REBA was computed (no [`REBA_COLUMNS`]) still reads (REBA NaN),
//! and the first append to it rewrites it with the REBA columns (its rows NaN there), so
//! that a run directory of an older binary resumes into one consistent file.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::atomic::write_atomic;
use super::error::OutputError;
use crate::results::Status;

/// The columns before the parameters (whose names follow, then nothing).
pub const EVALUATION_COLUMNS: [&str; 16] = [
    "evaluation",
    "batch",
    "task",
    "height_m",
    "bmi",
    "status",
    "f_suit",
    "f_perf",
    "f_ergo",
    "eps_p",
    "eps_r",
    "termination",
    "simulated",
    "belt_contact_time",
    "belt_peak_force",
    "error",
];

/// The columns after the parameters: the REBA summary of the evaluation
/// ([`crate::reba::RebaSummary`]; NaN when not measured).
pub const REBA_COLUMNS: [&str; 4] = [
    "reba_peak",
    "reba_mean",
    "reba_continuous_peak",
    "reba_continuous_mean",
];

/// One evaluation of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationRow {
    /// 1-based index of the evaluation in the campaign.
    pub evaluation: u64,
    /// Batch index, from 0.
    pub batch: u64,
    /// Task (morphology) index.
    pub task: usize,
    /// Stature [m].
    pub height_m: f64,
    /// BMI [kg/m²].
    pub bmi: f64,
    /// Outcome class.
    pub status: Status,
    /// f_suit (the optimised cost).
    pub f_suit: f64,
    /// f_perf (NaN when the activity ended early).
    pub f_perf: f64,
    /// f_ergo.
    pub f_ergo: f64,
    /// ε_p [m] (NaN when never on a hole).
    pub eps_p: f64,
    /// ε_r [deg].
    pub eps_r: f64,
    /// Early-termination reason, if any.
    pub termination: Option<String>,
    /// Simulated time [s].
    pub simulated: f64,
    /// How long the upper body or the tool touched the belt [s].
    pub belt_contact_time: f64,
    /// Largest belt contact force [N].
    pub belt_peak_force: f64,
    /// Peak discrete REBA score (NaN: no sample, or a log from before REBA).
    pub reba_peak: f64,
    /// Time-weighted mean discrete REBA score.
    pub reba_mean: f64,
    /// Peak continuous REBA.
    pub reba_continuous_peak: f64,
    /// Time-weighted mean continuous REBA.
    pub reba_continuous_mean: f64,
    /// Why the evaluation failed (panic, non-finite cost), if it did.
    pub error: Option<String>,
    /// The optimised parameters in physical units.
    pub parameters: Vec<f64>,
}

/// The header of an evaluation log whose optimised parameters are `parameter_names`.
pub fn evaluation_header(parameter_names: &[String]) -> Vec<&str> {
    let mut h: Vec<&str> = EVALUATION_COLUMNS.to_vec();
    h.extend(parameter_names.iter().map(String::as_str));
    h.extend(REBA_COLUMNS);
    h
}

/// The header of the log at `path` (`None` when the file is missing or empty).
fn existing_header(path: &Path) -> Result<Option<csv::StringRecord>, OutputError> {
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(OutputError::io(path, e)),
    };
    let mut reader = csv::Reader::from_reader(std::io::BufReader::new(file));
    let h = reader.headers()?.clone();
    Ok((!h.is_empty()).then_some(h))
}

/// Rewrites (atomically) a log written before REBA was computed with the
/// [`REBA_COLUMNS`] appended, `NaN` in its rows; its other cells are kept as they are.
/// A last line without its newline (a cut write) is dropped.
fn add_reba_columns(path: &Path) -> Result<(), OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let complete = text.rfind('\n').map_or("", |i| &text[..=i]);
    let mut reader = csv::Reader::from_reader(complete.as_bytes());
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = reader.headers()?.clone();
    h.extend(REBA_COLUMNS);
    w.write_record(&h)?;
    for record in reader.records() {
        let mut r = record?;
        r.extend(REBA_COLUMNS.map(|_| "NaN"));
        w.write_record(&r)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Csv(csv::Error::from(e.into_error())))?;
    write_atomic(path, &bytes)
}

/// Appends `rows` to the log at `path` (created with its header when missing), in one
/// write followed by `fsync`. A log without the [`REBA_COLUMNS`] (an older binary's) is
/// first rewritten with them; one whose header is neither is refused.
pub fn append_evaluations(
    path: &Path,
    parameter_names: &[String],
    rows: &[EvaluationRow],
) -> Result<(), OutputError> {
    mtme::atomic::check_destination(path).map_err(|e| OutputError::Invalid(e.to_string()))?;
    let existing = existing_header(path)?;
    if let Some(h) = &existing {
        let want = evaluation_header(parameter_names);
        let old = &want[..want.len() - REBA_COLUMNS.len()];
        if h.iter().eq(old.iter().copied()) {
            add_reba_columns(path)?;
        } else if h.iter().ne(want.iter().copied()) {
            return Err(OutputError::Invalid(format!(
                "{}: not this campaign's evaluation log (header `{}`)",
                path.display(),
                h.iter().collect::<Vec<_>>().join(",")
            )));
        }
    }
    let exists = existing.is_some();
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    if !exists {
        w.write_record(evaluation_header(parameter_names))?;
    }
    for r in rows {
        if r.parameters.len() != parameter_names.len() {
            return Err(OutputError::Invalid(format!(
                "evaluation {} has {} parameters, {} names",
                r.evaluation,
                r.parameters.len(),
                parameter_names.len()
            )));
        }
        let mut cells = vec![
            r.evaluation.to_string(),
            r.batch.to_string(),
            r.task.to_string(),
            r.height_m.to_string(),
            r.bmi.to_string(),
            r.status.as_str().to_string(),
        ];
        cells.extend([r.f_suit, r.f_perf, r.f_ergo, r.eps_p, r.eps_r].map(|x| x.to_string()));
        cells.push(r.termination.clone().unwrap_or_default());
        cells.extend([r.simulated, r.belt_contact_time, r.belt_peak_force].map(|x| x.to_string()));
        cells.push(r.error.clone().unwrap_or_default());
        cells.extend(r.parameters.iter().map(f64::to_string));
        cells.extend(
            [
                r.reba_peak,
                r.reba_mean,
                r.reba_continuous_peak,
                r.reba_continuous_mean,
            ]
            .map(|x| x.to_string()),
        );
        w.write_record(&cells)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Csv(csv::Error::from(e.into_error())))?;
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| OutputError::io(path, e))?;
    let before = file.metadata().map_err(|e| OutputError::io(path, e))?.len();
    file.write_all(&bytes)
        .and_then(|()| file.sync_data())
        .map_err(|e| {
            // All or nothing: a write cut short (a full disk) is taken back, so that the
            // rows are appended whole by the next attempt, not after a torn row.
            let _ = file.set_len(before);
            OutputError::io(path, e)
        })
}

/// Cuts the log at `path` back to its header and first `n` rows (atomically); a missing
/// file stays missing. Errors if the file holds fewer than `n` complete rows.
pub fn truncate_evaluations(path: &Path, n: u64) -> Result<(), OutputError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(OutputError::io(path, e)),
    };
    let keep = (n as usize).saturating_add(1);
    let mut end = 0;
    let mut lines = 0;
    for (i, b) in text.bytes().enumerate() {
        if lines == keep {
            break;
        }
        if b == b'\n' {
            lines += 1;
            end = i + 1;
        }
    }
    if lines < keep {
        return Err(OutputError::Invalid(format!(
            "{}: {} evaluations, the checkpoint has {n}",
            path.display(),
            lines.saturating_sub(1)
        )));
    }
    if end == text.len() {
        return Ok(());
    }
    write_atomic(path, &text.as_bytes()[..end])
}

/// Reads an `evaluations.csv`; a last line without its newline (a cut write) is ignored.
/// A log without the [`REBA_COLUMNS`] (written before REBA was computed) reads with NaN
/// REBA values; an empty REBA cell is NaN too.
pub fn read_evaluations_csv(path: &Path) -> Result<Vec<EvaluationRow>, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    let mut reader = csv::Reader::from_reader(complete.as_bytes());
    let headers = reader.headers()?.clone();
    let n_base = EVALUATION_COLUMNS.len();
    if headers.len() < n_base || headers.iter().take(n_base).ne(EVALUATION_COLUMNS) {
        return Err(OutputError::Invalid(format!(
            "{}: not an evaluation log (header `{}`)",
            path.display(),
            headers.iter().collect::<Vec<_>>().join(",")
        )));
    }
    let with_reba = headers.len() >= n_base + REBA_COLUMNS.len()
        && headers
            .iter()
            .skip(headers.len() - REBA_COLUMNS.len())
            .eq(REBA_COLUMNS);
    let n_params = headers.len() - n_base - if with_reba { REBA_COLUMNS.len() } else { 0 };
    let bad = |line: u64, what: &str, cell: &str| {
        OutputError::Invalid(format!(
            "{}:{line}: `{cell}` is not a valid {what}",
            path.display()
        ))
    };
    let mut rows = Vec::new();
    for record in reader.records() {
        let r = record?;
        let line = r.position().map_or(0, |p| p.line());
        let num = |k: usize| -> Result<f64, OutputError> {
            r[k].parse::<f64>()
                .map_err(|_| bad(line, EVALUATION_COLUMNS[k.min(n_base - 1)], &r[k]))
        };
        let int = |k: usize| -> Result<u64, OutputError> {
            r[k].parse::<u64>()
                .map_err(|_| bad(line, EVALUATION_COLUMNS[k], &r[k]))
        };
        let text = |k: usize| (!r[k].is_empty()).then(|| r[k].to_string());
        let reba = |k: usize| -> Result<f64, OutputError> {
            if !with_reba {
                return Ok(f64::NAN);
            }
            let i = n_base + n_params + k;
            let cell = r.get(i).unwrap_or("");
            if cell.is_empty() {
                return Ok(f64::NAN);
            }
            cell.parse::<f64>()
                .map_err(|_| bad(line, REBA_COLUMNS[k], cell))
        };
        let status: Status = serde_json::from_value(serde_json::Value::String(r[5].to_string()))
            .map_err(|_| bad(line, "status", &r[5]))?;
        rows.push(EvaluationRow {
            evaluation: int(0)?,
            batch: int(1)?,
            task: int(2)? as usize,
            height_m: num(3)?,
            bmi: num(4)?,
            status,
            f_suit: num(6)?,
            f_perf: num(7)?,
            f_ergo: num(8)?,
            eps_p: num(9)?,
            eps_r: num(10)?,
            termination: text(11),
            simulated: num(12)?,
            belt_contact_time: num(13)?,
            belt_peak_force: num(14)?,
            reba_peak: reba(0)?,
            reba_mean: reba(1)?,
            reba_continuous_peak: reba(2)?,
            reba_continuous_mean: reba(3)?,
            error: text(15),
            parameters: (n_base..n_base + n_params)
                .map(num)
                .collect::<Result<_, _>>()?,
        });
    }
    Ok(rows)
}
