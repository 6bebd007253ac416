//! Does stopping an evaluation once C_perf is out of reach keep the order of behaviours?
//!
//! `cargo run --release --example early_stop_study -- RUN_DIR [N]` re-evaluates (in full)
//! up to N of the run's completed evaluations that missed C_perf (the best first, then
//! every k-th of the rest) and compares, for each, the f_perf of the whole evaluation with
//! the f_perf it would report if stopped once C_perf is out of reach by each margin of
//! `STOP_MARGINS` (`simulation.stop_when_infeasible`, `infeasible_margin`). Prints, per
//! margin, how many stop and when, the share of simulated time saved, and how well the
//! f_perf a campaign then sees keeps the order of the full f_perf: Spearman rank
//! correlation and share of pairs flipped, over all and over the best quarter (the
//! nearly accurate behaviours a local search climbs from).

use std::path::Path;

use rayon::prelude::*;
use wsm_core::activity::evaluate::{EvalOptions, evaluate};
use wsm_core::outputs::EvaluationRow;
use wsm_core::results::Status;
use wsm_core::scenario::Scenario;

/// One re-run: full f_perf, the out-of-reach marks (margin, time, f_perf), simulated time.
type Rerun = (f64, Vec<(f64, f64, f64)>, f64);

fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    for (rank, &i) in idx.iter().enumerate() {
        r[i] = rank as f64;
    }
    r
}

fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let cov: f64 = ra
        .iter()
        .zip(&rb)
        .map(|(x, y)| (x - mean) * (y - mean))
        .sum();
    let var: f64 = ra.iter().map(|x| (x - mean).powi(2)).sum();
    cov / var
}

fn flips(a: &[f64], b: &[f64]) -> f64 {
    let (mut n, mut f) = (0u64, 0u64);
    for i in 0..a.len() {
        for j in i + 1..a.len() {
            n += 1;
            f += u64::from((a[i] - a[j]) * (b[i] - b[j]) < 0.0);
        }
    }
    f as f64 / n.max(1) as f64
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let dir = Path::new(args.get(1).ok_or("usage: early_stop_study RUN_DIR [N]")?);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(60);
    let s = Scenario::from_resolved_file(&dir.join("resolved_scenario.toml"))
        .map_err(|e| e.to_string())?;
    let rows = wsm_core::outputs::read_evaluations_csv(&dir.join("evaluations.csv"))
        .map_err(|e| e.to_string())?;
    let mut inaccurate: Vec<_> = rows
        .iter()
        .filter(|r| r.status == Status::Inaccurate)
        .collect();
    let f_perf = |r: &&EvaluationRow| r.record.f_perf.unwrap_or(f64::NAN);
    inaccurate.sort_by(|a, b| f_perf(a).total_cmp(&f_perf(b)));
    let best = n / 3;
    let step = ((inaccurate.len().saturating_sub(best)) / (n - best).max(1)).max(1);
    let sample: Vec<_> = inaccurate
        .iter()
        .take(best)
        .chain(inaccurate.iter().skip(best).step_by(step))
        .take(n)
        .collect();
    let out: Vec<Rerun> = sample
        .par_iter()
        .map(|r| {
            let m = dhm::Morphology::new(r.height_m, r.bmi, s.population.first_sex()).unwrap();
            let phys: [f64; 10] = r.parameters.clone().try_into().unwrap();
            let mut p = s.controller.clone();
            p.set_optimised_physical(&phys);
            let o = evaluate(&s, &m, &p, EvalOptions::default()).unwrap();
            (o.costs.f_perf, o.out_of_reach, o.simulated)
        })
        .collect();
    println!(
        "{} completed evaluations that missed C_perf, re-run in full",
        out.len()
    );
    let total_time: f64 = out.iter().map(|o| o.2).sum();
    let full: Vec<f64> = out.iter().map(|o| o.0).collect();
    let mut order: Vec<usize> = (0..full.len()).collect();
    order.sort_by(|&a, &b| full[a].total_cmp(&full[b]));
    let best_quarter: Vec<usize> = order.iter().copied().take(full.len().div_ceil(4)).collect();
    for margin in wsm_core::activity::evaluate::STOP_MARGINS {
        // What a campaign sees with a stop at `margin`: the stopped f_perf where it stops,
        // the full f_perf elsewhere.
        let at = |o: &Rerun| o.1.iter().find(|x| x.0 == margin).copied();
        let seen: Vec<f64> = out.iter().map(|o| at(o).map_or(o.0, |x| x.2)).collect();
        let mut stops: Vec<f64> = out.iter().filter_map(|o| at(o).map(|x| x.1)).collect();
        let saved: f64 = out
            .iter()
            .filter_map(|o| at(o).map(|x| o.2 - x.1))
            .sum::<f64>()
            / total_time;
        let fq: Vec<f64> = best_quarter.iter().map(|&i| full[i]).collect();
        let sq: Vec<f64> = best_quarter.iter().map(|&i| seen[i]).collect();
        stops.sort_by(f64::total_cmp);
        println!(
            "margin {margin}: {} of {} stop (median t = {:.2} s), time saved {:.0} %; \
             Spearman(full, seen) all {:.3}, best quarter {:.3}; pairs flipped {:.1} % \
             (best quarter {:.1} %)",
            stops.len(),
            out.len(),
            stops.get(stops.len() / 2).copied().unwrap_or(f64::NAN),
            100.0 * saved,
            spearman(&full, &seen),
            spearman(&fq, &sq),
            100.0 * flips(&full, &seen),
            100.0 * flips(&fq, &sq)
        );
    }
    Ok(())
}
