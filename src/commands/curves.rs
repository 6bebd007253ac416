//! `wsm curves RUN… --out DIR [--reference FILE] [--at N,…]`: the convergence of several
//! campaigns ([`wsm_core::convergence`]): `curves.png` (fail rate and mean f_suit, median
//! and min–max band per label), `curves.csv` (every run at every `at`), and a summary on
//! stdout. A run is `DIR` (labelled by its algorithm) or `LABEL=DIR`.

use std::path::{Path, PathBuf};

use wsm_core::convergence::{RunCurve, by_label};
use wsm_core::reference::ReferenceRow;

/// Arguments of `wsm curves`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Run directories, each `DIR` (labelled by its algorithm) or `LABEL=DIR`.
    #[arg(required = true)]
    pub runs: Vec<String>,
    /// Output directory (curves.png, curves.csv).
    #[arg(long, default_value = "curves")]
    pub out: PathBuf,
    /// Reference verdicts (`wsm reference`) to check the maps against: a CSV file, or the
    /// bare name of a built-in scenario (`scenario_b`) for its shipped verdicts.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Evaluation counts of the table, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [100, 250, 500, 1000, 2000, 4000, 8000, 16000])]
    pub at: Vec<u64>,
}

/// Runs `wsm curves`.
pub fn run(args: &Args) -> Result<(), String> {
    let runs: Vec<RunCurve> = (args.runs.iter())
        .map(|r| match r.split_once('=') {
            Some((label, dir)) if !Path::new(r).exists() => {
                RunCurve::read(Path::new(dir), Some(label))
            }
            _ => RunCurve::read(Path::new(r), None),
        })
        .collect::<Result<_, _>>()
        .map_err(|e: wsm_core::Error| e.to_string())?;
    let refs = (args.reference.as_deref())
        .map(|p| wsm_core::reference::read_reference_csv(p).map_err(|e| e.to_string()))
        .transpose()?;
    let mut at = args.at.clone();
    at.sort_unstable();
    at.dedup();
    let out = &args.out;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    wsm_core::convergence::plot(&runs, &out.join("curves.png")).map_err(|e| e.to_string())?;
    wsm_core::convergence::write_table(&runs, &at, refs.as_deref(), &out.join("curves.csv"))
        .map_err(|e| e.to_string())?;
    print_summary(&runs, &at, refs.as_deref());
    println!("written to {}", out.display());
    Ok(())
}

/// Per label: the median fail rate at every count of `at` (with each run's agreement with
/// `refs`), and from which evaluation each run agrees with `refs`.
fn print_summary(runs: &[RunCurve], at: &[u64], refs: Option<&[ReferenceRow]>) {
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            f64::NAN
        } else {
            v[v.len() / 2]
        }
    };
    for (label, group) in by_label(runs) {
        println!(
            "{label} ({} runs): median fail rate [agreement with the reference]",
            group.len()
        );
        for &k in at {
            let maps: Vec<_> = group.iter().map(|r| r.maps(&[k], refs)[0]).collect();
            if maps.iter().all(|m| m.evaluations < k) && k > at[0] {
                break;
            }
            let fail = median(maps.iter().map(|m| m.fail_rate).collect());
            let agree: Vec<String> = (maps.iter())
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
        let Some(refs) = refs else { continue };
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
