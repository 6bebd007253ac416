//! A synthetic behaviour for demonstrations and tests of recordings: the worker stands in
//! the N-pose, raises the right arm forward (shoulder flexion) holding the tool while
//! bending the trunk a little, and lowers it again, in front of a belt and panel.

use dhm::{Data, Model};
use nalgebra::{DVector, Point3};

use super::{StaticBox, ToolGeometry};
use crate::activity::TimeSeries;
use crate::activity::analysis::{back_flexion_deg, com_margin, joint_effort, lumbar_dofs};

/// Peak right-shoulder flexion of the demo [rad].
const SHOULDER_PEAK: f64 = 1.4;
/// Peak lumbar (l5s1) flexion of the demo [rad].
const LUMBAR_PEAK: f64 = 0.25;
/// The demo's "reference" for the tracking error: a screw hole on the panel [m].
const HOLE: [f64; 3] = [1.0, -0.2, 1.1];

/// Workstation boxes of the demo (scenario-A-like belt, panel and tool holder).
pub fn demo_world() -> Vec<StaticBox> {
    let gray = [0.45, 0.47, 0.50, 1.0];
    vec![
        StaticBox {
            name: "belt".into(),
            center: [0.55, 0.0, 0.375],
            half_extents: [0.5, 0.8, 0.375],
            rgba: gray,
        },
        StaticBox {
            name: "panel".into(),
            center: [1.06, 0.0, 1.0],
            half_extents: [0.01, 0.5, 0.25],
            rgba: [0.30, 0.55, 0.35, 1.0],
        },
        StaticBox {
            name: "holder".into(),
            center: [0.2, -0.6, 0.9],
            half_extents: [0.05, 0.05, 0.02],
            rgba: [0.2, 0.2, 0.2, 1.0],
        },
    ]
}

/// The demo's screwdriver: 25 cm along the handle frame's x axis.
pub fn demo_tool() -> ToolGeometry {
    ToolGeometry {
        radius: 0.02,
        tip_offset: [0.25, 0.0, 0.0],
    }
}

/// Configuration of the demo at phase `s` ∈ [0, 1] (up at ½, down at 0 and 1).
fn demo_q(model: &Model, s: f64) -> DVector<f64> {
    let lift = 0.5 * (1.0 - (2.0 * std::f64::consts::PI * s).cos());
    let mut q = model.neutral.clone();
    for (name, peak) in [
        ("right_shoulder_flexion", SHOULDER_PEAK),
        ("l5s1_flexion", LUMBAR_PEAK),
    ] {
        if let Some(d) = model.dof_id(name) {
            q[model.dofs[d].idx_q] = peak * lift;
        }
    }
    q
}

/// The demo behaviour sampled at `rate_hz` for `duration_s` (at least one sample), with
/// gravity torques as the applied torques and the analysis series ([method §8.5](../../../../docs/method.md#85-time-series-of-one-behaviour)) computed as
/// the activity computes them. The tool is held at the `right_grip` frame.
pub fn demo_series(model: &Model, duration_s: f64, rate_hz: f64) -> TimeSeries {
    let n = ((duration_s * rate_hz).round() as usize).max(1);
    let mut s = TimeSeries {
        dof_names: model.dofs.iter().map(|d| d.name.clone()).collect(),
        joint_names: model.joints.iter().map(|j| j.name.clone()).collect(),
        body_names: model.bodies.iter().map(|b| b.name.clone()).collect(),
        ..Default::default()
    };
    let mut data = Data::new(model);
    let tau_max = model.tau_max();
    let lumbar = lumbar_dofs(model);
    let grip = model.frame_id("right_grip");
    for i in 0..n {
        let t = i as f64 / rate_hz;
        let q = demo_q(model, i as f64 / n.max(2).saturating_sub(1) as f64);
        let tau = dhm::gravity(model, &mut data, &q)
            .rows(6, model.n_actuated())
            .into_owned();
        let tau_n = tau.component_div(&tau_max);
        let com = dhm::center_of_mass(model, &mut data, &q);
        let mut effort = Vec::new();
        joint_effort(model, &tau, &mut effort);
        let mut l = [0.0; 3];
        for (k, &d) in lumbar.iter().take(3).enumerate() {
            l[k] = tau_n[d];
        }
        let poses = model.bodies.iter().map(|b| {
            let f = model.frame_id(&b.name).expect("every body has a frame");
            dhm::frame_placement(model, &data, f)
        });
        s.body_poses.push(poses.collect());
        let hand = grip
            .map(|g| dhm::frame_placement(model, &data, g))
            .unwrap_or_default();
        s.tracking_error
            .push((Point3::from(HOLE) - hand * Point3::origin()).norm());
        s.tool_pose.push(hand);
        s.back_flexion.push(back_flexion_deg(model, &data));
        s.com_margin.push(com_margin(model, &data, &com));
        s.belt_force.push(0.0);
        s.t.push(t);
        s.q.push(q.iter().copied().collect());
        s.tau.push(tau.iter().copied().collect());
        s.tau_normalised.push(tau_n.iter().copied().collect());
        s.joint_effort.push(effort);
        s.lumbar.push(l);
        s.com.push([com.x, com.y, com.z]);
    }
    s
}
