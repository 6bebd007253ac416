//! `wsm human`: the scaled human of one morphology, its summary and optionally its URDF.

use std::path::PathBuf;

use wsm_core::dhm::{self, Morphology, Sex, build_human};

/// Arguments of `wsm human`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Stature [m].
    #[arg(long, default_value_t = 1.75)]
    pub height: f64,
    /// Body-mass index [kg/m²].
    #[arg(long, default_value_t = 24.0)]
    pub bmi: f64,
    /// `male` or `female`.
    #[arg(long, default_value = "male")]
    pub sex: String,
    /// Write the model as URDF to this file.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
}

/// Runs `wsm human`.
pub fn run(args: &Args) -> Result<(), String> {
    let sex: Sex = (args.sex.parse()).map_err(|e: dhm::MorphologyError| e.to_string())?;
    let morph = Morphology::new(args.height, args.bmi, sex).map_err(|e| e.to_string())?;
    let model = build_human(&morph).map_err(|e| e.to_string())?;
    print!("{}", wsm_core::human_summary::summarize(&model));
    if let Some(path) = &args.urdf {
        wsm_core::outputs::write_atomic(path, model.to_urdf().as_bytes())
            .map_err(|e| e.to_string())?;
        println!("URDF written to {}", path.display());
    }
    Ok(())
}
