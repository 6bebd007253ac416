//! No lost work, no clobbered file: resuming refuses an edited scenario; a run directory
//! that stops accepting writes in the middle of a campaign loses no evaluation (the state
//! and the rows are rescued, and a resume from them gives the same archive as a clean
//! run); a run directory written before REBA was computed (checkpoint, archive and
//! evaluation log without the REBA fields) reads and resumes; `--record` onto a device or
//! a named pipe is refused before simulating; the thread count is capped at the machine's
//! cores; a finished campaign given a larger budget with `--resume --evaluations`, or one
//! stopped by SIGTERM (which finishes its batch and checkpoints), goes on to the archive of
//! a campaign started with it; a second signal ends the process at once.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use wsm_core::campaign::{CampaignConfig, run};
use wsm_core::scenario::Scenario;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wsm-hardening-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn wsm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wsm"))
}

#[test]
fn resuming_a_run_whose_scenario_was_edited_is_refused_naming_the_key() {
    let s = Scenario::from_toml_str(&crate::short::text(), "short").unwrap();
    let mut config = CampaignConfig::from_scenario(&s);
    config.evaluations = 1;
    let dir = tmp("edited");
    run(s, &config, &dir).unwrap();
    // Unchanged: the resume is accepted (and has nothing left to do).
    assert!(wsm_core::campaign::resume(&dir, 1, &Default::default()).is_ok());
    let path = dir.join("resolved_scenario.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("eps_p = 0.05"));
    std::fs::write(&path, text.replace("eps_p = 0.05", "eps_p = 0.6")).unwrap();
    let e = wsm_core::campaign::resume(&dir, 1, &Default::default())
        .err()
        .unwrap();
    assert!(
        e.contains("thresholds.eps_p") && e.contains("edited"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `wsm campaign` on the short scenario (4 morphologies: one seed batch of 4, then
/// the optimiser's batch) with `budget` evaluations into `dir`; `during` is called once the
/// first batch is in `evaluations.csv` and its outputs are written (the parameter maps
/// are the last of them), with the campaign's process id.
fn campaign_with(dir: &Path, budget: u64, during: impl FnOnce(u32)) -> (bool, String) {
    let mut child = spawn_campaign(dir, budget);
    let rows = dir.join("evaluations.csv");
    let start = Instant::now();
    let mut during = Some(during);
    while child.try_wait().unwrap().is_none() {
        let n = std::fs::read_to_string(&rows).map_or(0, |t| t.lines().count());
        if n >= 5
            && dir.join("parameter_maps.png").is_file()
            && let Some(f) = during.take()
        {
            f(child.id());
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "the campaign hangs"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let (status, text) = output_of(child);
    (status.success(), text)
}

/// Whether `wsm campaign --resume dir` on `threads` threads succeeds.
fn resumed_with(threads: u32, dir: &Path) -> bool {
    wsm()
        .args([
            "campaign",
            "--quiet",
            "--threads",
            &threads.to_string(),
            "--resume",
        ])
        .arg(dir)
        .output()
        .unwrap()
        .status
        .success()
}

/// Starts `wsm campaign` (MTME, seed 5, 2 threads) of the short scenario (written next to
/// `dir`) with `budget` evaluations into `dir`.
fn spawn_campaign(dir: &Path, budget: u64) -> std::process::Child {
    let scenario = dir.with_extension("toml");
    std::fs::write(&scenario, crate::short::text()).unwrap();
    wsm()
        .args(["campaign", "--algorithm", "mtme", "--seed", "5"])
        .args(["--threads", "2", "--quiet", "--evaluations"])
        .arg(budget.to_string())
        .arg("--out")
        .arg(dir)
        .arg(&scenario)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The exit status and the stdout + stderr of `child`, once it has ended.
fn output_of(child: std::process::Child) -> (std::process::ExitStatus, String) {
    let out = child.wait_with_output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status, text)
}

/// Sends `signal` (`INT`, `TERM`, `KILL`) to process `pid`.
fn send(signal: &str, pid: u32) {
    let number = match signal {
        "INT" => libc::SIGINT,
        "TERM" => libc::SIGTERM,
        "KILL" => libc::SIGKILL,
        _ => panic!("no signal {signal}"),
    };
    let pid = libc::pid_t::try_from(pid).unwrap();
    // SAFETY: kill(2) only reads its two integer arguments.
    let rc = unsafe { libc::kill(pid, number) };
    assert_eq!(rc, 0, "kill -{signal} {pid}");
}

/// Starts `wsm campaign` of the short scenario into `dir` with `budget` evaluations and
/// sends it `signals`, 0.5 s apart, once it has written `resolved_scenario.toml` (its
/// signal handler is installed then, and its first batch, the 4 seed evaluations, is in
/// progress). Returns the exit status and the output.
fn interrupted_campaign(
    dir: &Path,
    budget: u64,
    signals: &[&str],
) -> (std::process::ExitStatus, String) {
    let child = spawn_campaign(dir, budget);
    let start = Instant::now();
    while !dir.join("resolved_scenario.toml").is_file() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no run directory"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    for (i, s) in signals.iter().enumerate() {
        if i > 0 {
            // Two signals pending at once merge into one: let the first be delivered.
            std::thread::sleep(Duration::from_millis(500));
        }
        send(s, child.id());
    }
    output_of(child)
}

#[test]
// long: four campaigns (extended, interrupted, killed, clean) compared, step by step.
fn extended_or_interrupted_campaigns_go_on_to_the_archive_of_a_clean_run() {
    // 4 evaluations end on a batch boundary (the seed batch of the 4 morphologies), so
    // extending to 6 must give the archive of a campaign started with 6.
    let (short, clean) = (tmp("short"), tmp("clean6"));
    assert!(campaign_with(&short, 4, |_| ()).0);
    assert!(campaign_with(&clean, 6, |_| ()).0);

    // SIGTERM during the first batch: the batch finishes, its checkpoint is written, the
    // command fails saying how to resume; the resume ends on the clean archive.
    let stopped = tmp("sigterm");
    let (status, text) = interrupted_campaign(&stopped, 6, &["TERM"]);
    assert!(
        !status.success(),
        "an interrupted campaign is not a success: {text}"
    );
    assert!(
        text.contains("interrupted after 4 of 6 evaluations") && text.contains("--resume"),
        "{text}"
    );
    let rows = |d: &Path| std::fs::read_to_string(d.join("evaluations.csv")).unwrap();
    assert_eq!(
        rows(&stopped).lines().count(),
        5,
        "header + the 4 seed evaluations"
    );
    assert!(resumed_with(1, &stopped), "resume of stopped");
    let archive = |d: &Path| std::fs::read_to_string(d.join("archive.csv")).unwrap();
    assert_eq!(archive(&stopped), archive(&clean));
    assert_eq!(rows(&stopped), rows(&clean));

    // kill -9 once the first batch's checkpoint is written (one per batch by default):
    // the resume redoes nothing of it and ends on the clean archive.
    let killed9 = tmp("sigkill");
    let (ok, _) = campaign_with(&killed9, 6, |pid| {
        let start = Instant::now();
        while !killed9.join("checkpoint.json").is_file() {
            assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint");
            std::thread::sleep(Duration::from_millis(1));
        }
        send("KILL", pid);
    });
    assert!(!ok, "killed");
    let checkpoint: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(killed9.join("checkpoint.json")).unwrap())
            .unwrap();
    assert_eq!(checkpoint["evaluations"], 4, "the first batch's checkpoint");
    assert!(resumed_with(2, &killed9), "resume of killed9");
    assert_eq!(archive(&killed9), archive(&clean));
    assert_eq!(rows(&killed9), rows(&clean));

    // A second SIGINT ends the process at once (exit status 130), before any batch is
    // done: no checkpoint, and nothing claims to be one.
    let killed = tmp("sigint2");
    let (status, text) = interrupted_campaign(&killed, 6, &["INT", "INT"]);
    assert_eq!(status.code(), Some(130), "{text}");
    assert!(text.contains("second interrupt"), "{text}");
    assert!(!killed.join("checkpoint.json").exists());
    for d in [stopped, killed9, killed] {
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_file(d.with_extension("toml"));
    }

    let resume = |budget: &str| {
        wsm()
            .args([
                "campaign",
                "--quiet",
                "--threads",
                "2",
                "--evaluations",
                budget,
            ])
            .arg("--resume")
            .arg(&short)
            .output()
            .unwrap()
    };
    let refused = resume("3");
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("the budget can only grow"));
    assert!(resume("6").status.success());
    assert_eq!(rows(&short).lines().count(), 7, "header + 6 evaluations");
    assert_eq!(archive(&short), archive(&clean));
    for d in [short, clean] {
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_file(d.with_extension("toml"));
    }
}

#[test]
// long: one campaign interrupted, failed and resumed, checked at each step.
fn a_run_directory_that_fails_mid_campaign_loses_nothing() {
    let budget = 10;
    // The reference: the same campaign in a healthy directory. While it runs (read by this
    // second process after its first batch), the log, the archive and the map are there
    // already; at the end they hold the whole campaign.
    let clean = tmp("clean");
    let rows = |p: PathBuf| std::fs::read_to_string(p).map_or(0, |t| t.lines().count());
    let mid = std::sync::Mutex::new((0, 0, false));
    let (ok, text) = campaign_with(&clean, budget, |_| {
        *mid.lock().unwrap() = (
            rows(clean.join("log.csv")),
            rows(clean.join("archive.csv")),
            clean.join("suitability_map.png").is_file(),
        );
    });
    assert!(ok, "{text}");
    let (log_mid, archive_mid, map_mid) = mid.into_inner().unwrap();
    assert_eq!(
        (log_mid, archive_mid, map_mid),
        (2, 5, true),
        "header + 1 batch; header + 4"
    );
    assert_eq!(
        rows(clean.join("log.csv")),
        3,
        "the log grew by the second batch"
    );
    // The same campaign whose directory stops taking writes after the first batch: every
    // output, the evaluation log and the checkpoint are then obstructed (a directory where
    // a file should be: the writes fail whoever runs the test, root included).
    let dir = tmp("failing");
    let kept = std::sync::Mutex::new(String::new());
    let (ok, text) = campaign_with(&dir, budget, |_| {
        let rows = dir.join("evaluations.csv");
        *kept.lock().unwrap() = std::fs::read_to_string(&rows).unwrap();
        for name in [
            "evaluations.csv",
            "checkpoint.json",
            "archive.csv",
            "archive.json",
            "log.csv",
            "suitability_map.png",
        ] {
            let p = dir.join(name);
            let _ = std::fs::remove_file(&p);
            std::fs::create_dir_all(p.join("obstacle")).unwrap();
        }
    });
    assert!(
        !ok,
        "a campaign whose checkpoint could not be written must fail: {text}"
    );
    assert!(text.contains("warning"), "{text}");
    // Where the state and the rows went.
    let after = |marker: &str| -> PathBuf {
        let i = text
            .find(marker)
            .unwrap_or_else(|| panic!("`{marker}` in {text}"));
        let rest = &text[i + marker.len()..];
        PathBuf::from(
            rest.split_whitespace()
                .next()
                .unwrap()
                .trim_end_matches([':', ';']),
        )
    };
    let rescued_state = after("was saved to ");
    let rescued_rows = after("they were saved to ");
    // Restore the directory from the rescue files and resume: the campaign is complete
    // and its archive is the clean run's, byte for byte.
    for name in [
        "evaluations.csv",
        "checkpoint.json",
        "archive.csv",
        "archive.json",
        "log.csv",
        "suitability_map.png",
    ] {
        std::fs::remove_dir_all(dir.join(name)).unwrap();
    }
    let rows = std::fs::read_to_string(&rescued_rows).unwrap();
    let kept = kept.into_inner().unwrap();
    let tail: String = rows.lines().skip(1).map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join("evaluations.csv"), kept + &tail).unwrap();
    std::fs::copy(&rescued_state, dir.join("checkpoint.json")).unwrap();
    let out = wsm()
        .args(["campaign", "--quiet", "--resume"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&dir, "archive.json"), read(&clean, "archive.json"));
    assert_eq!(
        read(&dir, "evaluations.csv"),
        read(&clean, "evaluations.csv")
    );
    for d in [clean, dir] {
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_file(d.with_extension("toml"));
    }
    let _ = std::fs::remove_file(rescued_state);
    let _ = std::fs::remove_file(rescued_rows);
}

#[test]
fn recording_onto_a_device_or_a_pipe_is_refused_before_simulating() {
    let dir = tmp("record");
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("pipe.mcap");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let mut targets = vec![(PathBuf::from("/dev/null"), "character device")];
    if made {
        targets.push((fifo.clone(), "named pipe"));
    }
    for (target, kind) in targets {
        let start = Instant::now();
        let out = wsm()
            .args([
                "simulate",
                "assets/scenario_b.toml",
                "--height",
                "1.75",
                "--bmi",
                "24",
            ])
            .arg("--record")
            .arg(&target)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{}: accepted", target.display());
        assert!(
            err.contains(kind) && err.contains(&target.display().to_string()),
            "{err}"
        );
        // Refused before the 4 s evaluation, not after it.
        assert!(
            start.elapsed() < Duration::from_secs(2),
            "{:?}",
            start.elapsed()
        );
    }
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    if made {
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn thread_counts_are_capped_at_the_cores() {
    let cores = std::thread::available_parallelism().unwrap().get();
    assert_eq!(wsm_core::campaign::thread_count(0), (cores, None));
    assert_eq!(wsm_core::campaign::thread_count(1), (1, None));
    let (n, warning) = wsm_core::campaign::thread_count(10_000);
    assert_eq!(n, cores);
    assert!(warning.unwrap().contains("capped"));
}

/// `value` without any object key starting with `reba_`, at any depth.
fn strip_reba(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !k.starts_with("reba_"));
            m.values_mut().for_each(strip_reba);
        }
        serde_json::Value::Array(v) => v.iter_mut().for_each(strip_reba),
        _ => {}
    }
}

#[test]
// long: one campaign stopped, turned into an older binary's run directory, resumed and
// checked file by file.
fn a_run_directory_from_before_reba_reads_and_resumes() {
    use wsm_core::campaign::{
        CHECKPOINT, EVALUATIONS, RESOLVED_SCENARIO, RunWriter, load, new_campaign, read_run_dir,
        resume,
    };
    use wsm_core::outputs::read_evaluations_csv;
    let s = Scenario::from_toml_str(&crate::short::text(), "short").unwrap();
    let mut config = CampaignConfig::from_scenario(&s);
    config.algorithm = mtme::AlgorithmConfig::named("mtme").unwrap();
    config.evaluations = 8;
    // A campaign stopped after its first batch (the 4 seed evaluations), resumable.
    let dir = tmp("before-reba");
    std::fs::create_dir_all(&dir).unwrap();
    let c = new_campaign(&s, &config).unwrap();
    std::fs::write(
        dir.join(RESOLVED_SCENARIO),
        c.evaluator.scenario().to_toml_string(),
    )
    .unwrap();
    let writer = RunWriter::new(
        &dir,
        &c.evaluator,
        mtme::Optimizer::name(&c.state.optimizer),
        Default::default(),
    );
    let options = mtme::CampaignOptions {
        threads: 2,
        checkpoint_every: Some(1),
        checkpoint_path: Some(dir.join(CHECKPOINT)),
        stop_after: Some(4),
    };
    let state = mtme::continue_campaign(c.state, &c.evaluator, &options, writer).unwrap();
    assert_eq!((state.evaluations, state.finished), (4, false));
    let first = read_evaluations_csv(&dir.join(EVALUATIONS)).unwrap();
    assert_eq!(first.len(), 4);
    assert!(first.iter().any(|r| r.record.reba_peak.is_some()));
    // What the binary before REBA wrote: no reba_* key in the checkpoint or the archive,
    // no REBA column in the evaluation log.
    for name in [CHECKPOINT, "archive.json"] {
        let path = dir.join(name);
        let mut json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
        assert!(json.to_string().contains("\"reba_peak\""), "{name}");
        strip_reba(&mut json);
        assert!(!json.to_string().contains("reba"), "{name}");
        std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    }
    let log = std::fs::read_to_string(dir.join(EVALUATIONS)).unwrap();
    let mut reader = csv::Reader::from_reader(log.as_bytes());
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = reader.headers().unwrap().clone();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&k| !header[k].starts_with("reba_"))
        .collect();
    assert_eq!(keep.len(), header.len() - 4);
    let cut =
        |r: &csv::StringRecord| -> Vec<String> { keep.iter().map(|&k| r[k].to_string()).collect() };
    w.write_record(cut(&header)).unwrap();
    for r in reader.records() {
        w.write_record(cut(&r.unwrap())).unwrap();
    }
    std::fs::write(dir.join(EVALUATIONS), w.into_inner().unwrap()).unwrap();
    // It reads: the REBA is not measured, everything else as written.
    let record = read_run_dir(&dir).unwrap();
    assert!(
        record
            .results
            .morphologies
            .iter()
            .all(|m| m.record.reba_peak.is_none())
    );
    assert_eq!(record.checkpoint.unwrap().evaluations, 4);
    let old = load(&dir).unwrap();
    assert!(
        mtme::Optimizer::archive(&old.state.optimizer)
            .elites()
            .iter()
            .flatten()
            .all(|e| e.meta.reba_peak.is_none())
    );
    let rows = read_evaluations_csv(&dir.join(EVALUATIONS)).unwrap();
    for (a, b) in rows.iter().zip(&first) {
        assert!(a.record.reba_peak.is_none() && a.record.reba_continuous_mean.is_none());
        assert_eq!(
            (a.evaluation, a.f_suit, &a.parameters),
            (b.evaluation, b.f_suit, &b.parameters)
        );
    }
    // It resumes with this binary: the log gets the REBA columns (empty for the 4 old rows,
    // measured for the 4 new ones), the archive the REBA of the elites found since.
    let done = resume(&dir, 2, &Default::default()).unwrap();
    assert_eq!((done.state.evaluations, done.state.finished), (8, true));
    let rows = read_evaluations_csv(&dir.join(EVALUATIONS)).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.evaluation).collect::<Vec<_>>(),
        (1..=8).collect::<Vec<_>>()
    );
    assert!(rows[..4].iter().all(|r| r.record.reba_peak.is_none()));
    let measured: Vec<_> = rows[4..]
        .iter()
        .filter_map(|r| Some((r.record.reba_peak?, r.record.reba_mean?)))
        .collect();
    assert!(!measured.is_empty());
    for (peak, mean) in measured {
        assert!((1.0..=15.0).contains(&peak) && mean <= peak);
    }
    let results = wsm_core::campaign::results(&done);
    for (task, m) in results.morphologies.iter().enumerate() {
        let row = rows.iter().find(|r| r.evaluation == m.found_at).unwrap();
        assert_eq!(row.task, task);
        assert_eq!(m.record.reba_peak, row.record.reba_peak, "task {task}");
        assert_eq!(
            m.found_at <= 4,
            m.record.reba_peak.is_none() && m.record.reba_mean.is_none()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
