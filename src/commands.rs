//! The subcommands: each reads its arguments, calls the library (crates/wsm-core) and
//! prints what a user needs to see.

use std::path::{Path, PathBuf};

use wsm_core::activity::params_from_genome;
use wsm_core::scenario::Scenario;

/// `KEY=VALUE` scenario overrides (`--set`), split at the first `=`.
pub fn parse_overrides(items: &[String]) -> Result<Vec<(String, String)>, String> {
    items
        .iter()
        .map(|s| {
            s.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .filter(|(k, _)| !k.is_empty())
                .ok_or_else(|| format!("--set `{s}`: expected KEY=VALUE, e.g. conveyor.depth=0.9"))
        })
        .collect()
}

/// `wsm simulate`: one evaluation of the morphology `(height, BMI, sex)` (sex: the
/// population's first when `None`), costs printed; optional recording and plots.
pub fn simulate(
    overrides: &[(String, String)],
    scenario: &Path,
    (height, bmi, sex): (f64, f64, Option<&str>),
    params: &str,
    record: Option<&Path>,
    plots: Option<&Path>,
) -> Result<(), String> {
    let scenario = Scenario::from_file_with(scenario, overrides).map_err(|e| e.to_string())?;
    let sex = match sex {
        Some(s) => s
            .parse()
            .map_err(|e: wsm_core::dhm::MorphologyError| e.to_string())?,
        None => scenario.population.first_sex(),
    };
    let morph = wsm_core::dhm::Morphology::new(height, bmi, sex).map_err(|e| e.to_string())?;
    let physical = scenario.search.parse_params(params)?;
    let genome = scenario.search.to_genome(&physical);
    let p = params_from_genome(&scenario, &genome);
    let outcome =
        wsm_core::recording::evaluate_and_record(&scenario, &morph, &p, plots.is_some(), record)
            .map_err(|e| e.to_string())?;
    let c = &outcome.costs;
    println!("scenario: {}", scenario.scenario.name);
    println!("morphology: height {height:.3} m, BMI {bmi:.1}, {sex:?}");
    for (n, v) in wsm_core::wbc::OPTIMISED_NAMES.iter().zip(physical) {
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
    println!(
        "upper body / tool on the belt: {:.2} s, peak force {:.1} N",
        outcome.belt_contact_time, outcome.belt_peak_force
    );
    let r = &outcome.reba;
    println!(
        "REBA (tool mass as load): peak {}, time-weighted mean {:.2}; continuous peak {:.2}, mean {:.2}",
        r.peak, r.mean, r.continuous_peak, r.continuous_mean
    );
    if let Some(series) = &outcome.series {
        if let Some(path) = record {
            println!("recording: {} ({} samples)", path.display(), series.t.len());
        }
        if let Some(dir) = plots {
            let files =
                wsm_core::outputs::time_series_plots(series, dir).map_err(|e| e.to_string())?;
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
    /// Warm start from this run directory's elites.
    pub init_from: Option<PathBuf>,
    /// Scenario overrides (`--set KEY=VALUE`).
    pub overrides: Vec<(String, String)>,
}

/// `wsm campaign`: runs (or resumes) a campaign and writes its outputs.
pub fn campaign(args: CampaignArgs) -> Result<(), String> {
    if let (_, Some(w)) = wsm_core::campaign::thread_count(args.threads) {
        eprintln!("warning: {w}");
    }
    let stop = crate::interrupt::stop_on_signal();
    let (run, dir, done_before) = match &args.resume {
        Some(dir) => {
            let before = evaluations_in_checkpoint(dir);
            (
                wsm_core::campaign::resume_to(
                    dir,
                    args.threads,
                    args.progress,
                    args.evaluations,
                    &stop,
                )?,
                dir.clone(),
                before,
            )
        }
        None => {
            let path = args
                .scenario
                .as_ref()
                .ok_or("a scenario file is needed (or --resume DIR)")?;
            let scenario =
                Scenario::from_file_with(path, &args.overrides).map_err(|e| e.to_string())?;
            let mut config = wsm_core::campaign::CampaignConfig::from_scenario(&scenario);
            if let Some(a) = &args.algorithm {
                config.algorithm =
                    wsm_core::mtme::AlgorithmConfig::named(a).map_err(|e| e.to_string())?;
            }
            if let Some(n) = args.evaluations {
                config.evaluations = n;
            }
            if let Some(s) = args.seed {
                config.seed = s;
            }
            config.threads = args.threads;
            config.progress = args.progress;
            config.init_from = args.init_from.clone();
            config.stop = stop.clone();
            let dir = args.out.clone().unwrap_or_else(|| {
                let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
                PathBuf::from("runs").join(format!(
                    "{stem}-{}-{}",
                    config.algorithm.name(),
                    config.seed
                ))
            });
            (wsm_core::campaign::run(scenario, &config, &dir)?, dir, 0)
        }
    };
    // Interrupted: the per-batch outputs are written; the recordings wait for the end.
    crate::interrupt::check(&run, &dir, &stop, "campaign")?;
    let written = wsm_core::campaign::write_outputs(&run, &dir);
    for f in &written.failures {
        eprintln!("warning: output skipped: {f}");
    }
    report_campaign(&run, &dir, written.files.len(), done_before);
    unsaved(&run)
}

/// Evaluations in the checkpoint of run directory `dir` (0 when it cannot be read: the
/// resume will say why).
fn evaluations_in_checkpoint(dir: &Path) -> u64 {
    wsm_core::mtme::load_checkpoint::<wsm_core::campaign::CampaignOptimizer>(
        &dir.join(wsm_core::campaign::CHECKPOINT),
    )
    .map_or(0, |s| s.evaluations)
}

/// An error when the campaign's last checkpoint could not be written to its run directory
/// (its state was rescued elsewhere: the message says where).
fn unsaved(run: &wsm_core::campaign::Campaign) -> Result<(), String> {
    if let Some(e) = &run.state.checkpoint_error {
        return Err(format!(
            "the campaign ran, but its checkpoint could not be written: {e}"
        ));
    }
    if !run.rescued.is_empty() {
        return Err(format!(
            "the campaign ran, but some of its work is outside its run directory: {}",
            run.rescued.join("; ")
        ));
    }
    Ok(())
}

/// Prints the summary of a campaign; `done_before` evaluations were in its checkpoint
/// when this call started (a resume), so that the rate counts this call's work only.
fn report_campaign(
    run: &wsm_core::campaign::Campaign,
    dir: &Path,
    n_files: usize,
    done_before: u64,
) {
    let r = wsm_core::campaign::results(run);
    let counts = wsm_core::outputs::status_counts(&r);
    let evals = run.state.evaluations;
    let this_call = evals.saturating_sub(done_before);
    let resumed = if done_before > 0 {
        format!(" ({this_call} in this call)")
    } else {
        String::new()
    };
    println!(
        "{}: {evals} evaluations{resumed} in {:.1} s ({:.2} evaluations/s), {}",
        r.algorithm,
        run.wall_time,
        this_call as f64 / run.wall_time.max(1e-9),
        counts.fail_text()
    );
    if let Some(w) = &r.workforce {
        let per_sex: Vec<String> = w
            .share
            .by_sex
            .iter()
            .map(|(sex, can, of)| {
                let who = wsm_core::results::sex_plural(*sex);
                if *of > 0.0 {
                    format!(
                        "{who} {:.1} % (of {:.0} % of the workforce)",
                        100.0 * can,
                        100.0 * of
                    )
                } else {
                    format!("no {who} in the workforce (population.female_share)")
                }
            })
            .collect();
        println!(
            "workforce: {:.1} % can do the job ({}); {}: {}",
            100.0 * w.share.overall,
            per_sex.join(", "),
            w.title,
            w.resolution
        );
    }
    if !run.state.finished {
        println!(
            "stopped before the budget; continue with --resume {}",
            dir.display()
        );
    }
    println!("run directory {}: {} files", dir.display(), n_files + 3);
}

/// Arguments of `wsm reference`.
#[derive(Debug, Clone)]
pub struct ReferenceArgs {
    /// Scenario file (required unless resuming).
    pub scenario: Option<PathBuf>,
    /// The reference CSV to write.
    pub out: PathBuf,
    /// Run directory of the search (default `runs/reference-<scenario stem>`).
    pub run_dir: Option<PathBuf>,
    /// Evaluations per morphology.
    pub per_morphology: u64,
    /// Panel heights [m].
    pub heights: Vec<f64>,
    /// Panel BMIs.
    pub bmis: Vec<f64>,
    /// RNG seed.
    pub seed: u64,
    /// Evaluation threads (0: all cores).
    pub threads: usize,
    /// Extra starting points: the elites of this run directory (nearest morphology).
    pub init_from: Option<PathBuf>,
    /// Continue the search of this run directory.
    pub resume: Option<PathBuf>,
    /// Show the progress bar.
    pub progress: bool,
    /// Scenario overrides (`--set KEY=VALUE`).
    pub overrides: Vec<(String, String)>,
}

/// `wsm reference`: the intensive per-morphology search of a panel and its CSV
/// ([`wsm_core::reference`]).
pub fn reference(args: ReferenceArgs) -> Result<(), String> {
    let stop = crate::interrupt::stop_on_signal();
    let (run, dir) = match &args.resume {
        Some(dir) => (
            wsm_core::campaign::resume_to(dir, args.threads, args.progress, None, &stop)?,
            dir.clone(),
        ),
        None => {
            let path = args
                .scenario
                .as_ref()
                .ok_or("a scenario file is needed (or --resume DIR)")?;
            let mut scenario =
                Scenario::from_file_with(path, &args.overrides).map_err(|e| e.to_string())?;
            if args.per_morphology == 0 {
                return Err("--evaluations-per-morphology must be at least 1".into());
            }
            for (key, values) in [("--heights", &args.heights), ("--bmis", &args.bmis)] {
                if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
                    return Err(format!("{key}: a comma-separated list of numbers"));
                }
            }
            scenario.population.heights = wsm_core::scenario::Axis::List(args.heights.clone());
            scenario.population.bmis = wsm_core::scenario::Axis::List(args.bmis.clone());
            scenario.campaign.checkpoint_every = 100;
            scenario.campaign.record.clear();
            // A reference is intensive and exact: every evaluation runs to its end.
            scenario.simulation.stop_when_infeasible = false;
            scenario
                .validate()
                .map_err(|(k, m)| format!("panel: `{k}`: {m}"))?;
            let n = scenario.morphologies().len() as u64;
            let config = wsm_core::campaign::CampaignConfig {
                algorithm: wsm_core::mtme::AlgorithmConfig::named("cma-restarts")
                    .map_err(|e| e.to_string())?,
                evaluations: args.per_morphology * n,
                seed: args.seed,
                threads: args.threads,
                progress: args.progress,
                init_from: args.init_from.clone(),
                seeds_extra: true,
                stop: stop.clone(),
            };
            let dir = args.run_dir.clone().unwrap_or_else(|| {
                let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
                PathBuf::from("runs").join(format!("reference-{stem}"))
            });
            (wsm_core::campaign::run(scenario, &config, &dir)?, dir)
        }
    };
    crate::interrupt::check(&run, &dir, &stop, "reference")?;
    let written = wsm_core::campaign::write_outputs(&run, &dir);
    for f in &written.failures {
        eprintln!("warning: output skipped: {f}");
    }
    report_campaign(&run, &dir, written.files.len(), 0);
    unsaved(&run)?;
    if !run.state.finished {
        return Ok(());
    }
    reference_from_runs(&[], std::slice::from_ref(&dir), &args.out)
}

/// `wsm reference [--from-reference FILE …] --from-run DIR [--from-run DIR …] --out FILE`:
/// the reference rows of run directories as their checkpoints stand, merged into those of
/// existing reference files ([`wsm_core::reference::merge_sources`]).
pub fn reference_from_runs(files: &[PathBuf], dirs: &[PathBuf], out: &Path) -> Result<(), String> {
    let (merged, lines) = wsm_core::reference::merge_sources(files, dirs)?;
    for line in &lines {
        println!("{line}");
    }
    wsm_core::reference::write_reference_csv(&merged, out).map_err(|e| e.to_string())?;
    for r in &merged {
        println!(
            "  {:.3} m, BMI {:>4.1}: {:<11} f_suit {:.4} ({} evaluations)",
            r.height_m,
            r.bmi,
            r.verdict.as_str(),
            r.f_suit,
            r.evaluations
        );
    }
    println!("reference verdicts written to {}", out.display());
    Ok(())
}

/// `wsm sweep SCENARIO --set KEY=START:STOP:N [--set KEY=VALUE …]`.
pub fn sweep(
    scenario: &Path,
    set: &[String],
    evaluations: Option<u64>,
    seed: Option<u64>,
    threads: usize,
    out: Option<PathBuf>,
    progress: bool,
) -> Result<(), String> {
    use wsm_core::sweep;
    let (axes, fixed): (Vec<&String>, Vec<&String>) = set.iter().partition(|s| sweep::is_axis(s));
    let [axis] = axes.as_slice() else {
        return Err(format!(
            "--set: exactly one swept key KEY=START:STOP:N is needed, {} given",
            axes.len()
        ));
    };
    let axis = sweep::parse_axis(axis).map_err(|e| format!("--set {e}"))?;
    let fixed: Vec<String> = fixed.into_iter().cloned().collect();
    let spec = sweep::SweepSpec {
        scenario: scenario.to_path_buf(),
        axis,
        overrides: parse_overrides(&fixed)?,
        evaluations,
        seed,
    };
    // Every value's scenario is validated before the first campaign runs.
    for &v in &spec.axis.values {
        sweep::scenario_at(&spec, v)?;
    }
    if let (_, Some(w)) = wsm_core::campaign::thread_count(threads) {
        eprintln!("warning: {w}");
    }
    let out = out.unwrap_or_else(|| {
        let stem = scenario
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario");
        PathBuf::from("runs").join(format!("sweep-{stem}-{}", spec.axis.key))
    });
    let n = spec.axis.values.len();
    let stop = crate::interrupt::stop_on_signal();
    let points = sweep::run_sweep(&spec, &out, threads, progress, &stop, |i, c, dir| {
        let r = wsm_core::campaign::results(c);
        println!(
            "[{}/{n}] {} = {}: {} ({} evaluations, {})",
            i + 1,
            spec.axis.key,
            spec.axis.values[i],
            wsm_core::outputs::status_counts(&r).fail_text(),
            c.state.evaluations,
            dir.display()
        );
    })?;
    let ok = sweep::all_suitable_values(&points);
    match (ok.first(), ok.last()) {
        (Some(lo), Some(hi)) => println!(
            "every morphology can do the job at {} of {n} values ({} from {lo} to {hi})",
            ok.len(),
            spec.axis.key
        ),
        _ => println!("at none of the {n} values can every morphology do the job"),
    }
    if points.len() < n || points.last().is_some_and(|p| !p.finished) {
        println!("the sweep stopped early; run the same command again to continue");
    }
    println!("sweep report {}", out.join("sweep.html").display());
    if stop.fired() {
        return Err(
            "interrupted; the checkpoints are written: run the same command again to \
             continue the sweep"
                .into(),
        );
    }
    Ok(())
}

/// `wsm compare RUN_A RUN_B`: side-by-side and difference maps and a text summary.
pub fn compare(a: &Path, b: &Path, out: Option<&Path>) -> Result<(), String> {
    // The run directory read whole: its archive.json checked against its scenario and
    // checkpoint; errors name the file.
    let read = |d: &Path| {
        wsm_core::campaign::read_run_dir(d)
            .map(|r| r.results)
            .map_err(|e| e.to_string())
    };
    let (ra, rb) = (read(a)?, read(b)?);
    let dir = out.map_or_else(|| b.join("compare"), Path::to_path_buf);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let summary = wsm_core::outputs::compare(&ra, &rb, &dir).map_err(|e| e.to_string())?;
    print!("{summary}");
    println!("written to {}", dir.display());
    Ok(())
}

/// `wsm curves RUN… --out DIR [--reference FILE] [--at N,…]`: the convergence of several
/// campaigns ([`wsm_core::convergence`]): `curves.png` (fail rate and mean f_suit, median and
/// min–max band per label), `curves.csv` (every run at every `at`), and a summary on
/// stdout. A run is `DIR` (labelled by its algorithm) or `LABEL=DIR`.
pub fn curves(
    runs: &[String],
    out: &Path,
    reference: Option<&Path>,
    at: &[u64],
) -> Result<(), String> {
    use wsm_core::convergence::{RunCurve, by_label};
    if runs.is_empty() {
        return Err("give at least one run directory".into());
    }
    let runs: Vec<RunCurve> = runs
        .iter()
        .map(|r| match r.split_once('=') {
            Some((label, dir)) if !Path::new(r).exists() => {
                RunCurve::read(Path::new(dir), Some(label))
            }
            _ => RunCurve::read(Path::new(r), None),
        })
        .collect::<Result<_, _>>()?;
    let refs = reference
        .map(|p| wsm_core::reference::read_reference_csv(p).map_err(|e| e.to_string()))
        .transpose()?;
    let mut at = at.to_vec();
    at.sort_unstable();
    at.dedup();
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    wsm_core::convergence::plot(&runs, &out.join("curves.png")).map_err(|e| e.to_string())?;
    wsm_core::convergence::write_table(&runs, &at, refs.as_deref(), &out.join("curves.csv"))
        .map_err(|e| e.to_string())?;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            f64::NAN
        } else {
            v[v.len() / 2]
        }
    };
    for (label, group) in by_label(&runs) {
        println!(
            "{label} ({} runs): median fail rate [agreement with the reference]",
            group.len()
        );
        for &k in &at {
            let maps: Vec<_> = group
                .iter()
                .map(|r| r.maps(&[k], refs.as_deref())[0])
                .collect();
            if maps.iter().all(|m| m.evaluations < k) && k > at[0] {
                break;
            }
            let fail = median(maps.iter().map(|m| m.fail_rate).collect());
            let agree: Vec<String> = maps
                .iter()
                .filter_map(|m| m.agree.map(|a| a.to_string()))
                .collect();
            println!(
                "  {k:>6} evaluations: {:>5.1} %{}",
                100.0 * fail,
                if agree.is_empty() {
                    String::new()
                } else {
                    format!("  [{}]", agree.join(", "))
                }
            );
        }
        if let Some(refs) = &refs {
            for r in &group {
                match r.converged_at(refs) {
                    Some(k) => println!(
                        "  {}: agrees with the reference from evaluation {k}",
                        r.dir.display()
                    ),
                    None => println!(
                        "  {}: does not agree with the reference by its end",
                        r.dir.display()
                    ),
                }
            }
        }
    }
    println!("written to {}", out.display());
    Ok(())
}
