//! `wsm sweep SCENARIO --set KEY=START:STOP:N [--set KEY=VALUE …]`: one campaign per value
//! of a scenario key ([`wsm_core::sweep`]) and the sweep report.

use std::path::{Path, PathBuf};

use wsm_core::sweep::{self, SweepSpec};

use super::{SearchArgs, parse_override};

/// Arguments of `wsm sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML, or the bare name of a built-in one (`wsm scenarios`).
    pub scenario: PathBuf,
    /// The swept key as `KEY=START:STOP:N` (e.g. `conveyor.depth=0.60:1.00:5`), once;
    /// other `KEY=VALUE` items override the scenario for every campaign.
    #[arg(
        long = "set",
        value_name = "KEY=START:STOP:N | KEY=VALUE",
        required = true
    )]
    pub set: Vec<String>,
    #[command(flatten)]
    pub search: SearchArgs,
    /// Sweep directory (default runs/sweep-<scenario stem>-<key>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wsm sweep`.
pub fn run(args: &Args) -> Result<(), String> {
    let spec = spec_of(args)?;
    // Every value's scenario is validated before the first campaign runs.
    for &v in &spec.axis.values {
        sweep::scenario_at(&spec, v).map_err(|e| e.to_string())?;
    }
    super::warn_about_threads(args.search.threads);
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = (args.scenario.file_stem())
            .and_then(|s| s.to_str())
            .unwrap_or("scenario");
        Path::new("runs").join(format!("sweep-{stem}-{}", spec.axis.key))
    });
    let n = spec.axis.values.len();
    let stop = crate::interrupt::stop_on_signal();
    let progress = crate::progress::on_stderr(args.search.quiet);
    let points = sweep::run_sweep(
        &spec,
        &out,
        args.search.threads,
        &progress,
        &stop,
        |i, c, dir| {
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
        },
    )
    .map_err(|e| e.to_string())?;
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

/// The sweep of `args`: exactly one swept key, the other items fixed overrides.
fn spec_of(args: &Args) -> Result<SweepSpec, String> {
    let (axes, fixed): (Vec<&String>, Vec<&String>) =
        args.set.iter().partition(|s| sweep::is_axis(s));
    let [axis] = axes.as_slice() else {
        return Err(format!(
            "--set: exactly one swept key KEY=START:STOP:N is needed, {} given",
            axes.len()
        ));
    };
    let axis = sweep::parse_axis(axis).map_err(|e| format!("--set {e}"))?;
    let overrides = fixed
        .iter()
        .map(|s| parse_override(s).map_err(|e| format!("--set `{s}`: {e}")))
        .collect::<Result<_, _>>()?;
    Ok(SweepSpec {
        scenario: args.scenario.clone(),
        axis,
        overrides,
        evaluations: args.search.evaluations,
        seed: args.search.seed,
    })
}
