//! Scenario files: the shipped ones load; malformed ones give errors naming key and line.

use std::path::Path;

use wsm_core::scenario::{Scenario, ScenarioError};

fn shipped(name: &str) -> (String, Scenario) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    (text, s)
}

/// The shipped scenarios are one workstation at two belt depths: the holes follow the belt's
/// far edge, and each carries the seed behaviour tuned by hand on its own belt (B's seed
/// falls on A's deeper belt).
#[test]
fn shipped_scenarios_differ_only_in_belt_depth_and_seed() {
    let (_, a) = shipped("scenario_a.toml");
    let (_, b) = shipped("scenario_b.toml");
    assert_eq!(a.conveyor.depth, 1.00);
    assert_eq!(b.conveyor.depth, 0.80);
    assert_eq!(a.morphologies().len(), 100);
    assert_eq!(a.holes.len(), 2);
    // The holes sit on the panel at the belt's far edge.
    for s in [&a, &b] {
        for h in &s.holes {
            assert!((h.position[0] - (s.conveyor.front_x + s.conveyor.depth)).abs() < 1e-12);
        }
        assert!(
            (s.duration() - 10.0).abs() < 1.0,
            "activity lasts {} s",
            s.duration()
        );
    }
    let mut b2 = b.clone();
    b2.conveyor.depth = 1.0;
    for (hb, ha) in b2.holes.iter_mut().zip(&a.holes) {
        hb.position = ha.position;
    }
    b2.scenario = a.scenario.clone();
    assert_ne!(a.search.seeds, b.search.seeds);
    b2.search.seeds = a.search.seeds.clone();
    assert_eq!(a, b2);
}

#[test]
fn a_bare_name_is_found_in_assets() {
    let s = Scenario::from_file(Path::new("scenario_a.toml")).unwrap();
    assert_eq!(s.conveyor.depth, 1.0);
}

#[test]
fn resolved_scenario_round_trips() {
    let (_, a) = shipped("scenario_a.toml");
    let text = a.to_toml_string();
    let back = Scenario::from_toml_str(&text, "<resolved>").unwrap();
    assert_eq!(a, back);
}

fn error_of(text: &str) -> ScenarioError {
    Scenario::from_toml_str(text, "test.toml").expect_err("should be rejected")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn unknown_key_is_named_with_its_line() {
    let (text, _) = shipped("scenario_b.toml");
    let bad = text.replace("length = 2.0", "length = 2.0\nlenght = 3.0");
    let e = error_of(&bad).to_string();
    let line = line_of(&bad, "lenght");
    assert!(
        e.contains("lenght") && e.contains(&format!("line {line}")),
        "{e}"
    );
}

#[test]
fn wrong_type_is_named_with_its_line() {
    let (text, _) = shipped("scenario_b.toml");
    let bad = text.replace("mass = 2.0", "mass = \"heavy\"");
    let e = error_of(&bad).to_string();
    let line = line_of(&bad, "\"heavy\"");
    assert!(
        e.contains("mass") && e.contains(&format!("line {line}")),
        "{e}"
    );
}

#[test]
fn semantic_errors_name_key_and_line() {
    let (text, _) = shipped("scenario_b.toml");
    let cases = [
        ("depth = 0.80", "depth = -0.80", "conveyor.depth"),
        (
            "position = [0.80, -0.10, 1.15]",
            "position = [5.80, -0.10, 1.15]",
            "holes[1].position",
        ),
        (
            "bmis = { min = 16.0, max = 34.0, count = 10 }",
            "bmis = { min = 16.0, max = 34.0, count = 0 }",
            "population.bmis.count",
        ),
        (
            "holder_position = [-0.15, -0.40, 0.95]",
            "holder_position = [-2.15, -2.40, 0.95]",
            "tool.holder_position",
        ),
        (
            "foot_tilt_deg = 5.0",
            "foot_tilt_deg = -5.0",
            "thresholds.foot_tilt_deg",
        ),
        (
            "contact_settle = 0.1",
            "contact_settle = -0.1",
            "simulation.contact_settle",
        ),
        (
            "algorithm = \"mt-cma-me\"",
            "algorithm = \"ga\"",
            "campaign.algorithm",
        ),
    ];
    for (from, to, key) in cases {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from} not found");
        match error_of(&bad) {
            ScenarioError::Invalid { key: k, line, .. } => {
                assert_eq!(k, key);
                assert_eq!(line, line_of(&bad, to), "line of {key}");
            }
            other => panic!("{key}: unexpected error {other}"),
        }
    }
}

/// A retired switch ([`wsm_core::scenario::RETIRED_KEYS`]) in a scenario file is an error
/// naming it; in the text the program wrote for a run before it was retired (a
/// `resolved_scenario.toml`, a checkpoint's fingerprint, which carry every key) it is
/// dropped, and the text loads as the same scenario.
#[test]
fn a_retired_switch_is_refused_in_a_file_and_dropped_from_a_written_run() {
    let s = Scenario::from_file(Path::new("assets/scenario_b.toml")).unwrap();
    let written = s.to_toml_string();
    let old = written
        .replace(
            "[simulation]\n",
            "[simulation]\nsingle_dynamics_pass = true\n",
        )
        .replace(
            "[simulation.physics]\n",
            "[simulation.physics]\nmerge_locked_links = false\n",
        )
        .replace(
            "[controller.solver]\n",
            "[controller.solver]\nfast_rotations = true\nreuse_factorizations = true\n",
        );
    for key in [
        "single_dynamics_pass",
        "merge_locked_links",
        "fast_rotations",
        "reuse_factorizations",
    ] {
        assert!(old.contains(&format!("\n{key} = ")), "{key} not inserted");
    }
    assert_eq!(
        Scenario::from_written_toml_str(&old, "resolved_scenario.toml").unwrap(),
        s
    );
    match Scenario::from_toml_str(&old, "old.toml") {
        Err(ScenarioError::Invalid {
            key, line, message, ..
        }) => {
            assert_eq!(key, "simulation.single_dynamics_pass");
            assert_eq!(line, line_of(&old, "single_dynamics_pass = true"));
            assert!(message.contains("retired"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}
