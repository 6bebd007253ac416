//! Head orientation task: the gaze axis (x of the `gaze` frame) turns toward a target
//! point. Two rows: the angular acceleration about the two axes perpendicular to the line
//! of sight (the roll about it is left to the neck posture).

use dhm::{Data, FrameId, Model, frame_drift, frame_jacobian, frame_placement, frame_velocity};
use nalgebra::{Matrix6xX, Vector3};

use super::{RowTask, TaskErrors, TaskRows, frame_support_into, kd_of};
use crate::params::ControllerParams;

/// The gaze task: frame, gain, weight, target.
#[derive(Debug, Clone)]
pub struct GazeTask {
    /// The gaze frame (x = line of sight).
    pub frame: FrameId,
    /// Proportional gain [1/s²].
    pub gain: f64,
    /// Weight.
    pub weight: f64,
    /// World point to look at; `None` turns the task off.
    pub target: Option<Vector3<f64>>,
}

impl GazeTask {
    /// Fills the 2 rows; returns the angle between the gaze axis and the target direction
    /// [rad].
    pub fn compute(
        &self,
        model: &Model,
        data: &Data,
        jac: &mut Matrix6xX<f64>,
        out: &mut TaskRows,
    ) -> f64 {
        let x = frame_placement(model, data, self.frame);
        let Some(target) = self.target else {
            out.weight = 0.0;
            out.jac.fill(0.0);
            out.target.fill(0.0);
            return 0.0;
        };
        let rot = x.rotation.to_rotation_matrix();
        let axis = rot.matrix().column(0).into_owned();
        let to = target - x.translation.vector;
        let d = if to.norm() > 1e-9 {
            to.normalize()
        } else {
            axis
        };
        // Rotating ω ∝ axis × d turns the axis toward d.
        let e = axis.cross(&d);
        let w = frame_velocity(model, data, self.frame)
            .fixed_rows::<3>(3)
            .into_owned();
        let w_perp = w - axis * axis.dot(&w);
        let a_star = e * self.gain - w_perp * kd_of(self.gain);
        let drift = frame_drift(model, data, self.frame)
            .fixed_rows::<3>(3)
            .into_owned();
        frame_jacobian(model, data, self.frame, jac);
        for k in 0..2 {
            let u = rot.matrix().column(k + 1).into_owned();
            for &c in &out.cols {
                out.jac[(k, c)] = u.x * jac[(3, c)] + u.y * jac[(4, c)] + u.z * jac[(5, c)];
            }
            out.target[k] = u.dot(&(a_star - drift));
        }
        out.weight = self.weight;
        axis.cross(&d).norm().atan2(axis.dot(&d))
    }
}

impl RowTask for GazeTask {
    fn name(&self) -> &'static str {
        "gaze"
    }

    fn rows(&self) -> usize {
        2
    }

    fn weight(&self) -> f64 {
        self.weight
    }

    fn gain(&self) -> f64 {
        self.gain
    }

    fn set_params(&mut self, p: &ControllerParams) {
        self.gain = p.head_gain;
        self.weight = p.head_weight;
    }

    fn support_into(&self, model: &Model, out: &mut Vec<usize>) {
        frame_support_into(model, self.frame, out);
    }

    fn fill(
        &self,
        model: &Model,
        data: &Data,
        jac: &mut Matrix6xX<f64>,
        out: &mut TaskRows,
        errors: &mut TaskErrors,
    ) {
        errors.gaze_angle = self.compute(model, data, jac, out);
    }

    fn record_residual(&self, residual: f64, errors: &mut TaskErrors) {
        errors.gaze_acceleration = residual;
    }
}
