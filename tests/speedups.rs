//! The speed-ups of the evaluation change nothing that matters: with every one of them on
//! (the defaults) and off, the reference behaviour gives the same f_ergo, ε_p and ε_r to
//! 1e-9 relative (of the C_perf threshold for ε_p and ε_r far below it), and 40 seeded
//! random behaviours end the same way (same termination, or completion). Run with
//! `cargo test --release`.

use rayon::prelude::*;
use wsm_core::activity::evaluate::{EvalOptions, Outcome, evaluate, params_from_genome};
use wsm_core::scenario::Scenario;

fn scenario(speedups: bool) -> Scenario {
    let mut s = Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).unwrap();
    s.simulation.single_dynamics_pass = speedups;
    s.simulation.physics.merge_locked_links = speedups;
    s
}

fn male(h: f64, bmi: f64) -> dhm::Morphology {
    dhm::Morphology::new(h, bmi, dhm::Sex::Male).unwrap()
}

/// Equal to 1e-9 relative, or to 1e-9 of `scale` (the C_perf threshold of the quantity)
/// when both are far below it: round-off on an ε_r of 0.005° is not a change.
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(scale).max(1e-300)
}

#[test]
#[ignore = "full tier: 82 evaluations of scenario B, about 5 min on 2 cores"]
fn the_speedups_keep_the_reference_evaluation_and_every_ending() {
    let (new, old) = (scenario(true), scenario(false));
    let reference = "posture_gain=250,hand_gain=6000,torque_weight=1,feet_x_root=0.25,\
        feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,legs_posture_weight=10";
    let mut jobs: Vec<(f64, f64, Vec<f64>)> = vec![(
        1.75,
        24.0,
        new.search
            .to_genome(&new.search.parse_params(reference).unwrap())
            .to_vec(),
    )];
    let mut rng = dhm::sampling::SplitMix64(2026);
    for _ in 0..40 {
        let h = 1.50 + 0.45 * rng.uniform();
        let b = 16.0 + 18.0 * rng.uniform();
        jobs.push((h, b, (0..10).map(|_| rng.uniform()).collect()));
    }
    let run = |s: &Scenario, (h, b, g): &(f64, f64, Vec<f64>)| -> Outcome {
        evaluate(
            s,
            &male(*h, *b),
            &params_from_genome(s, g),
            EvalOptions::default(),
        )
        .unwrap()
    };
    let pairs: Vec<(Outcome, Outcome)> = jobs
        .par_iter()
        .map(|j| (run(&new, j), run(&old, j)))
        .collect();
    let (a, b) = (&pairs[0].0, &pairs[0].1);
    assert!(a.ended.is_none() && b.ended.is_none());
    let th = &new.thresholds;
    for (x, y, scale, what) in [
        (a.costs.f_ergo, b.costs.f_ergo, 0.0, "f_ergo"),
        (a.costs.eps_p, b.costs.eps_p, th.eps_p, "eps_p"),
        (a.costs.eps_r, b.costs.eps_r, th.eps_r_deg, "eps_r"),
    ] {
        assert!(close(x, y, scale), "{what}: {x} vs {y}");
    }
    let mut completed = 0;
    for (i, (x, y)) in pairs.iter().enumerate().skip(1) {
        let end = |o: &Outcome| o.ended.as_ref().map(|e| e.reason);
        assert_eq!(end(x), end(y), "random genome {i}");
        completed += usize::from(x.ended.is_none());
    }
    eprintln!(
        "reference f_ergo {:.12} vs {:.12}; {completed} of 40 random genomes complete with and without",
        a.costs.f_ergo, b.costs.f_ergo
    );
}
