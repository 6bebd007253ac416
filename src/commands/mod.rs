//! The subcommands, one module each: its clap `Args` (what `wsm <name> --help` shows) and
//! its `run`, which calls the library (crates/wsm-core) and prints what a user needs to
//! see. What several of them share is here: `--set`, the count parser, and the end of a
//! campaign (outputs, summary, what to do next).

pub mod campaign;
pub mod compare;
pub mod curves;
pub mod human;
pub mod reach;
pub mod reference;
pub mod report;
pub mod scenarios;
pub mod simulate;
pub mod sweep;

use std::path::Path;

use wsm_core::campaign::{Campaign, StopRequest};

/// `--set KEY=VALUE` scenario overrides, shared by the subcommands that read a scenario.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Overrides {
    /// Override a scenario value, `KEY=VALUE` with a dotted key and a TOML value
    /// (repeatable), e.g. `--set conveyor.depth=0.9` or
    /// `--set 'population.heights={min=1.5,max=1.95,count=5}'`.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_override)]
    pub set: Vec<(String, String)>,
}

/// The options of the subcommands that run campaigns (`wsm campaign`, `wsm sweep`).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SearchArgs {
    /// Evaluation budget of each campaign (default: the scenario's), at least 1. With
    /// `wsm campaign --resume`: raise the campaign's budget to this many evaluations (a
    /// finished campaign goes on).
    #[arg(long, value_parser = at_least_one)]
    pub evaluations: Option<u64>,
    /// RNG seed (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Evaluation threads (default: all cores). The archive does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// No progress bar (or, when standard error is not a terminal, no progress line per
    /// batch); warnings still show.
    #[arg(long)]
    pub quiet: bool,
}

/// One `KEY=VALUE` override, split at the first `=`.
pub fn parse_override(item: &str) -> Result<(String, String), String> {
    item.split_once('=')
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .filter(|(k, _)| !k.is_empty())
        .ok_or_else(|| "expected KEY=VALUE, e.g. conveyor.depth=0.9".to_string())
}

/// A count of at least 1 (`-5` and `0` get that message, not a parser's).
pub fn at_least_one(text: &str) -> Result<u64, String> {
    match text.trim().parse::<i128>() {
        Ok(n) if n >= 1 && n <= u64::MAX as i128 => Ok(n as u64),
        Ok(n) => Err(format!("{n}: must be at least 1")),
        Err(_) => Err(format!("`{text}` is not a whole number")),
    }
}

/// The default run directory `runs/<scenario file stem><suffix>`.
pub fn default_dir(scenario: &Path, suffix: &str) -> std::path::PathBuf {
    let stem = scenario
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("run");
    Path::new("runs").join(format!("{stem}{suffix}"))
}

/// A warning when `threads` is more than the machine's cores (the count is capped).
pub fn warn_about_threads(threads: usize) {
    if let (_, Some(w)) = wsm_core::campaign::thread_count(threads) {
        eprintln!("warning: {w}");
    }
}

/// The end of `wsm campaign` and `wsm reference`: an `Err` saying how to resume when a
/// signal stopped `run` (`command` resumes it); else its outputs written into `dir` (those
/// that could not be, warned about), its summary printed (`done_before` evaluations were in
/// its checkpoint when the command started), and an `Err` when its last checkpoint could
/// not be written or some of its work was rescued outside its run directory.
pub fn conclude(
    run: &Campaign,
    dir: &Path,
    stop: &StopRequest,
    command: &str,
    done_before: u64,
) -> Result<(), String> {
    crate::interrupt::check(run, dir, stop, command)?;
    // Not interrupted: the recordings, made once at the end, are simulated now.
    let written = wsm_core::campaign::write_outputs(run, dir);
    for f in &written.failures {
        eprintln!("warning: output skipped: {f}");
    }
    print_summary(run, dir, written.files.len(), done_before);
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
fn print_summary(run: &Campaign, dir: &Path, n_files: usize, done_before: u64) {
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
    if let Some(m) = &run.statics {
        let (proven, rest, open) = m.counts();
        println!(
            "statics ({:.1} s): {proven} cells proven unable, {rest} reachable at rest, {open} open",
            m.seconds
        );
    }
    if let Some(why) = &run.settled {
        println!("{why}");
    }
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
