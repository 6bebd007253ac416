//! MT-CMA-ME: a multi-task archive filled by a scheduler of emitters (CMA-ES improvement
//! emitters per task, transfers between neighbouring tasks, MTME's iso+line variation and
//! space-filling random exploration).
//!
//! Why: Multi-Task MAP-Elites varies elites with a fixed small isotropic step (σ_iso =
//! 0.01) and line steps between parents; when the archive is filled by near-copies of one
//! early genome, the line steps vanish and the search crawls. A CMA-ES adapts its step
//! size and covariance to the task it improves; transfers carry a behaviour that works for
//! one task to its neighbours at the price of one evaluation; a random share keeps the
//! exploration alive. The scheduler follows pyribs (archive, emitters, scheduler are
//! separate pieces); the CMA emitters follow CMA-ME (Fontaine et al., GECCO 2020), run per
//! task as in CMA-MAE's multi-task uses.
//!
//! **A batch** (the first is `initial_random` random genomes when the archive starts
//! empty): each CMA emitter adds one generation on its home task, the transfer emitter up
//! to `transfer_share · batch_size` candidates, the iso+line emitter `iso_line_share ·
//! batch_size`, and the random emitter fills the batch up to `batch_size` (making up for
//! transfers that found nothing to transfer). Emitters ask in this order, all from the one
//! seeded generator; results enter the archive in batch order, then each emitter is told
//! its own slice.
//!
//! **Where the budget goes**: every emitter draws its tasks from one pool per batch
//! ([`crate::emitters::task_pool`]): never a task the campaign excluded
//! ([`Optimizer::exclude_tasks`], e.g. a worker proven unable by the statics), and, with
//! `focus_open` (the default), only the tasks without a feasible elite while any is left.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::emitters::{
    AnyEmitter, CmaEmitter, CmaEmitterConfig, Context, Emitter, IsoLineEmitter, RandomEmitter,
    Told, TransferEmitter, neighbour_lists, task_pool,
};
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::optimizer::{Base, Optimizer, Strategy, TellReport};
use crate::sampling::{ChaCha8Rng, rng_from_seed};

/// Parameters of [`MtCmaMe`]; every default is documented on its field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MtCmaMeConfig {
    /// Candidates per batch (default 100).
    pub batch_size: usize,
    /// Random genomes (a Latin hypercube on uniform tasks) of the first batch when the
    /// archive starts empty (default 100).
    pub initial_random: usize,
    /// Number of CMA emitters (default 6: 60 candidates per batch with λ = 10).
    pub cma_emitters: usize,
    /// Settings of every CMA emitter.
    pub cma: CmaEmitterConfig,
    /// Share of a batch for transfers of elites to neighbouring tasks (default 0.2).
    pub transfer_share: f64,
    /// How many nearest tasks a transfer may come from (default 8).
    pub transfer_neighbours: usize,
    /// Share of a batch for MTME's iso+line variation (default 0.1).
    pub iso_line_share: f64,
    /// σ_iso of the iso+line variation (default 0.01, the paper's).
    pub sigma_iso: f64,
    /// σ_line of the iso+line variation (default 0.2, the paper's).
    pub sigma_line: f64,
    /// Tournament sizes of the iso+line variation's bandit (default {1, 10, 50, 100, 500}).
    pub tournament_sizes: Vec<usize>,
    /// Whether the emitters draw their tasks from the *open* ones (no feasible elite, not
    /// excluded) while any is open (default true): the budget goes where the verdict can
    /// still change; once every task not excluded has a feasible elite, they draw from all
    /// of those ([`crate::emitters::task_pool`]).
    pub focus_open: bool,
}

impl Default for MtCmaMeConfig {
    fn default() -> Self {
        MtCmaMeConfig {
            batch_size: 100,
            initial_random: 100,
            cma_emitters: 6,
            cma: CmaEmitterConfig::default(),
            transfer_share: 0.2,
            transfer_neighbours: 8,
            iso_line_share: 0.1,
            sigma_iso: 0.01,
            sigma_line: 0.2,
            tournament_sizes: vec![1, 10, 50, 100, 500],
            focus_open: true,
        }
    }
}

/// The part of a pending batch that one emitter proposed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Slice {
    emitter: usize,
    start: usize,
    len: usize,
}

/// The MT-CMA-ME optimiser (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MtCmaMe<M> {
    config: MtCmaMeConfig,
    #[serde(flatten)]
    base: Base<M>,
    task_coords: Vec<Vec<f64>>,
    neighbours: Vec<Vec<usize>>,
    rng: ChaCha8Rng,
    /// CMA emitters, then transfer, iso+line and random (fixed order: the draw order).
    emitters: Vec<AnyEmitter>,
    slices: Vec<Slice>,
    /// Tasks on which no candidate is proposed ([`Optimizer::exclude_tasks`]; empty:
    /// none).
    #[serde(default)]
    excluded: Vec<bool>,
}

impl<M: Meta> MtCmaMe<M> {
    /// A new optimiser for genomes in `[0, 1]^genome_dim` and tasks at `task_coords`.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for no task, a zero dimension or batch size, shares
    /// outside [0, 1] or summing above 1, or a CMA population below 2.
    pub fn new(
        config: MtCmaMeConfig,
        genome_dim: usize,
        task_coords: Vec<Vec<f64>>,
        seed: u64,
    ) -> Result<Self, MtmeError> {
        let base = Base::new(genome_dim, task_coords.len())?;
        let share_ok = |s: f64| (0.0..=1.0).contains(&s);
        if config.batch_size == 0
            || !share_ok(config.transfer_share)
            || !share_ok(config.iso_line_share)
            || config.transfer_share + config.iso_line_share > 1.0
            || config.cma.population.is_some_and(|p| p < 2)
            || !(config.cma.sigma0 > 0.0 && config.cma.sigma0.is_finite())
        {
            return Err(MtmeError::InvalidConfig(
                "mt-cma-me: batch_size > 0, shares in [0, 1] summing to at most 1, CMA \
                 population >= 2 and sigma0 > 0 are required"
                    .into(),
            ));
        }
        let n_tasks = task_coords.len();
        let mut emitters: Vec<AnyEmitter> = (0..config.cma_emitters)
            .map(|_| AnyEmitter::Cma(Box::new(CmaEmitter::new(config.cma.clone()))))
            .collect();
        emitters.push(AnyEmitter::Transfer(TransferEmitter::new(
            config.transfer_neighbours,
        )));
        emitters.push(AnyEmitter::IsoLine(IsoLineEmitter::new(
            config.sigma_iso,
            config.sigma_line,
            &config.tournament_sizes,
            n_tasks,
        )));
        emitters.push(AnyEmitter::Random(RandomEmitter::default()));
        Ok(MtCmaMe {
            base,
            neighbours: neighbour_lists(&task_coords),
            config,
            task_coords,
            rng: rng_from_seed(seed),
            emitters,
            slices: Vec::new(),
            excluded: Vec::new(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &MtCmaMeConfig {
        &self.config
    }

    /// The emitters, in their draw order.
    pub fn emitters(&self) -> &[AnyEmitter] {
        &self.emitters
    }

    /// Candidates per batch of the transfer and of the iso+line emitter.
    fn shares(&self) -> (usize, usize) {
        let b = self.config.batch_size as f64;
        (
            (self.config.transfer_share * b).round() as usize,
            (self.config.iso_line_share * b).round() as usize,
        )
    }

    /// Runs `f` on the emitters, the [`Context`] they see now (the archive, the task
    /// geometry, the home tasks of the CMA emitters as `busy`, and the task `pool`) and the
    /// generator.
    fn with_context<R>(
        &mut self,
        pool: &[usize],
        f: impl FnOnce(&mut [AnyEmitter], &Context<'_, M>, &mut ChaCha8Rng) -> R,
    ) -> R {
        let busy: Vec<usize> = self.emitters.iter().filter_map(AnyEmitter::home).collect();
        let ctx = Context {
            archive: &self.base.archive,
            task_coords: &self.task_coords,
            neighbours: &self.neighbours,
            genome_dim: self.base.genome_dim,
            busy: &busy,
            pool,
        };
        f(&mut self.emitters, &ctx, &mut self.rng)
    }

    /// The next batch and who proposed which part of it.
    fn compose(&mut self) -> (Vec<Candidate>, Vec<Slice>) {
        let initial = self.base.archive.filled() == 0;
        let (transfer, iso_line) = self.shares();
        let n_emitters = self.emitters.len();
        let mut batch: Vec<Candidate> = Vec::new();
        let mut slices = Vec::new();
        let pool = task_pool(&self.base.archive, &self.excluded, self.config.focus_open);
        for i in 0..n_emitters {
            let n = match (&self.emitters[i], initial) {
                (AnyEmitter::Random(_), true) => self.config.initial_random.max(1),
                (_, true) => continue,
                (AnyEmitter::Cma(_), false) => 0, // one whole generation
                (AnyEmitter::Transfer(_), false) => transfer,
                (AnyEmitter::IsoLine(_), false) => iso_line,
                // The random emitter fills the batch, making up for any shortfall.
                (AnyEmitter::Random(_), false) => {
                    self.config.batch_size.saturating_sub(batch.len())
                }
            };
            if n == 0 && !matches!(self.emitters[i], AnyEmitter::Cma(_)) {
                continue;
            }
            let proposed =
                self.with_context(&pool, |emitters, ctx, rng| emitters[i].ask(ctx, n, rng));
            slices.push(Slice {
                emitter: i,
                start: batch.len(),
                len: proposed.len(),
            });
            batch.extend(proposed);
        }
        (batch, slices)
    }
}

impl<M: Meta> Strategy<M> for MtCmaMe<M> {
    const NAME: &'static str = "mt-cma-me";

    fn base_mut(&mut self) -> &mut Base<M> {
        &mut self.base
    }

    fn next_batch(&mut self) -> Vec<Candidate> {
        let (batch, slices) = self.compose();
        self.slices = slices;
        batch
    }

    fn learn(
        &mut self,
        _: &[Candidate],
        told: &[Told<'_>],
        _: &mut TellReport,
        _: bool,
    ) -> Result<(), MtmeError> {
        let pool = task_pool(&self.base.archive, &self.excluded, self.config.focus_open);
        let slices = std::mem::take(&mut self.slices);
        self.with_context(&pool, |emitters, ctx, rng| {
            for s in slices {
                let start = s.start.min(told.len());
                let end = (s.start + s.len).min(told.len());
                emitters[s.emitter].tell(ctx, &told[start..end], rng);
            }
        });
        Ok(())
    }
}

impl<M: Meta> Optimizer<M> for MtCmaMe<M> {
    fn exclude_tasks(&mut self, excluded: &[bool]) -> bool {
        self.excluded = excluded.to_vec();
        true
    }

    crate::optimizer::base_methods!();
}
