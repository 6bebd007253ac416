//! The human as the statics see it: the morphology's [`dhm::Model`] holding the tool in
//! the right hand (the handle frame on the grip frame, the 2 kg payload at the tool's
//! centre of mass, a `tool_tip` frame), and the geometry of the stance and the belt.

use dhm::{Data, FrameId, LinkId, Model, frame_placement};
use nalgebra::{Isometry3, Point3, Vector2, Vector3};

use super::StaticsError;
use crate::activity::world::tool_payload;
use crate::scenario::Scenario;

/// Name of the tool-tip frame the statics add to the model.
pub const TIP_FRAME: &str = "tool_tip";

/// The morphology's model with the tool in hand, and the ids the statics use.
#[derive(Debug, Clone)]
pub struct StaticsModel {
    /// The model, tool payload included.
    pub model: Model,
    /// The tool tip frame.
    pub tip: FrameId,
    /// Left and right sole frames.
    pub soles: [FrameId; 2],
    /// The link of the right hand.
    pub hand_link: LinkId,
    /// The tool axis (grip → tip, unit) in the hand link frame.
    pub axis_local: Vector3<f64>,
    /// Per DoF: held still in the simulation (its torque is not the worker's).
    pub locked: Vec<bool>,
    /// Bodies that may not touch the belt (lower body).
    pub lower_bodies: Vec<usize>,
    /// Half length and half width of a sole [m].
    pub sole_half: (f64, f64),
}

impl StaticsModel {
    /// The model of `morphology` holding the scenario's tool with the design grasp: the
    /// tool's handle frame on the `right_grip` frame.
    pub fn new(scenario: &Scenario, morphology: &dhm::Morphology) -> Result<Self, StaticsError> {
        let mut model = dhm::build_human(morphology)
            .map_err(|e| StaticsError::Model(format!("{morphology:?}: {e}")))?;
        let missing = |n: &str| StaticsError::Model(format!("the model has no `{n}`"));
        let grip = model
            .frame_id("right_grip")
            .ok_or_else(|| missing("right_grip"))?;
        let hand = model
            .body_id("right_hand")
            .ok_or_else(|| missing("right_hand"))?;
        let grip_placement = model.frames[grip].placement;
        model.add_payload(hand, &tool_payload(scenario, &grip_placement));
        let t = Vector3::from(scenario.tool.tip_offset);
        let tip_placement = grip_placement * Isometry3::translation(t.x, t.y, t.z);
        let tip = model.add_frame(TIP_FRAME, hand, tip_placement);
        let soles = [
            model
                .frame_id("left_sole")
                .ok_or_else(|| missing("left_sole"))?,
            model
                .frame_id("right_sole")
                .ok_or_else(|| missing("right_sole"))?,
        ];
        let sole = model.sole.ok_or_else(|| missing("sole"))?;
        let locked = model
            .dofs
            .iter()
            .map(|d| scenario.simulation.locked_dofs.contains(&d.name))
            .collect();
        let lower_bodies = (0..model.bodies.len())
            .filter(|&b| model.bodies[b].segment.is_none_or(|s| s.is_lower_body()))
            .collect();
        Ok(StaticsModel {
            hand_link: model.bodies[hand].link,
            axis_local: grip_placement.rotation * t.normalize(),
            model,
            tip,
            soles,
            locked,
            lower_bodies,
            sole_half: (0.5 * sole.length, 0.5 * sole.width),
        })
    }

    /// World tool axis (unit) on the placements in `data`.
    pub fn tool_axis(&self, data: &Data) -> Vector3<f64> {
        data.rot[self.hand_link] * self.axis_local
    }

    /// World placements of the two soles on the placements in `data`.
    pub fn sole_placements(&self, data: &Data) -> [Isometry3<f64>; 2] {
        self.soles.map(|f| frame_placement(&self.model, data, f))
    }

    /// The eight sole corners (world, on the sole planes).
    pub fn sole_corners(&self, data: &Data) -> Vec<Vector3<f64>> {
        let (hl, hw) = self.sole_half;
        let mut out = Vec::with_capacity(8);
        for s in self.sole_placements(data) {
            for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)] {
                out.push((s * Point3::new(sx * hl, sy * hw, 0.0)).coords);
            }
        }
        out
    }
}

/// The feet parameters (δx, δy, x_root, y_root) of two sole positions (world), as
/// `activity::stance::feet_placements` defines them.
pub fn feet_parameters(scenario: &Scenario, left: &Vector3<f64>, right: &Vector3<f64>) -> [f64; 4] {
    let o = scenario.stance.origin;
    let mid = (left + right) * 0.5;
    let d = left - right;
    [d.x, d.y, mid.x - o[0], mid.y - o[1]]
}

/// The ranges of (δx, δy, x_root, y_root) the search uses.
pub fn feet_ranges(scenario: &Scenario) -> [[f64; 2]; 4] {
    let s = &scenario.search;
    [s.feet_dx, s.feet_dy, s.feet_x_root, s.feet_y_root]
}

/// The belt as an axis-aligned box (min corner, max corner).
pub fn belt_box(scenario: &Scenario) -> (Vector3<f64>, Vector3<f64>) {
    let c = &scenario.conveyor;
    (
        Vector3::new(c.front_x, c.center_y - 0.5 * c.length, 0.0),
        Vector3::new(c.front_x + c.depth, c.center_y + 0.5 * c.length, c.height),
    )
}

/// Distance from a point to an axis-aligned box (0 inside).
pub fn point_box_distance(p: &Vector3<f64>, lo: &Vector3<f64>, hi: &Vector3<f64>) -> f64 {
    let d = Vector3::from_fn(|i, _| (lo[i] - p[i]).max(0.0).max(p[i] - hi[i]));
    d.norm()
}

/// Convex hull of points in the plane (counter-clockwise, Andrew's monotone chain).
pub fn convex_hull(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let mut p: Vec<Vector2<f64>> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Vector2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vector2<f64>>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

/// The hull's edges as half-planes n·p ≤ b (n unit, outward).
pub fn hull_half_planes(hull: &[Vector2<f64>]) -> Vec<(Vector2<f64>, f64)> {
    (0..hull.len())
        .filter_map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            let e = b - a;
            let n = Vector2::new(e.y, -e.x);
            let l = n.norm();
            (l > 1e-12).then(|| (n / l, (n / l).dot(&a)))
        })
        .collect()
}

/// Signed margin of a point inside a convex polygon: the distance to the nearest edge
/// line, positive inside, negative outside.
pub fn polygon_margin(point: &Vector2<f64>, half_planes: &[(Vector2<f64>, f64)]) -> f64 {
    half_planes
        .iter()
        .map(|(n, b)| b - n.dot(point))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_and_margin_of_a_square() {
        let pts: Vec<Vector2<f64>> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]
            .iter()
            .map(|&(x, y)| Vector2::new(x, y))
            .collect();
        let hull = convex_hull(&pts);
        assert_eq!(hull.len(), 4);
        let hp = hull_half_planes(&hull);
        assert!((polygon_margin(&Vector2::new(0.5, 0.4), &hp) - 0.4).abs() < 1e-12);
        assert!((polygon_margin(&Vector2::new(1.2, 0.5), &hp) + 0.2).abs() < 1e-12);
    }
}
