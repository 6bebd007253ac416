//! The command-line tool's subcommands, as library functions (testable, reusable).

use std::path::{Path, PathBuf};

use crate::activity::{EvalOptions, evaluate, params_from_genome};
use crate::scenario::Scenario;

/// Parses `name=value,…` into the 10 optimised parameters (physical units), starting from
/// the centre of the scenario's ranges. Unknown names are an error listing the valid ones.
pub fn parse_params(scenario: &Scenario, text: &str) -> Result<[f64; 10], String> {
    let ranges = scenario.search.ranges();
    let mut values: [f64; 10] = std::array::from_fn(|i| 0.5 * (ranges[i][0] + ranges[i][1]));
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (k, v) = item
            .split_once('=')
            .ok_or_else(|| format!("`{item}` is not name=value"))?;
        let i = wbc::OPTIMISED_NAMES
            .iter()
            .position(|n| *n == k.trim())
            .ok_or_else(|| {
                format!(
                    "unknown parameter `{}`; known: {}",
                    k.trim(),
                    wbc::OPTIMISED_NAMES.join(", ")
                )
            })?;
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("`{}` is not a number for `{k}`", v.trim()))?;
        if !x.is_finite() {
            return Err(format!("`{k}` must be finite"));
        }
        values[i] = x;
    }
    Ok(values)
}

/// `wsm simulate`: one evaluation, costs printed; optional recording and plots.
pub fn simulate(
    scenario: &Path,
    height: f64,
    bmi: f64,
    params: &str,
    record: Option<&Path>,
    plots: Option<&Path>,
) -> Result<(), String> {
    let scenario = Scenario::from_file(scenario).map_err(|e| e.to_string())?;
    let morph =
        dhm::Morphology::new(height, bmi, scenario.population.sex).map_err(|e| e.to_string())?;
    let physical = parse_params(&scenario, params)?;
    let genome = scenario.search.to_genome(&physical);
    let p = params_from_genome(&scenario, &genome);
    let outcome = evaluate(
        &scenario,
        &morph,
        &p,
        EvalOptions {
            series: record.is_some() || plots.is_some(),
        },
    )?;
    let c = &outcome.costs;
    println!("scenario: {}", scenario.scenario.name);
    println!("morphology: height {height:.3} m, BMI {bmi:.1}");
    for (n, v) in wbc::OPTIMISED_NAMES.iter().zip(physical) {
        println!("  {n:<22} {v:>10.4}");
    }
    match &outcome.ended {
        Some(e) => println!(
            "termination: {} at t = {:.3} s ({})",
            e.reason.as_str(),
            e.time,
            e.detail
        ),
        None => println!("termination: none (completed {:.2} s)", outcome.simulated),
    }
    println!(
        "eps_p {:.4} m, eps_r {:.2} deg, C_perf {}",
        c.eps_p, c.eps_r, c.c_perf
    );
    println!(
        "f_perf {:.4}, f_ergo {:.4}, f_suit {:.4}",
        c.f_perf, c.f_ergo, c.f_suit
    );
    let t = &outcome.timing;
    println!(
        "wall time {:.2} s (controller {:.2} s, physics {:.2} s, other {:.2} s) for {} steps",
        t.controller + t.physics + t.other,
        t.controller,
        t.physics,
        t.other,
        outcome.steps
    );
    println!(
        "feet slide {:.1} mm, sole tilt {:.2} deg, max |tau|/tau_max {:.3}",
        outcome.foot_slide * 1e3,
        outcome.foot_tilt_deg,
        outcome.max_torque_ratio
    );
    if let Some(series) = &outcome.series {
        if let Some(path) = record {
            let model = dhm::build_human(&morph).map_err(|e| e.to_string())?;
            crate::recording::write_mcap(
                path,
                &model,
                &crate::activity::world::recording_world(&scenario),
                Some(&crate::activity::world::tool_geometry(&scenario)),
                series,
            )
            .map_err(|e| format!("{}: {e}", path.display()))?;
            println!("recording: {} ({} samples)", path.display(), series.t.len());
        }
        if let Some(dir) = plots {
            let files =
                crate::outputs::time_series_plots(series, dir).map_err(|e| e.to_string())?;
            println!("plots: {} files in {}", files.len(), dir.display());
        }
    }
    Ok(())
}

/// Arguments of `wsm campaign`.
#[derive(Debug, Clone)]
pub struct CampaignArgs {
    /// Scenario file (required unless resuming).
    pub scenario: Option<PathBuf>,
    /// Algorithm name override.
    pub algorithm: Option<String>,
    /// Budget override.
    pub evaluations: Option<u64>,
    /// Seed override.
    pub seed: Option<u64>,
    /// Evaluation threads (0: all cores).
    pub threads: usize,
    /// Run directory.
    pub out: Option<PathBuf>,
    /// Run directory to resume.
    pub resume: Option<PathBuf>,
    /// Show the progress bar.
    pub progress: bool,
}

/// `wsm campaign`: runs (or resumes) a campaign and writes its outputs.
pub fn campaign(args: CampaignArgs) -> Result<(), String> {
    let (run, dir) = match &args.resume {
        Some(dir) => (
            crate::campaign::resume(dir, args.threads, args.progress)?,
            dir.clone(),
        ),
        None => {
            let path = args
                .scenario
                .as_ref()
                .ok_or("a scenario file is needed (or --resume DIR)")?;
            let scenario = Scenario::from_file(path).map_err(|e| e.to_string())?;
            let mut config = crate::campaign::CampaignConfig::from_scenario(&scenario);
            if let Some(a) = &args.algorithm {
                config.algorithm = a.clone();
            }
            if let Some(n) = args.evaluations {
                config.evaluations = n;
            }
            if let Some(s) = args.seed {
                config.seed = s;
            }
            config.threads = args.threads;
            config.progress = args.progress;
            let dir = args.out.clone().unwrap_or_else(|| {
                let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
                PathBuf::from("runs").join(format!("{stem}-{}-{}", config.algorithm, config.seed))
            });
            (crate::campaign::run(scenario, &config, &dir)?, dir)
        }
    };
    let files = crate::campaign::write_outputs(&run, &dir)?;
    let r = crate::campaign::results(&run);
    let counts = crate::outputs::status_counts(&r);
    let evals = run.state.evaluations;
    println!(
        "{}: {} evaluations in {:.1} s ({:.2} evaluations/s), {}",
        r.algorithm,
        evals,
        run.wall_time,
        evals as f64 / run.wall_time.max(1e-9),
        counts.fail_text()
    );
    if !run.state.finished {
        println!(
            "stopped before the budget; continue with --resume {}",
            dir.display()
        );
    }
    println!("run directory {}: {} files", dir.display(), files.len() + 2);
    Ok(())
}

/// `wsm compare RUN_A RUN_B`: side-by-side and difference maps and a text summary.
pub fn compare(a: &Path, b: &Path, out: Option<&Path>) -> Result<(), String> {
    let read = |d: &Path| {
        crate::outputs::read_archive_json(&d.join("archive.json"))
            .map_err(|e| format!("{}: {e}", d.display()))
    };
    let (ra, rb) = (read(a)?, read(b)?);
    let dir = out.map_or_else(|| b.join("compare"), Path::to_path_buf);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let summary = crate::outputs::compare(&ra, &rb, &dir).map_err(|e| e.to_string())?;
    print!("{summary}");
    println!("written to {}", dir.display());
    Ok(())
}
