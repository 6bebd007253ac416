//! Shared simulation harness of the integration tests: the controller driving the
//! rigid-contact plant, with independent checks of every solved step.
#![allow(dead_code)]

use dhm::{Data, Model};
use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3, Vector6};
use wbc::tasks::com::{normalized_x, support_extent};
use wbc::{ContactPlant, Controller, ControllerParams, Foot, MinJerk, StepOutput};

/// Control/plant period of the tests [s].
pub const DT: f64 = 0.002;

/// A human model.
pub fn human(h: f64, bmi: f64) -> Model {
    let m = dhm::Morphology::new(h, bmi, dhm::Sex::Male).expect("morphology");
    dhm::build_human(&m).expect("model")
}

/// A standing human in the N-pose, its controller and plant.
pub struct Sim {
    pub model: Model,
    pub data: Data,
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub ctrl: Controller,
    pub plant: ContactPlant,
    pub worst_dynamics: f64,
    pub worst_wrench: f64,
    pub worst_torque_ratio: f64,
    pub iterations: Vec<u32>,
}

impl Sim {
    /// N-pose, both feet fixed; the CoM reference is where the CoM is (so that holding
    /// the pose needs no CoM motion) unless `params` is given.
    pub fn new(h: f64, bmi: f64, params: Option<ControllerParams>) -> Sim {
        let model = human(h, bmi);
        let mut data = Data::new(&model);
        let q = model.neutral.clone();
        let v = DVector::zeros(model.nv());
        dhm::compute_all_terms(&model, &mut data, &q, &v);
        let mut plant = ContactPlant::new(&model, DT).expect("plant");
        plant.fix_feet_here(&model, &data);
        let p = params.unwrap_or_else(|| ControllerParams {
            com_x_ref: com_x_normalized(&model, &data),
            ..Default::default()
        });
        let ctrl = Controller::new(&model, p).expect("controller");
        Sim {
            model,
            data,
            q,
            v,
            ctrl,
            plant,
            worst_dynamics: 0.0,
            worst_wrench: 0.0,
            worst_torque_ratio: 0.0,
            iterations: Vec::new(),
        }
    }

    /// One controller + plant step; panics (test failure) on a controller error.
    pub fn step(&mut self) -> StepOutput {
        dhm::compute_all_terms(&self.model, &mut self.data, &self.q, &self.v);
        let out = self
            .ctrl
            .step(&self.model, &self.data, &self.q, &self.v)
            .expect("controller step");
        self.check(&out);
        self.plant
            .step(&self.model, &self.data, &mut self.q, &mut self.v, &out.tau)
            .expect("plant step");
        out
    }

    /// Independent checks of a solved step: dynamics, wrench constraints, torque bounds.
    fn check(&mut self, out: &StepOutput) {
        let (model, data) = (&self.model, &self.data);
        let nv = model.nv();
        let mut resid = &data.mass_matrix * &out.dv + &data.bias;
        let mut j = Matrix6xX::zeros(nv);
        let p = self.ctrl.params().contact.clone();
        let sole = model.sole.unwrap();
        let (hl, hw) = (
            0.5 * sole.length * p.cop_margin,
            0.5 * sole.width * p.cop_margin,
        );
        for foot in Foot::BOTH {
            let Some(w) = out.wrenches[foot.index()] else {
                continue;
            };
            let fr = model.frame_id(foot.sole_frame()).unwrap();
            dhm::frame_jacobian(model, data, fr, &mut j);
            resid -= j.transpose() * w;
            let rot = dhm::frame_placement(model, data, fr)
                .rotation
                .to_rotation_matrix();
            let fl = rot.transpose() * w.fixed_rows::<3>(0);
            let nl = rot.transpose() * w.fixed_rows::<3>(3);
            let tol = 1e-6 * w.norm().max(1.0);
            let viol = [
                p.min_normal_force - fl.z,
                fl.x.abs() - p.friction * fl.z,
                fl.y.abs() - p.friction * fl.z,
                nl.y.abs() - hl * fl.z,
                nl.x.abs() - hw * fl.z,
            ];
            let worst = viol.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            assert!(
                worst <= tol,
                "wrench constraint violated by {worst} on {foot:?}: {w}"
            );
            self.worst_wrench = self.worst_wrench.max(worst.max(0.0));
        }
        for k in 0..model.n_actuated() {
            resid[6 + k] -= out.tau[k];
            let ratio = out.tau[k].abs() / model.dofs[k].tau_max;
            assert!(ratio <= 1.0, "|τ| > τ_max on {}", model.dofs[k].name);
            self.worst_torque_ratio = self.worst_torque_ratio.max(ratio);
        }
        let res = resid.amax();
        assert!(res <= 1e-6, "dynamics residual {res}");
        self.worst_dynamics = self.worst_dynamics.max(res);
        self.iterations.push(out.iterations);
    }

    /// World placement of a frame now.
    pub fn placement(&mut self, frame: &str) -> Isometry3<f64> {
        dhm::forward_kinematics(&self.model, &mut self.data, &self.q);
        let id = self.model.frame_id(frame).unwrap();
        dhm::frame_placement(&self.model, &self.data, id)
    }

    /// CoM now.
    pub fn com(&mut self) -> Vector3<f64> {
        dhm::center_of_mass(&self.model, &mut self.data, &self.q)
    }

    /// Reach with the right grip to `offset` from where it is, along a minimum-jerk
    /// reference of `duration`, then hold for `hold` seconds; gaze on the target.
    /// Returns (final position error [m], final orientation error [rad]).
    pub fn reach(&mut self, offset: Vector3<f64>, duration: f64, hold: f64) -> (f64, f64) {
        let start = self.placement("right_grip");
        let mut end = start;
        end.translation.vector += offset;
        let traj = MinJerk {
            start,
            end,
            duration,
        };
        self.ctrl.set_gaze_target(Some(end.translation.vector));
        let steps = ((duration + hold) / DT).round() as usize;
        for i in 0..steps {
            self.ctrl
                .set_hand_reference(Some(traj.sample(i as f64 * DT)));
            self.step();
        }
        let x = self.placement("right_grip");
        let ep = (x.translation.vector - end.translation.vector).norm();
        let er = x.rotation.angle_to(&end.rotation);
        (ep, er)
    }
}

/// Normalised CoM x of the current state on the feet's support polygon.
pub fn com_x_normalized(model: &Model, data: &Data) -> f64 {
    let feet: Vec<Isometry3<f64>> = Foot::BOTH
        .iter()
        .map(|f| dhm::frame_placement(model, data, model.frame_id(f.sole_frame()).unwrap()))
        .collect();
    let sole = model.sole.unwrap();
    let ext = support_extent(&feet, (0.5 * sole.length, 0.5 * sole.width));
    normalized_x(data.com.x, ext)
}

/// Unused-warning silencer for helpers some test files do not call.
pub fn _unused(_: Vector6<f64>) {}
