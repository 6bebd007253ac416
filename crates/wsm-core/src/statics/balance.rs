//! The balance bound: how far ahead of the feet the centre of mass must be when the tool
//! tip is on a hole, for every configuration of the body, against the reach of the
//! support polygon beyond the soles.
//!
//! Every joint of the model is revolute about its own origin, so the origin p_l of a link
//! stays at the fixed distance |placement_l| from its parent's origin, the centre of mass
//! c_l of a link at |com_l| from p_l, the tool tip t and the sole frames s_k at fixed
//! distances from their links' origins. Relaxing each of these equalities to "at most"
//! gives a convex set (second-order cones) that contains every configuration, with t on
//! the hole within the static tip tolerance and s_k in its stance box. For a horizontal
//! unit direction u, the least value over that set of (CoM − s_k)·u, a second-order cone
//! program solved by Clarabel (its dual objective, a lower bound), is at most its value at
//! any real posture. The support polygon is the hull of the sole corners, each within the
//! corner radius r_c of its sole frame, so a CoM over it has (CoM − s_k)·u ≤ r_c for the
//! sole k that is farthest along u. When the least value exceeds r_c for both soles, no
//! posture with the tip on the hole is balanced at rest. docs/method.md §8.13 states the
//! assumptions.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus,
    SupportedConeT,
};
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::bound::sole_regions_within;
use super::check::{SOLE_HEIGHT_TOLERANCE, TIP_TOLERANCE};
use super::model::StaticsModel;
use crate::scenario::Scenario;

/// Directions tried: from the middle of the stance boxes towards the hole, and turned by
/// multiples of [`DIRECTION_STEP_DEG`] up to [`DIRECTION_SPREAD`] steps each way.
pub const DIRECTION_SPREAD: usize = 3;
/// The angle between two directions tried [deg].
pub const DIRECTION_STEP_DEG: f64 = 20.0;
/// Safety subtracted from the solver's lower bound [m].
pub const SOLVER_SAFETY: f64 = 1e-4;

/// The balance bound of one hole.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BalanceBound {
    /// The horizontal direction (unit, world x, y) that decides the bound.
    pub direction: [f64; 2],
    /// Least possible (CoM − sole frame)·direction with the tip on the hole, the smaller
    /// over the two soles [m] (−∞, `null` in JSON: the solver proved nothing).
    #[serde(deserialize_with = "null_is_minus_infinity")]
    pub com_ahead: f64,
    /// How far a sole corner reaches from its sole frame [m].
    pub corner_radius: f64,
    /// `com_ahead − corner_radius` [m]: > 0 proves no posture at rest holds the tip on
    /// the hole (the CoM is at least this far beyond the support polygon); −∞ (`null`)
    /// when no direction's program was solved.
    #[serde(deserialize_with = "null_is_minus_infinity")]
    pub gap: f64,
}

/// JSON has no infinities: serde_json writes −∞ as `null`, read back as −∞.
fn null_is_minus_infinity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NEG_INFINITY))
}

/// A second-order cone program in Clarabel's form, assembled row by row.
struct Socp {
    n: usize,
    rows: Vec<(Vec<(usize, f64)>, f64)>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Socp {
    /// |x[a] − x[b]| ≤ len (a, b: the first index of a 3-vector; `b` = None: a fixed point).
    fn within(&mut self, a: usize, b: Option<usize>, offset: Vector3<f64>, len: f64) {
        self.rows.push((Vec::new(), len));
        for i in 0..3 {
            let mut r = vec![(a + i, -1.0)];
            if let Some(b) = b {
                r.push((b + i, 1.0));
            }
            self.rows.push((r, -offset[i]));
        }
        self.cones.push(SecondOrderConeT(4));
    }

    /// lo ≤ x[a + i] ≤ hi for i = 0, 1, 2.
    fn boxed(&mut self, a: usize, lo: &Vector3<f64>, hi: &Vector3<f64>) {
        for i in 0..3 {
            self.rows.push((vec![(a + i, 1.0)], hi[i]));
            self.rows.push((vec![(a + i, -1.0)], -lo[i]));
        }
        self.cones.push(NonnegativeConeT(6));
    }

    /// The least value of q·x (a lower bound: the smaller of the primal and dual
    /// objectives), or `None` when Clarabel does not report it solved.
    fn minimise(&self, q: &[f64]) -> Option<f64> {
        let m = self.rows.len();
        let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); self.n];
        for (i, (r, _)) in self.rows.iter().enumerate() {
            for &(j, v) in r {
                cols[j].push((i, v));
            }
        }
        let (mut ac, mut ar, mut av) = (vec![0usize], Vec::new(), Vec::new());
        for mut col in cols {
            col.sort_by_key(|e| e.0);
            for (i, v) in col {
                ar.push(i);
                av.push(v);
            }
            ac.push(ar.len());
        }
        let a = CscMatrix::new(m, self.n, ac, ar, av);
        let p = CscMatrix::zeros((self.n, self.n));
        let b: Vec<f64> = self.rows.iter().map(|r| r.1).collect();
        let settings = DefaultSettings {
            verbose: false,
            max_iter: 200,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, q, &a, &b, &self.cones, settings).ok()?;
        solver.solve();
        let s = &solver.solution;
        (s.status == SolverStatus::Solved).then(|| s.obj_val.min(s.obj_val_dual))
    }
}

/// The relaxed body of a model: every configuration with the tool tip within
/// [`TIP_TOLERANCE`] of a point and the two sole frames in two boxes lies in this convex
/// set (second-order cones), so the least value of a linear function of the positions
/// over it is at most the function's value at any such configuration.
pub struct RelaxedBody {
    program: Socp,
    /// The first index of each massive link's CoM, and its mass.
    coms: Vec<(usize, f64)>,
    /// The first index of each sole frame (left, right).
    soles: [usize; 2],
    /// The model's mass (the tool included).
    mass: f64,
}

impl RelaxedBody {
    /// The relaxed body of `sm` with the tip within [`TIP_TOLERANCE`] of `hole` and the
    /// sole frames in `regions` (min, max corners, world).
    pub fn new(
        sm: &StaticsModel,
        hole: &Vector3<f64>,
        regions: &[(Vector3<f64>, Vector3<f64>); 2],
    ) -> Self {
        let model = &sm.model;
        let nl = model.links.len();
        let origin = |l: usize| 3 * l;
        let massive: Vec<usize> = (0..nl)
            .filter(|&l| model.links[l].inertia.mass > 0.0)
            .collect();
        let com_at = |k: usize| 3 * nl + 3 * k;
        let tip = 3 * (nl + massive.len());
        let soles = [tip + 3, tip + 6];
        let mut p = Socp {
            n: tip + 9,
            rows: Vec::new(),
            cones: Vec::new(),
        };
        for (l, link) in model.links.iter().enumerate() {
            if let Some(parent) = link.parent {
                let len = link.placement.translation.vector.norm();
                p.within(origin(l), Some(origin(parent)), Vector3::zeros(), len);
            }
        }
        let mut coms = Vec::new();
        for (k, &l) in massive.iter().enumerate() {
            let len = model.links[l].inertia.com.norm();
            p.within(com_at(k), Some(origin(l)), Vector3::zeros(), len);
            coms.push((com_at(k), model.links[l].inertia.mass));
        }
        let tf = &model.frames[sm.tip];
        let len = tf.placement.translation.vector.norm();
        p.within(tip, Some(origin(tf.link)), Vector3::zeros(), len);
        p.within(tip, None, *hole, TIP_TOLERANCE);
        for (k, &f) in sm.soles.iter().enumerate() {
            let fr = &model.frames[f];
            let len = fr.placement.translation.vector.norm();
            p.within(soles[k], Some(origin(fr.link)), Vector3::zeros(), len);
            p.boxed(soles[k], &regions[k].0, &regions[k].1);
        }
        let mass = coms.iter().map(|c| c.1).sum();
        RelaxedBody {
            program: p,
            coms,
            soles,
            mass,
        }
    }

    /// For each sole k (left, right), a lower bound of (CoM − s_k)·u over every
    /// configuration of the set, u a horizontal direction (world x, y): the solver's
    /// bound less [`SOLVER_SAFETY`], or −∞ when Clarabel does not solve the program.
    pub fn least_com_ahead(&self, u: Vector2<f64>) -> [f64; 2] {
        self.soles.map(|sole| {
            // (Σ m c / M − s)·u
            let mut q = vec![0.0; self.program.n];
            for &(c, m) in &self.coms {
                q[c] += m / self.mass * u.x;
                q[c + 1] += m / self.mass * u.y;
            }
            q[sole] -= u.x;
            q[sole + 1] -= u.y;
            self.program
                .minimise(&q)
                .map_or(f64::NEG_INFINITY, |v| v - SOLVER_SAFETY)
        })
    }
}

/// The balance bound of hole `hole` for the static question: the feet inside the stance
/// ranges (no sliding, soles on the ground within the check's height tolerance), the tip
/// within [`TIP_TOLERANCE`] of the hole. The direction with the largest gap is kept; a
/// direction whose program Clarabel does not solve proves nothing (gap −∞).
pub fn balance_bound(sm: &StaticsModel, scenario: &Scenario, hole: usize) -> BalanceBound {
    let regions = sole_regions_within(scenario, 0.0, SOLE_HEIGHT_TOLERANCE);
    let (hl, hw) = sm.sole_half;
    let corner_radius = (hl * hl + hw * hw).sqrt();
    let target = Vector3::from(scenario.holes[hole].position);
    let body = RelaxedBody::new(sm, &target, &regions);
    let middle = (regions[0].0 + regions[0].1 + regions[1].0 + regions[1].1) / 4.0;
    let towards = (target - middle).xy();
    let base = towards.y.atan2(towards.x);
    let spread = DIRECTION_SPREAD as i32;
    let mut best = BalanceBound {
        direction: [base.cos(), base.sin()],
        com_ahead: f64::NEG_INFINITY,
        corner_radius,
        gap: f64::NEG_INFINITY,
    };
    for k in -spread..=spread {
        let a = base + (k as f64 * DIRECTION_STEP_DEG).to_radians();
        let u = Vector2::new(a.cos(), a.sin());
        let ahead = body
            .least_com_ahead(u)
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        if ahead - corner_radius > best.gap {
            best = BalanceBound {
                direction: [u.x, u.y],
                com_ahead: ahead,
                corner_radius,
                gap: ahead - corner_radius,
            };
        }
    }
    best
}
