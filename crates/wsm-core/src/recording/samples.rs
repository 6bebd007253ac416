//! Per-sample messages: `/tf` frame transforms and `/joint_states`.

use foxglove::messages::{FrameTransform, FrameTransforms, JointState, JointStates, Quaternion};
use nalgebra::Isometry3;

use super::geometry::{quaternion, timestamp, vector};
use super::{COM_FRAME, TOOL_FRAME, WORLD_FRAME};
use crate::activity::TimeSeries;

fn transform(child: &str, p: &Isometry3<f64>, ns: u64) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(ns)),
        parent_frame_id: WORLD_FRAME.to_string(),
        child_frame_id: child.to_string(),
        translation: Some(vector(&p.translation.vector)),
        rotation: Some(quaternion(&p.rotation)),
    }
}

/// `world` → every body frame, `world` → `com` (world-aligned), and `world` → `tool` when
/// `with_tool`, at sample `i`.
pub(super) fn frame_transforms(
    s: &TimeSeries,
    i: usize,
    ns: u64,
    with_tool: bool,
) -> FrameTransforms {
    let mut transforms: Vec<FrameTransform> = s
        .body_names
        .iter()
        .zip(&s.body_poses[i])
        .map(|(name, p)| transform(name, p, ns))
        .collect();
    let c = s.com[i];
    let mut com = transform(COM_FRAME, &Isometry3::translation(c[0], c[1], c[2]), ns);
    com.rotation = Some(Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    });
    transforms.push(com);
    if with_tool {
        transforms.push(transform(TOOL_FRAME, &s.tool_pose[i], ns));
    }
    FrameTransforms { transforms }
}

/// Position q \[rad\] and effort τ \[N·m\] of every DoF at sample `i`.
pub(super) fn joint_states(s: &TimeSeries, i: usize, ns: u64) -> JointStates {
    let joints = s
        .dof_names
        .iter()
        .enumerate()
        .map(|(k, name)| JointState {
            name: name.clone(),
            position: Some(s.q[i][7 + k]),
            effort: Some(s.tau[i][k]),
            ..Default::default()
        })
        .collect();
    JointStates {
        timestamp: Some(timestamp(ns)),
        joints,
    }
}
