//! The QP's equalities are eliminated exactly ([`wbc::elimination`]): along 500 steps of
//! the reach with lock, parameter, hand-frame and contact changes (both feet, then the
//! right foot alone for 10 steps), the returned ν̇ gives every active sole the commanded
//! acceleration J ν̇ + J̇ν = Kp e − Kd v to 1e-9 (relative to the largest term, at least
//! 1), and the dynamics hold (checked on every step by `common::Sim`). The reduced
//! problem has no equality row left.
//!
//! Before the old form (equality rows added as active constraints) was retired, the two
//! gave the same ν̇, τ and wrenches to 2.2e-10 over this trajectory (docs/physics.md).

mod common;

use nalgebra::{Isometry3, Matrix6xX, Vector3};
use wbc::constraints::contact::placement_error;
use wbc::{ControllerParams, Foot};

#[test]
fn the_eliminated_equalities_hold_along_500_steps() {
    let mut sim = common::Sim::new(1.75, 24.0, Some(ControllerParams::default()));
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
    sim.ctrl.set_gaze_target(Some(end.translation.vector));
    let mut jac = Matrix6xX::zeros(sim.model.nv());
    let (mut worst, mut one_foot_steps) = (0.0_f64, 0);
    for i in 0..500 {
        let c = &mut sim.ctrl;
        c.set_hand_reference(Some(traj.sample(i as f64 * common::DT)));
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
        let out = sim.step(); // the state before the plant step is still in sim.data
        let reduced = sim.ctrl.last_qp().unwrap().reduced.as_ref().unwrap();
        assert_eq!((reduced.n_eq(), reduced.ny), (0, sim.model.n_actuated()));
        let (model, data) = (&sim.model, &sim.data);
        let p = sim.ctrl.params().contact.clone();
        let mut active = 0;
        for foot in Foot::BOTH {
            if out.wrenches[foot.index()].is_none() {
                continue;
            }
            active += 1;
            let fr = model.frame_id(foot.sole_frame()).unwrap();
            let anchor = sim.ctrl.foot_placement(foot).unwrap();
            dhm::frame_jacobian(model, data, fr, &mut jac);
            let x = dhm::frame_placement(model, data, fr);
            let rhs = placement_error(&anchor, &x) * p.kp
                - dhm::frame_velocity(model, data, fr) * p.kd
                - dhm::frame_drift(model, data, fr);
            let acc = &jac * &out.dv;
            let scale = rhs.amax().max(acc.amax()).max(1.0);
            worst = worst.max((acc - rhs).amax() / scale);
        }
        if active == 1 {
            one_foot_steps += 1;
        }
    }
    println!("worst relative contact-acceleration residual: {worst:e}");
    assert_eq!(one_foot_steps, 10);
    assert!(worst < 1e-9, "contact accelerations off by {worst:e}");
}
