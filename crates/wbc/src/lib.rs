//! # wbc — TSID-style QP whole-body controller on Clarabel
//!
//! Every control step turns the activity's references into joint torques by solving
//! ([method §5.1](../../../docs/method.md#51-the-quadratic-program), [Table I](../../../docs/method.md#54-table-i-controller-parameters))
//!
//! ```text
//! min_χ Σ_i w_i ‖A_i χ − a_i‖²  s.t.  M ν̇ + h = S τ + Σ_k J_ckᵀ f_k, contacts, bounds
//! ```
//!
//! over χ = (ν̇, τ, f). Modules:
//! * [`tasks`]: hand (6D), gaze, CoM (horizontal), postural groups, torque minimisation;
//! * [`constraints`]: dynamics, rigid foot contacts with friction/CoP/unilateral
//!   constraints, torque bounds, joint limits as acceleration bounds;
//! * [`formulation`]: one QP with diagonal P and a fixed sparse pattern of A, and on
//!   request its exactly reduced dense form ([`reduced`]: τ substituted, the 18
//!   equalities eliminated ([`elimination`]), task rows in H);
//! * [`solver`]: the [`QpSolver`] trait, Clarabel ([`ClarabelQp`], the reference solver,
//!   on the sparse QP) and the choice between solvers ([`AnyQp`], [`QpMethod`]);
//! * [`dual_active_set`]: a dense Goldfarb–Idnani dual active-set solver on the reduced
//!   QP ([`DualActiveSetQp`], the default: ~4× faster per step, cross-checked against
//!   Clarabel in `tests/solvers.rs`);
//! * [`controller`]: [`Controller`], references in, [`StepOutput`] (τ, ν̇, wrenches,
//!   status, iterations, task errors) or a [`WbcError`] out;
//! * [`estimation`]: contact-consistent velocity estimate for compliant simulators;
//! * [`plant`]: a rigid-contact forward-dynamics plant for tests;
//! * [`params`]: [`ControllerParams`], every entry of Table I;
//! * [`reference`]: hand references and [`MinJerk`] trajectories.

pub mod constraints;
pub mod controller;
pub mod dual_active_set;
pub mod elimination;
pub mod error;
pub mod estimation;
pub mod formulation;
pub mod params;
pub mod plant;
pub mod reduced;
pub mod reference;
#[doc(hidden)]
pub mod scenes;
pub mod solver;
pub mod sparse;
pub mod tasks;

pub use controller::{Controller, StepOutput, StepTiming};
pub use dual_active_set::DualActiveSetQp;
pub use error::WbcError;
pub use params::{
    BoundSettings, ContactSettings, ControllerParams, OPTIMISED_BOUNDS, OPTIMISED_NAMES, QpMethod,
    RegularizationSettings, SolverSettings,
};
pub use plant::{ContactPlant, PlantState};
pub use reference::{Foot, HandReference, MinJerk, min_jerk_pose, min_jerk_profile};
pub use solver::{AnyQp, ClarabelQp, QpProblem, QpSolver, SolveStatus};
pub use tasks::TaskErrors;
