//! CMA-all baseline: one [`CmaEs`] on the mean cost over all tasks (one genome for all).
//!
//! A generation of λ genomes becomes a batch of `λ · n_tasks` candidates (genome-major:
//! genome 0 on tasks `0..T`, then genome 1, ...). The CMA-ES ranks genomes by their mean
//! (sanitised) cost over the tasks; the archive still keeps the per-task elites of all these
//! evaluations. A generation told only partly (end of budget) updates the archive but not
//! the CMA-ES.

use serde::{Deserialize, Serialize};

use crate::archive::{Archive, mean};
use crate::cmaes::{CmaConfig, CmaEs};
use crate::emitters::Told;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta, WORST_COST};
use crate::optimizer::{Base, Optimizer, Strategy, TellReport};
use crate::sampling::{ChaCha8Rng, rng_from_seed};

/// One CMA-ES for all tasks (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CmaAll<M> {
    #[serde(flatten)]
    base: Base<M>,
    rng: ChaCha8Rng,
    es: CmaEs,
}

impl<M: Meta> CmaAll<M> {
    /// A CMA-ES in dimension `genome_dim` on the mean cost over `n_tasks` tasks.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] for a zero dimension, no task or an invalid CMA-ES
    /// configuration.
    pub fn new(
        config: &CmaConfig,
        genome_dim: usize,
        n_tasks: usize,
        seed: u64,
    ) -> Result<Self, MtmeError> {
        let base = Base::new(genome_dim, n_tasks)?;
        Ok(Self {
            base,
            rng: rng_from_seed(seed),
            es: CmaEs::new(genome_dim, config)?,
        })
    }

    /// The CMA-ES.
    pub fn cma(&self) -> &CmaEs {
        &self.es
    }
}

impl<M: Meta> Strategy<M> for CmaAll<M> {
    const NAME: &'static str = "cma-all";

    fn base_mut(&mut self) -> &mut Base<M> {
        &mut self.base
    }

    fn next_batch(&mut self) -> Vec<Candidate> {
        let n_tasks = self.base.archive.n_tasks();
        self.es
            .ask(&mut self.rng)
            .into_iter()
            .flat_map(|genome| {
                (0..n_tasks).map(move |task| Candidate {
                    genome: genome.clone(),
                    task,
                })
            })
            .collect()
    }

    /// One CMA-ES generation per whole batch: a genome's cost is its mean over the tasks.
    fn learn(
        &mut self,
        _: &[Candidate],
        told: &[Told<'_>],
        _: &mut TellReport,
        complete: bool,
    ) -> Result<(), MtmeError> {
        if !complete {
            self.es.discard();
            return Ok(());
        }
        let costs: Vec<f64> = told.iter().map(|t| t.cost).collect();
        let per_genome: Vec<f64> = costs
            .chunks(self.base.archive.n_tasks())
            .map(|c| mean(c).unwrap_or(WORST_COST))
            .collect();
        self.es.tell(&per_genome)
    }
}

impl<M: Meta> Optimizer<M> for CmaAll<M> {
    crate::optimizer::base_methods!();
}
