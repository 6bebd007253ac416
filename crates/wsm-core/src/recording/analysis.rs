//! The `/analysis` channel: one JSON message ([`AnalysisMessage`], schema
//! [`SCHEMA_NAME`], JSON Schema encoding) per sample, for Foxglove's Plot panel, e.g.
//! `/analysis.back_flexion_deg`, `/analysis.lumbar.flexion`,
//! `/analysis.joint_effort.right_shoulder`.

use std::collections::BTreeMap;
use std::sync::Arc;

use foxglove::{Context, RawChannel, Schema};
use serde::{Deserialize, Serialize};
use serde_json::json;

use super::TOPIC_ANALYSIS;
use crate::activity::TimeSeries;

/// Name of the JSON schema of `/analysis`.
pub const SCHEMA_NAME: &str = "wsm.Analysis";

/// Normalised lumbar (L5/S1) torques, τ / τ_max.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lumbar {
    /// Flexion (+) / extension (−).
    pub flexion: f64,
    /// Lateral bending.
    pub lateral_bending: f64,
    /// Axial rotation.
    pub axial_rotation: f64,
}

/// A point or vector in the world [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Xyz {
    /// x (forward).
    pub x: f64,
    /// y (left).
    pub y: f64,
    /// z (up).
    pub z: f64,
}

/// One `/analysis` message (the series of [method §8.5](../../../../docs/method.md#85-time-series-of-one-behaviour) at one sample).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalysisMessage {
    /// Time [s].
    pub t: f64,
    /// Back flexion (REBA trunk flexion) [deg].
    pub back_flexion_deg: f64,
    /// CoM stability margin to the support polygon's front edge [m].
    pub com_margin_m: f64,
    /// Distance of the controlled frame to its reference [m].
    pub tracking_error_m: f64,
    /// Normal force between the belt and the upper body or the tool [N].
    pub belt_force_n: f64,
    /// Normalised lumbar torques.
    pub lumbar: Lumbar,
    /// Centre of mass [m].
    pub com: Xyz,
    /// Per anatomical joint, max over its DoFs of |τ| / τ_max.
    pub joint_effort: BTreeMap<String, f64>,
    /// Mean of `joint_effort` over the joints (the integrand of f_ergo).
    pub joint_effort_mean: f64,
}

/// JSON Schema (draft 2020-12) of [`AnalysisMessage`].
pub fn json_schema() -> serde_json::Value {
    let num = json!({ "type": "number" });
    let obj = |keys: &[&str]| {
        let props: serde_json::Map<String, serde_json::Value> =
            keys.iter().map(|k| (k.to_string(), num.clone())).collect();
        json!({ "type": "object", "properties": props, "required": keys })
    };
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": SCHEMA_NAME,
        "type": "object",
        "properties": {
            "t": num,
            "back_flexion_deg": num,
            "com_margin_m": num,
            "tracking_error_m": num,
            "belt_force_n": num,
            "lumbar": obj(&["flexion", "lateral_bending", "axial_rotation"]),
            "com": obj(&["x", "y", "z"]),
            "joint_effort": { "type": "object", "additionalProperties": num },
            "joint_effort_mean": num,
        },
        "required": ["t", "back_flexion_deg", "com_margin_m", "tracking_error_m", "belt_force_n", "lumbar",
                     "com", "joint_effort", "joint_effort_mean"],
    })
}

/// The message of sample `i` of `s`.
pub fn sample(s: &TimeSeries, i: usize) -> AnalysisMessage {
    let [fl, lb, ar] = s.lumbar[i];
    let [x, y, z] = s.com[i];
    let effort = &s.joint_effort[i];
    let mean = if effort.is_empty() {
        0.0
    } else {
        effort.iter().sum::<f64>() / effort.len() as f64
    };
    AnalysisMessage {
        t: s.t[i],
        back_flexion_deg: s.back_flexion[i],
        com_margin_m: s.com_margin[i],
        tracking_error_m: s.tracking_error[i],
        belt_force_n: s.belt_force.get(i).copied().unwrap_or(0.0),
        lumbar: Lumbar {
            flexion: fl,
            lateral_bending: lb,
            axial_rotation: ar,
        },
        com: Xyz { x, y, z },
        joint_effort: s
            .joint_names
            .iter()
            .cloned()
            .zip(effort.iter().copied())
            .collect(),
        joint_effort_mean: mean,
    }
}

/// The `/analysis` channel (json messages) on `ctx`.
pub(super) fn channel(ctx: &Arc<Context>) -> Result<Arc<RawChannel>, foxglove::FoxgloveError> {
    let schema = serde_json::to_vec(&json_schema()).expect("a JSON value serialises");
    ctx.channel_builder(TOPIC_ANALYSIS)
        .message_encoding("json")
        .schema(Schema::new(SCHEMA_NAME, "jsonschema", schema))
        .build_raw()
}

/// Encoded message of sample `i`.
pub(super) fn encode(s: &TimeSeries, i: usize) -> Vec<u8> {
    serde_json::to_vec(&sample(s, i)).expect("an analysis message serialises")
}
