//! Configuration-space operations on ℝ³ × SO(3) × ℝⁿ treated as SE(3) × ℝⁿ (Pinocchio's
//! free-flyer Lie group): `integrate` q ⊕ ν·dt and `difference` q₁ ⊖ q₀.

use nalgebra::{DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::model::Model;

fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    w.cross_matrix()
}

/// Left Jacobian V(ω) of SO(3), so that exp6((v, ω)) has translation V(ω)·v.
fn se3_v(w: &Vector3<f64>) -> Matrix3<f64> {
    let th = w.norm();
    let k = skew(w);
    if th < 1e-6 {
        Matrix3::identity() + k * 0.5 + k * k / 6.0
    } else {
        let (s, c) = th.sin_cos();
        Matrix3::identity() + k * ((1.0 - c) / (th * th)) + k * k * ((th - s) / (th * th * th))
    }
}

/// Inverse of [`se3_v`].
fn se3_v_inv(w: &Vector3<f64>) -> Matrix3<f64> {
    let th = w.norm();
    let k = skew(w);
    if th < 1e-6 {
        Matrix3::identity() - k * 0.5 + k * k / 12.0
    } else {
        let (s, c) = th.sin_cos();
        Matrix3::identity() - k * 0.5 + k * k * ((1.0 - th * s / (2.0 * (1.0 - c))) / (th * th))
    }
}

/// Pelvis orientation of a configuration.
pub fn base_rotation(q: &DVector<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// q ⊕ ν·dt: the pelvis moves along exp6(ν_base·dt) in its own frame, joints add ν·dt.
/// Returns a new configuration of size nq.
pub fn integrate(model: &Model, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> DVector<f64> {
    let mut out = q.clone();
    let r0 = base_rotation(q);
    let lin = Vector3::new(v[0], v[1], v[2]) * dt;
    let ang = Vector3::new(v[3], v[4], v[5]) * dt;
    let p = Vector3::new(q[0], q[1], q[2]) + r0 * (se3_v(&ang) * lin);
    let r = r0 * UnitQuaternion::from_scaled_axis(ang);
    out[0] = p.x;
    out[1] = p.y;
    out[2] = p.z;
    let c = r.quaternion().coords; // (i, j, k, w)
    out[3] = c[0];
    out[4] = c[1];
    out[5] = c[2];
    out[6] = c[3];
    for k in 0..model.n_actuated() {
        out[7 + k] = q[7 + k] + v[6 + k] * dt;
    }
    out
}

/// q₁ ⊖ q₀ ∈ ℝ^{nv}: the velocity that takes q₀ to q₁ in unit time.
pub fn difference(model: &Model, q0: &DVector<f64>, q1: &DVector<f64>) -> DVector<f64> {
    let mut out = DVector::zeros(model.nv());
    let r0 = base_rotation(q0);
    let r1 = base_rotation(q1);
    let dr = r0.inverse() * r1;
    let w = dr.scaled_axis();
    let dp = r0.inverse() * (Vector3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]));
    let v = se3_v_inv(&w) * dp;
    out.fixed_rows_mut::<3>(0).copy_from(&v);
    out.fixed_rows_mut::<3>(3).copy_from(&w);
    for k in 0..model.n_actuated() {
        out[6 + k] = q1[7 + k] - q0[7 + k];
    }
    out
}

/// Renormalises the quaternion of q in place.
pub fn normalize(q: &mut DVector<f64>) {
    let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
    for k in 3..7 {
        q[k] /= n;
    }
}
