//! Writes the demo recording (a synthetic arm raise, `wsm_core::recording::demo`) as MCAP.
//!
//! `cargo run --release --example record_demo -- out.mcap [duration_s] [rate_hz]`, then
//! open `out.mcap` in Foxglove (3D panel, display frame `world`).

use std::path::PathBuf;
use std::process::ExitCode;

use wsm_core::recording::{demo, write_mcap};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(path), true) = (args.first(), args.len() <= 3) else {
        eprintln!("usage: record_demo OUT.mcap [DURATION_S=10] [RATE_HZ=100]");
        return ExitCode::from(2);
    };
    let num = |i: usize, default: f64| args.get(i).map_or(Ok(default), |a| a.parse::<f64>());
    let (Ok(duration), Ok(rate)) = (num(1, 10.0), num(2, 100.0)) else {
        eprintln!("record_demo: DURATION_S and RATE_HZ must be numbers");
        return ExitCode::from(2);
    };
    if !(duration > 0.0 && rate > 0.0) {
        eprintln!("record_demo: DURATION_S and RATE_HZ must be positive");
        return ExitCode::from(2);
    }
    let morph = dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).expect("a valid morphology");
    let model = dhm::build_human(&morph).expect("the human builds");
    let series = demo::demo_series(&model, duration, rate);
    let tool = demo::demo_tool();
    let path = PathBuf::from(path);
    match write_mcap(&path, &model, &demo::demo_world(), Some(&tool), &series) {
        Ok(()) => {
            println!("{}: {} samples", path.display(), series.t.len());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("record_demo: {e}");
            ExitCode::FAILURE
        }
    }
}
