//! The 96-point grid search that found the hand-tuned behaviour of the README (and of
//! the shipped scenarios' seed): `cargo run --release --example grid -- SCENARIO H BMI`
//! evaluates every combination of a few values of the six most influential parameters on
//! one morphology and prints the 15 best (completed first, by foot slide; then by how long
//! the terminated ones lasted).

use rayon::prelude::*;
use wsm_core::activity::evaluate::{EvalOptions, evaluate};
use wsm_core::scenario::Scenario;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let s = Scenario::from_file(std::path::Path::new(&a[1])).unwrap();
    let (h, b): (f64, f64) = (a[2].parse().unwrap(), a[3].parse().unwrap());
    let mut jobs = Vec::new();
    for pg in [250.0, 600.0] {
        for hg in [3000.0, 6000.0] {
            for tw in [1.0, 5.0] {
                for fx in [0.15, 0.2, 0.25] {
                    for fy in [0.25, 0.35] {
                        for cx in [0.0, 0.2] {
                            jobs.push(format!("posture_gain={pg},hand_gain={hg},torque_weight={tw},feet_x_root={fx},feet_y_root={fy},com_x_ref={cx},torso_posture_weight=1,legs_posture_weight=10"));
                        }
                    }
                }
            }
        }
    }
    let m = dhm::Morphology::new(h, b, dhm::Sex::Male).unwrap();
    let mut res: Vec<(f64, String)> = jobs
        .par_iter()
        .map(|j| {
            let phys = s.search.parse_params(j).unwrap();
            let mut p = s.controller.clone();
            p.set_optimised_physical(&phys);
            let o = evaluate(&s, &m, &p, EvalOptions::default()).unwrap();
            let r = o.ended.as_ref().map_or("completed".to_string(), |e| {
                format!("{:?}@{:.2}", e.reason, e.time)
            });
            let key = if o.ended.is_none() {
                o.foot_slide
            } else {
                10.0 - o.simulated
            };
            (
                key,
                format!(
                    "{r} slide={:.1}mm tau={:.2} eps_p={:.4} f_ergo={:.4} {j}",
                    o.foot_slide * 1e3,
                    o.max_torque_ratio,
                    o.costs.eps_p,
                    o.costs.f_ergo
                ),
            )
        })
        .collect();
    res.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    for (_, r) in res.iter().take(15) {
        println!("{r}");
    }
    println!(
        "completed: {}",
        res.iter().filter(|r| r.1.starts_with("completed")).count()
    );
}
