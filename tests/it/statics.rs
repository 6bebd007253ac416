//! Statics per morphology (issue #29): the reach bound holds for every configuration,
//! proves a hole far beyond the belt out of reach, and a hole in front of the chest is
//! reachable at rest by a posture that passes an independent check with dhm.
//! Run with `cargo test --release --test it statics::`.

use dhm::sampling::SplitMix64;
use dhm::{Data, frame_placement};
use nalgebra::{DVector, Point3, Vector3};
use wsm_core::scenario::Scenario;
use wsm_core::statics::{
    self, Factor, StaticVerdict, StaticsModel, bound, cell_statics, check::TIP_TOLERANCE,
};

fn scenario_b() -> Scenario {
    Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).expect("scenario B")
}

/// The neutral pose with every joint uniform within its limits (the pelvis at the origin:
/// both bounds are relative to the soles).
fn random_joints(model: &dhm::Model, rng: &mut SplitMix64) -> DVector<f64> {
    let mut q = model.neutral.clone();
    for d in &model.dofs {
        q[d.idx_q] = rng.range(d.lower, d.upper);
    }
    q
}

fn male(h: f64, bmi: f64) -> dhm::Morphology {
    dhm::Morphology::new(h, bmi, dhm::Sex::Male).unwrap()
}

/// The tool tip of every random configuration stays within the bound's reach of each sole.
#[test]
fn reach_bound_holds_for_random_configurations() {
    let s = scenario_b();
    let mut rng = SplitMix64(0x9E37_79B9_7F4A_7C15);
    for m in [male(1.50, 16.0), male(1.95, 34.0)] {
        let sm = StaticsModel::new(&s, &m).unwrap();
        let reach = bound::sole_reach(&sm, &s);
        let mut data = Data::new(&sm.model);
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let q = random_joints(&sm.model, &mut rng);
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
    let c = c.clone();
    let margin = c.margin.unwrap();
    // The tallest worker's sole-to-tip reach is about 2.5 m; the hole is about 3.2 m
    // from the front of the feet region: a margin of several decimetres.
    assert!(margin > 0.05 && margin < 2.0, "{margin}");
    assert!(c.sentence().contains("reach"));
    assert!(c.proven_in_motion);
    // The outputs of `wsm reach` on a one-cell map of that scenario: a row per hole and
    // an `all` row, and the JSON read back.
    s.population.heights = wsm_core::scenario::Axis::List(vec![1.95]);
    s.population.bmis = wsm_core::scenario::Axis::List(vec![25.0]);
    let map = statics::StaticMap::compute(&s, 1).unwrap();
    assert_eq!(map.cells, vec![c.clone()]);
    let dir = std::env::temp_dir().join(format!("wsm-statics-reach-{}", std::process::id()));
    wsm_core::outputs::write_reach_outputs(&map, &s, &dir).unwrap();
    let text = std::fs::read_to_string(dir.join("reach.csv")).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], wsm_core::outputs::REACH_COLUMNS.join(","));
    assert_eq!(rows.len(), 1 + s.holes.len() + 1);
    assert!(rows[3].contains(",all,proven_unable,reach,") && rows[3].contains(",true,"));
    let back = wsm_core::outputs::read_reach_json(&dir.join("reach.json")).unwrap();
    assert_eq!(back.cells[0].verdict, StaticVerdict::ProvenUnable);
    assert!(std::fs::metadata(dir.join("reach_map.png")).unwrap().len() > 1000);
    let _ = std::fs::remove_dir_all(&dir);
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
    // The balance bound is sound on this posture: along its direction, the CoM is at
    // least `com_ahead` ahead of each sole frame, and the bound proves nothing here.
    assert!(c.balance.is_empty(), "not computed for a cell at rest");
    for (h, qv) in p.q.iter().enumerate() {
        let b = &statics::balance_bound(&sm, &s, h);
        assert!(b.gap < 0.0, "{b:?}");
        let q = DVector::from_column_slice(qv);
        let mut data = Data::new(&sm.model);
        let com = dhm::center_of_mass(&sm.model, &mut data, &q);
        let u = Vector3::new(b.direction[0], b.direction[1], 0.0);
        for sole in sm.sole_placements(&data) {
            let ahead = (com - sole.translation.vector).dot(&u);
            assert!(ahead >= b.com_ahead - 1e-9, "{ahead} < {}", b.com_ahead);
        }
    }
    let feet: Vec<[f64; 4]> = p.checks.iter().map(|c| c.feet).collect();
    for k in 0..4 {
        assert!((feet[0][k] - feet[1][k]).abs() < 2e-3, "{feet:?}");
    }
    assert!(c.sentence().starts_with("reachable at rest"));
    let _ = statics::StaticVerdict::Open;
}

/// A low hole 1.8 m beyond the belt's front edge: within the reach bound of a 1.75 m
/// worker, but no posture holding the tip on it keeps the CoM over the feet: proven
/// unable at rest by balance, not in motion.
#[test]
fn hole_far_over_a_deep_belt_is_proven_unable_by_balance() {
    let mut s = scenario_b();
    s.conveyor.depth = 1.8;
    s.holes.truncate(1);
    s.holes[0].position = [1.8, 0.0, 0.9];
    let c = cell_statics(&s, &male(1.75, 25.0)).unwrap();
    assert_eq!(c.verdict, StaticVerdict::ProvenUnable, "{}", c.sentence());
    assert_eq!(c.factor, Some(Factor::Balance));
    assert!(!c.proven_in_motion);
    assert_eq!(c.bounds[0].gap, 0.0, "the reach bound does not decide it");
    let margin = c.margin.unwrap();
    // The CoM at least 1 cm and at most 30 cm beyond the support polygon.
    assert!(margin > 0.01 && margin < 0.3, "{margin}");
    assert!(c.sentence().starts_with("proven unable at rest (balance)"));
    // 20 cm nearer, the bound no longer decides.
    s.holes[0].position[0] = 1.6;
    let b = statics::balance_bound(&StaticsModel::new(&s, &male(1.75, 25.0)).unwrap(), &s, 0);
    assert!(b.gap < 0.0, "{b:?}");
}

/// The balance relaxation holds for every configuration: for random joint angles, with
/// the "hole" at the configuration's own tool tip and each sole box a 2 cm cube around
/// the configuration's own sole frame, the bound on (CoM − sole)·u never exceeds the
/// configuration's value, along random horizontal directions.
#[test]
fn balance_bound_holds_for_random_configurations() {
    let s = scenario_b();
    let mut rng = SplitMix64(0x2545_F491_4F6C_DD1D);
    for m in [male(1.50, 16.0), male(1.95, 34.0)] {
        let sm = StaticsModel::new(&s, &m).unwrap();
        let mut data = Data::new(&sm.model);
        let (mut slack_sum, mut n, mut tightest) = (0.0, 0usize, f64::INFINITY);
        for _ in 0..60 {
            let q = random_joints(&sm.model, &mut rng);
            let com = dhm::center_of_mass(&sm.model, &mut data, &q);
            let tip = dhm::algorithms::kinematics::frame_position(&sm.model, &data, sm.tip);
            let soles = sm.sole_placements(&data).map(|p| p.translation.vector);
            let cube = Vector3::repeat(0.01);
            let regions = soles.map(|p| (p - cube, p + cube));
            let body = statics::balance::RelaxedBody::new(&sm, &tip, &regions);
            for _ in 0..2 {
                let a = std::f64::consts::TAU * rng.uniform();
                let u = nalgebra::Vector2::new(a.cos(), a.sin());
                let least = body.least_com_ahead(u);
                for k in 0..2 {
                    assert!(least[k].is_finite(), "unsolved");
                    let actual = (com - soles[k]).xy().dot(&u);
                    assert!(actual >= least[k], "{actual} < {}", least[k]);
                    slack_sum += actual - least[k];
                    tightest = tightest.min(actual - least[k]);
                    n += 1;
                }
            }
        }
        // Not vacuous, though loose on arbitrary configurations (each length relaxed to
        // "at most" lets the relaxed body fold its CoM back towards the sole: measured
        // mean slack 0.49 H, tightest 0.24–0.26 H for H = 1.50 and 1.95 m); its power
        // where it matters is the deep-belt proof below.
        let mean = slack_sum / n as f64;
        let h = m.height_m;
        assert!(
            mean < 0.6 * h && tightest < 0.3 * h,
            "mean slack {mean}, tightest {tightest}"
        );
    }
}

/// A campaign starts with the statics: on a hole that only the tallest worker can reach,
/// the shorter one is proven unable in every motion, gets no seed and no candidate of the
/// search, while the taller one is searched.
#[test]
fn a_campaign_spends_nothing_on_a_worker_proven_unable() {
    let mut s = scenario_b();
    s.population.heights = wsm_core::scenario::Axis::List(vec![1.50, 1.95]);
    s.population.bmis = wsm_core::scenario::Axis::List(vec![25.0]);
    // The holes moved ahead until the short worker's reach gap exceeds ε_p by 15 cm on
    // each; the tall worker still reaches them.
    let short = StaticsModel::new(&s, &male(1.50, 25.0)).unwrap();
    let tall = StaticsModel::new(&s, &male(1.95, 25.0)).unwrap();
    let y: Vec<f64> = s.holes.iter().map(|h| h.position[1]).collect();
    let mut x = s.conveyor.front_x;
    loop {
        for (h, &yh) in s.holes.iter_mut().zip(&y) {
            h.position = [x, yh, 1.0];
        }
        let gap = |sm: &StaticsModel| {
            (0..s.holes.len())
                .map(|h| bound::reach_bound(sm, &s, h).gap)
                .fold(f64::INFINITY, f64::min)
        };
        if gap(&short) > s.thresholds.eps_p + 0.15 {
            assert_eq!(gap(&tall), 0.0, "x = {x}");
            break;
        }
        x += 0.01;
        assert!(x < 5.0);
    }
    let config = wsm_core::campaign::CampaignConfig {
        algorithm: mtme::AlgorithmConfig::named("mt-cma-me").unwrap(),
        evaluations: 300,
        seed: 1,
        threads: 1,
        progress: Default::default(),
        init_from: None,
        seeds_extra: false,
        stop: Default::default(),
    };
    let mut c = wsm_core::campaign::new_campaign(&s, &config).unwrap();
    let map = c.statics.as_ref().unwrap();
    assert!(
        map.cells[0].proven_in_every_motion(),
        "{}",
        map.cells[0].sentence()
    );
    assert!(
        !map.cells[1].proven_in_every_motion(),
        "{}",
        map.cells[1].sentence()
    );
    assert!(!c.state.seeds.is_empty());
    assert!(c.state.seeds.iter().all(|k| k.task == 1));
    use mtme::Optimizer;
    let batch = c.state.optimizer.ask();
    assert!(!batch.is_empty() && batch.iter().all(|k| k.task == 1));
    // The settle rule: with the tall worker suitable, every cell is settled.
    let rule = wsm_core::campaign::SettleRule {
        batches: 3,
        excluded: vec![true, false],
    };
    let mut archive: mtme::Archive<()> = mtme::Archive::new(2);
    assert_eq!(rule.settled(&archive, &[]), None);
    archive.insert(1, &[0.5; 10], mtme::Evaluation::new(1.0, true, ()), 1);
    assert!(rule.settled(&archive, &[]).unwrap().contains("every cell"));
}

/// The static map does not depend on the thread count (rows of the grid in parallel, each
/// row in BMI order with its warm starts).
#[test]
fn the_static_map_is_the_same_on_one_and_two_threads() {
    let mut s = scenario_b();
    s.population.heights = wsm_core::scenario::Axis::List(vec![1.50, 1.95]);
    s.population.bmis = wsm_core::scenario::Axis::List(vec![16.0, 25.0, 34.0]);
    let one = statics::StaticMap::compute(&s, 1).unwrap();
    let two = statics::StaticMap::compute(&s, 2).unwrap();
    assert_eq!(one.cells.len(), 6);
    assert_eq!(one.cells, two.cells);
    assert_eq!(one.grids, two.grids);
}

/// A stance seed stands where the posture at rest stands fore-aft and keeps the seed's
/// lateral stance: on B's 1.50 m / BMI 25 worker the posture search settles on feet about
/// 13 cm apart, which balance at rest but roll a foot over its edge in motion.
#[test]
fn a_stance_seed_keeps_the_seeds_width_and_the_postures_fore_aft_stance() {
    let mut s = scenario_b();
    s.population.heights = wsm_core::scenario::Axis::List(vec![1.50]);
    s.population.bmis = wsm_core::scenario::Axis::List(vec![25.0]);
    let map = statics::StaticMap::compute(&s, 1).unwrap();
    let cell = &map.cells[0];
    assert_eq!(cell.verdict, StaticVerdict::ReachableAtRest);
    let feet = cell.posture.as_ref().unwrap().feet; // [dx, dy, x_root, y_root]
    let seed = s.search.to_physical(&s.search.seed_genomes().unwrap()[0]);
    assert!(
        feet[1] < seed[7] - 0.1,
        "the posture at rest is narrower than the seed: {feet:?}"
    );
    let ev = wsm_core::campaign::ActivityEvaluator::new(s.clone());
    let seeds = wsm_core::campaign::stance_seed_candidates(&ev, &map);
    assert_eq!(seeds.len(), 1);
    assert_eq!(seeds[0].task, 0);
    let p = s.search.to_physical(&seeds[0].genome);
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    // Everything but the fore-aft feet parameters is the seed's.
    for k in (0..10).filter(|&k| k != 6 && k != 8) {
        assert!(
            close(p[k], seed[k]),
            "parameter {k}: {} vs {}",
            p[k],
            seed[k]
        );
    }
    assert!(
        close(p[6], feet[0]) && close(p[8], feet[2]),
        "{p:?} vs {feet:?}"
    );
}
