//! Random-search baseline: uniform genome, uniform task, keep the best per task.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::emitters::Told;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::optimizer::{Base, Optimizer, Strategy, TellReport};
use crate::sampling::{ChaCha8Rng, index, rng_from_seed, uniform_genome};

/// Parameters of [`RandomSearch`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomSearchConfig {
    /// Candidates per batch (default 100).
    pub batch_size: usize,
}

impl Default for RandomSearchConfig {
    fn default() -> Self {
        Self { batch_size: 100 }
    }
}

/// Random search (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RandomSearch<M> {
    config: RandomSearchConfig,
    #[serde(flatten)]
    base: Base<M>,
    rng: ChaCha8Rng,
}

impl<M: Meta> RandomSearch<M> {
    /// A random search over `[0, 1]^genome_dim` and `n_tasks` tasks.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for a zero dimension, no task or a zero batch size.
    pub fn new(
        config: RandomSearchConfig,
        genome_dim: usize,
        n_tasks: usize,
        seed: u64,
    ) -> Result<Self, MtmeError> {
        let base = Base::with_batches(genome_dim, n_tasks, config.batch_size)?;
        Ok(Self {
            base,
            config,
            rng: rng_from_seed(seed),
        })
    }
}

impl<M: Meta> Strategy<M> for RandomSearch<M> {
    const NAME: &'static str = "random";

    fn base_mut(&mut self) -> &mut Base<M> {
        &mut self.base
    }

    fn next_batch(&mut self) -> Vec<Candidate> {
        let n_tasks = self.base.archive.n_tasks();
        (0..self.config.batch_size)
            .map(|_| Candidate {
                genome: uniform_genome(&mut self.rng, self.base.genome_dim),
                task: index(&mut self.rng, n_tasks),
            })
            .collect()
    }

    fn learn(
        &mut self,
        _: &[Candidate],
        _: &[Told<'_>],
        _: &mut TellReport,
        _: bool,
    ) -> Result<(), MtmeError> {
        Ok(())
    }
}

impl<M: Meta> Optimizer<M> for RandomSearch<M> {
    crate::optimizer::base_methods!();
}
