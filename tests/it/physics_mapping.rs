//! Mapping between dhm's configuration and the Rapier multibody: for random
//! configurations, dhm's forward kinematics equals Rapier's link poses (1e-9), and the
//! state read back equals the state set.

use crate::physics_common::{Rng, human, random_q, random_v};
use dhm::{Data, forward_kinematics};
use nalgebra::{DVector, Isometry3, Rotation3, UnitQuaternion};
use wsm_core::physics::{JointModel, PhysicsSettings, WorldBuilder};

fn dhm_pose(data: &Data, link: usize) -> Isometry3<f64> {
    Isometry3::from_parts(
        data.pos[link].into(),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(data.rot[link])),
    )
}

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        (a.rotation.inverse() * b.rotation).angle(),
    )
}

fn check_model(joint_model: JointModel) {
    let settings = PhysicsSettings {
        joint_model,
        ..PhysicsSettings::default()
    };
    let mut rng = Rng(7);
    for (h, bmi) in [(1.50, 16.0), (1.75, 24.0), (1.95, 34.0)] {
        let model = human(h, bmi);
        let mut data = Data::new(&model);
        let mut world = WorldBuilder::new(&model, settings.clone()).build().unwrap();
        let expected_links = match joint_model {
            JointModel::Revolute => model.links.len(),
            JointModel::Hybrid => 31,
        };
        assert_eq!(world.n_links(), expected_links);
        for _ in 0..10 {
            let q = random_q(&model, &mut rng);
            let v = random_v(&model, &mut rng, 1.0);
            world.set_state(&q, &v).unwrap();
            forward_kinematics(&model, &mut data, &q);
            for l in world.simulated_links() {
                let (dp, dr) = pose_error(&world.link_pose(l).unwrap(), &dhm_pose(&data, l));
                assert!(
                    dp < 1e-9 && dr < 1e-9,
                    "{joint_model:?} link {l}: {dp:e} m, {dr:e} rad"
                );
            }
            for (b, body) in model.bodies.iter().enumerate() {
                let (dp, dr) =
                    pose_error(&world.body_pose(b).unwrap(), &dhm_pose(&data, body.link));
                assert!(
                    dp < 1e-9 && dr < 1e-9,
                    "{joint_model:?} body {}: {dp:e}, {dr:e}",
                    body.name
                );
            }
            let (q2, v2) = world.state();
            let dq = dhm::difference(&model, &q, &q2);
            assert!(
                dq.amax() < 1e-9,
                "{joint_model:?} q round trip {:e}",
                dq.amax()
            );
            assert!(
                (&v2 - &v).amax() < 1e-9,
                "{joint_model:?} ν round trip {:e}",
                (&v2 - &v).amax()
            );
        }
    }
}

#[test]
fn revolute_model_matches_dhm_kinematics() {
    check_model(JointModel::Revolute);
}

#[test]
fn hybrid_model_matches_dhm_kinematics() {
    check_model(JointModel::Hybrid);
}

#[test]
fn mass_and_sizes_match_the_model() {
    let model = human(1.75, 24.0);
    let world = WorldBuilder::new(&model, PhysicsSettings::default())
        .build()
        .unwrap();
    let mass: f64 = world.rapier().bodies.iter().map(|(_, b)| b.mass()).sum();
    assert!(
        (mass - model.total_mass()).abs() < 1e-9 * model.total_mass(),
        "{mass}"
    );
    let (q, v) = world.state();
    assert_eq!((q.len(), v.len()), (model.nq(), model.nv()));
    assert_eq!(world.torques(), &DVector::zeros(46));
    // No joint damping, the free root's included.
    let mb = world
        .rapier()
        .multibody_joints
        .multibodies()
        .next()
        .unwrap();
    assert!(mb.damping().iter().all(|&d| d == 0.0));
}
