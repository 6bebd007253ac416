//! A dense dual active-set QP solver ([`DualActiveSetQp`]) after Goldfarb & Idnani, "A
//! numerically stable dual method for solving strictly convex quadratic programs"
//! (Math. Programming 27, 1983) — the method of eiquadprog, which TSID uses — on the
//! exactly reduced problem of [`crate::reduced`].
//!
//! The method starts from the unconstrained minimiser −H⁻¹g (dual feasible, primal
//! infeasible) and adds violated constraints one at a time, dropping an active
//! inequality whenever its multiplier would turn negative, so every iterate is the
//! optimum of the problem restricted to its active set. It keeps J = L⁻ᵀ Q and the
//! upper-triangular R with L⁻¹ N_A = Q [R; 0] (H = L Lᵀ, N_A the active normals),
//! updated by Givens rotations. Equalities are added first and never dropped.
//!
//! Warm start: the constraint to add next is the most violated one among the previous
//! step's active set if any of them is violated, otherwise the most violated overall.
//! Any violated constraint is a valid choice, so this only changes the path, never the
//! solution. Clarabel ([`crate::solver::ClarabelQp`]) remains the reference solver; a
//! test cross-checks the two.

use crate::error::WbcError;
use crate::reduced::ReducedQp;
use crate::solver::{QpProblem, QpSolver, SolveStatus};

/// Relative threshold under which the part of a constraint normal outside the active
/// span counts as zero (linear dependence).
const DEPENDENCE: f64 = 1e-12;

/// Dual active-set (Goldfarb–Idnani) solver on [`ReducedQp`].
#[derive(Debug, Clone)]
pub struct DualActiveSetQp {
    /// Largest number of active-set changes per solve.
    pub max_iter: u32,
    /// Feasibility tolerance on the violation of a constraint, scaled by the norm of its
    /// row (so in units of y) .
    pub tol: f64,
    /// Warm start: the constraint added next is the most violated among the previous
    /// solve's active inequalities while any of them is violated (see the module docs).
    /// Off, every solve starts cold from the most violated constraint overall. Default
    /// true.
    pub warm_start: bool,
    n: usize,
    j: Vec<f64>,
    r: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    rr: Vec<f64>,
    nrm: Vec<f64>,
    active: Vec<usize>,
    u: Vec<f64>,
    is_active: Vec<bool>,
    previous: Vec<usize>,
    row: Vec<f64>,
    nz: Vec<usize>,
    /// Buffer of the Cholesky factorisation of H (reused: no allocation once sized).
    chol: nalgebra::DMatrix<f64>,
}

/// Constraint k of the problem as (normal n_k, b_k) in the form n_kᵀ y ≥ b_k (or = for
/// equalities). Index order: equalities, general inequalities, then upper and lower
/// bounds (two per bounded variable).
fn constraint(p: &ReducedQp, k: usize, row: &mut [f64]) -> f64 {
    let ny = p.ny;
    let (ne, ni) = (p.n_eq(), p.n_in());
    if k < ne {
        for (o, c) in row.iter_mut().zip(&p.ce[k * ny..(k + 1) * ny]) {
            *o = -c;
        }
        -p.de[k]
    } else if k < ne + ni {
        let i = k - ne;
        for (o, c) in row.iter_mut().zip(&p.ci[i * ny..(i + 1) * ny]) {
            *o = -c;
        }
        -p.di[i]
    } else {
        let b = k - ne - ni;
        let (v, lo, hi) = p.bounds[b / 2];
        row.fill(0.0);
        if b.is_multiple_of(2) {
            row[v] = -1.0;
            -hi
        } else {
            row[v] = 1.0;
            lo
        }
    }
}

/// Slack n_kᵀ y − b_k of constraint k (negative when violated), without forming the row.
fn slack(p: &ReducedQp, k: usize, y: &[f64]) -> f64 {
    let ny = p.ny;
    let (ne, ni) = (p.n_eq(), p.n_in());
    let dot = |a: &[f64]| dotv(a, y);
    if k < ne {
        p.de[k] - dot(&p.ce[k * ny..(k + 1) * ny])
    } else if k < ne + ni {
        let i = k - ne;
        p.di[i] - dot(&p.ci[i * ny..(i + 1) * ny])
    } else {
        let b = k - ne - ni;
        let (v, lo, hi) = p.bounds[b / 2];
        if b.is_multiple_of(2) {
            hi - y[v]
        } else {
            y[v] - lo
        }
    }
}

/// Progress of a solve: the number of active constraints q and of active-set changes.
struct Iterate {
    q: usize,
    iter: u32,
}

impl Default for DualActiveSetQp {
    fn default() -> Self {
        DualActiveSetQp::new(1000, 1e-9)
    }
}

impl DualActiveSetQp {
    /// A solver with an iteration limit and a feasibility tolerance.
    pub fn new(max_iter: u32, tol: f64) -> Self {
        DualActiveSetQp {
            max_iter,
            tol,
            warm_start: true,
            n: 0,
            j: Vec::new(),
            r: Vec::new(),
            y: Vec::new(),
            d: Vec::new(),
            z: Vec::new(),
            rr: Vec::new(),
            nrm: Vec::new(),
            active: Vec::new(),
            u: Vec::new(),
            is_active: Vec::new(),
            previous: Vec::new(),
            row: Vec::new(),
            nz: Vec::new(),
            chol: nalgebra::DMatrix::zeros(0, 0),
        }
    }

    fn resize(&mut self, p: &ReducedQp) {
        let n = p.ny;
        let m = p.n_eq() + p.n_in() + 2 * p.bounds.len();
        self.n = n;
        self.j = vec![0.0; n * n];
        self.r = vec![0.0; n * n];
        self.y = vec![0.0; n];
        self.d = vec![0.0; n];
        self.z = vec![0.0; n];
        self.rr = vec![0.0; n];
        self.row = vec![0.0; n];
        self.nrm = vec![1.0; m];
        self.is_active = vec![false; m];
        self.previous.clear();
        // At most n constraints are active at once: no allocation during the solves.
        for v in [&mut self.active, &mut self.previous, &mut self.nz] {
            v.reserve(n.max(m));
        }
        self.u.reserve(n.max(m));
    }

    /// Solves the reduced problem; on success `self.y` holds the minimiser.
    fn solve_reduced(&mut self, p: &ReducedQp) -> (SolveStatus, u32) {
        let n = p.ny;
        let (ne, ni) = (p.n_eq(), p.n_in());
        let m = ne + ni + 2 * p.bounds.len();
        if self.n != n || self.is_active.len() != m {
            self.resize(p);
        }
        if !self.unconstrained_start(p) {
            return (SolveStatus::Failed, 0);
        }
        self.row_norms(p);
        self.active.clear();
        self.u.clear();
        self.is_active.fill(false);
        let mut it = Iterate { q: 0, iter: 0 };
        if let Err(status) = self.add_equalities(p, &mut it) {
            return (status, it.iter);
        }
        let n_eq_active = it.q;
        if !self.warm_start {
            self.previous.clear();
        }
        while let Some(kp) = self.most_violated(p) {
            if let Err(status) = self.add_inequality(p, kp, n_eq_active, &mut it) {
                return (status, it.iter);
            }
        }
        // Remember the active inequalities for the next step.
        self.previous.clear();
        self.previous.extend_from_slice(&self.active[n_eq_active..]);
        (SolveStatus::Solved, it.iter)
    }

    /// H = L Lᵀ; J = L⁻ᵀ; y = −H⁻¹ g (the unconstrained minimiser). False when H is not
    /// positive definite.
    fn unconstrained_start(&mut self, p: &ReducedQp) -> bool {
        let n = p.ny;
        let mut buffer = std::mem::replace(&mut self.chol, nalgebra::DMatrix::zeros(0, 0));
        if buffer.shape() == p.h.shape() {
            buffer.copy_from(&p.h);
        } else {
            buffer = p.h.clone();
        }
        let Some(chol) = buffer.cholesky() else {
            return false;
        };
        let l = chol.l_dirty();
        // X = L⁻¹ column by column (forward substitution, column-oriented), J = Xᵀ.
        let ls = l.as_slice();
        let x = &mut self.z; // scratch column
        for c in 0..n {
            x.fill(0.0);
            x[c] = 1.0;
            for k in c..n {
                let xk = x[k] / ls[k + n * k];
                x[k] = xk;
                if xk != 0.0 {
                    for (xi, li) in x[k + 1..].iter_mut().zip(&ls[k + 1 + n * k..n * (k + 1)]) {
                        *xi -= xk * li;
                    }
                }
            }
            // Row c of J is column c of X.
            for (i, xi) in x.iter().enumerate() {
                self.j[c + n * i] = *xi;
            }
        }
        self.y.copy_from_slice(p.g.as_slice());
        chol.solve_mut(&mut nalgebra::DVectorViewMut::from_slice(&mut self.y, n));
        for y in self.y.iter_mut() {
            *y = -*y;
        }
        self.chol = chol.unpack_dirty();
        true
    }

    /// Row norms of the constraints, for scaled violations (1 for the bounds).
    fn row_norms(&mut self, p: &ReducedQp) {
        let n = p.ny;
        let (ne, ni) = (p.n_eq(), p.n_in());
        for i in 0..ne {
            self.nrm[i] = norm(&p.ce[i * n..(i + 1) * n]).max(1e-300);
        }
        for i in 0..ni {
            self.nrm[ne + i] = norm(&p.ci[i * n..(i + 1) * n]).max(1e-300);
        }
        self.nrm[ne + ni..].fill(1.0);
    }

    /// Adds every equality with a full step (an equality dependent on the active ones is
    /// skipped when it holds, else the problem is infeasible).
    fn add_equalities(&mut self, p: &ReducedQp, it: &mut Iterate) -> Result<(), SolveStatus> {
        for k in 0..p.n_eq() {
            let q = it.q;
            let b = constraint(p, k, &mut self.row);
            self.compute_d(q);
            let d2 = norm2(&self.d[q..]);
            let dn = norm2(&self.d);
            let s = dotv(&self.row, &self.y) - b;
            if d2 <= DEPENDENCE * DEPENDENCE * dn {
                if s.abs() <= self.tol * self.nrm[k] {
                    continue;
                }
                return Err(SolveStatus::PrimalInfeasible);
            }
            self.compute_z(q);
            let zn = d2;
            let t = -s / zn;
            for (y, z) in self.y.iter_mut().zip(&self.z) {
                *y += t * z;
            }
            if q > 0 {
                self.compute_r(q);
                for (u, r) in self.u.iter_mut().zip(&self.rr) {
                    *u -= t * r;
                }
            }
            self.u.push(t);
            self.add(q);
            self.active.push(k);
            self.is_active[k] = true;
            it.q += 1;
            it.iter += 1;
        }
        Ok(())
    }

    /// The inactive inequality to add next: the most violated (scaled, beyond the
    /// tolerance) among the previous step's active set, else among all; `None` when none
    /// is violated (the iterate is optimal).
    fn most_violated(&self, p: &ReducedQp) -> Option<usize> {
        let ne = p.n_eq();
        let m = self.is_active.len();
        let mut best = usize::MAX;
        let mut worst = -self.tol;
        for &k in &self.previous {
            if !self.is_active[k] {
                let v = slack(p, k, &self.y) / self.nrm[k];
                if v < worst {
                    worst = v;
                    best = k;
                }
            }
        }
        if best == usize::MAX {
            for k in ne..m {
                if !self.is_active[k] {
                    let v = slack(p, k, &self.y) / self.nrm[k];
                    if v < worst {
                        worst = v;
                        best = k;
                    }
                }
            }
        }
        (best != usize::MAX).then_some(best)
    }

    /// Adds violated inequality `kp`: steps along the primal and dual directions, dropping
    /// each active inequality (never an equality, the first `n_eq_active`) whose
    /// multiplier reaches zero first, until the full step adds `kp`.
    fn add_inequality(
        &mut self,
        p: &ReducedQp,
        kp: usize,
        n_eq_active: usize,
        it: &mut Iterate,
    ) -> Result<(), SolveStatus> {
        let b = constraint(p, kp, &mut self.row);
        let mut up = 0.0; // multiplier of the constraint being added
        loop {
            if it.iter >= self.max_iter {
                return Err(SolveStatus::MaxIterations);
            }
            it.iter += 1;
            let q = it.q;
            self.compute_d(q);
            let d2 = norm2(&self.d[q..]);
            let dn = norm2(&self.d);
            let dependent = d2 <= DEPENDENCE * DEPENDENCE * dn;
            if !dependent {
                self.compute_z(q);
            }
            if q > 0 {
                self.compute_r(q);
            }
            // Partial (dual) step length.
            let mut t1 = f64::INFINITY;
            let mut drop = usize::MAX;
            for l in n_eq_active..q {
                if self.rr[l] > 0.0 {
                    let t = self.u[l] / self.rr[l];
                    if t < t1 {
                        t1 = t;
                        drop = l;
                    }
                }
            }
            let s = dotv(&self.row, &self.y) - b;
            // Full (primal) step length.
            let t2 = if dependent { f64::INFINITY } else { -s / d2 };
            let t = t1.min(t2);
            if !t.is_finite() {
                return Err(SolveStatus::PrimalInfeasible);
            }
            if !dependent {
                for (y, z) in self.y.iter_mut().zip(&self.z) {
                    *y += t * z;
                }
            }
            for l in 0..q {
                self.u[l] -= t * self.rr[l];
            }
            up += t;
            if t2 <= t1 {
                // Full step: add the constraint.
                self.u.push(up);
                self.add(q);
                self.active.push(kp);
                self.is_active[kp] = true;
                it.q += 1;
                return Ok(());
            }
            // Partial step: drop the blocking constraint and retry.
            self.remove(drop, q);
            let k = self.active.remove(drop);
            self.u.remove(drop);
            self.is_active[k] = false;
            it.q -= 1;
        }
    }

    /// d = Jᵀ n (n = self.row), using the row's nonzeros when it is sparse.
    fn compute_d(&mut self, _q: usize) {
        let n = self.n;
        self.nz.clear();
        for (i, v) in self.row.iter().enumerate() {
            if *v != 0.0 {
                self.nz.push(i);
            }
        }
        if 4 * self.nz.len() < n {
            for c in 0..n {
                let col = &self.j[c * n..(c + 1) * n];
                self.d[c] = self.nz.iter().map(|&i| col[i] * self.row[i]).sum();
            }
        } else {
            for c in 0..n {
                self.d[c] = dotv(&self.j[c * n..(c + 1) * n], &self.row);
            }
        }
    }

    /// z = J₂ d₂ (primal step direction).
    fn compute_z(&mut self, q: usize) {
        let n = self.n;
        self.z.fill(0.0);
        for c in q..n {
            let dc = self.d[c];
            for (z, jv) in self.z.iter_mut().zip(&self.j[c * n..(c + 1) * n]) {
                *z += dc * jv;
            }
        }
    }

    /// rr = R⁻¹ d₁ (negative dual step direction of the active multipliers).
    fn compute_r(&mut self, q: usize) {
        let n = self.n;
        for i in (0..q).rev() {
            let mut s = self.d[i];
            for k in i + 1..q {
                s -= self.r[i + n * k] * self.rr[k];
            }
            self.rr[i] = s / self.r[i + n * i];
        }
    }

    /// √(a² + b²) of a Givens rotation (not libm's `hypot`, whose overflow guard cost 3 %
    /// of an evaluation: the entries rotated here are far from overflow).
    #[inline]
    fn rotation_norm(&self, a: f64, b: f64) -> f64 {
        (a * a + b * b).sqrt()
    }

    /// Adds the constraint whose d = Jᵀ n is in `self.d` as column q of R.
    fn add(&mut self, q: usize) {
        let n = self.n;
        for c in (q + 1..n).rev() {
            let (a, b) = (self.d[c - 1], self.d[c]);
            if b == 0.0 {
                continue;
            }
            let h = self.rotation_norm(a, b);
            let (cs, sn) = (a / h, b / h);
            self.d[c - 1] = h;
            self.d[c] = 0.0;
            let (left, right) = self.j.split_at_mut(c * n);
            let jl = &mut left[(c - 1) * n..];
            let jr = &mut right[..n];
            for (x, y) in jl.iter_mut().zip(jr.iter_mut()) {
                let (xa, ya) = (*x, *y);
                *x = cs * xa + sn * ya;
                *y = -sn * xa + cs * ya;
            }
        }
        for i in 0..=q {
            self.r[i + n * q] = self.d[i];
        }
    }

    /// Removes active constraint `l` of `q`: deletes column l of R and restores its
    /// triangular form with Givens rotations (applied to J's columns as well).
    fn remove(&mut self, l: usize, q: usize) {
        let n = self.n;
        for c in l..q - 1 {
            for i in 0..=c + 1 {
                self.r[i + n * c] = self.r[i + n * (c + 1)];
            }
        }
        for c in l..q - 1 {
            let (a, b) = (self.r[c + n * c], self.r[c + 1 + n * c]);
            if b == 0.0 {
                continue;
            }
            let h = self.rotation_norm(a, b);
            let (cs, sn) = (a / h, b / h);
            for k in c..q - 1 {
                let (x, y) = (self.r[c + n * k], self.r[c + 1 + n * k]);
                self.r[c + n * k] = cs * x + sn * y;
                self.r[c + 1 + n * k] = -sn * x + cs * y;
            }
            let (left, right) = self.j.split_at_mut((c + 1) * n);
            let jl = &mut left[c * n..];
            let jr = &mut right[..n];
            for (x, y) in jl.iter_mut().zip(jr.iter_mut()) {
                let (xa, ya) = (*x, *y);
                *x = cs * xa + sn * ya;
                *y = -sn * xa + cs * ya;
            }
        }
    }
}

/// Dot product with four independent accumulators (vectorises; a plain `sum` keeps the
/// strict left-to-right order and does not).
#[inline]
fn dotv(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

#[inline]
fn norm2(a: &[f64]) -> f64 {
    dotv(a, a)
}

#[inline]
fn norm(a: &[f64]) -> f64 {
    norm2(a).sqrt()
}

impl QpSolver for DualActiveSetQp {
    fn setup(&mut self, qp: &QpProblem) -> Result<(), WbcError> {
        let Some(p) = qp.reduced.as_ref() else {
            return Err(WbcError::Setup(
                "the dual active-set solver needs the reduced QP".into(),
            ));
        };
        self.resize(p);
        Ok(())
    }

    fn solve(&mut self, qp: &QpProblem, x: &mut [f64]) -> (SolveStatus, u32) {
        let Some(p) = qp.reduced.as_ref() else {
            return (SolveStatus::Unsolved, 0);
        };
        let (status, iter) = self.solve_reduced(p);
        if status == SolveStatus::Solved {
            p.recover(&self.y, x);
        }
        (status, iter)
    }

    fn wants_reduced(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn small_problem_matches_hand_solution() {
        // min ½ (y0² + y1² + y2²) − 2 y0 − 2 y1 − y2, s.t. y0 + y1 + y2 = 1,
        // y0 − y1 ≤ 0.1, y1 ∈ [−1, 0.4].
        let p = ReducedQp {
            ny: 3,
            h: DMatrix::identity(3, 3),
            g: DVector::from_vec(vec![-2.0, -2.0, -1.0]),
            ce: vec![1.0, 1.0, 1.0],
            de: vec![1.0],
            ci: vec![1.0, -1.0, 0.0],
            di: vec![0.1],
            bounds: vec![(1, -1.0, 0.4)],
            rec_mat: DMatrix::identity(3, 3),
            rec_off: DVector::zeros(3),
        };
        let mut s = DualActiveSetQp::default();
        let (st, _) = s.solve_reduced(&p);
        assert_eq!(st, SolveStatus::Solved);
        // Active: y1 = 0.4, y0 = 0.5 − ... KKT: y0 − 2 + λ + μ = 0, y2 − 1 + λ = 0,
        // y1 − 2 + λ − μ + ν = 0, with y1 = 0.4, y0 = 0.5 (y0 − y1 = 0.1), y2 = 0.1.
        let y = &s.y;
        assert!((y[0] - 0.5).abs() < 1e-12, "{y:?}");
        assert!((y[1] - 0.4).abs() < 1e-12, "{y:?}");
        assert!((y[2] - 0.1).abs() < 1e-12, "{y:?}");
        // Infeasible: y1 ≥ 0.5 and y1 ≤ 0.4.
        let mut q = p.clone();
        q.ci = vec![0.0, -1.0, 0.0];
        q.di = vec![-0.5];
        let (st, _) = s.solve_reduced(&q);
        assert_eq!(st, SolveStatus::PrimalInfeasible);
    }
}
