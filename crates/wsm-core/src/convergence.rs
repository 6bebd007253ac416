//! Convergence of campaigns, read back from their run directories: the fail rate and
//! mean f_suit of the map against evaluations for several runs (algorithms × seeds), and
//! how many morphologies of a reference panel the map gets right
//! ([`crate::reference`]).
//!
//! Everything is recomputed from `evaluations.csv`, so a running campaign can be read too,
//! and any evaluation count can be asked for, not only the batch boundaries. The elite of
//! a morphology after `n` evaluations is its lowest f_suit among the first `n`; its verdict
//! is "can do the job" (M_p+) when one of them met C_perf.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::campaign::{EVALUATIONS, RESOLVED_SCENARIO};
use crate::error::Error;
use crate::outputs::{self, EvaluationRow, OutputError};
use crate::reference::ReferenceRow;
use crate::results::{CurvePoint, Status};
use crate::scenario::Scenario;

/// One run directory, read back.
#[derive(Debug, Clone)]
pub struct RunCurve {
    /// The run directory.
    pub dir: PathBuf,
    /// Its label: the given one, else the algorithm of its resolved scenario.
    pub label: String,
    /// Its morphologies (height, BMI), in task order.
    pub morphologies: Vec<(f64, f64)>,
    /// Its evaluations, in order.
    pub evaluations: Vec<EvaluationRow>,
}

/// The map of a run after some number of evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    /// Evaluations so far.
    pub evaluations: u64,
    /// Fraction of morphologies not (yet) in M_p+.
    pub fail_rate: f64,
    /// Mean elite f_suit over the morphologies evaluated so far.
    pub mean_f_suit: f64,
    /// Reference morphologies whose verdict (M_p+ or not) the map gets right, when a
    /// reference is given.
    pub agree: Option<usize>,
}

impl RunCurve {
    /// Reads `dir` (its resolved scenario and evaluation log); `label` overrides the
    /// algorithm name.
    pub fn read(dir: &Path, label: Option<&str>) -> Result<RunCurve, Error> {
        let scenario = Scenario::from_resolved_file(&dir.join(RESOLVED_SCENARIO))
            .map_err(|e| Error::from(e).context(&dir.display().to_string()))?;
        let path = dir.join(EVALUATIONS);
        let evaluations = outputs::read_evaluations_csv(&path)?;
        // The checkpoint (when there is one) fits the scenario: same grid, same genome.
        crate::campaign::read_run_dir(dir)?;
        let n = scenario.morphologies().len();
        if evaluations.is_empty() {
            return Err(Error::RunDirectory(format!(
                "{}: no evaluation yet, so no curve to plot; give runs that have evaluated",
                path.display()
            )));
        }
        if let Some(e) = evaluations.iter().find(|e| e.task >= n) {
            return Err(Error::RunDirectory(format!(
                "{}: evaluation {} is of task {}, while the run's scenario has {n} morphologies",
                path.display(),
                e.evaluation,
                e.task
            )));
        }
        Ok(RunCurve {
            dir: dir.to_path_buf(),
            label: label.map_or_else(|| scenario.campaign.algorithm.clone(), str::to_string),
            morphologies: scenario
                .morphologies()
                .iter()
                .map(|m| (m.height_m, m.bmi))
                .collect(),
            evaluations,
        })
    }

    /// The task of each reference row in this run's grid (`None`: not in the grid).
    fn reference_tasks(&self, reference: &[ReferenceRow]) -> Vec<Option<usize>> {
        reference
            .iter()
            .map(|r| {
                self.morphologies
                    .iter()
                    .position(|&(h, b)| (h - r.height_m).abs() < 1e-9 && (b - r.bmi).abs() < 1e-9)
            })
            .collect()
    }

    /// The map after each of `at` evaluations (sorted ascending; counts past the end of
    /// the log give the final map).
    pub fn maps(&self, at: &[u64], reference: Option<&[ReferenceRow]>) -> Vec<MapPoint> {
        let n = self.morphologies.len();
        let mut best = vec![f64::INFINITY; n];
        let mut can = vec![false; n];
        let ref_tasks = reference.map(|r| self.reference_tasks(r));
        let mut rows = self.evaluations.iter().peekable();
        let mut out = Vec::with_capacity(at.len());
        for &k in at {
            while let Some(r) = rows.next_if(|r| r.evaluation <= k) {
                if let Some(b) = best.get_mut(r.task) {
                    *b = b.min(r.f_suit);
                    can[r.task] |= r.status == Status::Suitable;
                }
            }
            let filled: Vec<f64> = best.iter().copied().filter(|b| b.is_finite()).collect();
            let agree = reference.zip(ref_tasks.as_ref()).map(|(refs, tasks)| {
                refs.iter()
                    .zip(tasks)
                    .filter(|(r, t)| t.is_some_and(|t| can[t] == (r.verdict == Status::Suitable)))
                    .count()
            });
            out.push(MapPoint {
                evaluations: k.min(self.evaluations.last().map_or(0, |r| r.evaluation)),
                fail_rate: can.iter().filter(|c| !**c).count() as f64 / n.max(1) as f64,
                mean_f_suit: mtme::archive::mean(&filled).unwrap_or(f64::NAN),
                agree,
            });
        }
        out
    }

    /// The evaluation count after which the map agrees with every reference morphology of
    /// its grid and keeps agreeing to the end of the log; `None` if it never does (or no
    /// reference morphology is in its grid).
    pub fn converged_at(&self, reference: &[ReferenceRow]) -> Option<u64> {
        let tasks = self.reference_tasks(reference);
        let inside = tasks.iter().filter(|t| t.is_some()).count();
        if inside == 0 {
            return None;
        }
        // Suitability only ever switches on; the map agrees from the evaluation that
        // switches on the last reference-suitable morphology, if no reference-unsuitable
        // morphology is ever switched on.
        let mut first_suitable: BTreeMap<usize, u64> = BTreeMap::new();
        for r in &self.evaluations {
            if r.status == Status::Suitable {
                first_suitable.entry(r.task).or_insert(r.evaluation);
            }
        }
        let mut at = 0;
        for (r, t) in reference.iter().zip(&tasks) {
            let Some(t) = t else { continue };
            match (r.verdict == Status::Suitable, first_suitable.get(t)) {
                (true, Some(&k)) => at = at.max(k),
                (true, None) => return None,
                (false, Some(_)) => return None,
                (false, None) => {}
            }
        }
        Some(at)
    }

    /// The run's curve at every 100 evaluations and at its end (for the plot).
    pub fn curve(&self) -> Vec<CurvePoint> {
        let last = self.evaluations.last().map_or(0, |r| r.evaluation);
        let mut at: Vec<u64> = (1..=last / 100).map(|k| 100 * k).collect();
        if at.last() != Some(&last) && last > 0 {
            at.push(last);
        }
        self.maps(&at, None)
            .into_iter()
            .map(|m| CurvePoint {
                evaluations: m.evaluations,
                fail_rate: m.fail_rate,
                mean_f_suit: m.mean_f_suit,
            })
            .collect()
    }
}

/// Groups runs by label, in the order labels first appear.
pub fn by_label(runs: &[RunCurve]) -> Vec<(String, Vec<&RunCurve>)> {
    let mut groups: Vec<(String, Vec<&RunCurve>)> = Vec::new();
    for r in runs {
        match groups.iter_mut().find(|(l, _)| *l == r.label) {
            Some((_, g)) => g.push(r),
            None => groups.push((r.label.clone(), vec![r])),
        }
    }
    groups
}

/// Writes the fail-rate and mean-f_suit plot of `runs` (median and min–max band per
/// label).
pub fn plot(runs: &[RunCurve], png: &Path) -> Result<(), OutputError> {
    let curves: Vec<(String, Vec<Vec<CurvePoint>>)> = by_label(runs)
        .into_iter()
        .map(|(label, g)| (label, g.iter().map(|r| r.curve()).collect()))
        .collect();
    outputs::fail_rate_plot(&curves, png)
}

/// One CSV row per run and evaluation count: `label, run, evaluations, fail_rate,
/// mean_f_suit, agree, reference_in_grid`.
pub fn write_table(
    runs: &[RunCurve],
    at: &[u64],
    reference: Option<&[ReferenceRow]>,
    path: &Path,
) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "label",
        "run",
        "evaluations",
        "fail_rate",
        "mean_f_suit",
        "agree",
        "reference_in_grid",
    ])?;
    for r in runs {
        let inside = reference.map_or(0, |refs| {
            r.reference_tasks(refs)
                .iter()
                .filter(|t| t.is_some())
                .count()
        });
        for m in r.maps(at, reference) {
            w.write_record([
                r.label.clone(),
                r.dir.display().to_string(),
                m.evaluations.to_string(),
                m.fail_rate.to_string(),
                m.mean_f_suit.to_string(),
                m.agree.map(|a| a.to_string()).unwrap_or_default(),
                inside.to_string(),
            ])?;
        }
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Csv(csv::Error::from(e.into_error())))?;
    outputs::write_atomic(path, &bytes)
}
