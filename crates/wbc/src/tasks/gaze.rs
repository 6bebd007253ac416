//! Head orientation task: the gaze axis (x of the `gaze` frame) turns toward a target
//! point. Two rows: the angular acceleration about the two axes perpendicular to the line
//! of sight (the roll about it is left to the neck posture).

use dhm::FrameId;
use nalgebra::Vector3;

use super::{FrameTerms, TaskRows, kd_of};

/// The gaze task: frame, gain, weight, target.
#[derive(Debug, Clone)]
pub struct GazeTask {
    /// The gaze frame (x = line of sight).
    pub frame: FrameId,
    /// Proportional gain [1/s²].
    pub gain: f64,
    /// Weight.
    pub weight: f64,
    /// World point to look at; `None` turns the task off ([`super::RowTasks::fill`]).
    pub target: Option<Vector3<f64>>,
}

impl GazeTask {
    /// Fills the 2 rows toward the world point `target` from the terms `f` of the frame;
    /// returns the angle between the gaze axis and the target direction [rad].
    pub fn fill(&self, target: &Vector3<f64>, f: &FrameTerms, out: &mut TaskRows) -> f64 {
        let x = &f.placement;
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
        let w = f.velocity.fixed_rows::<3>(3).into_owned();
        let w_perp = w - axis * axis.dot(&w);
        let a_star = e * self.gain - w_perp * kd_of(self.gain);
        let drift = f.drift.fixed_rows::<3>(3).into_owned();
        let jac = f.jacobian;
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
