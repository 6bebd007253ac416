//! The archive as CSV and JSON, and the evaluation log as CSV.
//!
//! JSON holds the whole [`CampaignResults`] (curve included). JSON has no NaN or
//! infinity: serde_json writes them as `null`; [`read_archive_json`] reads a `null`
//! measure as `None` (not measured) and another `null` number as NaN.

use std::path::Path;

use serde::Deserialize;

use super::atomic::write_atomic;
use super::error::OutputError;
use crate::results::{CampaignResults, CurvePoint, EvaluationRecord, MorphologyResult, Status};

/// Writes one CSV row per morphology ([`archive_columns`]): `height_m, bmi, sex, weight`
/// (share of the workforce, empty without a reference population), `status, f_suit`, the
/// elite's record ([`EvaluationRecord::COLUMNS`], empty where not measured), one column
/// per parameter named by `parameter_names` (physical units), then `found_at` and
/// `settled_at` (empty while the verdict can change), then `label` and `why` (why a cell is not suitable, [`crate::labels`]; empty when suitable). Floats are
/// written in Rust's shortest round-trip form, so they parse back to the same values.
pub fn write_archive_csv(results: &CampaignResults, path: &Path) -> Result<(), OutputError> {
    let n_par = results.parameter_names.len();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(archive_columns(&results.parameter_names))?;
    for (i, m) in results.morphologies.iter().enumerate() {
        if m.parameters.len() != n_par {
            return Err(OutputError::Invalid(format!(
                "morphology {i} has {} parameters, {n_par} names",
                m.parameters.len()
            )));
        }
        let mut row: Vec<String> = [m.height_m, m.bmi].iter().map(f64::to_string).collect();
        row.push(sex_name(m.sex).to_string());
        row.push(m.weight.map(|w| w.to_string()).unwrap_or_default());
        row.push(m.status.as_str().to_string());
        row.push(
            crate::results::finite(m.f_suit)
                .map(|x| x.to_string())
                .unwrap_or_default(),
        );
        row.extend(m.record.cells());
        row.extend(m.parameters.iter().map(f64::to_string));
        row.push(m.found_at.to_string());
        row.push(m.settled_at.map(|n| n.to_string()).unwrap_or_default());
        row.push(m.label.map_or("", crate::labels::Label::as_str).to_string());
        row.push(m.why.clone().unwrap_or_default());
        w.write_record(&row)?;
    }
    write_atomic(path, &finish(w)?)
}

/// The header of `archive.csv` for the parameters `parameter_names`.
pub fn archive_columns(parameter_names: &[String]) -> Vec<&str> {
    let mut h = vec!["height_m", "bmi", "sex", "weight", "status", "f_suit"];
    h.extend(EvaluationRecord::COLUMNS);
    h.extend(parameter_names.iter().map(String::as_str));
    h.extend(["found_at", "settled_at", "label", "why"]);
    h
}

/// Writes the whole `results` as pretty JSON (what [`read_archive_json`] reads).
pub fn write_archive_json(results: &CampaignResults, path: &Path) -> Result<(), OutputError> {
    let mut bytes = serde_json::to_vec_pretty(results)?;
    bytes.push(b'\n');
    write_atomic(path, &bytes)
}

/// Reads an `archive.json` written by [`write_archive_json`]; `null` numbers become NaN.
pub fn read_archive_json(path: &Path) -> Result<CampaignResults, OutputError> {
    let bytes = std::fs::read(path).map_err(|e| OutputError::io(path, e))?;
    let raw: RawResults = serde_json::from_slice(&bytes).map_err(|e| {
        OutputError::Invalid(format!("{}: not a readable archive: {e}", path.display()))
    })?;
    Ok(raw.into())
}

/// Columns of `log.csv`, in order.
pub const LOG_COLUMNS: [&str; 13] = [
    "batch",
    "evaluations",
    "batch_evaluations",
    "improvements",
    "errors",
    "t_size",
    "filled",
    "fill_ratio",
    "fail_rate",
    "mean_cost",
    "median_cost",
    "p5_cost",
    "p95_cost",
];

/// Writes the evaluation log, one row per batch and one column per field, the archive
/// statistics flattened: `batch, evaluations, batch_evaluations, improvements, errors,
/// t_size, filled, fill_ratio, fail_rate, mean_cost, median_cost, p5_cost, p95_cost`
/// (`None` as an empty cell).
pub fn write_log_csv(rows: &[mtme::LogRow], path: &Path) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(LOG_COLUMNS)?;
    for row in rows {
        // Exhaustive destructuring: a new field fails to compile here instead of being lost.
        let mtme::LogRow {
            batch,
            evaluations,
            batch_evaluations,
            improvements,
            errors,
            t_size,
            stats,
        } = row;
        let mtme::ArchiveStats {
            filled,
            fill_ratio,
            fail_rate,
            mean_cost,
            median_cost,
            p5_cost,
            p95_cost,
        } = stats;
        let opt = |v: &Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        w.write_record([
            batch.to_string(),
            evaluations.to_string(),
            batch_evaluations.to_string(),
            improvements.to_string(),
            errors.to_string(),
            t_size.map(|t| t.to_string()).unwrap_or_default(),
            filled.to_string(),
            fill_ratio.to_string(),
            fail_rate.to_string(),
            opt(mean_cost),
            opt(median_cost),
            opt(p5_cost),
            opt(p95_cost),
        ])?;
    }
    write_atomic(path, &finish(w)?)
}

/// Reads a `log.csv` written by [`write_log_csv`] (empty cells are `None`).
pub fn read_log_csv(path: &Path) -> Result<Vec<mtme::LogRow>, OutputError> {
    let mut reader = csv::Reader::from_path(path)?;
    let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
    if header != LOG_COLUMNS {
        return Err(OutputError::Invalid(format!(
            "{}: unexpected header `{}` (expected {})",
            path.display(),
            header.join(","),
            LOG_COLUMNS.join(",")
        )));
    }
    let mut rows = Vec::new();
    for record in reader.records() {
        let r = record?;
        let line = r.position().map_or(0, |p| p.line());
        let bad = |k: usize, what: &str| {
            OutputError::Invalid(format!(
                "{}:{line}: `{}` is not {what} ({})",
                path.display(),
                &r[k],
                LOG_COLUMNS[k]
            ))
        };
        let int = |k: usize| r[k].parse::<u64>().map_err(|_| bad(k, "an integer"));
        let opt = |k: usize| -> Result<Option<f64>, OutputError> {
            if r[k].is_empty() {
                return Ok(None);
            }
            r[k].parse().map(Some).map_err(|_| bad(k, "a number"))
        };
        let num = |k: usize| Ok::<f64, OutputError>(opt(k)?.unwrap_or(f64::NAN));
        rows.push(mtme::LogRow {
            batch: int(0)?,
            evaluations: int(1)?,
            batch_evaluations: int(2)? as usize,
            improvements: int(3)? as usize,
            errors: int(4)? as usize,
            t_size: if r[5].is_empty() {
                None
            } else {
                Some(int(5)? as usize)
            },
            stats: mtme::ArchiveStats {
                filled: int(6)? as usize,
                fill_ratio: num(7)?,
                fail_rate: num(8)?,
                mean_cost: opt(9)?,
                median_cost: opt(10)?,
                p5_cost: opt(11)?,
                p95_cost: opt(12)?,
            },
        });
    }
    Ok(rows)
}

fn finish(w: csv::Writer<Vec<u8>>) -> Result<Vec<u8>, OutputError> {
    w.into_inner()
        .map_err(|e| OutputError::Csv(csv::Error::from(e.into_error())))
}

/// A number that may be `null` (NaN or infinity written by serde_json).
fn num(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// Mirror of [`CampaignResults`] accepting `null` numbers.
#[derive(Deserialize)]
struct RawResults {
    scenario: String,
    algorithm: String,
    heights: Vec<Option<f64>>,
    bmis: Vec<Option<f64>>,
    morphologies: Vec<RawMorphology>,
    #[serde(default)]
    grids: Vec<crate::results::Grid>,
    #[serde(default)]
    workforce: Option<crate::results::Workforce>,
    parameter_names: Vec<String>,
    parameter_ranges: Vec<[Option<f64>; 2]>,
    curve: Vec<RawCurvePoint>,
}

#[derive(Deserialize)]
struct RawMorphology {
    height_m: Option<f64>,
    bmi: Option<f64>,
    #[serde(default)]
    sex: dhm::Sex,
    #[serde(default)]
    weight: Option<f64>,
    status: Status,
    f_suit: Option<f64>,
    #[serde(flatten)]
    record: EvaluationRecord,
    parameters: Vec<Option<f64>>,
    found_at: u64,
    #[serde(default)]
    label: Option<crate::labels::Label>,
    #[serde(default)]
    why: Option<String>,
    #[serde(default)]
    settled_at: Option<u64>,
}

#[derive(Deserialize)]
struct RawCurvePoint {
    evaluations: u64,
    fail_rate: Option<f64>,
    mean_f_suit: Option<f64>,
}

impl From<RawResults> for CampaignResults {
    fn from(r: RawResults) -> Self {
        let nums = |v: Vec<Option<f64>>| v.into_iter().map(num).collect::<Vec<_>>();
        CampaignResults {
            scenario: r.scenario,
            algorithm: r.algorithm,
            heights: nums(r.heights),
            bmis: nums(r.bmis),
            morphologies: r
                .morphologies
                .into_iter()
                .map(|m| MorphologyResult {
                    height_m: num(m.height_m),
                    bmi: num(m.bmi),
                    sex: m.sex,
                    weight: m.weight,
                    status: m.status,
                    f_suit: num(m.f_suit),
                    record: m.record,
                    parameters: nums(m.parameters),
                    found_at: m.found_at,
                    label: m.label,
                    why: m.why,
                    settled_at: m.settled_at,
                })
                .collect(),
            grids: r.grids,
            workforce: r.workforce,
            parameter_names: r.parameter_names,
            parameter_ranges: r
                .parameter_ranges
                .into_iter()
                .map(|[a, b]| [num(a), num(b)])
                .collect(),
            curve: r
                .curve
                .into_iter()
                .map(|c| CurvePoint {
                    evaluations: c.evaluations,
                    fail_rate: num(c.fail_rate),
                    mean_f_suit: num(c.mean_f_suit),
                })
                .collect(),
        }
    }
}

/// `male` / `female`, as scenario files write it.
pub fn sex_name(sex: dhm::Sex) -> &'static str {
    match sex {
        dhm::Sex::Male => "male",
        dhm::Sex::Female => "female",
    }
}
