//! # wsm — Workstation Suitability Maps
//!
//! Does a workstation suit the *whole population* of its future workers? For every
//! morphology (height × BMI) a physics-based virtual human performs the activity under a
//! QP whole-body controller, Multi-Task MAP-Elites tunes the controller per morphology,
//! and the result is a suitability map.
//!
//! Data flows one way: scenario → model ([`dhm`]) → controller ([`wbc`]) → simulation →
//! costs → optimiser ([`mtme`]) → outputs. This crate holds the application layer —
//! scenarios, the activity in physics, campaigns, reference verdicts and every output —
//! behind the `wsm` command-line tool (the repository's root package) and the Python
//! package (`crates/wsm-py`). docs/architecture.md maps where each concern lives.

pub use dhm;
pub use mtme;
pub use wbc;

pub mod activity;
pub mod assets;
pub mod campaign;
pub mod convergence;
pub mod error;
pub mod human_summary;
pub mod labels;
pub mod outputs;
pub mod physics;
pub mod population;
pub mod progress;
pub mod reba;
pub mod recording;
pub mod reference;
pub mod report;
pub mod results;
pub mod scenario;
pub mod statics;
pub mod sweep;

pub use error::Error;
