//! Compares the algorithms on the multi-task planar arm.
//!
//! `cargo run --release -p mtme --example arm_benchmark -- [budget] [seeds]`. `PYMAP=1`
//! selects [`PlanarArmConfig::pymap_elites`]; the ranges can be changed with the environment
//! variables `A0 A1` (per-joint angular range) and `L0 L1` (total length), MT-CMA-ME's
//! settings by `MT_CMA_ME` (JSON, e.g. `{"cma_emitters": 3}`). Prints, per algorithm, the median over seeds of the final mean
//! elite cost and fail rate.

use std::ops::ControlFlow;

use ::mtme::problems::{PlanarArm, PlanarArmConfig};
use ::mtme::{
    AlgorithmConfig, AnyOptimizer, CampaignOptions, CmaConfig, CmaRestartsConfig, CmaSingleConfig,
    Evaluator, LogRow, MtCmaMeConfig, MtmeConfig, Optimizer, RandomSearchConfig, run_campaign,
};

fn env(key: &str, default: f64) -> f64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let seeds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let defaults = if std::env::var_os("PYMAP").is_some() {
        PlanarArmConfig::pymap_elites()
    } else {
        PlanarArmConfig::default()
    };
    let arm = PlanarArm::new(PlanarArmConfig {
        angular_range: [
            env("A0", defaults.angular_range[0]),
            env("A1", defaults.angular_range[1]),
        ],
        total_length: [
            env("L0", defaults.total_length[0]),
            env("L1", defaults.total_length[1]),
        ],
        ..defaults
    });
    let algorithms = [
        ("mtme", AlgorithmConfig::Mtme(MtmeConfig::default())),
        (
            "mt-cma-me",
            AlgorithmConfig::MtCmaMe(
                std::env::var("MT_CMA_ME")
                    .ok()
                    .map(|j| serde_json::from_str::<MtCmaMeConfig>(&j).expect("MT_CMA_ME: JSON"))
                    .unwrap_or_default(),
            ),
        ),
        (
            "cma-single",
            AlgorithmConfig::CmaSingle(CmaSingleConfig::default()),
        ),
        (
            "random",
            AlgorithmConfig::Random(RandomSearchConfig::default()),
        ),
        ("cma-all", AlgorithmConfig::CmaAll(CmaConfig::default())),
        (
            "cma-restarts",
            AlgorithmConfig::CmaRestarts(CmaRestartsConfig::default()),
        ),
    ];
    println!("budget {budget}, {seeds} seeds, arm {:?}", arm.config());
    for (name, config) in &algorithms {
        let (mut costs, mut fails) = (Vec::new(), Vec::new());
        for seed in 0..seeds {
            let opt: AnyOptimizer<_> = config
                .build(arm.genome_dim(), arm.all_task_coords(), budget, seed)
                .unwrap();
            let options = CampaignOptions {
                threads: 1,
                ..CampaignOptions::default()
            };
            let state = run_campaign(opt, &arm, budget, &options, |_: &LogRow| {
                ControlFlow::Continue(())
            })
            .unwrap();
            costs.push(state.optimizer.archive().mean_cost().unwrap_or(f64::NAN));
            fails.push(state.optimizer.archive().fail_rate());
        }
        println!(
            "{name:>10}: mean cost {:.5} (median; runs {costs:.4?}), fail rate {:.2}",
            median(costs.clone()),
            median(fails)
        );
    }
}
