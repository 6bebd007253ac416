//! [`RandomEmitter`]: space-filling random genomes on uniformly drawn tasks.

use serde::{Deserialize, Serialize};

use super::{Context, Emitter, Told};
use crate::eval::Candidate;
use crate::sampling::{ChaCha8Rng, index, uniform};

/// Random genomes, `n` at a time as a Latin hypercube ([`latin_hypercube`]), each on a
/// task drawn uniformly from the scheduler's pool ([`Context::pool`]). It keeps no state: the exploration share of a scheduler.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RandomEmitter {}

/// `n` points of `[0, 1)^dim` forming a Latin hypercube: along every coordinate each of
/// the `n` strata `[k/n, (k+1)/n)` holds exactly one point, at a uniform position inside
/// it. Draw order: for each coordinate, a Fisher–Yates permutation of the strata, then the
/// `n` offsets.
pub fn latin_hypercube(rng: &mut ChaCha8Rng, n: usize, dim: usize) -> Vec<Vec<f64>> {
    let mut points = vec![vec![0.0; dim]; n];
    for d in 0..dim {
        let mut strata: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            strata.swap(i, index(rng, i + 1));
        }
        for (p, &k) in points.iter_mut().zip(&strata) {
            p[d] = (k as f64 + uniform(rng)) / n as f64;
        }
    }
    points
}

impl<M> Emitter<M> for RandomEmitter {
    fn ask(&mut self, ctx: &Context<'_, M>, n: usize, rng: &mut ChaCha8Rng) -> Vec<Candidate> {
        latin_hypercube(rng, n, ctx.genome_dim)
            .into_iter()
            .map(|genome| Candidate {
                genome,
                task: ctx.draw_task(rng),
            })
            .collect()
    }

    fn tell(&mut self, _: &Context<'_, M>, _: &[Told<'_>], _: &mut ChaCha8Rng) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::rng_from_seed;

    #[test]
    fn every_stratum_of_every_coordinate_holds_one_point() {
        let mut rng = rng_from_seed(3);
        let n = 37;
        let pts = latin_hypercube(&mut rng, n, 10);
        for d in 0..10 {
            let mut seen = vec![false; n];
            for p in &pts {
                assert!((0.0..1.0).contains(&p[d]));
                let k = (p[d] * n as f64).floor() as usize;
                assert!(!seen[k], "stratum {k} of coordinate {d} twice");
                seen[k] = true;
            }
        }
    }
}
