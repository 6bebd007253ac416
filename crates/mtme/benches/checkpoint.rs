//! What a checkpoint after every batch costs: serialising and atomically writing the
//! campaign state of MT-CMA-ME and MTME on 100 and 400 tasks (10 genes, the size of the
//! activity's genome) after 10 000 evaluations of the multi-task sphere (every task has an
//! elite, 100 log rows). A campaign of the activity spends minutes per batch of 100
//! evaluations; the default (`campaign.checkpoint_every = 1`) is affordable if this is
//! milliseconds.
//!
//!     cargo bench -p mtme --bench checkpoint

use std::ops::ControlFlow;

use criterion::{Criterion, criterion_group, criterion_main};
use mtme::checkpoint::save_json;
use mtme::problems::MultiSphere;
use mtme::{AlgorithmConfig, CampaignOptions, Evaluator, LogRow, run_campaign};

fn state_after(
    name: &str,
    grid: [usize; 2],
    budget: u64,
) -> mtme::CampaignState<mtme::AnyOptimizer<()>> {
    let sphere = MultiSphere::new(10, grid, 0.05);
    let optimizer = AlgorithmConfig::named(name)
        .unwrap()
        .build(sphere.genome_dim(), sphere.all_task_coords(), budget, 1)
        .unwrap();
    let go = |_: &LogRow| ControlFlow::Continue(());
    run_campaign(optimizer, &sphere, budget, &CampaignOptions::default(), go).unwrap()
}

fn checkpoint(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("mtme-bench-checkpoint-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("checkpoint.json");
    let mut group = c.benchmark_group("checkpoint");
    for name in ["mt-cma-me", "mtme"] {
        for grid in [[10, 10], [20, 20]] {
            let state = state_after(name, grid, 10_000);
            save_json(&state, &path).unwrap();
            let bytes = std::fs::metadata(&path).unwrap().len();
            let id = format!("{name}/{}x{} tasks/{} kB", grid[0], grid[1], bytes / 1000);
            group.bench_function(id, |b| b.iter(|| save_json(&state, &path).unwrap()));
        }
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = checkpoint
}
criterion_main!(benches);
