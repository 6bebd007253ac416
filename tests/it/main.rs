//! The integration tests of the `wsm` package, one module per topic, in one test binary
//! (one link step instead of one per file). Run with `cargo test --release --test it`.
//!
//! Two tiers (`scripts/test.sh` and `scripts/test.sh --full`): the long replays and studies
//! are `#[ignore = "full tier: …"]` and run with `cargo test --release -- --include-ignored`.
//! Plumbing tests (run directories, resume, signals, sweeps) run on the short scenario of
//! `tests/data/short_b.toml` ([`short`]), not on the shipped scenarios.

#[path = "../physics_common/mod.rs"]
mod physics_common;

mod activity;
mod campaign;
mod cli;
mod golden;
mod hardening;
mod malformed_scenarios;
mod outputs;
mod physics_contacts;
mod physics_dynamics;
mod physics_guard;
mod physics_mapping;
mod population;
mod reba;
mod recording;
mod reference;
mod report_motion;
mod scenario;
mod short;
mod statics;
mod sweep;

/// Every file of tests/it/ is a module of this binary: a file added without its `mod`
/// line would never be compiled, and its tests would silently not run.
#[test]
fn every_file_of_tests_it_is_a_module() {
    let main = include_str!("main.rs");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it");
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if let Some(module) = name.strip_suffix(".rs")
            && module != "main"
            && !main.contains(&format!("\nmod {module};\n"))
        {
            missing.push(name);
        }
    }
    assert!(
        missing.is_empty(),
        "not a module of tests/it/main.rs: {missing:?}"
    );
}
