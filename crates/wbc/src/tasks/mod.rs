//! Tasks: each turns (Model, Data, reference, gains) into a weighted least-squares term
//! on the QP variables, with desired accelerations a* = a_ref + Kp·e + Kd·ė, Kd = 2√Kp.
//!
//! * Row tasks ([`hand`], [`gaze`], [`com`]) fill a [`TaskRows`] block `w‖J ν̇ + J̇ν − a*‖²`
//!   (one QP slack per row keeps the QP's P diagonal).
//! * Diagonal tasks ([`posture`], [`torque`]) add directly to the diagonal of P and to q.

pub mod com;
pub mod gaze;
pub mod hand;
pub mod posture;
pub mod torque;

use dhm::{FrameId, Model};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Derivative gain of a critically damped task: Kd = 2√Kp.
#[inline]
pub fn kd_of(kp: f64) -> f64 {
    2.0 * kp.max(0.0).sqrt()
}

/// A block of task rows `w ‖J ν̇ − target‖²`, with `target = a* − J̇ν`.
#[derive(Debug, Clone)]
pub struct TaskRows {
    /// Weight w (0 disables the task without changing the QP's structure).
    pub weight: f64,
    /// Task Jacobian, rows × nv.
    pub jac: DMatrix<f64>,
    /// Right-hand side a* − J̇ν (rows).
    pub target: DVector<f64>,
    /// Columns of `jac` that can be nonzero (the structural support), ascending.
    pub cols: Vec<usize>,
}

impl TaskRows {
    /// A zero block of `rows` rows over `nv` columns with the given support.
    pub fn new(rows: usize, nv: usize, cols: Vec<usize>) -> Self {
        TaskRows {
            weight: 0.0,
            jac: DMatrix::zeros(rows, nv),
            target: DVector::zeros(rows),
            cols,
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.target.len()
    }

    /// Residual ‖J ν̇ − target‖ for an acceleration ν̇ (the task's acceleration error).
    pub fn residual(&self, dv: &[f64]) -> f64 {
        let mut s = 0.0;
        for r in 0..self.rows() {
            let mut a = -self.target[r];
            for &c in &self.cols {
                a += self.jac[(r, c)] * dv[c];
            }
            s += a * a;
        }
        s.sqrt()
    }
}

/// Columns a frame Jacobian can touch: the 6 root columns and the DoFs on the path from
/// the frame's link to the root (ascending).
pub fn frame_support(model: &Model, frame: FrameId) -> Vec<usize> {
    let mut cols: Vec<usize> = (0..6).collect();
    let mut i = model.frames[frame].link;
    while i != 0 {
        if let Some(d) = model.links[i].dof {
            cols.push(6 + d);
        }
        i = model.links[i].parent.unwrap_or(0);
    }
    cols.sort_unstable();
    cols
}

/// Errors of every task after a step (position level, and the acceleration-level
/// residual ‖J ν̇ + J̇ν − a*‖ the QP traded off).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskErrors {
    /// Hand-frame position error ‖p_ref − p‖ [m] (0 when the task is off).
    pub hand_position: f64,
    /// Hand-frame orientation error, angle of R_ref Rᵀ [rad].
    pub hand_orientation: f64,
    /// Hand task acceleration residual [m/s², rad/s² mixed].
    pub hand_acceleration: f64,
    /// Angle between the gaze axis and the direction to the target [rad].
    pub gaze_angle: f64,
    /// Gaze task acceleration residual [rad/s²].
    pub gaze_acceleration: f64,
    /// Horizontal CoM error ‖c_ref − c‖ [m].
    pub com_position: f64,
    /// CoM task acceleration residual [m/s²].
    pub com_acceleration: f64,
    /// RMS joint-angle error to the N-pose per group (torso, legs, left arm, right arm,
    /// neck) [rad].
    pub posture: [f64; 5],
    /// RMS postural acceleration residual per group, same order [rad/s²].
    pub posture_acceleration: [f64; 5],
    /// Σ (τ_j / τ_max,j)² of the returned torques.
    pub torque_cost: f64,
}
