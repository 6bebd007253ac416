use ::mtme::problems::{PlanarArm, PlanarArmConfig};
use ::mtme::{
    AlgorithmConfig, AnyOptimizer, CampaignOptions, CmaSingleConfig, Evaluator, MtmeConfig,
    Optimizer, run_campaign,
};
use std::ops::ControlFlow;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: u64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(20000);
    let e = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .map(|v| v.parse().unwrap())
            .unwrap_or(d)
    };
    let arm = PlanarArm::new(PlanarArmConfig {
        angular_range: [e("A0", 0.1), e("A1", 1.0)],
        total_length: [e("L0", 0.6), e("L1", 1.0)],
        ..PlanarArmConfig::default()
    });
    let seed = e("SEED", 0.0) as u64;
    let algos = [
        ("mtme", AlgorithmConfig::Mtme(MtmeConfig::default())),
        (
            "cma-single",
            AlgorithmConfig::CmaSingle(CmaSingleConfig::default()),
        ),
    ];
    let mut costs = vec![];
    for (name, c) in &algos {
        let opt: AnyOptimizer<_> = c
            .build(arm.genome_dim(), arm.all_task_coords(), budget, seed)
            .unwrap();
        let st = run_campaign(opt, &arm, budget, &CampaignOptions::default(), |_| {
            ControlFlow::Continue(())
        })
        .unwrap();
        let a = st.optimizer.archive();
        let ts: Vec<_> = st.log.iter().filter_map(|r| r.t_size).collect();
        eprintln!(
            "{name}: mean {:?} fail {} tsizes {:?}",
            a.mean_cost(),
            a.fail_rate(),
            &ts[ts.len().saturating_sub(30)..]
        );
        costs.push(a.costs());
    }
    println!(
        "grid rows = angular range a (0.1..1), cols = length L (0.6..1); cell = mtme / cma-single"
    );
    for i in 0..10 {
        let row: Vec<String> = (0..10)
            .map(|j| format!("{:.3}/{:.3}", costs[0][i * 10 + j], costs[1][i * 10 + j]))
            .collect();
        println!("{}", row.join(" "));
    }
}
