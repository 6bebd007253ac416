//! Multi-task planar arm (Mouret & Maguire, GECCO 2020; pymap_elites `multitask_arm.py`).
//!
//! An arm of `n` revolute joints in the plane, base at the origin, all links of length
//! `L / n`. A task is a morphology `(α, L)`: per-joint angular range `α` and total length
//! `L`. Gene `x_i ∈ [0, 1]` commands joint `i` to `θ_i = (x_i − 0.5) · 2π · α`, i.e. each
//! joint moves in `[−π, π] · α`; link `i` points along `θ_1 + … + θ_i`. The cost is the
//! distance from the end effector to a fixed target (default `(0.5, 0.5)`), feasible when it
//! is below a threshold (default 0.02).
//!
//! Tasks form a grid over the normalised coordinates `(u, v) ∈ [0, 1]²` (grid points
//! `i / (g − 1)`), mapped linearly to `α ∈ angular_range` and `L ∈ total_length`.
//!
//! * **Default** (`α ∈ [0.05, 0.5]`, `L ∈ [0.5, 1]`): arms shorter than the target distance
//!   (≈ 0.707, the first four columns) cannot reach it; stiff arms need the joint limits;
//!   flexible arms make the landscape multimodal. Like a suitability map, the morphology
//!   space has a feasible and an infeasible region.
//! * [`PlanarArmConfig::pymap_elites`]: pymap_elites' exact mapping, where the per-joint
//!   range is `task₀ / n` (`α ∈ [0, 0.1]`, `L ∈ [0, 1]`), sampled at the centres of a 10 × 10
//!   grid of cells. Most of its tasks cannot reach the target and nearly all have optima on
//!   the joint limits.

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
    /// Range of the per-joint angular range `α` (joint `i` in `[−π, π]·α`; default
    /// `[0.05, 0.5]`).
    pub angular_range: [f64; 2],
    /// Range of the total arm length `L` (default `[0.5, 1.0]`).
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
            angular_range: [0.05, 0.5],
            total_length: [0.5, 1.0],
            target: [0.5, 0.5],
            threshold: 0.02,
        }
    }
}

impl PlanarArmConfig {
    /// pymap_elites' `multitask_arm.py` mapping (per-joint range `a / n` with `a ∈ [0, 1]`,
    /// `L ∈ [0, 1]`) on the centres of a 10 × 10 grid of cells, other fields as the default.
    pub fn pymap_elites() -> Self {
        let n = 10;
        Self {
            n_joints: n,
            grid: [10, 10],
            angular_range: [0.05 / n as f64, 0.95 / n as f64],
            total_length: [0.05, 0.95],
            ..Self::default()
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

    /// Physical morphology `(α, L)` of a task.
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
        let (alpha, total) = self.morphology(task);
        let link = total / genome.len() as f64;
        let (mut angle, mut x, mut y) = (0.0, 0.0, 0.0);
        for &g in genome {
            angle += (g - 0.5) * core::f64::consts::TAU * alpha;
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
        assert_eq!(arm.morphology(0), (0.05, 0.5));
        assert_eq!(arm.morphology(last), (0.5, 1.0));
        let p = arm.end_effector(&[0.5; 10], last);
        assert!((p[0] - 1.0).abs() < 1e-12 && p[1].abs() < 1e-12);
        // Only the first joint at +π/2 (α = 0.5): the straight arm points up.
        let mut g = [0.5; 10];
        g[0] = 1.0;
        let p = arm.end_effector(&g, last);
        assert!(p[0].abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12, "{p:?}");
        // Two joints at ±π/2 on a 2-link unit arm: pymap_elites' kinematics test.
        let two = PlanarArm::new(PlanarArmConfig {
            n_joints: 2,
            grid: [1, 1],
            angular_range: [0.5, 0.5],
            total_length: [2.0, 2.0],
            ..PlanarArmConfig::default()
        });
        let p = two.end_effector(&[1.0, 1.0], 0);
        assert!(
            (p[0] + 1.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12,
            "{p:?}"
        );
        let e = two.evaluate(&[0.5, 0.5], 0);
        assert!((e.cost - (1.5f64.powi(2) + 0.25).sqrt()).abs() < 1e-12 && !e.feasible);
    }
}
