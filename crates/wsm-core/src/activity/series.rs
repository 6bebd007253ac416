//! Time series of one evaluation ([method §8.5](../../../../docs/method.md#85-time-series-of-one-behaviour)), sampled every `simulation.record_every` steps.

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

/// Per-sample data of an activity; all vectors have one entry per sample.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Time [s].
    pub t: Vec<f64>,
    /// Configuration q (53) in dhm conventions.
    pub q: Vec<Vec<f64>>,
    /// Applied joint torques τ (46) [N·m].
    pub tau: Vec<Vec<f64>>,
    /// τ / τ_max per DoF (46).
    pub tau_normalised: Vec<Vec<f64>>,
    /// Per anatomical joint, max over its DoFs of |τ| / τ_max (20).
    pub joint_effort: Vec<Vec<f64>>,
    /// Normalised lumbar (l5s1) torques: flexion, lateral bending, axial rotation.
    pub lumbar: Vec<[f64; 3]>,
    /// Centre of mass [m].
    pub com: Vec<[f64; 3]>,
    /// Back flexion (REBA trunk flexion) [deg].
    pub back_flexion: Vec<f64>,
    /// CoM stability margin to the support polygon's front edge [m].
    pub com_margin: Vec<f64>,
    /// Distance of the controlled frame (grip, then tool tip) to its reference [m].
    pub tracking_error: Vec<f64>,
    /// Normal force between the conveyor belt and the upper body or the tool [N] (0 when
    /// they do not touch it).
    #[serde(default)]
    pub belt_force: Vec<f64>,
    /// World pose of every body (in `body_names` order) — for recordings.
    #[serde(skip)]
    pub body_poses: Vec<Vec<Isometry3<f64>>>,
    /// World pose of the tool's handle frame.
    #[serde(skip)]
    pub tool_pose: Vec<Isometry3<f64>>,
    /// Names of the 46 DoFs.
    pub dof_names: Vec<String>,
    /// Names of the 20 anatomical joints.
    pub joint_names: Vec<String>,
    /// Names of the 21 bodies.
    pub body_names: Vec<String>,
}

impl TimeSeries {
    /// The sampled postures (for [`crate::reba::reba_series`]).
    pub fn postures(&self) -> crate::reba::Postures<'_> {
        crate::reba::Postures {
            dof_names: &self.dof_names,
            q: &self.q,
            back_flexion: &self.back_flexion,
        }
    }
}
