//! The paper's claim on the multi-task planar arm (default [`PlanarArm`], 100 tasks, 10-D):
//! at equal budget, MTME's mean elite cost is lower than CMA-single's, random search's and
//! CMA-all's (median over 5 seeds); and MTME's bandit-chosen tournament size is logged.
//!
//! Run `cargo run --release -p mtme --example arm_benchmark` for the numbers at other
//! budgets and on pymap_elites' exact arm mapping (`PYMAP=1`).

use std::ops::ControlFlow;

use mtme::Mtme;
use mtme::problems::PlanarArm;
use mtme::{
    AlgorithmConfig, AnyOptimizer, CampaignOptions, CmaConfig, CmaSingleConfig, Evaluator, LogRow,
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
    let state = run_campaign(opt, arm, BUDGET, &options, |_: &LogRow| {
        ControlFlow::Continue(())
    })
    .unwrap();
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

#[test]
fn mtme_logs_the_bandit_tournament_size() {
    let arm = PlanarArm::default();
    let opt: Mtme<_> = Mtme::new(
        MtmeConfig::default(),
        arm.genome_dim(),
        arm.all_task_coords(),
        3,
    )
    .unwrap();
    let state = run_campaign(
        opt,
        &arm,
        10_000,
        &CampaignOptions::default(),
        |_: &LogRow| ControlFlow::Continue(()),
    )
    .unwrap();
    let arms = state.optimizer.bandit().arms().to_vec();
    assert_eq!(
        arms,
        [1, 10, 50, 100],
        "500 is capped at the 100 tasks and deduplicated"
    );
    let init = state.log.iter().take_while(|r| r.t_size.is_none()).count();
    assert!(init >= 1, "initialisation batches have no tournament");
    assert!(state.log[init - 1].stats.fill_ratio >= 0.1);
    let sizes: Vec<usize> = state.log[init..]
        .iter()
        .map(|r| r.t_size.unwrap())
        .collect();
    assert_eq!(
        sizes.len() + init,
        state.log.len(),
        "every variation batch logs its t_size"
    );
    assert!(sizes.iter().all(|s| arms.contains(s)));
    let mut distinct = sizes.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct, arms, "every arm is tried");
    assert_eq!(state.optimizer.t_size_history(), sizes.as_slice());
    let pulls: u64 = state.optimizer.bandit().pulls().iter().sum();
    assert_eq!(pulls as usize, sizes.len());
    // The log round-trips through JSON with its t_size column.
    let json = serde_json::to_string(&state.log).unwrap();
    assert!(json.contains("\"t_size\":50") || json.contains("\"t_size\":100"));
}
