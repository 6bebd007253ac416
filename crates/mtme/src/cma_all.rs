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
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta, WORST_COST};
use crate::optimizer::{Base, Optimizer, TellReport};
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

impl<M: Meta> Optimizer<M> for CmaAll<M> {
    fn name(&self) -> &'static str {
        "cma-all"
    }

    fn ask(&mut self) -> Vec<Candidate> {
        if !self.base.pending.is_active() {
            let n_tasks = self.base.archive.n_tasks();
            self.base.pending.candidates = self
                .es
                .ask(&mut self.rng)
                .into_iter()
                .flat_map(|genome| {
                    (0..n_tasks).map(move |task| Candidate {
                        genome: genome.clone(),
                        task,
                    })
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
        let complete = candidates.len() == self.base.pending.candidates.len();
        let (told, report) = self.base.tell(&candidates, results)?;
        if complete {
            let costs: Vec<f64> = told.iter().map(|t| t.cost).collect();
            let per_genome: Vec<f64> = costs
                .chunks(self.base.archive.n_tasks())
                .map(|c| mean(c).unwrap_or(WORST_COST))
                .collect();
            self.es.tell(&per_genome)?;
        } else {
            self.es.discard();
        }
        Ok(report)
    }

    crate::optimizer::base_methods!();
}
