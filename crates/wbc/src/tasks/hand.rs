//! 6D hand task on a named frame (the grip, or the tool tip after the grasp): the frame's
//! pose follows a [`HandReference`] (world axes).

use dhm::FrameId;
use nalgebra::Vector6;

use super::{FrameTerms, TaskRows, kd_of};
use crate::reference::HandReference;

/// The hand task: frame, gain Kp (Kd = 2√Kp), weight and reference.
#[derive(Debug, Clone)]
pub struct HandTask {
    /// Controlled frame.
    pub frame: FrameId,
    /// Proportional gain [1/s²] (linear and angular).
    pub gain: f64,
    /// Weight.
    pub weight: f64,
    /// Reference; `None` turns the task off (weight 0, [`super::RowTasks::fill`]).
    pub reference: Option<HandReference>,
    /// Norm limits of the feedback acceleration (linear [m/s²], angular [rad/s²]).
    pub max_feedback: (f64, f64),
}

/// `v` scaled down to norm `max` when longer.
fn clamp_norm(v: nalgebra::Vector3<f64>, max: f64) -> nalgebra::Vector3<f64> {
    let n = v.norm();
    if n > max && n > 0.0 { v * (max / n) } else { v }
}

impl HandTask {
    /// Fills the 6 rows toward the reference `r` from the terms `f` of the frame; returns
    /// (position error [m], orientation error [rad]).
    pub fn fill(&self, r: &HandReference, f: &FrameTerms, out: &mut TaskRows) -> (f64, f64) {
        let x = &f.placement;
        let ep = r.pose.translation.vector - x.translation.vector;
        let er = (r.pose.rotation * x.rotation.inverse()).scaled_axis();
        let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
        let ed = r.velocity - f.velocity;
        let fb = e * self.gain + ed * kd_of(self.gain);
        let lin = clamp_norm(fb.fixed_rows::<3>(0).into_owned(), self.max_feedback.0);
        let ang = clamp_norm(fb.fixed_rows::<3>(3).into_owned(), self.max_feedback.1);
        let a_star = r.acceleration + Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        out.jac.copy_from(f.jacobian);
        out.target.copy_from(&(a_star - f.drift));
        out.weight = self.weight;
        (ep.norm(), er.norm())
    }
}
