//! The command line from outside the repository: a bare scenario name finds the scenario
//! built into the binary from any folder (`wsm scenarios` lists them and prints them byte
//! for byte), and a campaign whose standard error is not a terminal prints one progress
//! line per batch (what a nohup or batch-job log shows). Tiny campaigns: one morphology,
//! a few evaluations of a shortened activity (seconds).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wsm-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `wsm ARGS` run in folder `cwd` (no assets/ there), stderr to `stderr` when given.
fn wsm_in(cwd: &Path, args: &[&str], stderr: Option<&Path>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wsm"));
    c.current_dir(cwd).args(args).stdout(Stdio::piped());
    match stderr {
        Some(path) => c.stderr(std::fs::File::create(path).unwrap()),
        None => c.stderr(Stdio::piped()),
    };
    c.output().unwrap()
}

#[test]
fn wsm_scenarios_lists_and_prints_the_built_in_scenarios_from_any_folder() {
    let dir = tmp("list");
    let out = wsm_in(&dir, &["scenarios"], None);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert!(lines[0].starts_with("scenario_a") && lines[0].contains("conveyor belt 100 cm"));
    assert!(lines[1].starts_with("scenario_b"));
    // 10 × 10 grids, 9 shipped reference verdicts each (the 3 × 3 panel).
    for l in &lines {
        assert!(
            l.contains("10 × 10 men") && l.contains("9 reference verdicts"),
            "{l}"
        );
    }
    for (name, file) in [
        ("scenario_b", "assets/scenario_b.toml"),
        ("scenario_a.toml", "assets/scenario_a.toml"),
    ] {
        let shown = wsm_in(&dir, &["scenarios", name], None);
        assert_eq!(shown.stdout, std::fs::read(file).unwrap(), "{name}");
    }
    let csv = wsm_in(&dir, &["scenarios", "scenario_a", "--reference"], None);
    assert_eq!(
        csv.stdout,
        std::fs::read("assets/reference/scenario_a.csv").unwrap()
    );
    // An unknown bare name says which are built in.
    let bad = wsm_in(
        &dir,
        &["simulate", "scenario_z", "--height", "1.75", "--bmi", "24"],
        None,
    );
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && err.contains("scenario_a, scenario_b"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--set` items making scenario B one morphology with a short activity (no recording, no
/// kept motion).
const TINY: [&str; 22] = [
    "--set",
    "population.heights=[1.75]",
    "--set",
    "population.bmis=[24.0]",
    "--set",
    "campaign.record=[]",
    "--set",
    "campaign.motions=false",
    "--set",
    "timeline.reach=0.5",
    "--set",
    "timeline.approach=0.3",
    "--set",
    "timeline.hold=0.2",
    "--set",
    "timeline.transfer=0.2",
    "--set",
    "timeline.settle=0.2",
    "--set",
    "timeline.grasp=0.2",
    "--set",
    "timeline.insert=0.2",
];

#[test]
fn a_bare_name_runs_from_a_temp_folder_and_a_redirected_campaign_logs_every_batch() {
    let dir = tmp("bare");
    let log = dir.join("stderr.txt");
    let mut args = vec![
        "campaign",
        "scenario_b",
        "--algorithm",
        "random",
        "--evaluations",
        "4",
        "--threads",
        "2",
        "--out",
        "run",
    ];
    args.extend(TINY);
    let out = wsm_in(&dir, &args, Some(&log));
    let err = std::fs::read_to_string(&log).unwrap();
    assert!(out.status.success(), "{err}");
    // The run directory is in the temp folder, its scenario the built-in one.
    let resolved = std::fs::read_to_string(dir.join("run/resolved_scenario.toml")).unwrap();
    assert!(resolved.contains("B: "), "{resolved}");
    // One plain line per batch of log.csv, in order, ending at the budget.
    let batches = std::fs::read_to_string(dir.join("run/log.csv")).unwrap();
    let rows: Vec<&str> = batches.lines().skip(1).collect();
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.contains(" evaluations ("))
        .collect();
    assert!(rows.len() >= 2, "{batches}");
    assert_eq!(
        lines.len(),
        rows.len(),
        "stderr:\n{err}\nlog.csv:\n{batches}"
    );
    for (line, row) in lines.iter().zip(&rows) {
        let evaluations = row.split(',').nth(1).unwrap();
        assert!(
            line.starts_with(&format!("{evaluations}/4 evaluations")),
            "{line} / {row}"
        );
        assert!(
            line.contains("fail rate") && line.contains("elapsed 0:"),
            "{line}"
        );
    }
    assert!(lines.last().unwrap().ends_with("ETA 0:00:00"), "{err}");
    // No bar drawn into the file (indicatif's carriage returns / escapes).
    assert!(!err.contains('\r') && !err.contains('\u{1b}'), "{err:?}");
    // --quiet: no progress line.
    let quiet_log = dir.join("quiet.txt");
    args[9] = "run-quiet";
    args.push("--quiet");
    assert!(wsm_in(&dir, &args, Some(&quiet_log)).status.success());
    let quiet = std::fs::read_to_string(&quiet_log).unwrap();
    assert!(!quiet.contains(" evaluations ("), "{quiet}");
    let _ = std::fs::remove_dir_all(&dir);
}
