//! [`CmaEmitter`]: a CMA-ES that improves one task at a time (CMA-ME's improvement
//! emitter in a multi-task archive).

use serde::{Deserialize, Serialize};

use super::{Context, Emitter, Told, elite_key};
use crate::cmaes::{CmaConfig, CmaEs};
use crate::eval::Candidate;
use crate::sampling::{ChaCha8Rng, index, uniform_genome};

/// Parameters of a [`CmaEmitter`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaEmitterConfig {
    /// Initial step size in the normalised genome space (default 0.15).
    pub sigma0: f64,
    /// Population λ per generation; `None` (default) for CMA-ES's `4 + ⌊3 ln d⌋` (10 for
    /// the ten parameters of `wsm`).
    pub population: Option<usize>,
    /// Generations without a better point than the run's best before a restart
    /// (default 5).
    pub patience: u32,
    /// Restart when the distribution's largest coordinate standard deviation falls below
    /// this (default 0.002: the search has converged).
    pub min_std: f64,
    /// Restart after this many generations in any case (default 40), so that every task
    /// gets its turn.
    pub max_generations: u32,
    /// The run starts from the best elite of its home and of the home's this many nearest
    /// tasks (default 4): a failing worker starts from what works for a similar one.
    pub neighbours: usize,
    /// The next home is the worst of this many uniformly drawn tasks that no other CMA
    /// emitter works on (default 3; a task with no elite is the worst of all).
    pub tournament: usize,
}

impl Default for CmaEmitterConfig {
    fn default() -> Self {
        CmaEmitterConfig {
            sigma0: 0.15,
            population: None,
            patience: 5,
            min_std: 0.002,
            max_generations: 40,
            neighbours: 4,
            tournament: 3,
        }
    }
}

/// One CMA-ES run with its stopping rule (shared by [`CmaEmitter`] and
/// [`crate::CmaRestarts`]): it stops when no generation has beaten its best for
/// `patience` generations, when the distribution's largest coordinate standard deviation is
/// below `min_std`, or after `max_generations`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaRun {
    es: CmaEs,
    best: Option<(f64, f64)>,
    stall: u32,
    generations: u32,
}

impl CmaRun {
    /// A run of a CMA-ES with step size `sigma0` and population `population` (`None`: the
    /// default λ) starting at `mean`, on the box [0, 1]^d.
    pub fn new(mean: &[f64], sigma0: f64, population: Option<usize>) -> Self {
        let config = CmaConfig {
            sigma0,
            population,
            bounds: Some([0.0, 1.0]),
            ..CmaConfig::default()
        };
        CmaRun {
            es: CmaEs::starting_at(mean, &config).expect("a valid CMA-ES configuration"),
            best: None,
            stall: 0,
            generations: 0,
        }
    }

    /// Population λ.
    pub fn lambda(&self) -> usize {
        self.es.lambda()
    }

    /// The next generation (λ points in the box).
    pub fn ask(&mut self, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        self.es.ask(rng)
    }

    /// Drops a generation that could not be completed.
    pub fn discard(&mut self) {
        self.es.discard();
    }

    /// The costs and secondary costs of the generation; returns whether the run goes on
    /// (`false`: stopped by `config`'s rule, or the update failed).
    pub fn tell(&mut self, costs: &[f64], secondary: &[f64], config: &CmaEmitterConfig) -> bool {
        if self.es.tell_ranked(costs, secondary).is_err() {
            return false;
        }
        let gen_best = costs
            .iter()
            .zip(secondary)
            .map(|(&c, &s)| (c, s))
            .min_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        match (gen_best, self.best) {
            (Some(g), Some(b)) if g >= b => self.stall += 1,
            (g, _) => {
                self.best = g;
                self.stall = 0;
            }
        }
        self.generations += 1;
        self.stall < config.patience
            && self.es.max_std() >= config.min_std
            && self.generations < config.max_generations
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Run {
    cma: CmaRun,
    home: usize,
}

/// A CMA-ES on one *home* task: each `ask` is one generation of λ genomes evaluated on the
/// home, ranked by (cost, secondary cost). When the run stalls (no point better than its
/// best for `patience` generations), converges (`min_std`) or reaches `max_generations`,
/// the next `ask` restarts it on a new home: the worst of a small tournament of the tasks
/// of the scheduler's pool ([`Context::pool`]) that no other CMA emitter works on (a run
/// whose home leaves the pool, e.g. because it became feasible while others are open, is
/// given up at the next `ask`), from the best elite (feasible first, then lowest cost)
/// of that home and its nearest tasks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaEmitter {
    config: CmaEmitterConfig,
    run: Option<Run>,
    restarts: u64,
}

impl CmaEmitter {
    /// An idle emitter (its first `ask` picks a home).
    pub fn new(config: CmaEmitterConfig) -> Self {
        CmaEmitter {
            config,
            run: None,
            restarts: 0,
        }
    }

    /// The task it works on, if any.
    pub fn home(&self) -> Option<usize> {
        self.run.as_ref().map(|r| r.home)
    }

    /// How many runs it has started.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// Candidates per generation.
    pub fn lambda(&self, genome_dim: usize) -> usize {
        self.config
            .population
            .unwrap_or(4 + (3.0 * (genome_dim as f64).ln()).floor() as usize)
    }

    fn pick_home<M>(&self, ctx: &Context<'_, M>, rng: &mut ChaCha8Rng) -> usize {
        let free: Vec<usize> = (ctx.pool.iter().copied())
            .filter(|t| !ctx.busy.contains(t))
            .collect();
        let pool = if free.is_empty() {
            ctx.pool.to_vec()
        } else {
            free
        };
        let key = |t: usize| ctx.archive.get(t).map(elite_key);
        // A task without an elite is worse than any with one.
        let worse = |a: usize, b: usize| match (key(a), key(b)) {
            (None, Some(_)) => true,
            (Some(ka), Some(kb)) => ka > kb,
            _ => false,
        };
        let mut worst = pool[index(rng, pool.len())];
        for _ in 1..self.config.tournament.max(1) {
            let t = pool[index(rng, pool.len())];
            if worse(t, worst) {
                worst = t;
            }
        }
        worst
    }

    fn start<M>(&mut self, ctx: &Context<'_, M>, rng: &mut ChaCha8Rng) -> Run {
        let home = self.pick_home(ctx, rng);
        let near = std::iter::once(home).chain(
            ctx.neighbours[home]
                .iter()
                .copied()
                .take(self.config.neighbours),
        );
        let start = near
            .filter_map(|t| ctx.archive.get(t))
            .min_by(|a, b| {
                elite_key(a)
                    .partial_cmp(&elite_key(b))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .map(|e| e.genome.clone())
            .unwrap_or_else(|| uniform_genome(rng, ctx.genome_dim));
        self.restarts += 1;
        Run {
            cma: CmaRun::new(&start, self.config.sigma0, self.config.population),
            home,
        }
    }
}

impl<M> Emitter<M> for CmaEmitter {
    fn ask(&mut self, ctx: &Context<'_, M>, _n: usize, rng: &mut ChaCha8Rng) -> Vec<Candidate> {
        // A home that left the pool (settled, or excluded) is given up for another.
        if self
            .run
            .as_ref()
            .is_some_and(|r| !ctx.pool.contains(&r.home))
        {
            self.run = None;
        }
        if self.run.is_none() {
            self.run = Some(self.start(ctx, rng));
        }
        let run = self.run.as_mut().expect("a run was started");
        let home = run.home;
        run.cma
            .ask(rng)
            .into_iter()
            .map(|genome| Candidate { genome, task: home })
            .collect()
    }

    fn tell(&mut self, _: &Context<'_, M>, told: &[Told<'_>], _: &mut ChaCha8Rng) {
        let Some(run) = self.run.as_mut() else {
            return;
        };
        if told.len() != run.cma.lambda() {
            run.cma.discard();
            return;
        }
        let costs: Vec<f64> = told.iter().map(|t| t.cost).collect();
        let secondary: Vec<f64> = told.iter().map(|t| t.secondary).collect();
        if !run.cma.tell(&costs, &secondary, &self.config) {
            self.run = None;
        }
    }
}
