//! `evaluations.csv`: every evaluation of a campaign, one row each, in the order the
//! optimiser was told them.
//!
//! The file is appended one whole batch at a time (one write, then `fsync`), so a reader
//! sees whole batches, except that a write cut short by a kill may leave a last line
//! without its newline ([`read_evaluations_csv`] ignores it). A resumed campaign first cuts
//! the file back to the rows of its checkpoint ([`truncate_evaluations`]) and then appends
//! again the same rows it regenerates, so the file matches the archive exactly.
//!
//! Columns ([`evaluation_header`]): [`EVALUATION_COLUMNS`], the evaluation's record
//! ([`EvaluationRecord::COLUMNS`], empty cells where not measured), `error`, then one per
//! optimised parameter. Columns are read by name: a log of an older binary (another
//! order, `NaN` for not measured, measures it did not have) still reads, and the first
//! append to it rewrites it in today's layout, so that a run directory of an older binary
//! resumes into one consistent file.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::atomic::write_atomic;
use super::error::OutputError;
use crate::results::{EvaluationRecord, Status};

/// The columns before the evaluation's record.
pub const EVALUATION_COLUMNS: [&str; 7] = [
    "evaluation",
    "batch",
    "task",
    "height_m",
    "bmi",
    "status",
    "f_suit",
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
    /// What the evaluation measured.
    #[serde(flatten)]
    pub record: EvaluationRecord,
    /// Why the evaluation failed (panic, non-finite cost), if it did.
    pub error: Option<String>,
    /// The optimised parameters in physical units.
    pub parameters: Vec<f64>,
}

/// The header of an `evaluations.csv` whose parameters are `parameter_names`.
pub fn evaluation_header(parameter_names: &[String]) -> Vec<&str> {
    let mut h: Vec<&str> = EVALUATION_COLUMNS.to_vec();
    h.extend(EvaluationRecord::COLUMNS);
    h.push("error");
    h.extend(parameter_names.iter().map(String::as_str));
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

/// Whether `header` is that of an evaluation log of parameters `parameter_names`, in
/// today's layout ([`evaluation_header`]) or an older binary's: the same columns, some
/// measures possibly missing, in another order, the parameters after `error` in order.
pub fn is_evaluation_header<'h>(
    header: impl Iterator<Item = &'h str> + Clone,
    parameter_names: &[String],
) -> bool {
    let want = evaluation_header(parameter_names);
    let known = header.clone().all(|c| want.contains(&c));
    let required = EVALUATION_COLUMNS
        .iter()
        .chain(&["error"])
        .all(|c| header.clone().any(|h| h == *c));
    let params: Vec<&str> = header
        .skip_while(|c| *c != "error")
        .skip(1)
        .filter(|c| !EvaluationRecord::COLUMNS.contains(c))
        .collect();
    known
        && required
        && params.len() == parameter_names.len()
        && params
            .iter()
            .zip(parameter_names)
            .all(|(a, b)| *a == b.as_str())
}

/// The CSV bytes of `rows` (with the header when `header`).
fn csv_bytes(
    parameter_names: &[String],
    rows: &[EvaluationRow],
    header: bool,
) -> Result<Vec<u8>, OutputError> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    if header {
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
            r.f_suit.to_string(),
        ];
        cells.extend(r.record.cells());
        cells.push(r.error.clone().unwrap_or_default());
        cells.extend(r.parameters.iter().map(f64::to_string));
        w.write_record(&cells)?;
    }
    w.into_inner()
        .map_err(|e| OutputError::Csv(csv::Error::from(e.into_error())))
}

/// Appends `rows` to the log at `path` (created with its header when missing), in one
/// write followed by `fsync`. A log in another layout (an older binary's) is first
/// rewritten in today's layout; one that is not this campaign's is refused.
pub fn append_evaluations(
    path: &Path,
    parameter_names: &[String],
    rows: &[EvaluationRow],
) -> Result<(), OutputError> {
    mtme::atomic::check_destination(path).map_err(|e| OutputError::Invalid(e.to_string()))?;
    let existing = existing_header(path)?;
    if let Some(h) = &existing {
        let want = evaluation_header(parameter_names);
        if h.iter().ne(want.iter().copied()) {
            if !is_evaluation_header(h.iter(), parameter_names) {
                return Err(OutputError::Invalid(format!(
                    "{}: not this campaign's evaluation log (header `{}`)",
                    path.display(),
                    h.iter().collect::<Vec<_>>().join(",")
                )));
            }
            // An older binary's layout: rewritten in today's, read by column name.
            let old = read_evaluations_csv(path)?;
            write_atomic(path, &csv_bytes(parameter_names, &old, true)?)?;
        }
    }
    let bytes = csv_bytes(parameter_names, rows, existing.is_none())?;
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
/// Columns are found by name, so a log of an older binary reads too: a measure it did not
/// have, an empty cell and `NaN` are all "not measured". The parameters are the columns
/// after `error` that are not measures.
pub fn read_evaluations_csv(path: &Path) -> Result<Vec<EvaluationRow>, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    let mut reader = csv::Reader::from_reader(complete.as_bytes());
    let headers = reader.headers()?.clone();
    let not_a_log = || {
        OutputError::Invalid(format!(
            "{}: not an evaluation log (header `{}`)",
            path.display(),
            headers.iter().collect::<Vec<_>>().join(",")
        ))
    };
    let index = |name: &str| headers.iter().position(|c| c == name);
    let prefix: Vec<usize> = EVALUATION_COLUMNS
        .iter()
        .map(|c| index(c))
        .collect::<Option<_>>()
        .ok_or_else(not_a_log)?;
    let error = index("error").ok_or_else(not_a_log)?;
    let params: Vec<usize> = (error + 1..headers.len())
        .filter(|&k| !EvaluationRecord::COLUMNS.contains(&&headers[k]))
        .collect();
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
        let cell = |k: usize| r.get(k).unwrap_or("");
        let num = |k: usize| -> Result<f64, OutputError> {
            cell(k)
                .parse::<f64>()
                .map_err(|_| bad(line, &headers[k], cell(k)))
        };
        let int = |i: usize| -> Result<u64, OutputError> {
            let k = prefix[i];
            cell(k)
                .parse::<u64>()
                .map_err(|_| bad(line, &headers[k], cell(k)))
        };
        let status: Status =
            serde_json::from_value(serde_json::Value::String(cell(prefix[5]).to_string()))
                .map_err(|_| bad(line, "status", cell(prefix[5])))?;
        let measures = EvaluationRecord::from_cells(|c| index(c).map(cell))
            .map_err(|c| bad(line, c, index(c).map_or("", cell)))?;
        rows.push(EvaluationRow {
            evaluation: int(0)?,
            batch: int(1)?,
            task: int(2)? as usize,
            height_m: num(prefix[3])?,
            bmi: num(prefix[4])?,
            status,
            f_suit: num(prefix[6])?,
            record: measures,
            error: (!cell(error).is_empty()).then(|| cell(error).to_string()),
            parameters: params.iter().map(|&k| num(k)).collect::<Result<_, _>>()?,
        });
    }
    Ok(rows)
}
