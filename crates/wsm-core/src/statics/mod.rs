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

pub mod balance;
pub mod bound;
pub mod check;
pub mod model;
pub mod posture;
pub mod qp;

use nalgebra::{DVector, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use balance::{BalanceBound, balance_bound};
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

    /// Keeps `p` in `best` when it scores lower (fewer failed checks, then a smaller tip
    /// error) or `best` is empty; returns whether `p` passes every check (the search can
    /// stop).
    fn keep_better(
        best: &mut Option<StaticPosture>,
        p: StaticPosture,
        scenario: &Scenario,
    ) -> bool {
        let done = p.failures(scenario).is_empty();
        if best
            .as_ref()
            .is_none_or(|b| p.score(scenario) < b.score(scenario))
        {
            *best = Some(p);
        }
        done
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
    /// Proven unable: by how much the bound excludes the cell [m] (reach: the least
    /// possible mean tip error beyond ε_p; balance: the least possible distance of the CoM
    /// beyond the support polygon).
    pub margin: Option<f64>,
    /// Proven unable: whether the proof holds for every motion (the reach bound against
    /// C_perf), not only for postures at rest (the balance bound, or the reach bound of
    /// one hole against the static tip tolerance).
    #[serde(default)]
    pub proven_in_motion: bool,
    /// The reach bound of each hole.
    pub bounds: Vec<ReachBound>,
    /// The balance bound of each hole.
    #[serde(default)]
    pub balance: Vec<BalanceBound>,
    /// The best posture found (none when every start failed to stand).
    pub posture: Option<StaticPosture>,
}

impl CellStatics {
    /// Whether the statics prove that no behaviour of this worker can meet C_perf (the
    /// reach bound against ε_p): a campaign spends no evaluation on it.
    pub fn proven_in_every_motion(&self) -> bool {
        self.verdict == StaticVerdict::ProvenUnable && self.proven_in_motion
    }

    /// One sentence for a designer, e.g. "reachable at rest with the CoM 21 mm inside the
    /// support polygon and right_shoulder_flexion at 61 % of capacity".
    pub fn sentence(&self) -> String {
        match self.verdict {
            StaticVerdict::ProvenUnable => {
                let mm = self.margin.unwrap_or(0.0) * 1e3;
                match (self.factor, self.proven_in_motion) {
                    (Some(Factor::Balance), _) => format!(
                        "proven unable at rest (balance): with the tool tip on a hole the CoM is at least {mm:.0} mm beyond the support polygon in every posture"
                    ),
                    (_, true) => format!(
                        "proven unable (reach): the mean tool-tip error exceeds ε_p by at least {mm:.0} mm in every motion"
                    ),
                    (_, false) => format!(
                        "proven unable at rest (reach): the tool tip stays at least {mm:.0} mm from a hole in every posture"
                    ),
                }
            }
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
    let tried = if n > 1 { 2 } else { 1 };
    for order in orders.iter().take(tried) {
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
        if StaticPosture::keep_better(&mut best, p, scenario) {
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
    cell_statics_from(scenario, morphology, None)
}

/// The statics of one morphology, the posture search trying the stance `neighbour` (a
/// neighbouring cell's stance at rest) first. The order of the work: the reach bound
/// (cheap; a proof for every motion, or at rest for one hole), then the posture search,
/// then, only when no posture at rest was found, the balance bound (a posture that passes
/// every check is balanced, so the bound cannot exclude it: computing it would be waste).
pub fn cell_statics_from(
    scenario: &Scenario,
    morphology: &dhm::Morphology,
    neighbour: Option<[f64; 4]>,
) -> Result<CellStatics, StaticsError> {
    let sm = StaticsModel::new(scenario, morphology)?;
    let bounds: Vec<ReachBound> = (0..scenario.holes.len())
        .map(|h| reach_bound(&sm, scenario, h))
        .collect();
    let least = bound::least_mean_error(&bounds);
    let worst_gap = bounds.iter().map(|b| b.gap).fold(0.0, f64::max);
    let mut cell = CellStatics {
        height_m: morphology.height_m,
        bmi: morphology.bmi,
        sex: morphology.sex,
        verdict: StaticVerdict::Open,
        factor: None,
        margin: None,
        proven_in_motion: false,
        bounds,
        balance: Vec::new(),
        posture: None,
    };
    let prove = |cell: &mut CellStatics, factor: Factor, margin: f64, in_motion: bool| {
        cell.verdict = StaticVerdict::ProvenUnable;
        cell.factor = Some(factor);
        cell.margin = Some(margin);
        cell.proven_in_motion = in_motion;
    };
    // The proofs, strongest first: every motion (reach against C_perf), then at rest.
    if least > scenario.thresholds.eps_p {
        prove(
            &mut cell,
            Factor::Reach,
            least - scenario.thresholds.eps_p,
            true,
        );
        return Ok(cell);
    }
    if worst_gap > check::TIP_TOLERANCE {
        prove(
            &mut cell,
            Factor::Reach,
            worst_gap - check::TIP_TOLERANCE,
            false,
        );
        return Ok(cell);
    }
    cell.posture = best_posture(&sm, scenario, neighbour);
    match cell.posture.as_ref().map(|p| p.failures(scenario)) {
        Some(f) if f.is_empty() => {
            cell.verdict = StaticVerdict::ReachableAtRest;
            return Ok(cell);
        }
        Some(f) => cell.factor = f.first().copied(),
        None => cell.factor = Some(Factor::Stance),
    }
    cell.balance = (0..scenario.holes.len())
        .map(|h| balance_bound(&sm, scenario, h))
        .collect();
    let worst_balance = (cell.balance.iter())
        .map(|b| b.gap)
        .fold(f64::NEG_INFINITY, f64::max);
    if worst_balance > 0.0 {
        prove(&mut cell, Factor::Balance, worst_balance, false);
    }
    Ok(cell)
}

/// The stances the posture search tries, in order: `neighbour` (a neighbouring cell's
/// stance at rest) first, then [`candidate_stances`] without those within 1 mm of one
/// already listed. Each stance is `[dx, dy, x_root, y_root]` [m].
fn stance_order(scenario: &Scenario, neighbour: Option<[f64; 4]>) -> Vec<[f64; 4]> {
    let mut stances: Vec<[f64; 4]> = neighbour.into_iter().collect();
    for f in candidate_stances(scenario) {
        let near = |g: &[f64; 4]| (0..4).all(|k| (g[k] - f[k]).abs() < 1e-3);
        if !stances.iter().any(near) {
            stances.push(f);
        }
    }
    stances
}

/// The best static posture found from the stances of [`stance_order`]: the first that
/// passes every check, else the one of least [`StaticPosture::score`] (`None`: the search
/// converged from no stance).
fn best_posture(
    sm: &StaticsModel,
    scenario: &Scenario,
    neighbour: Option<[f64; 4]>,
) -> Option<StaticPosture> {
    let mut best: Option<StaticPosture> = None;
    for feet in stance_order(scenario, neighbour) {
        let Some(p) = search_stance(sm, scenario, feet) else {
            continue;
        };
        if StaticPosture::keep_better(&mut best, p, scenario) {
            break;
        }
    }
    best
}

/// The statics of every morphology of the scenario, in task order. The rows of the grid
/// (one sex and height, BMIs in order) run in parallel; along a row each cell's posture
/// search first tries the stance at rest of the cell before it (a warm start). Each row
/// is computed alone, in a fixed order, so the result does not depend on the thread
/// count.
pub fn static_map(scenario: &Scenario) -> Result<Vec<CellStatics>, StaticsError> {
    let morphologies = scenario.morphologies();
    let mut rows: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, m) in morphologies.iter().enumerate() {
        match rows.last_mut() {
            Some(r)
                if {
                    let p = &morphologies[r.end - 1];
                    p.sex == m.sex && p.height_m == m.height_m
                } =>
            {
                r.end = i + 1
            }
            _ => rows.push(i..i + 1),
        }
    }
    let cells: Vec<Vec<CellStatics>> = rows
        .par_iter()
        .map(|r| {
            let mut out = Vec::with_capacity(r.len());
            let mut stance: Option<[f64; 4]> = None;
            for m in &morphologies[r.clone()] {
                let c = cell_statics_from(scenario, m, stance)?;
                if c.verdict == StaticVerdict::ReachableAtRest {
                    stance = c.posture.as_ref().map(|p| p.feet);
                }
                out.push(c);
            }
            Ok(out)
        })
        .collect::<Result<_, StaticsError>>()?;
    Ok(cells.into_iter().flatten().collect())
}

/// The statics of one hole of one morphology (a row of `reach.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HoleStatics {
    /// The hole's name.
    pub hole: String,
    /// The verdict for this hole alone: proven unable at rest (its reach gap beyond the
    /// tip tolerance, or its balance gap), reachable at rest (this hole's posture passes
    /// every check), else open.
    pub verdict: StaticVerdict,
    /// The deciding factor (proven) or the first failed check (open).
    pub factor: Option<Factor>,
    /// Proven: the bound's margin [m].
    pub margin: Option<f64>,
    /// The reach gap [m].
    pub reach_gap: f64,
    /// The balance gap [m] (> 0: proven unable at rest).
    pub balance_gap: f64,
    /// The check of the best posture found for this hole.
    pub check: Option<PostureCheck>,
}

impl CellStatics {
    /// The statics of each hole ([`HoleStatics`]), in the scenario's order.
    pub fn holes(&self, scenario: &Scenario) -> Vec<HoleStatics> {
        (0..scenario.holes.len())
            .map(|h| {
                let reach_gap = self.bounds.get(h).map_or(0.0, |b| b.gap);
                let balance_gap = self.balance.get(h).map_or(f64::NEG_INFINITY, |b| b.gap);
                let check = self.posture.as_ref().and_then(|p| p.checks.get(h)).cloned();
                let (verdict, factor, margin) = if reach_gap > check::TIP_TOLERANCE {
                    let m = reach_gap - check::TIP_TOLERANCE;
                    (StaticVerdict::ProvenUnable, Some(Factor::Reach), Some(m))
                } else if balance_gap > 0.0 {
                    let m = balance_gap;
                    (StaticVerdict::ProvenUnable, Some(Factor::Balance), Some(m))
                } else {
                    match check.as_ref().map(|c| c.failures(scenario)) {
                        Some(f) if f.is_empty() => (StaticVerdict::ReachableAtRest, None, None),
                        Some(f) => (StaticVerdict::Open, f.first().copied(), None),
                        None => (StaticVerdict::Open, Some(Factor::Stance), None),
                    }
                };
                HoleStatics {
                    hole: scenario.holes[h].name.clone(),
                    verdict,
                    factor,
                    margin,
                    reach_gap,
                    balance_gap,
                    check,
                }
            })
            .collect()
    }
}

/// The static map of a scenario: every morphology's [`CellStatics`], in task order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticMap {
    /// The scenario's name.
    pub scenario: String,
    /// ε_p of C_perf [m].
    pub eps_p: f64,
    /// The holes' names.
    pub holes: Vec<String>,
    /// The grid per sex: (sex, heights, BMIs); the cells are in this order.
    pub grids: Vec<(dhm::Sex, Vec<f64>, Vec<f64>)>,
    /// One per morphology, sex by sex, height-major then BMI.
    pub cells: Vec<CellStatics>,
    /// Wall time of the computation [s].
    pub seconds: f64,
}

impl StaticMap {
    /// Computes the static map of `scenario` on `threads` threads (0: every core; the
    /// result does not depend on it).
    pub fn compute(scenario: &Scenario, threads: usize) -> Result<Self, StaticsError> {
        let start = std::time::Instant::now();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(crate::campaign::thread_count(threads).0)
            .build()
            .map_err(|e| StaticsError::Model(format!("thread pool: {e}")))?;
        let cells = pool.install(|| static_map(scenario))?;
        let grids = (scenario.population.sexes().into_iter())
            .map(|sex| {
                let (h, b) = scenario.population.grid(sex);
                (sex, h, b)
            })
            .collect();
        Ok(StaticMap {
            scenario: scenario.scenario.name.clone(),
            eps_p: scenario.thresholds.eps_p,
            holes: scenario.holes.iter().map(|h| h.name.clone()).collect(),
            grids,
            cells,
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// The cell of a morphology (nearest height and BMI within 1e-9 of the grid).
    pub fn cell(&self, height_m: f64, bmi: f64, sex: dhm::Sex) -> Option<&CellStatics> {
        self.cells.iter().find(|c| {
            c.sex == sex && (c.height_m - height_m).abs() < 1e-9 && (c.bmi - bmi).abs() < 1e-9
        })
    }

    /// How many cells have each verdict: (proven unable, reachable at rest, open).
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = |v: StaticVerdict| self.cells.iter().filter(|c| c.verdict == v).count();
        (
            n(StaticVerdict::ProvenUnable),
            n(StaticVerdict::ReachableAtRest),
            n(StaticVerdict::Open),
        )
    }
}
