//! The campaign report: one self-contained HTML file (inline SVG, CSS and JavaScript; no
//! network, no external file) that a workstation designer opens in a browser or sends to a
//! colleague. It holds the scenario and a drawing of its workstation, the suitability map
//! (hovering a cell shows its morphology, verdict, termination, costs, errors, the elite's
//! REBA and the ten parameters), the REBA map of the elites, the fail-rate and mean-f_suit
//! curves, the parameter maps and links to the recordings of the best behaviours.
//!
//! A campaign rewrites `report.html` in its run directory after every batch and at the
//! end; `wsm report RUN_DIR` writes it from any run directory.

pub mod motion;
mod svg;

use std::fmt::Write;
use std::path::{Path, PathBuf};

use crate::activity::series::TimeSeries;
use crate::outputs::{OutputError, write_atomic};
use crate::results::{CampaignResults, Status};
use crate::scenario::Scenario;

pub use svg::escape;
/// A line plot as inline SVG (as the report's curves), y over `y_range` when given.
pub use svg::line_plot as svg_line_plot;
/// The suitability map as inline SVG with its `<svg>` id (as in the report).
pub use svg::suitability_map as svg_suitability_map;

/// The report's file name in a run directory.
pub const REPORT: &str = "report.html";

/// How far the campaign behind a report got.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Evaluations done.
    pub evaluations: u64,
    /// The budget, when known.
    pub budget: Option<u64>,
    /// Whether the budget was spent.
    pub finished: bool,
}

/// The CSS of the report pages (the run report, comparisons and sweeps).
pub const STYLE: &str = r#"
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 72em; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
.summary { font-size: 1.05em; } .muted { color: #666; }
figure { display: inline-block; margin: 0.5em 1em 0.5em 0; vertical-align: top; }
figcaption { font-size: 0.85em; color: #555; text-align: center; }
svg text { font-size: 11px; fill: #333; } svg .title { font-size: 12px; font-weight: 600; }
.conveyor { fill: #c9c9c9; stroke: #777; } .panel { fill: #8c6d4f; stroke: #5a4430; }
.tool_holder { fill: #9fb6cd; stroke: #5f7890; } .stance { fill: #e8f3e8; stroke: #6a9f6a; stroke-dasharray: 4 2; }
.hole { fill: #d7301f; } .tool { fill: #1f5fd7; } .ground { stroke: #555; }
.cell { stroke: #fff; stroke-width: 1; cursor: pointer; } .cell:hover, .cell.selected { stroke: #000; stroke-width: 2; }
.frame { fill: none; stroke: #999; } .curve { fill: none; stroke: #1f5fd7; stroke-width: 2; } .point { fill: #1f5fd7; }
#details { display: inline-block; vertical-align: top; min-width: 22em; margin-left: 1em; }
#details table { border-collapse: collapse; } #details td { padding: 1px 8px; border-bottom: 1px solid #eee; }
.legend span { display: inline-block; width: 1em; height: 1em; vertical-align: middle; margin: 0 0.3em 0 1em; }
"#;

const SCRIPT: &str = r#"
(function () {
  var data = JSON.parse(document.getElementById('wsm-data').textContent);
  var details = document.getElementById('details');
  function fmt(v) {
    if (v === null || v === undefined || (typeof v === 'number' && !isFinite(v))) return '–';
    return typeof v === 'number' ? String(Math.round(v * 1e4) / 1e4) : String(v);
  }
  function show(cell) {
    var m = data.morphologies[Number(cell.getAttribute('data-index'))];
    var rows = [['stature [m]', m.height_m], ['BMI', m.bmi], ['verdict', m.status],
      ['termination', m.termination || 'none'], ['f_suit', m.f_suit], ['f_perf', m.f_perf],
      ['f_ergo', m.f_ergo], ['ε_p [m]', m.eps_p], ['ε_r [deg]', m.eps_r],
      ['arm/tool on belt [s]', m.belt_contact_time], ['REBA peak', m.reba_peak],
      ['REBA mean', m.reba_mean], ['found at evaluation', m.found_at],
      ['verdict final after evaluation', m.settled_at === undefined ? 'not yet' : m.settled_at]];
    data.parameter_names.forEach(function (n, i) { rows.push([n, m.parameters[i]]); });
    var table = document.createElement('table');
    rows.forEach(function (r) {
      var tr = table.insertRow(); tr.insertCell().textContent = r[0]; tr.insertCell().textContent = fmt(r[1]);
    });
    details.replaceChildren(table);
    document.querySelectorAll('.cell.selected').forEach(function (c) { c.classList.remove('selected'); });
    cell.classList.add('selected');
  }
  document.querySelectorAll('.cell').forEach(function (c) {
    c.addEventListener('mouseenter', function () { show(c); });
    c.addEventListener('click', function () { show(c); });
  });
})();
"#;

/// The morphology results as JSON for the page's script (non-finite numbers as `null`).
fn data_json(r: &CampaignResults) -> String {
    let v = serde_json::to_value(r).unwrap_or(serde_json::Value::Null);
    // `</` cannot close the script element inside a JSON string.
    v.to_string().replace("</", "<\\/")
}

/// The report's HTML for `results` of a campaign of `scenario`; `recordings` are file
/// names (relative to the report) of MCAP recordings to link, `series` the HTML of their
/// time-series figures.
pub fn report_html(
    results: &CampaignResults,
    scenario: &Scenario,
    progress: Progress,
    recordings: &[String],
    series: &str,
) -> String {
    report_html_with_motion(results, scenario, progress, recordings, series, "")
}

/// [`report_html`] with the viewer's section `motion` ([`motion::section_html`]) after
/// the maps.
pub fn report_html_with_motion(
    results: &CampaignResults,
    scenario: &Scenario,
    progress: Progress,
    recordings: &[String],
    series: &str,
    motion: &str,
) -> String {
    let mut h = String::new();
    header(&mut h, results, scenario, progress);
    map_sections(&mut h, results, scenario);
    h.push_str(motion);
    curve_sections(&mut h, results);
    recording_section(&mut h, recordings, series);
    let _ = writeln!(
        h,
        "<script type=\"application/json\" id=\"wsm-data\">{}</script><script>{SCRIPT}</script></body></html>",
        data_json(results)
    );
    h
}

/// Title, scenario and the summary line.
fn header(h: &mut String, results: &CampaignResults, scenario: &Scenario, progress: Progress) {
    let counts = |s: Status| {
        results
            .morphologies
            .iter()
            .filter(|m| m.status == s)
            .count()
    };
    let n = results.morphologies.len();
    let title = format!("wsm report: {}", results.scenario);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head><body>",
        svg::escape(&title)
    );
    let _ = write!(
        h,
        "<h1>{}</h1><p class=\"muted\">{}</p>",
        svg::escape(&scenario.scenario.name),
        svg::escape(&scenario.scenario.description)
    );
    let budget = progress
        .budget
        .map_or(String::new(), |b| format!(" of {b}"));
    let state = if progress.finished {
        "finished"
    } else {
        "running or stopped"
    };
    let _ = write!(
        h,
        "<p class=\"summary\" id=\"summary\"><b>{} of {n}</b> morphologies can do the job (suitable); {} inaccurate, {} terminated, {} not evaluated. Search: {}, {} evaluations{budget} ({state}).</p>",
        counts(Status::Suitable),
        counts(Status::Inaccurate),
        counts(Status::Terminated),
        counts(Status::NotEvaluated),
        svg::escape(&results.algorithm),
        progress.evaluations,
    );
    if let Some(w) = &results.workforce {
        let per_sex: Vec<String> = w
            .share
            .by_sex
            .iter()
            .map(|(sex, can, _)| {
                format!("{} {:.1} %", crate::results::sex_plural(*sex), 100.0 * can)
            })
            .collect();
        let _ = write!(
            h,
            "<p class=\"summary\" id=\"share\"><b>{:.1} % of the workforce</b> can do the job ({}) — {}. <span class=\"muted\">Resolution: {}. Source: {}</span></p>",
            100.0 * w.share.overall,
            per_sex.join(", "),
            svg::escape(&w.title),
            svg::escape(&w.resolution),
            svg::escape(&w.source),
        );
    }
}

/// The workstation views, the suitability map with its details panel, and the REBA map.
fn map_sections(h: &mut String, results: &CampaignResults, scenario: &Scenario) {
    let _ = write!(
        h,
        "<section id=\"workstation\"><h2>Workstation</h2>{}<p class=\"muted\">Belt grey, panel brown, holes red, tool blue on its holder (light blue); dashed green: where the feet midpoint may stand (Table I ranges).</p></section>",
        svg::workstation(scenario)
    );
    let _ = write!(
        h,
        "<section id=\"map\"><h2>Suitability map</h2><div class=\"legend\"><span style=\"background:#41ab5d\"></span>suitable (darker: more effort f_ergo)<span style=\"background:#ef3b2c\"></span>inaccurate (darker: farther from C_perf)<span style=\"background:#5f0c0c\"></span>terminated<span style=\"background:#afafaf\"></span>not evaluated</div>{}<div id=\"details\"><p class=\"muted\">Hover or click a cell for its numbers.</p></div><p class=\"muted\">A verdict is the best found with the evaluations spent, not a proof: a suitable cell is a behaviour that can be replayed; an inaccurate or terminated cell may still turn suitable with more search.</p></section>",
        svg::suitability_maps(results, "suitability-map")
    );
    let _ = write!(
        h,
        "<section id=\"reba\"><h2>REBA map</h2>{}{}<p class=\"muted\">The peak REBA score (Hignett &amp; McAtamney 2000; working arm, tool mass as load) over each morphology's best behaviour, sampled during its evaluation; coloured by action level. It scores the posture only: a cell may be low risk and still not do the job (see the suitability map).</p></section>",
        svg::reba_legend(),
        svg::reba_map(results, "reba-map")
    );
}

/// The convergence curves and the parameter maps.
fn curve_sections(h: &mut String, results: &CampaignResults) {
    let fail: Vec<(f64, f64)> = results
        .curve
        .iter()
        .map(|p| (p.evaluations as f64, p.fail_rate))
        .collect();
    let mean: Vec<(f64, f64)> = results
        .curve
        .iter()
        .map(|p| (p.evaluations as f64, p.mean_f_suit))
        .collect();
    let _ = write!(
        h,
        "<section id=\"curves\"><h2>Convergence</h2>{}{}</section>",
        svg::line_plot(
            "fail-rate",
            "fail rate (share of morphologies not suitable)",
            "evaluations",
            &fail,
            Some((0.0, 1.0))
        ),
        svg::line_plot(
            "mean-f-suit",
            "mean f_suit over evaluated morphologies",
            "evaluations",
            &mean,
            None
        )
    );
    let _ = write!(
        h,
        "<section id=\"parameters\"><h2>Parameter maps</h2><p class=\"muted\">The best behaviour's value of each optimised parameter, per morphology (same layout as the map; dark blue: bottom of its range, yellow: top).</p>{}</section>",
        svg::parameter_maps(results)
    );
}

/// The best behaviours' time series and the recording links.
fn recording_section(h: &mut String, recordings: &[String], series: &str) {
    let _ = write!(
        h,
        "<section id=\"recordings\"><h2>Best behaviours: time series and recordings</h2>{series}"
    );
    if recordings.is_empty() {
        let _ = write!(
            h,
            "<p class=\"muted\">No recording in this run directory (scenario key <code>campaign.record</code>).</p>"
        );
    } else {
        let _ = write!(h, "<ul>");
        for r in recordings {
            let _ = write!(h, "<li><a href=\"{0}\">{0}</a></li>", svg::escape(r));
        }
        let _ = write!(
            h,
            "</ul><p class=\"muted\">MCAP files of the best behaviours: open one in Foxglove (app.foxglove.dev or the desktop app: Open local file), add a 3D panel with display frame <code>world</code>, and plot panels for the joint and cost series.</p>"
        );
    }
    h.push_str("</section>");
}

/// Columns of a best behaviour's series CSV ([`write_series_csv`]).
pub const SERIES_COLUMNS: [&str; 7] = [
    "t",
    "back_flexion_deg",
    "com_margin_m",
    "lumbar_flexion_torque_ratio",
    "tracking_error_m",
    "belt_force_n",
    "reba",
];

/// The series CSV next to recording `stem.mcap`: `stem_series.csv`.
pub fn series_file(stem: &str) -> String {
    format!("{stem}_series.csv")
}

/// Writes the time series the report draws (back flexion, CoM margin, lumbar flexion
/// torque / capacity, tracking error, belt force, and the REBA score of each sample
/// ([`crate::reba`]) with the tool's mass as load; [`SERIES_COLUMNS`]), atomically.
pub fn write_series_csv(ts: &TimeSeries, tool_mass: f64, path: &Path) -> Result<(), OutputError> {
    let task = crate::reba::tool_task(tool_mass);
    let reba = crate::reba::reba_series(ts.postures(), &task);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(SERIES_COLUMNS)?;
    for k in 0..ts.t.len() {
        let at = |v: &[f64]| v.get(k).copied().unwrap_or(f64::NAN).to_string();
        w.write_record([
            ts.t[k].to_string(),
            at(&ts.back_flexion),
            at(&ts.com_margin),
            ts.lumbar.get(k).map_or(f64::NAN, |l| l[0]).to_string(),
            at(&ts.tracking_error),
            at(&ts.belt_force),
            reba.get(k).map_or("NaN".to_string(), |r| r.to_string()),
        ])?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Invalid(e.to_string()))?;
    write_atomic(path, &bytes)
}

/// Reads a series CSV back: one column per [`SERIES_COLUMNS`] entry.
fn read_series_csv(path: &Path) -> Option<Vec<Vec<f64>>> {
    let mut r = csv::Reader::from_path(path).ok()?;
    let mut cols = vec![Vec::new(); SERIES_COLUMNS.len()];
    for rec in r.records() {
        let rec = rec.ok()?;
        for (c, v) in cols.iter_mut().zip(rec.iter()) {
            c.push(v.parse().unwrap_or(f64::NAN));
        }
    }
    Some(cols)
}

/// The time-series figures of the best behaviours recorded in `dir` (one row of plots
/// per recording that has its series CSV).
fn series_section(dir: &Path, recordings: &[String]) -> String {
    let mut h = String::new();
    for r in recordings {
        let name = Path::new(r)
            .file_name()
            .map_or(r.clone(), |n| n.to_string_lossy().to_string());
        let stem = name.trim_end_matches(".mcap");
        let Some(cols) = read_series_csv(&dir.join(series_file(stem))) else {
            continue;
        };
        let pts = |c: usize| -> Vec<(f64, f64)> {
            cols[0]
                .iter()
                .copied()
                .zip(cols[c].iter().copied())
                .collect()
        };
        let reba: Vec<u8> = cols[6]
            .iter()
            .filter(|v| v.is_finite())
            .map(|&v| v as u8)
            .collect();
        let (peak, mean) = crate::reba::peak_and_mean(&cols[0], &reba);
        let _ = write!(
            h,
            "<div class=\"series\" data-recording=\"{0}\"><h3>{0}</h3><p class=\"reba\">REBA (Hignett &amp; McAtamney 2000, working arm, tool mass as load): peak {5}, time-weighted mean {6:.2}</p>{1}{2}{3}{4}</div>",
            svg::escape(stem),
            svg::line_plot(
                &format!("{stem}-back-flexion"),
                "back flexion [deg]",
                "t [s]",
                &pts(1),
                None
            ),
            svg::line_plot(
                &format!("{stem}-com-margin"),
                "CoM margin to the front of the support [m]",
                "t [s]",
                &pts(2),
                None
            ),
            svg::line_plot(
                &format!("{stem}-lumbar"),
                "lumbar flexion torque / capacity",
                "t [s]",
                &pts(3),
                None
            ),
            svg::line_plot(
                &format!("{stem}-reba"),
                "REBA score",
                "t [s]",
                &pts(6),
                Some((1.0, 15.0))
            ),
            peak,
            mean,
        );
    }
    h
}

/// The MCAP files of `dir`, by name.
fn recordings(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().to_string())
                .filter(|n| n.ends_with(".mcap"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Writes the report of `results` (a campaign of `scenario` writing into `dir`) to
/// `dir/report.html`, atomically.
pub fn write_run_report(
    results: &CampaignResults,
    scenario: &Scenario,
    progress: Progress,
    dir: &Path,
) -> Result<PathBuf, OutputError> {
    let path = dir.join(REPORT);
    let rec = recordings(dir);
    // Why each unsuitable cell is not suitable, from the run's static map, before the
    // viewer.
    let statics = crate::campaign::read_statics(dir);
    let why = crate::labels::section_html(
        results,
        statics.as_ref(),
        progress.finished,
        scenario.thresholds.eps_p,
        scenario.thresholds.eps_r_deg,
    );
    let html = report_html_with_motion(
        results,
        scenario,
        progress,
        &rec,
        &series_section(dir, &rec),
        &format!("{why}{}", run_motion_section(dir, results, scenario)),
    );
    write_atomic(&path, html.as_bytes())?;
    Ok(path)
}

/// Writes the report of run directory `dir`, given what it holds (its archive `results`,
/// its `scenario` and how far its campaign got: `crate::campaign::write_report` reads
/// them), to `out` (default `dir/report.html`); recordings are linked relative to `out`.
pub fn write_report_of(
    results: &CampaignResults,
    scenario: &Scenario,
    progress: Progress,
    dir: &Path,
    out: Option<&Path>,
) -> Result<PathBuf, OutputError> {
    let out = out.map_or_else(|| dir.join(REPORT), Path::to_path_buf);
    let base = out.parent().unwrap_or(Path::new("."));
    let rec = recordings(dir);
    let links: Vec<String> = rec.iter().map(|n| relative(&dir.join(n), base)).collect();
    let series = series_section(dir, &rec);
    let motion = run_motion_section(dir, results, scenario);
    let html = report_html_with_motion(results, scenario, progress, &links, &series, &motion);
    write_atomic(&out, html.as_bytes())?;
    Ok(out)
}

/// The viewer's section of run directory `dir`.
fn run_motion_section(dir: &Path, results: &CampaignResults, scenario: &Scenario) -> String {
    match motion::run_viewer_json(dir, results, scenario) {
        Ok(json) => motion::section_html(&[(String::new(), Some(json))], ""),
        Err(note) => motion::section_html(&[], &note),
    }
}

/// The viewer's section of a comparison: the same cell of both runs side by side, in step.
fn comparison_motion_section(runs: [&ComparedRun<'_>; 2]) -> String {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for (run, tag) in runs.into_iter().zip(["A", "B"]) {
        let json = match run.scenario {
            Ok(s) => motion::run_viewer_json(run.dir, run.results, s),
            Err(e) => Err(e.to_string()),
        };
        if let Err(e) = &json {
            notes.push(format!("{tag}: {e}"));
        }
        out.push((format!("{tag}: {}", run.dir.display()), json.ok()));
    }
    motion::section_html(&out, &notes.join(" "))
}

/// `path` relative to `base` when it lies below it, else as given.
fn relative(path: &Path, base: &Path) -> String {
    let (p, b) = (
        std::fs::canonicalize(path).unwrap_or(path.to_path_buf()),
        std::fs::canonicalize(base).unwrap_or(base.to_path_buf()),
    );
    p.strip_prefix(&b)
        .map(|r| r.to_string_lossy().to_string())
        .unwrap_or_else(|_| path.to_string_lossy().to_string())
}

/// One side of a comparison ([`write_comparison_of`]): a run directory and what it holds.
#[derive(Debug, Clone, Copy)]
pub struct ComparedRun<'a> {
    /// The run directory.
    pub dir: &'a Path,
    /// Its archive.
    pub results: &'a CampaignResults,
    /// Its scenario, or why it could not be read (said under the motion viewer).
    pub scenario: Result<&'a Scenario, &'a str>,
}

/// The comparison of two run directories on the same grid as one self-contained HTML page
/// (`wsm report RUN_A RUN_B`): the text summary of `wsm compare`, both maps side by side
/// (hovering a cell shows both verdicts), the morphologies whose verdict differs, and both
/// fail-rate curves, from what runs `a` and `b` hold
/// (`crate::campaign::write_comparison_report` reads them). Written to `out`.
pub fn write_comparison_of(
    a: &ComparedRun<'_>,
    b: &ComparedRun<'_>,
    out: &Path,
) -> Result<PathBuf, OutputError> {
    let motion = comparison_motion_section([a, b]);
    let (ra, rb) = (a.results, b.results);
    let (a, b) = (a.dir, b.dir);
    let summary = crate::outputs::compare_summary(ra, rb)?;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>wsm comparison</title><style>{STYLE}</style></head><body><h1>Comparison</h1><pre id=\"summary\">{}</pre>",
        svg::escape(&summary)
    );
    for (tag, dir, r) in [("A", a, ra), ("B", b, rb)] {
        let _ = write!(
            h,
            "<figure><figcaption>{tag}: {} · {} ({})</figcaption>{}</figure>",
            svg::escape(&r.scenario),
            svg::escape(&r.algorithm),
            svg::escape(&dir.display().to_string()),
            svg::suitability_map(r, &format!("map-{tag}"))
        );
    }
    h.push_str(&motion);
    let _ = write!(
        h,
        "<h2>Morphologies whose verdict differs</h2><table id=\"differences\"><tr><th>stature [m]</th><th>BMI</th><th>A</th><th>B</th><th>f_suit A</th><th>f_suit B</th></tr>"
    );
    for (x, y) in ra.morphologies.iter().zip(&rb.morphologies) {
        if x.status != y.status {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                svg::num(x.height_m),
                svg::num(x.bmi),
                x.status.as_str(),
                y.status.as_str(),
                svg::num(x.f_suit),
                svg::num(y.f_suit)
            );
        }
    }
    h.push_str("</table><h2>Fail rate</h2>");
    for (tag, r) in [("A", ra), ("B", rb)] {
        let pts: Vec<(f64, f64)> = r
            .curve
            .iter()
            .map(|p| (p.evaluations as f64, p.fail_rate))
            .collect();
        h.push_str(&svg::line_plot(
            &format!("fail-rate-{tag}"),
            &format!("{tag}: fail rate"),
            "evaluations",
            &pts,
            Some((0.0, 1.0)),
        ));
    }
    h.push_str("</body></html>\n");
    write_atomic(out, h.as_bytes())?;
    Ok(out.to_path_buf())
}
