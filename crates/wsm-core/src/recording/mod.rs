//! MCAP recordings of behaviours, openable in Foxglove ([method §8.6](../../../../docs/method.md#86-recordings)).
//!
//! [`write_mcap`] turns the [`TimeSeries`] of one evaluation into an MCAP file that a person
//! replays in 3D in Foxglove (open the file, add a 3D panel with display frame `world`, and
//! Plot panels on `/analysis` or `/joint_states`). Channels, all timestamped with the
//! series time (log time = publish time = `t` in ns, i.e. the recording starts near the
//! Unix epoch and Foxglove's elapsed-time display reads seconds of activity):
//!
//! | topic | schema (encoding) | messages |
//! |---|---|---|
//! | `/tf` | `foxglove.FrameTransforms` (protobuf) | one per sample: `world` → every body frame (body name), `world` → `com`, `world` → `tool` (when a tool is drawn) |
//! | `/scene` | `foxglove.SceneUpdate` (protobuf) | one, at the first sample: frame-locked entities `body/<name>` (its collision shapes, capsule = cylinder + two spheres), `com` (a sphere), `tool` (a cylinder handle → tip); `world/<name>` boxes fixed in `world` |
//! | `/joint_states` | `foxglove.JointStates` (protobuf) | one per sample: per DoF, position q \[rad\] and effort τ \[N·m\] |
//! | `/analysis` | `wsm.Analysis` (JSON schema, json) | one per sample: see [`analysis`] |
//!
//! Body entities are frame-locked to their frames, so sending them once is enough: the 3D
//! panel moves them with every `/tf` message, and on a seek Foxglove re-reads the latest
//! `/scene` message before the seek time (the only one). The file is written atomically
//! (temporary file in the same directory, fsync, rename).

pub mod analysis;
pub mod demo;
mod file;
mod geometry;
mod samples;
mod scene;
mod validate;
pub mod workstation;

use std::path::Path;
use std::sync::Arc;

use foxglove::messages::{FrameTransforms, JointStates, SceneUpdate};
use foxglove::{Context, McapCompression, McapWriteOptions, PartialMetadata};

use crate::activity::TimeSeries;

pub use workstation::{EvaluateError, evaluate_and_record};

/// Topic of the frame transforms.
pub const TOPIC_TF: &str = "/tf";
/// Topic of the scene entities.
pub const TOPIC_SCENE: &str = "/scene";
/// Topic of the joint positions and efforts.
pub const TOPIC_JOINT_STATES: &str = "/joint_states";
/// Topic of the analysis series.
pub const TOPIC_ANALYSIS: &str = "/analysis";
/// The fixed frame every transform is expressed in.
pub const WORLD_FRAME: &str = "world";
/// Frame of the tool's handle.
pub const TOOL_FRAME: &str = "tool";
/// Frame at the centre of mass (world-aligned).
pub const COM_FRAME: &str = "com";

/// Chunk compression. foxglove is built without its `zstd` / `lz4` features, so chunks are
/// stored uncompressed (≈ 5 MB for 10 s at 100 Hz; zstd would make that ≈ 0.75 MB). With
/// the `zstd` feature enabled, `Some(McapCompression::Zstd)` here compresses them.
const COMPRESSION: Option<McapCompression> = None;

/// A static box of the workstation (belt, panel, holder…), axis-aligned in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticBox {
    /// Name; the scene entity is `world/<name>`.
    pub name: String,
    /// Centre in the world [m].
    pub center: [f64; 3],
    /// Half extents along world x, y, z [m].
    pub half_extents: [f64; 3],
    /// Colour (red, green, blue, alpha in 0–1).
    pub rgba: [f32; 4],
}

/// The held tool, drawn as a cylinder from the handle frame's origin to the tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolGeometry {
    /// Cylinder radius [m].
    pub radius: f64,
    /// Tip position in the handle frame [m] (non-zero).
    pub tip_offset: [f64; 3],
}

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The series is inconsistent (lengths, names, times) or does not match the model.
    #[error("invalid time series: {0}")]
    InvalidSeries(String),
    /// The tool geometry is not finite or has a zero-length axis.
    #[error("invalid tool geometry: {0}")]
    InvalidTool(String),
    /// Reading or writing the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: std::path::PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("MCAP writer: {0}")]
    Mcap(#[from] foxglove::FoxgloveError),
}

/// Writes the recording of one behaviour to `path` (atomically; see the module docs for the
/// channels). `world` are the workstation's static boxes; `tool` draws the tool at
/// `series.tool_pose` (which must then have one pose per sample).
pub fn write_mcap(
    path: &Path,
    model: &dhm::Model,
    world: &[StaticBox],
    tool: Option<&ToolGeometry>,
    series: &TimeSeries,
) -> Result<(), RecordingError> {
    let layout = validate::check(model, tool, series)?;
    file::write_atomically(path, |sink| {
        let ctx = Context::new();
        let options = McapWriteOptions::new().compression(COMPRESSION);
        let writer = ctx.mcap_writer_with_options(options).create(sink)?;
        log_all(&ctx, model, world, tool, series, &layout)?;
        Ok(writer.close()?)
    })
}

/// Logs every message of the recording on channels of `ctx`.
fn log_all(
    ctx: &Arc<Context>,
    model: &dhm::Model,
    world: &[StaticBox],
    tool: Option<&ToolGeometry>,
    series: &TimeSeries,
    layout: &validate::Layout,
) -> Result<(), RecordingError> {
    let tf = ctx.channel_builder(TOPIC_TF).build::<FrameTransforms>();
    let scene = ctx.channel_builder(TOPIC_SCENE).build::<SceneUpdate>();
    let joints = ctx
        .channel_builder(TOPIC_JOINT_STATES)
        .build::<JointStates>();
    let analysis = analysis::channel(ctx)?;
    let times = &layout.times_ns;
    let at = |ns: u64| PartialMetadata::with_log_time(ns);
    scene.log_with_meta(
        &scene::scene_update(model, world, tool, times[0]),
        at(times[0]),
    );
    for (i, &ns) in times.iter().enumerate() {
        let with_tool = tool.is_some();
        tf.log_with_meta(&samples::frame_transforms(series, i, ns, with_tool), at(ns));
        joints.log_with_meta(&samples::joint_states(series, i, ns), at(ns));
        analysis.log_with_meta(&analysis::encode(series, i), at(ns));
    }
    Ok(())
}
