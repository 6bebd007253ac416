//! Synthetic multi-task problems for tests and benchmarks.
//!
//! * [`PlanarArm`]: the multi-task planar arm of Mouret & Maguire (GECCO 2020) and
//!   pymap_elites' `multitask_arm.py` — tasks are arm morphologies.
//! * [`MultiSphere`]: a fast shifted-sphere family, one optimum per task.

mod arm;
mod sphere;

pub use arm::{ArmMeta, PlanarArm, PlanarArmConfig};
pub use sphere::{MultiSphere, grid_coords};
