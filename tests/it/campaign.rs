//! A small real campaign end to end (issue #5): 4 morphologies of scenario B, a few dozen
//! MTME evaluations, every output file written and readable; `wsm compare` of two runs.
//! On scenario B itself, not on the short scenario (`crate::short`): the checks of the
//! elites' REBA and time series and of the best evaluation of each morphology need
//! behaviours that complete the activity, which the short one's 3.4 s may not give.

use std::path::{Path, PathBuf};

use wsm_core::campaign::{CampaignConfig, results, run, write_outputs};
use wsm_core::outputs;
use wsm_core::results::Status;
use wsm_core::scenario::Scenario;

fn small_scenario() -> Scenario {
    let text = std::fs::read_to_string("assets/scenario_b.toml").unwrap();
    let text = text
        .replace(
            "heights = { min = 1.50, max = 1.95, count = 10 }",
            "heights = { min = 1.60, max = 1.85, count = 2 }",
        )
        .replace(
            "bmis = { min = 16.0, max = 34.0, count = 10 }",
            "bmis = { min = 20.0, max = 28.0, count = 2 }",
        );
    let s = Scenario::from_toml_str(&text, "small scenario B").unwrap();
    assert_eq!(s.morphologies().len(), 4, "the grid replacement must apply");
    s
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wsm-campaign-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
// long: one small real campaign checked output by output (the run is the expensive part).
fn a_small_real_campaign_writes_every_output() {
    let s = small_scenario();
    let config = CampaignConfig {
        algorithm: mtme::AlgorithmConfig::named("mtme").unwrap(),
        evaluations: 24,
        seed: 5,
        threads: 0,
        progress: Default::default(),
        init_from: None,
        seeds_extra: false,
        stop: Default::default(),
    };
    let dir = tmp("small");
    let campaign = run(s.clone(), &config, &dir).unwrap();
    assert_eq!(campaign.state.evaluations, 24);
    assert!(campaign.state.finished);
    let written = write_outputs(&campaign, &dir);
    assert!(written.failures.is_empty(), "{:?}", written.failures);
    let files = written.files;
    for name in [
        "resolved_scenario.toml",
        "checkpoint.json",
        "evaluations.csv",
        "archive.csv",
        "archive.json",
        "log.csv",
        "suitability_map.png",
        "suitability_map.svg",
        "reba_map.png",
        "fail_rate.png",
        "parameter_maps.png",
        "best_smallest.mcap",
        "best_largest.mcap",
        "best_middle.mcap",
        "best_smallest_series.csv",
        "best_largest_series.csv",
        "best_middle_series.csv",
        "report.html",
    ] {
        let p = dir.join(name);
        assert!(p.is_file(), "{name} missing");
        assert!(
            std::fs::metadata(&p).unwrap().len() > 100,
            "{name} is empty"
        );
    }
    assert!(files.len() >= 10);
    // The report: one map cell per morphology, with its verdict as class, the three
    // recordings linked, nothing fetched from elsewhere.
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert_eq!(html.matches("<rect class=\"cell ").count(), 4);
    for m in &results(&campaign).morphologies {
        let class = format!(
            "<rect class=\"cell {}\"",
            m.status.as_str().replace('_', "-")
        );
        assert!(html.contains(&class), "{class}");
    }
    for which in ["smallest", "largest", "middle"] {
        assert!(html.contains(&format!("href=\"best_{which}.mcap\"")));
    }
    assert!(!html.contains("https://") && !html.contains("src=\"http"));
    // The time series of each recorded behaviour: as long as the activity it ran, the back
    // flexion within anatomical bounds.
    let series = std::fs::read_to_string(dir.join("best_middle_series.csv")).unwrap();
    let mut lines = series.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,back_flexion_deg,com_margin_m,lumbar_flexion_torque_ratio,tracking_error_m,belt_force_n,reba"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 10);
    assert!(rows.iter().all(|r| r[1].abs() < 120.0 && r[2].abs() < 1.0));
    // REBA of every sample within the method's 1–15, and standing at rest before the reach
    // (the first sample) scores low.
    assert!(rows.iter().all(|r| (1.0..=15.0).contains(&r[6])));
    assert!(rows[0][6] <= 3.0, "REBA at rest {}", rows[0][6]);
    assert!(html.contains("id=\"best_middle-back-flexion\""));
    // The resolved scenario reads back to the scenario as run.
    let resolved = Scenario::from_file(&dir.join("resolved_scenario.toml")).unwrap();
    assert_eq!(resolved.population, s.population);
    assert_eq!(resolved.campaign.evaluations, 24);
    // The archive CSV parses: one row per morphology, parameters inside their ranges.
    let mut reader = csv::Reader::from_path(dir.join("archive.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    assert_eq!(&header[0], "height_m");
    assert!(header.iter().any(|h| h == "feet_y_root"));
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    let r = results(&campaign);
    for (row, m) in rows.iter().zip(&r.morphologies) {
        assert_eq!(row[0].parse::<f64>().unwrap(), m.height_m);
        assert_ne!(
            m.status,
            Status::NotEvaluated,
            "24 evaluations fill 4 tasks"
        );
        let col = header.iter().position(|h| h == "f_suit").unwrap();
        let f_suit: f64 = row[col].parse().unwrap();
        assert!(f_suit.is_finite() && f_suit >= 0.0 && f_suit <= s.thresholds.p1);
        for (k, range) in r.parameter_ranges.iter().enumerate() {
            let v = m.parameters[k];
            assert!(
                v >= range[0] - 1e-9 && v <= range[1] + 1e-9,
                "{v} outside {range:?}"
            );
        }
    }
    // The REBA of every elite (sampled during its evaluation): within 1–15, the peak at
    // least the mean, and the series of the recorded best behaviours (the smallest is
    // task 0, the largest task 3) give the same peak.
    for m in &r.morphologies {
        let (Some(peak), Some(mean), Some(c_peak)) = (
            m.record.reba_peak,
            m.record.reba_mean,
            m.record.reba_continuous_peak,
        ) else {
            panic!("REBA not measured: {m:?}")
        };
        assert!((1.0..=15.0).contains(&mean) && mean <= peak, "{m:?}");
        assert!(peak <= 15.0 && c_peak >= peak - 1e-9);
    }
    let reba_peak = |f: &str| -> f64 {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    for (which, task) in [("smallest", 0), ("largest", 3)] {
        assert_eq!(
            reba_peak(&format!("best_{which}_series.csv")),
            r.morphologies[task].record.reba_peak.unwrap(),
            "{which}"
        );
    }
    assert_eq!(png_size(&dir.join("reba_map.png")), outputs::MAP_SIZE);
    assert_eq!(html.matches("<rect class=\"reba-cell\"").count(), 4);
    // The log: batches add up to the budget.
    let log: Vec<csv::StringRecord> = csv::Reader::from_path(dir.join("log.csv"))
        .unwrap()
        .records()
        .map(Result::unwrap)
        .collect();
    assert_eq!(log.last().unwrap()[1].parse::<u64>().unwrap(), 24);
    // The map has its size and is not blank: many colours, cells not the background.
    assert_eq!(
        png_size(&dir.join("suitability_map.png")),
        outputs::MAP_SIZE
    );
    let img = outputs::render_suitability_map(&r).unwrap();
    let mut colours = std::collections::HashSet::new();
    for y in (0..img.height).step_by(7) {
        for x in (0..img.width).step_by(7) {
            colours.insert(img.pixel(x, y));
        }
    }
    assert!(colours.len() > 20, "{} colours", colours.len());
    let layout = outputs::map_layout(&r);
    let (cx, cy) = layout.cell_center(0, 0);
    assert_ne!(img.pixel(cx as u32, cy as u32), [255, 255, 255]);
    // The evaluation log holds every evaluation once, in order, and each elite is the
    // best (lowest f_suit, first found) of its morphology's evaluations.
    let evals = outputs::read_evaluations_csv(&dir.join("evaluations.csv")).unwrap();
    assert_eq!(
        evals.iter().map(|e| e.evaluation).collect::<Vec<_>>(),
        (1..=24).collect::<Vec<_>>()
    );
    for (task, m) in r.morphologies.iter().enumerate() {
        let best = evals
            .iter()
            .filter(|e| e.task == task)
            .min_by(|a, b| a.f_suit.total_cmp(&b.f_suit))
            .unwrap();
        assert_eq!(best.evaluation, m.found_at);
        // The verdict is final since the morphology's first suitable evaluation.
        let first_suitable = (evals.iter())
            .find(|e| e.task == task && e.status == wsm_core::results::Status::Suitable)
            .map(|e| e.evaluation);
        assert_eq!(m.settled_at, first_suitable, "task {task}");
        assert_eq!(best.f_suit, m.f_suit);
        assert_eq!(best.status, m.status);
        assert_eq!((best.height_m, best.bmi), (m.height_m, m.bmi));
    }
    // The run directory reads back: archive, log, scenario, and from the checkpoint the
    // elites' exact genomes.
    let record = wsm_core::campaign::read_run_dir(&dir).unwrap();
    assert_eq!(record.log, campaign.state.log);
    let ckpt = record.checkpoint.expect("a checkpoint");
    assert_eq!(
        (ckpt.evaluations, ckpt.budget, ckpt.finished),
        (24, 24, true)
    );
    let archive = mtme::Optimizer::archive(&campaign.state.optimizer);
    for (t, g) in ckpt.genomes.iter().enumerate() {
        assert_eq!(g.as_ref(), archive.get(t).map(|e| &e.genome));
    }
    assert_eq!(
        Scenario::from_toml_str(record.scenario_toml.as_deref().unwrap(), "resolved")
            .unwrap()
            .population,
        s.population
    );
    // The JSON archive reads back.
    let back = outputs::read_archive_json(&dir.join("archive.json")).unwrap();
    assert_eq!(back.morphologies.len(), 4);
    // A second run directory with the same budget must be refused (use --resume).
    assert!(run(s, &config, &dir).is_err());
    // `wsm compare` of the run with itself: zero differences.
    let cmp = dir.join("compare");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_wsm"))
        .arg("compare")
        .args([&dir, &dir])
        .arg("--out")
        .arg(&cmp)
        .status()
        .unwrap();
    assert!(status.success());
    assert!(cmp.join("summary.txt").is_file());
    assert_eq!(png_size(&cmp.join("difference.png")), outputs::MAP_SIZE);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unknown_algorithms_and_empty_budgets_are_errors() {
    let s = small_scenario();
    let mut config = CampaignConfig::from_scenario(&s);
    let e = mtme::AlgorithmConfig::named("simulated-annealing")
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("unknown algorithm") && e.contains("mt-cma-me"),
        "{e}"
    );
    config.algorithm = mtme::AlgorithmConfig::named("random").unwrap();
    config.evaluations = 0;
    assert!(run(s, &config, &tmp("zero")).is_err());
}

#[test]
fn a_campaign_of_both_sexes_gives_the_same_archive_on_one_and_two_threads() {
    let text = std::fs::read_to_string("assets/scenario_b.toml").unwrap();
    let text = text
        .replace(
            "heights = { min = 1.50, max = 1.95, count = 10 }",
            "heights = [1.60, 1.80]",
        )
        .replace(
            "bmis = { min = 16.0, max = 34.0, count = 10 }",
            "bmis = [24.0]",
        )
        .replace(
            "sex = \"male\"",
            "sex = \"both\"\nreference = \"nhanes_2021_2023\"\nfemale_share = 0.3",
        );
    let mut s = Scenario::from_toml_str(&text, "both sexes").unwrap();
    assert_eq!(s.morphologies().len(), 4);
    // The archive is the point: no recordings nor kept motions (14 evaluations saved).
    s.campaign.record.clear();
    s.campaign.motions = false;
    let archive = |threads: usize| {
        let config = CampaignConfig {
            algorithm: mtme::AlgorithmConfig::named("mtme").unwrap(),
            evaluations: 8,
            seed: 3,
            threads,
            progress: Default::default(),
            init_from: None,
            seeds_extra: false,
            stop: Default::default(),
        };
        let dir = tmp(&format!("both-{threads}"));
        let c = run(s.clone(), &config, &dir).unwrap();
        let r = results(&c);
        let _ = std::fs::remove_dir_all(&dir);
        (serde_json::to_string(&r).unwrap(), r)
    };
    let (one, r) = archive(1);
    assert_eq!(
        one,
        archive(2).0,
        "the archive must not depend on the thread count"
    );
    // (JSON has no infinity: a terminated cell's ε_p is written as null, so the results
    // are compared as text and read from the run itself.)
    let statuses: Vec<_> = r.morphologies.iter().map(|m| m.status).collect();
    assert!(
        statuses
            .iter()
            .all(|s| *s != wsm_core::results::Status::NotEvaluated),
        "{statuses:?}"
    );
    // Men first, then women; each carries its weight; the weights sum to 1.
    let sexes: Vec<_> = r.morphologies.iter().map(|m| m.sex).collect();
    use wsm_core::dhm::Sex::{Female, Male};
    assert_eq!(sexes, [Male, Male, Female, Female]);
    let w: f64 = r.morphologies.iter().map(|m| m.weight.unwrap()).sum();
    assert!((w - 1.0).abs() < 1e-12);
    let share = r.workforce.unwrap().share;
    assert_eq!(share.by_sex.len(), 2);
    assert!((share.by_sex[1].2 - 0.3).abs() < 1e-12);
}
