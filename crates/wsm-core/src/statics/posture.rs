//! The best static posture found: a sequential QP (Gauss–Newton steps solved by
//! Clarabel) from a standing start. Each step minimises the tool tip's distance to the
//! hole and the tool axis' angle to the hole's inward direction, with a small pull
//! towards the standing start, subject to the linearised constraints: soles flat on the
//! ground (and, for the second hole, where the first hole's posture put them), the feet
//! parameters inside the search ranges, the horizontal CoM inside the support polygon by
//! [`COM_MARGIN`], every lower-body collision point behind the belt's front edge by its
//! radius plus [`BELT_CLEARANCE`], the joint limits, the locked DoFs still, and a trust
//! region. A local method: its failure proves nothing ([`super::bound`] does).

use dhm::algorithms::kinematics::frame_position;
use dhm::{Data, Shape, frame_jacobian, frame_placement};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix6xX, Point3, Vector2, Vector3};

use super::model::{
    StaticsModel, belt_box, convex_hull, feet_parameters, feet_ranges, hull_half_planes,
};
use super::qp::DenseQp;
use crate::scenario::Scenario;

/// The CoM stays this far inside the support polygon in the search [m].
pub const COM_MARGIN: f64 = 0.01;
/// Lower-body collision shapes stay this far behind the belt's front edge [m].
pub const BELT_CLEARANCE: f64 = 0.005;
/// The feet parameters stay this far inside their ranges in the search (the steps are
/// linearised) [m].
const RANGE_MARGIN: f64 = 0.003;
/// Largest step of one coordinate of ν per iteration.
const TRUST: f64 = 0.15;
/// Levenberg–Marquardt damping of every coordinate of the step.
const DAMPING: f64 = 1e-2;
/// Weight of the pull of the joints towards the standing start.
const PULL: f64 = 1e-3;
/// Iterations per hole.
const ITERATIONS: usize = 40;

/// Points (link, point in the link frame, radius) that must stay behind the belt.
pub fn belt_points(sm: &StaticsModel) -> Vec<(usize, Vector3<f64>, f64)> {
    let mut out = Vec::new();
    for &b in &sm.lower_bodies {
        let body = &sm.model.bodies[b];
        for c in &body.collision {
            let p = c.placement;
            match c.shape {
                Shape::Sphere { radius } => out.push((body.link, p.translation.vector, radius)),
                Shape::Capsule {
                    radius,
                    half_length,
                } => {
                    for s in [-1.0, 1.0] {
                        let e = p * Point3::new(0.0, 0.0, s * half_length);
                        out.push((body.link, e.coords, radius));
                    }
                }
                Shape::Box { half_extents: h } => {
                    for k in 0..8 {
                        let sgn = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                        let e = p * Point3::new(sgn(1) * h.x, sgn(2) * h.y, sgn(4) * h.z);
                        out.push((body.link, e.coords, 0.0));
                    }
                }
            }
        }
    }
    out
}

/// Linear Jacobian row x of a point fixed on a link (world x velocity), and its x.
fn point_x_row(
    sm: &StaticsModel,
    data: &Data,
    link: usize,
    local: &Vector3<f64>,
) -> (f64, Vec<(usize, f64)>) {
    let model = &sm.model;
    let p = data.pos[link] + data.rot[link] * local;
    let mut row = Vec::new();
    let mut i = link;
    while i != 0 {
        let col = 6 + model.links[i].dof.unwrap_or(0);
        let lin = data.s_lin[i] + data.s_ang[i].cross(&p);
        row.push((col, lin.x));
        i = model.links[i].parent.unwrap_or(0);
    }
    let r = data.rot[0];
    let d = p - data.pos[0];
    for k in 0..3 {
        let u = r.column(k).into_owned();
        row.push((k, u.x));
        row.push((3 + k, u.cross(&d).x));
    }
    (p.x, row)
}

fn dense_row(j: &Matrix6xX<f64>, r: usize) -> Vec<(usize, f64)> {
    (0..j.ncols()).map(|c| (c, j[(r, c)])).collect()
}

/// One sequential-QP solve for `hole` from `q`; with `feet`, the soles are held at those
/// positions. Returns the last iterate.
pub fn solve_hole(
    sm: &StaticsModel,
    scenario: &Scenario,
    hole: usize,
    q_start: &DVector<f64>,
    feet: Option<[Vector3<f64>; 2]>,
) -> DVector<f64> {
    let model = &sm.model;
    let mut data = Data::new(model);
    let mut q = q_start.clone();
    for _ in 0..ITERATIONS {
        // When the linearised constraints conflict, a step without the CoM and belt rows
        // (the check judges the result).
        let Some(dq) = step(sm, scenario, hole, &mut data, &q, q_start, feet, true)
            .or_else(|| step(sm, scenario, hole, &mut data, &q, q_start, feet, false))
        else {
            break;
        };
        q = dhm::integrate(model, &q, &dq, 1.0);
        for d in &model.dofs {
            q[d.idx_q] = q[d.idx_q].clamp(d.lower, d.upper);
        }
        if dq.amax() < 1e-6 || (dq.amax() < 1e-2 && settled(sm, scenario, hole, &mut data, &q)) {
            break;
        }
    }
    q
}

/// Whether `q` holds the tip within 0.2 mm of the hole with the soles on the ground to
/// 1 µm: the search has converged well within the check's tolerances.
fn settled(
    sm: &StaticsModel,
    scenario: &Scenario,
    hole: usize,
    data: &mut Data,
    q: &DVector<f64>,
) -> bool {
    dhm::forward_kinematics(&sm.model, data, q);
    let tip = frame_position(&sm.model, data, sm.tip);
    let on_ground = sm
        .sole_placements(data)
        .iter()
        .all(|p| p.translation.vector.z.abs() < 1e-6 && p.rotation.angle() < 1e-5);
    on_ground && (tip - Vector3::from(scenario.holes[hole].position)).norm() < 2e-4
}

// long: one QP assembled from groups of rows, each short and commented
#[allow(clippy::too_many_arguments)]
fn step(
    sm: &StaticsModel,
    scenario: &Scenario,
    hole: usize,
    data: &mut Data,
    q: &DVector<f64>,
    q_ref: &DVector<f64>,
    feet: Option<[Vector3<f64>; 2]>,
    balance_and_belt: bool,
) -> Option<DVector<f64>> {
    let model = &sm.model;
    let nv = model.nv();
    let com = dhm::center_of_mass(model, data, q);
    let j_com = data.com_jacobian.clone();
    let mut qp = DenseQp::new(nv);
    let mut j = Matrix6xX::zeros(nv);
    // Tool tip on the hole, axis along the inward direction.
    let h = &scenario.holes[hole];
    frame_jacobian(model, data, sm.tip, &mut j);
    let tip = frame_position(model, data, sm.tip);
    let jt = DMatrix::from_fn(3, nv, |r, c| j[(r, c)]);
    qp.least_squares(
        &jt,
        &DVector::from_column_slice((Vector3::from(h.position) - tip).as_slice()),
        1e3,
    );
    let a = sm.tool_axis(data);
    let inward = -Vector3::from(h.normal).normalize();
    let ja = -a.cross_matrix() * j.fixed_rows::<3>(3);
    let ja = DMatrix::from_fn(3, nv, |r, c| ja[(r, c)]);
    qp.least_squares(
        &ja,
        &DVector::from_column_slice((inward - a).as_slice()),
        30.0,
    );
    // Pull towards the start (joints) and damping.
    let back = dhm::difference(model, q, q_ref);
    for k in 0..nv {
        qp.p[(k, k)] += 2.0 * (DAMPING + PULL);
        qp.c[k] -= 2.0 * PULL * if k < 6 { 0.0 } else { back[k] };
    }
    // Soles flat on the ground (and held where given).
    let mut sole_pos = [Vector3::zeros(); 2];
    let mut sole_j: Vec<Matrix6xX<f64>> = Vec::new();
    for (k, &f) in sm.soles.iter().enumerate() {
        frame_jacobian(model, data, f, &mut j);
        let pose = frame_placement(model, data, f);
        let p = pose.translation.vector;
        sole_pos[k] = p;
        let rot = pose.rotation.scaled_axis();
        qp.eq(dense_row(&j, 2), -p.z);
        for r in 0..3 {
            qp.eq(dense_row(&j, 3 + r), -rot[r]);
        }
        if let Some(t) = feet {
            qp.eq(dense_row(&j, 0), t[k].x - p.x);
            qp.eq(dense_row(&j, 1), t[k].y - p.y);
        }
        sole_j.push(j.clone());
    }
    // Feet parameters inside their ranges: (δx, δy, x_root, y_root) = A (Lx, Ly, Rx, Ry).
    if feet.is_none() {
        let now = feet_parameters(scenario, &sole_pos[0], &sole_pos[1]);
        let coef: [[f64; 4]; 4] = [
            [1.0, 0.0, -1.0, 0.0],
            [0.0, 1.0, 0.0, -1.0],
            [0.5, 0.0, 0.5, 0.0],
            [0.0, 0.5, 0.0, 0.5],
        ];
        for (i, [lo, hi]) in feet_ranges(scenario).into_iter().enumerate() {
            let row: Vec<(usize, f64)> = (0..nv)
                .map(|c| {
                    let v = coef[i][0] * sole_j[0][(0, c)]
                        + coef[i][1] * sole_j[0][(1, c)]
                        + coef[i][2] * sole_j[1][(0, c)]
                        + coef[i][3] * sole_j[1][(1, c)];
                    (c, v)
                })
                .collect();
            let neg: Vec<(usize, f64)> = row.iter().map(|&(c, v)| (c, -v)).collect();
            qp.le(row, hi - RANGE_MARGIN - now[i]);
            qp.le(neg, now[i] - lo - RANGE_MARGIN);
        }
    }
    if balance_and_belt {
        balance_and_belt_rows(sm, scenario, data, &com, &j_com, &mut qp);
    }
    // Joint limits, locked DoFs, trust region.
    for (k, d) in model.dofs.iter().enumerate() {
        let i = 6 + k;
        if sm.locked[k] {
            qp.eq([(i, 1.0)], 0.0);
            continue;
        }
        qp.le([(i, 1.0)], (d.upper - q[d.idx_q]).min(TRUST));
        qp.le([(i, -1.0)], (q[d.idx_q] - d.lower).min(TRUST));
    }
    for i in 0..6 {
        qp.le([(i, 1.0)], TRUST);
        qp.le([(i, -1.0)], TRUST);
    }
    qp.solve()
}

/// The CoM inside the support polygon of this iterate, the lower body behind the belt.
fn balance_and_belt_rows(
    sm: &StaticsModel,
    scenario: &Scenario,
    data: &Data,
    com: &Vector3<f64>,
    j_com: &nalgebra::Matrix3xX<f64>,
    qp: &mut DenseQp,
) {
    let nv = sm.model.nv();
    // CoM inside the support polygon (the polygon of this iterate).
    let corners: Vec<Vector2<f64>> = sm.sole_corners(data).iter().map(|c| c.xy()).collect();
    for (n, b) in hull_half_planes(&convex_hull(&corners)) {
        let row: Vec<(usize, f64)> = (0..nv)
            .map(|c| (c, n.x * j_com[(0, c)] + n.y * j_com[(1, c)]))
            .collect();
        qp.le(row, b - COM_MARGIN - n.dot(&com.xy()));
    }
    // Lower body behind the belt's front edge.
    let front = belt_box(scenario).0.x;
    for (link, local, r) in belt_points(sm) {
        let (x, row) = point_x_row(sm, data, link, &local);
        qp.le(row, front - r - BELT_CLEARANCE - x);
    }
}

/// The standing start of a stance (feet parameters δx, δy, x_root, y_root), if the soles
/// can be put there flat.
pub fn standing_start(
    sm: &StaticsModel,
    scenario: &Scenario,
    feet: [f64; 4],
) -> Option<DVector<f64>> {
    let (l, r): (Isometry3<f64>, Isometry3<f64>) =
        crate::activity::stance::feet_placements(scenario, feet[0], feet[1], feet[2], feet[3]);
    crate::activity::stance::standing_configuration(&sm.model, &l, &r)
}
