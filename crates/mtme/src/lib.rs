//! Behaviour adaptation for `wsm`: Multi-Task MAP-Elites and its baselines, on any
//! multi-task problem.
//!
//! The crate knows nothing of humans. A problem is an [`Evaluator`]: genomes in `[0, 1]^d`,
//! tasks `0..n_tasks` with normalised coordinates, an evaluation returning a cost to
//! minimise, a feasibility flag and metadata. Optimisers share the ask/tell [`Optimizer`]
//! trait and keep an [`Archive`] of one elite per task:
//!
//! * [`Mtme`] — Multi-Task MAP-Elites (Mouret & Maguire, GECCO 2020);
//! * [`MtCmaMe`] — a scheduler of [`emitters`]: per-task CMA-ES improvement emitters,
//!   transfers between neighbouring tasks, MTME's variation and random exploration;
//! * [`RandomSearch`] — random genome, random task;
//! * [`CmaSingle`] — one [`CmaEs`] per task, budget split evenly;
//! * [`CmaRestarts`] — per task, a Latin hypercube of starts, CMA-ES runs from the best
//!   starts and IPOP restarts (the intensive search of reference verdicts);
//! * [`CmaAll`] — one [`CmaEs`] on the mean cost over all tasks.
//!
//! [`run_campaign`] drives an optimiser for a budget of evaluations, evaluating batches in
//! parallel (results independent of the thread count), logging per batch and writing atomic
//! checkpoints from which [`resume`] continues exactly. [`problems`] holds synthetic test
//! problems (the multi-task planar arm, a multi-task sphere).
//!
//! ```
//! use std::ops::ControlFlow;
//! use mtme::problems::PlanarArm;
//! use mtme::{AlgorithmConfig, CampaignOptions, Evaluator, Optimizer, run_campaign};
//!
//! let arm = PlanarArm::default(); // 100 morphologies, 10 joints
//! let config = AlgorithmConfig::default(); // MTME with the paper's parameters
//! let optimizer = config.build(arm.genome_dim(), arm.all_task_coords(), 2_000, 42)?;
//! let options = CampaignOptions { threads: 2, ..CampaignOptions::default() };
//! let state = run_campaign(optimizer, &arm, 2_000, &options, |row: &mtme::LogRow| {
//!     // row.evaluations, row.stats.fail_rate, row.t_size, ...
//!     ControlFlow::Continue(())
//! })?;
//! assert_eq!(state.optimizer.evaluations(), 2_000);
//! let archive = state.optimizer.archive();
//! println!("fail rate {}, mean cost {:?}", archive.fail_rate(), archive.mean_cost());
//! # Ok::<(), mtme::MtmeError>(())
//! ```
//!
//! Driving an optimiser by hand (what a Python binding does):
//!
//! ```
//! use mtme::problems::MultiSphere;
//! use mtme::{Evaluator, Mtme, MtmeConfig, Optimizer};
//!
//! let problem = MultiSphere::new(4, [5, 5], 1e-3);
//! let mut mtme = Mtme::new(MtmeConfig::default(), 4, problem.all_task_coords(), 7)?;
//! for _ in 0..10 {
//!     let batch = mtme.ask();
//!     let results = batch.iter().map(|c| problem.evaluate(&c.genome, c.task)).collect();
//!     let report = mtme.tell(batch, results)?;
//!     let _ = (report.improvements, report.t_size);
//! }
//! let checkpoint = serde_json::to_string(&mtme).unwrap(); // generator included
//! let mut restored: Mtme<()> = serde_json::from_str(&checkpoint).unwrap();
//! assert_eq!(restored.ask(), mtme.ask());
//! # Ok::<(), mtme::MtmeError>(())
//! ```

pub mod any;
pub mod archive;
pub mod atomic;
pub mod bandit;
pub mod campaign;
pub mod checkpoint;
pub mod cma_all;
pub mod cma_restarts;
pub mod cma_single;
pub mod cmaes;
pub mod emitters;
pub mod error;
pub mod eval;
pub mod mt_cma_me;
pub mod mtme;
pub mod optimizer;
pub mod problems;
pub mod random_search;
pub mod sampling;
pub mod stepwise;

pub use any::{ALGORITHM_NAMES, AlgorithmConfig, AnyOptimizer};
pub use archive::{Archive, ArchiveStats, Elite};
pub use bandit::Ucb1;
pub use campaign::{
    BatchReport, CampaignBatch, CampaignObserver, CampaignOptions, CampaignState, LogRow,
    SEED_BATCH, continue_campaign, load_checkpoint, resume, run_campaign,
};
pub use cma_all::CmaAll;
pub use cma_restarts::{CmaRestarts, CmaRestartsConfig};
pub use cma_single::{CmaSingle, CmaSingleConfig};
pub use cmaes::{CmaConfig, CmaEs};
pub use error::MtmeError;
pub use eval::{Candidate, Evaluation, Evaluator, Meta, WORST_COST, evaluate_safely};
pub use mt_cma_me::{MtCmaMe, MtCmaMeConfig};
pub use mtme::{Mtme, MtmeConfig};
pub use optimizer::{Optimizer, TellReport};
pub use random_search::{RandomSearch, RandomSearchConfig};
pub use stepwise::{CampaignDriver, evaluate_locally};
