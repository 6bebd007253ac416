//! The screw-driving activity end to end in Rapier under the QP controller (issue #4):
//! a hand-tuned behaviour completes scenario B, standing still keeps the CoM in place,
//! bad set-ups end early with the right reason, random genomes never panic; the REBA an
//! evaluation keeps is that of its recorded postures.
//! Run with `cargo test --release` (debug builds are ~30× slower).

use std::sync::OnceLock;

use nalgebra::DVector;
use rayon::prelude::*;
use wsm_core::activity::costs::Termination;
use wsm_core::activity::evaluate::{EvalOptions, Outcome, evaluate, params_from_genome};
use wsm_core::activity::stance::{feet_placements, standing_configuration};
use wsm_core::activity::world::add_workstation;
use wsm_core::physics::WorldBuilder;
use wsm_core::reba;
use wsm_core::scenario::Scenario;

fn scenario_b() -> Scenario {
    Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).expect("scenario B")
}

fn male(h: f64, bmi: f64) -> dhm::Morphology {
    dhm::Morphology::new(h, bmi, dhm::Sex::Male).unwrap()
}

/// A hand-tuned behaviour for the 1.75 m / BMI 24 worker on scenario B, the best of a
/// 96-point grid (`cargo run --release --example grid -- assets/scenario_b.toml 1.75 24`):
/// physical units, Table I names.
const HAND_TUNED: &str = "posture_gain=250,hand_gain=6000,torque_weight=1,\
     feet_x_root=0.25,feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,\
     legs_posture_weight=10";

fn run(s: &Scenario, h: f64, bmi: f64, params: &str) -> Outcome {
    run_with(s, h, bmi, params, EvalOptions::default())
}

fn run_with(s: &Scenario, h: f64, bmi: f64, params: &str, options: EvalOptions) -> Outcome {
    let phys = s.search.parse_params(params).unwrap();
    let mut p = s.controller.clone();
    p.set_optimised_physical(&phys);
    evaluate(s, &male(h, bmi), &p, options).unwrap()
}

/// The hand-tuned behaviour of the 1.75 m / BMI 24 worker on scenario B as shipped,
/// evaluated once for every test of this module that needs it: (without the time series,
/// with it).
fn hand_tuned() -> &'static (Outcome, Outcome) {
    static OUTCOMES: OnceLock<(Outcome, Outcome)> = OnceLock::new();
    OUTCOMES.get_or_init(|| {
        let s = scenario_b();
        rayon::join(
            || run(&s, 1.75, 24.0, HAND_TUNED),
            || run_with(&s, 1.75, 24.0, HAND_TUNED, EvalOptions { series: true }),
        )
    })
}

#[test]
fn hand_tuned_worker_completes_scenario_b() {
    let o = &hand_tuned().0;
    let c = &o.costs;
    eprintln!(
        "ended {:?}; eps_p {:.4} m, eps_r {:.2} deg, f_ergo {:.4}, slide {:.2} mm, tilt {:.2} deg, max tau ratio {:.3}",
        o.ended,
        c.eps_p,
        c.eps_r,
        c.f_ergo,
        o.foot_slide * 1e3,
        o.foot_tilt_deg,
        o.max_torque_ratio
    );
    assert!(o.ended.is_none(), "{:?}", o.ended);
    assert!(c.c_perf && c.eps_p <= 0.05 && c.eps_r <= 10.0, "{c:?}");
    assert!((c.f_suit - c.f_ergo).abs() < 1e-12 && c.f_ergo > 0.0 && c.f_ergo < 1.0);
    assert!(o.max_torque_ratio <= 1.0 + 1e-9, "{}", o.max_torque_ratio);
    assert!(
        o.foot_slide < 0.005,
        "feet slid {:.1} mm",
        o.foot_slide * 1e3
    );
    // The soles stay flat: well inside the 5° at which a foot counts as rolled over.
    assert!(
        o.foot_tilt_deg < 2.0,
        "a sole tilted {:.2}°",
        o.foot_tilt_deg
    );
}

#[test]
fn a_sole_that_tilts_or_lifts_beyond_its_threshold_ends_in_a_fall() {
    // The hand-tuned run tilts its soles by a few tenths of a degree (soft contacts):
    // with thresholds below that, the same run must end as a fall when it crosses them.
    let mut s = scenario_b();
    s.thresholds.foot_tilt_deg = 0.05;
    let o = run(&s, 1.75, 24.0, HAND_TUNED);
    assert_early(&o, &s, &[Termination::Fall]);
    let e = o.ended.as_ref().unwrap();
    assert!(e.detail.contains("tilted"), "{e:?}");
    assert!(o.foot_tilt_deg > 0.05, "{}", o.foot_tilt_deg);
    let mut s = scenario_b();
    s.thresholds.foot_lift = 1e-6;
    let o = run(&s, 1.75, 24.0, HAND_TUNED);
    assert_early(&o, &s, &[Termination::Fall]);
    assert!(
        o.ended.as_ref().unwrap().detail.contains("lifted"),
        "{:?}",
        o.ended
    );
}

#[test]
fn standing_still_in_n_pose_keeps_the_com_within_1_cm_for_3_s() {
    let s = scenario_b();
    let model = dhm::build_human(&male(1.75, 24.0)).unwrap();
    let (left, right) = feet_placements(&s, 0.0, 0.17, 0.0, 0.35);
    let q0 = standing_configuration(&model, &left, &right).unwrap();
    let v0 = DVector::zeros(model.nv());
    let mut physics = add_workstation(
        WorldBuilder::new(&model, s.simulation.physics.clone()).state(&q0, &v0),
        &s,
    )
    .build()
    .unwrap();
    let toes: Vec<usize> = ["left_toe_extension", "right_toe_extension"]
        .iter()
        .map(|n| model.dofs.iter().position(|d| &d.name == n).unwrap())
        .collect();
    physics.lock_dofs(&toes).unwrap();
    let mut data = dhm::Data::new(&model);
    dhm::compute_all_terms(&model, &mut data, &q0, &v0);
    let com0 = data.com;
    let sole = model.sole.unwrap();
    let extent =
        wbc::tasks::com::support_extent(&[left, right], (0.5 * sole.length, 0.5 * sole.width));
    let mut ctrl = wbc::Controller::new(&model, s.controller.clone()).unwrap();
    ctrl.set_locked_dofs(&toes);
    ctrl.set_foot_placement(wbc::Foot::Left, left);
    ctrl.set_foot_placement(wbc::Foot::Right, right);
    ctrl.set_posture_target(q0.rows(7, model.n_actuated()).into_owned());
    ctrl.set_com_x_ref(wbc::tasks::com::normalized_x(com0.x, extent));
    let mut drift: f64 = 0.0;
    for _ in 0..1500 {
        let (q, v) = physics.state();
        dhm::compute_all_terms(&model, &mut data, &q, &v);
        let v = ctrl.contact_consistent_velocity(&model, &data, &v).unwrap();
        dhm::compute_all_terms(&model, &mut data, &q, &v);
        drift = drift.max((data.com - com0).xy().norm());
        let out = ctrl.step(&model, &data, &q, &v).unwrap();
        for (t, d) in out.tau.iter().zip(&model.dofs) {
            assert!(t.abs() <= d.tau_max + 1e-9);
        }
        physics.apply_torques(&out.tau).unwrap();
        physics.step().unwrap();
    }
    eprintln!("N-pose 3 s: CoM horizontal drift {:.3} mm", drift * 1e3);
    assert!(drift < 0.01, "CoM drifted {:.1} mm", drift * 1e3);
}

fn assert_early(o: &Outcome, s: &Scenario, reasons: &[Termination]) {
    let e = o.ended.as_ref().expect("an early termination");
    assert!(reasons.contains(&e.reason), "{e:?}");
    assert_eq!(o.costs.f_suit, s.thresholds.p1);
    assert!(o.simulated < 10.0);
}

#[test]
fn feet_inside_the_belt_footprint_end_in_conveyor_collision() {
    let s = scenario_b();
    // Feet midpoint 5 cm behind the belt's front edge: the toes are inside its footprint.
    let o = run(&s, 1.75, 24.0, "feet_x_root=0.4,feet_y_root=0.3");
    assert_early(&o, &s, &[Termination::ConveyorCollision]);
    assert!(o.ended.unwrap().time < 0.1);
}

#[test]
fn the_upper_body_and_the_tool_may_rest_on_the_belt() {
    // Only a lower-body segment touching the belt ends the activity. With the belt top
    // raised from 0.75 to 0.92 m (holes unchanged) the tool is pushed onto the belt on
    // its way to the holes: the physics resolves that contact, the activity goes on, and
    // the time and force are measured.
    let mut s = scenario_b();
    s.conveyor.height = 0.92;
    let phys = s.search.parse_params(HAND_TUNED).unwrap();
    let mut p = s.controller.clone();
    p.set_optimised_physical(&phys);
    let o = evaluate(&s, &male(1.75, 24.0), &p, EvalOptions { series: true }).unwrap();
    eprintln!(
        "ended {:?}; belt contact {:.2} s, peak {:.1} N, eps_p {:.3}",
        o.ended, o.belt_contact_time, o.belt_peak_force, o.costs.eps_p
    );
    assert!(
        o.ended
            .as_ref()
            .is_none_or(|e| e.reason != Termination::ConveyorCollision),
        "{:?}",
        o.ended
    );
    assert!(o.belt_contact_time > 1.0, "{}", o.belt_contact_time);
    assert!(o.belt_peak_force > 10.0, "{}", o.belt_peak_force);
    let series = o.series.unwrap();
    let recorded_peak = series.belt_force.iter().cloned().fold(0.0, f64::max);
    // The time and the peak count the steps the series records: a force on a predicted
    // contact a little farther than `touch_distance` is a contact too.
    assert!(
        recorded_peak > 0.0 && recorded_peak <= o.belt_peak_force + 1e-9,
        "recorded peak {recorded_peak} N against the outcome's {} N",
        o.belt_peak_force
    );
    // At the shipped belt height the reference behaviour never touches it.
    let o = &hand_tuned().0;
    assert_eq!((o.belt_contact_time, o.belt_peak_force), (0.0, 0.0));
}

#[test]
fn the_outcome_reba_is_that_of_its_recorded_series() {
    // The REBA an evaluation keeps (sampled in the control loop whether or not the series
    // is kept) equals the REBA of its recorded series computed afterwards, exactly; and
    // keeping the series changes nothing.
    let s = scenario_b();
    let (without, o) = hand_tuned();
    let ts = o.series.as_ref().unwrap();
    let task = reba::tool_task(s.tool.mass);
    let discrete = reba::reba_series(ts.postures(), &task);
    let continuous = reba::reba_continuous_series(ts.postures(), &task);
    assert_eq!(discrete.len(), ts.t.len());
    assert!(ts.t.len() > 100, "{} samples", ts.t.len());
    let (peak, mean) = reba::peak_and_mean(&ts.t, &discrete);
    assert_eq!((o.reba.peak, o.reba.mean), (peak, mean));
    let (c_peak, c_mean) = reba::peak_and_mean_continuous(&ts.t, &continuous);
    assert_eq!(
        (o.reba.continuous_peak, o.reba.continuous_mean),
        (c_peak, c_mean)
    );
    eprintln!("REBA {:?}", o.reba);
    assert!(1.0 <= o.reba.mean && o.reba.mean <= o.reba.peak && o.reba.peak <= 15.0);
    assert!(o.reba.peak.fract() == 0.0);
    let r = &o.reba;
    assert!(1.0 <= r.continuous_mean && r.continuous_mean <= r.continuous_peak);
    assert!(r.continuous_peak <= 15.0 && r.continuous_peak >= r.peak);
    assert!(without.series.is_none());
    assert_eq!(without.reba, o.reba);
    assert_eq!(without.costs, o.costs);
    assert_eq!(without.steps, o.steps);
}

#[test]
fn a_tool_holder_2_m_away_ends_in_tool_not_reached() {
    let mut s = scenario_b();
    s.tool.holder_position = [-0.15, -2.40, 0.95];
    let o = run(&s, 1.75, 24.0, HAND_TUNED);
    assert_early(&o, &s, &[Termination::ToolNotReached]);
    // Beyond trunk + arm from the hips: known before the first step, so no posture was
    // sampled for REBA.
    assert_eq!(o.steps, 0);
    assert!(o.reba.peak.is_nan() && o.reba.mean.is_nan());
    assert!(o.reba.continuous_peak.is_nan() && o.reba.continuous_mean.is_nan());
    // A grasp tolerance of 1 µm (the hand gets within 0.1 mm, not 1 µm):
    // found at the grasp.
    let mut s = scenario_b();
    s.thresholds.grasp_tolerance = 1e-6;
    let o = run(&s, 1.75, 24.0, HAND_TUNED);
    assert_early(&o, &s, &[Termination::ToolNotReached]);
    let grasp = s.timeline.settle + s.timeline.reach + s.timeline.grasp;
    assert!((o.ended.unwrap().time - grasp).abs() < 0.01);
}

#[test]
fn zero_torque_limits_end_in_a_fall_or_a_controller_failure() {
    let mut s = scenario_b();
    s.controller.bounds.torque_limit_scale = 0.0;
    let o = run(&s, 1.75, 24.0, HAND_TUNED);
    assert_early(&o, &s, &[Termination::Fall, Termination::ControllerFailure]);
}

/// `n` seeded random (height, BMI, genome) triples on scenario B: no panic, finite costs.
fn random_genomes(n: usize, seed: u64) {
    let s = scenario_b();
    let mut st = dhm::sampling::SplitMix64(seed);
    let jobs: Vec<(f64, f64, Vec<f64>)> = (0..n)
        .map(|_| {
            let h = 1.50 + 0.45 * st.uniform();
            let b = 16.0 + 18.0 * st.uniform();
            (h, b, (0..10).map(|_| st.uniform()).collect())
        })
        .collect();
    let outcomes: Vec<Outcome> = jobs
        .par_iter()
        .map(|(h, b, g)| {
            evaluate(
                &s,
                &male(*h, *b),
                &params_from_genome(&s, g),
                EvalOptions::default(),
            )
            .unwrap()
        })
        .collect();
    let mut reasons = std::collections::BTreeMap::new();
    for o in &outcomes {
        let c = &o.costs;
        assert!(c.f_suit.is_finite() && c.f_ergo.is_finite(), "{c:?}");
        match &o.ended {
            Some(e) => {
                assert_eq!(c.f_suit, s.thresholds.p1);
                *reasons.entry(e.reason.as_str()).or_insert(0) += 1;
            }
            None => {
                assert!(c.eps_p.is_finite() && c.eps_r.is_finite());
                assert!(c.f_suit < s.thresholds.p1);
                *reasons.entry("completed").or_insert(0) += 1;
            }
        }
        assert!(o.max_torque_ratio <= 1.0 + 1e-9);
    }
    eprintln!("{n} random genomes: {reasons:?}");
}

#[test]
fn fifty_random_genomes_never_panic_and_give_finite_costs() {
    random_genomes(50, 2026);
}

#[test]
#[ignore = "full tier: 1 000 evaluations, about 15 min on 2 cores"]
fn a_thousand_random_genomes_never_panic_and_give_finite_costs() {
    random_genomes(1000, 7);
}
