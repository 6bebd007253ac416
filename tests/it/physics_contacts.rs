//! Contacts: the human standing on the ground carries m·g on its feet, with the centre of
//! pressure under the CoM; a thigh inside a belt box is detected; the tool follows the hand.

use crate::physics_common::human;
use dhm::Data;
use nalgebra::{DVector, Isometry3, Matrix3, Vector3};
use wsm_core::physics::{PhysicsSettings, ToolSpec, WorldBuilder};

/// Dropped 1 cm onto the ground in the N-pose with the joints held (kinematic, zero
/// rate): a rigid statue on its free pelvis, which must settle with m·g on its feet.
#[test]
fn standing_feet_carry_the_body_weight() {
    for (h, bmi) in [(1.50, 16.0), (1.95, 34.0)] {
        let model = human(h, bmi);
        let mut q0 = model.neutral.clone();
        q0[2] += 0.01;
        let settings = PhysicsSettings::default();
        let mut world = WorldBuilder::new(&model, settings.clone())
            .state(&q0, &DVector::zeros(model.nv()))
            .build()
            .unwrap();
        world.hold_joints(true);
        let steps = (0.6 / settings.dt) as usize;
        let mut forces = Vec::new();
        for _ in 0..steps {
            world.step().unwrap();
            forces.push(world.foot_contacts());
        }
        let mg = model.total_mass() * 9.81;
        // Settled: the last 0.2 s.
        let last = &forces[forces.len() - (0.2 / settings.dt) as usize..];
        let mean = last.iter().map(|f| f.total_normal_force()).sum::<f64>() / last.len() as f64;
        assert!(
            (mean - mg).abs() < 0.01 * mg,
            "H {h}: {mean:.1} N vs m·g {mg:.1} N"
        );
        let f = forces.last().unwrap();
        for foot in [&f.left, &f.right] {
            assert!(foot.normal_force > 0.3 * mg, "each foot carries a share");
            assert!(foot.force.z > 0.0 && foot.force.z > 10.0 * foot.force.xy().norm());
        }
        // Centre of pressure under the CoM.
        let (q, _) = world.state();
        let mut data = Data::new(&model);
        let com = dhm::center_of_mass(&model, &mut data, &q);
        let fl = f.left.normal_force;
        let fr = f.right.normal_force;
        let cop = (f.left.cop.unwrap() * fl + f.right.cop.unwrap() * fr) / (fl + fr);
        assert!(
            (cop.xy() - com.xy()).norm() < 0.01,
            "CoP {cop} vs CoM {com}"
        );
        assert!(cop.z.abs() < 0.005);
        assert!(world.non_foot_ground_contacts().is_empty());
        eprintln!(
            "H {h}: mean foot force {mean:.2} N, m·g {mg:.2} N, CoP–CoM {:.4} m",
            (cop.xy() - com.xy()).norm()
        );
    }
}

#[test]
fn thigh_inside_the_belt_is_detected() {
    let model = human(1.75, 30.0);
    let thigh = model.body_id("left_thigh").unwrap();
    let mut data = Data::new(&model);
    dhm::forward_kinematics(&model, &mut data, &model.neutral);
    let link = model.bodies[thigh].link;
    let mid = data.pos[link] + data.rot[link] * Vector3::new(0.0, 0.0, -0.2);
    // A belt whose back face cuts 3 cm into the thigh's front, and one far away.
    let belt = Isometry3::translation(mid.x + 0.5 + 0.07 - 0.03, mid.y, mid.z);
    let far = Isometry3::translation(3.0, 0.0, 0.375);
    let half = Vector3::new(0.5, 0.5, 0.05);
    let mut world = WorldBuilder::new(&model, PhysicsSettings::default())
        .static_box("belt", belt, half)
        .static_box("far_belt", far, Vector3::new(0.5, 0.5, 0.375))
        .sensor_box("belt_zone", belt, half)
        .build()
        .unwrap();
    world.step().unwrap();
    let hit = world
        .bodies_touching(world.object_id("belt").unwrap())
        .unwrap();
    assert!(hit.contains(&thigh), "{hit:?}");
    let names: Vec<_> = hit.iter().map(|&b| world.body_name(b).unwrap()).collect();
    assert!(
        names
            .iter()
            .all(|n| n.contains("thigh") || n.contains("hand")),
        "{names:?}"
    );
    assert!(
        world
            .bodies_touching(world.object_id("far_belt").unwrap())
            .unwrap()
            .is_empty()
    );
    let inside = world
        .bodies_touching(world.object_id("belt_zone").unwrap())
        .unwrap();
    assert!(inside.contains(&thigh), "sensor: {inside:?}");
}

#[test]
fn tool_follows_the_hand_after_the_grasp() {
    let model = human(1.75, 24.0);
    let hand = model.body_id("right_hand").unwrap();
    let tool = ToolSpec {
        name: "screwdriver".into(),
        pose: Isometry3::translation(0.6, -0.3, 1.0),
        inertia: dhm::Inertia {
            mass: 2.0,
            com: Vector3::new(0.0, 0.0, 0.05),
            inertia: Matrix3::from_diagonal(&Vector3::new(4e-3, 4e-3, 1e-3)),
        },
        shapes: vec![dhm::CollisionShape {
            shape: dhm::Shape::Capsule {
                radius: 0.02,
                half_length: 0.1,
            },
            placement: Isometry3::identity(),
        }],
    };
    let mut world = WorldBuilder::new(&model, PhysicsSettings::default())
        .static_box(
            "holder",
            Isometry3::translation(0.6, -0.3, 0.5),
            Vector3::new(0.1, 0.1, 0.38),
        )
        .tool(tool)
        .build()
        .unwrap();
    for _ in 0..50 {
        world.step().unwrap();
    }
    // Resting on the holder (top at 0.88 m, capsule half height 0.12 m).
    let z = world.tool_pose().unwrap().translation.z;
    assert!((z - 1.0).abs() < 0.005, "{z}");
    let rel = Isometry3::translation(0.0, 0.0, -0.1);
    world.attach_tool(hand, &rel).unwrap();
    let (q, v) = world.state();
    assert_eq!((q.len(), v.len()), (model.nq(), model.nv()));
    for _ in 0..5 {
        world.step().unwrap();
    }
    let expected = world.body_pose(hand).unwrap() * rel;
    let got = world.tool_pose().unwrap();
    assert!((expected.translation.vector - got.translation.vector).norm() < 1e-9);
    assert!((expected.rotation.inverse() * got.rotation).angle() < 1e-9);
    assert_eq!(world.tool_holder(), Some(hand));
    assert!(world.attach_tool(hand, &rel).is_err());
}
