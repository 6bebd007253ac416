//! Shared helpers of the dhm integration tests: humans and random states
//! ([`dhm::sampling`]).

#![allow(dead_code)]

use dhm::{Model, Morphology, Sex, build_human};
use nalgebra::DVector;

pub use dhm::sampling::SplitMix64 as Rng;

/// The worker of height `h` and BMI `bmi` (male tables).
pub fn human(h: f64, bmi: f64) -> Model {
    build_human(&Morphology::new(h, bmi, Sex::Male).unwrap()).unwrap()
}

/// The three reference morphologies of the tests.
pub fn reference_humans() -> Vec<Model> {
    vec![human(1.50, 16.0), human(1.75, 24.0), human(1.95, 34.0)]
}

/// Random configuration ([`dhm::sampling::random_configuration`]).
pub fn random_q(model: &Model, rng: &mut Rng) -> DVector<f64> {
    dhm::sampling::random_configuration(model, rng)
}

/// Random velocity in [−scale, scale] ([`dhm::sampling::random_velocity`]).
pub fn random_v(model: &Model, rng: &mut Rng, scale: f64) -> DVector<f64> {
    dhm::sampling::random_velocity(model, rng, scale)
}
