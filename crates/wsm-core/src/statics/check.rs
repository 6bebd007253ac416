//! The check of one static posture, from its configuration alone: the placements of the
//! soles, the tool tip and axis, the centre of mass against the support polygon, the joint
//! limits, the static joint torques (human + tool, the best split of the weight between
//! the feet) against τ_max, and the clearance of every lower-body collision shape from the
//! belt. A posture is *at rest* when every check passes ([`PostureCheck::failures`]).

use dhm::algorithms::kinematics::frame_position;
use dhm::{Data, Shape, frame_jacobian};
use nalgebra::{DVector, Matrix3xX, Matrix6xX, Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::Factor;
use super::model::{
    StaticsModel, belt_box, convex_hull, feet_parameters, feet_ranges, hull_half_planes,
    point_box_distance, polygon_margin,
};
use super::qp::DenseQp;
use crate::scenario::Scenario;

/// Tool tip within this distance of the hole [m].
pub const TIP_TOLERANCE: f64 = 0.005;
/// Soles on the ground within this height [m].
pub const SOLE_HEIGHT_TOLERANCE: f64 = 0.001;
/// Soles flat within this tilt [deg].
pub const SOLE_TILT_TOLERANCE_DEG: f64 = 0.5;
/// Joint angles within their limits up to this [rad].
pub const LIMIT_TOLERANCE: f64 = 1e-6;

/// What a posture achieves, measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PostureCheck {
    /// Largest sole height above or below the ground [m].
    pub sole_height: f64,
    /// Largest sole tilt or turn from flat and facing +x [deg].
    pub sole_tilt_deg: f64,
    /// (δx, δy, x_root, y_root) of the soles [m].
    pub feet: [f64; 4],
    /// Whether every feet parameter is inside the search range.
    pub feet_in_range: bool,
    /// Tool tip distance from the hole [m].
    pub tip_error: f64,
    /// Angle between the tool axis and the hole's inward direction [deg].
    pub axis_deg: f64,
    /// Horizontal CoM margin inside the support polygon (convex hull of the soles) [m].
    pub com_margin: f64,
    /// Largest joint-limit excess [rad] (0 inside the limits).
    pub limit_excess: f64,
    /// The DoF of the largest excess.
    pub limit_dof: String,
    /// Smallest peak |τ| / τ_max over the splits of the weight between the soles (CoP
    /// inside each sole, friction pyramid); `None`: no split balances the body.
    pub torque_ratio: Option<f64>,
    /// The DoF of that peak.
    pub torque_dof: String,
    /// Smallest distance of a lower-body collision shape from the belt [m] (≤ 0: inside).
    pub belt_clearance: f64,
    /// The body of that distance.
    pub belt_body: String,
}

impl PostureCheck {
    /// The factors this posture fails, in a fixed order (empty: at rest).
    pub fn failures(&self, scenario: &Scenario) -> Vec<Factor> {
        let mut out = Vec::new();
        if self.tip_error > TIP_TOLERANCE || self.axis_deg > scenario.thresholds.eps_r_deg {
            out.push(Factor::Reach);
        }
        if self.sole_height > SOLE_HEIGHT_TOLERANCE
            || self.sole_tilt_deg > SOLE_TILT_TOLERANCE_DEG
            || !self.feet_in_range
        {
            out.push(Factor::Stance);
        }
        if self.com_margin < 0.0 || self.torque_ratio.is_none() {
            out.push(Factor::Balance);
        }
        if self.torque_ratio.is_some_and(|r| r > 1.0) {
            out.push(Factor::Strength);
        }
        if self.belt_clearance <= 0.0 {
            out.push(Factor::BeltCollision);
        }
        if self.limit_excess > LIMIT_TOLERANCE {
            out.push(Factor::JointLimit);
        }
        out
    }
}

/// Checks configuration `q` holding the tool tip at `hole` (index in `scenario.holes`).
pub fn check_posture(
    sm: &StaticsModel,
    scenario: &Scenario,
    hole: usize,
    q: &DVector<f64>,
) -> PostureCheck {
    let model = &sm.model;
    let mut data = Data::new(model);
    let com = dhm::center_of_mass(model, &mut data, q);
    let soles = sm.sole_placements(&data);
    let sole_height = soles
        .iter()
        .map(|s| s.translation.vector.z.abs())
        .fold(0.0, f64::max);
    let sole_tilt_deg = soles
        .iter()
        .map(|s| s.rotation.angle().to_degrees())
        .fold(0.0, f64::max);
    let feet = feet_parameters(
        scenario,
        &soles[0].translation.vector,
        &soles[1].translation.vector,
    );
    let feet_in_range = feet
        .iter()
        .zip(feet_ranges(scenario))
        .all(|(x, [lo, hi])| *x >= lo - 1e-9 && *x <= hi + 1e-9);
    let h = &scenario.holes[hole];
    let tip = frame_position(model, &data, sm.tip);
    let inward = -Vector3::from(h.normal).normalize();
    let hull: Vec<Vector2<f64>> = sm.sole_corners(&data).iter().map(|c| c.xy()).collect();
    let com_margin = polygon_margin(&com.xy(), &hull_half_planes(&convex_hull(&hull)));
    let (limit_excess, limit_dof) = limit_excess(sm, q);
    let (torque_ratio, torque_dof) = match static_torques(sm, scenario, &mut data, q) {
        Some((r, d)) => (Some(r), d),
        None => (None, String::new()),
    };
    let (belt_clearance, belt_body) = belt_clearance(sm, scenario, &data);
    PostureCheck {
        sole_height,
        sole_tilt_deg,
        feet,
        feet_in_range,
        tip_error: (tip - Vector3::from(h.position)).norm(),
        axis_deg: sm.tool_axis(&data).angle(&inward).to_degrees(),
        com_margin,
        limit_excess,
        limit_dof,
        torque_ratio,
        torque_dof,
        belt_clearance,
        belt_body,
    }
}

fn limit_excess(sm: &StaticsModel, q: &DVector<f64>) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for d in &sm.model.dofs {
        let x = q[d.idx_q];
        let e = (d.lower - x).max(x - d.upper).max(0.0);
        if e > worst.0 {
            worst = (e, d.name.clone());
        }
    }
    worst
}

/// Linear Jacobians (3 × nv) of the eight sole corners, and the corners (world).
fn corner_jacobians(sm: &StaticsModel, data: &Data) -> Vec<(Vector3<f64>, Matrix3xX<f64>)> {
    let model = &sm.model;
    let (hl, hw) = sm.sole_half;
    let mut j6 = Matrix6xX::zeros(model.nv());
    let mut out = Vec::with_capacity(8);
    for &f in &sm.soles {
        frame_jacobian(model, data, f, &mut j6);
        let pose = dhm::frame_placement(model, data, f);
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)] {
            let p = (pose * Point3::new(sx * hl, sy * hw, 0.0)).coords;
            let r = p - pose.translation.vector;
            let jl = j6.fixed_rows::<3>(0) - r.cross_matrix() * j6.fixed_rows::<3>(3);
            out.push((p, jl));
        }
    }
    out
}

/// The static joint torques of `q` with the smallest peak |τ_i| / τ_max,i: an LP over
/// the eight sole-corner forces (friction pyramid of the controller's μ) that balance
/// gravity on the free root, τ = g(q) − Σ Jᵀ f on the joints. Returns the peak ratio and
/// its DoF, or `None` when no corner forces balance the body (the CoM is not over the
/// support polygon). Locked DoFs (held by the simulation) are left out of the peak.
pub fn static_torques(
    sm: &StaticsModel,
    scenario: &Scenario,
    data: &mut Data,
    q: &DVector<f64>,
) -> Option<(f64, String)> {
    let model = &sm.model;
    let nv = model.nv();
    let g = dhm::gravity(model, data, q).clone();
    let corners = corner_jacobians(sm, data);
    let mu = scenario.controller.contact.friction;
    let nf = 3 * corners.len();
    let t_var = nf;
    let mut lp = DenseQp::new(nf + 1);
    lp.c[t_var] = 1.0;
    // Σ_k J_kᵀ f_k, row `i` of ν, as (variable, coefficient).
    let row = |i: usize| -> Vec<(usize, f64)> {
        let mut r = Vec::with_capacity(nf + 1);
        for (k, (_, j)) in corners.iter().enumerate() {
            for a in 0..3 {
                r.push((3 * k + a, j[(a, i)]));
            }
        }
        r
    };
    for i in 0..6 {
        lp.eq(row(i), g[i]);
    }
    for (k, d) in model.dofs.iter().enumerate() {
        if sm.locked[k] {
            continue;
        }
        let i = 6 + k;
        let r = row(i);
        // τ = g − Jᵀf ≤ t τmax and −τ ≤ t τmax.
        let neg: Vec<(usize, f64)> = r.iter().map(|&(v, c)| (v, -c)).collect();
        lp.le(neg.into_iter().chain([(t_var, -d.tau_max)]), -g[i]);
        lp.le(r.into_iter().chain([(t_var, -d.tau_max)]), g[i]);
    }
    for k in 0..corners.len() {
        let (x, y, z) = (3 * k, 3 * k + 1, 3 * k + 2);
        lp.le([(z, -1.0)], 0.0);
        for a in [x, y] {
            lp.le([(a, 1.0), (z, -mu)], 0.0);
            lp.le([(a, -1.0), (z, -mu)], 0.0);
        }
    }
    let sol = lp.solve()?;
    // The torques of that split, and the DoF of the peak, recomputed from the forces.
    let mut tau = g.rows(0, nv).into_owned();
    for (k, (_, j)) in corners.iter().enumerate() {
        let f = Vector3::new(sol[3 * k], sol[3 * k + 1], sol[3 * k + 2]);
        tau -= j.transpose() * f;
    }
    if tau.rows(0, 6).norm() > 1e-4 * g.rows(0, 6).norm().max(1.0) {
        return None;
    }
    let (mut peak, mut dof) = (0.0, String::new());
    for (k, d) in model.dofs.iter().enumerate() {
        let r = tau[6 + k].abs() / d.tau_max;
        if !sm.locked[k] && r > peak {
            (peak, dof) = (r, d.name.clone());
        }
    }
    Some((peak, dof))
}

/// Smallest distance of a lower-body collision shape from the belt box, and its body.
/// Capsules and spheres exactly (the distance of a point sliding along a segment to a
/// box is convex in its position: ternary search); boxes through their world bounding
/// box (a lower bound of the distance).
pub fn belt_clearance(sm: &StaticsModel, scenario: &Scenario, data: &Data) -> (f64, String) {
    let (lo, hi) = belt_box(scenario);
    let model = &sm.model;
    let mut worst = (f64::INFINITY, String::new());
    for &b in &sm.lower_bodies {
        let body = &model.bodies[b];
        let link = body.link;
        let pose = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(data.pos[link]),
            nalgebra::UnitQuaternion::from_matrix(&data.rot[link]),
        );
        for c in &body.collision {
            let p = pose * c.placement;
            let d = match c.shape {
                Shape::Sphere { radius } => {
                    point_box_distance(&p.translation.vector, &lo, &hi) - radius
                }
                Shape::Capsule {
                    radius,
                    half_length,
                } => {
                    let a = p.translation.vector;
                    let u = p.rotation * Vector3::z();
                    segment_box_distance(&(a - u * half_length), &(a + u * half_length), &lo, &hi)
                        - radius
                }
                Shape::Box { half_extents } => {
                    let r = p.rotation.to_rotation_matrix();
                    let ext = r.matrix().abs() * half_extents;
                    let c = p.translation.vector;
                    aabb_distance(&(c - ext), &(c + ext), &lo, &hi)
                }
            };
            if d < worst.0 {
                worst = (d, body.name.clone());
            }
        }
    }
    worst
}

fn segment_box_distance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    lo: &Vector3<f64>,
    hi: &Vector3<f64>,
) -> f64 {
    let f = |t: f64| point_box_distance(&(a + (b - a) * t), lo, hi);
    let (mut l, mut r) = (0.0, 1.0);
    for _ in 0..80 {
        let m1 = l + (r - l) / 3.0;
        let m2 = r - (r - l) / 3.0;
        if f(m1) <= f(m2) {
            r = m2;
        } else {
            l = m1;
        }
    }
    f(0.5 * (l + r)).min(f(0.0)).min(f(1.0))
}

fn aabb_distance(
    alo: &Vector3<f64>,
    ahi: &Vector3<f64>,
    lo: &Vector3<f64>,
    hi: &Vector3<f64>,
) -> f64 {
    let gap = Vector3::from_fn(|i, _| (lo[i] - ahi[i]).max(alo[i] - hi[i]).max(0.0));
    gap.norm()
}
