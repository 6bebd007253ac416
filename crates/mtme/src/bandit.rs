//! UCB1 bandit choosing MTME's tournament size.
//!
//! Arms are tournament sizes; the reward of a pull is the number of archive improvements of
//! the batch per 100 candidates (`100 · improvements / batch size`), the normalisation of
//! pymap_elites (`multitask.py` divides by the batch size and multiplies the mean by 100;
//! its later version uses the raw count with batches of 100, which is the same). On this
//! scale UCB1's exploration term `sqrt(2 ln N / n)` is small against differences in mean
//! reward, so the bandit mostly exploits the best size after a few pulls of each.
//! Untried arms are pulled first (uniformly at random among them; pymap_elites draws among
//! all arms until each has been tried once); then the arm maximising
//! `mean_reward + sqrt(2 ln N / n_arm)` is pulled, ties going to the smaller size.

use serde::{Deserialize, Serialize};

use crate::sampling::{ChaCha8Rng, index};

/// A UCB1 bandit over a set of tournament sizes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ucb1 {
    arms: Vec<usize>,
    pulls: Vec<u64>,
    reward_sums: Vec<f64>,
}

impl Ucb1 {
    /// A bandit over `sizes` capped at `n_tasks`, deduplicated and sorted
    /// (for 100 tasks, `{1, 10, 50, 100, 500}` becomes `{1, 10, 50, 100}`).
    pub fn new(sizes: &[usize], n_tasks: usize) -> Self {
        let mut arms: Vec<usize> = sizes.iter().map(|&s| s.clamp(1, n_tasks.max(1))).collect();
        arms.sort_unstable();
        arms.dedup();
        if arms.is_empty() {
            arms.push(1);
        }
        let k = arms.len();
        Self {
            arms,
            pulls: vec![0; k],
            reward_sums: vec![0.0; k],
        }
    }

    /// The tournament sizes (arms).
    pub fn arms(&self) -> &[usize] {
        &self.arms
    }

    /// How many times each arm was pulled.
    pub fn pulls(&self) -> &[u64] {
        &self.pulls
    }

    /// Mean reward of each arm (`None` if never pulled).
    pub fn mean_rewards(&self) -> Vec<Option<f64>> {
        self.pulls
            .iter()
            .zip(&self.reward_sums)
            .map(|(&n, &s)| (n > 0).then(|| s / n as f64))
            .collect()
    }

    /// Chooses an arm; returns its index in [`Self::arms`].
    pub fn select(&self, rng: &mut ChaCha8Rng) -> usize {
        let untried: Vec<usize> = (0..self.arms.len())
            .filter(|&a| self.pulls[a] == 0)
            .collect();
        if !untried.is_empty() {
            return untried[index(rng, untried.len())];
        }
        let total: u64 = self.pulls.iter().sum();
        let ln_total = (total as f64).ln();
        let mut best = (0, f64::NEG_INFINITY);
        for a in 0..self.arms.len() {
            let n = self.pulls[a] as f64;
            let ucb = self.reward_sums[a] / n + (2.0 * ln_total / n).sqrt();
            if ucb > best.1 {
                best = (a, ucb);
            }
        }
        best.0
    }

    /// Records the reward of a pull of arm `arm` (an index in [`Self::arms`]).
    pub fn update(&mut self, arm: usize, reward: f64) {
        self.pulls[arm] += 1;
        self.reward_sums[arm] += if reward.is_finite() { reward } else { 0.0 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::rng_from_seed;

    #[test]
    fn arms_are_capped_and_deduplicated() {
        assert_eq!(
            Ucb1::new(&[1, 10, 50, 100, 500], 100).arms(),
            &[1, 10, 50, 100]
        );
        assert_eq!(Ucb1::new(&[1, 10, 50, 100, 500], 5).arms(), &[1, 5]);
    }

    #[test]
    fn tries_every_arm_then_exploits() {
        let mut b = Ucb1::new(&[1, 10, 50], 100);
        let mut rng = rng_from_seed(3);
        let mut seen = [false; 3];
        for _ in 0..3 {
            let a = b.select(&mut rng);
            assert!(!seen[a]);
            seen[a] = true;
            b.update(a, if a == 1 { 30.0 } else { 10.0 });
        }
        let mut count = [0; 3];
        for _ in 0..200 {
            let a = b.select(&mut rng);
            count[a] += 1;
            b.update(a, if a == 1 { 30.0 } else { 10.0 });
        }
        assert!(count[1] > 150, "{count:?}");
    }
}
