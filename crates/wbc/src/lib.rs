//! # wbc — TSID-style QP whole-body controller on Clarabel
//!
//! Every control step turns the activity's references into joint torques by solving
//! (SPEC §3.2, Table I)
//!
//! ```text
//! min_χ Σ_i w_i ‖A_i χ − a_i‖²  s.t.  M ν̇ + h = S τ + Σ_k J_ckᵀ f_k, contacts, bounds
//! ```
//!
//! over χ = (ν̇, τ, f). Modules:
//! * [`tasks`]: hand (6D), gaze, CoM (horizontal), postural groups, torque minimisation;
//! * [`constraints`]: dynamics, rigid foot contacts with friction/CoP/unilateral
//!   constraints, torque bounds, joint limits as acceleration bounds;
//! * [`formulation`]: one QP with diagonal P and a fixed sparse pattern of A;
//! * [`solver`]: the [`QpSolver`] trait and Clarabel ([`ClarabelQp`]);
//! * [`controller`]: [`Controller`], references in, [`StepOutput`] (τ, ν̇, wrenches,
//!   status, iterations, task errors) or a [`WbcError`] out;
//! * [`plant`]: a rigid-contact forward-dynamics plant for tests;
//! * [`params`]: [`ControllerParams`], every entry of Table I;
//! * [`reference`]: hand references and [`MinJerk`] trajectories.

pub mod constraints;
pub mod controller;
pub mod error;
pub mod formulation;
pub mod params;
pub mod plant;
pub mod reference;
pub mod solver;
pub mod sparse;
pub mod tasks;

pub use controller::{Controller, StepOutput, StepTiming};
pub use error::WbcError;
pub use params::{
    BoundSettings, ContactSettings, ControllerParams, OPTIMISED_BOUNDS, OPTIMISED_NAMES,
    RegularizationSettings, SolverSettings,
};
pub use plant::{ContactPlant, PlantState};
pub use reference::{Foot, HandReference, MinJerk};
pub use solver::{ClarabelQp, QpProblem, QpSolver, SolveStatus};
pub use tasks::TaskErrors;
