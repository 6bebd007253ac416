//! `wsm report RUN_DIR [OTHER]`: the self-contained HTML report of a run directory, or the
//! comparison of two.

use std::path::PathBuf;

/// Arguments of `wsm report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Run directory.
    pub run_dir: PathBuf,
    /// A second run directory on the same grid: write their comparison instead.
    pub other: Option<PathBuf>,
    /// The HTML file to write (default RUN_DIR/report.html, or OTHER/compare.html).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wsm report`.
pub fn run(args: &Args) -> Result<(), String> {
    let path = match &args.other {
        None => wsm_core::campaign::write_report(&args.run_dir, args.out.as_deref()),
        Some(b) => {
            let out = (args.out.clone()).unwrap_or_else(|| b.join("compare.html"));
            wsm_core::campaign::write_comparison_report(&args.run_dir, b, &out)
        }
    }
    .map_err(|e| e.to_string())?;
    println!("report written to {}", path.display());
    Ok(())
}
