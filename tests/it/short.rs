//! The short scenario of the plumbing tests (`tests/scenarios/short_b.toml`): scenario B
//! with a 3.4 s activity on a 2 × 2 grid, 8 evaluations, no recordings, no kept motions
//! and no statics (so that a campaign's first batch is exactly its seeds). This module gives
//! it to the other modules and checks that it is B in everything else, so that a change to
//! B that the short scenario misses fails here rather than in a test of run directories.

use std::path::Path;

use wsm_core::scenario::Scenario;

/// The path of the short scenario, relative to the package root (the tests' directory).
pub const PATH: &str = "tests/scenarios/short_b.toml";

/// The short scenario's text.
pub fn text() -> String {
    std::fs::read_to_string(PATH).unwrap()
}

/// The short scenario.
pub fn scenario() -> Scenario {
    Scenario::from_file(Path::new(PATH)).unwrap()
}

#[test]
fn the_short_scenario_is_b_with_a_short_activity_on_a_small_grid() {
    let short = scenario();
    let b = Scenario::from_file(Path::new("assets/scenario_b.toml")).unwrap();
    assert!(
        (short.duration() - 3.4).abs() < 1e-12,
        "{}",
        short.duration()
    );
    assert!(short.duration() < b.duration() / 2.0);
    let grid: Vec<(f64, f64)> = short
        .morphologies()
        .iter()
        .map(|m| (m.height_m, m.bmi))
        .collect();
    let want = [(1.60, 20.0), (1.60, 28.0), (1.85, 20.0), (1.85, 28.0)];
    assert_eq!(grid.len(), want.len(), "{grid:?}");
    for ((h, b), (wh, wb)) in grid.iter().zip(want) {
        assert!((h - wh).abs() < 1e-9 && (b - wb).abs() < 1e-9, "{grid:?}");
    }
    assert!(short.campaign.record.is_empty());
    assert!(
        !short.campaign.motions,
        "no replay of the elites in plumbing tests"
    );
    assert!(!short.search.seeds.is_empty(), "B's seed behaviour is kept");
    let mut like_b = b;
    like_b.scenario = short.scenario.clone();
    like_b.timeline = short.timeline.clone();
    like_b.population = short.population.clone();
    like_b.campaign = short.campaign.clone();
    assert_eq!(like_b, short, "the short scenario differs from B elsewhere");
}
