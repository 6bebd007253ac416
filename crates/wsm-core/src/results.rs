//! Campaign results in the form every output (CSV, JSON, plots, Python) reads.

use serde::{Deserialize, Serialize};

/// Outcome class of a morphology's best behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Meets C_perf (in M_p+): coloured by f_ergo.
    Suitable,
    /// Completes the activity without meeting C_perf (in M_p−): coloured by f_perf.
    Inaccurate,
    /// Every behaviour tried ended early (in M_p−).
    Terminated,
    /// No evaluation of this morphology yet.
    NotEvaluated,
}

impl Status {
    /// The class of an evaluation: `Suitable` when it meets C_perf, `Inaccurate` when it
    /// completed without, `Terminated` when it ended early or failed.
    pub fn of(feasible: bool, terminated: bool, failed: bool) -> Status {
        if feasible {
            Status::Suitable
        } else if !terminated && !failed {
            Status::Inaccurate
        } else {
            Status::Terminated
        }
    }

    /// Snake-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Suitable => "suitable",
            Status::Inaccurate => "inaccurate",
            Status::Terminated => "terminated",
            Status::NotEvaluated => "not_evaluated",
        }
    }
}

/// Declares [`EvaluationRecord`]: one line per measure (doc, name, type), from which the
/// struct, its CSV columns and its cells are all derived, so that a new measure is one
/// line here plus the line of [`EvaluationRecord::of_outcome`] that fills it.
macro_rules! evaluation_record {
    ($( $(#[doc = $doc:literal])* $name:ident : $ty:ty ),* $(,)?) => {
        /// What one evaluation measured: costs, termination, belt contact, REBA and
        /// simulated time. Every measure is an `Option`: `None` is "not measured" (the
        /// activity ended before it could be, the evaluation failed, or the file was
        /// written before the measure existed); JSON writes it `null`, CSV an empty cell.
        ///
        /// Embedded (`#[serde(flatten)]`) in every row that stores an evaluation: the
        /// optimiser's metadata of an elite ([`crate::campaign::ActivityEvaluator`]),
        /// [`MorphologyResult`] (`archive.json`, `archive.csv`),
        /// [`crate::outputs::EvaluationRow`] (`evaluations.csv`) and
        /// [`crate::reference::ReferenceRow`]; the CSV columns are
        /// [`EvaluationRecord::COLUMNS`], in this order.
        #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
        pub struct EvaluationRecord {
            $( $(#[doc = $doc])* #[serde(default)] pub $name: $ty, )*
        }

        impl EvaluationRecord {
            /// The CSV columns of the record, in field order.
            pub const COLUMNS: &'static [&'static str] = &[$(stringify!($name)),*];

            /// The CSV cells, in [`Self::COLUMNS`] order (empty when not measured; numbers
            /// in Rust's shortest round-trip form).
            pub fn cells(&self) -> Vec<String> {
                vec![$(Measure::cell(&self.$name)),*]
            }

            /// Every measure by column name, in [`Self::COLUMNS`] order.
            pub fn values(&self) -> Vec<(&'static str, Value<'_>)> {
                vec![$((stringify!($name), Measure::value(&self.$name))),*]
            }

            /// The record of a CSV row: `cell(column)` gives the cell of a column (`None`
            /// when the file has no such column: not measured). Errors with the column
            /// whose cell does not parse.
            pub fn from_cells<'c>(
                mut cell: impl FnMut(&str) -> Option<&'c str>,
            ) -> Result<Self, &'static str> {
                Ok(EvaluationRecord {
                    $($name: Measure::parse(cell(stringify!($name)).unwrap_or(""))
                        .ok_or(stringify!($name))?,)*
                })
            }

            /// Sets the measure `column` from `value` (a number column from a `Number`, a
            /// text column from a `Text`); errors when there is no such column or the kind
            /// differs.
            pub fn set(&mut self, column: &str, value: Value<'_>) -> Result<(), String> {
                match column {
                    $(stringify!($name) => Measure::set(&mut self.$name, value)
                        .ok_or_else(|| format!("`{column}` is a {} column", Measure::kind(&self.$name))),)*
                    _ => Err(format!("no measure `{column}`")),
                }
            }
        }
    };
}

evaluation_record! {
    /// f_perf (`None` when the activity ended early).
    f_perf: Option<f64>,
    /// f_ergo (mean normalised joint effort over the simulated steps).
    f_ergo: Option<f64>,
    /// ε_p [m] (`None` when no hold step was simulated).
    eps_p: Option<f64>,
    /// ε_r [deg].
    eps_r: Option<f64>,
    /// Early-termination reason (`fall`, `conveyor_collision`…), `None` when completed.
    termination: Option<String>,
    /// Simulated time [s].
    simulated: Option<f64>,
    /// How long the upper body or the tool touched the conveyor belt [s].
    belt_contact_time: Option<f64>,
    /// Largest normal force between the belt and the upper body or the tool [N].
    belt_peak_force: Option<f64>,
    /// Peak discrete REBA score of the sampled postures ([`crate::reba`]).
    reba_peak: Option<f64>,
    /// Time-weighted mean discrete REBA score.
    reba_mean: Option<f64>,
    /// Peak continuous REBA ([`crate::reba::assess_continuous`]).
    reba_continuous_peak: Option<f64>,
    /// Time-weighted mean continuous REBA.
    reba_continuous_mean: Option<f64>,
}

impl EvaluationRecord {
    /// The record of a simulated activity (non-finite values as `None`).
    pub fn of_outcome(o: &crate::activity::evaluate::Outcome) -> Self {
        let c = &o.costs;
        EvaluationRecord {
            f_perf: finite(c.f_perf),
            f_ergo: finite(c.f_ergo),
            eps_p: finite(c.eps_p),
            eps_r: finite(c.eps_r),
            termination: o.ended.as_ref().map(|e| e.reason.as_str().to_string()),
            simulated: finite(o.simulated),
            belt_contact_time: finite(o.belt_contact_time),
            belt_peak_force: finite(o.belt_peak_force),
            reba_peak: finite(o.reba.peak),
            reba_mean: finite(o.reba.mean),
            reba_continuous_peak: finite(o.reba.continuous_peak),
            reba_continuous_mean: finite(o.reba.continuous_mean),
        }
    }

    /// The REBA summary, NaN where not measured.
    pub fn reba(&self) -> crate::reba::RebaSummary {
        crate::reba::RebaSummary {
            peak: nan(self.reba_peak),
            mean: nan(self.reba_mean),
            continuous_peak: nan(self.reba_continuous_peak),
            continuous_mean: nan(self.reba_continuous_mean),
        }
    }
}

/// A measure as a value of its kind (what the Python bindings convert).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    /// A number column.
    Number(Option<f64>),
    /// A text column.
    Text(Option<&'a str>),
}

/// The kinds of measure a record holds.
trait Measure: Sized {
    fn cell(&self) -> String;
    fn parse(cell: &str) -> Option<Self>;
    fn value(&self) -> Value<'_>;
    fn set(&mut self, v: Value<'_>) -> Option<()>;
    fn kind(&self) -> &'static str;
}

impl Measure for Option<f64> {
    fn cell(&self) -> String {
        self.map(|x| x.to_string()).unwrap_or_default()
    }
    /// Empty, and `NaN` (files written before measures were `Option`s), are `None`.
    fn parse(cell: &str) -> Option<Self> {
        if cell.is_empty() {
            return Some(None);
        }
        let x: f64 = cell.parse().ok()?;
        Some(finite(x))
    }
    fn value(&self) -> Value<'_> {
        Value::Number(*self)
    }
    fn set(&mut self, v: Value<'_>) -> Option<()> {
        let Value::Number(x) = v else { return None };
        *self = x.and_then(finite);
        Some(())
    }
    fn kind(&self) -> &'static str {
        "number"
    }
}

impl Measure for Option<String> {
    fn cell(&self) -> String {
        self.clone().unwrap_or_default()
    }
    fn parse(cell: &str) -> Option<Self> {
        Some((!cell.is_empty()).then(|| cell.to_string()))
    }
    fn value(&self) -> Value<'_> {
        Value::Text(self.as_deref())
    }
    fn set(&mut self, v: Value<'_>) -> Option<()> {
        let Value::Text(x) = v else { return None };
        *self = x.map(str::to_string);
        Some(())
    }
    fn kind(&self) -> &'static str {
        "text"
    }
}

/// `Some(x)` when `x` is finite.
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// `x`, NaN when `None` (for plots and arrays).
pub fn nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// The best behaviour found for one morphology.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MorphologyResult {
    /// Stature [m].
    pub height_m: f64,
    /// BMI [kg/m²].
    pub bmi: f64,
    /// Sex.
    #[serde(default)]
    pub sex: dhm::Sex,
    /// Share of the workforce this morphology stands for (`None` without a reference
    /// population; [`crate::population`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight: Option<f64>,
    /// Outcome class.
    pub status: Status,
    /// f_suit of the elite (NaN when not evaluated).
    pub f_suit: f64,
    /// What the elite's evaluation measured (all `None` when not evaluated).
    #[serde(flatten)]
    pub record: EvaluationRecord,
    /// The 10 optimised parameters in physical units (names: `parameter_names`).
    pub parameters: Vec<f64>,
    /// Evaluation index (1-based) at which this elite was found.
    pub found_at: u64,
    /// Why the cell is not suitable ([`crate::labels`]): proven unable, open or unable
    /// in motion; `None` for a suitable cell (or before the labels were computed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<crate::labels::Label>,
    /// The label in words, one sentence ([`crate::labels::sentence`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub why: Option<String>,
    /// Evaluations after which the cell's verdict was final: the 1-based index of the
    /// evaluation that first found it a suitable behaviour (later elites only improve
    /// f_ergo), 0 for a cell proven unable before any evaluation; `None` while the
    /// verdict can still change (and for runs written before this was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled_at: Option<u64>,
}

/// One point of a campaign's progress curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Evaluations so far.
    pub evaluations: u64,
    /// Fraction of morphologies whose elite is missing or does not meet C_perf.
    pub fail_rate: f64,
    /// Mean f_suit over the filled morphologies.
    pub mean_f_suit: f64,
}

/// Everything a campaign's outputs need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignResults {
    /// Scenario name.
    pub scenario: String,
    /// Algorithm name.
    pub algorithm: String,
    /// Grid heights [m] (map rows).
    pub heights: Vec<f64>,
    /// Grid BMIs [kg/m²] (map columns).
    pub bmis: Vec<f64>,
    /// One result per morphology: per grid (sex) in order, heights outer, BMIs inner.
    pub morphologies: Vec<MorphologyResult>,
    /// The grid of each sex, in task order (empty in files written before there could be
    /// several: one grid, `heights` × `bmis`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub grids: Vec<Grid>,
    /// The workforce the weights stand for and the share of it that can do the job
    /// (`None` without a reference population).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workforce: Option<Workforce>,
    /// Names of the optimised parameters.
    pub parameter_names: Vec<String>,
    /// Physical ranges of the optimised parameters.
    pub parameter_ranges: Vec<[f64; 2]>,
    /// Progress curve, one point per batch.
    pub curve: Vec<CurvePoint>,
}

/// The grid of one sex (one map panel).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Sex.
    pub sex: dhm::Sex,
    /// Heights [m] (rows).
    pub heights: Vec<f64>,
    /// BMIs [kg/m²] (columns).
    pub bmis: Vec<f64>,
}

/// The workforce of a campaign and the share of it that can do the job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Workforce {
    /// Reference population name (`nhanes_2021_2023`).
    pub reference: String,
    /// Who it is.
    pub title: String,
    /// Where its data come from.
    pub source: String,
    /// Share of the workforce in M_p+, overall and per sex.
    pub share: crate::population::Share,
    /// How the share is resolved: each grid cell stands for the workers nearest its
    /// morphology (outer cells extend to the population's extremes).
    pub resolution: String,
}

impl CampaignResults {
    /// The grids, also for files that have only `heights` × `bmis`.
    pub fn grid_list(&self) -> Vec<Grid> {
        if self.grids.is_empty() {
            vec![Grid {
                sex: self.morphologies.first().map(|m| m.sex).unwrap_or_default(),
                heights: self.heights.clone(),
                bmis: self.bmis.clone(),
            }]
        } else {
            self.grids.clone()
        }
    }

    /// One result per grid (sex): each a single-grid `CampaignResults` holding that
    /// grid's morphologies, with its sex when there are several (the whole results and
    /// `None` when there is one grid).
    pub fn panels(&self) -> Vec<(Option<dhm::Sex>, CampaignResults)> {
        let grids = self.grid_list();
        if grids.len() == 1 {
            return vec![(None, self.clone())];
        }
        let mut start = 0;
        grids
            .into_iter()
            .map(|g| {
                let n = (g.heights.len() * g.bmis.len()).min(self.morphologies.len() - start);
                let morphologies = self.morphologies[start..start + n].to_vec();
                start += n;
                let sex = g.sex;
                let panel = CampaignResults {
                    heights: g.heights.clone(),
                    bmis: g.bmis.clone(),
                    morphologies,
                    grids: vec![g],
                    curve: Vec::new(),
                    ..self.clone()
                };
                (Some(sex), panel)
            })
            .collect()
    }

    /// The share of the workforce that can do the job, from the weights (`None` when a
    /// morphology has none).
    pub fn share(&self) -> Option<crate::population::Share> {
        let parts: Option<Vec<_>> = self
            .morphologies
            .iter()
            .map(|m| m.weight.map(|w| (m.sex, w, m.status == Status::Suitable)))
            .collect();
        parts.map(crate::population::Share::of)
    }
}

/// "men" / "women".
pub fn sex_plural(sex: dhm::Sex) -> &'static str {
    match sex {
        dhm::Sex::Male => "men",
        dhm::Sex::Female => "women",
    }
}
