//! `wsm simulate`: one behaviour of one morphology on a scenario, its costs printed;
//! optionally its recording and plots.

use std::path::PathBuf;

use wsm_core::activity::{Outcome, params_from_genome};
use wsm_core::scenario::Scenario;

use super::Overrides;

/// Arguments of `wsm simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML, or the bare name of a built-in one (`wsm scenarios`).
    pub scenario: PathBuf,
    /// Stature [m].
    #[arg(long)]
    pub height: f64,
    /// Body-mass index [kg/m²].
    #[arg(long)]
    pub bmi: f64,
    /// `male` or `female` (default: the scenario population's first sex).
    #[arg(long)]
    pub sex: Option<String>,
    /// Controller parameters in physical units, `name=value,…` (Table I names, e.g.
    /// `posture_gain=800,feet_x_root=0.1`); unset ones are the centre of their range.
    #[arg(long, default_value = "")]
    pub params: String,
    /// Write an MCAP recording (Foxglove) of the behaviour.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Draw the time series as PNG into this directory.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Runs `wsm simulate`.
pub fn run(args: &Args) -> Result<(), String> {
    let scenario =
        Scenario::from_file_with(&args.scenario, &args.overrides.set).map_err(|e| e.to_string())?;
    let sex = match &args.sex {
        Some(s) => (s.parse()).map_err(|e: wsm_core::dhm::MorphologyError| e.to_string())?,
        None => scenario.population.first_sex(),
    };
    let morph =
        wsm_core::dhm::Morphology::new(args.height, args.bmi, sex).map_err(|e| e.to_string())?;
    let physical = scenario.search.parse_params(&args.params)?;
    let genome = scenario.search.to_genome(&physical);
    let p = params_from_genome(&scenario, &genome);
    let record = args.record.as_deref();
    let outcome = wsm_core::recording::evaluate_and_record(
        &scenario,
        &morph,
        &p,
        args.plots.is_some(),
        record,
    )
    .map_err(|e| e.to_string())?;
    println!("scenario: {}", scenario.scenario.name);
    println!(
        "morphology: height {:.3} m, BMI {:.1}, {sex:?}",
        args.height, args.bmi
    );
    for (n, v) in wsm_core::wbc::OPTIMISED_NAMES.iter().zip(physical) {
        println!("  {n:<22} {v:>10.4}");
    }
    print_outcome(&outcome);
    if let Some(series) = &outcome.series {
        if let Some(path) = record {
            println!("recording: {} ({} samples)", path.display(), series.t.len());
        }
        if let Some(dir) = &args.plots {
            let files =
                wsm_core::outputs::time_series_plots(series, dir).map_err(|e| e.to_string())?;
            println!("plots: {} files in {}", files.len(), dir.display());
        }
    }
    Ok(())
}

/// Prints the termination, costs, timing, stance, belt contact and REBA of `outcome`.
fn print_outcome(outcome: &Outcome) {
    let c = &outcome.costs;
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
}
