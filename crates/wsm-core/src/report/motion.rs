//! The motion of every cell's best behaviour, for the report's 3D viewer.
//!
//! **Kept** ([`MOTIONS`] in the run directory, gzip-compressed JSON): at the end of a
//! campaign every elite is replayed once (an evaluation is deterministic, so the replay is
//! the behaviour the archive holds) and its [`crate::activity::TimeSeries`] is reduced to
//! a [`CellMotion`]: the configuration q (pelvis pose and the 46 joint angles) at
//! [`RATE_HZ`], each channel quantised to 16 bits over its own range in that behaviour
//! (an angle spanning 2 rad is kept to 1.5·10⁻⁵ rad), the normalised joint efforts, the
//! series the report plots, and the tool: where it rests before the grasp and where it sits
//! in the hand after it (the weld, constant from the grasp on).
//!
//! **Shown** ([`viewer_json`]): for the report, the stored angles go through dhm's forward
//! kinematics again; every segment's world pose, the tool's pose and every segment's
//! effort go into the page as 16-bit integers (positions in 0.1 mm, quaternions × 32767),
//! frame-to-frame differences per channel, gzip-compressed, base64 — the page's script
//! undoes that with the browser's own `DecompressionStream` and draws on a `<canvas>`
//! ([`VIEWER_JS`], no library). A behaviour that no longer matches its cell's elite (the
//! archive changed after the motions were kept, e.g. a resumed campaign still running) is
//! left out.

use std::io::{Read, Write};
use std::path::Path;

use flate2::Compression;
use flate2::read::GzDecoder;
use flate2::write::GzEncoder;
use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::activity::evaluate::params_from_genome;
use crate::activity::series::TimeSeries;
use crate::activity::world::workstation_boxes;
use crate::outputs::{OutputError, write_atomic};
use crate::results::{CampaignResults, MorphologyResult};
use crate::scenario::Scenario;

/// The motions' file in a run directory.
pub const MOTIONS: &str = "motions.json.gz";
/// Frames kept per second of activity.
pub const RATE_HZ: f64 = 20.0;
/// The body that holds the tool.
pub const HAND_BODY: &str = "right_hand";
/// The series kept with a motion, in [`CellMotion::series`] channel order.
pub const SERIES: [&str; 5] = [
    "back_flexion_deg",
    "com_margin_m",
    "lumbar_flexion_torque_ratio",
    "reba",
    "tracking_error_m",
];
/// The viewer's script (a `<canvas>` 3D view, controls, series with a cursor).
pub const VIEWER_JS: &str = include_str!("viewer.js");
/// The viewer's style.
pub const VIEWER_CSS: &str = include_str!("viewer.css");

/// Channels of equal length quantised to 16 bits, each over its own range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantised {
    /// Lowest value of each channel.
    pub lo: Vec<f64>,
    /// Value of one quantisation step of each channel.
    pub step: Vec<f64>,
    /// Samples per channel.
    pub frames: usize,
    /// Channel-major codes (channel c, frame k at `c * frames + k`).
    pub data: Vec<u16>,
}

impl Quantised {
    /// Quantises `channels` (all of the same length; a non-finite value becomes the
    /// channel's lowest).
    pub fn encode(channels: &[Vec<f64>]) -> Quantised {
        let frames = channels.first().map_or(0, Vec::len);
        let mut q = Quantised {
            lo: Vec::with_capacity(channels.len()),
            step: Vec::with_capacity(channels.len()),
            frames,
            data: Vec::with_capacity(channels.len() * frames),
        };
        for c in channels {
            let finite = c.iter().copied().filter(|v| v.is_finite());
            let lo = finite.clone().fold(f64::INFINITY, f64::min);
            let hi = finite.fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
            let step = if hi > lo { (hi - lo) / 65535.0 } else { 1.0 };
            q.lo.push(lo);
            q.step.push(step);
            q.data.extend(c.iter().map(|&v| {
                if v.is_finite() {
                    ((v - lo) / step).round().clamp(0.0, 65535.0) as u16
                } else {
                    0
                }
            }));
        }
        q
    }

    /// Number of channels.
    pub fn channels(&self) -> usize {
        self.lo.len()
    }

    /// Value of channel `c` at frame `k`.
    pub fn value(&self, c: usize, k: usize) -> f64 {
        self.lo[c] + self.step[c] * f64::from(self.data[c * self.frames + k])
    }

    /// Whether the shape is consistent (every channel has `frames` codes).
    fn is_consistent(&self) -> bool {
        self.lo.len() == self.step.len() && self.data.len() == self.lo.len() * self.frames
    }
}

/// The kept motion of one cell's best behaviour.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellMotion {
    /// The morphology's index (task, as in the archive).
    pub index: usize,
    /// The behaviour's parameters in physical units (to match the archive's elite).
    pub parameters: Vec<f64>,
    /// Time of the first frame [s].
    pub t0: f64,
    /// Time between frames [s].
    pub dt: f64,
    /// Configuration q (nq channels: pelvis position, quaternion x y z w, joint angles).
    pub q: Quantised,
    /// Per anatomical joint (the model's `joints` order), max |τ| / τ_max over its DoFs.
    pub effort: Quantised,
    /// The [`SERIES`].
    pub series: Quantised,
    /// World pose of the tool before the grasp (x, y, z, qx, qy, qz, qw).
    pub tool_rest: [f64; 7],
    /// Time of the grasp [s].
    pub grasp_time: f64,
    /// Pose of the tool in the hand's frame from the grasp on (`None`: never grasped).
    pub hand_to_tool: Option<[f64; 7]>,
}

/// The kept motions of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Motions {
    /// Frames per second.
    pub rate_hz: f64,
    /// One per evaluated cell.
    pub cells: Vec<CellMotion>,
}

fn pose7(p: &Isometry3<f64>) -> [f64; 7] {
    let (t, r) = (p.translation.vector, p.rotation);
    [t.x, t.y, t.z, r.i, r.j, r.k, r.w]
}

fn iso(p: &[f64; 7]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(p[6], p[3], p[4], p[5])),
    )
}

/// Time of the grasp in scenario `s` (the end of settle, reach and grasp).
pub fn grasp_time(s: &Scenario) -> f64 {
    s.timeline.settle + s.timeline.reach + s.timeline.grasp
}

impl CellMotion {
    /// The motion of series `ts` (of the behaviour with `parameters` on morphology
    /// `index`), resampled to [`RATE_HZ`]. `None` when the series has no sample.
    pub fn from_series(
        index: usize,
        parameters: Vec<f64>,
        ts: &TimeSeries,
        tool_mass: f64,
        grasp_time: f64,
    ) -> Option<CellMotion> {
        let n = ts.t.len();
        if n == 0 || ts.q.len() != n || ts.tool_pose.len() != n || ts.body_poses.len() != n {
            return None;
        }
        let src_dt = if n > 1 { ts.t[1] - ts.t[0] } else { 1.0 };
        let stride = ((1.0 / RATE_HZ) / src_dt).round().max(1.0) as usize;
        let picks: Vec<usize> = (0..n).step_by(stride).collect();
        let chan = |len: usize, get: &dyn Fn(usize, usize) -> f64| -> Vec<Vec<f64>> {
            (0..len)
                .map(|c| picks.iter().map(|&k| get(c, k)).collect())
                .collect()
        };
        let nq = ts.q[0].len();
        let nj = ts.joint_effort.first().map_or(0, Vec::len);
        let reba = crate::reba::reba_series(ts.postures(), &crate::reba::tool_task(tool_mass));
        let at = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(f64::NAN);
        let series = chan(SERIES.len(), &|c, k| match c {
            0 => at(&ts.back_flexion, k),
            1 => at(&ts.com_margin, k),
            2 => ts.lumbar.get(k).map_or(f64::NAN, |l| l[0]),
            3 => reba.get(k).map_or(f64::NAN, |&r| f64::from(r)),
            _ => at(&ts.tracking_error, k),
        });
        let hand = ts.body_names.iter().position(|b| b == HAND_BODY);
        // The weld is made at the grasp step; a sample a little later sees it.
        let after = ts.t.iter().position(|&t| t > grasp_time + 0.01);
        let hand_to_tool = match (hand, after) {
            (Some(h), Some(k)) => Some(pose7(&(ts.body_poses[k][h].inverse() * ts.tool_pose[k]))),
            _ => None,
        };
        Some(CellMotion {
            index,
            parameters,
            t0: ts.t[0],
            dt: src_dt * stride as f64,
            q: Quantised::encode(&chan(nq, &|c, k| ts.q[k][c])),
            effort: Quantised::encode(&chan(nj, &|c, k| {
                ts.joint_effort
                    .get(k)
                    .and_then(|e| e.get(c))
                    .copied()
                    .unwrap_or(0.0)
            })),
            series: Quantised::encode(&series),
            tool_rest: pose7(&ts.tool_pose[0]),
            grasp_time,
            hand_to_tool,
        })
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.q.frames
    }

    /// Time of frame `k` [s].
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + self.dt * k as f64
    }

    /// The configuration at frame `k` (the pelvis quaternion renormalised).
    pub fn configuration(&self, k: usize) -> DVector<f64> {
        let mut q = DVector::from_iterator(
            self.q.channels(),
            (0..self.q.channels()).map(|c| self.q.value(c, k)),
        );
        if q.len() >= 7 {
            let norm = q.rows(3, 4).norm();
            if norm > 0.0 {
                q.rows_mut(3, 4).unscale_mut(norm);
            }
        }
        q
    }

    /// World pose of the tool's handle at frame `k`, given the hand's world pose then.
    pub fn tool_pose(&self, k: usize, hand: &Isometry3<f64>) -> Isometry3<f64> {
        match &self.hand_to_tool {
            Some(h) if self.time(k) > self.grasp_time => hand * iso(h),
            _ => iso(&self.tool_rest),
        }
    }

    /// Whether the stored arrays fit `model` (nq channels, one effort per joint).
    fn fits(&self, model: &dhm::Model) -> bool {
        self.q.channels() == model.nq()
            && self.effort.channels() == model.joints.len()
            && self.series.channels() == SERIES.len()
            && self.q.is_consistent()
            && self.effort.is_consistent()
            && self.series.is_consistent()
            && self.effort.frames == self.q.frames
            && self.series.frames == self.q.frames
            && self.dt > 0.0
    }
}

/// What [`replay_elites`] did.
#[derive(Debug, Clone, Default)]
pub struct ReplayStats {
    /// Elites replayed.
    pub replayed: usize,
    /// Wall time of the replays [s].
    pub seconds: f64,
    /// Messages of the replays that failed.
    pub failures: Vec<String>,
}

/// Replays every elite `(index, morphology, genome)` of a campaign of `s` (in parallel on
/// the current rayon pool) and returns their motions, in the order given.
pub fn replay_elites(
    s: &Scenario,
    elites: &[(usize, dhm::Morphology, Vec<f64>)],
) -> (Motions, ReplayStats) {
    let start = std::time::Instant::now();
    let results: Vec<Result<CellMotion, String>> = elites
        .par_iter()
        .map(|(index, morph, genome)| {
            let params = params_from_genome(s, genome);
            let outcome = crate::recording::evaluate_and_record(s, morph, &params, true, None)
                .map_err(|e| format!("cell {index}: {e}"))?;
            let ts = outcome
                .series
                .ok_or_else(|| format!("cell {index}: no time series"))?;
            let physical = s.search.to_physical(genome).to_vec();
            CellMotion::from_series(*index, physical, &ts, s.tool.mass, grasp_time(s))
                .ok_or_else(|| format!("cell {index}: an empty time series"))
        })
        .collect();
    let mut stats = ReplayStats {
        replayed: elites.len(),
        ..Default::default()
    };
    let mut cells = Vec::new();
    for r in results {
        match r {
            Ok(c) => cells.push(c),
            Err(e) => stats.failures.push(e),
        }
    }
    stats.seconds = start.elapsed().as_secs_f64();
    (
        Motions {
            rate_hz: RATE_HZ,
            cells,
        },
        stats,
    )
}

/// Writes `motions` to `path` (gzip-compressed JSON, atomically); returns its size in
/// bytes.
pub fn write_motions(path: &Path, motions: &Motions) -> Result<usize, OutputError> {
    let json = serde_json::to_vec(motions)?;
    let bytes = gzip(&json).map_err(|e| OutputError::io(path, e))?;
    write_atomic(path, &bytes)?;
    Ok(bytes.len())
}

/// Reads the motions of `path`; `Ok(None)` when there is no such file.
pub fn read_motions(path: &Path) -> Result<Option<Motions>, OutputError> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(OutputError::io(path, e)),
    };
    let mut json = Vec::new();
    GzDecoder::new(&bytes[..])
        .read_to_end(&mut json)
        .map_err(|e| OutputError::io(path, e))?;
    serde_json::from_slice(&json)
        .map(Some)
        .map_err(|e| OutputError::Invalid(format!("{}: {e}", path.display())))
}

fn gzip(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut enc = GzEncoder::new(Vec::new(), Compression::best());
    enc.write_all(bytes)?;
    enc.finish()
}

/// Standard base64 (RFC 4648, with padding).
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(A[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Round to 4 decimals for the page (`null` when not finite).
fn r4(v: f64) -> Value {
    if v.is_finite() {
        json!((v * 1e4).round() / 1e4)
    } else {
        Value::Null
    }
}

/// The phases of the timeline of `s`: (name, start, end) [s].
pub fn phases(s: &Scenario) -> Vec<(String, f64, f64)> {
    let tl = &s.timeline;
    let mut out = Vec::new();
    let mut t = 0.0;
    let mut push = |name: String, d: f64, t: &mut f64| {
        out.push((name, *t, *t + d));
        *t += d;
    };
    push("settle".into(), tl.settle, &mut t);
    push("reach".into(), tl.reach, &mut t);
    push("grasp".into(), tl.grasp, &mut t);
    push("approach".into(), tl.approach, &mut t);
    push("insert".into(), tl.insert, &mut t);
    for k in 0..s.holes.len() {
        if k > 0 {
            push(format!("transfer {k}→{}", k + 1), tl.transfer, &mut t);
        }
        push(format!("hold {}", k + 1), tl.hold, &mut t);
    }
    out
}

/// The scene every cell shares: workstation boxes, holes, the feet area, the tool, the
/// timeline's phases.
fn scene_json(s: &Scenario) -> Value {
    let boxes: Vec<Value> = workstation_boxes(s)
        .into_iter()
        .map(|(name, c, h)| json!({"name": name, "c": [c.x, c.y, c.z], "h": [h.x, h.y, h.z]}))
        .collect();
    let holes: Vec<Value> = s
        .holes
        .iter()
        .map(|h| json!({"p": h.position, "n": h.normal}))
        .collect();
    let o = s.stance.origin;
    let (fx, fy) = (s.search.feet_x_root, s.search.feet_y_root);
    let phases: Vec<Value> = phases(s)
        .into_iter()
        .map(|(n, a, b)| json!([n, a, b]))
        .collect();
    json!({
        "boxes": boxes,
        "holes": holes,
        "feet": [o[0] + fx[0], o[0] + fx[1], o[1] + fy[0], o[1] + fy[1]],
        "tip_offset": s.tool.tip_offset,
        "tool_radius": s.tool.radius,
        "phases": phases,
        "tolerance_m": s.thresholds.eps_p,
    })
}

/// A body's collision shapes: `[kind, sizes…, pose (7)]` in its frame.
fn shapes_json(body: &dhm::model::Body) -> Vec<Value> {
    body.collision
        .iter()
        .map(|c| {
            let p: Vec<Value> = pose7(&c.placement).iter().map(|&v| r4(v)).collect();
            match c.shape {
                dhm::model::Shape::Capsule {
                    radius,
                    half_length,
                } => json!(["capsule", r4(radius), r4(half_length), p]),
                dhm::model::Shape::Box { half_extents: h } => {
                    json!(["box", r4(h.x), r4(h.y), r4(h.z), p])
                }
                dhm::model::Shape::Sphere { radius } => json!(["sphere", r4(radius), p]),
            }
        })
        .collect()
}

/// Channel-major i16 frame-to-frame differences, little-endian.
fn delta_bytes(channels: &[Vec<i16>]) -> Vec<u8> {
    let mut out = Vec::with_capacity(channels.iter().map(|c| 2 * c.len()).sum());
    for c in channels {
        let mut prev = 0i16;
        for &v in c {
            out.extend_from_slice(&v.wrapping_sub(prev).to_le_bytes());
            prev = v;
        }
    }
    out
}

fn q16(v: f64, scale: f64) -> i16 {
    (v * scale).round().clamp(-32767.0, 32767.0) as i16
}

/// One cell for the page: the segments' shapes, and per frame every segment's and the
/// tool's world pose and every segment's effort (see the module docs for the encoding),
/// the series, and the tool tip's mean distance to each hole over its hold.
// long: one pass over the frames builds every channel, the hole errors and the series.
fn cell_json(s: &Scenario, m: &MorphologyResult, cm: &CellMotion) -> Option<Value> {
    let morph = dhm::Morphology::new(m.height_m, m.bmi, m.sex).ok()?;
    let model = dhm::build_human(&morph).ok()?;
    if !cm.fits(&model) {
        return None;
    }
    let mut data = dhm::Data::new(&model);
    let frames: Vec<usize> = model
        .bodies
        .iter()
        .map(|b| model.frame_id(&b.name))
        .collect::<Option<_>>()?;
    let hand = frames[model.body_id(HAND_BODY)?];
    // The effort shown on a segment is its proximal joint's.
    let joint_of: Vec<Option<usize>> = (0..model.bodies.len())
        .map(|b| model.joints.iter().position(|j| j.child_body == b))
        .collect();
    let nb = model.bodies.len();
    let mut ch: Vec<Vec<i16>> = vec![Vec::with_capacity(cm.frames()); 7 * (nb + 1) + nb];
    let tip_offset = Vector3::from(s.tool.tip_offset);
    let holds: Vec<(usize, f64, f64)> = phases(s)
        .into_iter()
        .filter_map(|(n, a, b)| {
            let k = n.strip_prefix("hold ")?.parse::<usize>().ok()?;
            Some((k - 1, a, b))
        })
        .collect();
    let mut hole_sum = vec![(0.0, 0usize); s.holes.len()];
    for k in 0..cm.frames() {
        dhm::forward_kinematics(&model, &mut data, &cm.configuration(k));
        let mut push_pose = |i: usize, p: &Isometry3<f64>| {
            let (t, r) = (p.translation.vector, p.rotation);
            for (c, v) in [t.x, t.y, t.z].iter().enumerate() {
                ch[7 * i + c].push(q16(*v, 1e4));
            }
            for (c, v) in [r.i, r.j, r.k, r.w].iter().enumerate() {
                ch[7 * i + 3 + c].push(q16(*v, 32767.0));
            }
        };
        for (b, &f) in frames.iter().enumerate() {
            push_pose(b, &dhm::frame_placement(&model, &data, f));
        }
        let tool = cm.tool_pose(k, &dhm::frame_placement(&model, &data, hand));
        push_pose(nb, &tool);
        for (b, j) in joint_of.iter().enumerate() {
            let e = j.map_or(0.0, |j| cm.effort.value(j, k));
            ch[7 * (nb + 1) + b].push(q16(e, 1000.0));
        }
        let tip = tool * nalgebra::Point3::from(tip_offset);
        let t = cm.time(k);
        for &(h, a, b) in &holds {
            if t >= a && t < b && h < s.holes.len() {
                let d = (tip.coords - Vector3::from(s.holes[h].position)).norm();
                hole_sum[h].0 += d;
                hole_sum[h].1 += 1;
            }
        }
    }
    let bytes = gzip(&delta_bytes(&ch)).ok()?;
    let series: Vec<Value> = (0..SERIES.len())
        .map(|c| {
            Value::Array(
                (0..cm.frames())
                    .map(|k| r4(cm.series.value(c, k)))
                    .collect(),
            )
        })
        .collect();
    let bodies: Vec<Value> = model
        .bodies
        .iter()
        .map(|b| json!({"name": b.name, "shapes": shapes_json(b)}))
        .collect();
    let hole_errors: Vec<Value> = hole_sum
        .iter()
        .map(|&(sum, n)| {
            if n > 0 {
                r4(sum / n as f64)
            } else {
                Value::Null
            }
        })
        .collect();
    Some(json!({
        "index": cm.index,
        "label": format!("{} m, BMI {}: {}", m.height_m, m.bmi, m.status.as_str()),
        "n": cm.frames(),
        "t0": cm.t0,
        "dt": cm.dt,
        "bodies": bodies,
        "frames": base64(&bytes),
        "series": series,
        "hole_errors_m": hole_errors,
    }))
}

/// The viewer's data for the page: the shared scene and, per evaluated cell whose kept
/// motion matches its elite, its frames. `None` when no cell has a motion.
pub fn viewer_json(results: &CampaignResults, s: &Scenario, motions: &Motions) -> Option<String> {
    let cells: serde_json::Map<String, Value> = motions
        .cells
        .par_iter()
        .filter_map(|cm| {
            let m = results.morphologies.get(cm.index)?;
            let same = m.parameters.len() == cm.parameters.len()
                && m.parameters
                    .iter()
                    .zip(&cm.parameters)
                    .all(|(a, b)| (a - b).abs() <= 1e-9 * a.abs().max(1.0));
            if !same {
                return None;
            }
            Some((cm.index.to_string(), cell_json(s, m, cm)?))
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect();
    if cells.is_empty() {
        return None;
    }
    let v = json!({"scene": scene_json(s), "series_names": SERIES, "cells": cells});
    Some(v.to_string().replace("</", "<\\/"))
}

/// Replays the `elites` of a campaign of `s` and keeps their motions in `dir`
/// ([`MOTIONS`]); returns the file, what the replays did and the file's size in bytes.
pub fn keep_motions(
    s: &Scenario,
    elites: &[(usize, dhm::Morphology, Vec<f64>)],
    dir: &Path,
) -> Result<(std::path::PathBuf, ReplayStats, usize), OutputError> {
    let (motions, stats) = replay_elites(s, elites);
    let path = dir.join(MOTIONS);
    let bytes = write_motions(&path, &motions)?;
    tracing::info!(
        replayed = stats.replayed,
        seconds = stats.seconds,
        bytes,
        "motions of the elites kept"
    );
    Ok((path, stats, bytes))
}

/// The report's section of the viewer for `runs` (a label and the run's
/// [`viewer_json`], one run for a report, two for a comparison); `note` explains an absent
/// motion.
pub fn section_html(runs: &[(String, Option<String>)], note: &str) -> String {
    let intro = "<p class=\"muted\">Click any evaluated cell of the map: its best behaviour \
        plays in 3D, every segment coloured by its joint's normalised torque |τ|/τ<sub>max</sub> \
        (green low, red high); grey belt, brown panel, red holes, blue tool and the tool tip's \
        path, dashed green the area where the feet may stand. Below: the cell's series with a \
        cursor at the current time. The motion is the elite replayed at the end of the campaign \
        (an evaluation is deterministic), kept at 20 frames per second.</p>";
    if runs.iter().all(|(_, j)| j.is_none()) {
        return format!(
            "<section id=\"motion\"><h2>Best behaviours in motion</h2><p class=\"muted\">{}</p></section>",
            super::svg::escape(note)
        );
    }
    let mut data = String::from("{\"runs\":[");
    for (i, (label, json)) in runs.iter().enumerate() {
        if i > 0 {
            data.push(',');
        }
        let label = serde_json::to_string(label).unwrap_or_else(|_| "\"\"".into());
        data.push_str(&format!(
            "{{\"label\":{},\"data\":{}}}",
            label.replace("</", "<\\/"),
            json.as_deref().unwrap_or(EMPTY_RUN)
        ));
    }
    data.push_str("]}");
    format!(
        "<section id=\"motion\"><h2>Best behaviours in motion</h2><style>{VIEWER_CSS}</style>{intro}<div id=\"motion-player\"></div><script type=\"application/json\" id=\"wsm-motion-data\">{data}</script><script>{VIEWER_JS}</script></section>"
    )
}

/// A run without motions in a comparison: an empty scene, no cell.
const EMPTY_RUN: &str = r#"{"scene":{"boxes":[],"holes":[],"feet":[0,0,0,0],"tip_offset":[0,0,0],"tool_radius":0,"phases":[],"tolerance_m":0},"cells":{}}"#;

/// The viewer's data of run directory `dir` (its [`MOTIONS`] against `results`), or why
/// there is none.
pub fn run_viewer_json(
    dir: &Path,
    results: &CampaignResults,
    s: &Scenario,
) -> Result<String, String> {
    match read_motions(&dir.join(MOTIONS)) {
        Ok(Some(m)) => viewer_json(results, s, &m).ok_or_else(|| {
            format!("{MOTIONS}: no kept motion matches the archive's elites (the campaign has moved on since; it is rewritten at the end)")
        }),
        Ok(None) => Err(format!(
            "No {MOTIONS} in this run directory yet: the motions of the elites are kept at the end of the campaign."
        )),
        Err(e) => Err(format!("{e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantised_channels_come_back_within_half_a_step() {
        let a: Vec<f64> = (0..50).map(|k| (k as f64 * 0.1).sin() * 1.7).collect();
        let b = vec![0.25; 50];
        let q = Quantised::encode(&[a.clone(), b]);
        let step = q.step[0];
        assert!(step < 3.4 / 65535.0 + 1e-12);
        for (k, &v) in a.iter().enumerate() {
            assert!((q.value(0, k) - v).abs() <= 0.5 * step + 1e-12);
            assert_eq!(q.value(1, k), 0.25);
        }
    }

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    #[test]
    fn deltas_wrap_and_sum_back() {
        let c = vec![vec![32000i16, -32000, 5, 5]];
        let bytes = delta_bytes(&c);
        let mut acc = 0i16;
        let back: Vec<i16> = bytes
            .chunks(2)
            .map(|b| {
                acc = acc.wrapping_add(i16::from_le_bytes([b[0], b[1]]));
                acc
            })
            .collect();
        assert_eq!(back, c[0]);
    }
}
