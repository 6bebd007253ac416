//! Dynamics: joint torques applied as equal and opposite body torques produce the joint
//! accelerations of dhm's forward dynamics (human in the air, gravity on).

mod physics_common;

use dhm::{Data, forward_dynamics};
use nalgebra::DVector;
use physics_common::{Rng, human, random_q, random_v};
use wsm::physics::{JointModel, PhysicsSettings, WorldBuilder};

/// Largest |a − b| relative to max(1, |b|∞).
fn rel_error(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

fn check(joint_model: JointModel, v_scale: f64, dt: f64, tol: f64) {
    let settings = PhysicsSettings {
        joint_model,
        dt,
        ..PhysicsSettings::default()
    };
    let mut rng = Rng(11);
    for (h, bmi) in [(1.50, 16.0), (1.95, 34.0)] {
        let model = human(h, bmi);
        let mut data = Data::new(&model);
        let mut world = WorldBuilder::new(&model, settings.clone()).build().unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..8 {
            let q = random_q(&model, &mut rng);
            let v = random_v(&model, &mut rng, v_scale);
            let tau_a = DVector::from_fn(46, |i, _| rng.range(-0.3, 0.3) * model.dofs[i].tau_max);
            world.set_state(&q, &v).unwrap();
            world.apply_torques(&tau_a).unwrap();
            let (_, v0) = world.state();
            world.step().unwrap();
            let (_, v1) = world.state();
            let a_rapier = (&v1 - &v0) / dt;
            let mut tau = DVector::zeros(model.nv());
            tau.rows_mut(6, 46).copy_from(&tau_a);
            let a_dhm = forward_dynamics(&model, &mut data, &q, &v, &tau).unwrap();
            let e = rel_error(&a_rapier, &a_dhm);
            worst = worst.max(e);
            assert!(
                e < tol,
                "{joint_model:?} H {h}: relative acceleration error {e:e}"
            );
        }
        eprintln!("{joint_model:?} H {h} |v| {v_scale}: worst relative error {worst:e}");
    }
}

#[test]
fn revolute_torques_give_dhm_accelerations_at_rest() {
    check(JointModel::Revolute, 0.0, 1e-6, 1e-6);
}

#[test]
fn hybrid_torques_give_dhm_accelerations_at_rest() {
    check(JointModel::Hybrid, 0.0, 1e-6, 1e-6);
}

#[test]
fn revolute_torques_give_dhm_accelerations_moving() {
    check(JointModel::Revolute, 1.0, 1e-7, 1e-5);
}

#[test]
fn hybrid_torques_give_dhm_accelerations_moving() {
    check(JointModel::Hybrid, 1.0, 1e-7, 1e-5);
}
