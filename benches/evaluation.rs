//! One full scenario-B evaluation (≈ 10 s of activity, 5 000 steps of 2 ms) for the
//! 1.75 m / BMI 24 worker with the hand-tuned behaviour of `tests/it/activity.rs`, on one
//! thread, side by side in one process:
//! * "new": every speed-up of the evaluation on (the defaults);
//! * "new_toes_jointed": the same with the locked toes as kinematic Rapier joints instead
//!   of welded into the feet (`simulation.physics.merge_locked_links` false);
//! * "old": the speed-ups that still have a switch off (`simulation.single_dynamics_pass`,
//!   `simulation.physics.merge_locked_links` false).
//!
//! Besides criterion's estimates, a plain loop (the three interleaved, so that they see the
//! same machine load) prints the median split between the controller (dhm terms + velocity
//! estimate + QP), the physics (Rapier steps) and the rest (set-up, costs).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wsm_core::activity::evaluate::{EvalOptions, evaluate};
use wsm_core::scenario::Scenario;

const REFERENCE: &str = "posture_gain=250,hand_gain=6000,torque_weight=1,feet_x_root=0.25,\
    feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,legs_posture_weight=10";

/// Scenario B and the reference behaviour; with `old`, the switchable speed-ups off; `merge` sets
/// `simulation.physics.merge_locked_links` alone.
fn setup(old: bool, merge: bool) -> (Scenario, dhm::Morphology, wbc::ControllerParams) {
    let mut s = Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).unwrap();
    if old {
        s.simulation.single_dynamics_pass = false;
    }
    s.simulation.physics.merge_locked_links = merge;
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
    let setups = [
        ("new", setup(false, true)),
        ("new_toes_jointed", setup(false, false)),
        ("old", setup(true, false)),
    ];
    let mut split = vec![[Vec::new(), Vec::new(), Vec::new(), Vec::new()]; setups.len()];
    for _ in 0..5 {
        for (k, (_, (s, m, p))) in setups.iter().enumerate() {
            let o = evaluate(s, m, p, EvalOptions::default()).unwrap();
            assert!(
                o.ended.is_none(),
                "the reference behaviour must complete: {:?}",
                o.ended
            );
            let t = o.timing;
            split[k][0].push(t.controller + t.physics + t.other);
            split[k][1].push(t.controller);
            split[k][2].push(t.physics);
            split[k][3].push(t.other);
        }
    }
    let mut totals = Vec::new();
    for ((name, _), sp) in setups.iter().zip(split) {
        let [total, ctrl, phys, rest] = sp.map(median);
        totals.push(total);
        println!(
            "evaluation [{name}] split (median of 5): total {total:.3} s = controller {ctrl:.3} s \
             + physics {phys:.3} s + rest {rest:.3} s"
        );
    }
    println!(
        "evaluation: new / old = {:.3}, new / new_toes_jointed = {:.3}",
        totals[0] / totals[2],
        totals[0] / totals[1]
    );
    let mut g = c.benchmark_group("evaluation");
    g.sample_size(10);
    for (name, (s, m, p)) in &setups {
        g.bench_function(format!("scenario_b_1.75m_bmi24_{name}"), |b| {
            b.iter(|| black_box(evaluate(s, m, p, EvalOptions::default()).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
