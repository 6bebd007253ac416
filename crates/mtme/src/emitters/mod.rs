//! Emitters: how candidates are made, separate from the archive and from the loop that
//! asks and tells (pyribs' split of archive, emitters and scheduler).
//!
//! An emitter proposes candidates from the state of the archive ([`Emitter::ask`]) and
//! learns from the results of its own candidates ([`Emitter::tell`], called after they
//! entered the archive). The [`crate::MtCmaMe`] scheduler composes each batch from its
//! emitters, evaluates it as one batch and hands every emitter its slice back. A new
//! variation operator is a new emitter, not an edit of the loop:
//!
//! * [`RandomEmitter`] — space-filling random genomes (a Latin hypercube per call) on
//!   uniformly drawn tasks: the exploration that never stops;
//! * [`IsoLineEmitter`] — MTME's iso+line variation between two elites, the child's task
//!   by a tournament whose size a UCB1 bandit picks (the paper's operator);
//! * [`TransferEmitter`] — an elite evaluated unchanged on a neighbouring task whose own
//!   elite is worse (a behaviour that works for one worker is tried on the next one);
//! * [`CmaEmitter`] — a CMA-ES improving one task (its *home*) from the best elite of the
//!   home's neighbourhood, restarted on another task when it stalls (CMA-ME's improvement
//!   emitter, per task).
//!
//! Every draw comes from the scheduler's generator, emitter after emitter in a fixed
//! order, so a batch is a function of the seed and of the results told so far.

mod cma;
mod iso_line;
mod random;
mod transfer;

use serde::{Deserialize, Serialize};

pub use cma::{CmaEmitter, CmaEmitterConfig, CmaRun};
pub use iso_line::IsoLineEmitter;
pub use random::{RandomEmitter, latin_hypercube};
pub use transfer::TransferEmitter;

use crate::archive::{Archive, Elite};
use crate::eval::Candidate;
use crate::sampling::ChaCha8Rng;

/// What an emitter may read when it proposes or learns.
pub struct Context<'a, M> {
    /// The archive (after the insertion of the results being told).
    pub archive: &'a Archive<M>,
    /// Normalised coordinates of every task.
    pub task_coords: &'a [Vec<f64>],
    /// For every task, the other tasks from nearest to farthest (Euclidean distance in task
    /// coordinates; ties by index).
    pub neighbours: &'a [Vec<usize>],
    /// Genome dimension.
    pub genome_dim: usize,
    /// Tasks that a [`CmaEmitter`] is working on now.
    pub busy: &'a [usize],
    /// The tasks the emitters draw from (never empty): every task, or the scheduler's
    /// focus ([`task_pool`]).
    pub pool: &'a [usize],
}

impl<M> Context<'_, M> {
    /// A task drawn uniformly from [`Context::pool`] (one draw).
    pub fn draw_task(&self, rng: &mut ChaCha8Rng) -> usize {
        self.pool[crate::sampling::index(rng, self.pool.len())]
    }
}

/// The tasks a scheduler's emitters draw from: with `focus_open`, the *open* tasks (not
/// `excluded`, and without a feasible elite), else, when none is open, every task not
/// excluded; without it, every task not excluded. When every task is excluded, every task
/// (a scheduler must propose something; the campaign decides whether to run it).
pub fn task_pool<M>(archive: &Archive<M>, excluded: &[bool], focus_open: bool) -> Vec<usize> {
    let n = archive.n_tasks();
    let allowed: Vec<usize> = (0..n)
        .filter(|&t| !excluded.get(t).copied().unwrap_or(false))
        .collect();
    if allowed.is_empty() {
        return (0..n).collect();
    }
    if focus_open {
        let open: Vec<usize> = (allowed.iter().copied())
            .filter(|&t| !archive.get(t).is_some_and(|e| e.feasible))
            .collect();
        if !open.is_empty() {
            return open;
        }
    }
    allowed
}

/// One result handed back to the emitter that proposed the candidate.
#[derive(Debug, Clone, Copy)]
pub struct Told<'a> {
    /// The candidate.
    pub candidate: &'a Candidate,
    /// Its (sanitised) cost.
    pub cost: f64,
    /// Its secondary cost.
    pub secondary: f64,
    /// Whether it met the task's performance constraint.
    pub feasible: bool,
    /// Whether it became its task's elite.
    pub improved: bool,
}

/// A way of making candidates (see the module documentation).
pub trait Emitter<M> {
    /// Up to `n` candidates (fewer when it has nothing to propose).
    fn ask(&mut self, ctx: &Context<'_, M>, n: usize, rng: &mut ChaCha8Rng) -> Vec<Candidate>;

    /// The results of the candidates of its last `ask`, in order (a prefix when the
    /// campaign's budget cut the batch).
    fn tell(&mut self, ctx: &Context<'_, M>, told: &[Told<'_>], rng: &mut ChaCha8Rng);
}

/// Ordering key of an elite, lower is better: feasible before infeasible, then cost, then
/// secondary cost.
pub fn elite_key<M>(e: &Elite<M>) -> (bool, f64, f64) {
    (!e.feasible, e.cost, e.secondary)
}

/// Whether `a` ranks strictly better than `b` by [`elite_key`].
pub fn better<M>(a: &Elite<M>, b: &Elite<M>) -> bool {
    elite_key(a) < elite_key(b)
}

/// For every task, the other tasks sorted by distance (ties by index).
pub fn neighbour_lists(task_coords: &[Vec<f64>]) -> Vec<Vec<usize>> {
    let d2 = |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum() };
    (0..task_coords.len())
        .map(|t| {
            let mut others: Vec<usize> = (0..task_coords.len()).filter(|&o| o != t).collect();
            others.sort_by(|&a, &b| {
                d2(&task_coords[t], &task_coords[a])
                    .total_cmp(&d2(&task_coords[t], &task_coords[b]))
                    .then(a.cmp(&b))
            });
            others
        })
        .collect()
}

/// Any of the crate's emitters (what a scheduler stores and checkpoints).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum AnyEmitter {
    /// Space-filling random genomes.
    Random(RandomEmitter),
    /// MTME's iso+line variation.
    IsoLine(IsoLineEmitter),
    /// Elites tried on neighbouring tasks.
    Transfer(TransferEmitter),
    /// A per-task CMA-ES.
    Cma(Box<CmaEmitter>),
}

impl AnyEmitter {
    /// The task a CMA emitter is working on.
    pub fn home(&self) -> Option<usize> {
        match self {
            AnyEmitter::Cma(c) => c.home(),
            _ => None,
        }
    }
}

impl<M> Emitter<M> for AnyEmitter {
    fn ask(&mut self, ctx: &Context<'_, M>, n: usize, rng: &mut ChaCha8Rng) -> Vec<Candidate> {
        match self {
            AnyEmitter::Random(e) => e.ask(ctx, n, rng),
            AnyEmitter::IsoLine(e) => e.ask(ctx, n, rng),
            AnyEmitter::Transfer(e) => e.ask(ctx, n, rng),
            AnyEmitter::Cma(e) => e.ask(ctx, n, rng),
        }
    }

    fn tell(&mut self, ctx: &Context<'_, M>, told: &[Told<'_>], rng: &mut ChaCha8Rng) {
        match self {
            AnyEmitter::Random(e) => Emitter::<M>::tell(e, ctx, told, rng),
            AnyEmitter::IsoLine(e) => Emitter::<M>::tell(e, ctx, told, rng),
            AnyEmitter::Transfer(e) => Emitter::<M>::tell(e, ctx, told, rng),
            AnyEmitter::Cma(e) => e.tell(ctx, told, rng),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::Evaluation;
    use crate::sampling::rng_from_seed;

    /// Four tasks on a line at 0, 1/3, 2/3, 1.
    fn line() -> (Vec<Vec<f64>>, Vec<Vec<usize>>) {
        let coords: Vec<Vec<f64>> = (0..4).map(|i| vec![i as f64 / 3.0]).collect();
        let n = neighbour_lists(&coords);
        (coords, n)
    }

    fn ctx<'a>(
        archive: &'a Archive<()>,
        coords: &'a [Vec<f64>],
        neighbours: &'a [Vec<usize>],
        busy: &'a [usize],
    ) -> Context<'a, ()> {
        Context {
            archive,
            task_coords: coords,
            neighbours,
            genome_dim: 2,
            busy,
            pool: &[0, 1, 2, 3],
        }
    }

    #[test]
    fn neighbours_are_sorted_by_distance() {
        let (_, n) = line();
        assert_eq!(n[0], [1, 2, 3]);
        assert_eq!(n[2], [1, 3, 0]);
    }

    #[test]
    fn a_feasible_elite_is_transferred_once_to_each_worse_neighbour() {
        let (coords, n) = line();
        let mut a: Archive<()> = Archive::new(4);
        a.insert(0, &[0.1, 0.1], Evaluation::new(0.5, true, ()), 1);
        a.insert(1, &[0.9, 0.9], Evaluation::new(1000.0, false, ()), 2);
        let mut t = TransferEmitter::new(1);
        let mut rng = rng_from_seed(1);
        let got = t.ask(&ctx(&a, &coords, &n, &[]), 20, &mut rng);
        // Task 1's nearest neighbour (0) is feasible: its genome goes to 1; task 0's nearest
        // (1) is worse: nothing; tasks 2 and 3 have the elite of 1 (their nearest with one,
        // within one neighbour only for task 2) — task 2 gets it, task 3's neighbour 2 has
        // no elite.
        let mut pairs: Vec<(usize, Vec<f64>)> =
            got.iter().map(|c| (c.task, c.genome.clone())).collect();
        pairs.sort_by_key(|p| p.0);
        assert_eq!(pairs, [(1, vec![0.1, 0.1]), (2, vec![0.9, 0.9])]);
        // Everything worth trying was tried: nothing more.
        assert!(t.ask(&ctx(&a, &coords, &n, &[]), 20, &mut rng).is_empty());
    }

    #[test]
    fn a_cma_emitter_works_on_the_worst_free_task_from_its_best_neighbour() {
        let (coords, n) = line();
        let mut a: Archive<()> = Archive::new(4);
        a.insert(0, &[0.2, 0.2], Evaluation::new(0.1, true, ()), 1);
        a.insert(1, &[0.5, 0.5], Evaluation::new(1000.0, false, ()), 2);
        a.insert(2, &[0.7, 0.7], Evaluation::new(2000.0, false, ()), 3);
        a.insert(3, &[0.8, 0.8], Evaluation::new(0.2, true, ()), 4);
        let config = CmaEmitterConfig {
            tournament: 50, // every task is drawn: the worst wins
            neighbours: 1,
            ..CmaEmitterConfig::default()
        };
        let mut e = CmaEmitter::new(config.clone());
        let mut rng = rng_from_seed(2);
        let gen1 = e.ask(&ctx(&a, &coords, &n, &[]), 0, &mut rng);
        assert_eq!(e.home(), Some(2), "task 2 is the worst (terminated)");
        assert_eq!(gen1.len(), e.lambda(2));
        assert!(gen1.iter().all(|c| c.task == 2));
        // With task 2 busy, a second emitter takes the worst of the others (task 1) and
        // starts from task 0's feasible elite (its nearest neighbour): the mean of its
        // samples is near (0.2, 0.2).
        let mut f = CmaEmitter::new(config);
        let second = f.ask(&ctx(&a, &coords, &n, &[2]), 0, &mut rng);
        assert_eq!(f.home(), Some(1));
        let mean: f64 = second.iter().map(|c| c.genome[0]).sum::<f64>() / second.len() as f64;
        assert!((mean - 0.2).abs() < 0.15, "{mean}");
    }

    #[test]
    fn equal_costs_are_ordered_by_the_secondary_cost() {
        let mut a: Archive<()> = Archive::new(1);
        a.insert(
            0,
            &[0.0],
            Evaluation::new(2000.0, false, ()).with_secondary(-1.0),
            1,
        );
        assert!(!a.insert(
            0,
            &[0.1],
            Evaluation::new(2000.0, false, ()).with_secondary(-0.5),
            2
        ));
        assert!(a.insert(
            0,
            &[0.2],
            Evaluation::new(2000.0, false, ()).with_secondary(-3.0),
            3
        ));
        assert!(!a.insert(
            0,
            &[0.3],
            Evaluation::new(2000.0, false, ()).with_secondary(-3.0),
            4
        ));
        assert!(a.insert(
            0,
            &[0.4],
            Evaluation::new(1999.0, false, ()).with_secondary(0.0),
            5
        ));
        assert_eq!(a.get(0).unwrap().found_at, 5);
    }
}
