//! [`TransferEmitter`]: a behaviour that works for one task is tried, unchanged, on its
//! neighbours.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use super::{Context, Emitter, Told, better};
use crate::eval::Candidate;
use crate::sampling::ChaCha8Rng;

/// Elites evaluated unchanged on neighbouring tasks. For each candidate: a task `t` is
/// drawn uniformly from the scheduler's pool ([`Context::pool`]); among its `neighbours` nearest tasks, the first (nearest) whose elite
/// is feasible, else the first whose elite ranks better than `t`'s own
/// ([`super::elite_key`]), and that was never tried on `t`, gives its genome. A task with
/// no such neighbour is drawn again, up to `attempts` times; then the emitter proposes
/// fewer candidates. Every (elite, task) pair is tried once (an elite is known by the
/// evaluation that found it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferEmitter {
    neighbours: usize,
    attempts: usize,
    tried: BTreeSet<(u64, usize)>,
}

impl TransferEmitter {
    /// Transfers between each task and its `neighbours` nearest tasks.
    pub fn new(neighbours: usize) -> Self {
        TransferEmitter {
            neighbours,
            attempts: 10,
            tried: BTreeSet::new(),
        }
    }

    fn source<M>(&self, ctx: &Context<'_, M>, t: usize) -> Option<(u64, Vec<f64>)> {
        let own = ctx.archive.get(t);
        let near = ctx.neighbours[t].iter().take(self.neighbours);
        let eligible = |s: &usize, feasible_only: bool| {
            let e = ctx.archive.get(*s)?;
            let wanted = if feasible_only {
                e.feasible
            } else {
                own.is_none_or(|o| better(e, o))
            };
            (wanted
                && !self.tried.contains(&(e.found_at, t))
                && own.is_none_or(|o| o.genome != e.genome))
            .then(|| (e.found_at, e.genome.clone()))
        };
        near.clone()
            .find_map(|s| eligible(s, true))
            .or_else(|| near.clone().find_map(|s| eligible(s, false)))
    }
}

impl<M> Emitter<M> for TransferEmitter {
    fn ask(&mut self, ctx: &Context<'_, M>, n: usize, rng: &mut ChaCha8Rng) -> Vec<Candidate> {
        let mut out = Vec::with_capacity(n);
        'candidates: for _ in 0..n {
            for _ in 0..self.attempts {
                let t = ctx.draw_task(rng);
                if let Some((found_at, genome)) = self.source(ctx, t) {
                    self.tried.insert((found_at, t));
                    out.push(Candidate { genome, task: t });
                    continue 'candidates;
                }
            }
            break;
        }
        out
    }

    fn tell(&mut self, _: &Context<'_, M>, _: &[Told<'_>], _: &mut ChaCha8Rng) {}
}
