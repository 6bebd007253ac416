//! Composite rigid-body algorithm: the joint-space mass matrix M(q).

use nalgebra::{DMatrix, DVector, Vector3};

use crate::algorithms::kinematics::forward_kinematics;
use crate::data::Data;
use crate::model::Model;

/// Subtree inertias about the world origin (after [`forward_kinematics`]).
pub(crate) fn composite_inertias(model: &Model, data: &mut Data) {
    data.composite.copy_from_slice(&data.body_inertia);
    for i in (1..model.links.len()).rev() {
        let p = model.links[i].parent.unwrap_or(0);
        let c = data.composite[i];
        data.composite[p].add(&c);
    }
}

/// M(q) from placements and composite inertias already in `data`.
pub(crate) fn mass_matrix_from_composites(model: &Model, data: &mut Data) {
    let r0 = data.rot[0];
    let p0 = data.pos[0];
    let m = &mut data.mass_matrix;
    // Projection of a force on the root's 6 DoFs: (Rᵀ f, Rᵀ (n − p × f)).
    let root_proj = |fl: &Vector3<f64>, fa: &Vector3<f64>| {
        (r0.transpose() * fl, r0.transpose() * (fa - p0.cross(fl)))
    };
    for i in (1..model.links.len()).rev() {
        let col = 6 + model.links[i].dof.unwrap_or(0);
        let (fl, fa) = data.composite[i].apply(&data.s_lin[i], &data.s_ang[i]);
        let mut j = i;
        while j != 0 {
            let row = 6 + model.links[j].dof.unwrap_or(0);
            let val = data.s_lin[j].dot(&fl) + data.s_ang[j].dot(&fa);
            m[(row, col)] = val;
            m[(col, row)] = val;
            j = model.links[j].parent.unwrap_or(0);
        }
        let (bl, ba) = root_proj(&fl, &fa);
        for k in 0..3 {
            m[(k, col)] = bl[k];
            m[(col, k)] = bl[k];
            m[(3 + k, col)] = ba[k];
            m[(col, 3 + k)] = ba[k];
        }
    }
    let c0 = data.composite[0];
    for k in 0..6 {
        let u = r0.column(k % 3).into_owned();
        let (sl, sa) = if k < 3 {
            (u, Vector3::zeros())
        } else {
            (p0.cross(&u), u)
        };
        let (fl, fa) = c0.apply(&sl, &sa);
        let (bl, ba) = root_proj(&fl, &fa);
        for r in 0..3 {
            m[(r, k)] = bl[r];
            m[(3 + r, k)] = ba[r];
        }
    }
}

/// Joint-space mass matrix M(q), nv × nv (symmetric, both triangles), into
/// `data.mass_matrix`.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &DVector<f64>) -> &'a DMatrix<f64> {
    forward_kinematics(model, data, q);
    composite_inertias(model, data);
    mass_matrix_from_composites(model, data);
    &data.mass_matrix
}
