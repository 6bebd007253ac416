//! Centre of mass, its Jacobian and drift.

use nalgebra::{DVector, Matrix3xX, Vector3};

use crate::algorithms::crba::composite_inertias;
use crate::algorithms::kinematics::forward_kinematics;
use crate::data::Data;
use crate::model::Model;

/// CoM Jacobian from composite inertias already in `data` (3 × nv), into
/// `data.com_jacobian`; also sets `data.com`.
pub(crate) fn com_terms_from_composites(model: &Model, data: &mut Data) {
    let total = data.composite[0];
    let mt = total.mass;
    data.com = total.h / mt;
    let c = data.com;
    let r0 = data.rot[0];
    let p0 = data.pos[0];
    let j = &mut data.com_jacobian;
    for k in 0..3 {
        let u = r0.column(k).into_owned();
        j.fixed_view_mut::<3, 1>(0, k).copy_from(&u);
        j.fixed_view_mut::<3, 1>(0, 3 + k)
            .copy_from(&u.cross(&(c - p0)));
    }
    for i in 1..model.links.len() {
        let col = 6 + model.links[i].dof.unwrap_or(0);
        let ci = &data.composite[i];
        let v = (data.s_lin[i] * ci.mass + data.s_ang[i].cross(&ci.h)) / mt;
        j.fixed_view_mut::<3, 1>(0, col).copy_from(&v);
    }
}

/// CoM drift J̇_com ν and velocity, from velocities and drift accelerations already in
/// `data` ([`crate::algorithms::forward_kinematics_with_velocity`]).
pub(crate) fn com_drift_from_velocities(model: &Model, data: &mut Data) {
    let mut acc = Vector3::zeros();
    let mut vel = Vector3::zeros();
    let mut mt = 0.0;
    for (i, l) in model.links.iter().enumerate() {
        let m = l.inertia.mass;
        if m == 0.0 {
            continue;
        }
        let c = data.body_inertia[i].h / m;
        let w = data.v_ang[i];
        let vc = data.v_lin[i] + w.cross(&c);
        acc += (data.a_lin[i] + data.a_ang[i].cross(&c) + w.cross(&vc)) * m;
        vel += vc * m;
        mt += m;
    }
    data.com_drift = acc / mt;
    data.com_velocity = vel / mt;
}

/// Centre of mass of the whole body for q (nq) [m], into `data.com`.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &DVector<f64>) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    composite_inertias(model, data);
    com_terms_from_composites(model, data);
    data.com
}

/// CoM Jacobian, 3 × nv, for q (nq), into `data.com_jacobian`.
pub fn com_jacobian<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a Matrix3xX<f64> {
    center_of_mass(model, data, q);
    &data.com_jacobian
}
