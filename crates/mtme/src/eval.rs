//! The evaluator interface: what an optimiser needs to know about a problem.
//!
//! The crate knows nothing of humans: a *task* is an index in `0..n_tasks` (for `wsm`, a
//! morphology) with normalised coordinates in `[0, 1]^k` (used for task distances), a
//! *genome* is a point of `[0, 1]^d` (the behaviour parameters), and an evaluation returns
//! a cost to minimise, a feasibility flag and problem-specific metadata.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The cost recorded for failed evaluations (panic, NaN, ±∞): the largest finite `f64`.
///
/// It is finite so that archives and checkpoints stay valid JSON (serde_json writes
/// non-finite floats as `null`).
pub const WORST_COST: f64 = f64::MAX;

/// Bounds required of evaluation metadata: cloneable, thread-safe, serde round-trippable,
/// with a `Default` used as the metadata of evaluations that panicked.
///
/// Blanket-implemented; `()` and `serde_json::Value` qualify.
pub trait Meta: Clone + Send + Sync + Serialize + DeserializeOwned + Default + 'static {}
impl<T: Clone + Send + Sync + Serialize + DeserializeOwned + Default + 'static> Meta for T {}

/// One genome proposed for one task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// The genome, in `[0, 1]^d`.
    pub genome: Vec<f64>,
    /// The task index, in `0..n_tasks`.
    pub task: usize,
}

/// The result of evaluating one [`Candidate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation<M> {
    /// Cost to minimise. Non-finite values are replaced by [`WORST_COST`] when recorded.
    pub cost: f64,
    /// Whether the task's performance constraint (`C_perf` in `wsm`) is met.
    pub feasible: bool,
    /// Problem-specific data kept with the elite (e.g. `f_perf`, `f_ergo`).
    pub meta: M,
    /// A secondary cost, compared only between evaluations of equal `cost` (lower is
    /// better; default 0). It orders the evaluations of a plateau of the cost: for `wsm`,
    /// every early termination costs the same p1, and the secondary cost (minus the
    /// simulated time) prefers the behaviour that kept going longest.
    #[serde(default)]
    pub secondary: f64,
    /// Why the evaluation failed (panic message, non-finite cost); `None` when it did not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

impl<M> Evaluation<M> {
    /// A successful evaluation.
    pub fn new(cost: f64, feasible: bool, meta: M) -> Self {
        Self {
            cost,
            feasible,
            meta,
            secondary: 0.0,
            error: None,
        }
    }

    /// The same evaluation with secondary cost `secondary` (non-finite values become 0).
    #[must_use]
    pub fn with_secondary(mut self, secondary: f64) -> Self {
        self.secondary = if secondary.is_finite() {
            secondary
        } else {
            0.0
        };
        self
    }

    /// Whether this evaluation is strictly better than one of cost `cost` and secondary
    /// cost `secondary`: a lower cost, or the same cost and a lower secondary cost.
    pub fn beats(&self, cost: f64, secondary: f64) -> bool {
        self.cost < cost || (self.cost == cost && self.secondary < secondary)
    }

    /// A failed evaluation: worst cost, infeasible, default metadata, with a reason.
    pub fn failed(reason: impl Into<String>) -> Self
    where
        M: Default,
    {
        Self {
            cost: WORST_COST,
            feasible: false,
            meta: M::default(),
            secondary: 0.0,
            error: Some(reason.into()),
        }
    }

    /// The same evaluation with a non-finite cost replaced by [`WORST_COST`] (then infeasible,
    /// with an error reason). Finite costs are left untouched.
    #[must_use]
    pub fn sanitized(mut self) -> Self {
        if !self.cost.is_finite() {
            if self.error.is_none() {
                self.error = Some(format!("non-finite cost ({})", self.cost));
            }
            self.cost = WORST_COST;
            self.feasible = false;
        }
        self
    }

    /// Whether the evaluation failed (panicked or returned a non-finite cost).
    pub fn is_error(&self) -> bool {
        self.error.is_some() || !self.cost.is_finite()
    }
}

/// A multi-task problem: evaluates a genome on a task. Must be `Sync` because batches are
/// evaluated in parallel; `evaluate` must be a pure function of `(genome, task)` for campaigns
/// to be reproducible.
pub trait Evaluator: Sync {
    /// Metadata attached to every evaluation.
    type Meta: Meta;

    /// Dimension `d` of the genome (genomes live in `[0, 1]^d`).
    fn genome_dim(&self) -> usize;

    /// Number of tasks.
    fn n_tasks(&self) -> usize;

    /// Normalised coordinates of a task, a point of `[0, 1]^k` (same `k` for every task);
    /// task distances are Euclidean distances between these points.
    fn task_coords(&self, task: usize) -> Vec<f64>;

    /// Evaluates `genome` on `task`. May panic or return a non-finite cost: the campaign
    /// driver records either as [`WORST_COST`].
    fn evaluate(&self, genome: &[f64], task: usize) -> Evaluation<Self::Meta>;

    /// All task coordinates, in task order.
    fn all_task_coords(&self) -> Vec<Vec<f64>> {
        (0..self.n_tasks()).map(|t| self.task_coords(t)).collect()
    }
}

/// Evaluates a candidate, turning a panic into a failed [`Evaluation`] and a non-finite
/// cost into [`WORST_COST`]. The panic message is kept in [`Evaluation::error`] as
/// `"panic: <message>"`. (The default panic hook still prints the panic to stderr.)
pub fn evaluate_safely<E: Evaluator + ?Sized>(
    evaluator: &E,
    candidate: &Candidate,
) -> Evaluation<E::Meta> {
    let run =
        std::panic::AssertUnwindSafe(|| evaluator.evaluate(&candidate.genome, candidate.task));
    match std::panic::catch_unwind(run) {
        Ok(evaluation) => evaluation.sanitized(),
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic payload".to_owned());
            Evaluation::failed(format!("panic: {message}"))
        }
    }
}
