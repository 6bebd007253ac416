//! [`IsoLineEmitter`]: Multi-Task MAP-Elites' variation operator as an emitter.

use serde::{Deserialize, Serialize};

use super::{Context, Emitter, Told};
use crate::bandit::Ucb1;
use crate::eval::Candidate;
use crate::mtme::iso_line_child;
use crate::sampling::ChaCha8Rng;

/// Children by iso+line variation between two uniformly drawn elites, each evaluated on
/// the task nearest its first parent's among `t_size` uniform draws from the scheduler's
/// pool ([`Context::pool`]); `t_size` is chosen
/// per `ask` by a UCB1 bandit over `tournament_sizes`, rewarded by the improvements per
/// 100 candidates (exactly [`crate::Mtme`]'s variation batch).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IsoLineEmitter {
    sigma_iso: f64,
    sigma_line: f64,
    bandit: Ucb1,
    arm: Option<usize>,
}

impl IsoLineEmitter {
    /// An emitter with MTME's `σ_iso`, `σ_line` and tournament sizes for `n_tasks` tasks.
    pub fn new(
        sigma_iso: f64,
        sigma_line: f64,
        tournament_sizes: &[usize],
        n_tasks: usize,
    ) -> Self {
        IsoLineEmitter {
            sigma_iso,
            sigma_line,
            bandit: Ucb1::new(tournament_sizes, n_tasks),
            arm: None,
        }
    }
}

impl<M> Emitter<M> for IsoLineEmitter {
    fn ask(&mut self, ctx: &Context<'_, M>, n: usize, rng: &mut ChaCha8Rng) -> Vec<Candidate> {
        let filled = ctx.archive.filled_tasks();
        if filled.is_empty() || n == 0 {
            self.arm = None;
            return Vec::new();
        }
        let arm = self.bandit.select(rng);
        self.arm = Some(arm);
        let t_size = self.bandit.arms()[arm];
        (0..n)
            .map(|_| {
                iso_line_child(
                    rng,
                    ctx.archive,
                    &filled,
                    ctx.task_coords,
                    (self.sigma_iso, self.sigma_line),
                    t_size,
                    Some(ctx.pool),
                )
            })
            .collect()
    }

    fn tell(&mut self, _: &Context<'_, M>, told: &[Told<'_>], _: &mut ChaCha8Rng) {
        if let Some(arm) = self.arm.take()
            && !told.is_empty()
        {
            let improvements = told.iter().filter(|t| t.improved).count();
            self.bandit
                .update(arm, 100.0 * improvements as f64 / told.len() as f64);
        }
    }
}
