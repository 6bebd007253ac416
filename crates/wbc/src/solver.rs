//! The QP solver interface ([`QpSolver`]) and its Clarabel implementation
//! ([`ClarabelQp`]). Problem form (Clarabel's):
//!
//! ```text
//! min ½ xᵀ P x + qᵀ x   s.t.  A x + s = b,  s ∈ {0}^{n_eq} × ℝ₊^{n_ineq}
//! ```
//!
//! with P diagonal and A in a fixed CSC pattern. One Clarabel `DefaultSolver` is kept per
//! pattern and fed new values every step with `update_P / update_q / update_A / update_b`
//! (no presolve, no dropped zeros, so updates are always allowed).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use serde::{Deserialize, Serialize};

use crate::dual_active_set::DualActiveSetQp;
use crate::error::WbcError;
use crate::params::{QpMethod, SolverSettings};
use crate::reduced::ReducedQp;
use crate::sparse::CscPattern;

/// Outcome of a QP solve (a solver-independent copy of Clarabel's status).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SolveStatus {
    /// Solved to the requested accuracy.
    Solved,
    /// Solved to reduced accuracy only (rejected by the controller).
    AlmostSolved,
    /// Primal infeasible (e.g. torque limits too low to hold the body).
    PrimalInfeasible,
    /// Dual infeasible (unbounded).
    DualInfeasible,
    /// Iteration limit.
    MaxIterations,
    /// Time limit.
    MaxTime,
    /// Numerical error, lack of progress, or anything else.
    Failed,
    /// The solver has not run.
    Unsolved,
}

impl From<SolverStatus> for SolveStatus {
    fn from(s: SolverStatus) -> Self {
        match s {
            SolverStatus::Solved => SolveStatus::Solved,
            SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                SolveStatus::PrimalInfeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                SolveStatus::DualInfeasible
            }
            SolverStatus::MaxIterations => SolveStatus::MaxIterations,
            SolverStatus::MaxTime => SolveStatus::MaxTime,
            SolverStatus::Unsolved => SolveStatus::Unsolved,
            _ => SolveStatus::Failed,
        }
    }
}

/// A QP in the form above, with P diagonal.
#[derive(Debug, Clone, Default)]
pub struct QpProblem {
    /// Number of variables.
    pub n: usize,
    /// Number of equality rows (first in A).
    pub n_eq: usize,
    /// Number of inequality rows (after the equalities).
    pub n_ineq: usize,
    /// Diagonal of P (n).
    pub p_diag: Vec<f64>,
    /// Linear cost q (n).
    pub q: Vec<f64>,
    /// Pattern of A ((n_eq + n_ineq) × n).
    pub a_pattern: CscPattern,
    /// Values of A in the pattern's order.
    pub a_values: Vec<f64>,
    /// Right-hand side b (n_eq + n_ineq).
    pub b: Vec<f64>,
    /// The same problem in exactly reduced dense form, filled only for solvers that ask
    /// for it ([`QpSolver::wants_reduced`]).
    pub reduced: Option<ReducedQp>,
}

impl QpProblem {
    /// True when every number of the problem is finite.
    pub fn is_finite(&self) -> bool {
        [&self.p_diag, &self.q, &self.a_values, &self.b]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
            && self.reduced.as_ref().is_none_or(|r| r.is_finite())
    }
}

/// A QP solver for a sequence of problems sharing one pattern.
pub trait QpSolver {
    /// Prepares for a new pattern (and loads the values of `qp`).
    fn setup(&mut self, qp: &QpProblem) -> Result<(), WbcError>;
    /// Solves `qp` (same pattern as at the last setup); writes the primal solution into
    /// `x` (n) and returns the status and the iteration count.
    fn solve(&mut self, qp: &QpProblem, x: &mut [f64]) -> (SolveStatus, u32);
    /// Whether the solver reads [`QpProblem::reduced`] (then the formulation fills it).
    fn wants_reduced(&self) -> bool {
        false
    }
}

/// Clarabel (interior point, sparse LDL) as a [`QpSolver`].
pub struct ClarabelQp {
    settings: SolverSettings,
    raw: Option<DefaultSettings<f64>>,
    solver: Option<DefaultSolver<f64>>,
    fresh: bool,
}

impl ClarabelQp {
    /// A solver with the given settings (set up on the first problem).
    pub fn new(settings: SolverSettings) -> Self {
        ClarabelQp {
            settings,
            raw: None,
            solver: None,
            fresh: false,
        }
    }

    /// A solver with Clarabel's own settings, for experiments (`presolve_enable` and
    /// `input_sparse_dropzeros` are forced off so that data updates stay allowed).
    pub fn with_clarabel_settings(raw: DefaultSettings<f64>) -> Self {
        ClarabelQp {
            settings: SolverSettings::default(),
            raw: Some(raw),
            solver: None,
            fresh: false,
        }
    }

    fn clarabel_settings(&self) -> DefaultSettings<f64> {
        if let Some(raw) = &self.raw {
            return DefaultSettings {
                presolve_enable: false,
                input_sparse_dropzeros: false,
                ..raw.clone()
            };
        }
        let s = &self.settings;
        DefaultSettings {
            verbose: false,
            max_iter: s.max_iter,
            time_limit: s.time_limit.unwrap_or(f64::INFINITY),
            tol_feas: s.tol_feas,
            tol_gap_abs: s.tol_gap,
            tol_gap_rel: s.tol_gap,
            equilibrate_enable: s.equilibrate,
            iterative_refinement_enable: s.iterative_refinement,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            ..DefaultSettings::default()
        }
    }
}

impl QpSolver for ClarabelQp {
    fn setup(&mut self, qp: &QpProblem) -> Result<(), WbcError> {
        let n = qp.n;
        let p = CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), qp.p_diag.clone());
        let pat = &qp.a_pattern;
        let a = CscMatrix::new(
            pat.m,
            pat.n,
            pat.colptr.clone(),
            pat.rowval.clone(),
            qp.a_values.clone(),
        );
        let cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(qp.n_eq), NonnegativeConeT(qp.n_ineq)];
        let solver = DefaultSolver::new(&p, &qp.q, &a, &qp.b, &cones, self.clarabel_settings())
            .map_err(|e| WbcError::Setup(format!("{e:?}")))?;
        if !solver.is_data_update_allowed() {
            return Err(WbcError::Setup("Clarabel reduced the problem".into()));
        }
        self.solver = Some(solver);
        self.fresh = true;
        Ok(())
    }

    fn solve(&mut self, qp: &QpProblem, x: &mut [f64]) -> (SolveStatus, u32) {
        let Some(solver) = self.solver.as_mut() else {
            return (SolveStatus::Unsolved, 0);
        };
        if !self.fresh {
            let ok = solver.update_P(&qp.p_diag).is_ok()
                && solver.update_q(&qp.q).is_ok()
                && solver.update_A(&qp.a_values).is_ok()
                && solver.update_b(&qp.b).is_ok();
            if !ok {
                return (SolveStatus::Failed, 0);
            }
        }
        self.fresh = false;
        solver.solve();
        let sol = &solver.solution;
        x.copy_from_slice(&sol.x);
        (sol.status.into(), sol.iterations)
    }
}

/// The solver chosen by [`SolverSettings::method`]: Clarabel or the dual active set.
pub enum AnyQp {
    /// [`ClarabelQp`] on the full sparse QP (boxed: Clarabel's solver state is large).
    Clarabel(Box<ClarabelQp>),
    /// [`DualActiveSetQp`] on the reduced dense QP (boxed like Clarabel's).
    DualActiveSet(Box<DualActiveSetQp>),
}

impl AnyQp {
    /// The solver of `settings.method`.
    pub fn new(settings: &SolverSettings) -> Self {
        match settings.method {
            QpMethod::Clarabel => AnyQp::Clarabel(Box::new(ClarabelQp::new(settings.clone()))),
            QpMethod::DualActiveSet => {
                let mut s = DualActiveSetQp::default();
                s.warm_start = settings.warm_start;
                AnyQp::DualActiveSet(Box::new(s))
            }
        }
    }
}

impl QpSolver for AnyQp {
    fn setup(&mut self, qp: &QpProblem) -> Result<(), WbcError> {
        match self {
            AnyQp::Clarabel(s) => s.setup(qp),
            AnyQp::DualActiveSet(s) => s.setup(qp),
        }
    }

    fn solve(&mut self, qp: &QpProblem, x: &mut [f64]) -> (SolveStatus, u32) {
        match self {
            AnyQp::Clarabel(s) => s.solve(qp, x),
            AnyQp::DualActiveSet(s) => s.solve(qp, x),
        }
    }

    fn wants_reduced(&self) -> bool {
        match self {
            AnyQp::Clarabel(s) => s.wants_reduced(),
            AnyQp::DualActiveSet(s) => s.wants_reduced(),
        }
    }
}
