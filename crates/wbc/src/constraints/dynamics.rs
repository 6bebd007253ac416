//! Floating-base dynamics M ν̇ + h = S τ + Σ_k J_ckᵀ f_k as equality rows, and the
//! structural sparsity of M on a kinematic tree (M_ij ≠ 0 only when i and j are on one
//! root path, plus the root block and its coupling to every DoF).

use dhm::Model;

/// Ancestor-or-self test on links.
fn is_ancestor(model: &Model, anc: usize, mut link: usize) -> bool {
    loop {
        if link == anc {
            return true;
        }
        match model.links[link].parent {
            Some(p) => link = p,
            None => return false,
        }
    }
}

/// For every column j of M (0..nv), the rows i where M_ij can be nonzero (ascending).
pub fn mass_matrix_support(model: &Model) -> Vec<Vec<usize>> {
    let nv = model.nv();
    let link_of = |k: usize| model.dofs[k].link;
    (0..nv)
        .map(|j| {
            if j < 6 {
                return (0..nv).collect();
            }
            let lj = link_of(j - 6);
            let mut rows: Vec<usize> = (0..6).collect();
            for i in 0..model.n_actuated() {
                let li = link_of(i);
                if is_ancestor(model, li, lj) || is_ancestor(model, lj, li) {
                    rows.push(6 + i);
                }
            }
            rows
        })
        .collect()
}

/// Residual M ν̇ + h − S τ − Σ J_kᵀ f_k (nv) of a solution; `jt_f` is Σ J_kᵀ f_k.
pub fn residual(
    mass: &nalgebra::DMatrix<f64>,
    bias: &nalgebra::DVector<f64>,
    dv: &nalgebra::DVector<f64>,
    tau: &nalgebra::DVector<f64>,
    jt_f: &nalgebra::DVector<f64>,
) -> nalgebra::DVector<f64> {
    let mut r = nalgebra::DVector::zeros(dv.len());
    residual_into(&mut r, mass, bias, dv, tau, jt_f);
    r
}

/// [`residual`] written into `r` (resized to nv if needed).
pub fn residual_into(
    r: &mut nalgebra::DVector<f64>,
    mass: &nalgebra::DMatrix<f64>,
    bias: &nalgebra::DVector<f64>,
    dv: &nalgebra::DVector<f64>,
    tau: &nalgebra::DVector<f64>,
    jt_f: &nalgebra::DVector<f64>,
) {
    if r.len() != dv.len() {
        *r = nalgebra::DVector::zeros(dv.len());
    }
    // The order of `(M ν̇ + h) − Σ Jᵀ f`, operation by operation.
    r.gemv(1.0, mass, dv, 0.0);
    *r += bias;
    *r -= jt_f;
    let na = tau.len();
    for k in 0..na {
        r[6 + k] -= tau[k];
    }
}
