//! Golden values of the evaluation (issue #30.3): f_ergo, ε_p, ε_r and the ending of the
//! hand-tuned behaviour of the 1.75 m / BMI 24 worker on scenario B (the README's and
//! `activity.rs`'s), and of 8 seeded random (height, BMI, genome) triples on scenario B
//! (the seed of `activity.rs`'s random genomes: 3 complete or stop on C_perf out of reach,
//! 5 end early, in four ways), against the values written below (about 20 s on 2 cores:
//! the short scenario would save little, its random genomes all end at the grasp). They were computed once and committed
//! with the test; every change of the evaluation's code that is meant to be exact (a
//! speed-up, a refactoring) must leave them equal to 1e-9, and a change that is not must
//! say so and update them. This replaces the old-vs-new comparisons of the retired
//! speed-up switches. On a mismatch the test prints the values of the current code in the
//! form of the table below.

use rayon::prelude::*;
use wsm_core::activity::evaluate::{EvalOptions, Outcome, evaluate, params_from_genome};
use wsm_core::scenario::Scenario;

const HAND_TUNED: &str = "posture_gain=250,hand_gain=6000,torque_weight=1,\
     feet_x_root=0.25,feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,\
     legs_posture_weight=10";

/// One evaluation's golden values: (f_ergo, ε_p [m], ε_r [deg], steps, ending), the
/// ending `None` for a completed activity or (reason, simulated time [s]).
type Golden = (f64, f64, f64, usize, Option<(&'static str, f64)>);

/// The hand-tuned behaviour, 1.75 m / BMI 24, scenario B.
const REFERENCE: Golden = (
    0.10256906128634041,
    0.0010261905199424196,
    0.0053442968572650126,
    5000,
    None,
);

/// The 8 random triples of [`random_jobs`] on scenario B, in order.
const RANDOM: [Golden; 8] = [
    (0.1546157450779418, INF, INF, 198, Some(("fall", 0.396))),
    (
        0.07471971815641729,
        0.3563406226741178,
        0.040488174991278186,
        3061,
        None,
    ),
    (
        0.07092758044301427,
        0.40722103379374397,
        0.022660809498008968,
        2991,
        None,
    ),
    (0.0, INF, INF, 0, Some(("conveyor_collision", 0.0))),
    (
        0.07281902174832922,
        INF,
        INF,
        1500,
        Some(("tool_not_reached", 3.0)),
    ),
    (0.05584557549594465, INF, INF, 799, Some(("fall", 1.598))),
    (
        0.0904949817550537,
        0.6281108622524993,
        0.011044050710962596,
        2818,
        None,
    ),
    (0.0, INF, INF, 0, Some(("conveyor_collision", 0.0))),
];

/// ε_p and ε_r of an activity that ended early.
const INF: f64 = f64::INFINITY;

fn male(h: f64, bmi: f64) -> dhm::Morphology {
    dhm::Morphology::new(h, bmi, dhm::Sex::Male).unwrap()
}

/// 8 seeded (height [m], BMI, normalised genome) triples over the population's range.
fn random_jobs() -> Vec<(f64, f64, Vec<f64>)> {
    let mut rng = dhm::sampling::SplitMix64(2026);
    (0..8)
        .map(|_| {
            let h = 1.50 + 0.45 * rng.uniform();
            let b = 16.0 + 18.0 * rng.uniform();
            (h, b, (0..10).map(|_| rng.uniform()).collect())
        })
        .collect()
}

fn golden_of(o: &Outcome) -> Golden {
    let c = &o.costs;
    let ending = o.ended.as_ref().map(|e| (e.reason.as_str(), e.time));
    (c.f_ergo, c.eps_p, c.eps_r, o.steps, ending)
}

/// Equal to 1e-9 relative, or to 1e-9 of `scale` (the C_perf threshold of ε_p and ε_r)
/// when both are far below it.
fn close(a: f64, b: f64, scale: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(scale)
}

/// The differences between `now` and `want`, empty when they agree.
fn differences(what: &str, s: &Scenario, now: &Golden, want: &Golden) -> Vec<String> {
    let th = &s.thresholds;
    let mut out = Vec::new();
    for (name, a, b, scale) in [
        ("f_ergo", now.0, want.0, 0.0),
        ("eps_p", now.1, want.1, th.eps_p),
        ("eps_r", now.2, want.2, th.eps_r_deg),
    ] {
        if !close(a, b, scale) {
            out.push(format!("{what}: {name} {a:?} now, {b:?} golden"));
        }
    }
    if now.3 != want.3 {
        out.push(format!("{what}: {} steps now, {} golden", now.3, want.3));
    }
    let same_ending = match (now.4, want.4) {
        (None, None) => true,
        (Some((r, t)), Some((wr, wt))) => r == wr && close(t, wt, 0.0),
        _ => false,
    };
    if !same_ending {
        out.push(format!(
            "{what}: ending {:?} now, {:?} golden",
            now.4, want.4
        ));
    }
    out
}

#[test]
fn the_evaluation_gives_its_golden_values() {
    let b = Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).unwrap();
    let jobs = random_jobs();
    let (reference, random) = rayon::join(
        || {
            let phys = b.search.parse_params(HAND_TUNED).unwrap();
            let mut p = b.controller.clone();
            p.set_optimised_physical(&phys);
            golden_of(&evaluate(&b, &male(1.75, 24.0), &p, EvalOptions::default()).unwrap())
        },
        || {
            jobs.par_iter()
                .map(|(h, bmi, g)| {
                    let p = params_from_genome(&b, g);
                    golden_of(&evaluate(&b, &male(*h, *bmi), &p, EvalOptions::default()).unwrap())
                })
                .collect::<Vec<_>>()
        },
    );
    let mut diffs = differences("reference", &b, &reference, &REFERENCE);
    for (i, (now, want)) in random.iter().zip(&RANDOM).enumerate() {
        diffs.extend(differences(&format!("random {i}"), &b, now, want));
    }
    let table: String = random
        .iter()
        .map(|g| format!("    {g:?},\n").replace("inf", "INF"))
        .collect();
    assert!(
        diffs.is_empty(),
        "{}\nthe current values:\nconst REFERENCE: Golden = {reference:?};\nconst RANDOM: [Golden; 8] = [\n{table}];",
        diffs.join("\n")
    );
    // What the table covers: the reference completes, and the random triples both complete
    // and end early, so that a change to either path shows.
    assert!(REFERENCE.4.is_none());
    assert!(RANDOM.iter().any(|g| g.4.is_none()) && RANDOM.iter().any(|g| g.4.is_some()));
}
