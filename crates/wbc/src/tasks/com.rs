//! Horizontal centre-of-mass task. The x reference is normalised on the support polygon's
//! anterior–posterior extent (−1 heel edge, 0 centre, +1 toe edge), y is the feet
//! midpoint ([method §5.2](../../../../docs/method.md#52-tasks)).

use dhm::Data;
use nalgebra::{Isometry3, Point3, Vector2};

use super::{TaskRows, kd_of};

/// Anterior–posterior extent (world x) of the soles of the given feet placements and the
/// midpoint of their y: `(x_heel, x_toe, y_mid)`. `half` = (half-length, half-width).
pub fn support_extent(feet: &[Isometry3<f64>], half: (f64, f64)) -> (f64, f64, f64) {
    let (mut lo, mut hi, mut y) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for f in feet {
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let p = f * Point3::new(sx * half.0, sy * half.1, 0.0);
            lo = lo.min(p.x);
            hi = hi.max(p.x);
        }
        y += f.translation.vector.y;
    }
    (lo, hi, y / feet.len().max(1) as f64)
}

/// World horizontal CoM target for a normalised x reference on a support extent.
pub fn com_target(x_ref: f64, extent: (f64, f64, f64)) -> Vector2<f64> {
    let (lo, hi, y) = extent;
    Vector2::new(0.5 * (lo + hi) + x_ref * 0.5 * (hi - lo), y)
}

/// The CoM task (horizontal plane).
#[derive(Debug, Clone)]
pub struct ComTask {
    /// Proportional gain [1/s²].
    pub gain: f64,
    /// Weight.
    pub weight: f64,
    /// World horizontal target (x, y) [m] of the next [`ComTask::fill`] (the controller
    /// sets it every step from the support polygon, [`com_target`]).
    pub target: Vector2<f64>,
}

impl ComTask {
    /// Fills the 2 rows toward [`ComTask::target`] at the state of `data` (its CoM terms;
    /// the CoM Jacobian is dense, so `out` spans every column); returns the horizontal
    /// error [m].
    pub fn fill(&self, data: &Data, out: &mut TaskRows) -> f64 {
        let target = &self.target;
        let kd = kd_of(self.gain);
        for k in 0..2 {
            let e = target[k] - data.com[k];
            let a_star = self.gain * e - kd * data.com_velocity[k];
            for &c in &out.cols {
                out.jac[(k, c)] = data.com_jacobian[(k, c)];
            }
            out.target[k] = a_star - data.com_drift[k];
        }
        out.weight = self.weight;
        let e = target - data.com.xy();
        e.norm()
    }
}

/// Normalised x (−1 heel, +1 toe) of a world x on a support extent (inverse of
/// [`com_target`]'s x).
pub fn normalized_x(x: f64, extent: (f64, f64, f64)) -> f64 {
    let (lo, hi, _) = extent;
    (x - 0.5 * (lo + hi)) / (0.5 * (hi - lo))
}
