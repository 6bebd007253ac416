//! The archive: one elite per task, replaced only on strict improvement.

use serde::{Deserialize, Serialize};

use crate::eval::Evaluation;

/// The best solution found so far for one task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Elite<M> {
    /// The genome, in `[0, 1]^d`.
    pub genome: Vec<f64>,
    /// Its cost (finite; failures are recorded as [`crate::WORST_COST`]).
    pub cost: f64,
    /// Whether it meets the task's performance constraint.
    pub feasible: bool,
    /// Problem-specific metadata of the evaluation.
    pub meta: M,
    /// Its secondary cost (see [`Evaluation::secondary`]).
    #[serde(default)]
    pub secondary: f64,
    /// Failure reason when the evaluation failed (see [`Evaluation::error`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// 1-based index of the evaluation (in the campaign) that produced it.
    pub found_at: u64,
    /// 1-based index of the evaluation since which this slot's elites have all been
    /// feasible (the task has met its constraint since then); `None` while the elite is
    /// infeasible, and in archives written before this field existed. An infeasible elite
    /// replacing a feasible one resets it (impossible when every infeasible cost exceeds
    /// every feasible one, as with f_suit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feasible_since: Option<u64>,
}

/// Summary statistics of an archive, as logged per batch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArchiveStats {
    /// Number of tasks that have an elite.
    pub filled: usize,
    /// `filled / n_tasks`.
    pub fill_ratio: f64,
    /// Fraction of tasks whose elite is missing or not feasible.
    pub fail_rate: f64,
    /// Mean elite cost (over filled tasks), `None` when empty.
    pub mean_cost: Option<f64>,
    /// Median elite cost.
    pub median_cost: Option<f64>,
    /// 5th percentile of elite costs (linear interpolation, as numpy).
    pub p5_cost: Option<f64>,
    /// 95th percentile of elite costs.
    pub p95_cost: Option<f64>,
}

/// One elite slot per task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Archive<M> {
    elites: Vec<Option<Elite<M>>>,
}

impl<M: Clone> Archive<M> {
    /// An empty archive for `n_tasks` tasks.
    pub fn new(n_tasks: usize) -> Self {
        Self {
            elites: vec![None; n_tasks],
        }
    }

    /// Offers an evaluation of `genome` on `task`; it becomes the elite if the task is empty
    /// or it is *strictly* better than the current elite ([`Evaluation::beats`]: a lower
    /// sanitised cost, or an equal cost and a lower secondary cost). Returns whether the
    /// archive changed. `found_at` is the 1-based evaluation index.
    ///
    /// # Panics
    /// If `task >= n_tasks`.
    pub fn insert(
        &mut self,
        task: usize,
        genome: &[f64],
        evaluation: Evaluation<M>,
        found_at: u64,
    ) -> bool {
        let evaluation = evaluation.sanitized();
        let slot = &mut self.elites[task];
        if let Some(elite) = slot
            && !evaluation.beats(elite.cost, elite.secondary)
        {
            return false;
        }
        let feasible_since = match slot {
            Some(elite) if elite.feasible && evaluation.feasible => elite.feasible_since,
            _ => evaluation.feasible.then_some(found_at),
        };
        *slot = Some(Elite {
            genome: genome.to_vec(),
            cost: evaluation.cost,
            feasible: evaluation.feasible,
            meta: evaluation.meta,
            secondary: evaluation.secondary,
            error: evaluation.error,
            found_at,
            feasible_since,
        });
        true
    }
}

impl<M> Archive<M> {
    /// Number of tasks.
    pub fn n_tasks(&self) -> usize {
        self.elites.len()
    }

    /// The elite of `task`, if any.
    pub fn get(&self, task: usize) -> Option<&Elite<M>> {
        self.elites.get(task).and_then(Option::as_ref)
    }

    /// All slots, in task order.
    pub fn elites(&self) -> &[Option<Elite<M>>] {
        &self.elites
    }

    /// Indices of the tasks that have an elite, increasing.
    pub fn filled_tasks(&self) -> Vec<usize> {
        (0..self.elites.len())
            .filter(|&t| self.elites[t].is_some())
            .collect()
    }

    /// Number of tasks that have an elite.
    pub fn filled(&self) -> usize {
        self.elites.iter().filter(|e| e.is_some()).count()
    }

    /// `filled / n_tasks` (0 for an archive without tasks).
    pub fn fill_ratio(&self) -> f64 {
        ratio(self.filled(), self.n_tasks())
    }

    /// Fraction of tasks whose elite is missing or not feasible (1 for an empty archive).
    pub fn fail_rate(&self) -> f64 {
        let failed = self
            .elites
            .iter()
            .filter(|e| !e.as_ref().is_some_and(|e| e.feasible))
            .count();
        if self.elites.is_empty() {
            1.0
        } else {
            ratio(failed, self.n_tasks())
        }
    }

    /// Costs of the elites, in task order.
    pub fn costs(&self) -> Vec<f64> {
        self.elites.iter().flatten().map(|e| e.cost).collect()
    }

    /// Mean elite cost (running mean, so it stays finite even with [`crate::WORST_COST`]).
    pub fn mean_cost(&self) -> Option<f64> {
        mean(&self.costs())
    }

    /// Fill, fail rate and cost statistics.
    pub fn stats(&self) -> ArchiveStats {
        let mut costs = self.costs();
        costs.sort_by(f64::total_cmp);
        ArchiveStats {
            filled: costs.len(),
            fill_ratio: self.fill_ratio(),
            fail_rate: self.fail_rate(),
            mean_cost: mean(&costs),
            median_cost: percentile_sorted(&costs, 50.0),
            p5_cost: percentile_sorted(&costs, 5.0),
            p95_cost: percentile_sorted(&costs, 95.0),
        }
    }
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

/// Running mean (finite whenever the inputs are), `None` for an empty slice.
pub fn mean(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut m = 0.0;
    for (k, &v) in values.iter().enumerate() {
        m += (v - m) / (k + 1) as f64;
    }
    Some(m)
}

/// Percentile `p` (0–100) of sorted values with linear interpolation (numpy's default).
pub fn percentile_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let pos = (p / 100.0).clamp(0.0, 1.0) * (n - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    let (a, b) = (sorted[lo], sorted[hi]);
    let frac = pos - lo as f64;
    if a == b || frac == 0.0 {
        return Some(a);
    }
    let v = a * (1.0 - frac) + b * frac;
    Some(if v.is_finite() { v.clamp(a, b) } else { b })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WORST_COST;

    fn ev(cost: f64, feasible: bool) -> Evaluation<()> {
        Evaluation::new(cost, feasible, ())
    }

    #[test]
    fn strict_improvement_only() {
        let mut a = Archive::new(3);
        assert!(a.insert(0, &[0.1], ev(1.0, false), 1));
        assert!(
            !a.insert(0, &[0.2], ev(1.0, true), 2),
            "equal cost must not replace"
        );
        assert!(!a.insert(0, &[0.3], ev(2.0, true), 3));
        assert!(a.insert(0, &[0.4], ev(0.5, true), 4));
        let e = a.get(0).unwrap();
        assert_eq!(
            (e.genome[0], e.cost, e.feasible, e.found_at),
            (0.4, 0.5, true, 4)
        );
    }

    #[test]
    fn feasible_since_is_the_first_of_an_unbroken_run_of_feasible_elites() {
        let mut a = Archive::new(1);
        a.insert(0, &[0.1], ev(3.0, false), 1);
        assert_eq!(a.get(0).unwrap().feasible_since, None);
        a.insert(0, &[0.2], ev(2.0, true), 5);
        a.insert(0, &[0.3], ev(1.0, true), 9);
        assert_eq!(a.get(0).unwrap().found_at, 9);
        assert_eq!(a.get(0).unwrap().feasible_since, Some(5));
        // An infeasible elite with a lower cost (a cost that does not rank feasibility)
        // breaks the run.
        a.insert(0, &[0.4], ev(0.5, false), 12);
        assert_eq!(a.get(0).unwrap().feasible_since, None);
        a.insert(0, &[0.5], ev(0.2, true), 14);
        assert_eq!(a.get(0).unwrap().feasible_since, Some(14));
    }

    #[test]
    fn fail_rate_counts_missing_and_infeasible() {
        let mut a = Archive::new(4);
        assert_eq!(a.fail_rate(), 1.0);
        a.insert(0, &[0.0], ev(1.0, true), 1);
        a.insert(1, &[0.0], ev(1.0, false), 2);
        assert_eq!(a.filled(), 2);
        assert_eq!(a.fill_ratio(), 0.5);
        assert_eq!(a.fail_rate(), 0.75);
        a.insert(1, &[0.0], ev(0.5, true), 3);
        assert_eq!(a.fail_rate(), 0.5);
    }

    #[test]
    fn nan_and_infinite_costs_are_worst() {
        let mut a = Archive::new(2);
        assert!(
            a.insert(0, &[0.0], ev(f64::NAN, true), 1),
            "an empty slot takes anything"
        );
        let e = a.get(0).unwrap();
        assert_eq!(e.cost, WORST_COST);
        assert!(!e.feasible && e.error.is_some());
        assert!(!a.insert(0, &[0.0], ev(f64::INFINITY, true), 2));
        assert!(!a.insert(0, &[0.0], ev(f64::NAN, true), 3));
        assert!(a.insert(0, &[0.0], ev(1e300, false), 4));
        a.insert(1, &[0.0], ev(f64::NEG_INFINITY, true), 5);
        assert_eq!(
            a.get(1).unwrap().cost,
            WORST_COST,
            "-inf is a failure, not a record"
        );
        let s = a.stats();
        assert!(s.mean_cost.unwrap().is_finite());
        assert!(serde_json::to_string(&a).is_ok());
    }

    #[test]
    fn stats_match_numpy() {
        let mut a = Archive::new(5);
        for (t, c) in [3.0, 1.0, 4.0, 1.5, 9.0].into_iter().enumerate() {
            a.insert(t, &[], ev(c, true), t as u64 + 1);
        }
        let s = a.stats();
        assert_eq!(s.median_cost, Some(3.0));
        assert!((s.mean_cost.unwrap() - 3.7).abs() < 1e-12);
        assert!((s.p5_cost.unwrap() - 1.1).abs() < 1e-12); // numpy.percentile(.., 5)
        assert!((s.p95_cost.unwrap() - 8.0).abs() < 1e-12);
        let worst = percentile_sorted(&[WORST_COST, WORST_COST], 95.0).unwrap();
        assert_eq!(worst, WORST_COST);
    }
}
