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
use crate::mtme::check_problem;
use crate::optimizer::{Optimizer, Pending, TellReport, record};
use crate::sampling::{ChaCha8Rng, rng_from_seed};

/// One CMA-ES for all tasks (see the module documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CmaAll<M> {
    genome_dim: usize,
    rng: ChaCha8Rng,
    archive: Archive<M>,
    evaluations: u64,
    es: CmaEs,
    pending: Pending,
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
        check_problem(genome_dim, n_tasks)?;
        Ok(Self {
            genome_dim,
            rng: rng_from_seed(seed),
            archive: Archive::new(n_tasks),
            evaluations: 0,
            es: CmaEs::new(genome_dim, config)?,
            pending: Pending::default(),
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

    fn genome_dim(&self) -> usize {
        self.genome_dim
    }

    fn ask(&mut self) -> Vec<Candidate> {
        if !self.pending.is_active() {
            let n_tasks = self.archive.n_tasks();
            self.pending.candidates = self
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
        self.pending.candidates.clone()
    }

    fn tell(
        &mut self,
        candidates: Vec<Candidate>,
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        self.pending.check(&candidates, results.len())?;
        let costs: Vec<f64> = results
            .iter()
            .map(|r| {
                if r.cost.is_finite() {
                    r.cost
                } else {
                    WORST_COST
                }
            })
            .collect();
        let complete = candidates.len() == self.pending.candidates.len();
        let (improvements, errors) = record(
            &mut self.archive,
            &mut self.evaluations,
            &candidates,
            results,
        );
        if complete {
            let per_genome: Vec<f64> = costs
                .chunks(self.archive.n_tasks())
                .map(|c| mean(c).unwrap_or(WORST_COST))
                .collect();
            self.es.tell(&per_genome)?;
        } else {
            self.es.discard();
        }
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
