//! Run-time choice of the algorithm: a serialisable configuration and a type-erased
//! optimiser (what `wsm campaign` and the Python bindings store in checkpoints).

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::cma_all::CmaAll;
use crate::cma_single::{CmaSingle, CmaSingleConfig};
use crate::cmaes::CmaConfig;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::mtme::{Mtme, MtmeConfig};
use crate::optimizer::{Optimizer, TellReport};
use crate::random_search::{RandomSearch, RandomSearchConfig};

/// Which algorithm to run, with its parameters. Serialised internally tagged, e.g.
/// `{"algorithm": "mtme", "batch_size": 100}` or, in TOML, `algorithm = "cma-single"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "algorithm", rename_all = "kebab-case")]
pub enum AlgorithmConfig {
    /// Multi-Task MAP-Elites.
    Mtme(MtmeConfig),
    /// Random search.
    Random(RandomSearchConfig),
    /// One CMA-ES per task.
    CmaSingle(CmaSingleConfig),
    /// One CMA-ES on the mean cost over all tasks.
    CmaAll(CmaConfig),
}

impl Default for AlgorithmConfig {
    fn default() -> Self {
        Self::Mtme(MtmeConfig::default())
    }
}

impl AlgorithmConfig {
    /// Builds the optimiser. `task_coords` has one normalised point per task; `budget` is the
    /// campaign's total number of evaluations (used by CMA-single to split it).
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] as the optimisers' constructors.
    pub fn build<M: Meta>(
        &self,
        genome_dim: usize,
        task_coords: Vec<Vec<f64>>,
        budget: u64,
        seed: u64,
    ) -> Result<AnyOptimizer<M>, MtmeError> {
        let n_tasks = task_coords.len();
        Ok(match self {
            Self::Mtme(c) => {
                AnyOptimizer::Mtme(Mtme::new(c.clone(), genome_dim, task_coords, seed)?)
            }
            Self::Random(c) => {
                AnyOptimizer::Random(RandomSearch::new(c.clone(), genome_dim, n_tasks, seed)?)
            }
            Self::CmaSingle(c) => AnyOptimizer::CmaSingle(CmaSingle::new(
                c.clone(),
                genome_dim,
                n_tasks,
                budget,
                seed,
            )?),
            Self::CmaAll(c) => AnyOptimizer::CmaAll(CmaAll::new(c, genome_dim, n_tasks, seed)?),
        })
    }
}

/// Any of the crate's optimisers (externally tagged in serde, e.g. `{"Mtme": {...}}`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum AnyOptimizer<M> {
    /// Multi-Task MAP-Elites.
    Mtme(Mtme<M>),
    /// Random search.
    Random(RandomSearch<M>),
    /// One CMA-ES per task.
    CmaSingle(CmaSingle<M>),
    /// One CMA-ES on the mean cost.
    CmaAll(CmaAll<M>),
}

macro_rules! dispatch {
    ($self:expr, $o:ident => $e:expr) => {
        match $self {
            AnyOptimizer::Mtme($o) => $e,
            AnyOptimizer::Random($o) => $e,
            AnyOptimizer::CmaSingle($o) => $e,
            AnyOptimizer::CmaAll($o) => $e,
        }
    };
}

impl<M: Meta> Optimizer<M> for AnyOptimizer<M> {
    fn name(&self) -> &'static str {
        dispatch!(self, o => o.name())
    }

    fn genome_dim(&self) -> usize {
        dispatch!(self, o => o.genome_dim())
    }

    fn ask(&mut self) -> Vec<Candidate> {
        dispatch!(self, o => o.ask())
    }

    fn tell(
        &mut self,
        candidates: Vec<Candidate>,
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        dispatch!(self, o => o.tell(candidates, results))
    }

    fn archive(&self) -> &Archive<M> {
        dispatch!(self, o => o.archive())
    }

    fn evaluations(&self) -> u64 {
        dispatch!(self, o => o.evaluations())
    }
}
