//! One full scenario-B evaluation (≈ 10 s of activity, 5 000 steps of 2 ms) for the
//! 1.75 m / BMI 24 worker with the hand-tuned behaviour of `tests/it/activity.rs`, on one
//! thread. Besides criterion's estimate, a plain loop of 5 evaluations prints the median
//! split between the controller (dhm terms + velocity estimate + QP), the physics (Rapier
//! steps) and the rest (set-up, costs). The speed-ups of issue #12 and #30 have no switch
//! left; comparing with an older version means building both
//! (docs/experiments/2026-12-22-fast-evaluation.md).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wsm_core::activity::evaluate::{EvalOptions, evaluate};
use wsm_core::scenario::Scenario;

const REFERENCE: &str = "posture_gain=250,hand_gain=6000,torque_weight=1,feet_x_root=0.25,\
    feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,legs_posture_weight=10";

/// Scenario B and the reference behaviour.
fn setup() -> (Scenario, dhm::Morphology, wbc::ControllerParams) {
    let s = Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).unwrap();
    let phys = s.search.parse_params(REFERENCE).unwrap();
    let mut p = s.controller.clone();
    p.set_optimised_physical(&phys);
    (
        s,
        dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap(),
        p,
    )
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

fn bench(c: &mut Criterion) {
    let (s, m, p) = setup();
    let mut split = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..5 {
        let o = evaluate(&s, &m, &p, EvalOptions::default()).unwrap();
        assert!(
            o.ended.is_none(),
            "the reference behaviour must complete: {:?}",
            o.ended
        );
        let t = o.timing;
        split[0].push(t.controller + t.physics + t.other);
        split[1].push(t.controller);
        split[2].push(t.physics);
        split[3].push(t.other);
    }
    let [total, ctrl, phys, rest] = split.map(median);
    println!(
        "evaluation split (median of 5): total {total:.3} s = controller {ctrl:.3} s \
         + physics {phys:.3} s + rest {rest:.3} s"
    );
    let mut g = c.benchmark_group("evaluation");
    g.sample_size(10);
    g.bench_function("scenario_b_1.75m_bmi24", |b| {
        b.iter(|| black_box(evaluate(&s, &m, &p, EvalOptions::default()).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
