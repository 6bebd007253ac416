//! Numerical facts about the rigid-body algorithms: mass, symmetry and definiteness of M,
//! RNEA = M a + h, Jacobians and drifts against finite differences, energy conservation.

mod common;

use common::{Rng, human, random_q, random_v, reference_humans};
use dhm::{
    Data, Model, compute_all_terms, crba, forward_dynamics, integrate, nonlinear_effects, rnea,
};
use nalgebra::{DMatrix, DVector, Matrix6xX, Rotation3, Vector3};

#[test]
fn total_mass_is_bmi_times_height_squared() {
    let female =
        dhm::build_human(&dhm::Morphology::new(1.62, 28.0, dhm::Sex::Female).unwrap()).unwrap();
    for m in reference_humans().into_iter().chain([female]) {
        let morph = m.morphology.unwrap();
        let expected = morph.bmi * morph.height_m * morph.height_m;
        assert!(
            (m.total_mass() - expected).abs() < 1e-9 * expected,
            "{} vs {}",
            m.total_mass(),
            expected
        );
        assert_eq!(m.bodies.len(), 21);
        assert_eq!(m.joints.len(), 20);
        assert_eq!(m.n_actuated(), 46);
        assert_eq!(m.nq(), 53);
        assert_eq!(m.nv(), 52);
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng(1);
    for m in reference_humans() {
        let mut d = Data::new(&m);
        for _ in 0..10 {
            let q = random_q(&m, &mut rng);
            let mm = crba(&m, &mut d, &q).clone();
            let asym = (&mm - mm.transpose()).abs().max();
            assert!(asym < 1e-12 * mm.abs().max(), "asymmetry {asym}");
            let eig = mm.clone().symmetric_eigen();
            let min = eig.eigenvalues.min();
            assert!(min > 0.0, "M not positive definite, min eigenvalue {min}");
            // The root block is the total spatial inertia: its linear part is m·I.
            for k in 0..3 {
                assert!((mm[(k, k)] - m.total_mass()).abs() < 1e-9 * m.total_mass());
            }
        }
    }
}

#[test]
fn rnea_equals_mass_matrix_times_acceleration_plus_bias() {
    let mut rng = Rng(2);
    for m in reference_humans() {
        let mut d = Data::new(&m);
        for _ in 0..10 {
            let q = random_q(&m, &mut rng);
            let v = random_v(&m, &mut rng, 2.0);
            let a = random_v(&m, &mut rng, 5.0);
            let tau = rnea(&m, &mut d, &q, &v, &a).clone();
            let mm = crba(&m, &mut d, &q).clone();
            let h = nonlinear_effects(&m, &mut d, &q, &v).clone();
            let rhs = &mm * &a + &h;
            let err = (&tau - &rhs).abs().max();
            assert!(
                err < 1e-9 * (1.0 + tau.abs().max()),
                "|rnea - (Ma + h)| = {err}"
            );
            // compute_all_terms gives the same M and h.
            compute_all_terms(&m, &mut d, &q, &v);
            assert!((&d.mass_matrix - &mm).abs().max() < 1e-12 * mm.abs().max());
            assert!((&d.bias - &h).abs().max() < 1e-12 * (1.0 + h.abs().max()));
        }
    }
}

#[test]
fn gravity_on_a_standing_human_is_weight_on_the_root() {
    let m = human(1.75, 24.0);
    let mut d = Data::new(&m);
    let g = dhm::gravity(&m, &mut d, &m.neutral).clone();
    // Upright pelvis: the root force is m·g upward in the pelvis frame.
    assert!((g[2] - m.total_mass() * 9.81).abs() < 1e-9 * m.total_mass() * 9.81);
    assert!(g[0].abs() < 1e-9 && g[1].abs() < 1e-9);
}

/// Position and rotation of a frame at q.
fn frame_pose(
    m: &Model,
    d: &mut Data,
    id: usize,
    q: &DVector<f64>,
) -> (Vector3<f64>, Rotation3<f64>) {
    dhm::forward_kinematics(m, d, q);
    let p = dhm::frame_placement(m, d, id);
    (p.translation.vector, p.rotation.to_rotation_matrix())
}

#[test]
fn frame_and_com_jacobians_match_finite_differences() {
    let mut rng = Rng(3);
    let eps = 1e-6;
    for m in reference_humans() {
        let mut d = Data::new(&m);
        let mut jac = Matrix6xX::zeros(m.nv());
        for _ in 0..5 {
            let q = random_q(&m, &mut rng);
            for f in 0..m.frames.len() {
                dhm::forward_kinematics(&m, &mut d, &q);
                dhm::frame_jacobian(&m, &d, f, &mut jac);
                let jac_fd = DMatrix::from_fn(6, m.nv(), |_, _| 0.0);
                let mut jac_fd = jac_fd;
                for k in 0..m.nv() {
                    let mut e = DVector::zeros(m.nv());
                    e[k] = 1.0;
                    let (pp, rp) = frame_pose(&m, &mut d, f, &integrate(&m, &q, &e, eps));
                    let (pm, rm) = frame_pose(&m, &mut d, f, &integrate(&m, &q, &e, -eps));
                    let lin = (pp - pm) / (2.0 * eps);
                    // Small-angle log from the skew part (acos-based logs lose precision near 0).
                    let rd = (rp * rm.inverse()).into_inner();
                    let ang = Vector3::new(
                        rd[(2, 1)] - rd[(1, 2)],
                        rd[(0, 2)] - rd[(2, 0)],
                        rd[(1, 0)] - rd[(0, 1)],
                    ) * 0.5
                        / (2.0 * eps);
                    for r in 0..3 {
                        jac_fd[(r, k)] = lin[r];
                        jac_fd[(3 + r, k)] = ang[r];
                    }
                }
                let err = (DMatrix::from_iterator(6, m.nv(), jac.iter().cloned()) - &jac_fd)
                    .abs()
                    .max();
                assert!(
                    err < 1e-6,
                    "frame {} Jacobian error {err}",
                    m.frames[f].name
                );
            }
            let jc = dhm::com_jacobian(&m, &mut d, &q).clone();
            for k in 0..m.nv() {
                let mut e = DVector::zeros(m.nv());
                e[k] = 1.0;
                let cp = dhm::center_of_mass(&m, &mut d, &integrate(&m, &q, &e, eps));
                let cm = dhm::center_of_mass(&m, &mut d, &integrate(&m, &q, &e, -eps));
                let fd = (cp - cm) / (2.0 * eps);
                let err = (jc.column(k) - fd).abs().max();
                assert!(err < 1e-6, "CoM Jacobian column {k} error {err}");
            }
        }
    }
}

#[test]
fn drifts_match_finite_differences_of_velocity() {
    // With ν̇ = 0 (constant ν along q(t) = q ⊕ tν), d/dt (J ν) = J̇ν.
    let mut rng = Rng(4);
    let eps = 1e-6;
    for m in reference_humans() {
        let mut d = Data::new(&m);
        for _ in 0..5 {
            let q = random_q(&m, &mut rng);
            let v = random_v(&m, &mut rng, 1.5);
            compute_all_terms(&m, &mut d, &q, &v);
            let drifts: Vec<_> = (0..m.frames.len())
                .map(|f| dhm::frame_drift(&m, &d, f))
                .collect();
            let com_drift = d.com_drift;
            let com_vel = d.com_velocity;
            let vel_at = |d: &mut Data, t: f64| {
                let qt = integrate(&m, &q, &v, t);
                compute_all_terms(&m, d, &qt, &v);
                let fv: Vec<_> = (0..m.frames.len())
                    .map(|f| dhm::frame_velocity(&m, d, f))
                    .collect();
                (fv, d.com_velocity, &d.com_jacobian * &v)
            };
            let (vp, cvp, _) = vel_at(&mut d, eps);
            let (vm, cvm, jv) = vel_at(&mut d, -eps);
            for f in 0..m.frames.len() {
                let fd = (vp[f] - vm[f]) / (2.0 * eps);
                let err = (drifts[f] - fd).abs().max();
                assert!(
                    err < 1e-5 * (1.0 + fd.abs().max()),
                    "frame {} drift error {err}",
                    m.frames[f].name
                );
            }
            let fd = (cvp - cvm) / (2.0 * eps);
            assert!((com_drift - fd).abs().max() < 1e-5 * (1.0 + fd.abs().max()));
            // The CoM velocity is J_com ν.
            assert!((cvm - Vector3::new(jv[0], jv[1], jv[2])).abs().max() < 1e-12);
            let _ = com_vel;
        }
    }
}

/// d/dt of (q as raw coordinates, ν): position derivative R v, quaternion ½ q ⊗ (ω, 0).
fn state_derivative(
    m: &Model,
    d: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> (DVector<f64>, DVector<f64>) {
    let a = forward_dynamics(m, d, q, v, &DVector::zeros(m.nv())).expect("M is positive definite");
    let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[6], q[3], q[4], q[5],
    ));
    let mut qd = DVector::zeros(m.nq());
    let lin = quat * Vector3::new(v[0], v[1], v[2]);
    qd.fixed_rows_mut::<3>(0).copy_from(&lin);
    let w = nalgebra::Quaternion::new(0.0, v[3], v[4], v[5]);
    let dq = quat.quaternion() * w * 0.5;
    qd[3] = dq.i;
    qd[4] = dq.j;
    qd[5] = dq.k;
    qd[6] = dq.w;
    for k in 0..m.n_actuated() {
        qd[7 + k] = v[6 + k];
    }
    (qd, a)
}

#[test]
fn torque_free_rollout_conserves_energy_and_momentum() {
    let mut m = human(1.75, 24.0);
    m.gravity = Vector3::zeros();
    let mut d = Data::new(&m);
    let mut rng = Rng(5);
    let mut q = m.neutral.clone();
    let mut v = random_v(&m, &mut rng, 0.5);
    let e0 = dhm::kinetic_energy(&m, &mut d, &q, &v);
    let momentum = |d: &mut Data, q: &DVector<f64>, v: &DVector<f64>| {
        compute_all_terms(&m, d, q, v);
        let (mut l, mut a) = (Vector3::zeros(), Vector3::zeros());
        for i in 0..m.links.len() {
            let (fl, fa) = d.body_inertia[i].apply(&d.v_lin[i], &d.v_ang[i]);
            l += fl;
            a += fa;
        }
        (l, a)
    };
    let (l0, a0) = momentum(&mut d, &q, &v);
    let dt = 1e-3;
    for _ in 0..1000 {
        // Classical RK4 on the raw (q, ν) ODE; the quaternion is renormalised after each step.
        let (k1q, k1v) = state_derivative(&m, &mut d, &q, &v);
        let (k2q, k2v) = state_derivative(
            &m,
            &mut d,
            &(&q + &k1q * (0.5 * dt)),
            &(&v + &k1v * (0.5 * dt)),
        );
        let (k3q, k3v) = state_derivative(
            &m,
            &mut d,
            &(&q + &k2q * (0.5 * dt)),
            &(&v + &k2v * (0.5 * dt)),
        );
        let (k4q, k4v) = state_derivative(&m, &mut d, &(&q + &k3q * dt), &(&v + &k3v * dt));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        dhm::normalize(&mut q);
    }
    let e1 = dhm::kinetic_energy(&m, &mut d, &q, &v);
    let drift = ((e1 - e0) / e0).abs();
    eprintln!("relative kinetic-energy drift over 1 s: {drift:e} (E0 = {e0} J)");
    assert!(
        drift < 1e-6,
        "relative kinetic-energy drift {drift:e} over 1 s (E0 = {e0} J)"
    );
    // Linear and angular momentum about the world origin are conserved too.
    let (l1, a1) = momentum(&mut d, &q, &v);
    assert!(
        (l1 - l0).norm() < 1e-6 * (1.0 + l0.norm()),
        "linear momentum {l0} -> {l1}"
    );
    assert!(
        (a1 - a0).norm() < 1e-6 * (1.0 + a0.norm()),
        "angular momentum {a0} -> {a1}"
    );
}

#[test]
fn the_velocity_pass_alone_equals_all_terms_bit_for_bit() {
    let mut rng = Rng(41);
    for model in reference_humans() {
        let q = random_q(&model, &mut rng);
        let (v1, v2) = (
            random_v(&model, &mut rng, 1.0),
            random_v(&model, &mut rng, 1.0),
        );
        let mut full = dhm::Data::new(&model);
        dhm::compute_all_terms(&model, &mut full, &q, &v2);
        let mut pass = dhm::Data::new(&model);
        dhm::compute_all_terms(&model, &mut pass, &q, &v1);
        dhm::update_velocity_terms(&model, &mut pass, &v2);
        assert_eq!(pass.bias, full.bias);
        assert_eq!(pass.mass_matrix, full.mass_matrix);
        assert_eq!(
            (pass.com, pass.com_velocity, pass.com_drift),
            (full.com, full.com_velocity, full.com_drift)
        );
        assert_eq!(pass.com_jacobian, full.com_jacobian);
        for f in ["right_grip", "left_sole", "gaze"] {
            let id = model.frame_id(f).unwrap();
            assert_eq!(
                dhm::frame_drift(&model, &pass, id),
                dhm::frame_drift(&model, &full, id)
            );
            assert_eq!(
                dhm::frame_velocity(&model, &pass, id),
                dhm::frame_velocity(&model, &full, id)
            );
        }
    }
}
