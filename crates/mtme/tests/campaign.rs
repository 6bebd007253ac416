//! Campaign driver: thread-count independence, exact checkpoint/resume, exact budget,
//! failed evaluations, ask/tell contract.

use std::ops::ControlFlow;
use std::path::PathBuf;

use mtme::problems::{ArmMeta, MultiSphere, PlanarArm};
use mtme::{
    AlgorithmConfig, AnyOptimizer, CampaignOptions, CampaignState, Candidate, CmaConfig,
    CmaRestartsConfig, CmaSingle, CmaSingleConfig, Evaluation, Evaluator, MtCmaMeConfig,
    MtmeConfig, MtmeError, Optimizer, RandomSearchConfig, WORST_COST, continue_campaign,
    load_checkpoint, resume, run_campaign,
};

fn algorithms() -> Vec<AlgorithmConfig> {
    vec![
        AlgorithmConfig::Mtme(MtmeConfig::default()),
        AlgorithmConfig::Random(RandomSearchConfig::default()),
        AlgorithmConfig::CmaSingle(CmaSingleConfig::default()),
        AlgorithmConfig::CmaAll(CmaConfig::default()),
        AlgorithmConfig::MtCmaMe(MtCmaMeConfig::default()),
        AlgorithmConfig::CmaRestarts(CmaRestartsConfig::default()),
    ]
}

fn build<E: Evaluator>(
    c: &AlgorithmConfig,
    e: &E,
    budget: u64,
    seed: u64,
) -> AnyOptimizer<E::Meta> {
    c.build(e.genome_dim(), e.all_task_coords(), budget, seed)
        .unwrap()
}

fn go(_: &mtme::LogRow) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mtme-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The arm, except that some evaluations panic and some return NaN (deterministically).
struct Faulty(PlanarArm);

impl Evaluator for Faulty {
    type Meta = mtme::problems::ArmMeta;
    fn genome_dim(&self) -> usize {
        self.0.genome_dim()
    }
    fn n_tasks(&self) -> usize {
        self.0.n_tasks()
    }
    fn task_coords(&self, task: usize) -> Vec<f64> {
        self.0.task_coords(task)
    }
    fn evaluate(&self, genome: &[f64], task: usize) -> Evaluation<Self::Meta> {
        assert!(task != 0 && genome[0] > 0.02, "simulated solver failure");
        let mut e = self.0.evaluate(genome, task);
        if task == 1 || genome[1] < 0.02 {
            e.cost = f64::NAN;
        }
        e
    }
}

#[test]
fn one_and_two_threads_give_byte_identical_archives() {
    let arm = Faulty(PlanarArm::default());
    for config in algorithms() {
        let budget = 4_321;
        let run = |threads| {
            let options = CampaignOptions {
                threads,
                ..CampaignOptions::default()
            };
            let s =
                run_campaign(build(&config, &arm, budget, 11), &arm, budget, &options, go).unwrap();
            (
                serde_json::to_string(s.optimizer.archive()).unwrap(),
                serde_json::to_string(&s).unwrap(),
            )
        };
        let (a1, s1) = run(1);
        let (a2, s2) = run(2);
        assert_eq!(a1, a2, "{config:?}");
        assert_eq!(s1, s2, "whole state, {config:?}");
    }
}

#[test]
fn resuming_from_a_half_way_checkpoint_is_exact() {
    let arm = PlanarArm::default();
    for (i, config) in algorithms().into_iter().enumerate() {
        let budget = 6_050; // not a multiple of the batch sizes: the last batch is truncated
        let full_path = temp_path(&format!("full-{i}.json"));
        let options = CampaignOptions {
            threads: 2,
            checkpoint_every: Some(1_000),
            checkpoint_path: Some(full_path.clone()),
            ..CampaignOptions::default()
        };
        let full =
            run_campaign(build(&config, &arm, budget, 5), &arm, budget, &options, go).unwrap();
        assert!(full.finished);
        let on_disk: CampaignState<AnyOptimizer<ArmMeta>> = load_checkpoint(&full_path).unwrap();
        assert_eq!(
            serde_json::to_string(&on_disk).unwrap(),
            serde_json::to_string(&full).unwrap()
        );

        let path = temp_path(&format!("half-{i}.json"));
        let first = CampaignOptions {
            threads: 1,
            checkpoint_path: Some(path.clone()),
            stop_after: Some(budget / 2),
            ..CampaignOptions::default()
        };
        let half = run_campaign(build(&config, &arm, budget, 5), &arm, budget, &first, go).unwrap();
        assert!(!half.finished);
        assert!(half.optimizer.evaluations() >= budget / 2);
        assert!(half.optimizer.evaluations() < budget);
        drop(half);
        let second = CampaignOptions {
            threads: 2,
            ..CampaignOptions::default()
        };
        let resumed: CampaignState<AnyOptimizer<ArmMeta>> =
            resume(&path, &arm, &second, go).unwrap();
        assert!(resumed.finished);
        assert_eq!(resumed.optimizer.evaluations(), budget);
        assert_eq!(
            serde_json::to_string(resumed.optimizer.archive()).unwrap(),
            serde_json::to_string(full.optimizer.archive()).unwrap(),
            "{config:?}"
        );
        assert_eq!(
            serde_json::to_string(&resumed).unwrap(),
            serde_json::to_string(&full).unwrap()
        );
        let _ = std::fs::remove_file(path);
        let _ = std::fs::remove_file(full_path);
    }
}

#[test]
fn progress_callback_can_stop_and_the_campaign_resumes() {
    let sphere = MultiSphere::new(6, [5, 5], 1e-3);
    let config = AlgorithmConfig::Mtme(MtmeConfig::default());
    let full = run_campaign(
        build(&config, &sphere, 3_000, 2),
        &sphere,
        3_000,
        &Default::default(),
        go,
    )
    .unwrap();
    let path = temp_path("callback.json");
    let options = CampaignOptions {
        checkpoint_path: Some(path.clone()),
        ..Default::default()
    };
    let stop_at_7 = |r: &mtme::LogRow| {
        if r.batch == 7 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let part = run_campaign(
        build(&config, &sphere, 3_000, 2),
        &sphere,
        3_000,
        &options,
        stop_at_7,
    )
    .unwrap();
    assert_eq!(part.log.len(), 8);
    let resumed: CampaignState<AnyOptimizer<()>> = resume(&path, &sphere, &options, go).unwrap();
    assert_eq!(
        serde_json::to_string(&resumed).unwrap(),
        serde_json::to_string(&full).unwrap()
    );
    let _ = std::fs::remove_file(path);
}

#[test]
fn campaigns_stop_exactly_at_the_budget() {
    let arm = PlanarArm::default();
    for config in algorithms() {
        for budget in [1, 99, 1_234, 2_500] {
            let s = run_campaign(
                build(&config, &arm, budget, 1),
                &arm,
                budget,
                &Default::default(),
                go,
            )
            .unwrap();
            assert_eq!(s.optimizer.evaluations(), budget, "{config:?}");
            assert_eq!(s.log.last().unwrap().evaluations, budget);
            let total: usize = s.log.iter().map(|r| r.batch_evaluations).sum();
            assert_eq!(total as u64, budget);
            let max_found = s
                .optimizer
                .archive()
                .elites()
                .iter()
                .flatten()
                .map(|e| e.found_at)
                .max();
            assert!(max_found.unwrap() <= budget);
        }
    }
}

#[test]
fn cma_single_splits_and_spends_its_budget() {
    let sphere = MultiSphere::new(10, [10, 10], 1e-3);
    let opt: CmaSingle<()> = CmaSingle::new(CmaSingleConfig::default(), 10, 100, 2_345, 0).unwrap();
    assert_eq!(
        (opt.budget_left(0), opt.budget_left(44), opt.budget_left(45)),
        (24, 24, 23)
    );
    // A larger campaign budget: the optimiser runs dry at its own budget and the campaign ends.
    let s = run_campaign(opt, &sphere, 10_000, &Default::default(), go).unwrap();
    assert!(s.finished);
    assert_eq!(s.optimizer.evaluations(), 2_345);
    assert!((0..100).all(|t| s.optimizer.budget_left(t) == 0));
    assert!(
        s.log
            .iter()
            .all(|r| r.batch_evaluations >= 100 || r.batch == s.log.len() as u64 - 1)
    );
    assert_eq!(s.optimizer.archive().filled(), 100);
    assert!(
        s.optimizer.cma(0).generation() == 2,
        "24 evaluations = 2 generations of 10 + 4"
    );
}

#[test]
fn failed_evaluations_are_worst_cost_and_counted() {
    let arm = Faulty(PlanarArm::default());
    let config = AlgorithmConfig::Mtme(MtmeConfig::default());
    let s = run_campaign(
        build(&config, &arm, 3_000, 4),
        &arm,
        3_000,
        &Default::default(),
        go,
    )
    .unwrap();
    assert_eq!(s.optimizer.evaluations(), 3_000);
    assert!(s.log.iter().map(|r| r.errors).sum::<usize>() > 0);
    let archive = s.optimizer.archive();
    let e0 = archive.get(0).expect("task 0 filled by a failure");
    assert_eq!(e0.cost, WORST_COST);
    assert!(!e0.feasible);
    assert!(
        e0.error
            .as_deref()
            .unwrap()
            .starts_with("panic: simulated solver failure")
    );
    let e1 = archive.get(1).unwrap();
    assert_eq!(e1.cost, WORST_COST);
    assert!(e1.error.as_deref().unwrap().contains("non-finite"));
    for e in archive.elites().iter().skip(2).flatten() {
        assert!(e.cost < WORST_COST && e.error.is_none());
    }
    let stats = archive.stats();
    assert!(stats.mean_cost.unwrap().is_finite() && stats.p95_cost.unwrap().is_finite());
    let json = serde_json::to_string(&s).unwrap();
    let back: CampaignState<AnyOptimizer<mtme::problems::ArmMeta>> =
        serde_json::from_str(&json).unwrap();
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
}

#[test]
fn ask_is_idempotent_and_tell_checks_the_batch() {
    let sphere = MultiSphere::new(4, [3, 3], 1e-3);
    for config in algorithms() {
        let mut opt: AnyOptimizer<()> = build(&config, &sphere, 900, 9);
        let batch = opt.ask();
        assert!(!batch.is_empty());
        assert_eq!(opt.ask(), batch, "asking again returns the pending batch");
        let eval = |c: &mtme::Candidate| sphere.evaluate(&c.genome, c.task);
        let results: Vec<_> = batch.iter().map(eval).collect();
        let mut wrong = batch.clone();
        wrong[0].task = (wrong[0].task + 1) % 9;
        assert!(matches!(
            opt.tell(wrong, results.clone()),
            Err(MtmeError::TellMismatch(_))
        ));
        assert!(matches!(
            opt.tell(batch.clone(), results[..1].to_vec()),
            Err(MtmeError::TellMismatch(_))
        ));
        assert_eq!(opt.evaluations(), 0, "a rejected tell changes nothing");
        let report = opt
            .tell(batch[..3].to_vec(), results[..3].to_vec())
            .unwrap();
        assert_eq!((report.evaluations, opt.evaluations()), (3, 3));
        assert_ne!(opt.ask(), batch, "the untold rest is discarded");
    }
}

#[test]
fn algorithm_config_is_tagged_in_json() {
    let c: AlgorithmConfig =
        serde_json::from_str(r#"{"algorithm":"mtme","batch_size":50}"#).unwrap();
    assert_eq!(
        c,
        AlgorithmConfig::Mtme(MtmeConfig {
            batch_size: 50,
            ..MtmeConfig::default()
        })
    );
    let c: AlgorithmConfig =
        serde_json::from_str(r#"{"algorithm":"cma-single","cma":{"sigma0":0.2}}"#).unwrap();
    let AlgorithmConfig::CmaSingle(c) = c else {
        panic!("{c:?}")
    };
    assert_eq!(c.cma.sigma0, 0.2);
    for config in algorithms() {
        let json = serde_json::to_string(&config).unwrap();
        assert_eq!(
            serde_json::from_str::<AlgorithmConfig>(&json).unwrap(),
            config
        );
    }
    assert!(serde_json::from_str::<AlgorithmConfig>(r#"{"algorithm":"mtme","batch":5}"#).is_err());
}

#[test]
fn mismatched_evaluator_is_rejected() {
    let sphere = MultiSphere::new(4, [3, 3], 1e-3);
    let other = MultiSphere::new(5, [3, 3], 1e-3);
    let opt: AnyOptimizer<()> = build(&algorithms()[0], &sphere, 100, 0);
    let r = run_campaign(opt, &other, 100, &Default::default(), go);
    assert!(matches!(r, Err(MtmeError::InvalidConfig(_))));
}

#[test]
fn seeds_are_evaluated_first_and_a_resume_in_the_middle_of_them_is_exact() {
    let arm = PlanarArm::default();
    let n = arm.n_tasks();
    // 2.5 seed batches: one genome on every task, then half of the tasks again.
    let seeds: Vec<Candidate> = (0..n)
        .map(|task| Candidate {
            genome: vec![0.3; 10],
            task,
        })
        .chain((0..n / 2).map(|task| Candidate {
            genome: vec![0.6; 10],
            task,
        }))
        .collect();
    for config in algorithms() {
        let budget = 1_000;
        let start =
            || CampaignState::with_seeds(build(&config, &arm, budget, 3), budget, seeds.clone());
        let options = CampaignOptions {
            threads: 2,
            ..CampaignOptions::default()
        };
        let full = continue_campaign(start(), &arm, &options, go).unwrap();
        assert_eq!(full.seeds_done, seeds.len());
        // The first batches are the seeds, in order, in batches of SEED_BATCH.
        assert_eq!(full.log[0].batch_evaluations, mtme::SEED_BATCH);
        assert_eq!(full.log[1].evaluations, 150);
        // Every task got the first seed: the archive is full after it.
        assert_eq!(full.log[0].stats.filled, n);
        for t in 0..n {
            let e = full.optimizer.archive().get(t).unwrap();
            let seed_cost = arm.evaluate(&[0.3; 10], t).cost;
            assert!(
                e.cost <= seed_cost,
                "an elite is at least as good as its seed"
            );
        }
        // Stop after the first seed batch, resume from the checkpoint: the same campaign.
        let path = temp_path(&format!("seeds-{}.json", config.name()));
        let first = CampaignOptions {
            threads: 1,
            checkpoint_path: Some(path.clone()),
            stop_after: Some(100),
            ..CampaignOptions::default()
        };
        let part = continue_campaign(start(), &arm, &first, go).unwrap();
        assert_eq!(part.seeds_done, 100);
        let resumed: CampaignState<AnyOptimizer<ArmMeta>> =
            resume(&path, &arm, &options, go).unwrap();
        assert_eq!(
            serde_json::to_string(&resumed).unwrap(),
            serde_json::to_string(&full).unwrap(),
            "{config:?}"
        );
    }
}

#[test]
fn the_improved_searches_beat_their_baselines_on_the_planar_arm_at_equal_budget() {
    // cma-restarts against cma-single (both split the budget per task: 200 evaluations
    // each, of which 40 go to its Latin hypercube), mt-cma-me against random search at
    // 5 000; median over 3 seeds of the mean elite cost.
    let arm = PlanarArm::default();
    let mean_cost = |config: &AlgorithmConfig, budget: u64, seed: u64| {
        let options = CampaignOptions {
            threads: 2,
            ..CampaignOptions::default()
        };
        let s = run_campaign(
            build(config, &arm, budget, seed),
            &arm,
            budget,
            &options,
            go,
        )
        .unwrap();
        s.optimizer.archive().mean_cost().unwrap()
    };
    let median = |config: &AlgorithmConfig, budget: u64| {
        let mut v: Vec<f64> = (0..3).map(|s| mean_cost(config, budget, s)).collect();
        v.sort_by(f64::total_cmp);
        v[1]
    };
    let restarts = median(
        &AlgorithmConfig::CmaRestarts(CmaRestartsConfig::default()),
        20_000,
    );
    let single = median(
        &AlgorithmConfig::CmaSingle(CmaSingleConfig::default()),
        20_000,
    );
    let mt = median(&AlgorithmConfig::MtCmaMe(MtCmaMeConfig::default()), 5_000);
    let random = median(
        &AlgorithmConfig::Random(RandomSearchConfig::default()),
        5_000,
    );
    eprintln!(
        "cma-restarts {restarts:.4}, cma-single {single:.4}, mt-cma-me {mt:.4}, random {random:.4}"
    );
    assert!(restarts < single, "{restarts} !< {single}");
    assert!(mt < random, "{mt} !< {random}");
}

#[test]
fn a_finished_campaign_extended_goes_on_to_the_new_budget() {
    let arm = PlanarArm::default();
    let options = CampaignOptions {
        threads: 2,
        ..CampaignOptions::default()
    };
    for config in [
        AlgorithmConfig::Mtme(MtmeConfig::default()),
        AlgorithmConfig::MtCmaMe(MtCmaMeConfig::default()),
    ] {
        let run = |budget| {
            run_campaign(build(&config, &arm, budget, 3), &arm, budget, &options, go).unwrap()
        };
        let json = |s: &CampaignState<AnyOptimizer<ArmMeta>>| {
            serde_json::to_string(s.optimizer.archive()).unwrap()
        };
        let long = run(4_000);
        // Ending on a batch boundary (2 000 = 20 batches of 100): extending equals the
        // longer campaign, archive and log.
        let mut short = run(2_000);
        assert!(short.finished);
        short.extend_budget(4_000).unwrap();
        assert!(!short.finished);
        let extended = continue_campaign(short, &arm, &options, go).unwrap();
        assert!(extended.finished);
        assert_eq!(extended.optimizer.evaluations(), 4_000);
        assert_eq!(json(&extended), json(&long), "{config:?}");
        assert_eq!(
            serde_json::to_string(&extended.log).unwrap(),
            serde_json::to_string(&long.log).unwrap()
        );
        // A truncated last batch (2 050): the extension reaches exactly the new budget,
        // and its first 2 050 evaluations are those of the short campaign.
        let mut cut = run(2_050);
        let cut_log = cut.log.clone();
        cut.extend_budget(4_000).unwrap();
        let extended = continue_campaign(cut, &arm, &options, go).unwrap();
        assert_eq!(extended.optimizer.evaluations(), 4_000);
        assert_eq!(extended.log[..cut_log.len()], cut_log[..]);
        // The budget never shrinks.
        let mut done = run(500);
        assert!(done.extend_budget(499).is_err());
    }
    // CMA-single split its budget between the tasks: it cannot be extended.
    let config = AlgorithmConfig::CmaSingle(CmaSingleConfig::default());
    let mut s = run_campaign(build(&config, &arm, 500, 3), &arm, 500, &options, go).unwrap();
    let e = s.extend_budget(1_000).unwrap_err().to_string();
    assert!(e.contains("split its budget"), "{e}");
}

/// MT-CMA-ME never proposes a candidate on an excluded task, and while a task without a
/// feasible elite is left, every candidate goes to such an open task; once all are
/// settled, the search goes on over the tasks not excluded. The exclusion survives a
/// checkpoint (it is part of the optimiser's state).
#[test]
fn mt_cma_me_spends_nothing_on_excluded_tasks_and_prefers_open_ones() {
    let sphere = MultiSphere::new(4, [5, 5], 0.02);
    let mut opt = build(
        &AlgorithmConfig::MtCmaMe(MtCmaMeConfig::default()),
        &sphere,
        4000,
        7,
    );
    let excluded: Vec<bool> = (0..25).map(|t| t % 6 == 0).collect();
    assert!(opt.exclude_tasks(&excluded));
    let json = serde_json::to_string(&opt).unwrap();
    let mut opt: AnyOptimizer<()> = serde_json::from_str(&json).unwrap();
    let (mut on_settled, mut settled_phase) = (0usize, false);
    for _ in 0..40 {
        let open: Vec<bool> = (0..25)
            .map(|t| !excluded[t] && !opt.archive().get(t).is_some_and(|e| e.feasible))
            .collect();
        let any_open = open.iter().any(|&o| o);
        let batch = opt.ask();
        for c in &batch {
            assert!(!excluded[c.task], "candidate on excluded task {}", c.task);
            if any_open {
                assert!(open[c.task], "candidate on settled task {}", c.task);
            } else {
                on_settled += 1;
            }
        }
        settled_phase |= !any_open;
        let results: Vec<Evaluation<()>> = batch
            .iter()
            .map(|c| sphere.evaluate(&c.genome, c.task))
            .collect();
        opt.tell(batch, results).unwrap();
    }
    assert!(settled_phase, "the search never settled every allowed task");
    assert!(on_settled > 0);
    for (t, &ex) in excluded.iter().enumerate() {
        assert_eq!(opt.archive().get(t).is_some(), !ex, "task {t}");
    }
}
