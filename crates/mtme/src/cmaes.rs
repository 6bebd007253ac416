//! A compact CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", default parameters).
//!
//! `λ = 4 + ⌊3 ln n⌋`, `μ = ⌊λ/2⌋` with log weights, cumulative step-size adaptation
//! (`c_σ`, `d_σ`), rank-one (`c_c`, `c_1`) and rank-μ (`c_μ`) covariance updates, with the
//! eigendecomposition of `C` refreshed every `max(1, ⌊1/(10 n (c_1 + c_μ))⌋)` generations.
//! The step-size change per generation is capped at a factor `e` (as Hansen's purecma).
//!
//! **Box constraints.** With `bounds = Some([lo, hi])`, the sampled points are clipped into
//! the box *for evaluation only*: [`CmaEs::ask`] returns clipped points, while the update
//! uses the unclipped samples ranked by the cost of their clipped images, ties broken by the
//! squared distance of the sample to the box (so that, on a plateau created by clipping, the
//! distribution is pulled back towards the box). With `bounds = None` the search is
//! unbounded.

// Index loops read like the tutorial's formulas.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::error::MtmeError;
use crate::eval::WORST_COST;
use crate::sampling::{ChaCha8Rng, normal};

/// Parameters of a [`CmaEs`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaConfig {
    /// Initial step size σ₀ (default 0.3, for a `[0, 1]` box).
    pub sigma0: f64,
    /// Initial mean, the same for every coordinate (default 0.5, the centre of the box).
    pub initial_mean: f64,
    /// Population size λ; `None` (default) for `4 + ⌊3 ln n⌋`.
    pub population: Option<usize>,
    /// Box `[lo, hi]` handled by clipping (default `Some([0, 1])`); `None` for unbounded.
    pub bounds: Option<[f64; 2]>,
}

impl Default for CmaConfig {
    fn default() -> Self {
        Self {
            sigma0: 0.3,
            initial_mean: 0.5,
            population: None,
            bounds: Some([0.0, 1.0]),
        }
    }
}

/// State of one CMA-ES run in dimension `n`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaEs {
    n: usize,
    lambda: usize,
    weights: Vec<f64>,
    mueff: f64,
    cs: f64,
    ds: f64,
    cc: f64,
    c1: f64,
    cmu: f64,
    chi_n: f64,
    eigen_gap: u64,
    bounds: Option<[f64; 2]>,
    mean: Vec<f64>,
    sigma: f64,
    c: DMatrix<f64>,
    b: DMatrix<f64>,
    d: Vec<f64>,
    ps: Vec<f64>,
    pc: Vec<f64>,
    generation: u64,
    eigen_generation: u64,
    /// Unclipped samples of the pending generation (empty when none is pending).
    samples: Vec<Vec<f64>>,
    best: Option<(Vec<f64>, f64)>,
}

impl CmaEs {
    /// A CMA-ES in dimension `n` with the tutorial's default strategy parameters.
    ///
    /// # Errors
    /// [`MtmeError::InvalidConfig`] if `n == 0`, `σ₀ ≤ 0`, `λ < 2` or the bounds are empty.
    pub fn new(n: usize, config: &CmaConfig) -> Result<Self, MtmeError> {
        if n == 0
            || config.sigma0.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater)
            || !config.initial_mean.is_finite()
        {
            return Err(MtmeError::InvalidConfig(
                "CMA-ES needs n > 0, sigma0 > 0".into(),
            ));
        }
        if let Some([lo, hi]) = config.bounds
            && lo.partial_cmp(&hi) != Some(core::cmp::Ordering::Less)
        {
            return Err(MtmeError::InvalidConfig(
                "CMA-ES bounds must satisfy lo < hi".into(),
            ));
        }
        let nf = n as f64;
        let lambda = config
            .population
            .unwrap_or(4 + (3.0 * nf.ln()).floor() as usize);
        if lambda < 2 {
            return Err(MtmeError::InvalidConfig(
                "CMA-ES population must be >= 2".into(),
            ));
        }
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let ds = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let eigen_gap = ((1.0 / (10.0 * nf * (c1 + cmu))).floor() as u64).max(1);
        Ok(Self {
            n,
            lambda,
            weights,
            mueff,
            cs,
            ds,
            cc,
            c1,
            cmu,
            chi_n,
            eigen_gap,
            bounds: config.bounds,
            mean: vec![config.initial_mean; n],
            sigma: config.sigma0,
            c: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: vec![1.0; n],
            ps: vec![0.0; n],
            pc: vec![0.0; n],
            generation: 0,
            eigen_generation: 0,
            samples: Vec::new(),
            best: None,
        })
    }

    /// Population size λ.
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// Dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Current mean of the search distribution.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// Current step size σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// A CMA-ES like [`Self::new`] whose distribution starts at `mean` (its length is the
    /// dimension) with step size `config.sigma0`.
    ///
    /// # Errors
    /// As [`Self::new`]; also a non-finite mean.
    pub fn starting_at(mean: &[f64], config: &CmaConfig) -> Result<Self, MtmeError> {
        if mean.iter().any(|v| !v.is_finite()) {
            return Err(MtmeError::InvalidConfig(
                "CMA-ES mean must be finite".into(),
            ));
        }
        let mut es = Self::new(mean.len(), config)?;
        es.mean = mean.to_vec();
        Ok(es)
    }

    /// The largest standard deviation of the distribution along a coordinate,
    /// `σ · max_i sqrt(C_ii)` (a restart criterion: the search has converged when it is
    /// small).
    pub fn max_std(&self) -> f64 {
        let c = (0..self.n).map(|i| self.c[(i, i)]).fold(0.0, f64::max);
        self.sigma * c.sqrt()
    }

    /// Number of completed generations.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Best evaluated point (clipped, as evaluated) and its cost.
    pub fn best(&self) -> Option<(&[f64], f64)> {
        self.best.as_ref().map(|(x, f)| (x.as_slice(), *f))
    }

    /// Whether a generation was asked and not told yet.
    pub fn is_pending(&self) -> bool {
        !self.samples.is_empty()
    }

    /// Samples a generation of λ points (`m + σ B D z`, `z ~ N(0, I)`) and returns them as
    /// they must be evaluated (clipped into the box if any). Returns the same points again if
    /// the previous generation was not told.
    pub fn ask(&mut self, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        if self.samples.is_empty() {
            self.samples = (0..self.lambda)
                .map(|_| {
                    let dz: Vec<f64> = self.d.iter().map(|&di| di * normal(rng)).collect();
                    (0..self.n)
                        .map(|i| {
                            let y: f64 = (0..self.n).map(|j| self.b[(i, j)] * dz[j]).sum();
                            self.mean[i] + self.sigma * y
                        })
                        .collect()
                })
                .collect();
        }
        self.samples.iter().map(|x| self.clipped(x)).collect()
    }

    /// Drops a pending generation without updating the distribution (used when a generation
    /// cannot be completed, e.g. at the end of a budget).
    pub fn discard(&mut self) {
        self.samples.clear();
    }

    /// Updates the distribution with the costs of the pending generation, in the order of
    /// [`Self::ask`]. Non-finite costs count as [`WORST_COST`].
    ///
    /// # Errors
    /// [`MtmeError::TellMismatch`] if no generation is pending or `costs.len() != λ`.
    pub fn tell(&mut self, costs: &[f64]) -> Result<(), MtmeError> {
        self.tell_ranked(costs, &vec![0.0; costs.len()])
    }

    /// As [`Self::tell`], with a secondary cost per point that orders points of equal cost
    /// (before the distance to the box): a plateau of the cost is climbed by the secondary
    /// cost.
    ///
    /// # Errors
    /// [`MtmeError::TellMismatch`] if no generation is pending or a length is not λ.
    pub fn tell_ranked(&mut self, costs: &[f64], secondary: &[f64]) -> Result<(), MtmeError> {
        if self.samples.is_empty() || costs.len() != self.lambda || secondary.len() != self.lambda {
            return Err(MtmeError::TellMismatch(format!(
                "CMA-ES expects {} costs for a pending generation, got {}",
                self.lambda,
                costs.len()
            )));
        }
        let samples = core::mem::take(&mut self.samples);
        let costs: Vec<f64> = costs
            .iter()
            .map(|&f| if f.is_finite() { f } else { WORST_COST })
            .collect();
        let outside: Vec<f64> = samples.iter().map(|x| self.outside_sq(x)).collect();
        let mut order: Vec<usize> = (0..self.lambda).collect();
        order.sort_by(|&a, &b| {
            costs[a]
                .total_cmp(&costs[b])
                .then(secondary[a].total_cmp(&secondary[b]))
                .then(outside[a].total_cmp(&outside[b]))
        });
        let best = order[0];
        if self.best.as_ref().is_none_or(|(_, f)| costs[best] < *f) {
            self.best = Some((self.clipped(&samples[best]), costs[best]));
        }
        self.update(&samples, &order);
        Ok(())
    }

    fn update(&mut self, samples: &[Vec<f64>], order: &[usize]) {
        let n = self.n;
        let mu = self.weights.len();
        // Selected steps y_i = (x_i:λ − m) / σ and their weighted mean.
        let ys: Vec<Vec<f64>> = order[..mu]
            .iter()
            .map(|&k| {
                (0..n)
                    .map(|i| (samples[k][i] - self.mean[i]) / self.sigma)
                    .collect()
            })
            .collect();
        let yw: Vec<f64> = (0..n)
            .map(|i| self.weights.iter().zip(&ys).map(|(w, y)| w * y[i]).sum())
            .collect();
        for i in 0..n {
            self.mean[i] += self.sigma * yw[i];
        }
        // C^{-1/2} yw = B D^{-1} Bᵀ yw.
        let bt_yw: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| self.b[(i, j)] * yw[i]).sum::<f64>() / self.d[j])
            .collect();
        let inv_sqrt_c_yw: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| self.b[(i, j)] * bt_yw[j]).sum())
            .collect();
        let ks = (self.cs * (2.0 - self.cs) * self.mueff).sqrt();
        for i in 0..n {
            self.ps[i] = (1.0 - self.cs) * self.ps[i] + ks * inv_sqrt_c_yw[i];
        }
        self.generation += 1;
        let ps_norm = self.ps.iter().map(|v| v * v).sum::<f64>().sqrt();
        let decay = 1.0 - (1.0 - self.cs).powf(2.0 * self.generation as f64);
        let hsig = ps_norm / decay.sqrt() / self.chi_n < 1.4 + 2.0 / (n as f64 + 1.0);
        let hs = if hsig { 1.0 } else { 0.0 };
        let kc = (self.cc * (2.0 - self.cc) * self.mueff).sqrt();
        for i in 0..n {
            self.pc[i] = (1.0 - self.cc) * self.pc[i] + hs * kc * yw[i];
        }
        let old = 1.0 - self.c1 - self.cmu + (1.0 - hs) * self.c1 * self.cc * (2.0 - self.cc);
        for i in 0..n {
            for j in 0..=i {
                let rank_mu: f64 = self
                    .weights
                    .iter()
                    .zip(&ys)
                    .map(|(w, y)| w * y[i] * y[j])
                    .sum();
                let v =
                    old * self.c[(i, j)] + self.c1 * self.pc[i] * self.pc[j] + self.cmu * rank_mu;
                self.c[(i, j)] = v;
                self.c[(j, i)] = v;
            }
        }
        let step = ((self.cs / self.ds) * (ps_norm / self.chi_n - 1.0)).min(1.0);
        self.sigma *= step.exp();
        if self.generation - self.eigen_generation >= self.eigen_gap {
            self.decompose();
        }
    }

    /// Refreshes `B` and `D` from `C` (eigenvalues floored at a tiny positive value; a
    /// non-finite `C` is reset to the identity).
    fn decompose(&mut self) {
        self.eigen_generation = self.generation;
        if self.c.iter().any(|v| !v.is_finite()) {
            self.c = DMatrix::identity(self.n, self.n);
        }
        let eig = SymmetricEigen::new(self.c.clone());
        self.b = eig.eigenvectors;
        self.d = eig
            .eigenvalues
            .iter()
            .map(|&l| l.max(1e-300).sqrt())
            .collect();
    }

    fn clipped(&self, x: &[f64]) -> Vec<f64> {
        match self.bounds {
            Some([lo, hi]) => x.iter().map(|v| v.clamp(lo, hi)).collect(),
            None => x.to_vec(),
        }
    }

    fn outside_sq(&self, x: &[f64]) -> f64 {
        match self.bounds {
            Some([lo, hi]) => x.iter().map(|&v| (v - v.clamp(lo, hi)).powi(2)).sum(),
            None => 0.0,
        }
    }

    /// Runs generations on `f` until at least `max_evals` evaluations or `f < target`;
    /// returns the best point, its cost and the number of evaluations used.
    pub fn minimize(
        &mut self,
        rng: &mut ChaCha8Rng,
        mut f: impl FnMut(&[f64]) -> f64,
        max_evals: usize,
        target: f64,
    ) -> (Vec<f64>, f64, usize) {
        let mut evals = 0;
        while evals < max_evals && self.best.as_ref().is_none_or(|(_, b)| *b >= target) {
            let xs = self.ask(rng);
            let costs: Vec<f64> = xs.iter().map(|x| f(x)).collect();
            evals += costs.len();
            if self.tell(&costs).is_err() {
                break;
            }
        }
        let (x, fx) = self
            .best
            .clone()
            .unwrap_or((self.mean.clone(), f64::INFINITY));
        (x, fx, evals)
    }
}
