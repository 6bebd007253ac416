//! Dynamics: joint torques applied as equal and opposite body torques produce the joint
//! accelerations of dhm's forward dynamics (human in the air, gravity on).

use crate::physics_common::{Rng, human, random_q, random_v};
use dhm::{Data, forward_dynamics};
use nalgebra::DVector;
use wsm_core::physics::{JointModel, PhysicsSettings, WorldBuilder};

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

/// With the tool welded to the right hand (the grasp), Rapier's accelerations equal dhm's
/// on the model carrying the tool as a payload of the hand body, and dhm's forward
/// kinematics of the state still gives Rapier's link poses (the weld adds a link to the
/// multibody, no DoF).
#[test]
fn tool_in_hand_gives_dhm_accelerations_with_payload() {
    use nalgebra::{Isometry3, Point3, Vector3};
    let dt = 1e-6;
    let settings = PhysicsSettings {
        dt,
        ..PhysicsSettings::default()
    };
    let mut rng = Rng(5);
    let model = human(1.75, 24.0);
    let q = random_q(&model, &mut rng);
    let v = DVector::zeros(model.nv());
    let mut data = Data::new(&model);
    dhm::forward_kinematics(&model, &mut data, &q);
    let hand = model.body_id("right_hand").unwrap();
    let hand_pose = dhm::frame_placement(&model, &data, model.frame_id("right_hand").unwrap());
    let scenario =
        wsm_core::scenario::Scenario::from_file(std::path::Path::new("assets/scenario_b.toml"))
            .unwrap();
    let mut tool = wsm_core::activity::world::tool_spec(&scenario);
    tool.pose = hand_pose
        * Isometry3::new(
            Vector3::new(0.02, -0.01, -0.05),
            Vector3::new(0.3, -0.2, 0.1),
        );
    let inertia = tool.inertia;
    let mut world = WorldBuilder::new(&model, settings)
        .state(&q, &v)
        .tool(tool)
        .build()
        .unwrap();
    let hand_to_tool = world.body_pose(hand).unwrap().inverse() * world.tool_pose().unwrap();
    world.attach_tool(hand, &hand_to_tool).unwrap();
    let (qa, _) = world.state();
    let mut d = Data::new(&model);
    dhm::forward_kinematics(&model, &mut d, &qa);
    for (b, body) in model.bodies.iter().enumerate() {
        let f = dhm::frame_placement(&model, &d, model.frame_id(&body.name).unwrap());
        let p = world.body_pose(b).unwrap();
        let e = (f.translation.vector - p.translation.vector).norm()
            + (f.rotation.inverse() * p.rotation).angle();
        assert!(e < 1e-9, "{}: {e:e}", body.name);
    }
    // The payload the grasp gives the controller's model (the code under test).
    let payload = wsm_core::activity::world::tool_payload(&scenario, &hand_to_tool);
    assert!((payload.mass - inertia.mass).abs() < 1e-12);
    let com_world = world.body_pose(hand).unwrap() * Point3::from(payload.com);
    let tool_com = world.tool_pose().unwrap() * Point3::from(inertia.com);
    assert!(
        (com_world - tool_com).norm() < 1e-9,
        "the payload's centre of mass is {:.4} m from the tool's",
        (com_world - tool_com).norm()
    );
    let mut with_tool = model.clone();
    with_tool.add_payload(hand, &payload);
    let mut data_t = Data::new(&with_tool);
    let (mut worst, mut effect): (f64, f64) = (0.0, 0.0);
    for _ in 0..4 {
        let tau_a = DVector::from_fn(46, |i, _| rng.range(-0.3, 0.3) * model.dofs[i].tau_max);
        let (q0, v0) = world.state();
        world.apply_torques(&tau_a).unwrap();
        world.step().unwrap();
        let (_, v1) = world.state();
        let a_rapier = (&v1 - &v0) / dt;
        let mut tau = DVector::zeros(model.nv());
        tau.rows_mut(6, 46).copy_from(&tau_a);
        let a_dhm = forward_dynamics(&with_tool, &mut data_t, &q0, &v0, &tau).unwrap();
        let a_bare = forward_dynamics(&model, &mut data, &q0, &v0, &tau).unwrap();
        worst = worst.max(rel_error(&a_rapier, &a_dhm));
        effect = effect.max(rel_error(&a_bare, &a_dhm));
        world.set_state(&q0, &v0).unwrap();
    }
    eprintln!("tool in hand: worst relative error {worst:e}, payload effect {effect:e}");
    assert!(effect > 1e-2, "the test must be sensitive to the payload");
    assert!(worst < 1e-6, "relative acceleration error {worst:e}");
}
