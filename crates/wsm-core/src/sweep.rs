//! Design sweeps: one campaign per value of a scenario key (e.g. `conveyor.depth` from 0.60
//! to 1.00 m in 5 steps), each warm-started from the previous value's archive
//! (`--init-from`, [`crate::campaign::warm_start_candidates`]), then a sweep report: the
//! fail rate against the value, the values at which every morphology can do the job, and
//! the maps side by side.
//!
//! A sweep directory holds `sweep.json` (what was asked: scenario, key, values, overrides,
//! budget, seed), one run directory per value (`00_conveyor.depth=0.6`, …), `sweep.csv`
//! and `sweep.html`. Running the same sweep again continues it: finished campaigns are
//! kept, an interrupted one is resumed from its checkpoint, the missing ones are run. A
//! different sweep in the same directory is refused.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::campaign::{self, Campaign, CampaignConfig, StopRequest};
use crate::error::Error;
use crate::outputs::{OutputError, status_counts, write_atomic};
use crate::progress::Reporter;
use crate::report::{STYLE, escape, svg_line_plot, svg_suitability_map};
use crate::results::CampaignResults;
use crate::scenario::Scenario;

/// The largest number of values of a sweep.
pub const MAX_VALUES: usize = 100;

/// The swept key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepAxis {
    /// Dotted scenario key, e.g. `conveyor.depth`.
    pub key: String,
    /// Its values, in sweep order.
    pub values: Vec<f64>,
}

/// Parses `KEY=START:STOP:N` (N ≥ 2 evenly spaced values from START to STOP, both
/// included; N = 1 is START alone). The values must increase and be distinct at 12
/// decimals: a reversed range (`1.0:0.6:3`), or one whose ends are equal or nearly so
/// (`0.8:0.8:3`), would run the same campaign several times or sweep backwards; it is
/// refused with the values it would give.
pub fn parse_axis(spec: &str) -> Result<SweepAxis, Error> {
    axis_of(spec).map_err(Error::Campaign)
}

fn axis_of(spec: &str) -> Result<SweepAxis, String> {
    let err = || format!("`{spec}`: expected KEY=START:STOP:N, e.g. conveyor.depth=0.6:1.0:5");
    let (key, range) = spec.split_once('=').ok_or_else(err)?;
    let parts: Vec<&str> = range.split(':').map(str::trim).collect();
    let [a, b, n] = parts.as_slice() else {
        return Err(err());
    };
    let (a, b): (f64, f64) = (a.parse().map_err(|_| err())?, b.parse().map_err(|_| err())?);
    let n: usize = n.parse().map_err(|_| err())?;
    if key.trim().is_empty() || !a.is_finite() || !b.is_finite() || n == 0 {
        return Err(err());
    }
    if n > MAX_VALUES {
        return Err(format!("`{spec}`: at most {MAX_VALUES} values"));
    }
    // Exact end points; inner values rounded to 12 decimals (0.7, not 0.7000000000000001).
    let values: Vec<f64> = (0..n)
        .map(|i| {
            if i == 0 {
                a
            } else if i == n - 1 {
                b
            } else {
                let v = a + (b - a) * i as f64 / (n - 1) as f64;
                (v * 1e12).round() / 1e12
            }
        })
        .collect();
    let round = |v: f64| (v * 1e12).round() / 1e12;
    if values.windows(2).any(|w| round(w[0]) >= round(w[1])) {
        let shown: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        return Err(format!(
            "`{spec}`: the values {} do not increase (distinct at 12 decimals); give START \
             below STOP, or N = 1 for one value",
            shown.join(", ")
        ));
    }
    Ok(SweepAxis {
        key: key.trim().to_string(),
        values,
    })
}

/// Whether a `--set` item is a sweep axis (`KEY=START:STOP:N`) rather than one value.
pub fn is_axis(item: &str) -> bool {
    item.split_once('=')
        .is_some_and(|(_, v)| v.split(':').count() == 3 && !v.trim_start().starts_with('"'))
}

/// What a sweep was asked to do (`sweep.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The scenario file.
    pub scenario: PathBuf,
    /// The swept key and values.
    pub axis: SweepAxis,
    /// Other scenario overrides (`KEY`, `VALUE`).
    pub overrides: Vec<(String, String)>,
    /// Evaluations per campaign (`None`: the scenario's).
    pub evaluations: Option<u64>,
    /// Seed (`None`: the scenario's).
    pub seed: Option<u64>,
}

/// One value of a finished (or stopped) sweep.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    /// The key's value.
    pub value: f64,
    /// Its run directory.
    pub dir: PathBuf,
    /// Its campaign's results.
    pub results: CampaignResults,
    /// Evaluations spent.
    pub evaluations: u64,
    /// Whether its campaign spent its budget.
    pub finished: bool,
}

/// The sweep manifest's file name.
pub const MANIFEST: &str = "sweep.json";

fn run_dir_name(i: usize, axis: &SweepAxis) -> String {
    format!("{i:02}_{}={}", axis.key, axis.values[i])
}

/// Checks `out/sweep.json` against `spec` (a different sweep there is an error) or writes it.
fn check_manifest(spec: &SweepSpec, out: &Path) -> Result<(), Error> {
    let path = out.join(MANIFEST);
    if let Some(f) = [
        campaign::CHECKPOINT,
        campaign::RESOLVED_SCENARIO,
        campaign::EVALUATIONS,
    ]
    .iter()
    .find(|f| out.join(f).exists())
    {
        return Err(Error::RunDirectory(format!(
            "{} is a campaign's run directory (it holds {f}), not a sweep directory; use \
             another --out",
            out.display()
        )));
    }
    if path.exists() {
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
            message: format!("{}: {source}", path.display()),
            source,
        })?;
        let then: SweepSpec = serde_json::from_str(&text)
            .map_err(|e| Error::RunDirectory(format!("{}: {e}", path.display())))?;
        if &then != spec {
            return Err(Error::RunDirectory(format!(
                "{} holds another sweep ({} over {:?}); use another --out",
                out.display(),
                then.axis.key,
                then.axis.values
            )));
        }
        return Ok(());
    }
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        message: format!("{}: {source}", out.display()),
        source,
    })?;
    let json = serde_json::to_string_pretty(spec).expect("a sweep spec serialises");
    Ok(write_atomic(&path, json.as_bytes())?)
}

/// The scenario of `spec` at the axis value `value`. Sweeping the belt's depth or its
/// front edge moves the panel with the belt's far edge, and the holes with the panel (their
/// x shifts by the same amount), so that every value is the same workstation with a
/// different belt; any other key is set as `--set KEY=VALUE` would. The scenario is
/// validated like a file.
pub fn scenario_at(spec: &SweepSpec, value: f64) -> Result<Scenario, Error> {
    let key = spec.axis.key.as_str();
    if key != "conveyor.depth" && key != "conveyor.front_x" {
        let mut overrides = spec.overrides.clone();
        overrides.push((key.to_string(), value.to_string()));
        return Ok(Scenario::from_file_with(&spec.scenario, &overrides)?);
    }
    let mut s = Scenario::from_file_with(&spec.scenario, &spec.overrides)?;
    let far = s.conveyor.front_x + s.conveyor.depth;
    if key == "conveyor.depth" {
        s.conveyor.depth = value;
    } else {
        s.conveyor.front_x = value;
    }
    let dx = s.conveyor.front_x + s.conveyor.depth - far;
    for h in &mut s.holes {
        h.position[0] += dx;
    }
    s.validate()
        .map_err(|(k, m)| Error::Scenario(format!("{key} = {value}: `{k}`: {m}")))?;
    Ok(s)
}

/// The campaign of value `i`: kept when finished, resumed when interrupted, else run,
/// warm-started from `previous` (the run directory of value `i − 1`). The flag says
/// whether it evaluated anything now (its outputs are then to be written).
fn campaign_of(
    spec: &SweepSpec,
    i: usize,
    dir: &Path,
    previous: Option<&Path>,
    threads: usize,
    progress: &Reporter,
    stop: &StopRequest,
) -> Result<(Campaign, bool), Error> {
    if dir.join(campaign::CHECKPOINT).exists() {
        let c = campaign::load(dir)?;
        return if c.state.finished {
            Ok((c, false))
        } else {
            campaign::resume_to(dir, threads, progress, None, stop).map(|c| (c, true))
        };
    }
    let scenario = scenario_at(spec, spec.axis.values[i])?;
    let mut config = CampaignConfig::from_scenario(&scenario);
    if let Some(n) = spec.evaluations {
        config.evaluations = n;
    }
    if let Some(s) = spec.seed {
        config.seed = s;
    }
    config.threads = threads;
    config.progress = progress.clone();
    config.init_from = previous.map(Path::to_path_buf);
    config.stop = stop.clone();
    campaign::run(scenario, &config, dir).map(|c| (c, true))
}

/// Runs (or continues) the sweep `spec` in directory `out`, then writes `sweep.csv` and
/// `sweep.html`. `on_value` is told each value's index and campaign when it is done.
/// When `stop` asks to, the campaign in progress stops after its batch (with its
/// checkpoint) and so does the sweep: running it again continues it. Every campaign
/// reports to `progress`, and so do the outputs that could not be written.
pub fn run_sweep(
    spec: &SweepSpec,
    out: &Path,
    threads: usize,
    progress: &Reporter,
    stop: &StopRequest,
    mut on_value: impl FnMut(usize, &Campaign, &Path),
) -> Result<Vec<SweepPoint>, Error> {
    let _lock = campaign::RunLock::acquire(out)?;
    check_manifest(spec, out)?;
    let mut points = Vec::new();
    let mut previous: Option<PathBuf> = None;
    for i in 0..spec.axis.values.len() {
        let dir = out.join(run_dir_name(i, &spec.axis));
        let (c, ran) = campaign_of(spec, i, &dir, previous.as_deref(), threads, progress, stop)?;
        // A kept campaign's outputs are there already (the report is written last), so
        // its recordings are not simulated again; nor are an interrupted one's (its
        // per-batch outputs are written, and the user is waiting for the process to end).
        if (ran || !dir.join(crate::report::REPORT).exists()) && !stop.fired() {
            let written = campaign::write_outputs(&c, &dir);
            for f in &written.failures {
                progress.warning(&format!("output skipped: {f}"));
            }
        }
        if let Some(e) = &c.state.checkpoint_error {
            let message = format!("{}: checkpoint not written: {e}", dir.display());
            let source = std::io::Error::other(e.clone());
            return Err(Error::Io { message, source });
        }
        if !c.rescued.is_empty() {
            let message = format!("{}: {}", dir.display(), c.rescued.join("; "));
            let source = std::io::Error::other(c.rescued.join("; "));
            return Err(Error::Io { message, source });
        }
        on_value(i, &c, &dir);
        points.push(SweepPoint {
            value: spec.axis.values[i],
            dir: dir.clone(),
            results: campaign::results(&c),
            evaluations: c.state.evaluations,
            finished: c.state.finished,
        });
        if !c.state.finished {
            break; // stopped (e.g. interrupted): the next values wait for a resume
        }
        previous = Some(dir);
    }
    write_sweep_csv(&spec.axis.key, &points, &out.join("sweep.csv"))?;
    let html = sweep_html(spec, &points);
    write_atomic(&out.join("sweep.html"), html.as_bytes())?;
    Ok(points)
}

/// Fraction of the morphologies that are not suitable (not evaluated ones included).
pub fn fail_rate(r: &CampaignResults) -> f64 {
    let c = status_counts(r);
    1.0 - c.suitable as f64 / c.total().max(1) as f64
}

/// The values at which every morphology can do the job (fail rate 0).
pub fn all_suitable_values(points: &[SweepPoint]) -> Vec<f64> {
    points
        .iter()
        .filter(|p| fail_rate(&p.results) == 0.0)
        .map(|p| p.value)
        .collect()
}

/// `sweep.csv`: one row per value (value, morphologies, suitable, inaccurate, terminated,
/// not evaluated, fail rate, evaluations, finished, run directory).
pub fn write_sweep_csv(key: &str, points: &[SweepPoint], path: &Path) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        key,
        "morphologies",
        "suitable",
        "inaccurate",
        "terminated",
        "not_evaluated",
        "fail_rate",
        "evaluations",
        "finished",
        "run_dir",
    ])?;
    for p in points {
        let c = status_counts(&p.results);
        w.write_record([
            p.value.to_string(),
            p.results.morphologies.len().to_string(),
            c.suitable.to_string(),
            c.inaccurate.to_string(),
            c.terminated.to_string(),
            c.not_evaluated.to_string(),
            fail_rate(&p.results).to_string(),
            p.evaluations.to_string(),
            p.finished.to_string(),
            p.dir
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().to_string()),
        ])?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Invalid(e.to_string()))?;
    write_atomic(path, &bytes)
}

/// The sweep report: fail rate against the value, the values at which every morphology
/// can do the job, one row per value and the maps side by side (each linking its run's
/// own report).
pub fn sweep_html(spec: &SweepSpec, points: &[SweepPoint]) -> String {
    let key = &spec.axis.key;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>wsm sweep: {0}</title><style>{STYLE} td, th {{ padding: 2px 8px; border-bottom: 1px solid #ddd; }}</style></head><body><h1>Sweep of <code>{0}</code></h1>",
        escape(key)
    );
    let ok = all_suitable_values(points);
    let verdict = match (ok.first(), ok.last()) {
        (Some(lo), Some(hi)) => format!(
            "Every morphology can do the job at {} of {} values: smallest {lo}, largest {hi}.",
            ok.len(),
            points.len()
        ),
        _ => format!(
            "At none of the {} values can every morphology do the job.",
            points.len()
        ),
    };
    let _ = write!(
        h,
        "<p id=\"verdict\">{}</p><p>Scenario {}, {} campaigns of {} evaluations each, each warm-started from the previous value's archive. A verdict is the best found with that budget, not a proof.</p>",
        escape(&verdict),
        escape(&spec.scenario.display().to_string()),
        spec.axis.values.len(),
        spec.evaluations
            .map_or("the scenario's".to_string(), |n| n.to_string())
    );
    let curve: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.value, fail_rate(&p.results)))
        .collect();
    h.push_str(&svg_line_plot(
        "sweep-fail-rate",
        "fail rate against the value",
        key,
        &curve,
        Some((0.0, 1.0)),
    ));
    let _ = write!(
        h,
        "<table id=\"sweep-table\"><tr><th>{}</th><th>suitable</th><th>fail rate</th><th>evaluations</th><th>run</th></tr>",
        escape(key)
    );
    for p in points {
        let c = status_counts(&p.results);
        let name = escape(
            &p.dir
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().to_string()),
        );
        let _ = write!(
            h,
            "<tr><td>{value}</td><td>{ok} of {n}</td><td>{fail:.3}</td><td>{evals}{state}</td><td><a href=\"{name}/report.html\">{name}</a></td></tr>",
            value = p.value,
            ok = c.suitable,
            n = p.results.morphologies.len(),
            fail = fail_rate(&p.results),
            evals = p.evaluations,
            state = if p.finished { "" } else { " (not finished)" },
        );
    }
    h.push_str("</table><h2>Maps</h2>");
    for p in points {
        let _ = write!(
            h,
            "<figure>{}<figcaption>{} = {}</figcaption></figure>",
            svg_suitability_map(&p.results, &format!("map-{}", p.value)),
            escape(key),
            p.value
        );
    }
    h.push_str("</body></html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_bad_ones_are_refused() {
        let a = parse_axis("conveyor.depth=0.6:1.0:5").unwrap();
        assert_eq!(a.key, "conveyor.depth");
        assert_eq!(a.values.len(), 5);
        assert_eq!(a.values, [0.6, 0.7, 0.8, 0.9, 1.0]);
        assert_eq!(parse_axis("k=0.2:0.9:2").unwrap().values, [0.2, 0.9]);
        assert_eq!(parse_axis("x=2:3:1").unwrap().values, vec![2.0]);
        for bad in [
            "conveyor.depth",
            "=1:2:3",
            "k=1:2",
            "k=a:2:3",
            "k=1:2:0",
            "k=1:2:1000",
            "k=1:inf:2",
        ] {
            assert!(parse_axis(bad).is_err(), "{bad}");
        }
        assert!(is_axis("conveyor.depth=0.6:1.0:5"));
        assert!(!is_axis("conveyor.depth=0.9"));
        assert!(!is_axis("scenario.name=\"a:b:c\""));
    }
}
