//! Random sampling helpers on the crate's single generator type.
//!
//! Every optimiser owns one [`ChaCha8Rng`] seeded from a `u64`; all draws go through the
//! functions below so that the sequence of draws (hence the campaign) is fully determined
//! by the seed. Gaussian draws use the Box–Muller transform (one normal per two uniforms,
//! no cached spare, so the generator is the only state).

use rand::RngExt;
use rand::SeedableRng;
pub use rand_chacha::ChaCha8Rng;

/// A generator seeded from a `u64` (`ChaCha8Rng::seed_from_u64`).
pub fn rng_from_seed(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A uniform draw in `[0, 1)`.
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// A standard normal draw (Box–Muller).
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - uniform(rng); // (0, 1]: ln is finite
    let u2 = uniform(rng);
    (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
}

/// A uniform index in `0..n` (`n > 0`).
pub fn index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    debug_assert!(n > 0);
    // Sample through u64 so the draw does not depend on the platform's usize width.
    rng.random_range(0..n as u64) as usize
}

/// A uniform genome in `[0, 1)^dim`.
pub fn uniform_genome(rng: &mut ChaCha8Rng, dim: usize) -> Vec<f64> {
    (0..dim).map(|_| uniform(rng)).collect()
}
