//! The exactly reduced, dense form of the QP ([`ReducedQp`]), for dense solvers.
//!
//! The τ of the full problem ([`crate::formulation`]) is an affine function of
//! y = (ν̇, f): the 46 actuated rows of M ν̇ + h = S τ + Σ J_kᵀ f_k give τ = B y + h_a,
//! B = [M_a | −J_c,aᵀ], h_a the actuated rows of h. The remaining equalities (6
//! floating-base rows, 6 contact rows per foot) are solved exactly
//! ([`crate::elimination`]): y = Z z + z₀ with 46 free variables z. Substituting both,
//! and folding the row tasks (hand, gaze, CoM) into the Hessian instead of slacks, leaves
//!
//! ```text
//! min ½ zᵀ H z + gᵀ z  s.t.  C_i z ≤ d_i  (wrench rows, ±τ ≤ τ_max, the legs' ν̇ bounds)
//!                            lb_j ≤ z_j ≤ ub_j  (the other joint-acceleration bounds)
//! ```
//!
//! with the same minimiser as the full QP (the objectives differ by a constant). The full
//! solution is recovered as x = (ν̇, τ, f, J ν̇ − target), affine in z
//! ([`ReducedQp::recover`]). The type also allows equality rows (`ce`, `de`), which the
//! solver adds first; the controller's problem has none.

use nalgebra::{DMatrix, DVector};

/// A dense convex QP with equality rows, general inequality rows and simple bounds, plus
/// the affine map back to the variables of the full problem.
#[derive(Debug, Clone, Default)]
pub struct ReducedQp {
    /// Number of variables y.
    pub ny: usize,
    /// Hessian H (ny × ny, symmetric positive definite); only its lower triangle is
    /// written and read.
    pub h: DMatrix<f64>,
    /// Linear cost g (ny).
    pub g: DVector<f64>,
    /// Equality rows C_e, row-major (n_eq × ny).
    pub ce: Vec<f64>,
    /// Equality right-hand side d_e.
    pub de: Vec<f64>,
    /// Inequality rows C_i, row-major (n_in × ny).
    pub ci: Vec<f64>,
    /// Inequality right-hand side d_i.
    pub di: Vec<f64>,
    /// Bounded variables: (index in y, lower, upper).
    pub bounds: Vec<(usize, f64, f64)>,
    /// Map to the full variables: x = `rec_mat` y + `rec_off` (n_full × ny).
    pub rec_mat: DMatrix<f64>,
    /// Offset of the map to the full variables (n_full).
    pub rec_off: DVector<f64>,
}

impl ReducedQp {
    /// Number of equality rows.
    pub fn n_eq(&self) -> usize {
        self.de.len()
    }

    /// Number of general inequality rows.
    pub fn n_in(&self) -> usize {
        self.di.len()
    }

    /// Writes the full-problem variables of a reduced solution `y` into `x`.
    pub fn recover(&self, y: &[f64], x: &mut [f64]) {
        let y = nalgebra::DVectorView::from_slice(y, self.ny);
        let mut xv = nalgebra::DVectorViewMut::from_slice(x, self.rec_off.len());
        xv.copy_from(&self.rec_off);
        xv.gemv(1.0, &self.rec_mat, &y, 1.0);
    }

    /// Objective ½ yᵀHy + gᵀy (H is read from its lower triangle, as the solver does).
    pub fn objective(&self, y: &[f64]) -> f64 {
        let n = self.ny;
        let mut o = 0.0;
        for c in 0..n {
            let col = &self.h.as_slice()[c * n..(c + 1) * n];
            let off: f64 = col[c + 1..]
                .iter()
                .zip(&y[c + 1..])
                .map(|(h, v)| h * v)
                .sum();
            o += y[c] * (self.g[c] + 0.5 * col[c] * y[c] + off);
        }
        o
    }

    /// Largest constraint violation at y (|equality residual|, inequality and bound
    /// excess).
    pub fn max_violation(&self, y: &[f64]) -> f64 {
        let n = self.ny;
        let dot = |row: &[f64]| row.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
        let mut v: f64 = 0.0;
        for i in 0..self.n_eq() {
            v = v.max((dot(&self.ce[i * n..(i + 1) * n]) - self.de[i]).abs());
        }
        for i in 0..self.n_in() {
            v = v.max(dot(&self.ci[i * n..(i + 1) * n]) - self.di[i]);
        }
        for &(k, lo, hi) in &self.bounds {
            v = v.max(y[k] - hi).max(lo - y[k]);
        }
        v
    }

    /// True when every number of the problem is finite.
    pub fn is_finite(&self) -> bool {
        let fin = |s: &[f64]| s.iter().all(|x| x.is_finite());
        fin(self.h.as_slice())
            && fin(self.g.as_slice())
            && fin(&self.ce)
            && fin(&self.de)
            && fin(&self.ci)
            && fin(&self.di)
            && self
                .bounds
                .iter()
                .all(|(_, l, u)| !l.is_nan() && !u.is_nan())
    }
}
