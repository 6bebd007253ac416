//! Reference verdicts: for a panel of morphologies, the best behaviour an intensive
//! search found for each one alone, and what it says (suitable, inaccurate, terminated).
//!
//! A reference verdict is *the best found with N evaluations on that morphology* (the
//! `evaluations` column), not a proof: "terminated" or "inaccurate" means no behaviour that
//! meets C_perf was found, "suitable" that one was (and then it is a fact: its recorded
//! behaviour can be replayed). A campaign whose map disagrees with a "suitable" reference
//! verdict has not converged there; a campaign that finds a behaviour a reference missed
//! makes that reference obsolete (regenerate it with `--init-from` that campaign).
//!
//! `wsm reference SCENARIO --out FILE` runs the search ([`mtme::CmaRestarts`]: per
//! morphology, the scenario's seeds, a Latin hypercube of starts, CMA-ES runs from the best
//! starts and IPOP restarts) as a resumable campaign over the panel and writes one CSV row
//! per morphology ([`write_reference_csv`]), with the exact genome so that the behaviour can
//! be replayed bit for bit ([`replay`]).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::activity::evaluate::{EvalOptions, evaluate, params_from_genome};
use crate::outputs::{OutputError, write_atomic};
use crate::results::{CampaignResults, EvaluationRecord, Status};
use crate::scenario::Scenario;

/// The panel of the search issue: heights {1.50, 1.725, 1.95} m × BMI {16, 25, 34}.
pub const PANEL_HEIGHTS: [f64; 3] = [1.50, 1.725, 1.95];
/// BMIs of the default panel.
pub const PANEL_BMIS: [f64; 3] = [16.0, 25.0, 34.0];

/// One morphology's reference verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceRow {
    /// Stature [m].
    pub height_m: f64,
    /// BMI [kg/m²].
    pub bmi: f64,
    /// The verdict of the best behaviour found.
    pub verdict: Status,
    /// Its f_suit.
    pub f_suit: f64,
    /// What its evaluation measured.
    #[serde(flatten)]
    pub record: EvaluationRecord,
    /// Evaluations the search spent on this morphology.
    pub evaluations: u64,
    /// The behaviour in physical units (Table I names, in order).
    pub parameters: Vec<f64>,
    /// The behaviour as the normalised genome that was evaluated (replays exactly).
    pub genome: Vec<f64>,
}

/// The column names of a reference CSV: `height_m, bmi, verdict, f_suit`, the record
/// ([`EvaluationRecord::COLUMNS`]), `evaluations`, the parameters (Table I names), then
/// `genome_0`…
pub fn columns() -> Vec<String> {
    let mut c: Vec<String> = ["height_m", "bmi", "verdict", "f_suit"]
        .iter()
        .chain(EvaluationRecord::COLUMNS)
        .chain(&["evaluations"])
        .map(|s| s.to_string())
        .collect();
    c.extend(wbc::OPTIMISED_NAMES.iter().map(|n| n.to_string()));
    c.extend((0..wbc::OPTIMISED_NAMES.len()).map(|i| format!("genome_{i}")));
    c
}

/// The rows of a finished reference campaign: its archive (`results`), the genomes of its
/// elites and the evaluations spent per morphology.
pub fn reference_rows(
    results: &CampaignResults,
    genomes: &[Option<Vec<f64>>],
    evaluations: &[u64],
) -> Vec<ReferenceRow> {
    results
        .morphologies
        .iter()
        .zip(genomes)
        .zip(evaluations)
        .filter_map(|((m, g), &n)| {
            Some(ReferenceRow {
                height_m: m.height_m,
                bmi: m.bmi,
                verdict: m.status,
                f_suit: m.f_suit,
                record: m.record.clone(),
                evaluations: n,
                parameters: m.parameters.clone(),
                genome: g.clone()?,
            })
        })
        .collect()
}

/// Writes reference rows as CSV (floats in shortest round-trip form, empty cells where
/// not measured), atomically.
pub fn write_reference_csv(rows: &[ReferenceRow], path: &Path) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns())?;
    for r in rows {
        let mut cells: Vec<String> = [r.height_m, r.bmi].iter().map(f64::to_string).collect();
        cells.push(r.verdict.as_str().to_string());
        cells.push(r.f_suit.to_string());
        cells.extend(r.record.cells());
        cells.push(r.evaluations.to_string());
        cells.extend(r.parameters.iter().chain(&r.genome).map(f64::to_string));
        w.write_record(&cells)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Csv(csv::Error::from(e.into_error())))?;
    write_atomic(path, &bytes)
}

/// Reads a reference CSV written by [`write_reference_csv`], by column name: a file of an
/// older binary (measures it did not have, `NaN` for not measured) reads too. A bare name
/// (`scenario_b` or `scenario_b.csv`) that is no file on disk is a shipped scenario's
/// ([`crate::assets`]).
pub fn read_reference_csv(path: &Path) -> Result<Vec<ReferenceRow>, OutputError> {
    let (text, _) = crate::assets::open(path, crate::assets::Kind::Reference)
        .map_err(|e| OutputError::io(path, e))?;
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
    let index = |name: &str| header.iter().position(|c| c == name);
    let required: Vec<String> = columns()
        .into_iter()
        .filter(|c| !EvaluationRecord::COLUMNS.contains(&c.as_str()))
        .collect();
    let known = |c: &String| columns().contains(c);
    let at: Option<Vec<usize>> = required.iter().map(|c| index(c)).collect();
    let (Some(at), true) = (at, header.iter().all(known)) else {
        return Err(OutputError::Invalid(format!(
            "{}: not a reference file (header `{}`)",
            path.display(),
            header.join(",")
        )));
    };
    let n = wbc::OPTIMISED_NAMES.len();
    let mut rows = Vec::new();
    for record in reader.records() {
        let r = record?;
        let line = r.position().map_or(0, |p| p.line());
        let bad = |k: usize| {
            OutputError::Invalid(format!(
                "{}:{line}: `{}` is not a valid {}",
                path.display(),
                r.get(k).unwrap_or(""),
                header.get(k).map_or("", String::as_str)
            ))
        };
        let cell = |k: usize| r.get(k).unwrap_or("");
        // `at` follows `required`: height_m, bmi, verdict, f_suit, evaluations, then the
        // parameters and the genome.
        let num = |i: usize| cell(at[i]).parse::<f64>().map_err(|_| bad(at[i]));
        let verdict: Status =
            serde_json::from_value(serde_json::Value::String(cell(at[2]).to_string()))
                .map_err(|_| bad(at[2]))?;
        let measures = EvaluationRecord::from_cells(|c| index(c).map(cell))
            .map_err(|c| bad(index(c).unwrap_or(usize::MAX)))?;
        rows.push(ReferenceRow {
            height_m: num(0)?,
            bmi: num(1)?,
            verdict,
            f_suit: num(3)?,
            record: measures,
            evaluations: cell(at[4]).parse().map_err(|_| bad(at[4]))?,
            parameters: (5..5 + n).map(num).collect::<Result<_, _>>()?,
            genome: (5 + n..5 + 2 * n).map(num).collect::<Result<_, _>>()?,
        });
    }
    Ok(rows)
}

/// What a replay of a reference behaviour gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// The verdict now.
    pub verdict: Status,
    /// f_suit now.
    pub f_suit: f64,
}

/// Re-evaluates the behaviour of `row` on its morphology (the scenario's sex), to its
/// end as the reference search did (no early stop of an inaccurate behaviour).
pub fn replay(scenario: &Scenario, row: &ReferenceRow) -> Result<Replay, String> {
    let now = rescore(scenario, row)?;
    Ok(Replay {
        verdict: now.verdict,
        f_suit: now.f_suit,
    })
}

/// The row as a [`replay`] of its behaviour gives it now: verdict, costs and termination
/// of the re-evaluation, the behaviour and the evaluation count kept. For reference files
/// made before a change of the model or of the activity: their behaviours stay
/// candidates, their old costs do not.
pub fn rescore(scenario: &Scenario, row: &ReferenceRow) -> Result<ReferenceRow, String> {
    let morph = dhm::Morphology::new(row.height_m, row.bmi, scenario.population.first_sex())
        .map_err(|e| e.to_string())?;
    let mut scenario = scenario.clone();
    scenario.simulation.stop_when_infeasible = false;
    let params = params_from_genome(&scenario, &row.genome);
    let o = evaluate(&scenario, &morph, &params, EvalOptions::default())?;
    Ok(ReferenceRow {
        verdict: Status::of(
            o.costs.c_perf && o.ended.is_none(),
            o.ended.is_some(),
            false,
        ),
        f_suit: o.costs.f_suit,
        record: EvaluationRecord::of_outcome(&o),
        parameters: scenario.search.to_physical(&row.genome).to_vec(),
        ..row.clone()
    })
}

/// The reference rows of run directory `dir` as its checkpoint stands (elites, their
/// genomes, and the evaluations spent per morphology according to `evaluations.csv` up to
/// the checkpoint), its scenario, and a line saying how far it got.
pub fn rows_of_run(dir: &Path) -> Result<(Vec<ReferenceRow>, Scenario, String), String> {
    let campaign = crate::campaign::load(dir)?;
    let state = &campaign.state;
    let evals = crate::outputs::read_evaluations_csv(&dir.join(crate::campaign::EVALUATIONS))
        .map_err(|e| e.to_string())?;
    let results = crate::campaign::results(&campaign);
    let mut per_task = vec![0u64; results.morphologies.len()];
    // Rows past the checkpoint belong to evaluations a resume would redo.
    for e in evals.iter().filter(|e| e.evaluation <= state.evaluations) {
        if let Some(c) = per_task.get_mut(e.task) {
            *c += 1;
        }
    }
    let genomes: Vec<Option<Vec<f64>>> = mtme::Optimizer::archive(&state.optimizer)
        .elites()
        .iter()
        .map(|e| e.as_ref().map(|e| e.genome.clone()))
        .collect();
    let rows = reference_rows(&results, &genomes, &per_task);
    let line = format!(
        "{}: {} of {} evaluations, {}",
        dir.display(),
        state.evaluations,
        state.budget,
        if state.finished {
            "finished"
        } else {
            "not finished"
        }
    );
    Ok((rows, campaign.evaluator.scenario().clone(), line))
}

/// Whether two scenarios evaluate a behaviour the same way: equal but for the population,
/// the campaign settings, the seeds and early stop.
fn same_activity(a: &Scenario, b: &Scenario) -> bool {
    let mut b = b.clone();
    b.population = a.population.clone();
    b.campaign = a.campaign.clone();
    b.search.seeds = a.search.seeds.clone();
    b.simulation.stop_when_infeasible = a.simulation.stop_when_infeasible;
    *a == b
}

/// The reference rows of several run directories of the same activity, starting from the
/// rows of existing reference files (`files`, read with [`read_reference_csv`]): per
/// morphology, the best behaviour any of them found, with the evaluations summed over
/// them. Every row of a file is first re-evaluated on the runs' activity ([`rescore`]): a
/// file written before a change of the model keeps its behaviours as candidates, never its
/// old costs, and a file of another activity cannot pass its costs off as this one's. A
/// row from a run that stopped hopeless evaluations early (`simulation.stop_when_infeasible`)
/// is taken only when suitable: its f_suit is then exact, while an early-stopped
/// inaccurate one would not replay to the end. Returns the rows (by height, then BMI) and
/// one line per file and per run ([`rows_of_run`]).
pub fn merge_sources(
    files: &[std::path::PathBuf],
    dirs: &[std::path::PathBuf],
) -> Result<(Vec<ReferenceRow>, Vec<String>), String> {
    use rayon::prelude::*;
    let mut runs = Vec::new();
    let mut first: Option<Scenario> = None;
    for dir in dirs {
        let (rows, scenario, line) = rows_of_run(dir)?;
        match &first {
            None => first = Some(scenario.clone()),
            Some(f) if !same_activity(f, &scenario) => {
                return Err(format!(
                    "{}: its scenario differs from {}'s beyond the population and the campaign",
                    dir.display(),
                    dirs[0].display()
                ));
            }
            Some(_) => {}
        }
        runs.push((rows, scenario.simulation.stop_when_infeasible, line));
    }
    let mut merged: Vec<ReferenceRow> = Vec::new();
    let mut lines = Vec::new();
    for file in files {
        let Some(scenario) = &first else {
            return Err("a reference file is merged into runs: give at least one run".into());
        };
        let rows = read_reference_csv(file).map_err(|e| e.to_string())?;
        let rows = rows
            .par_iter()
            .map(|r| rescore(scenario, r))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("{}: {e}", file.display()))?;
        lines.push(format!(
            "{}: {} reference rows, re-evaluated",
            file.display(),
            rows.len()
        ));
        merge_rows(&mut merged, rows, false);
    }
    for (rows, early_stop, line) in runs {
        lines.push(line);
        merge_rows(&mut merged, rows, early_stop);
    }
    merged.sort_by(|a, b| {
        a.height_m
            .total_cmp(&b.height_m)
            .then(a.bmi.total_cmp(&b.bmi))
    });
    Ok((merged, lines))
}

/// Folds `rows` into `merged`: per morphology, the lower f_suit wins and the evaluations
/// add up. With `early_stop` (rows of a run that stopped hopeless evaluations early), only
/// suitable rows may win or start a morphology.
fn merge_rows(merged: &mut Vec<ReferenceRow>, rows: Vec<ReferenceRow>, early_stop: bool) {
    for r in rows {
        let usable = !early_stop || r.verdict == Status::Suitable;
        let same = |m: &ReferenceRow| {
            (m.height_m - r.height_m).abs() < 1e-9 && (m.bmi - r.bmi).abs() < 1e-9
        };
        match merged.iter_mut().find(|m| same(m)) {
            Some(m) => {
                let spent = m.evaluations + r.evaluations;
                if usable && r.f_suit < m.f_suit {
                    *m = r;
                }
                m.evaluations = spent;
            }
            None if usable => merged.push(r),
            None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(height_m: f64, verdict: Status, f_suit: f64, evaluations: u64) -> ReferenceRow {
        let n = wbc::OPTIMISED_NAMES.len();
        ReferenceRow {
            height_m,
            bmi: 25.0,
            verdict,
            f_suit,
            record: EvaluationRecord {
                f_perf: Some(0.0),
                f_ergo: Some(f_suit),
                eps_p: Some(0.01),
                eps_r: Some(0.5),
                ..EvaluationRecord::default()
            },
            evaluations,
            parameters: vec![1.0; n],
            genome: vec![f_suit.fract(); n],
        }
    }

    #[test]
    fn merging_reference_rows_keeps_the_best_row_and_sums_the_evaluations() {
        let dir = std::env::temp_dir().join(format!("wsm-ref-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (old, new) = (dir.join("old.csv"), dir.join("new.csv"));
        let inaccurate = row(1.725, Status::Inaccurate, 1000.5, 300);
        let found = row(1.725, Status::Suitable, 0.096, 400);
        write_reference_csv(&[row(1.5, Status::Suitable, 0.1, 250), inaccurate], &old).unwrap();
        write_reference_csv(&[found.clone(), row(1.5, Status::Suitable, 0.2, 400)], &new).unwrap();
        let mut merged = Vec::new();
        for file in [&old, &new] {
            merge_rows(&mut merged, read_reference_csv(file).unwrap(), false);
        }
        assert_eq!(merged.len(), 2);
        // 1.50 m: the old row is better and stays; 1.725 m: the new suitable row wins.
        assert_eq!((merged[0].f_suit, merged[0].evaluations), (0.1, 650));
        assert_eq!(merged[1].verdict, Status::Suitable);
        assert_eq!(merged[1].genome, found.genome);
        assert_eq!(merged[1].evaluations, 700);
        // Rows of an early-stopped run only count when suitable.
        let mut m = vec![row(1.5, Status::Inaccurate, 1000.3, 10)];
        merge_rows(&mut m, vec![row(1.5, Status::Inaccurate, 1000.1, 5)], true);
        assert_eq!((m[0].f_suit, m[0].evaluations), (1000.3, 15));
        // A reference file alone has no activity to re-evaluate its rows on.
        assert!(merge_sources(&[old], &[]).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
