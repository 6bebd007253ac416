//! Errors of a control step. Every failure is a value ([`WbcError`]); the activity turns it
//! into early termination. The controller never panics on bad data.

use crate::solver::SolveStatus;

/// Why a control step produced no torques.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WbcError {
    /// A NaN or infinity in the input (state, `dhm::Data`, references or QP data).
    #[error("non-finite value in {0}")]
    NonFinite(&'static str),
    /// The QP solver did not report `Solved` (infeasible, almost solved, iteration or
    /// time limit, numerical error).
    #[error("QP not solved: {status:?} after {iterations} iterations")]
    NotSolved {
        /// Status reported by the solver.
        status: SolveStatus,
        /// Interior-point iterations performed.
        iterations: u32,
    },
    /// The solver rejected the problem at setup or on a data update.
    #[error("QP solver setup failed: {0}")]
    Setup(String),
    /// The solved torques or wrenches failed the output check (bounds, finiteness).
    #[error("output check failed: {0}")]
    InvalidOutput(String),
    /// A frame name the model does not have.
    #[error("unknown frame `{0}`")]
    UnknownFrame(String),
    /// A model the controller cannot drive (e.g. no sole geometry).
    #[error("unsupported model: {0}")]
    Model(String),
}
