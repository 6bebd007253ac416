//! Time-step study of docs/physics.md: the reference behaviour of scenario B evaluated at
//! dt (default: the scenario's) and dt/2; prints f_ergo, ε_p, ε_r and the feet slide of
//! both and their differences (issue #4: |Δf_ergo| < 1 %, |Δε_p| < 2 mm).
//!
//! `DT_STUDY_SCENARIO=path.toml` studies another scenario file. With a fourth argument
//! N, also N random genomes over the population (seeded) at both steps: how their
//! endings and, where both complete, f_ergo and ε_p change (`DT_STUDY_DETAIL=1` lists
//! the genomes whose ending changes, `=all` every genome that ends early).
//!
//! `cargo run --release --example dt_study [-- HEIGHT BMI [DT [N]]]`

use rayon::prelude::*;
use wsm_core::activity::evaluate::{EvalOptions, Outcome, evaluate};
use wsm_core::activity::params_from_genome;
use wsm_core::scenario::Scenario;

/// The hand-tuned behaviour of `tests/it/activity.rs`.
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
    let path =
        std::env::var("DT_STUDY_SCENARIO").unwrap_or_else(|_| "assets/scenario_b.toml".into());
    let base = Scenario::from_file(std::path::Path::new(&path)).map_err(|e| e.to_string())?;
    let morph = dhm::Morphology::new(h, bmi, dhm::Sex::Male).map_err(|e| e.to_string())?;
    let mut rows = Vec::new();
    let dt0 = args.get(2).copied().unwrap_or(base.simulation.physics.dt);
    for dt in [dt0, 0.5 * dt0] {
        let mut s = base.clone();
        s.simulation.physics.dt = dt;
        let phys = s.search.parse_params(REFERENCE)?;
        let mut p = s.controller.clone();
        p.set_optimised_physical(&phys);
        let o = evaluate(&s, &morph, &p, EvalOptions::default())?;
        let c = &o.costs;
        println!(
            "dt {:.4} s: ended {:?}, f_ergo {:.6}, eps_p {:.6} m, eps_r {:.4} deg, slide {:.3} mm, tilt {:.2} deg, wall {:.2} s",
            dt,
            o.ended.as_ref().map(|e| e.reason),
            c.f_ergo,
            c.eps_p,
            c.eps_r,
            o.foot_slide * 1e3,
            o.foot_tilt_deg,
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
    let n = args.get(3).copied().unwrap_or(0.0) as usize;
    if n > 0 {
        random_genomes(&base, dt0, n)?;
    }
    Ok(())
}

/// The `wsm simulate` arguments of one genome and how its runs at `dt` and `dt / 2`
/// (`runs`) ended.
fn print_genome(base: &Scenario, dt: f64, runs: [&Outcome; 2], (h, bmi, g): (f64, f64, &[f64])) {
    let params: Vec<String> = wbc::params::OPTIMISED_NAMES
        .iter()
        .zip(base.search.to_physical(g))
        .map(|(n, v)| format!("{n}={v:.4}"))
        .collect();
    println!(
        "  --height {h:.3} --bmi {bmi:.2} --params {}",
        params.join(",")
    );
    for (o, step) in runs.into_iter().zip([dt, 0.5 * dt]) {
        if let Some(e) = &o.ended {
            let reason = e.reason.as_str();
            println!("  dt {step:.4}: {reason} at {:.3} s: {}", e.time, e.detail);
        }
    }
}

/// The median and the largest of `v` (NaN, NaN when empty).
fn median_max(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        (f64::NAN, f64::NAN)
    } else {
        (v[v.len() / 2], v[v.len() - 1])
    }
}

/// `n` random (height, BMI, genome) triples, each evaluated at `dt` and `dt / 2`.
fn random_genomes(base: &Scenario, dt: f64, n: usize) -> Result<(), String> {
    // Seeded: the same draws on every run.
    let mut rng = dhm::sampling::SplitMix64(2026);
    let mut unit = move || rng.uniform();
    let jobs: Vec<(f64, f64, Vec<f64>)> = (0..n)
        .map(|_| {
            let h = 1.50 + 0.45 * unit();
            let b = 16.0 + 18.0 * unit();
            (h, b, (0..10).map(|_| unit()).collect())
        })
        .collect();
    let run = |step: f64| -> Result<Vec<Outcome>, String> {
        let mut s = base.clone();
        s.simulation.physics.dt = step;
        jobs.par_iter()
            .map(|(h, b, g)| {
                let m = dhm::Morphology::new(*h, *b, dhm::Sex::Male).map_err(|e| e.to_string())?;
                evaluate(&s, &m, &params_from_genome(&s, g), EvalOptions::default())
            })
            .collect()
    };
    let (coarse, fine) = (run(dt)?, run(0.5 * dt)?);
    let ending = |o: &Outcome| o.ended.as_ref().map_or("completed", |e| e.reason.as_str());
    let mut table = std::collections::BTreeMap::new();
    let (mut d_ergo, mut d_eps) = (Vec::new(), Vec::new());
    let mut tilts: Vec<f64> = coarse
        .iter()
        .filter(|o| o.ended.is_none())
        .map(|o| o.foot_tilt_deg)
        .collect();
    tilts.sort_by(f64::total_cmp);
    println!("sole tilt of the completed runs at dt {dt:.4} [deg]: {tilts:.2?}");
    // DT_STUDY_DETAIL=1: the genomes whose ending changes with the step; =all: every one.
    let detail = std::env::var("DT_STUDY_DETAIL").ok();
    for ((a, b), (h, bmi, g)) in coarse.iter().zip(&fine).zip(&jobs) {
        *table.entry((ending(a), ending(b))).or_insert(0) += 1;
        let shown = detail
            .as_deref()
            .is_some_and(|d| d == "all" || ending(a) != ending(b));
        if shown && (a.ended.is_some() || b.ended.is_some()) {
            print_genome(base, dt, [a, b], (*h, *bmi, g));
        }
        if a.ended.is_none() && b.ended.is_none() {
            d_ergo.push(100.0 * ((b.costs.f_ergo - a.costs.f_ergo) / a.costs.f_ergo).abs());
            d_eps.push(1e3 * (b.costs.eps_p - a.costs.eps_p).abs());
        }
    }
    println!(
        "{n} random genomes, ending at dt {:.4} -> ending at dt {:.4}:",
        dt,
        0.5 * dt
    );
    for ((a, b), k) in &table {
        println!("  {a:>20} -> {b:<20} {k}");
    }
    let both = d_ergo.len();
    let ((me, xe), (mp, xp)) = (median_max(d_ergo), median_max(d_eps));
    println!(
        "completed at both ({both}): |d f_ergo| median {me:.3} % max {xe:.3} %; |d eps_p| median {mp:.3} mm max {xp:.3} mm"
    );
    Ok(())
}
