//! Multi-Task MAP-Elites (Mouret & Maguire, GECCO 2020), after pymap_elites' `multitask.py`.
//!
//! * **Initialisation**: batches of `init_batch_size` uniform genomes on uniform tasks until
//!   at least `init_fill_fraction` of the tasks have an elite.
//! * **Variation**: batches of `batch_size` children; each child comes from two uniformly
//!   chosen elites `x`, `y` by iso+line variation,
//!   `child = clip(x + σ_iso·N(0, I) + σ_line·N(0, 1)·(y − x), 0, 1)`.
//! * **Task of a child**: `t_size` tasks are drawn uniformly (with replacement); the child
//!   is evaluated on the one closest (Euclidean, in task coordinates) to the task of `x`
//!   (ties: first drawn). `t_size` is chosen once per batch by a [`Ucb1`] bandit over
//!   `tournament_sizes` (capped at the number of tasks), rewarded by the batch's
//!   improvements per 100 candidates.
//! * **Selection**: an elite is replaced when a child's cost is strictly lower.
//!
//! Draw order per child (fixed, part of the reproducibility contract): parent `x`, parent
//! `y`, `d` iso normals, the line normal, then the `t_size` task draws.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::bandit::Ucb1;
use crate::emitters::Told;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::optimizer::{Base, Optimizer, Strategy, TellReport};
use crate::sampling::{ChaCha8Rng, index, normal, rng_from_seed, uniform_genome};

/// Parameters of [`Mtme`]; the defaults are those of the paper and of pymap_elites.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MtmeConfig {
    /// Children per variation batch (default 100).
    pub batch_size: usize,
    /// Random genomes per initialisation batch (default 100).
    pub init_batch_size: usize,
    /// Random initialisation continues until this fraction of tasks is filled (default 0.1).
    pub init_fill_fraction: f64,
    /// Isotropic Gaussian mutation σ_iso (default 0.01).
    pub sigma_iso: f64,
    /// Line (directional) mutation σ_line (default 0.2).
    pub sigma_line: f64,
    /// Tournament sizes the bandit chooses from (default {1, 10, 50, 100, 500}).
    pub tournament_sizes: Vec<usize>,
}

impl Default for MtmeConfig {
    fn default() -> Self {
        Self {
            batch_size: 100,
            init_batch_size: 100,
            init_fill_fraction: 0.1,
            sigma_iso: 0.01,
            sigma_line: 0.2,
            tournament_sizes: vec![1, 10, 50, 100, 500],
        }
    }
}

/// Multi-Task MAP-Elites optimiser (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Mtme<M> {
    config: MtmeConfig,
    #[serde(flatten)]
    base: Base<M>,
    task_coords: Vec<Vec<f64>>,
    rng: ChaCha8Rng,
    bandit: Ucb1,
    /// Bandit arm used by the pending batch (`None` for an initialisation batch).
    pending_arm: Option<usize>,
    /// Tournament size of every variation batch told so far.
    t_size_history: Vec<usize>,
}

impl<M: Meta> Mtme<M> {
    /// A new optimiser for genomes in `[0, 1]^genome_dim` and the tasks whose normalised
    /// coordinates are `task_coords` (one point per task, all of the same dimension).
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for no task, a zero genome dimension, zero batch sizes or
    /// task coordinates of unequal dimensions.
    pub fn new(
        config: MtmeConfig,
        genome_dim: usize,
        task_coords: Vec<Vec<f64>>,
        seed: u64,
    ) -> Result<Self, MtmeError> {
        let base = Base::new(genome_dim, task_coords.len())?;
        let k = task_coords[0].len();
        if task_coords
            .iter()
            .any(|c| c.len() != k || c.iter().any(|v| !v.is_finite()))
        {
            return Err(MtmeError::InvalidConfig(
                "task coordinates of unequal dimension".into(),
            ));
        }
        if config.batch_size == 0 || config.init_batch_size == 0 {
            return Err(MtmeError::InvalidConfig(
                "batch sizes must be positive".into(),
            ));
        }
        let n_tasks = task_coords.len();
        Ok(Self {
            base,
            bandit: Ucb1::new(&config.tournament_sizes, n_tasks),
            config,
            task_coords,
            rng: rng_from_seed(seed),
            pending_arm: None,
            t_size_history: Vec::new(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &MtmeConfig {
        &self.config
    }

    /// The tournament-size bandit (arms, pulls, mean rewards).
    pub fn bandit(&self) -> &Ucb1 {
        &self.bandit
    }

    /// Tournament size chosen for every variation batch told so far, in order.
    pub fn t_size_history(&self) -> &[usize] {
        &self.t_size_history
    }

    /// Whether the next batch is still a random-initialisation batch.
    pub fn initialising(&self) -> bool {
        let n = self.base.archive.n_tasks() as f64;
        let target = (self.config.init_fill_fraction * n).ceil().max(1.0) as usize;
        self.base.archive.filled() < target.min(self.base.archive.n_tasks())
    }

    fn init_batch(&mut self) -> Vec<Candidate> {
        let n_tasks = self.base.archive.n_tasks();
        (0..self.config.init_batch_size)
            .map(|_| {
                let genome = uniform_genome(&mut self.rng, self.base.genome_dim);
                Candidate {
                    genome,
                    task: index(&mut self.rng, n_tasks),
                }
            })
            .collect()
    }

    fn variation_batch(&mut self, t_size: usize) -> Vec<Candidate> {
        let filled = self.base.archive.filled_tasks();
        (0..self.config.batch_size)
            .map(|_| {
                iso_line_child(
                    &mut self.rng,
                    &self.base.archive,
                    &filled,
                    &self.task_coords,
                    (self.config.sigma_iso, self.config.sigma_line),
                    t_size,
                    None,
                )
            })
            .collect()
    }
}

/// One child of MTME's variation: parents `x`, `y` drawn uniformly among the `filled`
/// tasks' elites, `clip(x + σ_iso·N(0, I) + σ_line·N(0, 1)·(y − x), 0, 1)`, evaluated on
/// the task closest to `x`'s among `t_size` uniform draws (from `pool` when given and not
/// empty, else from every task; ties: first drawn). Draw order:
/// `x`, `y`, the `d` iso normals, the line normal, the `t_size` task draws.
pub(crate) fn iso_line_child<M>(
    rng: &mut ChaCha8Rng,
    archive: &Archive<M>,
    filled: &[usize],
    task_coords: &[Vec<f64>],
    (sigma_iso, sigma_line): (f64, f64),
    t_size: usize,
    pool: Option<&[usize]>,
) -> Candidate {
    let n_tasks = archive.n_tasks();
    let draw = |rng: &mut ChaCha8Rng| match pool {
        Some(p) if !p.is_empty() => p[index(rng, p.len())],
        _ => index(rng, n_tasks),
    };
    let px = filled[index(rng, filled.len())];
    let py = filled[index(rng, filled.len())];
    let (x, y) = match (archive.get(px), archive.get(py)) {
        (Some(x), Some(y)) => (&x.genome, &y.genome),
        _ => unreachable!("filled tasks have elites"),
    };
    let mut child: Vec<f64> = x.iter().map(|&xi| xi + sigma_iso * normal(rng)).collect();
    let line = sigma_line * normal(rng);
    for ((c, &xi), &yi) in child.iter_mut().zip(x).zip(y) {
        *c = (*c + line * (yi - xi)).clamp(0.0, 1.0);
    }
    let origin = &task_coords[px];
    let mut best = (px, f64::INFINITY);
    for _ in 0..t_size {
        let t = draw(rng);
        let d2 = squared_distance(origin, &task_coords[t]);
        if d2 < best.1 {
            best = (t, d2);
        }
    }
    Candidate {
        genome: child,
        task: best.0,
    }
}

impl<M: Meta> Strategy<M> for Mtme<M> {
    const NAME: &'static str = "mtme";

    fn base_mut(&mut self) -> &mut Base<M> {
        &mut self.base
    }

    fn next_batch(&mut self) -> Vec<Candidate> {
        if self.initialising() {
            self.pending_arm = None;
            self.init_batch()
        } else {
            let arm = self.bandit.select(&mut self.rng);
            self.pending_arm = Some(arm);
            self.variation_batch(self.bandit.arms()[arm])
        }
    }

    /// The bandit's reward: the batch's improvements per evaluation, in percent.
    fn learn(
        &mut self,
        candidates: &[Candidate],
        _: &[Told<'_>],
        report: &mut TellReport,
        _: bool,
    ) -> Result<(), MtmeError> {
        report.t_size = self.pending_arm.take().map(|arm| {
            if !candidates.is_empty() {
                let reward = 100.0 * report.improvements as f64 / candidates.len() as f64;
                self.bandit.update(arm, reward);
            }
            let size = self.bandit.arms()[arm];
            self.t_size_history.push(size);
            size
        });
        Ok(())
    }
}

impl<M: Meta> Optimizer<M> for Mtme<M> {
    crate::optimizer::base_methods!();
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
