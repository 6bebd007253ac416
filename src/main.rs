//! The `wsm` command-line tool.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use dhm::{Morphology, Sex, build_human};

#[derive(Parser)]
#[command(name = "wsm", version, about = "Workstation Suitability Maps")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the scaled human of one morphology, print its summary, optionally export URDF.
    Human {
        /// Stature [m].
        #[arg(long, default_value_t = 1.75)]
        height: f64,
        /// Body-mass index [kg/m²].
        #[arg(long, default_value_t = 24.0)]
        bmi: f64,
        /// `male` or `female`.
        #[arg(long, default_value = "male")]
        sex: String,
        /// Write the model as URDF to this file.
        #[arg(long)]
        urdf: Option<PathBuf>,
    },
    /// Simulate one behaviour of one morphology on a scenario and print its costs.
    Simulate {
        /// Scenario TOML (a bare name is looked up in assets/).
        scenario: PathBuf,
        /// Stature [m].
        #[arg(long)]
        height: f64,
        /// Body-mass index [kg/m²].
        #[arg(long)]
        bmi: f64,
        /// Controller parameters in physical units, `name=value,…` (Table I names, e.g.
        /// `posture_gain=800,feet_x_root=0.1`); unset ones are the centre of their range.
        #[arg(long, default_value = "")]
        params: String,
        /// Write an MCAP recording (Foxglove) of the behaviour.
        #[arg(long)]
        record: Option<PathBuf>,
        /// Draw the time series as PNG into this directory.
        #[arg(long)]
        plots: Option<PathBuf>,
    },
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Simulate {
            scenario,
            height,
            bmi,
            params,
            record,
            plots,
        } => wsm::cli::simulate(
            &scenario,
            height,
            bmi,
            &params,
            record.as_deref(),
            plots.as_deref(),
        ),
        Command::Human {
            height,
            bmi,
            sex,
            urdf,
        } => {
            let sex: Sex = sex
                .parse()
                .map_err(|e: dhm::MorphologyError| e.to_string())?;
            let morph = Morphology::new(height, bmi, sex).map_err(|e| e.to_string())?;
            let model = build_human(&morph).map_err(|e| e.to_string())?;
            print!("{}", wsm::human_summary::summarize(&model));
            if let Some(path) = urdf {
                write_atomic(&path, model.to_urdf().as_bytes())
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                println!("URDF written to {}", path.display());
            }
            Ok(())
        }
    }
}

/// Writes a file atomically: a temporary file in the same directory, then a rename.
fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(
        ".{}.tmp",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("out")
    ));
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    std::fs::rename(&tmp, path)
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_env("WSM_LOG"))
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .init();
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
