//! Multi-task planar arm (Mouret & Maguire, GECCO 2020; pymap_elites `multitask_arm.py`).
//!
//! An arm of `n` revolute joints in the plane, base at the origin, all links of length
//! `L / n`. A task is a morphology `(a, L)`: angular-range factor `a` and total length `L`.
//! As in pymap_elites, gene `x_i ∈ [0, 1]` commands joint `i` to the angle
//! `θ_i = (x_i − 0.5) · 2π · a / n`, i.e. each joint moves in `[−π, π] · a / n` (the whole
//! arm can bend by at most `±π·a`). Link `i` points along `θ_1 + … + θ_i`. The cost is the
//! distance from the end effector to a fixed target (default `(0.5, 0.5)`), feasible when it
//! is below a threshold.
//!
//! Tasks form a grid over the normalised coordinates `(u, v) ∈ [0, 1]²` (grid points
//! `i / (g − 1)`), mapped linearly to `a ∈ angular_range` and `L ∈ total_length`. With the
//! defaults (`a ∈ [0.1, 1]`, `L ∈ [0.6, 1]`), arms shorter than the target distance (≈ 0.707)
//! or too stiff to turn towards it cannot reach it: like a suitability map, the morphology
//! space has a feasible and an infeasible region.

use serde::{Deserialize, Serialize};

use super::sphere::grid_coords;
use crate::eval::{Evaluation, Evaluator};

/// Parameters of [`PlanarArm`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanarArmConfig {
    /// Number of joints = genome dimension (default 10).
    pub n_joints: usize,
    /// Task grid `[n_u, n_v]` over (angular range, length) (default `[10, 10]`: 100 tasks).
    pub grid: [usize; 2],
    /// Range of the angular-range factor `a` (default `[0.1, 1.0]`).
    pub angular_range: [f64; 2],
    /// Range of the total arm length `L` (default `[0.6, 1.0]`).
    pub total_length: [f64; 2],
    /// Target of the end effector (default `(0.5, 0.5)`).
    pub target: [f64; 2],
    /// Feasible when the distance to the target is below this (default 0.02).
    pub threshold: f64,
}

impl Default for PlanarArmConfig {
    fn default() -> Self {
        Self {
            n_joints: 10,
            grid: [10, 10],
            angular_range: [0.1, 1.0],
            total_length: [0.6, 1.0],
            target: [0.5, 0.5],
            threshold: 0.02,
        }
    }
}

/// Metadata of an arm evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ArmMeta {
    /// End-effector position.
    pub end_effector: [f64; 2],
}

/// The multi-task planar arm (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarArm {
    config: PlanarArmConfig,
    coords: Vec<Vec<f64>>,
}

impl PlanarArm {
    /// The problem for `config`.
    pub fn new(config: PlanarArmConfig) -> Self {
        let coords = grid_coords(config.grid);
        Self { config, coords }
    }

    /// The configuration.
    pub fn config(&self) -> &PlanarArmConfig {
        &self.config
    }

    /// Physical morphology `(a, L)` of a task.
    pub fn morphology(&self, task: usize) -> (f64, f64) {
        let lerp = |r: [f64; 2], u: f64| r[0] + (r[1] - r[0]) * u;
        let c = &self.coords[task];
        (
            lerp(self.config.angular_range, c[0]),
            lerp(self.config.total_length, c[1]),
        )
    }

    /// End-effector position of `genome` on `task` (forward kinematics).
    pub fn end_effector(&self, genome: &[f64], task: usize) -> [f64; 2] {
        let (a, total) = self.morphology(task);
        let n = genome.len() as f64;
        let link = total / n;
        let (mut angle, mut x, mut y) = (0.0, 0.0, 0.0);
        for &g in genome {
            angle += (g - 0.5) * core::f64::consts::TAU * a / n;
            x += link * angle.cos();
            y += link * angle.sin();
        }
        [x, y]
    }
}

impl Default for PlanarArm {
    fn default() -> Self {
        Self::new(PlanarArmConfig::default())
    }
}

impl Evaluator for PlanarArm {
    type Meta = ArmMeta;

    fn genome_dim(&self) -> usize {
        self.config.n_joints
    }

    fn n_tasks(&self) -> usize {
        self.coords.len()
    }

    fn task_coords(&self, task: usize) -> Vec<f64> {
        self.coords[task].clone()
    }

    fn evaluate(&self, genome: &[f64], task: usize) -> Evaluation<ArmMeta> {
        let p = self.end_effector(genome, task);
        let [tx, ty] = self.config.target;
        let d = ((p[0] - tx).powi(2) + (p[1] - ty).powi(2)).sqrt();
        Evaluation::new(d, d < self.config.threshold, ArmMeta { end_effector: p })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_arm_and_grid() {
        let arm = PlanarArm::default();
        assert_eq!(arm.n_tasks(), 100);
        let last = arm.n_tasks() - 1;
        assert_eq!(arm.morphology(last), (1.0, 1.0));
        let p = arm.end_effector(&[0.5; 10], last);
        assert!((p[0] - 1.0).abs() < 1e-12 && p[1].abs() < 1e-12);
        // First joint fully bent (+π·a/n per joint on all joints turns the tip by up to π·a).
        let p = arm.end_effector(&[1.0; 10], last);
        assert!(p[0] < 0.7 && p[1] > 0.5, "{p:?}");
    }
}
