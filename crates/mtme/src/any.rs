//! Run-time choice of the algorithm: a serialisable configuration and a type-erased
//! optimiser (what `wsm campaign` and the Python bindings store in checkpoints).

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::cma_all::CmaAll;
use crate::cma_restarts::{CmaRestarts, CmaRestartsConfig};
use crate::cma_single::{CmaSingle, CmaSingleConfig};
use crate::cmaes::CmaConfig;
use crate::error::MtmeError;
use crate::eval::{Candidate, Evaluation, Meta};
use crate::mt_cma_me::{MtCmaMe, MtCmaMeConfig};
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
    /// Multi-task CMA-ME: CMA-ES emitters per task, transfers, MTME variation, random.
    MtCmaMe(MtCmaMeConfig),
    /// Random search.
    Random(RandomSearchConfig),
    /// One CMA-ES per task.
    CmaSingle(CmaSingleConfig),
    /// One CMA-ES on the mean cost over all tasks.
    CmaAll(CmaConfig),
    /// Per task: Latin-hypercube starts, CMA-ES runs, IPOP restarts.
    CmaRestarts(CmaRestartsConfig),
}

impl Default for AlgorithmConfig {
    fn default() -> Self {
        Self::Mtme(MtmeConfig::default())
    }
}

/// The name of every algorithm, as [`AlgorithmConfig`] spells it in `algorithm = "…"`.
pub const ALGORITHM_NAMES: [&str; 6] = [
    "mt-cma-me",
    "mtme",
    "random",
    "cma-single",
    "cma-all",
    "cma-restarts",
];

impl AlgorithmConfig {
    /// The configuration of algorithm `name` with its default settings.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] naming the known algorithms.
    pub fn named(name: &str) -> Result<Self, MtmeError> {
        let unknown = || {
            MtmeError::InvalidConfig(format!(
                "unknown algorithm `{name}`; known: {}",
                ALGORITHM_NAMES.join(", ")
            ))
        };
        if !ALGORITHM_NAMES.contains(&name) {
            return Err(unknown());
        }
        serde_json::from_value(serde_json::json!({ "algorithm": name })).map_err(|_| unknown())
    }

    /// The algorithm's name (one of [`ALGORITHM_NAMES`]).
    pub fn name(&self) -> &'static str {
        match self {
            Self::MtCmaMe(_) => "mt-cma-me",
            Self::Mtme(_) => "mtme",
            Self::Random(_) => "random",
            Self::CmaSingle(_) => "cma-single",
            Self::CmaAll(_) => "cma-all",
            Self::CmaRestarts(_) => "cma-restarts",
        }
    }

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
            Self::MtCmaMe(c) => {
                AnyOptimizer::MtCmaMe(MtCmaMe::new(c.clone(), genome_dim, task_coords, seed)?)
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
            Self::CmaRestarts(c) => AnyOptimizer::CmaRestarts(CmaRestarts::new(
                c.clone(),
                genome_dim,
                n_tasks,
                budget,
                seed,
            )?),
        })
    }
}

/// Any of the crate's optimisers (externally tagged in serde, e.g. `{"Mtme": {...}}`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum AnyOptimizer<M> {
    /// Multi-Task MAP-Elites.
    Mtme(Mtme<M>),
    /// Multi-task CMA-ME.
    MtCmaMe(MtCmaMe<M>),
    /// Random search.
    Random(RandomSearch<M>),
    /// One CMA-ES per task.
    CmaSingle(CmaSingle<M>),
    /// One CMA-ES on the mean cost.
    CmaAll(CmaAll<M>),
    /// Per-task CMA-ES with restarts.
    CmaRestarts(CmaRestarts<M>),
}

macro_rules! dispatch {
    ($self:expr, $o:ident => $e:expr) => {
        match $self {
            AnyOptimizer::Mtme($o) => $e,
            AnyOptimizer::MtCmaMe($o) => $e,
            AnyOptimizer::Random($o) => $e,
            AnyOptimizer::CmaSingle($o) => $e,
            AnyOptimizer::CmaAll($o) => $e,
            AnyOptimizer::CmaRestarts($o) => $e,
        }
    };
}

impl<M: Meta> Optimizer<M> for AnyOptimizer<M> {
    fn name(&self) -> &'static str {
        dispatch!(self, o => o.name())
    }

    fn splits_budget(&self) -> bool {
        dispatch!(self, o => o.splits_budget())
    }

    fn exclude_tasks(&mut self, excluded: &[bool]) -> bool {
        dispatch!(self, o => o.exclude_tasks(excluded))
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

    fn inject(
        &mut self,
        candidates: &[Candidate],
        results: Vec<Evaluation<M>>,
    ) -> Result<TellReport, MtmeError> {
        dispatch!(self, o => o.inject(candidates, results))
    }

    fn archive(&self) -> &Archive<M> {
        dispatch!(self, o => o.archive())
    }

    fn evaluations(&self) -> u64 {
        dispatch!(self, o => o.evaluations())
    }
}
