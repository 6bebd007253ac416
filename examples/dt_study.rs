//! Time-step study of docs/physics.md: the reference behaviour of scenario B evaluated at
//! dt = 2 ms (default) and 1 ms; prints f_ergo, ε_p, ε_r and the feet slide of both and
//! their differences (issue #4: |Δf_ergo| < 1 %, |Δε_p| < 2 mm).
//!
//! `cargo run --release --example dt_study [-- HEIGHT BMI]`

use wsm::activity::evaluate::{EvalOptions, evaluate};
use wsm::scenario::Scenario;

/// The hand-tuned behaviour of `tests/activity.rs`.
const REFERENCE: &str = "posture_gain=250,hand_gain=6000,torque_weight=1,feet_x_root=0.25,\
    feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,legs_posture_weight=10";

fn main() -> Result<(), String> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (h, bmi) = (
        args.first().copied().unwrap_or(1.75),
        args.get(1).copied().unwrap_or(24.0),
    );
    let base = Scenario::from_file(std::path::Path::new("assets/scenario_b.toml"))
        .map_err(|e| e.to_string())?;
    let morph = dhm::Morphology::new(h, bmi, dhm::Sex::Male).map_err(|e| e.to_string())?;
    let mut rows = Vec::new();
    for dt in [0.002, 0.001] {
        let mut s = base.clone();
        s.simulation.physics.dt = dt;
        let phys = wsm::cli::parse_params(&s, REFERENCE)?;
        let mut p = s.controller.clone();
        p.set_optimised_physical(&phys);
        let o = evaluate(&s, &morph, &p, EvalOptions::default())?;
        let c = &o.costs;
        println!(
            "dt {:.4} s: ended {:?}, f_ergo {:.6}, eps_p {:.6} m, eps_r {:.4} deg, slide {:.3} mm, wall {:.2} s",
            dt,
            o.ended.as_ref().map(|e| e.reason),
            c.f_ergo,
            c.eps_p,
            c.eps_r,
            o.foot_slide * 1e3,
            o.timing.controller + o.timing.physics + o.timing.other
        );
        rows.push((c.f_ergo, c.eps_p));
    }
    let (a, b) = (rows[0], rows[1]);
    println!(
        "halving dt: f_ergo {:+.3} %, eps_p {:+.3} mm",
        100.0 * (b.0 - a.0) / a.0,
        1e3 * (b.1 - a.1)
    );
    Ok(())
}
