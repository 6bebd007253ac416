//! Per-step diagnostics of the evaluation loop, for `WSM_LOG=debug` / `WSM_LOG=trace`:
//! what the physics did versus what the controller predicted, where the torques and
//! accelerations peak. Nothing here runs unless the level is enabled.

use dhm::Model;
use nalgebra::DVector;
use wbc::StepOutput;

use crate::physics::PhysicsHuman;

/// Name of generalized velocity index `j` (`root0`…`root5`, then the DoF names).
pub fn dof_name(model: &Model, j: usize) -> String {
    if j < 6 {
        format!("root{j}")
    } else {
        model.dofs[j - 6].name.clone()
    }
}

/// Logs the state of a step: at TRACE the largest gap between the measured ν and the one
/// the previous QP predicted (ν_est + dt·ν̇), divided by dt [rad/s² or m/s²]; at DEBUG the
/// pelvis height, the fastest DoF, the foot normal forces.
#[allow(clippy::too_many_arguments)]
pub fn log_state(
    model: &Model,
    physics: &PhysicsHuman,
    t: f64,
    q: &DVector<f64>,
    v_measured: &DVector<f64>,
    v_estimate: &DVector<f64>,
    predicted: Option<&DVector<f64>>,
    dt: f64,
    solved: bool,
) {
    if let Some(pred) = predicted.filter(|_| tracing::enabled!(tracing::Level::TRACE)) {
        let e: DVector<f64> = (v_measured - pred) / dt;
        let j = e.iamax();
        tracing::trace!(t, mismatch = e[j], dof = dof_name(model, j), "prediction");
    }
    if tracing::enabled!(tracing::Level::DEBUG) {
        let fc = physics.foot_contacts();
        tracing::debug!(
            t,
            pelvis_z = q[2],
            v_max = v_measured.amax(),
            v_max_dof = dof_name(model, v_measured.iamax()),
            v_estimate_max = v_estimate.amax(),
            f_left = fc.left.normal_force,
            f_right = fc.right.normal_force,
            points_left = fc.left.points,
            points_right = fc.right.points,
            cop_left = ?fc.left.cop.map(|c| [c.x, c.y]),
            cop_right = ?fc.right.cop.map(|c| [c.x, c.y]),
            ok = solved,
            "step"
        );
    }
}

/// Logs (TRACE) the largest |τ|/τ_max and |ν̇| of a QP solution and where they are.
pub fn log_qp(model: &Model, out: &StepOutput) {
    if !tracing::enabled!(tracing::Level::TRACE) {
        return;
    }
    let (i, ratio) = out
        .tau
        .iter()
        .zip(&model.dofs)
        .map(|(t, d)| t.abs() / d.tau_max)
        .enumerate()
        .fold((0, 0.0), |b, (i, r)| if r > b.1 { (i, r) } else { b });
    tracing::trace!(
        tau_ratio = ratio,
        tau_dof = model.dofs[i].name.as_str(),
        iters = out.iterations,
        dv_max = out.dv.amax(),
        dv_dof = dof_name(model, out.dv.iamax()),
        limits_relaxed = out.limits_relaxed,
        fz_left = out.wrenches[0].map_or(0.0, |w| w[2]),
        fz_right = out.wrenches[1].map_or(0.0, |w| w[2]),
        "qp"
    );
}
