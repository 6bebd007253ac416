//! The paper's claim on the multi-task planar arm: at equal budget, MTME's mean elite cost
//! is lower than CMA-single's, random search's and CMA-all's (median over 5 seeds).

use std::ops::ControlFlow;

use mtme::problems::PlanarArm;
use mtme::{
    AlgorithmConfig, AnyOptimizer, CampaignOptions, CmaConfig, CmaSingleConfig, Evaluator,
    MtmeConfig, Optimizer, RandomSearchConfig, run_campaign,
};

const BUDGET: u64 = 20_000;
const SEEDS: u64 = 5;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn final_mean_cost(config: &AlgorithmConfig, arm: &PlanarArm, seed: u64) -> (f64, f64) {
    let opt: AnyOptimizer<_> = config
        .build(arm.genome_dim(), arm.all_task_coords(), BUDGET, seed)
        .unwrap();
    let options = CampaignOptions {
        threads: 2,
        ..CampaignOptions::default()
    };
    let state = run_campaign(opt, arm, BUDGET, &options, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(state.optimizer.evaluations(), BUDGET);
    let archive = state.optimizer.archive();
    assert_eq!(archive.filled(), arm.n_tasks());
    (archive.mean_cost().unwrap(), archive.fail_rate())
}

#[test]
fn mtme_beats_the_baselines_on_the_planar_arm() {
    let arm = PlanarArm::default();
    let algorithms = [
        ("mtme", AlgorithmConfig::Mtme(MtmeConfig::default())),
        (
            "cma-single",
            AlgorithmConfig::CmaSingle(CmaSingleConfig::default()),
        ),
        (
            "random",
            AlgorithmConfig::Random(RandomSearchConfig::default()),
        ),
        ("cma-all", AlgorithmConfig::CmaAll(CmaConfig::default())),
    ];
    let mut medians = Vec::new();
    for (name, config) in &algorithms {
        let runs: Vec<(f64, f64)> = (0..SEEDS)
            .map(|s| final_mean_cost(config, &arm, s))
            .collect();
        let cost = median(runs.iter().map(|r| r.0).collect());
        let fail = median(runs.iter().map(|r| r.1).collect());
        eprintln!(
            "{name:>10}: median mean cost {cost:.5}, median fail rate {fail:.2}, runs {runs:.5?}"
        );
        medians.push(cost);
    }
    for (i, (name, _)) in algorithms.iter().enumerate().skip(1) {
        assert!(
            medians[0] < medians[i],
            "mtme {} !< {name} {}",
            medians[0],
            medians[i]
        );
    }
}
