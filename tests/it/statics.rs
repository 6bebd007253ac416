//! Statics per morphology (issue #29): the reach bound holds for every configuration,
//! proves a hole far beyond the belt out of reach, and a hole in front of the chest is
//! reachable at rest by a posture that passes an independent check with dhm.
//! Run with `cargo test --release --test it statics::`.

use dhm::{Data, frame_placement};
use nalgebra::{DVector, Point3, Vector3};
use wsm_core::scenario::Scenario;
use wsm_core::statics::{
    self, Factor, StaticVerdict, StaticsModel, bound, cell_statics, check::TIP_TOLERANCE,
};

fn scenario_b() -> Scenario {
    Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).expect("scenario B")
}

fn male(h: f64, bmi: f64) -> dhm::Morphology {
    dhm::Morphology::new(h, bmi, dhm::Sex::Male).unwrap()
}

/// The tool tip of every random configuration stays within the bound's reach of each sole.
#[test]
fn reach_bound_holds_for_random_configurations() {
    let s = scenario_b();
    // A seeded xorshift: uniform draws in [0, 1).
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for m in [male(1.50, 16.0), male(1.95, 34.0)] {
        let sm = StaticsModel::new(&s, &m).unwrap();
        let reach = bound::sole_reach(&sm, &s);
        let mut data = Data::new(&sm.model);
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let mut q = sm.model.neutral.clone();
            for d in &sm.model.dofs {
                q[d.idx_q] = d.lower + (d.upper - d.lower) * uniform();
            }
            dhm::forward_kinematics(&sm.model, &mut data, &q);
            let tip = dhm::algorithms::kinematics::frame_position(&sm.model, &data, sm.tip);
            for (k, p) in sm.sole_placements(&data).iter().enumerate() {
                let d = (tip - p.translation.vector).norm();
                assert!(d <= reach[k] + 1e-12, "{d} > {}", reach[k]);
                worst = worst.max(d / reach[k]);
            }
        }
        // Not vacuous: random postures come within 25 % of the bound.
        assert!(worst > 0.75, "{worst}");
    }
}

/// A hole 2 m beyond the belt's far edge is proven out of reach, by "reach".
#[test]
fn hole_far_beyond_the_belt_is_proven_unable() {
    let mut s = scenario_b();
    let far = s.conveyor.front_x + s.conveyor.depth + 2.0;
    for h in &mut s.holes {
        h.position[0] = far;
    }
    let c = cell_statics(&s, &male(1.95, 25.0)).unwrap();
    assert_eq!(c.verdict, StaticVerdict::ProvenUnable, "{}", c.sentence());
    assert_eq!(c.factor, Some(Factor::Reach));
    let margin = c.margin.unwrap();
    // The tallest worker's sole-to-tip reach is about 2.5 m; the hole is about 3.2 m
    // from the front of the feet region: a margin of several decimetres.
    assert!(margin > 0.05 && margin < 2.0, "{margin}");
    assert!(c.sentence().contains("reach"));
    // The scenario's own holes are not excluded by the bound.
    let c = cell_statics(&scenario_b(), &male(1.50, 16.0)).unwrap();
    assert_ne!(c.verdict, StaticVerdict::ProvenUnable);
}

/// The tool tip and CoM of a configuration recomputed from a freshly built model: the
/// grip frame, the tip offset and the tool mass composed by hand.
fn independent(
    s: &Scenario,
    m: &dhm::Morphology,
    q: &DVector<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let model = dhm::build_human(m).unwrap();
    let mut data = Data::new(&model);
    dhm::forward_kinematics(&model, &mut data, q);
    let grip = frame_placement(&model, &data, model.frame_id("right_grip").unwrap());
    let tip = (grip * Point3::from(Vector3::from(s.tool.tip_offset))).coords;
    let tool_com = (grip * Point3::from(Vector3::from(s.tool.com_offset))).coords;
    let mut moment = tool_com * s.tool.mass;
    let mut mass = s.tool.mass;
    for (i, l) in model.links.iter().enumerate() {
        moment += (data.pos[i] + data.rot[i] * l.inertia.com) * l.inertia.mass;
        mass += l.inertia.mass;
    }
    (tip, moment / mass)
}

/// A hole in front of the chest at elbow height is reachable at rest, and the posture
/// passes an independent check.
#[test]
fn hole_in_front_of_the_chest_is_reachable_at_rest() {
    let mut s = scenario_b();
    let m = male(1.75, 24.0);
    // Feet midpoint at x = −0.45 + x_root ≈ −0.2; elbow height ≈ 0.63 H ≈ 1.10 m.
    s.holes[0].position = [0.15, -0.15, 1.10];
    s.holes[1].position = [0.15, -0.05, 1.15];
    let c = cell_statics(&s, &m).unwrap();
    assert_eq!(
        c.verdict,
        StaticVerdict::ReachableAtRest,
        "{}",
        c.sentence()
    );
    let p = c.posture.as_ref().unwrap();
    let sm = StaticsModel::new(&s, &m).unwrap();
    for (h, qv) in p.q.iter().enumerate() {
        let q = DVector::from_column_slice(qv);
        let (tip, com) = independent(&s, &m, &q);
        assert!((tip - Vector3::from(s.holes[h].position)).norm() <= TIP_TOLERANCE);
        let mut data = Data::new(&sm.model);
        let com_dhm = dhm::center_of_mass(&sm.model, &mut data, &q);
        assert!((com - com_dhm).norm() < 1e-9, "{com} vs {com_dhm}");
        // Joint limits.
        for d in &sm.model.dofs {
            assert!(
                q[d.idx_q] >= d.lower - 1e-9 && q[d.idx_q] <= d.upper + 1e-9,
                "{}",
                d.name
            );
        }
        // Soles flat on the ground, one stance for both holes.
        dhm::forward_kinematics(&sm.model, &mut data, &q);
        for sole in sm.sole_placements(&data) {
            assert!(sole.translation.vector.z.abs() < 1e-3);
            assert!(sole.rotation.angle() < 0.5f64.to_radians());
        }
        // Gravity torques: RNEA at zero velocity and acceleration is g(q), and the free
        // root carries the whole weight (human + tool).
        let zero = DVector::zeros(sm.model.nv());
        let tau = dhm::rnea(&sm.model, &mut data, &q, &zero, &zero).clone();
        let g = dhm::gravity(&sm.model, &mut data, &q).clone();
        assert!((&tau - &g).amax() < 1e-9);
        let weight = (sm.model.total_mass()) * 9.81;
        let r0 = dhm::lie::base_rotation(&q);
        let f = r0 * Vector3::new(tau[0], tau[1], tau[2]);
        assert!((f.z - weight).abs() < 1e-6 * weight, "{} vs {weight}", f.z);
        let chk = &p.checks[h];
        assert!(chk.torque_ratio.unwrap() <= 1.0);
        assert!(chk.com_margin >= 0.0 && chk.belt_clearance > 0.0);
        assert!(chk.axis_deg <= s.thresholds.eps_r_deg);
        // The belt: no lower-body joint centre in front of the belt's front edge below
        // its top.
        for b in &sm.model.bodies {
            if b.segment.is_some_and(|g| g.is_lower_body()) {
                let o = data.pos[b.link];
                assert!(
                    o.x < s.conveyor.front_x || o.z > s.conveyor.height,
                    "{}",
                    b.name
                );
            }
        }
    }
    let feet: Vec<[f64; 4]> = p.checks.iter().map(|c| c.feet).collect();
    for k in 0..4 {
        assert!((feet[0][k] - feet[1][k]).abs() < 2e-3, "{feet:?}");
    }
    assert!(c.sentence().starts_with("reachable at rest"));
    let _ = statics::StaticVerdict::Open;
}
