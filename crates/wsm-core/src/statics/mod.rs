//! Statics per morphology: can this worker hold the tool tip on each hole at rest, and
//! if not, is it provably impossible?
//!
//! Two different answers per cell of the grid ([`CellStatics`]):
//! * a **bound valid for every configuration** ([`bound`]): when it shows the tip can
//!   never come within the C_perf tolerance of the holes, the cell is
//!   [`StaticVerdict::ProvenUnable`], with the deciding [`Factor`] and the margin;
//! * the **best static posture found** ([`posture`], a local search from several
//!   standing starts), checked independently ([`check`]): when it passes every check the
//!   cell is [`StaticVerdict::ReachableAtRest`], else [`StaticVerdict::Open`].
//!
//! docs/method.md §8.13 states what is proven.

pub mod bound;
pub mod check;
pub mod model;
pub mod posture;
pub mod qp;

use nalgebra::{DVector, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use bound::{ReachBound, reach_bound};
pub use check::{PostureCheck, check_posture};
pub use model::StaticsModel;

use crate::scenario::Scenario;

/// Errors of the statics.
#[derive(Debug, thiserror::Error)]
pub enum StaticsError {
    /// The human model could not be built or lacks a frame the statics need.
    #[error("statics: {0}")]
    Model(String),
}

/// What decides that a posture fails, or that a cell is proven unable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Factor {
    /// The tool tip cannot reach the hole (or the axis cannot align).
    Reach,
    /// The soles are not flat on the ground or outside the stance ranges.
    Stance,
    /// The centre of mass is not over the support polygon.
    Balance,
    /// A static joint torque exceeds its capacity.
    Strength,
    /// A lower-body segment is inside the belt.
    BeltCollision,
    /// A joint is outside its range of motion.
    JointLimit,
}

impl Factor {
    /// A short name (`reach`, `balance`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            Factor::Reach => "reach",
            Factor::Stance => "stance",
            Factor::Balance => "balance",
            Factor::Strength => "strength",
            Factor::BeltCollision => "belt collision",
            Factor::JointLimit => "joint limit",
        }
    }
}

/// The static verdict of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticVerdict {
    /// No behaviour can meet C_perf: a bound holds for every configuration.
    ProvenUnable,
    /// A static posture holds the tip on every hole with one stance, every check passed.
    ReachableAtRest,
    /// Neither: the search found no posture at rest and no bound excludes one.
    Open,
}

impl StaticVerdict {
    /// `proven_unable`, `reachable_at_rest`, `open`.
    pub fn as_str(self) -> &'static str {
        match self {
            StaticVerdict::ProvenUnable => "proven_unable",
            StaticVerdict::ReachableAtRest => "reachable_at_rest",
            StaticVerdict::Open => "open",
        }
    }
}

/// The best static posture found for a cell: one stance, one configuration per hole.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticPosture {
    /// Feet parameters (δx, δy, x_root, y_root) [m].
    pub feet: [f64; 4],
    /// Configuration (q, nq) per hole.
    pub q: Vec<Vec<f64>>,
    /// The check of each configuration.
    pub checks: Vec<PostureCheck>,
}

impl StaticPosture {
    /// Smallest CoM margin over the holes [m].
    pub fn com_margin(&self) -> f64 {
        self.checks
            .iter()
            .map(|c| c.com_margin)
            .fold(f64::INFINITY, f64::min)
    }

    /// Largest static torque ratio over the holes and its DoF (`None`: unbalanced).
    pub fn torque_ratio(&self) -> Option<(f64, &str)> {
        let mut out: Option<(f64, &str)> = Some((0.0, ""));
        for c in &self.checks {
            match (c.torque_ratio, out) {
                (Some(r), Some((best, _))) if r > best => out = Some((r, &c.torque_dof)),
                (None, _) => return None,
                _ => {}
            }
        }
        out
    }

    /// The factors the posture fails over all holes (empty: at rest).
    pub fn failures(&self, scenario: &Scenario) -> Vec<Factor> {
        let mut out: Vec<Factor> = Vec::new();
        for f in self.checks.iter().flat_map(|c| c.failures(scenario)) {
            if !out.contains(&f) {
                out.push(f);
            }
        }
        out
    }

    fn score(&self, scenario: &Scenario) -> (usize, f64) {
        let tip: f64 = self.checks.iter().map(|c| c.tip_error).sum();
        (self.failures(scenario).len(), tip)
    }
}

/// The statics of one morphology.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellStatics {
    /// The morphology.
    pub height_m: f64,
    /// BMI [kg/m²].
    pub bmi: f64,
    /// Sex.
    pub sex: dhm::Sex,
    /// The verdict.
    pub verdict: StaticVerdict,
    /// Proven unable: the deciding factor; open: the first factor the best posture fails.
    pub factor: Option<Factor>,
    /// Proven unable: how far the least possible mean tip error exceeds ε_p [m].
    pub margin: Option<f64>,
    /// The reach bound of each hole.
    pub bounds: Vec<ReachBound>,
    /// The best posture found (none when every start failed to stand).
    pub posture: Option<StaticPosture>,
}

impl CellStatics {
    /// One sentence for a designer, e.g. "reachable at rest with the CoM 21 mm inside the
    /// support polygon and right_shoulder_flexion at 61 % of capacity".
    pub fn sentence(&self) -> String {
        match self.verdict {
            StaticVerdict::ProvenUnable => format!(
                "proven unable ({}): the tool tip stays at least {:.0} mm beyond ε_p from the holes in every posture",
                self.factor.map_or("reach", Factor::as_str),
                self.margin.unwrap_or(0.0) * 1e3
            ),
            StaticVerdict::ReachableAtRest => {
                let p = self.posture.as_ref();
                let com = p.map_or(0.0, |p| p.com_margin());
                let (r, dof) = p.and_then(|p| p.torque_ratio()).unwrap_or((0.0, ""));
                format!(
                    "reachable at rest with the CoM {:.0} mm inside the support polygon and {} at {:.0} % of capacity",
                    com * 1e3,
                    dof.replace('_', " "),
                    r * 1e2
                )
            }
            StaticVerdict::Open => format!(
                "open: no static posture found ({} fails), none proven impossible",
                self.factor.map_or("every start", Factor::as_str)
            ),
        }
    }
}

/// The candidate stances of the posture search: the scenario's seeds' feet, then the
/// feet nearest the holes, then the centre of the ranges (each clipped to the ranges).
pub fn candidate_stances(scenario: &Scenario) -> Vec<[f64; 4]> {
    let r = model::feet_ranges(scenario);
    let clip = |f: [f64; 4]| -> [f64; 4] { std::array::from_fn(|i| f[i].clamp(r[i][0], r[i][1])) };
    let centre: [f64; 4] = std::array::from_fn(|i| 0.5 * (r[i][0] + r[i][1]));
    let mut out = Vec::new();
    for s in &scenario.search.seeds {
        let get = |k: &str, i: usize| s.values.get(k).copied().unwrap_or(centre[i]);
        out.push(clip([
            get("feet_dx", 0),
            get("feet_dy", 1),
            get("feet_x_root", 2),
            get("feet_y_root", 3),
        ]));
    }
    let n = scenario.holes.len().max(1) as f64;
    let hole: Vector3<f64> = scenario
        .holes
        .iter()
        .map(|h| Vector3::from(h.position))
        .sum::<Vector3<f64>>()
        / n;
    let o = scenario.stance.origin;
    // Close to the belt, the right foot behind, the midpoint left of the holes (the
    // tool is in the right hand).
    out.push(clip([0.2, 0.3, r[2][1] - 0.15, hole.y - o[1] + 0.2]));
    out.push(centre);
    out
}

/// Searches one stance: all holes in order, then in reverse order, the feet held after
/// the first hole. Returns the better of the two postures.
fn search_stance(sm: &StaticsModel, scenario: &Scenario, feet: [f64; 4]) -> Option<StaticPosture> {
    let q0 = posture::standing_start(sm, scenario, feet)?;
    let n = scenario.holes.len();
    let orders: Vec<Vec<usize>> = vec![(0..n).collect(), (0..n).rev().collect()];
    let mut best: Option<StaticPosture> = None;
    for order in orders.iter().take(if n > 1 { 2 } else { 1 }) {
        let mut qs: Vec<Option<DVector<f64>>> = vec![None; n];
        let mut held = None;
        let mut start = q0.clone();
        for &h in order {
            let q = posture::solve_hole(sm, scenario, h, &start, held);
            if held.is_none() {
                let mut d = dhm::Data::new(&sm.model);
                dhm::forward_kinematics(&sm.model, &mut d, &q);
                held = Some(sm.sole_placements(&d).map(|p| p.translation.vector));
            }
            start = q.clone();
            qs[h] = Some(q);
        }
        let qs: Vec<DVector<f64>> = qs.into_iter().flatten().collect();
        let checks: Vec<PostureCheck> = (0..n)
            .map(|h| check_posture(sm, scenario, h, &qs[h]))
            .collect();
        let p = StaticPosture {
            feet: checks.first().map_or(feet, |c| c.feet),
            q: qs.iter().map(|q| q.iter().copied().collect()).collect(),
            checks,
        };
        let done = p.failures(scenario).is_empty();
        if best
            .as_ref()
            .is_none_or(|b| p.score(scenario) < b.score(scenario))
        {
            best = Some(p);
        }
        if done {
            break;
        }
    }
    best
}

/// The statics of one morphology.
pub fn cell_statics(
    scenario: &Scenario,
    morphology: &dhm::Morphology,
) -> Result<CellStatics, StaticsError> {
    let sm = StaticsModel::new(scenario, morphology)?;
    let bounds: Vec<ReachBound> = (0..scenario.holes.len())
        .map(|h| reach_bound(&sm, scenario, h))
        .collect();
    let least = bound::least_mean_error(&bounds);
    let mut cell = CellStatics {
        height_m: morphology.height_m,
        bmi: morphology.bmi,
        sex: morphology.sex,
        verdict: StaticVerdict::Open,
        factor: None,
        margin: None,
        bounds,
        posture: None,
    };
    if least > scenario.thresholds.eps_p {
        cell.verdict = StaticVerdict::ProvenUnable;
        cell.factor = Some(Factor::Reach);
        cell.margin = Some(least - scenario.thresholds.eps_p);
        return Ok(cell);
    }
    for feet in candidate_stances(scenario) {
        let Some(p) = search_stance(&sm, scenario, feet) else {
            continue;
        };
        let done = p.failures(scenario).is_empty();
        let better = cell
            .posture
            .as_ref()
            .is_none_or(|b| p.score(scenario) < b.score(scenario));
        if better {
            cell.posture = Some(p);
        }
        if done {
            break;
        }
    }
    match cell.posture.as_ref().map(|p| p.failures(scenario)) {
        Some(f) if f.is_empty() => cell.verdict = StaticVerdict::ReachableAtRest,
        Some(f) => cell.factor = f.first().copied(),
        None => cell.factor = Some(Factor::Stance),
    }
    Ok(cell)
}

/// The statics of every morphology of the scenario, in task order (in parallel; each
/// cell is independent, so the result does not depend on the thread count).
pub fn static_map(scenario: &Scenario) -> Result<Vec<CellStatics>, StaticsError> {
    scenario
        .morphologies()
        .par_iter()
        .map(|m| cell_statics(scenario, m))
        .collect()
}
