//! Random-search baseline: uniform genome, uniform task, keep the best per task.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::optimizer::{Base, Optimizer, TellReport};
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
        let base = Base::new(genome_dim, n_tasks)?;
        if config.batch_size == 0 {
            return Err(MtmeError::InvalidConfig(
                "batch size must be positive".into(),
            ));
        }
        Ok(Self {
            base,
            config,
            rng: rng_from_seed(seed),
        })
    }
}

impl<M: Meta> Optimizer<M> for RandomSearch<M> {
    fn name(&self) -> &'static str {
        "random"
    }

    fn ask(&mut self) -> Vec<Candidate> {
        if !self.base.pending.is_active() {
            let n_tasks = self.base.archive.n_tasks();
            self.base.pending.candidates = (0..self.config.batch_size)
                .map(|_| {
                    let genome = uniform_genome(&mut self.rng, self.base.genome_dim);
                    Candidate {
                        genome,
                        task: index(&mut self.rng, n_tasks),
                    }
                })
                .collect();
        }
        self.base.pending.candidates.clone()
    }

    fn tell(
        &mut self,
        candidates: Vec<Candidate>,
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        Ok(self.base.tell(&candidates, results)?.1)
    }

    crate::optimizer::base_methods!();
}
