//! The recording of an evaluation of a scenario: its workstation drawn as boxes, its tool,
//! and [`evaluate_and_record`], the one place that evaluates a behaviour with its time
//! series and writes its MCAP (what `wsm simulate --record`, a campaign's best-behaviour
//! recordings and the Python `evaluate(..., record=)` use).

use std::path::{Path, PathBuf};

use super::{RecordingError, StaticBox, ToolGeometry, write_mcap};
use crate::activity::evaluate::{EvalOptions, Outcome, evaluate};
use crate::activity::world::workstation_boxes;
use crate::scenario::Scenario;

/// The workstation of `s` as drawable boxes (belt grey, panel blue, holder brown).
pub fn workstation(s: &Scenario) -> Vec<StaticBox> {
    workstation_boxes(s)
        .into_iter()
        .map(|(name, c, h)| StaticBox {
            name: name.to_string(),
            center: [c.x, c.y, c.z],
            half_extents: [h.x, h.y, h.z],
            rgba: match name {
                "conveyor" => [0.45, 0.45, 0.5, 1.0],
                "panel" => [0.3, 0.45, 0.75, 0.8],
                _ => [0.55, 0.4, 0.25, 1.0],
            },
        })
        .collect()
}

/// The tool of `s` as drawn in recordings.
pub fn tool(s: &Scenario) -> ToolGeometry {
    ToolGeometry {
        radius: s.tool.radius,
        tip_offset: s.tool.tip_offset,
    }
}

/// Why [`evaluate_and_record`] failed.
#[derive(Debug, thiserror::Error)]
pub enum EvaluateError {
    /// The morphology or the scenario cannot be evaluated.
    #[error("{0}")]
    Invalid(String),
    /// The recording could not be written (the source names the file).
    #[error("{source}")]
    Recording {
        /// The recording's path.
        path: PathBuf,
        /// Why.
        source: RecordingError,
    },
}

/// Evaluates controller parameters `params` for morphology `morph` on `s`; keeps the time
/// series when `series` or `record` asks for it, and writes the MCAP recording to
/// `record`.
pub fn evaluate_and_record(
    s: &Scenario,
    morph: &dhm::Morphology,
    params: &wbc::ControllerParams,
    series: bool,
    record: Option<&Path>,
) -> Result<Outcome, EvaluateError> {
    if let Some(path) = record {
        // Refuse a device, a pipe or a link before spending an evaluation on it.
        mtme::atomic::check_destination(path).map_err(|e| EvaluateError::Recording {
            path: path.to_path_buf(),
            source: RecordingError::Io {
                path: path.to_path_buf(),
                source: std::io::Error::other(format!(
                    "not a regular file ({}); refusing to replace it",
                    e.kind
                )),
            },
        })?;
    }
    let opts = EvalOptions {
        series: series || record.is_some(),
    };
    let outcome = evaluate(s, morph, params, opts).map_err(EvaluateError::Invalid)?;
    if let (Some(path), Some(ts)) = (record, &outcome.series) {
        let model = dhm::build_human(morph).map_err(|e| EvaluateError::Invalid(e.to_string()))?;
        write_mcap(path, &model, &workstation(s), Some(&tool(s)), ts).map_err(|source| {
            EvaluateError::Recording {
                path: path.to_path_buf(),
                source,
            }
        })?;
    }
    Ok(outcome)
}
