//! Shared helpers of the physics integration tests: deterministic randomness, humans,
//! random states.

#![allow(dead_code)]

use dhm::{Model, Morphology, Sex, build_human};
use nalgebra::{DVector, UnitQuaternion, Vector3};

/// SplitMix64: deterministic, dependency-free test randomness.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

pub fn human(h: f64, bmi: f64) -> Model {
    build_human(&Morphology::new(h, bmi, Sex::Male).unwrap()).unwrap()
}

/// Random configuration high in the air: joints uniform within limits, random pelvis
/// orientation, pelvis at z = 3 m.
pub fn random_q(model: &Model, rng: &mut Rng) -> DVector<f64> {
    let mut q = model.neutral.clone();
    q[0] = rng.range(-1.0, 1.0);
    q[1] = rng.range(-1.0, 1.0);
    q[2] = 3.0;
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

pub fn random_v(model: &Model, rng: &mut Rng, scale: f64) -> DVector<f64> {
    DVector::from_fn(model.nv(), |_, _| rng.range(-scale, scale))
}
