//! Facts about the scaled human: it stands at its stature with flat soles and its CoM over
//! the feet; taller means longer segments; higher BMI means heavier, thicker, stronger.

mod common;

use common::human;
use dhm::{Data, Model, Morphology, Sex, Shape, build_human, frame_placement};

fn frame_z(m: &Model, name: &str) -> f64 {
    let mut d = Data::new(m);
    dhm::forward_kinematics(m, &mut d, &m.neutral);
    frame_placement(m, &d, m.frame_id(name).unwrap())
        .translation
        .vector
        .z
}

#[test]
fn n_pose_stands_at_stature_with_flat_soles_and_com_over_the_feet() {
    for (h, bmi) in [(1.50, 16.0), (1.75, 24.0), (1.95, 34.0)] {
        for sex in [Sex::Male, Sex::Female] {
            let m = build_human(&Morphology::new(h, bmi, sex).unwrap()).unwrap();
            let mut d = Data::new(&m);
            dhm::forward_kinematics(&m, &mut d, &m.neutral);
            for sole in ["left_sole", "right_sole"] {
                let p = frame_placement(&m, &d, m.frame_id(sole).unwrap());
                assert!(
                    p.translation.vector.z.abs() < 1e-12,
                    "{sole} not on the ground"
                );
                // Flat: the sole's z axis is vertical.
                let zaxis = p.rotation * nalgebra::Vector3::z();
                assert!((zaxis.z - 1.0).abs() < 1e-12, "{sole} not flat: {zaxis}");
            }
            // Vertex within 1 cm of the stature (knees and hips slightly flexed in the N-pose).
            let vz = frame_z(&m, "vertex");
            assert!((vz - h).abs() < 0.01, "vertex at {vz} for stature {h}");
            // CoM over the support polygon, near its centre, at a plausible height.
            let com = dhm::center_of_mass(&m, &mut d, &m.neutral);
            let sole = m.sole.unwrap();
            assert!(
                com.x.abs() < 0.25 * sole.length,
                "CoM x {} outside the middle of the feet",
                com.x
            );
            assert!(
                com.y.abs() < 1e-9,
                "CoM not in the sagittal plane: {}",
                com.y
            );
            assert!(
                com.z > 0.50 * h && com.z < 0.62 * h,
                "CoM height {} for stature {h}",
                com.z
            );
        }
    }
}

fn body(m: &Model, name: &str) -> (f64, f64, f64) {
    let b = &m.bodies[m.body_id(name).unwrap()];
    let mass = m.links[b.link].inertia.mass;
    let thickness = match b.collision[0].shape {
        Shape::Capsule { radius, .. } | Shape::Sphere { radius } => radius,
        Shape::Box { half_extents } => half_extents.x,
    };
    (b.length, mass, thickness)
}

#[test]
fn taller_means_longer_heavier_means_thicker_and_stronger() {
    let segments = [
        "pelvis",
        "abdomen",
        "thorax",
        "head",
        "right_upper_arm",
        "right_forearm",
        "right_hand",
        "left_thigh",
        "left_shank",
        "left_foot",
    ];
    let heights = [1.50, 1.60, 1.70, 1.80, 1.95];
    for w in heights.windows(2) {
        let (a, b) = (human(w[0], 24.0), human(w[1], 24.0));
        for s in segments {
            assert!(
                body(&b, s).0 > body(&a, s).0,
                "{s} not longer for a taller worker"
            );
        }
        for (da, db) in a.dofs.iter().zip(&b.dofs) {
            assert!(
                db.tau_max > da.tau_max,
                "{} not stronger when taller",
                da.name
            );
        }
    }
    let bmis = [16.0, 20.0, 24.0, 28.0, 34.0];
    for w in bmis.windows(2) {
        let (a, b) = (human(1.75, w[0]), human(1.75, w[1]));
        assert!(b.total_mass() > a.total_mass());
        for s in segments {
            let (la, ma, ta) = body(&a, s);
            let (lb, mb, tb) = body(&b, s);
            assert!((la - lb).abs() < 1e-12, "{s} length changed with BMI");
            assert!(mb > ma, "{s} not heavier");
            // The foot is a sole box of anthropometric breadth, the same at any BMI.
            if s != "left_foot" {
                assert!(tb > ta, "{s} not thicker at higher BMI");
            }
        }
        for (da, db) in a.dofs.iter().zip(&b.dofs) {
            assert!(
                db.tau_max > da.tau_max,
                "{} not stronger at higher BMI",
                da.name
            );
            // Much less than in proportion to mass.
            assert!(db.tau_max / da.tau_max < b.total_mass() / a.total_mass());
        }
    }
}

#[test]
fn trunk_thickness_puts_a_high_bmi_worker_farther_from_a_belt() {
    // Front surface of the thorax box ahead of the pelvis origin, in the N-pose.
    let front = |m: &Model| {
        let b = &m.bodies[m.body_id("abdomen").unwrap()];
        match b.collision[0].shape {
            Shape::Box { half_extents } => half_extents.x,
            _ => unreachable!(),
        }
    };
    let lean = human(1.75, 18.0);
    let obese = human(1.75, 34.0);
    assert!(
        front(&obese) - front(&lean) > 0.02,
        "abdomen depth barely changes with BMI"
    );
}

#[test]
fn neutral_pose_is_within_limits() {
    let m = human(1.75, 24.0);
    for d in &m.dofs {
        let q = m.neutral[d.idx_q];
        assert!(
            d.lower <= q && q <= d.upper,
            "{} neutral outside its range",
            d.name
        );
    }
}
