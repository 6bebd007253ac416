//! The reduced QP with its equalities eliminated ([`wbc::elimination`], the default)
//! against the reduced QP with its 18 equality rows added as active constraints (the
//! reference): along 500 dual active-set steps of the reach with parameter, hand-frame,
//! lock and contact changes, both controllers solve from the same state and references,
//! and ν̇, τ and the wrenches agree to 1e-9 (relative to their largest entry, at least 1).

mod common;

use nalgebra::{DVector, Isometry3, Vector3};
use wbc::{Controller, ControllerParams, Foot, StepOutput};

fn wrenches(o: &StepOutput) -> DVector<f64> {
    DVector::from_iterator(
        12,
        o.wrenches
            .iter()
            .flat_map(|w| w.map_or([0.0; 6], |w| std::array::from_fn(|k| w[k]))),
    )
}

#[test]
fn eliminated_equalities_match_the_reference_along_500_steps() {
    let params = ControllerParams::default();
    assert!(params.solver.eliminate_equalities);
    let mut sim = common::Sim::new(1.75, 24.0, Some(params.clone()));
    let mut reference = params.clone();
    reference.solver.eliminate_equalities = false;
    let mut other = Controller::new(&sim.model, reference.clone()).unwrap();
    let hand = sim.model.body_id("right_hand").unwrap();
    sim.model
        .add_frame("tool_tip", hand, Isometry3::translation(0.0, 0.0, -0.25));
    let start = sim.placement("right_grip");
    let mut end = start;
    end.translation.vector += Vector3::new(0.35, 0.0, 0.10);
    let traj = wbc::MinJerk {
        start,
        end,
        duration: 1.5,
    };
    let toes = ["left_toe_extension", "right_toe_extension"].map(|n| sim.model.dof_id(n).unwrap());
    let mut worst: [f64; 3] = [0.0; 3];
    let mut one_foot_steps = 0;
    for i in 0..500 {
        let ctrls: [&mut Controller; 2] = [&mut sim.ctrl, &mut other];
        for c in ctrls {
            c.set_hand_reference(Some(traj.sample(i as f64 * common::DT)));
            c.set_gaze_target(Some(end.translation.vector));
            match i {
                60 => c.set_locked_dofs(&toes),
                120 => {
                    let mut p = c.params().clone();
                    p.posture_gain = 250.0;
                    p.hand_gain = 6000.0;
                    p.torque_weight = 1.0;
                    p.com_x_ref = 0.2;
                    p.legs_posture_weight = 10.0;
                    c.set_params(p);
                }
                200 => c.set_hand_frame(&sim.model, "tool_tip").unwrap(),
                300 => c.set_contact(Foot::Left, false),
                310 => c.set_contact(Foot::Left, true),
                400 => c.set_locked_dofs(&[]),
                _ => {}
            }
        }
        dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
        let a = sim.ctrl.step(&sim.model, &sim.data, &sim.q, &sim.v).expect("eliminated");
        let b = other.step(&sim.model, &sim.data, &sim.q, &sim.v).expect("reference");
        let n_eq = |c: &Controller| c.last_qp().unwrap().reduced.as_ref().unwrap().n_eq();
        if a.wrenches[0].is_none() {
            one_foot_steps += 1;
            assert_eq!((n_eq(&sim.ctrl), n_eq(&other)), (0, 12));
        } else {
            assert_eq!((n_eq(&sim.ctrl), n_eq(&other)), (0, 18));
        }
        let rel = |x: &DVector<f64>, y: &DVector<f64>| (x - y).amax() / y.amax().max(1.0);
        let e = [
            rel(&a.dv, &b.dv),
            rel(&a.tau, &b.tau),
            rel(&wrenches(&a), &wrenches(&b)),
        ];
        for k in 0..3 {
            worst[k] = worst[k].max(e[k]);
        }
        sim.plant
            .step(&sim.model, &sim.data, &mut sim.q, &mut sim.v, &b.tau)
            .expect("plant");
    }
    println!("worst relative differences ν̇, τ, f: {worst:?}");
    assert!(one_foot_steps >= 5);
    for w in worst {
        assert!(w < 1e-9, "formulations disagree: {worst:?}");
    }
}
