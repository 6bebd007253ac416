//! Single-step properties of the QP: weights trade task errors monotonically, infeasible
//! or corrupted requests give error values, a foot contact can be switched off.

mod common;

use nalgebra::{DVector, Vector3};
use wbc::{Controller, ControllerParams, Foot, HandReference, SolveStatus, WbcError};

/// A mid-reach state (0.5 s into the 35 cm / 10 cm reach) and a hand target far beyond
/// reach, so that the hand, CoM and postural tasks conflict.
fn conflicting_state() -> (common::Sim, HandReference) {
    let mut sim = common::Sim::new(1.75, 24.0, Some(ControllerParams::default()));
    let start = sim.placement("right_grip");
    let mut end = start;
    end.translation.vector += Vector3::new(0.35, 0.0, 0.10);
    let traj = wbc::MinJerk {
        start,
        end,
        duration: 1.5,
    };
    sim.ctrl.set_gaze_target(Some(end.translation.vector));
    for i in 0..250 {
        sim.ctrl
            .set_hand_reference(Some(traj.sample(i as f64 * common::DT)));
        sim.step();
    }
    let mut far = traj.sample(0.5);
    far.pose.translation.vector += Vector3::new(-0.03, 0.02, -0.03);
    dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
    (sim, far)
}

/// Task error (acceleration residual) of one step with modified parameters.
fn error_with(
    sim: &common::Sim,
    r: &HandReference,
    set: &dyn Fn(&mut ControllerParams),
    get: &dyn Fn(&wbc::TaskErrors) -> f64,
) -> f64 {
    let mut p = sim.ctrl.params().clone();
    set(&mut p);
    let mut c = Controller::new(&sim.model, p).unwrap();
    for f in Foot::BOTH {
        c.set_foot_placement(f, sim.ctrl.foot_placement(f).unwrap());
    }
    c.set_hand_reference(Some(*r));
    c.set_gaze_target(Some(r.pose.translation.vector));
    let out = c
        .step(&sim.model, &sim.data, &sim.q, &sim.v)
        .expect("solved");
    get(&out.errors)
}

#[test]
fn raising_a_weight_lowers_its_task_error() {
    let (sim, far) = conflicting_state();
    let hand: Vec<f64> = [0.1, 1.0, 10.0, 100.0]
        .iter()
        .map(|&w| error_with(&sim, &far, &|p| p.hand_weight = w, &|e| e.hand_acceleration))
        .collect();
    let torso: Vec<f64> = [1.0, 10.0, 100.0, 1000.0]
        .iter()
        .map(|&w| {
            error_with(&sim, &far, &|p| p.torso_posture_weight = w, &|e| {
                e.posture_acceleration[0]
            })
        })
        .collect();
    println!("hand residual vs weight {hand:?}\ntorso residual vs weight {torso:?}");
    for e in [&hand, &torso] {
        for w in e.windows(2) {
            assert!(w[1] <= w[0] * (1.0 + 1e-6) + 1e-9, "not monotonic: {e:?}");
        }
        assert!(e[3] < 0.5 * e[0], "weight has no effect: {e:?}");
    }
}

#[test]
fn torque_limits_at_one_percent_give_an_error() {
    // At 1 % of τ_max the body cannot hold itself: it collapses until no admissible
    // torque satisfies the joint-limit, contact and dynamics constraints together. The
    // controller must report that as an error value (not panic, not return torques).
    let mut p = ControllerParams::default();
    p.bounds.torque_limit_scale = 0.01;
    let mut sim = common::Sim::new(1.75, 24.0, Some(p));
    let mut failure = None;
    for i in 0..1500 {
        dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
        match sim.ctrl.step(&sim.model, &sim.data, &sim.q, &sim.v) {
            Ok(out) => {
                for (k, d) in sim.model.dofs.iter().enumerate() {
                    assert!(out.tau[k].abs() <= 0.01 * d.tau_max * (1.0 + 1e-9));
                }
                sim.plant
                    .step(&sim.model, &sim.data, &mut sim.q, &mut sim.v, &out.tau)
                    .expect("plant");
            }
            Err(e) => {
                failure = Some((i, e));
                break;
            }
        }
    }
    let (i, e) = failure.expect("the controller never reported the infeasible request");
    println!("error after {i} steps: {e}");
    assert!(matches!(e, WbcError::NotSolved { status, .. } if status != SolveStatus::Solved));
    // The controller stays usable: back at full torque in the N-pose it solves.
    let mut sim2 = common::Sim::new(1.75, 24.0, None);
    let mut p = sim.ctrl.params().clone();
    p.bounds.torque_limit_scale = 1.0;
    sim.ctrl.set_params(p);
    dhm::compute_all_terms(&sim2.model, &mut sim2.data, &sim2.q, &sim2.v);
    for f in Foot::BOTH {
        let x = sim2.placement(f.sole_frame());
        sim.ctrl.set_foot_placement(f, x);
    }
    dhm::compute_all_terms(&sim2.model, &mut sim2.data, &sim2.q, &sim2.v);
    assert!(
        sim.ctrl
            .step(&sim2.model, &sim2.data, &sim2.q, &sim2.v)
            .is_ok()
    );
}

#[test]
fn nan_inputs_give_an_error() {
    let mut sim = common::Sim::new(1.75, 24.0, None);
    dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
    let mut v = sim.v.clone();
    v[10] = f64::NAN;
    let r = sim.ctrl.step(&sim.model, &sim.data, &sim.q, &v);
    assert!(matches!(r, Err(WbcError::NonFinite(_))), "{r:?}");
    let mut data = sim.data.clone();
    data.bias[3] = f64::INFINITY;
    let r = sim.ctrl.step(&sim.model, &data, &sim.q, &sim.v);
    assert!(matches!(r, Err(WbcError::NonFinite(_))), "{r:?}");
    let mut hand = HandReference::hold(sim.placement("right_grip"));
    hand.acceleration[0] = f64::NAN;
    dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
    sim.ctrl.set_hand_reference(Some(hand));
    let r = sim.ctrl.step(&sim.model, &sim.data, &sim.q, &sim.v);
    assert!(matches!(r, Err(WbcError::NonFinite(_))), "{r:?}");
    let r = sim
        .ctrl
        .step(&sim.model, &sim.data, &sim.q, &DVector::zeros(3));
    assert!(r.is_err());
}

#[test]
fn a_foot_contact_can_be_switched_off() {
    let mut sim = common::Sim::new(1.75, 24.0, None);
    sim.step();
    sim.ctrl.set_contact(Foot::Left, false);
    dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
    let out = sim
        .ctrl
        .step(&sim.model, &sim.data, &sim.q, &sim.v)
        .expect("one-foot step");
    assert!(out.wrenches[0].is_none());
    // Newton on the whole body: the right foot's force is m (c̈ − g), c̈ = J_com ν̇ + drift.
    let f = out.wrenches[1].unwrap().fixed_rows::<3>(0).into_owned();
    let m = sim.model.total_mass();
    let acc = &sim.data.com_jacobian * &out.dv + sim.data.com_drift;
    let expected = (acc - sim.model.gravity) * m;
    assert!(
        (f - expected).norm() < 1e-6 * expected.norm(),
        "{f} vs {expected}"
    );
    // The CoM is pushed over the right foot (−y).
    assert!(acc.y < 0.0);
    sim.ctrl.set_contact(Foot::Left, true);
    dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
    let out = sim
        .ctrl
        .step(&sim.model, &sim.data, &sim.q, &sim.v)
        .expect("two feet again");
    assert!(out.wrenches[0].is_some());
}

#[test]
fn hand_task_moves_to_a_tool_tip_frame() {
    let mut sim = common::Sim::new(1.75, 24.0, None);
    let hand = sim.model.body_id("right_hand").unwrap();
    let tip = nalgebra::Isometry3::translation(0.0, 0.0, -0.25);
    sim.model.add_frame("tool_tip", hand, tip);
    sim.ctrl.set_hand_frame(&sim.model, "tool_tip").unwrap();
    assert!(
        sim.ctrl
            .set_hand_frame(&sim.model, "no_such_frame")
            .is_err()
    );
    let x0 = sim.placement("tool_tip");
    let mut target = x0;
    target.translation.vector += Vector3::new(0.05, 0.0, 0.0);
    sim.ctrl
        .set_hand_reference(Some(HandReference::hold(target)));
    for _ in 0..500 {
        sim.step();
    }
    let x = sim.placement("tool_tip");
    assert!((x.translation.vector - target.translation.vector).norm() < 0.005);
}

#[test]
fn params_round_trip_through_json() {
    let mut p = ControllerParams::from_genome(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]);
    assert_eq!(p.posture_gain, 250.0 + 0.1 * 2250.0);
    assert_eq!(p.feet_y_root, 0.6);
    p.solver.time_limit = Some(0.01);
    let s = serde_json::to_string(&p).unwrap();
    let back: ControllerParams = serde_json::from_str(&s).unwrap();
    assert_eq!(p, back);
    let partial: ControllerParams = serde_json::from_str(r#"{"hand_gain": 2000.0}"#).unwrap();
    assert_eq!(partial.hand_gain, 2000.0);
    assert_eq!(partial.com_weight, 1e5);
}
