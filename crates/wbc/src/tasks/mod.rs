//! Tasks: each turns (Model, Data, reference, gains) into a weighted least-squares term
//! on the QP variables, with desired accelerations a* = a_ref + Kp·e + Kd·ė, Kd = 2√Kp.
//!
//! * Row tasks ([`hand`], [`gaze`], [`com`]) each fill a [`TaskRows`] block
//!   `w‖J ν̇ + J̇ν − a*‖²` (one QP slack per row keeps the QP's P diagonal). [`RowTasks`]
//!   holds the three and is the one place that maps them to the QP's structure (names,
//!   rows, column supports), to the controller's parameters and to [`TaskErrors`]; each
//!   task keeps only its own error and Jacobian rows. The frame tasks (hand, gaze) read
//!   their frame through [`FrameTerms`].
//! * Diagonal tasks ([`posture`], [`torque`]) add directly to the diagonal of P and to q.

pub mod com;
pub mod gaze;
pub mod hand;
pub mod posture;
pub mod torque;

use dhm::{Data, FrameId, Model, frame_drift, frame_jacobian, frame_placement, frame_velocity};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix6xX, Vector2, Vector6};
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
    /// Name of the task that fills the block ([`RowTasks::NAMES`]).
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

    /// Turns the block off: weight 0, zero Jacobian and target (the QP keeps its
    /// structure).
    pub fn switch_off(&mut self) {
        self.weight = 0.0;
        self.jac.fill(0.0);
        self.target.fill(0.0);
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
    /// Names of the tasks, in QP order.
    pub const NAMES: [&'static str; N_ROW_TASKS] = ["hand", "gaze", "com"];
    /// Rows of each task, in QP order: the 6D hand pose, the 2 gaze directions
    /// perpendicular to the line of sight, the horizontal CoM.
    pub const ROWS: [usize; N_ROW_TASKS] = [6, 2, 2];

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

    /// Takes the tasks' gains, weights and settings from the controller's parameters.
    pub fn set_params(&mut self, p: &ControllerParams) {
        self.hand.gain = p.hand_gain;
        self.hand.weight = p.hand_weight;
        self.hand.max_feedback = (p.hand_max_linear_feedback, p.hand_max_angular_feedback);
        self.gaze.gain = p.head_gain;
        self.gaze.weight = p.head_weight;
        self.com.gain = p.com_gain;
        self.com.weight = p.com_weight;
    }

    /// Columns of ν̇ the Jacobian of task `k` (QP order) can touch, ascending, written into
    /// `out` (cleared first; no allocation once `out` has the capacity): the frame path of
    /// the hand and the gaze, every column for the CoM (its Jacobian is dense). Part of the
    /// QP's structure: the QP is rebuilt when it changes.
    pub fn support_into(&self, k: usize, model: &Model, out: &mut Vec<usize>) {
        match k {
            0 => frame_support_into(model, self.hand.frame, out),
            1 => frame_support_into(model, self.gaze.frame, out),
            _ => {
                out.clear();
                out.extend(0..model.nv());
            }
        }
    }

    /// The zero blocks of the tasks, in QP order: names, rows and supports for `model`.
    pub fn blocks(&self, model: &Model) -> [TaskRows; N_ROW_TASKS] {
        std::array::from_fn(|k| {
            let mut cols = Vec::with_capacity(model.nv());
            self.support_into(k, model, &mut cols);
            TaskRows::new(Self::NAMES[k], Self::ROWS[k], model.nv(), cols)
        })
    }

    /// Fills `blocks` (from [`RowTasks::blocks`]) at the state of `data`: each task's
    /// Jacobian on its support, target a* − J̇ν and weight (0, with zero rows, when the task
    /// is off); writes the position-level errors into `errors`. `jac` is a 6 × nv scratch.
    pub fn fill(
        &self,
        model: &Model,
        data: &Data,
        jac: &mut Matrix6xX<f64>,
        blocks: &mut [TaskRows; N_ROW_TASKS],
        errors: &mut TaskErrors,
    ) {
        let [hand, gaze, com] = blocks;
        (errors.hand_position, errors.hand_orientation) = match &self.hand.reference {
            Some(r) => self
                .hand
                .fill(r, &FrameTerms::at(model, data, self.hand.frame, jac), hand),
            None => {
                hand.switch_off();
                (0.0, 0.0)
            }
        };
        errors.gaze_angle = match &self.gaze.target {
            Some(t) => self
                .gaze
                .fill(t, &FrameTerms::at(model, data, self.gaze.frame, jac), gaze),
            None => {
                gaze.switch_off();
                0.0
            }
        };
        errors.com_position = self.com.fill(data, com);
    }

    /// Writes the acceleration residual ‖J ν̇ − target‖ of each block at ν̇ = `dv` into
    /// `errors`.
    pub fn record_residuals(blocks: &[TaskRows; N_ROW_TASKS], dv: &[f64], errors: &mut TaskErrors) {
        errors.hand_acceleration = blocks[0].residual(dv);
        errors.gaze_acceleration = blocks[1].residual(dv);
        errors.com_acceleration = blocks[2].residual(dv);
    }
}

/// What a frame task reads of its frame at the state of a [`Data`] (world axes, linear
/// then angular): placement, spatial velocity J ν, drift J̇ν and the 6 × nv Jacobian J.
#[derive(Debug)]
pub struct FrameTerms<'a> {
    /// Frame placement in the world.
    pub placement: Isometry3<f64>,
    /// Spatial velocity J ν (6).
    pub velocity: Vector6<f64>,
    /// Drift J̇ ν (6), the acceleration at ν̇ = 0.
    pub drift: Vector6<f64>,
    /// Jacobian J (6 × nv).
    pub jacobian: &'a Matrix6xX<f64>,
}

impl<'a> FrameTerms<'a> {
    /// The terms of `frame` at the state of `data` (kinematics, velocities and drifts
    /// computed, as by `dhm::compute_all_terms`); the Jacobian is written into `jac`.
    pub fn at(model: &Model, data: &Data, frame: FrameId, jac: &'a mut Matrix6xX<f64>) -> Self {
        frame_jacobian(model, data, frame, jac);
        FrameTerms {
            placement: frame_placement(model, data, frame),
            velocity: frame_velocity(model, data, frame),
            drift: frame_drift(model, data, frame),
            jacobian: jac,
        }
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
