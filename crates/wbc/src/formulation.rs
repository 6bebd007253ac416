//! Gathers the tasks and constraints into one QP ([`QpProblem`]).
//!
//! Variables x = (ν̇ [nv], τ [na], f_k [6 per active foot], slacks [one per task row]).
//! Objective ½ xᵀPx + qᵀx = ½ Σ_i w_i ‖A_i χ − a_i‖² + const (the ½ does not move the
//! minimiser): postural, torque and regularisation terms sit on the diagonal of P; each
//! row task (hand 6, gaze 2, CoM 2) gets slacks s = J ν̇ − (a* − J̇ν) with weight w on s².
//! So P is diagonal and A sparse.
//!
//! Rows of A x + s = b (equalities first):
//! 1. dynamics (nv): M ν̇ − S τ − Σ J_kᵀ f_k = −h;
//! 2. contacts (6 per active foot): J_k ν̇ = −J̇_k ν − Kp e − Kd v;
//! 3. task rows: J ν̇ − s = a* − J̇ν;
//! 4. wrench inequalities (9 per active foot): G_k f_k ≤ g_k;
//! 5. torque bounds (2 na): ±τ ≤ τ_max;
//! 6. joint acceleration bounds (2 na): ν̇_j ≤ ub_j, −ν̇_j ≤ −lb_j.
//!
//! The pattern of A depends only on the structure (active feet, hand-frame link); the
//! values are re-emitted every step in the same order ([`crate::sparse`]).

use dhm::{Data, Model};
use nalgebra::{DMatrix, Matrix6xX, SMatrix, SVector, Vector6};

use crate::constraints::contact::WRENCH_ROWS;
use crate::constraints::dynamics::mass_matrix_support;
use crate::elimination::{EliminatedQp, Sources};
use crate::solver::QpProblem;
use crate::sparse::{CscPattern, PatternRecorder, Sink, ValueWriter};
use crate::tasks::{N_ROW_TASKS, TaskRows};

/// Index layout of the QP's variables and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// nv.
    pub nv: usize,
    /// Number of actuated DoFs.
    pub na: usize,
    /// Active feet (0 left, 1 right), in variable order.
    pub feet: Vec<usize>,
    /// First τ column.
    pub c_tau: usize,
    /// First wrench column.
    pub c_f: usize,
    /// First slack column.
    pub c_s: usize,
    /// Number of variables.
    pub n: usize,
    /// First contact-equality row.
    pub r_con: usize,
    /// First task row.
    pub r_task: usize,
    /// Number of equality rows.
    pub n_eq: usize,
    /// First wrench-inequality row.
    pub r_wr: usize,
    /// First torque-bound row.
    pub r_tau: usize,
    /// First acceleration-bound row.
    pub r_acc: usize,
    /// Number of rows.
    pub m: usize,
}

impl Layout {
    /// Layout for a model size, a set of active feet and the row tasks' blocks (one
    /// slack per row, in task order).
    pub fn new(nv: usize, na: usize, active: [bool; 2], tasks: &[TaskRows]) -> Self {
        let feet: Vec<usize> = (0..2).filter(|&k| active[k]).collect();
        let nc = feet.len();
        let n_slack: usize = tasks.iter().map(TaskRows::rows).sum();
        let c_tau = nv;
        let c_f = c_tau + na;
        let c_s = c_f + 6 * nc;
        let r_con = nv;
        let r_task = r_con + 6 * nc;
        let n_eq = r_task + n_slack;
        let r_wr = n_eq;
        let r_tau = r_wr + WRENCH_ROWS * nc;
        let r_acc = r_tau + 2 * na;
        Layout {
            nv,
            na,
            feet,
            c_tau,
            c_f,
            c_s,
            n: c_s + n_slack,
            r_con,
            r_task,
            n_eq,
            r_wr,
            r_tau,
            r_acc,
            m: r_acc + 2 * na,
        }
    }
}

/// Per-step numbers the tasks and constraints computed, ready to be written into the QP.
#[derive(Debug, Clone)]
pub struct Terms {
    /// Sole Jacobian per foot (6 × nv), left then right.
    pub contact_jac: [Matrix6xX<f64>; 2],
    /// Contact-equality right-hand side per foot.
    pub contact_rhs: [Vector6<f64>; 2],
    /// Wrench inequality matrix per foot.
    pub wrench_g: [SMatrix<f64, WRENCH_ROWS, 6>; 2],
    /// Wrench inequality right-hand side per foot.
    pub wrench_rhs: [SVector<f64, WRENCH_ROWS>; 2],
    /// Row tasks' blocks, in QP order ([`crate::tasks::RowTasks::blocks`]).
    pub tasks: [TaskRows; N_ROW_TASKS],
    /// Lower joint-acceleration bounds (na).
    pub acc_lb: Vec<f64>,
    /// Upper joint-acceleration bounds (na).
    pub acc_ub: Vec<f64>,
    /// Torque bounds (na, already scaled).
    pub tau_max: Vec<f64>,
    /// Diagonal of P on ν̇ (nv): postural weights plus regularisation.
    pub p_dv: Vec<f64>,
    /// q on ν̇ (nv): −w a*.
    pub q_dv: Vec<f64>,
    /// Diagonal of P on τ (na).
    pub p_tau: Vec<f64>,
    /// Diagonal of P on each wrench component.
    pub p_f: f64,
}

impl Terms {
    /// Zeroed terms with the row tasks' zero blocks (their rows and supports).
    pub fn new(model: &Model, tasks: [TaskRows; N_ROW_TASKS]) -> Self {
        let (nv, na) = (model.nv(), model.n_actuated());
        Terms {
            contact_jac: [Matrix6xX::zeros(nv), Matrix6xX::zeros(nv)],
            contact_rhs: [Vector6::zeros(); 2],
            wrench_g: [SMatrix::zeros(); 2],
            wrench_rhs: [SVector::zeros(); 2],
            tasks,
            acc_lb: vec![0.0; na],
            acc_ub: vec![0.0; na],
            tau_max: vec![1.0; na],
            p_dv: vec![0.0; nv],
            q_dv: vec![0.0; nv],
            p_tau: vec![0.0; na],
            p_f: 0.0,
        }
    }
}

/// The QP of one structure: layout, sparsity supports, pattern and current values.
#[derive(Debug, Clone)]
pub struct Formulation {
    /// Index layout.
    pub layout: Layout,
    /// Rows of M that can be nonzero, per column.
    pub m_support: Vec<Vec<usize>>,
    /// Columns of each sole Jacobian that can be nonzero (left, right).
    pub foot_support: [Vec<usize>; 2],
    /// The problem handed to the solver.
    pub qp: QpProblem,
    /// Columns (in y = (ν̇, f)) of each row of B = [M_a | −J_c,aᵀ] that can be nonzero
    /// (only for the reduced form).
    b_support: Vec<Vec<usize>>,
    /// B, row-major (na × ny) (only for the reduced form).
    b: Vec<f64>,
    /// Whether the sparse data have been written once.
    filled: bool,
    /// The reduced problem with its equalities eliminated ([`crate::elimination`]), when
    /// asked for: then `qp.reduced` is the problem in z.
    eliminated: Option<EliminatedQp>,
}

impl Formulation {
    /// Builds the pattern for the active feet and the task supports in `terms`; with
    /// `reduced`, also the dense reduced form ([`crate::reduced`]) every step.
    pub fn new(
        model: &Model,
        active: [bool; 2],
        terms: &Terms,
        mass: &DMatrix<f64>,
        reduced: bool,
    ) -> Self {
        let layout = Layout::new(model.nv(), model.n_actuated(), active, &terms.tasks);
        let foot_support = [
            crate::tasks::frame_support(model, model.frame_id("left_sole").unwrap_or(0)),
            crate::tasks::frame_support(model, model.frame_id("right_sole").unwrap_or(0)),
        ];
        let m_support = mass_matrix_support(model);
        let mut f = Formulation {
            qp: QpProblem {
                n: layout.n,
                n_eq: layout.n_eq,
                n_ineq: layout.m - layout.n_eq,
                p_diag: vec![0.0; layout.n],
                q: vec![0.0; layout.n],
                a_pattern: CscPattern::default(),
                a_values: Vec::new(),
                b: vec![0.0; layout.m],
                reduced: None,
            },
            layout,
            m_support,
            foot_support,
            b_support: Vec::new(),
            b: Vec::new(),
            filled: false,
            eliminated: None,
        };
        let mut rec = PatternRecorder::default();
        f.emit_a(mass, terms, &mut rec);
        f.qp.a_pattern = CscPattern::from_recorder(f.layout.m, f.layout.n, &rec);
        f.qp.a_values = vec![0.0; f.qp.a_pattern.nnz()];
        if reduced {
            f.init_reduced();
        }
        f
    }

    /// Number of reduced variables y = (ν̇, f).
    fn ny(&self) -> usize {
        self.layout.nv + 6 * self.layout.feet.len()
    }

    /// Supports of B and the workspaces of the problem in z ([`crate::elimination`]).
    fn init_reduced(&mut self) {
        let l = &self.layout;
        let (nv, na, nc) = (l.nv, l.na, l.feet.len());
        let mut supp: Vec<Vec<usize>> = vec![Vec::new(); na];
        for (j, rows) in self.m_support.iter().enumerate() {
            for &i in rows {
                if i >= 6 {
                    supp[i - 6].push(j);
                }
            }
        }
        for (slot, &foot) in l.feet.iter().enumerate() {
            for &i in &self.foot_support[foot] {
                if i >= 6 {
                    supp[i - 6].extend((0..6).map(|r| nv + 6 * slot + r));
                }
            }
        }
        let e = EliminatedQp::new(l, &self.foot_support, l.n - l.c_s);
        self.qp.reduced = Some(e.problem(l));
        self.eliminated = Some(e);
        self.b_support = supp;
        self.b = vec![0.0; na * (nv + 6 * nc)];
    }

    /// Writes the current values of the problem in z: B, then the elimination, the
    /// cost, the inequalities and the recovery map ([`crate::elimination`]).
    fn fill_reduced(&mut self, data: &Data, t: &Terms) {
        let ny = self.ny();
        let (Some(r), Some(e)) = (self.qp.reduced.as_mut(), self.eliminated.as_mut()) else {
            return;
        };
        fill_b(
            &mut self.b,
            &self.b_support,
            &self.layout,
            ny,
            &data.mass_matrix,
            t,
        );
        let src = Sources {
            layout: &self.layout,
            b_support: &self.b_support,
            b: &self.b,
            data,
            t,
        };
        e.fill(&src, r);
    }

    /// Emits every entry of A (structure-dependent order only).
    fn emit_a<S: Sink>(&self, mass: &DMatrix<f64>, t: &Terms, s: &mut S) {
        let l = &self.layout;
        // 1. Dynamics: M ν̇ − S τ − Σ J_kᵀ f_k.
        for (j, rows) in self.m_support.iter().enumerate() {
            let col = mass.column(j);
            for &i in rows {
                s.put(i, j, col[i]);
            }
        }
        for k in 0..l.na {
            s.put(6 + k, l.c_tau + k, -1.0);
        }
        for (slot, &foot) in l.feet.iter().enumerate() {
            let jac = &t.contact_jac[foot];
            for &i in &self.foot_support[foot] {
                for r in 0..6 {
                    s.put(i, l.c_f + 6 * slot + r, -jac[(r, i)]);
                }
            }
        }
        // 2. Contact accelerations.
        for (slot, &foot) in l.feet.iter().enumerate() {
            let jac = &t.contact_jac[foot];
            for &c in &self.foot_support[foot] {
                for r in 0..6 {
                    s.put(l.r_con + 6 * slot + r, c, jac[(r, c)]);
                }
            }
        }
        // 3. Task rows with their slacks.
        let mut row = 0;
        for task in &t.tasks {
            for &c in &task.cols {
                for r in 0..task.rows() {
                    s.put(l.r_task + row + r, c, task.jac[(r, c)]);
                }
            }
            for r in 0..task.rows() {
                s.put(l.r_task + row + r, l.c_s + row + r, -1.0);
            }
            row += task.rows();
        }
        // 4. Wrench inequalities.
        for (slot, &foot) in l.feet.iter().enumerate() {
            let g = &t.wrench_g[foot];
            for c in 0..6 {
                for r in 0..WRENCH_ROWS {
                    s.put(
                        l.r_wr + WRENCH_ROWS * slot + r,
                        l.c_f + 6 * slot + c,
                        g[(r, c)],
                    );
                }
            }
        }
        // 5.–6. Torque and acceleration bounds.
        for k in 0..l.na {
            s.put(l.r_tau + 2 * k, l.c_tau + k, 1.0);
            s.put(l.r_tau + 2 * k + 1, l.c_tau + k, -1.0);
            s.put(l.r_acc + 2 * k, 6 + k, 1.0);
            s.put(l.r_acc + 2 * k + 1, 6 + k, -1.0);
        }
    }

    /// Writes the current values of A, b, P and q, or, when the formulation was built
    /// with the reduced form, only those of the reduced problem (the sparse data then
    /// keep the values of the first step).
    pub fn fill(&mut self, data: &Data, t: &Terms) {
        if self.qp.reduced.is_some() && self.filled {
            self.fill_reduced(data, t);
            return;
        }
        self.filled = true;
        let mut nz = std::mem::take(&mut self.qp.a_values);
        {
            let mut w = ValueWriter::new(&self.qp.a_pattern, &mut nz);
            self.emit_a(&data.mass_matrix, t, &mut w);
            debug_assert_eq!(w.count(), self.qp.a_pattern.slot.len());
        }
        self.qp.a_values = nz;
        let l = &self.layout;
        let qp = &mut self.qp;
        // b
        for i in 0..l.nv {
            qp.b[i] = -data.bias[i];
        }
        for (slot, &foot) in l.feet.iter().enumerate() {
            for r in 0..6 {
                qp.b[l.r_con + 6 * slot + r] = t.contact_rhs[foot][r];
            }
            for r in 0..WRENCH_ROWS {
                qp.b[l.r_wr + WRENCH_ROWS * slot + r] = t.wrench_rhs[foot][r];
            }
        }
        let mut row = 0;
        for task in &t.tasks {
            for r in 0..task.rows() {
                qp.b[l.r_task + row + r] = task.target[r];
                qp.p_diag[l.c_s + row + r] = task.weight;
            }
            row += task.rows();
        }
        for k in 0..l.na {
            qp.b[l.r_tau + 2 * k] = t.tau_max[k];
            qp.b[l.r_tau + 2 * k + 1] = t.tau_max[k];
            qp.b[l.r_acc + 2 * k] = t.acc_ub[k];
            qp.b[l.r_acc + 2 * k + 1] = -t.acc_lb[k];
        }
        // P, q
        qp.p_diag[..l.nv].copy_from_slice(&t.p_dv);
        qp.q[..l.nv].copy_from_slice(&t.q_dv);
        qp.p_diag[l.c_tau..l.c_f].copy_from_slice(&t.p_tau);
        qp.p_diag[l.c_f..l.c_s].fill(t.p_f);
        self.fill_reduced(data, t);
    }
}

/// B = [M_a | −J_c,aᵀ] (row-major, na × ny) on its support.
fn fill_b(
    b: &mut [f64],
    b_support: &[Vec<usize>],
    l: &Layout,
    ny: usize,
    mass: &DMatrix<f64>,
    t: &Terms,
) {
    let nv = l.nv;
    for k in 0..l.na {
        let row = &mut b[k * ny..(k + 1) * ny];
        for &c in &b_support[k] {
            row[c] = if c < nv {
                mass[(6 + k, c)]
            } else {
                let slot = (c - nv) / 6;
                -t.contact_jac[l.feet[slot]][((c - nv) % 6, 6 + k)]
            };
        }
    }
}
