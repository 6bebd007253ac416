//! Stepping into place: the initial configuration that puts both soles flat on the ground
//! at the chosen feet positions, closest to the N-pose.
//!
//! Damped Gauss–Newton on the sole placements (12 rows, weight 1) with the pelvis kept
//! upright and above the feet midpoint (5 rows, weight 0.1) and a pull towards the N-pose
//! (all DoFs, weight 1e-3), joint limits enforced by clipping after every iteration.

use dhm::{Data, Model, frame_jacobian, frame_placement};
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3, Vector6,
};

use crate::scenario::Scenario;

/// Feet placements from the optimised parameters: the midpoint is the stance origin plus
/// (x_root, y_root); the left foot is δx/2 ahead and δy/2 to the left of it, the right foot
/// the opposite; both face +x. Returns (left, right) sole placements on the ground.
pub fn feet_placements(
    scenario: &Scenario,
    dx: f64,
    dy: f64,
    x_root: f64,
    y_root: f64,
) -> (Isometry3<f64>, Isometry3<f64>) {
    let o = scenario.stance.origin;
    let mid = Vector3::new(o[0] + x_root, o[1] + y_root, 0.0);
    let half = Vector3::new(0.5 * dx, 0.5 * dy, 0.0);
    let at =
        |p: Vector3<f64>| Isometry3::from_parts(Translation3::from(p), UnitQuaternion::identity());
    (at(mid + half), at(mid - half))
}

fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// The standing configuration with soles at `left`/`right` (world), or `None` when the
/// feet cannot both be reached flat (error above 1 mm / 0.5° after the iterations).
pub fn standing_configuration(
    model: &Model,
    left: &Isometry3<f64>,
    right: &Isometry3<f64>,
) -> Option<DVector<f64>> {
    let mut data = Data::new(model);
    let nv = model.nv();
    let mut q = model.neutral.clone();
    // Start with the pelvis above the feet midpoint, at the N-pose height.
    let mid = (left.translation.vector + right.translation.vector) * 0.5;
    let feet_mid_n = {
        dhm::forward_kinematics(model, &mut data, &q);
        let l = frame_placement(model, &data, model.frame_id("left_sole")?)
            .translation
            .vector;
        let r = frame_placement(model, &data, model.frame_id("right_sole")?)
            .translation
            .vector;
        (l + r) * 0.5
    };
    q[0] += mid.x - feet_mid_n.x;
    q[1] += mid.y - feet_mid_n.y;
    let pelvis_xy = Vector3::new(q[0], q[1], 0.0);
    let soles = [
        (model.frame_id("left_sole")?, *left),
        (model.frame_id("right_sole")?, *right),
    ];
    let mut jac = Matrix6xX::zeros(nv);
    for _ in 0..100 {
        dhm::forward_kinematics(model, &mut data, &q);
        let mut h = DMatrix::<f64>::zeros(nv, nv);
        let mut g = DVector::<f64>::zeros(nv);
        let mut worst: f64 = 0.0;
        for (id, target) in &soles {
            frame_jacobian(model, &data, *id, &mut jac);
            let e = pose_error(&frame_placement(model, &data, *id), target);
            worst = worst
                .max(e.fixed_rows::<3>(0).norm())
                .max(e.fixed_rows::<3>(3).norm() * 0.1);
            h += jac.transpose() * &jac;
            g += jac.transpose() * e;
        }
        if worst < 1e-9 {
            break;
        }
        // Pelvis upright and above the midpoint (root DoFs 0, 1 and 3–5, pelvis frame).
        let w_pelvis = 0.1;
        let rot = dhm::lie::base_rotation(&q);
        let e_rot = rot.inverse() * (-rot.scaled_axis());
        let e_xy = rot.inverse() * (pelvis_xy - Vector3::new(q[0], q[1], 0.0));
        for k in 0..3 {
            h[(3 + k, 3 + k)] += w_pelvis;
            g[3 + k] += w_pelvis * e_rot[k];
        }
        for k in 0..2 {
            h[(k, k)] += w_pelvis;
            g[k] += w_pelvis * e_xy[k];
        }
        let to_neutral = dhm::difference(model, &q, &model.neutral);
        for k in 6..nv {
            h[(k, k)] += 1e-3;
            g[k] += 1e-3 * to_neutral[k];
        }
        let step = h.cholesky()?.solve(&g);
        q = dhm::integrate(model, &q, &step, 1.0);
        for d in &model.dofs {
            q[d.idx_q] = q[d.idx_q].clamp(d.lower, d.upper);
        }
    }
    dhm::forward_kinematics(model, &mut data, &q);
    for (id, target) in &soles {
        let e = pose_error(&frame_placement(model, &data, *id), target);
        if e.fixed_rows::<3>(0).norm() > 1e-3 || e.fixed_rows::<3>(3).norm() > 0.5f64.to_radians() {
            return None;
        }
    }
    Some(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_staggered_stance_is_reached_flat() {
        let m =
            dhm::build_human(&dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap()).unwrap();
        let at = |x, y| Isometry3::translation(x, y, 0.0);
        for (l, r) in [
            (at(0.1, 0.2), at(-0.1, -0.2)),
            (at(-0.3, 0.15), at(0.0, -0.05)),
            (at(0.0, 0.05), at(0.0, -0.05)),
        ] {
            let q = standing_configuration(&m, &l, &r).expect("reachable stance");
            let mut d = Data::new(&m);
            dhm::forward_kinematics(&m, &mut d, &q);
            let pl = frame_placement(&m, &d, m.frame_id("left_sole").unwrap());
            // The function's contract: within 1 mm and 0.5° (joint limits may stop it short).
            assert!((pl.translation.vector - l.translation.vector).norm() < 1e-3);
            assert!(pl.rotation.angle() < 0.5f64.to_radians());
        }
        // Feet 2 m apart are out of reach.
        assert!(standing_configuration(&m, &at(0.0, 1.0), &at(0.0, -1.0)).is_none());
    }
}
