//! A fast multi-task shifted sphere.
//!
//! Task `t` with coordinates `c ∈ [0, 1]^k` has its optimum at `x*_i = 0.25 + 0.5·c_{i mod k}`;
//! the cost is `Σ (x_i − x*_i)²` and the evaluation is feasible when the cost is below a
//! threshold. Neighbouring tasks have neighbouring optima, as MTME assumes.

use crate::eval::{Evaluation, Evaluator};

/// Grid points `i / (g − 1)` (0.5 if `g == 1`) of a 2-D task grid, first coordinate slowest.
pub fn grid_coords(grid: [usize; 2]) -> Vec<Vec<f64>> {
    let axis = |g: usize, i: usize| {
        if g > 1 {
            i as f64 / (g - 1) as f64
        } else {
            0.5
        }
    };
    (0..grid[0])
        .flat_map(|i| (0..grid[1]).map(move |j| vec![axis(grid[0], i), axis(grid[1], j)]))
        .collect()
}

/// The multi-task sphere (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct MultiSphere {
    dim: usize,
    coords: Vec<Vec<f64>>,
    threshold: f64,
}

impl MultiSphere {
    /// `dim`-dimensional genomes, tasks on a 2-D grid, feasible below `threshold`.
    pub fn new(dim: usize, grid: [usize; 2], threshold: f64) -> Self {
        Self {
            dim,
            coords: grid_coords(grid),
            threshold,
        }
    }

    /// The optimum of a task.
    pub fn optimum(&self, task: usize) -> Vec<f64> {
        let c = &self.coords[task];
        (0..self.dim).map(|i| 0.25 + 0.5 * c[i % c.len()]).collect()
    }
}

impl Evaluator for MultiSphere {
    type Meta = ();

    fn genome_dim(&self) -> usize {
        self.dim
    }

    fn n_tasks(&self) -> usize {
        self.coords.len()
    }

    fn task_coords(&self, task: usize) -> Vec<f64> {
        self.coords[task].clone()
    }

    fn evaluate(&self, genome: &[f64], task: usize) -> Evaluation<()> {
        let c = &self.coords[task];
        let cost: f64 = genome
            .iter()
            .enumerate()
            .map(|(i, &x)| (x - 0.25 - 0.5 * c[i % c.len()]).powi(2))
            .sum();
        Evaluation::new(cost, cost < self.threshold, ())
    }
}
