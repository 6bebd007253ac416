//! The scene the controller's timings step from, shared by `benches/qp_step.rs` and
//! `examples/step_timing.rs` so that both time the same state. Hidden from the docs: it
//! is set-up code for measurements, not part of the controller's API. Only the set-up
//! lives here; the callers step the controller themselves, so that what they time is
//! exactly [`Controller::step`].

use dhm::{Data, Model, Morphology, Sex, build_human, compute_all_terms, frame_placement};
use nalgebra::{DVector, Vector3};

use crate::{ContactPlant, Controller, ControllerParams, MinJerk, WbcError};

/// Control (and plant) step of the scene [s].
pub const DT: f64 = 0.002;

/// A 1.5 s minimum-jerk reach of the right grip 35 cm ahead and 10 cm up, gaze on its end
/// point, by the 1.75 m / BMI 24 male human on feet fixed by the rigid-contact plant.
pub struct Reach {
    /// The human.
    pub model: Model,
    /// Its terms at (q, v) after [`Reach::new`] and [`Reach::prepare`].
    pub data: Data,
    /// Configuration (nq).
    pub q: DVector<f64>,
    /// Velocity (nv).
    pub v: DVector<f64>,
    /// The plant that holds the feet where they stood at the start.
    pub plant: ContactPlant,
    /// The controller, gaze target set.
    pub ctrl: Controller,
    /// The hand trajectory.
    pub traj: MinJerk,
}

impl Reach {
    /// The scene at rest in the N-pose at the start of the reach, with a controller of
    /// parameters `params`. Errors: the controller or the plant cannot be set up.
    pub fn new(params: ControllerParams) -> Result<Self, WbcError> {
        let morphology =
            Morphology::new(1.75, 24.0, Sex::Male).map_err(|e| WbcError::Model(e.to_string()))?;
        let model = build_human(&morphology).map_err(|e| WbcError::Model(e.to_string()))?;
        let mut data = Data::new(&model);
        let q = model.neutral.clone();
        let v = DVector::zeros(model.nv());
        compute_all_terms(&model, &mut data, &q, &v);
        let mut plant = ContactPlant::new(&model, DT)?;
        plant.fix_feet_here(&model, &data);
        let mut ctrl = Controller::new(&model, params)?;
        let grip = model
            .frame_id("right_grip")
            .ok_or_else(|| WbcError::UnknownFrame("right_grip".into()))?;
        let start = frame_placement(&model, &data, grip);
        let mut end = start;
        end.translation.vector += Vector3::new(0.35, 0.0, 0.10);
        let traj = MinJerk {
            start,
            end,
            duration: 1.5,
        };
        ctrl.set_gaze_target(Some(end.translation.vector));
        Ok(Reach {
            model,
            data,
            q,
            v,
            plant,
            ctrl,
            traj,
        })
    }

    /// Sets the controller's hand reference to the trajectory at time `t` [s] and computes
    /// the model's terms at the current (q, v): what the next [`Controller::step`] reads.
    pub fn prepare(&mut self, t: f64) {
        self.ctrl.set_hand_reference(Some(self.traj.sample(t)));
        compute_all_terms(&self.model, &mut self.data, &self.q, &self.v);
    }

    /// Advances the plant (q, v) by one step [`DT`] under the torques `tau`.
    pub fn advance(&mut self, tau: &DVector<f64>) -> Result<(), WbcError> {
        self.plant
            .step(&self.model, &self.data, &mut self.q, &mut self.v, tau)
            .map(|_| ())
    }
}
