//! `wsm compare RUN_A RUN_B`: side-by-side and difference maps and a text summary.

use std::path::{Path, PathBuf};

/// Arguments of `wsm compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Run directory A.
    pub run_a: PathBuf,
    /// Run directory B.
    pub run_b: PathBuf,
    /// Output directory (default: RUN_B/compare).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wsm compare`.
pub fn run(args: &Args) -> Result<(), String> {
    // The run directory read whole: its archive.json checked against its scenario and
    // checkpoint; errors name the file.
    let read = |d: &Path| {
        wsm_core::campaign::read_run_dir(d)
            .map(|r| r.results)
            .map_err(|e| e.to_string())
    };
    let (ra, rb) = (read(&args.run_a)?, read(&args.run_b)?);
    let dir = (args.out.clone()).unwrap_or_else(|| args.run_b.join("compare"));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let summary = wsm_core::outputs::compare(&ra, &rb, &dir).map_err(|e| e.to_string())?;
    print!("{summary}");
    println!("written to {}", dir.display());
    Ok(())
}
