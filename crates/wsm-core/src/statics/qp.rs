//! A small dense QP / LP, solved by Clarabel:
//!
//! ```text
//! min ½ xᵀ P x + cᵀ x   s.t.  A_eq x = b_eq,  A_in x ≤ b_in
//! ```
//!
//! The statics problems are small (≤ 60 variables, ≤ 200 rows) and change shape from one
//! call to the next, so each solve builds its own Clarabel solver from dense matrices.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use nalgebra::{DMatrix, DVector};

/// A dense QP (P = 0 gives an LP).
#[derive(Debug, Clone)]
pub struct DenseQp {
    /// Hessian (n × n, symmetric; only the upper triangle is read).
    pub p: DMatrix<f64>,
    /// Linear cost (n).
    pub c: DVector<f64>,
    /// Equality rows.
    pub a_eq: Vec<(Vec<(usize, f64)>, f64)>,
    /// Inequality rows a·x ≤ b.
    pub a_in: Vec<(Vec<(usize, f64)>, f64)>,
}

impl DenseQp {
    /// An empty problem of `n` variables.
    pub fn new(n: usize) -> Self {
        DenseQp {
            p: DMatrix::zeros(n, n),
            c: DVector::zeros(n),
            a_eq: Vec::new(),
            a_in: Vec::new(),
        }
    }

    /// Adds the dense equality row `a·x = b` (zeros skipped).
    pub fn eq(&mut self, a: impl IntoIterator<Item = (usize, f64)>, b: f64) {
        self.a_eq
            .push((a.into_iter().filter(|(_, v)| *v != 0.0).collect(), b));
    }

    /// Adds the inequality row `a·x ≤ b` (zeros skipped).
    pub fn le(&mut self, a: impl IntoIterator<Item = (usize, f64)>, b: f64) {
        self.a_in
            .push((a.into_iter().filter(|(_, v)| *v != 0.0).collect(), b));
    }

    /// Adds w‖J x − r‖² to the cost (J: rows × n).
    pub fn least_squares(&mut self, j: &DMatrix<f64>, r: &DVector<f64>, w: f64) {
        self.p += j.transpose() * j * (2.0 * w);
        self.c -= j.transpose() * r * (2.0 * w);
    }

    /// The minimiser, or `None` when Clarabel does not report it solved.
    pub fn solve(&self) -> Option<DVector<f64>> {
        let n = self.c.len();
        let (mut pc, mut pr, mut pv) = (vec![0usize], Vec::new(), Vec::new());
        for col in 0..n {
            for row in 0..=col {
                let v = self.p[(row, col)];
                if v != 0.0 {
                    pr.push(row);
                    pv.push(v);
                }
            }
            pc.push(pr.len());
        }
        let p = CscMatrix::new(n, n, pc, pr, pv);
        let rows: Vec<&(Vec<(usize, f64)>, f64)> = self.a_eq.iter().chain(&self.a_in).collect();
        let m = rows.len();
        let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for (i, (a, _)) in rows.iter().enumerate() {
            for &(j, v) in a {
                cols[j].push((i, v));
            }
        }
        let (mut ac, mut ar, mut av) = (vec![0usize], Vec::new(), Vec::new());
        for col in cols {
            let mut col = col;
            col.sort_by_key(|e| e.0);
            for (i, v) in col {
                ar.push(i);
                av.push(v);
            }
            ac.push(ar.len());
        }
        let a = CscMatrix::new(m, n, ac, ar, av);
        let b: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let cones: Vec<SupportedConeT<f64>> = vec![
            ZeroConeT(self.a_eq.len()),
            NonnegativeConeT(self.a_in.len()),
        ];
        let settings = DefaultSettings {
            verbose: false,
            max_iter: 100,
            ..DefaultSettings::default()
        };
        let c: Vec<f64> = self.c.iter().copied().collect();
        let mut solver = DefaultSolver::new(&p, &c, &a, &b, &cones, settings).ok()?;
        solver.solve();
        let s = &solver.solution;
        matches!(s.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
            .then(|| DVector::from_column_slice(&s.x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_qp_and_lp() {
        // min (x-1)² + (y-2)² s.t. x + y = 1, x ≤ 0.2 → x = 0, y = 1 at the KKT point
        // of the equality alone; with x ≤ -0.5 active: x = -0.5, y = 1.5.
        let mut qp = DenseQp::new(2);
        qp.least_squares(
            &DMatrix::identity(2, 2),
            &DVector::from_vec(vec![1.0, 2.0]),
            1.0,
        );
        qp.eq([(0, 1.0), (1, 1.0)], 1.0);
        let x = qp.solve().unwrap();
        assert!((x[0]).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6, "{x}");
        qp.le([(0, 1.0)], -0.5);
        let x = qp.solve().unwrap();
        assert!(
            (x[0] + 0.5).abs() < 1e-6 && (x[1] - 1.5).abs() < 1e-6,
            "{x}"
        );
        // LP: max x + y in the unit box corner; infeasible box is None.
        let mut lp = DenseQp::new(2);
        lp.c = DVector::from_vec(vec![-1.0, -1.0]);
        lp.le([(0, 1.0)], 1.0);
        lp.le([(1, 1.0)], 2.0);
        lp.le([(0, -1.0)], 0.0);
        lp.le([(1, -1.0)], 0.0);
        let x = lp.solve().unwrap();
        assert!((x[0] - 1.0).abs() < 1e-6 && (x[1] - 2.0).abs() < 1e-6);
        lp.le([(0, 1.0)], -1.0);
        assert!(lp.solve().is_none());
    }
}
