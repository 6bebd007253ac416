//! `wsm sweep` on a tiny budget: two belt depths on the short scenario (`crate::short`).
//! Checks the sweep's outputs, that the second campaign starts from the first one's elites
//! (the warm start), that running the same sweep again continues it without evaluating
//! anything, and that another sweep in the same directory is refused. Run with
//! `cargo test --release`.

use std::path::PathBuf;

use wsm_core::outputs::read_evaluations_csv;
use wsm_core::sweep::{SweepAxis, SweepSpec, parse_axis, run_sweep};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wsm-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn spec(axis: SweepAxis) -> SweepSpec {
    let o = |k: &str, v: &str| (k.to_string(), v.to_string());
    SweepSpec {
        scenario: PathBuf::from(crate::short::PATH),
        axis,
        overrides: vec![o("search.seeds", "[]")],
        evaluations: Some(4),
        seed: Some(5),
    }
}

#[test]
fn a_tiny_sweep_writes_its_report_warm_starts_and_continues() {
    let out = tmp("depth");
    let spec = spec(parse_axis("conveyor.depth=0.80:0.90:2").unwrap());
    let points = run_sweep(
        &spec,
        &out,
        0,
        &Default::default(),
        &Default::default(),
        |_, _, _| {},
    )
    .unwrap();
    assert_eq!(points.len(), 2);
    assert!(points.iter().all(|p| p.finished && p.evaluations == 4));
    assert_eq!(
        points.iter().map(|p| p.value).collect::<Vec<_>>(),
        [0.8, 0.9]
    );
    // Each value is its own campaign with its own scenario value and report.
    for p in &points {
        let resolved = std::fs::read_to_string(p.dir.join("resolved_scenario.toml")).unwrap();
        assert!(
            resolved.contains(&format!("depth = {}", p.value)),
            "{resolved}"
        );
        assert!(p.dir.join("report.html").is_file());
        assert_eq!(p.results.morphologies.len(), 4);
    }
    // The second campaign's first evaluations are the first campaign's elites, carried
    // over in physical units to the nearest target morphologies.
    let elites: Vec<&Vec<f64>> = points[0]
        .results
        .morphologies
        .iter()
        .filter(|m| m.parameters.iter().all(|v| v.is_finite()))
        .map(|m| &m.parameters)
        .collect();
    assert!(!elites.is_empty());
    let rows = read_evaluations_csv(&points[1].dir.join("evaluations.csv")).unwrap();
    assert_eq!(rows.len(), 4);
    let same = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * y.abs().max(1.0))
    };
    let carried = rows
        .iter()
        .take_while(|r| elites.iter().any(|e| same(&r.parameters, e)))
        .count();
    assert!(
        carried >= elites.len().min(4),
        "{carried} warm-start rows for {} elites",
        elites.len()
    );
    // sweep.csv: one row per value; sweep.html: the verdict, the curve, one map per value.
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0].starts_with("conveyor.depth,morphologies,suitable"));
    assert!(lines[1].starts_with("0.8,4,") && lines[2].starts_with("0.9,4,"));
    let html = std::fs::read_to_string(out.join("sweep.html")).unwrap();
    assert!(html.contains("id=\"verdict\"") && html.contains("id=\"sweep-fail-rate\""));
    assert_eq!(html.matches("class=\"suitability-map\"").count(), 2);
    assert_eq!(html.matches("<rect class=\"cell ").count(), 8);
    // `wsm report A B`: the two depths compared on one page, the differing verdicts listed.
    let cmp = out.join("compare.html");
    wsm_core::campaign::write_comparison_report(&points[0].dir, &points[1].dir, &cmp).unwrap();
    let page = std::fs::read_to_string(&cmp).unwrap();
    assert_eq!(page.matches("<rect class=\"cell ").count(), 8);
    let differ = points[0]
        .results
        .morphologies
        .iter()
        .zip(&points[1].results.morphologies)
        .filter(|(a, b)| a.status != b.status)
        .count();
    let table = &page[page.find("id=\"differences\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert_eq!(table.matches("<tr><td>").count(), differ);
    // The same sweep again: nothing evaluated, the same results.
    let before = std::fs::read(points[1].dir.join("evaluations.csv")).unwrap();
    let again = run_sweep(
        &spec,
        &out,
        0,
        &Default::default(),
        &Default::default(),
        |_, _, _| {},
    )
    .unwrap();
    assert_eq!(
        std::fs::read(points[1].dir.join("evaluations.csv")).unwrap(),
        before
    );
    for (a, b) in again.iter().zip(&points) {
        // (Debug text: NaN fields of unevaluated morphologies compare equal.)
        assert_eq!(
            format!("{:?}", a.results.morphologies),
            format!("{:?}", b.results.morphologies)
        );
    }
    // Another sweep in the same directory is refused.
    let other = self::spec(parse_axis("conveyor.depth=0.80:1.00:3").unwrap());
    let err = run_sweep(
        &other,
        &out,
        0,
        &Default::default(),
        &Default::default(),
        |_, _, _| {},
    )
    .unwrap_err();
    assert!(err.contains("holds another sweep"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}
