//! The reach bound: how close the tool tip can ever come to a hole, for every
//! configuration of the body (at rest or moving), given where the feet stand.
//!
//! Every joint of the model is revolute about its own origin, so the origin of a link
//! moves rigidly with its parent: the distance between a link's origin and its parent's
//! is the fixed length |placement.translation|. Along the tree path from a sole frame to
//! the right hand, then to the tool tip, the triangle inequality gives
//! |tip − sole| ≤ R_sole = Σ (edge lengths) + |grip| + grasp_tolerance + |tip_offset|
//! (the grasp welds the handle within `grasp_tolerance` of the grip frame, in any
//! orientation). The sole frame lies in a box: the stance ranges grown by
//! [`SLIDE_ALLOWANCE`] horizontally, the ground to `foot_lift` vertically, cut at the belt's
//! front edge (a sole centre inside the belt box means a foot inside the belt). Hence
//! dist(tip, hole) ≥ dist(hole, box) − R_sole, for each sole: the *reach gap* of the hole
//! is the larger of the two. docs/method.md §8.13 proves the step from gaps to C_perf.

use dhm::{LinkId, Model};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::model::{StaticsModel, belt_box, point_box_distance};
use crate::scenario::Scenario;

/// How far a sole may slide from where the stance put it, in the bound [m].
pub const SLIDE_ALLOWANCE: f64 = 0.05;

/// The reach bound of one hole.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReachBound {
    /// Longest possible distance from each sole frame (left, right) to the tool tip [m].
    pub reach: [f64; 2],
    /// Distance of the hole from the region of each sole frame [m].
    pub distance: [f64; 2],
    /// Smallest possible tip-to-hole distance over every configuration [m] (0 when the
    /// bound cannot exclude the hole).
    pub gap: f64,
}

fn path_to_root(model: &Model, mut link: LinkId) -> Vec<LinkId> {
    let mut out = vec![link];
    while let Some(p) = model.links[link].parent {
        out.push(p);
        link = p;
    }
    out
}

/// Σ of the fixed edge lengths on the tree path between two links. At the common
/// ancestor the two children's origins are both fixed in its frame: their distance is
/// one edge.
fn path_length(model: &Model, a: LinkId, b: LinkId) -> f64 {
    let (pa, pb) = (path_to_root(model, a), path_to_root(model, b));
    let common = pa.iter().find(|l| pb.contains(l)).copied().unwrap_or(0);
    let below =
        |p: &[LinkId]| -> Vec<LinkId> { p.iter().take_while(|&&l| l != common).copied().collect() };
    let (ba, bb) = (below(&pa), below(&pb));
    let t = |l: LinkId| model.links[l].placement.translation.vector;
    let edges = |p: &[LinkId]| -> f64 { p.iter().map(|&l| t(l).norm()).sum() };
    match (ba.split_last(), bb.split_last()) {
        (Some((&ta, ra)), Some((&tb, rb))) => edges(ra) + edges(rb) + (t(ta) - t(tb)).norm(),
        _ => edges(&ba) + edges(&bb),
    }
}

/// The longest sole-to-tip distance of each sole (left, right).
pub fn sole_reach(sm: &StaticsModel, scenario: &Scenario) -> [f64; 2] {
    let model = &sm.model;
    let grip = model
        .frame_id("right_grip")
        .map(|g| model.frames[g].placement.translation.vector.norm())
        .unwrap_or(0.0);
    let tool =
        grip + scenario.thresholds.grasp_tolerance + Vector3::from(scenario.tool.tip_offset).norm();
    sm.soles.map(|f| {
        let fr = &model.frames[f];
        fr.placement.translation.vector.norm() + path_length(model, fr.link, sm.hand_link) + tool
    })
}

/// The boxes the left and right sole frames stay in (min, max corners, world).
pub fn sole_regions(scenario: &Scenario) -> [(Vector3<f64>, Vector3<f64>); 2] {
    let s = &scenario.search;
    let o = scenario.stance.origin;
    let half = |r: [f64; 2]| [0.5 * r[0], 0.5 * r[1]];
    let (hx, hy) = (half(s.feet_dx), half(s.feet_dy));
    let lift = scenario.thresholds.foot_lift;
    let (belt_lo, belt_hi) = belt_box(scenario);
    // left = mid + half, right = mid − half.
    [1.0, -1.0].map(|sign: f64| {
        let span = |mid: [f64; 2], h: [f64; 2], origin: f64| {
            let (a, b) = if sign > 0.0 {
                (mid[0] + h[0], mid[1] + h[1])
            } else {
                (mid[0] - h[1], mid[1] - h[0])
            };
            (origin + a - SLIDE_ALLOWANCE, origin + b + SLIDE_ALLOWANCE)
        };
        let (x0, mut x1) = span(s.feet_x_root, hx, o[0]);
        let (y0, y1) = span(s.feet_y_root, hy, o[1]);
        if y0 >= belt_lo.y && y1 <= belt_hi.y {
            x1 = x1.min(belt_lo.x);
        }
        (
            Vector3::new(x0, y0, -1e-3),
            Vector3::new(x1.max(x0), y1, lift),
        )
    })
}

/// The reach bound of hole `hole`.
pub fn reach_bound(sm: &StaticsModel, scenario: &Scenario, hole: usize) -> ReachBound {
    let reach = sole_reach(sm, scenario);
    let p = Vector3::from(scenario.holes[hole].position);
    let regions = sole_regions(scenario);
    let distance = [0, 1].map(|k| point_box_distance(&p, &regions[k].0, &regions[k].1));
    let gap = (0..2).map(|k| distance[k] - reach[k]).fold(0.0, f64::max);
    ReachBound {
        reach,
        distance,
        gap,
    }
}

/// The smallest mean tip error over the hold steps any behaviour can have, from the
/// holes' gaps: every hold step of hole h has an error ≥ gap_h, and the holds are
/// `n` equal phases, so the mean is ≥ the mean of the gaps.
pub fn least_mean_error(bounds: &[ReachBound]) -> f64 {
    if bounds.is_empty() {
        return 0.0;
    }
    bounds.iter().map(|b| b.gap).sum::<f64>() / bounds.len() as f64
}
