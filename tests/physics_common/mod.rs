//! Shared helpers of the physics integration tests: deterministic randomness, humans,
//! random states.

#![allow(dead_code)]

use dhm::{Model, Morphology, Sex, build_human};
use nalgebra::DVector;

pub use dhm::sampling::SplitMix64 as Rng;

/// The worker of height `h` and BMI `bmi` (male tables).
pub fn human(h: f64, bmi: f64) -> Model {
    build_human(&Morphology::new(h, bmi, Sex::Male).unwrap()).unwrap()
}

/// Random configuration high in the air: [`dhm::sampling::random_configuration`] with
/// the pelvis at z = 3 m.
pub fn random_q(model: &Model, rng: &mut Rng) -> DVector<f64> {
    let mut q = dhm::sampling::random_configuration(model, rng);
    q[2] = 3.0;
    q
}

/// Random velocity in [−scale, scale].
pub fn random_v(model: &Model, rng: &mut Rng, scale: f64) -> DVector<f64> {
    dhm::sampling::random_velocity(model, rng, scale)
}
