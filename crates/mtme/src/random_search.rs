//! Random-search baseline: uniform genome, uniform task, keep the best per task.

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::mtme::check_problem;
use crate::optimizer::{Optimizer, Pending, TellReport, record};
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
    genome_dim: usize,
    rng: ChaCha8Rng,
    archive: Archive<M>,
    evaluations: u64,
    pending: Pending,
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
        check_problem(genome_dim, n_tasks)?;
        if config.batch_size == 0 {
            return Err(MtmeError::InvalidConfig(
                "batch size must be positive".into(),
            ));
        }
        Ok(Self {
            config,
            genome_dim,
            rng: rng_from_seed(seed),
            archive: Archive::new(n_tasks),
            evaluations: 0,
            pending: Pending::default(),
        })
    }
}

impl<M: Meta> Optimizer<M> for RandomSearch<M> {
    fn name(&self) -> &'static str {
        "random"
    }

    fn genome_dim(&self) -> usize {
        self.genome_dim
    }

    fn ask(&mut self) -> Vec<Candidate> {
        if !self.pending.is_active() {
            let n_tasks = self.archive.n_tasks();
            self.pending.candidates = (0..self.config.batch_size)
                .map(|_| {
                    let genome = uniform_genome(&mut self.rng, self.genome_dim);
                    Candidate {
                        genome,
                        task: index(&mut self.rng, n_tasks),
                    }
                })
                .collect();
        }
        self.pending.candidates.clone()
    }

    fn tell(
        &mut self,
        candidates: Vec<Candidate>,
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        self.pending.check(&candidates, results.len())?;
        let (improvements, errors) = record(
            &mut self.archive,
            &mut self.evaluations,
            &candidates,
            results,
        );
        self.pending = Pending::default();
        Ok(TellReport {
            evaluations: candidates.len(),
            improvements,
            errors,
            t_size: None,
        })
    }

    fn inject(
        &mut self,
        candidates: &[Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        crate::optimizer::inject(
            &mut self.archive,
            &mut self.evaluations,
            &self.pending,
            candidates,
            results,
        )
    }

    fn archive(&self) -> &Archive<M> {
        &self.archive
    }

    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}
