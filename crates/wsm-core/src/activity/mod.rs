//! The screw-driving activity: timeline and references, costs, analysis series, and the
//! evaluation that runs it in physics under the whole-body controller.

pub mod analysis;
pub mod costs;
pub mod diagnostics;
pub mod evaluate;
mod observers;
mod schedule;
pub mod series;
pub mod stance;
pub mod timeline;
pub mod world;

pub use costs::{CostAccumulator, Costs, Termination};
pub use evaluate::{EvalOptions, Outcome, evaluate, params_from_genome};
pub use series::TimeSeries;
pub use timeline::{ControlledFrame, Phase, Timeline};
