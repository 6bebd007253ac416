//! The shipped reference verdicts (`assets/reference/scenario_{a,b}.csv`, made by
//! `wsm reference`) hold: each covers the 9-morphology panel, its parameters are its genome
//! in physical units, and re-evaluating every behaviour gives its verdict and f_suit back
//! (the evaluation is deterministic). Run with `cargo test --release`.

use std::path::Path;

use rayon::prelude::*;
use wsm_core::reference::{PANEL_BMIS, PANEL_HEIGHTS, read_reference_csv, replay};
use wsm_core::scenario::Scenario;

fn check(name: &str) {
    let scenario = Scenario::from_file(Path::new(&format!("assets/{name}.toml"))).unwrap();
    let rows = read_reference_csv(Path::new(&format!("assets/reference/{name}.csv"))).unwrap();
    let mut panel: Vec<(f64, f64)> = rows.iter().map(|r| (r.height_m, r.bmi)).collect();
    panel.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let expected: Vec<(f64, f64)> = PANEL_HEIGHTS
        .iter()
        .flat_map(|&h| PANEL_BMIS.iter().map(move |&b| (h, b)))
        .collect();
    assert_eq!(
        panel, expected,
        "{name}: the panel's 9 morphologies, once each"
    );
    for r in &rows {
        assert!(r.evaluations >= 1, "{name}: {r:?}");
        let p = scenario.search.to_physical(&r.genome);
        assert_eq!(p.len(), r.parameters.len());
        for (a, b) in p.iter().zip(&r.parameters) {
            assert!(
                (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                "{name}: {a} vs {b}"
            );
        }
    }
    let replays: Vec<_> = rows
        .par_iter()
        .map(|r| replay(&scenario, r).unwrap())
        .collect();
    for (r, now) in rows.iter().zip(replays) {
        assert_eq!(
            now.verdict, r.verdict,
            "{name} {} m BMI {}: verdict",
            r.height_m, r.bmi
        );
        let tol = 1e-9 * r.f_suit.abs().max(1.0);
        assert!(
            (now.f_suit - r.f_suit).abs() <= tol,
            "{name} {} m BMI {}: f_suit {} now, {} shipped",
            r.height_m,
            r.bmi,
            now.f_suit,
            r.f_suit
        );
    }
}

#[test]
fn scenario_b_reference_replays() {
    check("scenario_b");
}

#[test]
fn scenario_a_reference_replays() {
    check("scenario_a");
}
