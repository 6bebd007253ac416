//! Scenario files: the workstation, the activity, the population, the controller and the
//! search space, all in one TOML file (`assets/scenario_a.toml`, `assets/scenario_b.toml`).
//!
//! World frame: x forward (towards the belt), y left, z up; the belt's front edge is the
//! plane x = `conveyor.front_x`. Every struct rejects unknown keys; semantic errors
//! (a negative width, holes out of reach, an empty grid) name the key and its line.

mod bounds;
mod load;
mod spans;
mod validate;

use serde::{Deserialize, Serialize};

pub use bounds::{BOUNDS, Bound, MAX_DURATION, MAX_MORPHOLOGIES, SEARCH_LIMITS};
pub use load::{RETIRED_KEYS, ScenarioError, read_scenario_file};

pub use spans::KeyLines;
pub use validate::RECORDABLE;

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name and description.
    pub scenario: Meta,
    /// Conveyor belt (a box the worker may not touch).
    pub conveyor: Conveyor,
    /// Vertical panel at the belt's far edge, holding the screw holes.
    pub panel: Panel,
    /// Screw holes, in the order they are driven.
    pub holes: Vec<Hole>,
    /// The electric screwdriver and its holder.
    pub tool: Tool,
    /// Frame in which the feet midpoint (x_root, y_root) is expressed.
    pub stance: Stance,
    /// Phase durations of the activity.
    pub timeline: Timeline,
    /// Success thresholds and penalties.
    pub thresholds: Thresholds,
    /// The morphologies to evaluate.
    pub population: Population,
    /// Controller parameters (Table I fixed values and technical settings); the optimised
    /// ones are overwritten by each genome.
    #[serde(default)]
    pub controller: wbc::ControllerParams,
    /// Search space: physical range of each optimised parameter.
    #[serde(default)]
    pub search: Search,
    /// Simulation settings.
    #[serde(default)]
    pub simulation: Simulation,
    /// Campaign defaults (overridable on the command line).
    #[serde(default)]
    pub campaign: CampaignDefaults,
}

/// Scenario name and description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Meta {
    /// Short name.
    pub name: String,
    /// One-paragraph description.
    #[serde(default)]
    pub description: String,
}

/// Conveyor belt: an axis-aligned box from x = front_x to front_x + depth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Conveyor {
    /// Front edge (worker side) x [m].
    pub front_x: f64,
    /// Belt depth W along x [m] (scenario A: 1.00, B: 0.80).
    pub depth: f64,
    /// Height of the belt's top surface [m].
    pub height: f64,
    /// Belt length along y [m].
    pub length: f64,
    /// Belt centre y [m].
    #[serde(default)]
    pub center_y: f64,
}

/// Vertical panel in the plane x = conveyor.front_x + conveyor.depth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Panel {
    /// Thickness along x, behind the plane [m].
    pub thickness: f64,
    /// Width along y [m].
    pub width: f64,
    /// Top edge height [m] (the bottom rests on the belt).
    pub top: f64,
}

/// A screw hole.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hole {
    /// Name.
    pub name: String,
    /// Hole centre on the panel surface [m].
    pub position: [f64; 3],
    /// Outward normal of the panel at the hole (unit; the tool axis must point along −normal).
    pub normal: [f64; 3],
}

/// The screwdriver: a rigid body held at its handle; its tip frame is the hand task's
/// frame after the grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tool {
    /// Mass [kg].
    pub mass: f64,
    /// Tip position in the handle (grip) frame [m]; the tool axis is the direction of this
    /// vector.
    pub tip_offset: [f64; 3],
    /// Centre of mass in the handle frame [m].
    pub com_offset: [f64; 3],
    /// Collision/visual radius of the tool body [m].
    pub radius: f64,
    /// Handle position when the tool rests on its holder (world) [m]; the handle frame is
    /// then aligned with the world axes.
    pub holder_position: [f64; 3],
}

/// Stance frame: the feet midpoint is origin + (x_root, y_root).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stance {
    /// Origin of the stance frame in the world (z ignored) [m].
    pub origin: [f64; 3],
}

/// Durations of the phases [s], in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timeline {
    /// Standing still at the chosen stance before moving.
    pub settle: f64,
    /// Hand from its N-pose position to the tool handle (minimum jerk).
    pub reach: f64,
    /// Dwell at the handle; the grasp happens at the end of it.
    pub grasp: f64,
    /// Tool tip to the approach point in front of hole 1.
    pub approach: f64,
    /// Approach distance in front of the first hole, along its normal [m].
    pub approach_distance: f64,
    /// Tool tip from the approach point into hole 1.
    pub insert: f64,
    /// Holding the tip on each hole (2 s in the paper's setup).
    pub hold: f64,
    /// Tool tip from one hole to the next.
    pub transfer: f64,
    /// Duration of a gaze shift to the next destination (minimum jerk) [s]. Default 0.8.
    #[serde(default = "default_gaze_shift")]
    pub gaze_shift: f64,
}

fn default_gaze_shift() -> f64 {
    0.8
}

/// Thresholds and penalties ([method §6](../../../../docs/method.md#6-costs), [§4.7](../../../../docs/method.md#47-early-terminations)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thresholds {
    /// ε_p* [m].
    pub eps_p: f64,
    /// ε_r* [deg].
    pub eps_r_deg: f64,
    /// f_suit of an early termination.
    pub p1: f64,
    /// Penalty added to f_perf when C_perf fails.
    pub p2: f64,
    /// The grasp succeeds when the grip is within this distance of the handle [m].
    pub grasp_tolerance: f64,
    /// A fall: the pelvis lower than its start by this much [m].
    pub fall_pelvis_drop: f64,
    /// A fall: a sole tilted from flat by more than this [deg] (the foot rolls over an
    /// edge: the flat foot contact the controller relies on is lost). Default 5
    /// (docs/physics.md: healthy behaviours stay below 1°).
    #[serde(default = "default_foot_tilt_deg")]
    pub foot_tilt_deg: f64,
    /// A fall: a sole lifted above where it stood by more than this [m]. Default 0.02.
    #[serde(default = "default_foot_lift")]
    pub foot_lift: f64,
}

fn default_foot_tilt_deg() -> f64 {
    5.0
}

fn default_foot_lift() -> f64 {
    0.02
}

/// A set of values: an equally spaced range or an explicit list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a list of values such as [1.50, 1.75], a range { min = 1.50, max = 1.95, count = 10 } or percentiles of the reference population { percentiles = [5, 95], count = 5 }"
)]
pub enum Axis {
    /// `count` values from `min` to `max` inclusive.
    Range {
        /// First value.
        min: f64,
        /// Last value.
        max: f64,
        /// Number of values.
        count: usize,
    },
    /// `count` values evenly spaced (in physical units) from the value at the first
    /// percentile to the value at the second one, per sex, in `population.reference`.
    Percentiles {
        /// First and last percentile (0–100).
        percentiles: [f64; 2],
        /// Number of values.
        count: usize,
    },
    /// Explicit values.
    List(Vec<f64>),
}

impl Axis {
    /// The values; a percentile axis reads its ends from `marginal` (none without a
    /// reference population: no values).
    pub fn values(&self, marginal: Option<&crate::population::Marginal>) -> Vec<f64> {
        let spaced = |min: f64, max: f64, count: usize| match count {
            0 => vec![],
            1 => vec![min],
            n => (0..n)
                .map(|i| min + (max - min) * i as f64 / (n - 1) as f64)
                .collect(),
        };
        match self {
            Axis::Range { min, max, count } => spaced(*min, *max, *count),
            Axis::Percentiles {
                percentiles: [lo, hi],
                count,
            } => match marginal {
                Some(m) => spaced(m.percentile(*lo), m.percentile(*hi), *count),
                None => vec![],
            },
            Axis::List(v) => v.clone(),
        }
    }
}

/// The sexes of a population.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PopulationSex {
    /// Men only.
    #[default]
    Male,
    /// Women only.
    Female,
    /// Men and women: the grid once per sex (men first).
    Both,
}

impl PopulationSex {
    /// The sexes, in task order.
    pub fn sexes(self) -> Vec<dhm::Sex> {
        match self {
            PopulationSex::Male => vec![dhm::Sex::Male],
            PopulationSex::Female => vec![dhm::Sex::Female],
            PopulationSex::Both => vec![dhm::Sex::Male, dhm::Sex::Female],
        }
    }
}

/// The workforce: a grid of heights × BMIs per sex, optionally spanned by the
/// percentiles of a reference population that also weights each morphology by the share
/// of the workforce it stands for ([`crate::population`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Population {
    /// Statures [m].
    pub heights: Axis,
    /// BMIs [kg/m²].
    pub bmis: Axis,
    /// `male`, `female` or `both`. Default `male`.
    #[serde(default)]
    pub sex: PopulationSex,
    /// Reference population (a name of [`crate::population::BUILT_IN`], e.g.
    /// `nhanes_2021_2023`): the percentiles of percentile axes and the weights of the
    /// morphologies. Default none (no weights, no workforce share).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<String>,
    /// Share of women in the workforce (0–1), with `sex = "both"`. Default 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub female_share: Option<f64>,
}

/// Default share of women in a workforce of both sexes.
pub const DEFAULT_FEMALE_SHARE: f64 = 0.5;

impl Population {
    /// The reference population, when one is named and known.
    pub fn reference_population(&self) -> Option<&'static crate::population::ReferencePopulation> {
        self.reference
            .as_deref()
            .and_then(crate::population::ReferencePopulation::built_in)
    }

    /// The sexes, in task order.
    pub fn sexes(&self) -> Vec<dhm::Sex> {
        self.sex.sexes()
    }

    /// The first sex (the one of single-morphology commands that name none).
    pub fn first_sex(&self) -> dhm::Sex {
        self.sexes()[0]
    }

    /// The grid of one sex: (heights, BMIs).
    pub fn grid(&self, sex: dhm::Sex) -> (Vec<f64>, Vec<f64>) {
        let r = self.reference_population();
        (
            self.heights.values(r.map(|r| r.stature(sex)).as_ref()),
            self.bmis.values(r.map(|r| r.bmi(sex)).as_ref()),
        )
    }

    /// The share of a sex in the workforce.
    pub fn sex_share(&self, sex: dhm::Sex) -> f64 {
        let f = self.female_share.unwrap_or(DEFAULT_FEMALE_SHARE);
        match (self.sex, sex) {
            (PopulationSex::Both, dhm::Sex::Female) => f,
            (PopulationSex::Both, dhm::Sex::Male) => 1.0 - f,
            _ => 1.0,
        }
    }

    /// The share of the workforce each morphology stands for, in task order (sexes
    /// outer, heights, BMIs inner); `None` without a reference population. They sum to 1.
    pub fn weights(&self) -> Option<Vec<f64>> {
        let r = self.reference_population()?;
        let mut out = Vec::new();
        for sex in self.sexes() {
            let (h, b) = self.grid(sex);
            let share = self.sex_share(sex);
            out.extend(
                crate::population::grid_weights(r, sex, &h, &b)
                    .into_iter()
                    .map(|w| w * share),
            );
        }
        Some(out)
    }
}

/// Physical range of one optimised parameter.
pub type Range = [f64; 2];

/// Search space of the 10 optimised parameters of Table I (physical units); genomes in
/// [0, 1]^10 map linearly onto these ranges. Defaults: Table I ([method §5.4](../../../../docs/method.md#54-table-i-controller-parameters)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Search {
    /// Postural gain Kp. Default [250, 2500].
    pub posture_gain: Range,
    /// Legs postural weight. Default [1, 100].
    pub legs_posture_weight: Range,
    /// Torso postural weight. Default [1, 100].
    pub torso_posture_weight: Range,
    /// Hand gain K_c. Default [1e3, 1e4].
    pub hand_gain: Range,
    /// CoM x reference (normalised). Default [−0.5, 0.8].
    pub com_x_ref: Range,
    /// Torque-minimisation weight. Default [0.1, 10].
    pub torque_weight: Range,
    /// Feet X spacing δx_ft [m]. Default [−0.4, 0.4].
    pub feet_dx: Range,
    /// Feet Y spacing δy_ft [m]. Default [0.1, 0.6].
    pub feet_dy: Range,
    /// Feet midpoint X in the stance frame [m]. Default [−0.4, 0.4].
    pub feet_x_root: Range,
    /// Feet midpoint Y in the stance frame [m]. Default [0.1, 0.6].
    pub feet_y_root: Range,
    /// Known behaviours, each evaluated on every morphology in the first batches of a
    /// campaign (`[[search.seeds]]` tables of physical values; unset parameters are the
    /// centre of their range). Default none.
    pub seeds: Vec<Seed>,
}

/// A known behaviour: some of the optimised parameters in physical units, by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Seed {
    /// What it is (free text).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// Parameter values in physical units, by Table I name (`posture_gain = 250`).
    #[serde(flatten)]
    pub values: std::collections::BTreeMap<String, f64>,
}

impl Default for Search {
    fn default() -> Self {
        let b = wbc::params::OPTIMISED_BOUNDS;
        Search {
            posture_gain: b[0],
            legs_posture_weight: b[1],
            torso_posture_weight: b[2],
            hand_gain: b[3],
            com_x_ref: b[4],
            torque_weight: b[5],
            feet_dx: b[6],
            feet_dy: b[7],
            feet_x_root: b[8],
            feet_y_root: b[9],
            seeds: Vec::new(),
        }
    }
}

impl Search {
    /// Ranges in [`wbc::params::OPTIMISED_NAMES`] order.
    pub fn ranges(&self) -> [Range; 10] {
        [
            self.posture_gain,
            self.legs_posture_weight,
            self.torso_posture_weight,
            self.hand_gain,
            self.com_x_ref,
            self.torque_weight,
            self.feet_dx,
            self.feet_dy,
            self.feet_x_root,
            self.feet_y_root,
        ]
    }

    /// Physical parameter values of a normalised genome (clipped to [0, 1]).
    pub fn to_physical(&self, genome: &[f64]) -> [f64; 10] {
        wbc::params::genome_to_physical(genome, &self.ranges())
    }

    /// The ten parameters (physical units) of named values, starting from the centre of
    /// every range. Unknown names, non-finite values and values outside their range are
    /// errors naming the parameter.
    pub fn physical<'a>(
        &self,
        values: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<[f64; 10], String> {
        let ranges = self.ranges();
        let mut out: [f64; 10] = std::array::from_fn(|i| 0.5 * (ranges[i][0] + ranges[i][1]));
        for (name, x) in values {
            let i = wbc::OPTIMISED_NAMES
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| {
                    format!(
                        "unknown parameter `{name}`; known: {}",
                        wbc::OPTIMISED_NAMES.join(", ")
                    )
                })?;
            let [lo, hi] = ranges[i];
            if !x.is_finite() || x < lo || x > hi {
                return Err(format!("`{name}` = {x} is outside its range [{lo}, {hi}]"));
            }
            out[i] = x;
        }
        Ok(out)
    }

    /// Parses `name=value,…` (Table I names, physical units, e.g.
    /// `posture_gain=800,feet_x_root=0.1`) into the ten parameters, unset ones at the
    /// centre of their range ([`Search::physical`]). Malformed items, repeated names,
    /// unknown names and values outside the ranges are errors.
    pub fn parse_params(&self, text: &str) -> Result<[f64; 10], String> {
        let mut pairs: Vec<(&str, f64)> = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| format!("`{item}` is not name=value"))?;
            let k = k.trim();
            let x: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("`{}` is not a number for `{k}`", v.trim()))?;
            if pairs.iter().any(|(n, _)| *n == k) {
                return Err(format!("`{k}` is given twice"));
            }
            pairs.push((k, x));
        }
        self.physical(pairs)
    }

    /// Normalised genomes of the seeds ([`Search::seeds`]), in order.
    pub fn seed_genomes(&self) -> Result<Vec<[f64; 10]>, String> {
        self.seeds
            .iter()
            .map(|s| {
                let p = self.physical(s.values.iter().map(|(k, v)| (k.as_str(), *v)))?;
                Ok(self.to_genome(&p))
            })
            .collect()
    }

    /// Normalised genome of physical values (not clipped).
    pub fn to_genome(&self, physical: &[f64; 10]) -> [f64; 10] {
        let r = self.ranges();
        std::array::from_fn(|i| (physical[i] - r[i][0]) / (r[i][1] - r[i][0]))
    }
}

/// Simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Simulation {
    /// Keep every n-th step in the recorded time series. Default 5 (100 Hz at 2 ms).
    pub record_every: usize,
    /// Physics settings; `physics.dt` is also the control period (see docs/physics.md).
    pub physics: crate::physics::PhysicsSettings,
    /// DoFs held still during the activity, in the physics (kinematic joints) and in the
    /// controller (ν̇ = 0). Default the two toe joints: standing in place, the toes do
    /// not move, and a free 0.1 kg toe link is the first thing to go unstable on soft
    /// contacts (docs/physics.md).
    pub locked_dofs: Vec<String>,
    /// Physics time [s] the worker stands as a rigid statue (joints held, no controller)
    /// before the activity starts, so that the soft ground contacts carry its weight when
    /// the rigid-contact controller takes over. Not part of the activity's time. Default
    /// 0.1 (docs/physics.md: without it the feet start unloaded and a stiff behaviour can
    /// make an ankle diverge within the first 0.1 s).
    pub contact_settle: f64,
    /// Stop an evaluation as soon as C_perf is out of reach by `infeasible_margin` (the
    /// errors of the hold steps so far exceed `infeasible_margin` × the threshold × all
    /// hold steps: even with no error from then on, the mean would), reporting f_perf over
    /// the hold steps so far. The verdict never changes (the evaluation could not have
    /// met C_perf); the rest of the activity's time is saved. Default false.
    pub stop_when_infeasible: bool,
    /// The margin of `stop_when_infeasible` (≥ 1; 1: as soon as C_perf is impossible).
    /// Default 2.
    pub infeasible_margin: f64,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            record_every: 5,
            physics: crate::physics::PhysicsSettings::default(),
            locked_dofs: vec!["left_toe_extension".into(), "right_toe_extension".into()],
            contact_settle: 0.1,
            stop_when_infeasible: false,
            infeasible_margin: 2.0,
        }
    }
}

/// Campaign defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CampaignDefaults {
    /// One of `mtme::ALGORITHM_NAMES`: `mt-cma-me` (default: the improved search of
    /// docs/method.md §7.4), `mtme` (the paper's Multi-Task MAP-Elites), `random`,
    /// `cma-single`, `cma-all`, `cma-restarts`.
    pub algorithm: String,
    /// Evaluation budget. Default 1000.
    pub evaluations: usize,
    /// RNG seed. Default 1.
    pub seed: u64,
    /// A checkpoint at the first batch boundary at or past every multiple of this many
    /// evaluations (and at the end). Default 1: after every batch, so that a campaign
    /// stopped in any way (Ctrl-C, `kill -9`, power loss) redoes at most one batch on
    /// `--resume`. A checkpoint is one JSON file (61 kB for MT-CMA-ME on a 5 × 5 grid
    /// after 300 evaluations); writing one of 100 tasks takes about 2 ms
    /// (`cargo bench -p mtme --bench checkpoint`), against a batch's minutes of simulation.
    pub checkpoint_every: usize,
    /// Morphologies whose best behaviour is recorded as MCAP at the end: `smallest`,
    /// `largest`, `middle`. Default all three.
    pub record: Vec<String>,
    /// Whether the campaign starts with the statics of every morphology
    /// ([`crate::statics`], written to `reach.json`): the cells proven unable in every
    /// motion get no evaluation, and a reachable-at-rest stance seeds a behaviour for its
    /// cell. Default true (seconds against the campaign's minutes).
    pub statics: bool,
    /// When the campaign stops: `budget` (default: after `evaluations`) or `settled`
    /// (also as soon as its map is settled, [`crate::campaign::SettleRule`]). The
    /// default spends what was asked, so that campaigns of one budget compare.
    pub until: String,
    /// `until = "settled"`: the archive's update rate must stay below 5 % for this many
    /// consecutive batches (default 3).
    pub settle_batches: usize,
    /// Whether every cell's best behaviour is replayed once at the end of a campaign and
    /// kept compactly (`motions.json.gz`) for the report's 3D viewer. Default true; the
    /// replay costs one evaluation per evaluated cell (about a minute for a 5 × 5 grid on
    /// two cores) and about 50 kB of report per cell. With false the report shows the map
    /// without the viewer.
    pub motions: bool,
}

impl Default for CampaignDefaults {
    fn default() -> Self {
        CampaignDefaults {
            algorithm: "mt-cma-me".into(),
            evaluations: 1000,
            seed: 1,
            checkpoint_every: 1,
            record: vec!["smallest".into(), "largest".into(), "middle".into()],
            statics: true,
            until: "budget".into(),
            settle_batches: 3,
            motions: true,
        }
    }
}

impl Scenario {
    /// The morphologies of the population: per sex (men first), heights outer, BMIs
    /// inner.
    pub fn morphologies(&self) -> Vec<dhm::Morphology> {
        let mut out = Vec::new();
        for sex in self.population.sexes() {
            let (heights, bmis) = self.population.grid(sex);
            for &h in &heights {
                for &b in &bmis {
                    out.push(dhm::Morphology {
                        height_m: h,
                        bmi: b,
                        sex,
                    });
                }
            }
        }
        out
    }

    /// The scenario as a campaign runs it: `[campaign]`'s algorithm, budget and seed set
    /// to the run's (what `resolved_scenario.toml` holds).
    pub fn resolved(&self, algorithm: &str, evaluations: u64, seed: u64) -> Scenario {
        let mut r = self.clone();
        r.campaign.algorithm = algorithm.to_string();
        r.campaign.evaluations = evaluations as usize;
        r.campaign.seed = seed;
        r
    }

    /// Total duration of the activity [s].
    pub fn duration(&self) -> f64 {
        let t = &self.timeline;
        let n = self.holes.len() as f64;
        t.settle
            + t.reach
            + t.grasp
            + t.approach
            + t.insert
            + n * t.hold
            + (n - 1.0).max(0.0) * t.transfer
    }
}
