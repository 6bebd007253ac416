//! Analysis series ([method §8.5](../../../../docs/method.md#85-time-series-of-one-behaviour)): back flexion (REBA trunk flexion), CoM stability margin,
//! normalised joint torques.

use dhm::{Data, Model};
use nalgebra::{DVector, Vector3};

/// Per-joint normalised effort max_i |τ_n,i| / τ_max,n,i, one entry per anatomical joint of
/// the model, for actuated torques τ (46).
pub fn joint_effort(model: &Model, tau: &DVector<f64>, out: &mut Vec<f64>) {
    out.clear();
    for j in &model.joints {
        let m = j
            .dofs
            .iter()
            .map(|&d| tau[d].abs() / model.dofs[d].tau_max)
            .fold(0.0, f64::max);
        out.push(m);
    }
}

/// Back flexion [deg]: the angle between the vertical and the pelvis → neck (C7T1) line
/// projected on the sagittal plane (world x–z; the worker faces +x), positive forward.
/// Requires forward kinematics in `data`.
pub fn back_flexion_deg(model: &Model, data: &Data) -> f64 {
    let pelvis = model.bodies[model.body_id("pelvis").expect("pelvis")].link;
    let neck = model.bodies[model.body_id("neck").expect("neck")].link;
    let d = data.pos[neck] - data.pos[pelvis];
    d.x.atan2(d.z).to_degrees()
}

/// CoM stability margin [m]: the front edge of the support polygon (the soles' toe-side
/// corners, the farther forward) minus the CoM's x. Positive when the CoM is behind the
/// front edge. Requires forward kinematics in `data`.
pub fn com_margin(model: &Model, data: &Data, com: &Vector3<f64>) -> f64 {
    let sole = model.sole.expect("the human has soles");
    let mut front = f64::NEG_INFINITY;
    for name in ["left_sole", "right_sole"] {
        let p = dhm::frame_placement(model, data, model.frame_id(name).expect("sole frame"));
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0)] {
            let c = p * nalgebra::Point3::new(0.5 * sx * sole.length, 0.5 * sy * sole.width, 0.0);
            front = front.max(c.x);
        }
    }
    front - com.x
}

/// Indices (in the 46 actuated DoFs) of the lumbar joint's DoFs (l5s1).
pub fn lumbar_dofs(model: &Model) -> Vec<usize> {
    model
        .joints
        .iter()
        .find(|j| j.name == "l5s1")
        .map(|j| j.dofs.clone())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upright_n_pose_has_no_back_flexion_and_a_positive_margin() {
        let m =
            dhm::build_human(&dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap()).unwrap();
        let mut d = Data::new(&m);
        let com = dhm::center_of_mass(&m, &mut d, &m.neutral);
        assert!(back_flexion_deg(&m, &d).abs() < 1e-9);
        let margin = com_margin(&m, &d, &com);
        assert!(margin > 0.05 && margin < 0.25, "margin {margin}");
        // Bending the lumbar joints forward by 20° each tilts the back by 40° at most.
        let mut q = m.neutral.clone();
        for name in ["l5s1_flexion", "t12l1_flexion"] {
            q[m.dofs[m.dof_id(name).unwrap()].idx_q] = 20f64.to_radians();
        }
        dhm::forward_kinematics(&m, &mut d, &q);
        let f = back_flexion_deg(&m, &d);
        assert!(f > 15.0 && f <= 40.0 + 1e-9, "back flexion {f}");
    }
}
