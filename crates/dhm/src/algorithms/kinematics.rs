//! Forward kinematics, frame placements, LOCAL_WORLD_ALIGNED frame Jacobians, velocities
//! and drifts.

use nalgebra::{
    DVector, Isometry3, Matrix3, Matrix6xX, Rotation3, Translation3, UnitQuaternion, Vector3,
    Vector6,
};

use crate::algorithms::lie::base_rotation;
use crate::data::{Data, WorldInertia};
use crate::model::{FrameId, Model};

/// Rotation matrix of angle θ about a unit axis (Rodrigues).
#[inline]
fn axis_rotation(axis: &Vector3<f64>, th: f64) -> Matrix3<f64> {
    let (s, c) = th.sin_cos();
    let k = axis.cross_matrix();
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// Placements of every link, world motion subspaces and body inertias about the world
/// origin, for configuration q (nq).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &DVector<f64>) {
    debug_assert_eq!(q.len(), model.nq());
    data.rot[0] = *base_rotation(q).to_rotation_matrix().matrix();
    data.pos[0] = Vector3::new(q[0], q[1], q[2]);
    for i in 1..model.links.len() {
        let l = &model.links[i];
        let p = l.parent.unwrap_or(0);
        let dof = l.dof.unwrap_or(0);
        let rp = data.rot[p];
        let r_joint = rp * l.placement.rotation.to_rotation_matrix().matrix();
        data.pos[i] = data.pos[p] + rp * l.placement.translation.vector;
        let axis_w = r_joint * l.axis;
        data.rot[i] = r_joint * axis_rotation(&l.axis, q[7 + dof]);
        data.s_ang[i] = axis_w;
        data.s_lin[i] = data.pos[i].cross(&axis_w);
    }
    for (i, l) in model.links.iter().enumerate() {
        let r = data.rot[i];
        let m = l.inertia.mass;
        let c = data.pos[i] + r * l.inertia.com;
        let ic = r * l.inertia.inertia * r.transpose();
        data.body_inertia[i] = WorldInertia {
            mass: m,
            h: c * m,
            i_o: ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m,
        };
    }
}

/// World spatial velocity of the root from ν (pelvis-frame twist).
#[inline]
pub(crate) fn base_motion(data: &Data, v: &DVector<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let r = data.rot[0];
    let w = r * Vector3::new(v[3], v[4], v[5]);
    let lin = r * Vector3::new(v[0], v[1], v[2]) + data.pos[0].cross(&w);
    (lin, w)
}

/// [`forward_kinematics`] plus link velocities and drift accelerations (ν̇ = 0, no
/// gravity), for configuration q (nq) and velocity ν (nv).
pub fn forward_kinematics_with_velocity(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) {
    debug_assert_eq!(v.len(), model.nv());
    forward_kinematics(model, data, q);
    velocity_kinematics(model, data, v);
}

/// Link velocities and drift accelerations (ν̇ = 0, no gravity) for velocity ν (nv), on
/// the placements [`forward_kinematics`] left in `data`.
pub(crate) fn velocity_kinematics(model: &Model, data: &mut Data, v: &DVector<f64>) {
    let (l0, w0) = base_motion(data, v);
    data.v_lin[0] = l0;
    data.v_ang[0] = w0;
    data.a_lin[0] = Vector3::zeros();
    data.a_ang[0] = Vector3::zeros();
    for i in 1..model.links.len() {
        let l = &model.links[i];
        let p = l.parent.unwrap_or(0);
        let qd = v[6 + l.dof.unwrap_or(0)];
        let (sl, sa) = (data.s_lin[i] * qd, data.s_ang[i] * qd);
        let vl = data.v_lin[p] + sl;
        let va = data.v_ang[p] + sa;
        // a_i = a_λ + v_i ×ₘ (S_i q̇_i)
        data.a_lin[i] = data.a_lin[p] + va.cross(&sl) + vl.cross(&sa);
        data.a_ang[i] = data.a_ang[p] + va.cross(&sa);
        data.v_lin[i] = vl;
        data.v_ang[i] = va;
    }
}

/// World placement of a frame (after [`forward_kinematics`]).
pub fn frame_placement(model: &Model, data: &Data, frame: FrameId) -> Isometry3<f64> {
    let f = &model.frames[frame];
    let r = data.rot[f.link];
    let p = data.pos[f.link] + r * f.placement.translation.vector;
    let rf = r * f.placement.rotation.to_rotation_matrix().matrix();
    Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rf)),
    )
}

/// World position of a frame origin (after [`forward_kinematics`]).
#[inline]
pub fn frame_position(model: &Model, data: &Data, frame: FrameId) -> Vector3<f64> {
    let f = &model.frames[frame];
    data.pos[f.link] + data.rot[f.link] * f.placement.translation.vector
}

/// 6 × nv LOCAL_WORLD_ALIGNED Jacobian of a frame (after [`forward_kinematics`]): rows are
/// the frame origin's linear velocity and the angular velocity, in world axes. `out` is
/// overwritten.
pub fn frame_jacobian(model: &Model, data: &Data, frame: FrameId, out: &mut Matrix6xX<f64>) {
    out.fill(0.0);
    let pf = frame_position(model, data, frame);
    let mut i = model.frames[frame].link;
    while i != 0 {
        let col = 6 + model.links[i].dof.unwrap_or(0);
        let sa = data.s_ang[i];
        let lin = data.s_lin[i] + sa.cross(&pf);
        out.fixed_view_mut::<3, 1>(0, col).copy_from(&lin);
        out.fixed_view_mut::<3, 1>(3, col).copy_from(&sa);
        i = model.links[i].parent.unwrap_or(0);
    }
    let r = data.rot[0];
    let d = pf - data.pos[0];
    for k in 0..3 {
        let u = r.column(k).into_owned();
        out.fixed_view_mut::<3, 1>(0, k).copy_from(&u);
        out.fixed_view_mut::<3, 1>(0, 3 + k).copy_from(&u.cross(&d));
        out.fixed_view_mut::<3, 1>(3, 3 + k).copy_from(&u);
    }
}

/// LOCAL_WORLD_ALIGNED velocity (v, ω) of a frame (after
/// [`forward_kinematics_with_velocity`]).
pub fn frame_velocity(model: &Model, data: &Data, frame: FrameId) -> Vector6<f64> {
    let l = model.frames[frame].link;
    let pf = frame_position(model, data, frame);
    let w = data.v_ang[l];
    let v = data.v_lin[l] + w.cross(&pf);
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// Drift J̇ν of a frame (after [`forward_kinematics_with_velocity`]): the classical linear
/// acceleration of its origin and its angular acceleration when ν̇ = 0, world axes, so
/// that the frame's acceleration is J ν̇ + J̇ν.
pub fn frame_drift(model: &Model, data: &Data, frame: FrameId) -> Vector6<f64> {
    let l = model.frames[frame].link;
    let pf = frame_position(model, data, frame);
    let w = data.v_ang[l];
    let vp = data.v_lin[l] + w.cross(&pf);
    let al = data.a_lin[l] + data.a_ang[l].cross(&pf) + w.cross(&vp);
    let aa = data.a_ang[l];
    Vector6::new(al.x, al.y, al.z, aa.x, aa.y, aa.z)
}
