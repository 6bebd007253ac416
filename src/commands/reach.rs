//! `wsm reach SCENARIO`: the statics of every morphology of a scenario's population
//! ([`wsm_core::statics`]), in seconds, before any simulation: per morphology and hole,
//! proven unable (the deciding factor and the bound's margin), reachable at rest (the
//! posture's stance, CoM margin and peak torque ratio) or open. Writes `reach.csv`,
//! `reach.json` and `reach_map.png`/`.svg` into the output directory.

use std::path::PathBuf;

use wsm_core::scenario::Scenario;
use wsm_core::statics::{StaticMap, StaticVerdict};

use super::Overrides;

/// Arguments of `wsm reach`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML, or the bare name of a built-in one (`wsm scenarios`).
    pub scenario: PathBuf,
    /// Output directory (default: `runs/<scenario>_reach`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Threads (default: all cores). The map does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Runs `wsm reach`.
pub fn run(args: &Args) -> Result<(), String> {
    let scenario =
        Scenario::from_file_with(&args.scenario, &args.overrides.set).map_err(|e| e.to_string())?;
    super::warn_about_threads(args.threads);
    let dir = (args.out.clone()).unwrap_or_else(|| super::default_dir(&args.scenario, "_reach"));
    let map = StaticMap::compute(&scenario, args.threads).map_err(|e| e.to_string())?;
    let out =
        wsm_core::outputs::write_reach_outputs(&map, &scenario, &dir).map_err(|e| e.to_string())?;
    let (proven, rest, open) = map.counts();
    println!(
        "{}: {} morphologies × {} holes in {:.2} s: {proven} proven unable, {rest} reachable at rest, {open} open",
        map.scenario,
        map.cells.len(),
        map.holes.len(),
        map.seconds
    );
    for c in map
        .cells
        .iter()
        .filter(|c| c.verdict != StaticVerdict::ReachableAtRest)
    {
        println!("  {:.3} m, BMI {:.1}: {}", c.height_m, c.bmi, c.sentence());
    }
    println!("written to {}: {}", dir.display(), out.join(", "));
    Ok(())
}
