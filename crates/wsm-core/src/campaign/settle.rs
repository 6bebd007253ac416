//! When a campaign's map is settled (`campaign.until = "settled"`, `wsm campaign --until
//! settled`): it then stops after the batch, before its budget.

use mtme::{Archive, LogRow};

use crate::scenario::Scenario;
use crate::statics::StaticMap;

/// The paper's archive update rate below which a search has converged: improvements per
/// evaluation of a batch.
pub const UPDATE_RATE: f64 = 0.05;

/// The rule: after a batch, the map is settled when every cell has a suitable elite or is
/// proven unable in every motion by the statics, or when the archive's update rate
/// (improvements per evaluation, [`UPDATE_RATE`]) was below 5 % in each of the last
/// `batches` batches.
#[derive(Debug, Clone, PartialEq)]
pub struct SettleRule {
    /// Consecutive batches below the update rate.
    pub batches: usize,
    /// Per task, whether the statics prove it unable in every motion.
    pub excluded: Vec<bool>,
}

impl SettleRule {
    /// The rule of `scenario` (`None` unless `campaign.until = "settled"`).
    pub fn of(scenario: &Scenario, statics: Option<&StaticMap>) -> Option<Self> {
        (scenario.campaign.until == "settled").then(|| SettleRule {
            batches: scenario.campaign.settle_batches.max(1),
            excluded: super::excluded_tasks(statics, scenario.morphologies().len()),
        })
    }

    /// Why the map is settled after the last batch of `log`, or `None` when it is not.
    pub fn settled<M>(&self, archive: &Archive<M>, log: &[LogRow]) -> Option<String> {
        let open = (0..archive.n_tasks())
            .filter(|&t| !self.excluded.get(t).copied().unwrap_or(false))
            .filter(|&t| !archive.get(t).is_some_and(|e| e.feasible))
            .count();
        if open == 0 {
            return Some("every cell is suitable or proven unable".into());
        }
        let k = self.batches;
        let slow = |r: &LogRow| {
            r.batch_evaluations > 0
                && (r.improvements as f64) < UPDATE_RATE * r.batch_evaluations as f64
        };
        (log.len() >= k && log[log.len() - k..].iter().all(slow)).then(|| {
            format!(
                "the archive's update rate stayed below {:.0} % for {k} batches ({open} cells \
                 still open)",
                UPDATE_RATE * 1e2
            )
        })
    }
}
