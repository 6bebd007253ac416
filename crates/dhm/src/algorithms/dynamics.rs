//! Everything a controller needs in one pass, forward dynamics and energy.

use nalgebra::DVector;

use crate::algorithms::com::{com_drift_from_velocities, com_terms_from_composites};
use crate::algorithms::crba::{composite_inertias, mass_matrix_from_composites};
use crate::algorithms::kinematics::forward_kinematics_with_velocity;
use crate::algorithms::rnea::rnea_from_placements;
use crate::data::Data;
use crate::model::Model;

/// One pass for a control step, for q (nq) and ν (nv): placements, velocities and drifts of
/// every link (so [`crate::algorithms::frame_jacobian`] / `frame_drift` can follow),
/// M(q) in `data.mass_matrix`, h(q, ν) in `data.bias`, CoM, CoM velocity, CoM Jacobian
/// (3 × nv) and CoM drift.
pub fn compute_all_terms(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) {
    forward_kinematics_with_velocity(model, data, q, v);
    composite_inertias(model, data);
    mass_matrix_from_composites(model, data);
    com_terms_from_composites(model, data);
    com_drift_from_velocities(model, data);
    // The RNEA overwrites link velocities with identical values; keep the drifts.
    rnea_from_placements(model, data, Some(v), None, true);
    data.bias.copy_from(&data.tau);
}

/// The velocity-dependent terms of [`compute_all_terms`] for a new velocity ν (nv) at the
/// configuration of the last `compute_all_terms`: link velocities and drifts (so frame
/// velocities and drifts), the CoM velocity and drift, and the bias forces h(q, ν). The
/// mass matrix, placements, Jacobians and CoM are those of that call, unchanged. The
/// result equals `compute_all_terms(model, data, q, v)` bit for bit, at the cost of the
/// velocity pass alone (no kinematics, no composite inertias, no mass matrix).
pub fn update_velocity_terms(model: &Model, data: &mut Data, v: &DVector<f64>) {
    crate::algorithms::kinematics::velocity_kinematics(model, data, v);
    com_drift_from_velocities(model, data);
    rnea_from_placements(model, data, Some(v), None, true);
    data.bias.copy_from(&data.tau);
}

/// Forward dynamics ν̇ = M⁻¹(τ − h) for q (nq), ν (nv) and generalized forces τ (nv,
/// the first 6 being a wrench on the free root, usually zero). Returns `None` when M is
/// not positive definite. Dense Cholesky: for tests and reference rollouts.
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
) -> Option<DVector<f64>> {
    compute_all_terms(model, data, q, v);
    let rhs = tau - &data.bias;
    let chol = data.mass_matrix.clone().cholesky()?;
    Some(chol.solve(&rhs))
}

/// Kinetic energy ½ νᵀ M(q) ν [J].
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &DVector<f64>, v: &DVector<f64>) -> f64 {
    crate::algorithms::crba(model, data, q);
    0.5 * v.dot(&(&data.mass_matrix * v))
}
