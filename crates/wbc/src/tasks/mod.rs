//! Tasks: each turns (Model, Data, reference, gains) into a weighted least-squares term
//! on the QP variables, with desired accelerations a* = a_ref + Kp·e + Kd·ė, Kd = 2√Kp.
//!
//! * Row tasks ([`hand`], [`gaze`], [`com`]) implement [`RowTask`]: each says its name,
//!   rows, weight, gain and column support, and fills a [`TaskRows`] block
//!   `w‖J ν̇ + J̇ν − a*‖²` (one QP slack per row keeps the QP's P diagonal). [`RowTasks`]
//!   is the controller's list of them; the layout, the formulation and the controller
//!   iterate over it.
//! * Diagonal tasks ([`posture`], [`torque`]) add directly to the diagonal of P and to q.

pub mod com;
pub mod gaze;
pub mod hand;
pub mod posture;
pub mod torque;

use dhm::{Data, FrameId, Model};
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::WbcError;
use crate::params::ControllerParams;
use com::ComTask;
use gaze::GazeTask;
use hand::HandTask;

/// Derivative gain of a critically damped task: Kd = 2√Kp.
#[inline]
pub fn kd_of(kp: f64) -> f64 {
    2.0 * kp.max(0.0).sqrt()
}

/// A block of task rows `w ‖J ν̇ − target‖²`, with `target = a* − J̇ν`.
#[derive(Debug, Clone)]
pub struct TaskRows {
    /// Name of the task that fills the block ([`RowTask::name`]).
    pub name: &'static str,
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
    pub fn new(name: &'static str, rows: usize, nv: usize, cols: Vec<usize>) -> Self {
        TaskRows {
            name,
            weight: 0.0,
            jac: DMatrix::zeros(rows, nv),
            target: DVector::zeros(rows),
            cols,
        }
    }

    /// The zero block of a task: its name, rows and support for `model`.
    pub fn of(task: &dyn RowTask, model: &Model) -> Self {
        TaskRows::new(task.name(), task.rows(), model.nv(), task.support(model))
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

/// A task that yields rows `w ‖J ν̇ − (a* − J̇ν)‖²` of the QP's objective, as TSID's tasks
/// each yield a constraint object. The formulation gives every row a slack, so the rows
/// of any number of tasks keep P diagonal; a task with weight 0 is off without changing
/// the QP's structure.
pub trait RowTask {
    /// Name, e.g. `"hand"`.
    fn name(&self) -> &'static str;
    /// Number of rows (part of the QP's structure).
    fn rows(&self) -> usize;
    /// Weight w.
    fn weight(&self) -> f64;
    /// Proportional gain Kp [1/s²] (Kd = 2√Kp).
    fn gain(&self) -> f64;
    /// Takes its weight, gain and settings from the controller's parameters.
    fn set_params(&mut self, p: &ControllerParams);
    /// Columns of ν̇ its Jacobian can touch, ascending, written into `out` (cleared first;
    /// no allocation once `out` has the capacity). Part of the QP's structure: the QP is
    /// rebuilt when it changes.
    fn support_into(&self, model: &Model, out: &mut Vec<usize>);
    /// [`RowTask::support_into`] into a new vector.
    fn support(&self, model: &Model) -> Vec<usize> {
        let mut out = Vec::with_capacity(model.nv());
        self.support_into(model, &mut out);
        out
    }
    /// Fills `out` at the state of `data`: the Jacobian on `out.cols`, the target a* − J̇ν
    /// and the weight (0, with zero rows, when the task is off); writes its position-level
    /// errors into `errors`. `jac` is a 6 × nv scratch.
    fn fill(
        &self,
        model: &Model,
        data: &Data,
        jac: &mut Matrix6xX<f64>,
        out: &mut TaskRows,
        errors: &mut TaskErrors,
    );
    /// Writes the acceleration residual ‖J ν̇ − target‖ of the returned ν̇ into `errors`.
    fn record_residual(&self, residual: f64, errors: &mut TaskErrors);
}

/// Number of row tasks in [`RowTasks`].
pub const N_ROW_TASKS: usize = 3;

/// The row tasks of the controller, in the order of their rows in the QP.
#[derive(Debug, Clone)]
pub struct RowTasks {
    /// 6D hand task.
    pub hand: HandTask,
    /// Gaze (head orientation) task, 2 rows.
    pub gaze: GazeTask,
    /// Horizontal CoM task, 2 rows.
    pub com: ComTask,
}

impl RowTasks {
    /// The tasks, off (zero gains and weights, no references): the hand on `right_grip`,
    /// the gaze on `gaze`.
    pub fn new(model: &Model) -> Result<Self, WbcError> {
        let frame = |name: &str| {
            model
                .frame_id(name)
                .ok_or_else(|| WbcError::UnknownFrame(name.to_string()))
        };
        Ok(RowTasks {
            hand: HandTask {
                frame: frame("right_grip")?,
                gain: 0.0,
                weight: 0.0,
                reference: None,
                max_feedback: (f64::INFINITY, f64::INFINITY),
            },
            gaze: GazeTask {
                frame: frame("gaze")?,
                gain: 0.0,
                weight: 0.0,
                target: None,
            },
            com: ComTask {
                gain: 0.0,
                weight: 0.0,
                target: Vector2::zeros(),
            },
        })
    }

    /// The tasks in QP order.
    pub fn list(&self) -> [&dyn RowTask; N_ROW_TASKS] {
        [&self.hand, &self.gaze, &self.com]
    }

    /// The tasks in QP order, mutable.
    pub fn list_mut(&mut self) -> [&mut dyn RowTask; N_ROW_TASKS] {
        [&mut self.hand, &mut self.gaze, &mut self.com]
    }
}

/// Columns a frame Jacobian can touch: the 6 root columns and the DoFs on the path from
/// the frame's link to the root (ascending).
pub fn frame_support(model: &Model, frame: FrameId) -> Vec<usize> {
    let mut cols = Vec::with_capacity(model.nv());
    frame_support_into(model, frame, &mut cols);
    cols
}

/// [`frame_support`] written into `cols` (cleared first).
pub fn frame_support_into(model: &Model, frame: FrameId, cols: &mut Vec<usize>) {
    cols.clear();
    cols.extend(0..6);
    let mut i = model.frames[frame].link;
    while i != 0 {
        if let Some(d) = model.links[i].dof {
            cols.push(6 + d);
        }
        i = model.links[i].parent.unwrap_or(0);
    }
    cols.sort_unstable();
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
