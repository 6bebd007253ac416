//! Rigid-body algorithms as free functions on (`&Model`, `&mut Data`), Pinocchio style.
//!
//! Conventions: q = (pelvis position, quaternion x y z w, joint angles) ∈ ℝ^{nq};
//! ν = (pelvis linear, angular velocity in the pelvis frame, joint rates) ∈ ℝ^{nv}.
//! Frame Jacobians and drifts are **LOCAL_WORLD_ALIGNED**: rows (linear velocity of the
//! frame origin, angular velocity), both in world axes.

pub mod com;
pub mod crba;
pub mod dynamics;
pub mod kinematics;
pub mod lie;
pub mod rnea;

pub use com::{center_of_mass, com_jacobian};
pub use crba::crba;
pub use dynamics::{compute_all_terms, forward_dynamics, kinetic_energy, update_velocity_terms};
pub use kinematics::{
    forward_kinematics, forward_kinematics_with_velocity, frame_drift, frame_jacobian,
    frame_placement, frame_velocity,
};
pub use lie::{difference, integrate, normalize};
pub use rnea::{gravity, nonlinear_effects, rnea};
