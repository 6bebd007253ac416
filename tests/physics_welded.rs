//! DoFs locked at the build (`WorldBuilder::lock`) are welded into their parent's body:
//! the locked toes are no Rapier links, yet the kinematics, the mass and the dynamics are
//! those of dhm's human with the toes held at their angle, and toes locked after the build
//! (`PhysicsHuman::lock_dofs`: kinematic joints) give the same accelerations. Run with
//! `cargo test --release`.

mod physics_common;

use dhm::{Data, Model, crba, forward_kinematics, nonlinear_effects};
use nalgebra::{DMatrix, DVector, Isometry3};
use physics_common::{Rng, human, random_q, random_v};
use wsm_core::physics::{JointModel, PhysicsHuman, PhysicsSettings, WorldBuilder};

fn toes(model: &Model) -> Vec<usize> {
    ["left_toe_extension", "right_toe_extension"]
        .iter()
        .map(|n| model.dof_id(n).unwrap())
        .collect()
}

fn settings(dt: f64) -> PhysicsSettings {
    PhysicsSettings {
        joint_model: JointModel::Hybrid,
        dt,
        ..PhysicsSettings::default()
    }
}

/// A random configuration with the toes at `toe` [rad], away from the shoulders' Euler
/// singularity (abduction within 20° of 90°: there the chain's joint-space mass matrix is
/// singular and accelerations under random torques are unbounded).
fn q_with_toes(model: &Model, rng: &mut Rng, locked: &[usize], toe: f64) -> DVector<f64> {
    let abductions =
        ["left_shoulder_abduction", "right_shoulder_abduction"].map(|n| model.dof_id(n).unwrap());
    loop {
        let mut q = random_q(model, rng);
        for &d in locked {
            q[7 + d] = toe;
        }
        let regular = abductions
            .iter()
            .all(|&d| (q[7 + d] - std::f64::consts::FRAC_PI_2).abs() > 20f64.to_radians());
        if regular {
            return q;
        }
    }
}

/// A world with `locked` welded at the build, or (`welded` false) locked after it as
/// kinematic joints.
fn world(
    model: &Model,
    s: PhysicsSettings,
    q: &DVector<f64>,
    locked: &[usize],
    welded: bool,
) -> PhysicsHuman {
    let builder = WorldBuilder::new(model, s).state(q, &DVector::zeros(model.nv()));
    if welded {
        return builder.lock(locked).build().unwrap();
    }
    let mut w = builder.build().unwrap();
    w.lock_dofs(locked).unwrap();
    w
}

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.translation.vector - b.translation.vector)
        .norm()
        .max((a.rotation.inverse() * b.rotation).angle())
}

#[test]
fn welded_toes_keep_dhm_kinematics_and_mass() {
    let mut rng = Rng(3);
    for (h, bmi) in [(1.50, 16.0), (1.95, 34.0)] {
        let model = human(h, bmi);
        let locked = toes(&model);
        let toe = 0.3;
        let q0 = q_with_toes(&model, &mut rng, &locked, toe);
        let mut w = world(&model, settings(0.002), &q0, &locked, true);
        assert_eq!(
            w.n_links(),
            29,
            "two links fewer than the hybrid model's 31"
        );
        let mass: f64 = w.rapier().bodies.iter().map(|(_, b)| b.mass()).sum();
        assert!((mass - model.total_mass()).abs() < 1e-9 * model.total_mass());
        let mut data = Data::new(&model);
        for _ in 0..10 {
            let q = q_with_toes(&model, &mut rng, &locked, toe);
            let v = {
                let mut v = random_v(&model, &mut rng, 1.0);
                for &d in &locked {
                    v[6 + d] = 0.0;
                }
                v
            };
            w.set_state(&q, &v).unwrap();
            forward_kinematics(&model, &mut data, &q);
            for (b, body) in model.bodies.iter().enumerate() {
                let dhm_pose = Isometry3::from_parts(
                    data.pos[body.link].into(),
                    nalgebra::UnitQuaternion::from_matrix(&data.rot[body.link]),
                );
                let e = pose_error(&w.body_pose(b).unwrap(), &dhm_pose);
                assert!(e < 1e-9, "body {}: {e:e}", body.name);
            }
            // The centre of mass of the Rapier bodies is dhm's.
            let com: nalgebra::Vector3<f64> = w
                .rapier()
                .bodies
                .iter()
                .filter(|(_, b)| b.mass() > 0.0)
                .map(|(_, b)| {
                    let c = b.center_of_mass();
                    nalgebra::Vector3::new(c.x, c.y, c.z) * b.mass()
                })
                .sum::<nalgebra::Vector3<f64>>()
                / mass;
            let c = dhm::center_of_mass(&model, &mut data, &q);
            assert!((com - c).norm() < 1e-9, "CoM {:e} m", (com - c).norm());
            let (q2, v2) = w.state();
            assert!(dhm::difference(&model, &q, &q2).amax() < 1e-9);
            assert!((&v2 - &v).amax() < 1e-9);
        }
        // set_state cannot move a welded DoF: it keeps its build angle.
        let mut q = q_with_toes(&model, &mut rng, &locked, 0.0);
        q[2] = 3.0;
        w.set_state(&q, &DVector::zeros(model.nv())).unwrap();
        let (q2, _) = w.state();
        assert!(locked.iter().all(|&d| q2[7 + d] == toe));
    }
}

/// dhm's accelerations with the `locked` DoFs held (zero rate and acceleration): the
/// dynamics of the other DoFs, M_ff a_f = τ_f − b_f.
fn locked_accelerations(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    locked: &[usize],
) -> DVector<f64> {
    let mut data = Data::new(model);
    let m = crba(model, &mut data, q).clone();
    let b = nonlinear_effects(model, &mut data, q, v).clone();
    let free: Vec<usize> = (0..model.nv())
        .filter(|i| *i < 6 || !locked.contains(&(i - 6)))
        .collect();
    let mff = DMatrix::from_fn(free.len(), free.len(), |i, j| m[(free[i], free[j])]);
    let rhs = DVector::from_fn(free.len(), |i, _| tau[free[i]] - b[free[i]]);
    let af = mff.cholesky().unwrap().solve(&rhs);
    let mut a = DVector::zeros(model.nv());
    for (i, &f) in free.iter().enumerate() {
        a[f] = af[i];
    }
    a
}

#[test]
fn welded_and_kinematic_toes_give_the_locked_dynamics() {
    let dt = 1e-6;
    let mut rng = Rng(5);
    for (h, bmi) in [(1.50, 16.0), (1.95, 34.0)] {
        let model = human(h, bmi);
        let locked = toes(&model);
        let q0 = q_with_toes(&model, &mut rng, &locked, -0.2);
        let mut worlds = [true, false].map(|w| world(&model, settings(dt), &q0, &locked, w));
        for _ in 0..6 {
            let q = q_with_toes(&model, &mut rng, &locked, -0.2);
            let tau_a = DVector::from_fn(46, |i, _| rng.range(-0.3, 0.3) * model.dofs[i].tau_max);
            let mut tau = DVector::zeros(model.nv());
            tau.rows_mut(6, 46).copy_from(&tau_a);
            let v = DVector::zeros(model.nv());
            let expected = locked_accelerations(&model, &q, &v, &tau, &locked);
            for (w, path) in worlds.iter_mut().zip(["welded", "kinematic"]) {
                w.set_state(&q, &v).unwrap();
                w.apply_torques(&tau_a).unwrap();
                let (_, v0) = w.state();
                w.step().unwrap_or_else(|e| panic!("{path}: {e}"));
                let (_, v1) = w.state();
                let a = (&v1 - &v0) / dt;
                let e = (&a - &expected).amax() / expected.amax().max(1.0);
                assert!(e < 1e-6, "{path} H {h}: relative acceleration error {e:e}");
            }
        }
    }
}
