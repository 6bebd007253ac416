//! A run directory nothing can corrupt: the corpus of tests/integrity/cases.toml (bad
//! scenario keys, bad sweeps, tampered checkpoints, archives and evaluation logs, each
//! refused cleanly naming the file or key, or recovered to the files of an uninterrupted
//! run), `kill -9` at seeded random moments of a tiny campaign followed by a re-run or a
//! resume (the evaluation log always ends with exactly the checkpoint's rows and the
//! files of an uninterrupted run), and two writers on one directory (the second refused
//! with the first's pid, the first's files intact).
//!
//! Every campaign here is the tiny one of tests/integrity/tiny.toml (2 morphologies, a
//! short activity, 8 evaluations).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};

const CORPUS: &str = "tests/integrity";
/// The files a recovered run directory must have byte-identical to an uninterrupted run.
const COMPARED: [&str; 4] = ["evaluations.csv", "archive.csv", "archive.json", "log.csv"];

fn wsm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wsm"))
}

/// `b` merged into `a`: the sections (`[population]`) key by key, any value in them
/// (an axis table such as `heights = { .. }` too) replaced whole.
fn merge(a: &mut toml::Value, b: toml::Value, depth: usize) {
    match (a, b) {
        (toml::Value::Table(ta), toml::Value::Table(tb)) if depth < 2 => {
            for (k, v) in tb {
                match ta.get_mut(&k) {
                    Some(slot) if slot.is_table() && v.is_table() => merge(slot, v, depth + 1),
                    _ => {
                        ta.insert(k, v);
                    }
                }
            }
        }
        (a, b) => *a = b,
    }
}

/// Scenario B with tiny.toml and then `patches` merged in, written to `path`.
fn write_scenario(path: &Path, patches: &[PathBuf]) {
    let read = |p: &Path| -> toml::Value {
        toml::from_str(&std::fs::read_to_string(p).unwrap()).unwrap_or_else(|e| panic!("{e}"))
    };
    let mut s = read(Path::new("assets/scenario_b.toml"));
    merge(&mut s, read(&Path::new(CORPUS).join("tiny.toml")), 0);
    for p in patches {
        merge(&mut s, read(p), 0);
    }
    std::fs::write(path, toml::to_string_pretty(&s).unwrap()).unwrap();
}

fn fresh(dir: &Path) -> PathBuf {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    dir.to_path_buf()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// The tiny scenario and its two fixture run directories.
struct Fixtures {
    root: PathBuf,
    tiny: PathBuf,
    /// Run to its budget by `wsm campaign`.
    finished: PathBuf,
    /// Stopped after its first batch (with its checkpoint), by the library.
    stopped: PathBuf,
    /// Wall time of the uninterrupted campaign [s].
    campaign_time: f64,
}

fn fixtures() -> &'static Fixtures {
    static F: OnceLock<Fixtures> = OnceLock::new();
    F.get_or_init(|| {
        let root =
            fresh(&std::env::temp_dir().join(format!("wsm-integrity-{}", std::process::id())));
        let tiny = root.join("tiny.toml");
        write_scenario(&tiny, &[]);
        let finished = root.join("finished");
        let start = Instant::now();
        let out = wsm()
            .args(["campaign", "--quiet", "--threads", "1", "--out"])
            .arg(&finished)
            .arg(&tiny)
            .output()
            .unwrap();
        let campaign_time = start.elapsed().as_secs_f64();
        assert!(out.status.success(), "{}", text(&out));
        let stopped = root.join("stopped");
        let s = wsm_core::scenario::Scenario::from_file(&tiny).unwrap();
        let mut config = wsm_core::campaign::CampaignConfig::from_scenario(&s);
        config.threads = 1;
        config.stop = wsm_core::campaign::StopRequest::new(|| true);
        let c = wsm_core::campaign::run(s, &config, &stopped).unwrap();
        assert!(!c.state.finished && c.state.evaluations > 0);
        Fixtures {
            root,
            tiny,
            finished,
            stopped,
            campaign_time,
        }
    })
}

fn rows(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .map(str::to_string)
        .collect()
}

fn checkpoint_evaluations(dir: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("checkpoint.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["evaluations"].as_u64()
}

/// Every array under a `genome` key of `v` loses its last gene.
fn drop_a_gene(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m.iter_mut() {
                match x {
                    serde_json::Value::Array(a) if k == "genome" => {
                        a.pop();
                    }
                    _ => drop_a_gene(x),
                }
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(drop_a_gene),
        _ => {}
    }
}

fn edit_json(path: &Path, f: impl FnOnce(&mut serde_json::Value)) {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    f(&mut v);
    std::fs::write(path, serde_json::to_string(&v).unwrap()).unwrap();
}

// long: one arm per named edit of a run directory, each a few lines.
/// Applies the edit `name` to run directory `dir` (see tests/integrity/cases.toml).
fn tamper(name: &str, dir: &Path, fx: &Fixtures) {
    let log = dir.join("evaluations.csv");
    let finished_rows = rows(&fx.finished.join("evaluations.csv"));
    let checkpoint_rows = || checkpoint_evaluations(dir).unwrap() as usize;
    let write_rows = |r: &[String], tail: &str| {
        std::fs::write(&log, format!("{}\n{tail}", r.join("\n"))).unwrap();
    };
    match name {
        "genome_9_genes" => edit_json(&dir.join("checkpoint.json"), drop_a_gene),
        "checkpoint_garbage" => {
            std::fs::write(dir.join("checkpoint.json"), "{\"format\":").unwrap()
        }
        "archive_empty" => std::fs::write(dir.join("archive.json"), "").unwrap(),
        "archive_other_grid" => edit_json(&dir.join("archive.json"), |v| {
            for m in v["morphologies"].as_array_mut().unwrap() {
                m["height_m"] = (m["height_m"].as_f64().unwrap() + 0.05).into();
            }
        }),
        "search_range_edited" => {
            let path = dir.join("resolved_scenario.toml");
            let t = std::fs::read_to_string(&path).unwrap();
            let mut v: toml::Value = toml::from_str(&t).unwrap();
            v["search"]["posture_gain"] = toml::Value::try_from([250.0, 2000.0]).unwrap();
            std::fs::write(&path, toml::to_string_pretty(&v).unwrap()).unwrap();
        }
        "sweep_manifest" => {
            std::fs::create_dir_all(dir).unwrap();
            std::fs::write(dir.join("sweep.json"), "{}").unwrap();
        }
        "log_deleted" => std::fs::remove_file(&log).unwrap(),
        "log_header_only" => write_rows(&finished_rows[..1], ""),
        "log_garbage_row" => {
            let mut r = rows(&log);
            r[1] = "garbage,row".into();
            write_rows(&r, "");
        }
        "log_garbage_header" => {
            let mut r = rows(&log);
            r[0] = "a,b,c".into();
            write_rows(&r, "");
        }
        "log_last_row_missing" => {
            let r = rows(&log);
            write_rows(&r[..r.len() - 1], "");
        }
        // What a kill after an append and before the checkpoint leaves: the next rows.
        "log_extra_rows" => {
            let n = checkpoint_rows();
            write_rows(&finished_rows[..(n + 3).min(finished_rows.len())], "");
        }
        "log_torn_row" => {
            let n = checkpoint_rows();
            let next = &finished_rows[n + 1];
            write_rows(&finished_rows[..=n], &next[..next.len() / 2]);
        }
        "stale_temporaries" => {
            for f in [
                ".checkpoint.json.4242-0.tmp",
                ".suitability_map.png.4242-3.tmp.png",
            ] {
                std::fs::write(dir.join(f), "").unwrap();
            }
        }
        "stale_lock" => std::fs::write(dir.join(".wsm.lock"), "4194304\n").unwrap(),
        "log_without_checkpoint" => {
            std::fs::create_dir_all(dir).unwrap();
            std::fs::copy(fx.finished.join("evaluations.csv"), &log).unwrap();
        }
        other => panic!("no tamper step `{other}`"),
    }
}

fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with('.') && n.contains(".tmp"))
        .collect()
}

fn same_files(dir: &Path, fx: &Fixtures) -> Result<(), String> {
    for f in COMPARED {
        let (a, b) = (
            std::fs::read(dir.join(f)),
            std::fs::read(fx.finished.join(f)),
        );
        if a.as_ref().ok() != b.as_ref().ok() {
            return Err(format!("{f} differs from the uninterrupted run's"));
        }
    }
    match temporaries(dir).as_slice() {
        [] => Ok(()),
        t => Err(format!("temporary files left: {t:?}")),
    }
}

#[derive(serde::Deserialize)]
struct Corpus {
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    #[serde(default)]
    patch: Option<String>,
    #[serde(default)]
    fixture: Option<String>,
    #[serde(default)]
    tamper: Vec<String>,
    command: Vec<String>,
    expect: String,
    #[serde(default)]
    messages: Vec<String>,
    #[serde(default)]
    absent: Vec<String>,
}

/// Runs one case in `dir`; `Err` says how it failed.
fn run_case(case: &Case, dir: &Path, fx: &Fixtures) -> Result<(), String> {
    let scenario = match &case.patch {
        Some(p) => {
            let path = dir.join("scenario.toml");
            write_scenario(&path, &[Path::new(CORPUS).join("patches").join(p)]);
            path
        }
        None => fx.tiny.clone(),
    };
    let run = match case.fixture.as_deref() {
        Some("finished") => Some(&fx.finished),
        Some("stopped") => Some(&fx.stopped),
        None => None,
        Some(other) => return Err(format!("no fixture `{other}`")),
    }
    .map(|from| {
        let to = dir.join("run");
        copy_dir(from, &to);
        to
    });
    let target = run.clone().unwrap_or_else(|| dir.join("out"));
    for t in &case.tamper {
        tamper(t, &target, fx);
    }
    let fill = |s: &str| {
        s.replace("{scenario}", &scenario.display().to_string())
            .replace("{run}", &target.display().to_string())
            .replace("{tmp}", &dir.display().to_string())
    };
    let out = wsm()
        .args(case.command.iter().map(|a| fill(a)))
        .stdin(Stdio::null())
        .output()
        .map_err(|e| e.to_string())?;
    let t = text(&out);
    let missing: Vec<String> = case
        .messages
        .iter()
        .map(|m| fill(m))
        .filter(|m| !t.contains(m.as_str()))
        .collect();
    if !missing.is_empty() {
        return Err(format!("output lacks {missing:?}: {t}"));
    }
    if let Some(a) = case.absent.iter().find(|a| t.contains(a.as_str())) {
        return Err(format!("output holds `{a}`: {t}"));
    }
    if t.contains("panicked") {
        return Err(format!("a panic: {t}"));
    }
    match (case.expect.as_str(), out.status.code()) {
        ("refused", Some(1)) => Ok(()),
        ("ok", Some(0)) => Ok(()),
        ("recovered", Some(0)) => same_files(&target, fx),
        (e, code) => Err(format!("expected {e}, exit status {code:?}: {t}")),
    }
}

#[test]
fn the_corpus_is_refused_cleanly_or_recovered_to_an_uninterrupted_run() {
    let fx = fixtures();
    let corpus: Corpus =
        toml::from_str(&std::fs::read_to_string(Path::new(CORPUS).join("cases.toml")).unwrap())
            .unwrap();
    let start = Instant::now();
    let mut failures = Vec::new();
    for (i, case) in corpus.case.iter().enumerate() {
        let dir = fresh(&fx.root.join(format!("case-{i:02}")));
        if let Err(e) = run_case(case, &dir, fx) {
            failures.push(format!("case {i} `{}`: {e}", case.name));
        }
    }
    let count = |e: &str| corpus.case.iter().filter(|c| c.expect == e).count();
    eprintln!(
        "integrity corpus: {} cases ({} refused cleanly, {} recovered, {} ok) in {:.1} s",
        corpus.case.len(),
        count("refused"),
        count("recovered"),
        count("ok"),
        start.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

fn spawn(dir: &Path, seed: Option<u64>) -> std::process::Child {
    let mut c = wsm();
    c.args(["campaign", "--quiet", "--threads", "1", "--out"])
        .arg(dir)
        .arg(&fixtures().tiny);
    if let Some(s) = seed {
        c.args(["--seed", &s.to_string()]);
    }
    c.stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn kill_9(child: &mut std::process::Child) {
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: kill(2) only reads its two integer arguments.
    unsafe { libc::kill(pid, libc::SIGKILL) };
    let _ = child.wait();
}

#[test]
// long: one kill, then the checks of the directory it leaves and of its re-run, per trial.
fn kill_9_at_random_moments_then_rerun_or_resume_gives_the_uninterrupted_files() {
    let fx = fixtures();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(32);
    let trials = 4;
    for trial in 0..trials {
        let dir = fx.root.join(format!("killed-{trial}"));
        let _ = std::fs::remove_dir_all(&dir);
        let mut child = spawn(&dir, None);
        let start = Instant::now();
        if trial == 0 {
            // The first checkpoint write: rows appended, no checkpoint yet.
            while rows(&dir.join("evaluations.csv")).len() < 2 {
                assert!(start.elapsed() < Duration::from_secs(60), "no first batch");
                std::thread::sleep(Duration::from_micros(200));
            }
        } else {
            let at = rng.random_range(0.0..fx.campaign_time);
            std::thread::sleep(Duration::from_secs_f64(at));
        }
        kill_9(&mut child);
        let before = checkpoint_evaluations(&dir);
        eprintln!(
            "trial {trial}: killed after {:.2} s, checkpoint {before:?}, {} log lines, {} \
             temporary files",
            start.elapsed().as_secs_f64(),
            rows(&dir.join("evaluations.csv")).len(),
            std::fs::read_dir(&dir).map_or(0, |_| temporaries(&dir).len())
        );
        let again = match before {
            Some(_) => wsm()
                .args(["campaign", "--quiet", "--threads", "1", "--resume"])
                .arg(&dir)
                .output()
                .unwrap(),
            None => spawn(&dir, None).wait_with_output().unwrap(),
        };
        assert!(
            again.status.success(),
            "trial {trial} (checkpoint {before:?}): {}",
            text(&again)
        );
        let n = checkpoint_evaluations(&dir).unwrap() as usize;
        assert_eq!(
            rows(&dir.join("evaluations.csv")).len(),
            n + 1,
            "trial {trial}: the log has the checkpoint's rows"
        );
        same_files(&dir, fx)
            .unwrap_or_else(|e| panic!("trial {trial} (checkpoint {before:?}): {e}"));
    }
}

#[test]
fn a_second_writer_is_refused_and_the_first_ones_files_stay_intact() {
    let fx = fixtures();
    let dir = fx.root.join("two-writers");
    let _ = std::fs::remove_dir_all(&dir);
    let first = spawn(&dir, None);
    let start = Instant::now();
    while !dir.join("resolved_scenario.toml").is_file() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no run directory"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let pid = first.id().to_string();
    let second = spawn(&dir, Some(8)).wait_with_output().unwrap();
    let resume = wsm()
        .args(["campaign", "--quiet", "--resume"])
        .arg(&dir)
        .output()
        .unwrap();
    let sweep = wsm()
        .args([
            "sweep",
            "--quiet",
            "--set",
            "conveyor.depth=0.6:1.0:2",
            "--out",
        ])
        .arg(&dir)
        .arg(&fx.tiny)
        .output()
        .unwrap();
    let first = first.wait_with_output().unwrap();
    assert!(first.status.success(), "{}", text(&first));
    for (what, out) in [
        ("campaign", &second),
        ("resume", &resume),
        ("sweep", &sweep),
    ] {
        let t = text(out);
        assert_eq!(out.status.code(), Some(1), "{what}: {t}");
        assert!(
            t.contains("being written by another wsm process") && t.contains(&pid),
            "{what}: {t}"
        );
    }
    same_files(&dir, fx).unwrap();
    // The lock dies with its holder: the finished run resumes (nothing left to do).
    let again = wsm()
        .args(["campaign", "--quiet", "--resume"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(again.status.success(), "{}", text(&again));
}
