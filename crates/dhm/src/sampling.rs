//! Deterministic sampling of model states, for tests, benchmarks and studies that need
//! reproducible "random" configurations without a random-number crate.

use nalgebra::{DVector, UnitQuaternion, Vector3};

use crate::model::Model;

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny deterministic generator; the same seed
/// gives the same draws on every platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

/// A random configuration q (`model.nq()`): pelvis at x, y uniform in [−1, 1] m and z in
/// [0.5, 1.5] m, its orientation a rotation vector uniform in [−2, 2]³ rad, every joint
/// uniform within its limits. Draw order: x, y, z, the rotation vector, the joints.
pub fn random_configuration(model: &Model, rng: &mut SplitMix64) -> DVector<f64> {
    let mut q = model.neutral.clone();
    q[0] = rng.range(-1.0, 1.0);
    q[1] = rng.range(-1.0, 1.0);
    q[2] = rng.range(0.5, 1.5);
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
    ));
    let c = r.quaternion().coords;
    for k in 0..4 {
        q[3 + k] = c[k];
    }
    for d in &model.dofs {
        q[d.idx_q] = rng.range(d.lower, d.upper);
    }
    q
}

/// A random velocity ν (`model.nv()`), every component uniform in [−scale, scale].
pub fn random_velocity(model: &Model, rng: &mut SplitMix64, scale: f64) -> DVector<f64> {
    DVector::from_fn(model.nv(), |_, _| rng.range(-scale, scale))
}
