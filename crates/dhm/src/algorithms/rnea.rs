//! Recursive Newton–Euler algorithm in world coordinates: inverse dynamics τ = M(q)a + h(q, ν).

use nalgebra::{DVector, Vector3};

use crate::algorithms::kinematics::{base_motion, forward_kinematics};
use crate::data::Data;
use crate::model::Model;

/// Inverse dynamics on a model whose placements are already computed
/// ([`forward_kinematics`]). `v`/`a` of `None` mean zero; `with_gravity` adds g(q).
/// Writes τ (nv) into `data.tau`.
pub(crate) fn rnea_from_placements(
    model: &Model,
    data: &mut Data,
    v: Option<&DVector<f64>>,
    a: Option<&DVector<f64>>,
    with_gravity: bool,
) {
    let n = model.links.len();
    let r0 = data.rot[0];
    let p0 = data.pos[0];
    // Root velocity and acceleration; gravity enters as a fictitious upward acceleration.
    let (vl0, va0) = match v {
        Some(v) => base_motion(data, v),
        None => (Vector3::zeros(), Vector3::zeros()),
    };
    let (mut al0, aa0) = match a {
        Some(a) => {
            let w = r0 * Vector3::new(a[3], a[4], a[5]);
            (r0 * Vector3::new(a[0], a[1], a[2]) + p0.cross(&w), w)
        }
        None => (Vector3::zeros(), Vector3::zeros()),
    };
    if with_gravity {
        al0 -= model.gravity;
    }
    data.v_lin[0] = vl0;
    data.v_ang[0] = va0;
    data.ra_lin[0] = al0;
    data.ra_ang[0] = aa0;
    for i in 1..n {
        let l = &model.links[i];
        let p = l.parent.unwrap_or(0);
        let k = 6 + l.dof.unwrap_or(0);
        let qd = v.map_or(0.0, |v| v[k]);
        let qdd = a.map_or(0.0, |a| a[k]);
        let (s_l, s_a) = (data.s_lin[i], data.s_ang[i]);
        let vl = data.v_lin[p] + s_l * qd;
        let va = data.v_ang[p] + s_a * qd;
        data.ra_lin[i] = data.ra_lin[p] + s_l * qdd + (va.cross(&s_l) + vl.cross(&s_a)) * qd;
        data.ra_ang[i] = data.ra_ang[p] + s_a * qdd + va.cross(&s_a) * qd;
        data.v_lin[i] = vl;
        data.v_ang[i] = va;
    }
    for i in 0..n {
        let bi = &data.body_inertia[i];
        let (fa_l, fa_a) = bi.apply(&data.ra_lin[i], &data.ra_ang[i]);
        let (pl, pa) = bi.apply(&data.v_lin[i], &data.v_ang[i]);
        let (vl, va) = (data.v_lin[i], data.v_ang[i]);
        // f = I a + v ×* (I v)
        data.f_lin[i] = fa_l + va.cross(&pl);
        data.f_ang[i] = fa_a + va.cross(&pa) + vl.cross(&pl);
    }
    for i in (1..n).rev() {
        let l = &model.links[i];
        let p = l.parent.unwrap_or(0);
        data.tau[6 + l.dof.unwrap_or(0)] =
            data.s_lin[i].dot(&data.f_lin[i]) + data.s_ang[i].dot(&data.f_ang[i]);
        let (fl, fa) = (data.f_lin[i], data.f_ang[i]);
        data.f_lin[p] += fl;
        data.f_ang[p] += fa;
    }
    // Root: τ_base = S_baseᵀ f₀ = (Rᵀ f, Rᵀ (n − p × f)).
    let fl = r0.transpose() * data.f_lin[0];
    let fa = r0.transpose() * (data.f_ang[0] - p0.cross(&data.f_lin[0]));
    data.tau.fixed_rows_mut::<3>(0).copy_from(&fl);
    data.tau.fixed_rows_mut::<3>(3).copy_from(&fa);
}

/// Inverse dynamics τ = M(q)a + C(q, ν)ν + g(q) for q (nq), ν (nv), a = ν̇ (nv).
/// Returns `data.tau` (nv; the first 6 entries are the wrench needed on the free root).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
) -> &'a DVector<f64> {
    forward_kinematics(model, data, q);
    rnea_from_placements(model, data, Some(v), Some(a), true);
    &data.tau
}

/// Bias forces h(q, ν) = C(q, ν)ν + g(q) (nv), into `data.tau`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> &'a DVector<f64> {
    forward_kinematics(model, data, q);
    rnea_from_placements(model, data, Some(v), None, true);
    &data.tau
}

/// Generalized gravity g(q) (nv), into `data.tau`.
pub fn gravity<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a DVector<f64> {
    forward_kinematics(model, data, q);
    rnea_from_placements(model, data, None, None, true);
    &data.tau
}
