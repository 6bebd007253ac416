//! REBA (Rapid Entire Body Assessment, Hignett & McAtamney 2000) of simulated postures.
//!
//! The body-part scores follow the published angle bands; the three lookup tables (A, B,
//! C) are data, `assets/reba/tables.toml`, with their source. The observer's choices
//! that a simulation has to make explicit:
//!
//! * trunk "upright" is a flexion within ±[`UPRIGHT_DEG`]; a body part counts as twisted
//!   or side-bent (the +1 adjustments) beyond [`TWIST_DEG`];
//! * the legs: both feet carry weight throughout the activity (score 1), plus 1 for a
//!   knee flexion of 30–60°, 2 beyond 60° (the more flexed knee);
//! * group B is scored for the working (right) arm; the upper arm counts as abducted or
//!   rotated beyond [`TWIST_DEG`] of abduction or 30° of internal/external rotation, the
//!   shoulder as raised beyond 10° of sternoclavicular elevation; the arm is never
//!   supported;
//! * load: the tool's mass (< 5 kg: 0, 5–10 kg: 1, > 10 kg: 2), no shock; coupling and
//!   activity scores are inputs ([`RebaTask`]; defaults: a good power grip on a handle,
//!   no activity increment).
//!
//! Angles come from the model's joint coordinates (each anatomical joint is a sequence of
//! revolute DoFs, so its first DoF is the anatomical flexion) except the trunk flexion,
//! which is the pelvis → neck line against the vertical (the REBA definition).
//!
//! # Continuous REBA
//!
//! [`assess`] is the published, discrete REBA (an integer 1–15 that jumps at each band
//! edge). [`assess_continuous`] is a continuous variant of it (an `f64` in [1, 15]), not
//! part of the published method, for smoother comparisons between behaviours:
//!
//! * **body-part angle scores**: each angle axis is split into the table's bands; the
//!   lowest-scoring (neutral) band starts at its *neutral angle*, its centre (trunk 0°,
//!   neck 10°, upper arm 0°, elbow 80°, wrist 0°; the knee's first band starts at 0°).
//!   Moving away from the neutral angle in either direction, the score is linear from
//!   the score s_k at the start θ_k of each band to the next band's score s_{k+1} at
//!   the next band edge θ_{k+1}, and constant beyond the last edge. So it equals the
//!   discrete score at the start of every band (at the neutral angle, and just past
//!   each edge, where the discrete score has already changed) and lies between the
//!   discrete score and the next band's everywhere. The breakpoints (angle → score) are
//!   [`TRUNK_RAMP`], [`NECK_RAMP`], [`KNEE_RAMP`], [`UPPER_ARM_RAMP`],
//!   [`LOWER_ARM_RAMP`] and [`WRIST_RAMP`];
//! * **the +1 adjustments** (twist / side bending, upper-arm abduction or rotation,
//!   shoulder raised, wrist deviation) are ramped by the same rule over their first
//!   band: from 0 at 0° to 1 at the threshold where the discrete +1 starts (10°, 30° for
//!   the upper-arm rotation; [`adjustment_ramp`]); abduction *or* rotation is the larger
//!   of the two ramps;
//! * kept discrete: bilateral weight bearing, arm support (−1), the load (the tool's
//!   mass is constant over an evaluation), shock, coupling and activity;
//! * **tables A, B and C** are read by multilinear interpolation at the fractional
//!   scores (trilinear for A and B, bilinear for C), each index clamped to the table;
//!   score A and score B are clamped to [1, 12] as in the discrete REBA.
//!
//! The continuous REBA is never below the discrete one (each body-part score is not, and
//! tables A, B and C are non-decreasing in every index), equals it at a posture whose
//! every angle sits at a band start, and has no jump (tests/reba.rs).
//!
//! [`RebaAccumulator`] summarises a series of scores (peak and time-weighted mean) as it
//! is sampled, without storing it: what an evaluation keeps ([`RebaSummary`]).

use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

/// Trunk flexion within ± this counts as upright [deg].
pub const UPRIGHT_DEG: f64 = 5.0;
/// Side bending, axial rotation or abduction beyond this counts as twisted / side-bent /
/// abducted [deg].
pub const TWIST_DEG: f64 = 10.0;

/// The REBA lookup tables (`assets/reba/tables.toml`).
#[derive(Debug, Clone, Deserialize)]
pub struct Tables {
    /// Where the tables come from.
    pub source: String,
    /// Table A, `[trunk − 1][neck − 1][legs − 1]`.
    pub table_a: [[[u8; 4]; 3]; 5],
    /// Table B, `[upper arm − 1][lower arm − 1][wrist − 1]`.
    pub table_b: [[[u8; 3]; 2]; 6],
    /// Table C, `[score A − 1][score B − 1]`.
    pub table_c: [[u8; 12]; 12],
}

/// The published tables, parsed once.
pub fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        toml::from_str(crate::assets::REBA_TABLES)
            .expect("assets/reba/tables.toml is valid (tests/reba.rs)")
    })
}

/// A posture in the angles REBA scores [deg]: flexion positive, extension negative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RebaPosture {
    /// Trunk flexion against the vertical.
    pub trunk_flexion: f64,
    /// Largest of trunk side bending and axial rotation, absolute.
    pub trunk_twist: f64,
    /// Neck flexion relative to the trunk.
    pub neck_flexion: f64,
    /// Largest of neck side bending and axial rotation, absolute.
    pub neck_twist: f64,
    /// Flexion of the more flexed knee.
    pub knee_flexion: f64,
    /// Both feet carry weight (bilateral weight bearing).
    pub bilateral: bool,
    /// Upper-arm (shoulder) flexion.
    pub upper_arm_flexion: f64,
    /// Shoulder abduction.
    pub upper_arm_abduction: f64,
    /// Shoulder internal/external rotation, absolute.
    pub upper_arm_rotation: f64,
    /// Shoulder elevation (sternoclavicular).
    pub shoulder_elevation: f64,
    /// The arm is supported or the person leans on it.
    pub arm_supported: bool,
    /// Elbow flexion.
    pub elbow_flexion: f64,
    /// Wrist flexion (extension negative).
    pub wrist_flexion: f64,
    /// Wrist radial/ulnar deviation, absolute.
    pub wrist_deviation: f64,
}

/// What REBA takes from the task besides the posture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RebaTask {
    /// Load handled [kg].
    pub load_kg: f64,
    /// Shock or rapid build-up of force (+1 to the load score).
    pub shock: bool,
    /// Coupling score: 0 good, 1 fair, 2 poor, 3 unacceptable.
    pub coupling: u8,
    /// Activity score (0–3: static > 1 min, repeated small-range actions, rapid large
    /// changes).
    pub activity: u8,
}

/// The task of the screw-driving activity: the tool's mass `tool_mass` [kg] as load, no
/// shock, a good coupling, no activity increment (what every evaluation and the series
/// CSV score).
pub fn tool_task(tool_mass: f64) -> RebaTask {
    RebaTask {
        load_kg: tool_mass,
        ..RebaTask::default()
    }
}

impl Default for RebaTask {
    /// No load, good coupling, no activity increment.
    fn default() -> Self {
        RebaTask {
            load_kg: 0.0,
            shock: false,
            coupling: 0,
            activity: 0,
        }
    }
}

/// Every score of one REBA assessment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RebaScore {
    /// Trunk score (1–5).
    pub trunk: u8,
    /// Neck score (1–3).
    pub neck: u8,
    /// Legs score (1–4).
    pub legs: u8,
    /// Upper-arm score (1–6).
    pub upper_arm: u8,
    /// Lower-arm score (1–2).
    pub lower_arm: u8,
    /// Wrist score (1–3).
    pub wrist: u8,
    /// Table A.
    pub posture_a: u8,
    /// Load/force score (0–3).
    pub load: u8,
    /// Score A = table A + load.
    pub score_a: u8,
    /// Table B.
    pub posture_b: u8,
    /// Score B = table B + coupling.
    pub score_b: u8,
    /// Table C.
    pub score_c: u8,
    /// REBA score = score C + activity (1–15).
    pub reba: u8,
}

fn plus(cond: bool) -> u8 {
    u8::from(cond)
}

/// Trunk: upright 1; 0–20° flexion or extension 2; 20–60° flexion or > 20° extension 3;
/// > 60° flexion 4; +1 twisted or side-bent.
pub fn trunk_score(flexion: f64, twist: f64) -> u8 {
    let base = if flexion.abs() <= UPRIGHT_DEG {
        1
    } else if flexion.abs() <= 20.0 {
        2
    } else if flexion <= 60.0 {
        3
    } else {
        4
    };
    base + plus(twist > TWIST_DEG)
}

/// Neck: 0–20° flexion 1; > 20° flexion or in extension 2; +1 twisted or side-bent.
pub fn neck_score(flexion: f64, twist: f64) -> u8 {
    let base = if (0.0..=20.0).contains(&flexion) {
        1
    } else {
        2
    };
    base + plus(twist > TWIST_DEG)
}

/// Legs: bilateral weight bearing 1, else 2; +1 knee flexion 30–60°, +2 beyond 60°.
pub fn legs_score(bilateral: bool, knee_flexion: f64) -> u8 {
    let base = if bilateral { 1 } else { 2 };
    let knee = if knee_flexion > 60.0 {
        2
    } else if knee_flexion >= 30.0 {
        1
    } else {
        0
    };
    base + knee
}

/// Upper arm: 20° extension to 20° flexion 1; > 20° extension or 20–45° flexion 2;
/// 45–90° 3; > 90° 4; +1 abducted or rotated, +1 shoulder raised, −1 supported (at least
/// 1).
pub fn upper_arm_score(p: &RebaPosture) -> u8 {
    let f = p.upper_arm_flexion;
    let base: i32 = if (-20.0..=20.0).contains(&f) {
        1
    } else if f < -20.0 || f <= 45.0 {
        2
    } else if f <= 90.0 {
        3
    } else {
        4
    };
    let abducted = p.upper_arm_abduction > TWIST_DEG || p.upper_arm_rotation > 30.0;
    let s = base + i32::from(abducted) + i32::from(p.shoulder_elevation > 10.0)
        - i32::from(p.arm_supported);
    s.max(1) as u8
}

/// Lower arm: 60–100° flexion 1, otherwise 2.
pub fn lower_arm_score(elbow_flexion: f64) -> u8 {
    if (60.0..=100.0).contains(&elbow_flexion) {
        1
    } else {
        2
    }
}

/// Wrist: 0–15° flexion or extension 1, beyond 2; +1 deviated or twisted.
pub fn wrist_score(flexion: f64, deviation: f64) -> u8 {
    let base = if flexion.abs() <= 15.0 { 1 } else { 2 };
    base + plus(deviation > TWIST_DEG)
}

/// Load/force: < 5 kg 0, 5–10 kg 1, > 10 kg 2; +1 shock or rapid build-up.
pub fn load_score(kg: f64, shock: bool) -> u8 {
    let base = if kg < 5.0 {
        0
    } else if kg <= 10.0 {
        1
    } else {
        2
    };
    base + plus(shock)
}

/// The REBA assessment of `posture` in `task`.
pub fn assess(posture: &RebaPosture, task: &RebaTask) -> RebaScore {
    let t = tables();
    let trunk = trunk_score(posture.trunk_flexion, posture.trunk_twist);
    let neck = neck_score(posture.neck_flexion, posture.neck_twist);
    let legs = legs_score(posture.bilateral, posture.knee_flexion);
    let upper_arm = upper_arm_score(posture);
    let lower_arm = lower_arm_score(posture.elbow_flexion);
    let wrist = wrist_score(posture.wrist_flexion, posture.wrist_deviation);
    let posture_a = t.table_a[trunk as usize - 1][neck as usize - 1][legs as usize - 1];
    let posture_b = t.table_b[upper_arm as usize - 1][lower_arm as usize - 1][wrist as usize - 1];
    let kg = if task.load_kg.is_finite() {
        task.load_kg.max(0.0)
    } else {
        0.0
    };
    let load = load_score(kg, task.shock);
    let score_a = (posture_a + load).min(12);
    let score_b = (posture_b + task.coupling.min(3)).min(12);
    let score_c = t.table_c[score_a as usize - 1][score_b as usize - 1];
    RebaScore {
        trunk,
        neck,
        legs,
        upper_arm,
        lower_arm,
        wrist,
        posture_a,
        load,
        score_a,
        posture_b,
        score_b,
        score_c,
        reba: score_c + task.activity.min(3),
    }
}

/// Indices into the actuated DoFs of the joint coordinates REBA reads, by DoF name.
#[derive(Debug, Clone)]
pub struct RebaDofs {
    trunk_twist: Vec<usize>,
    neck_flexion: Vec<usize>,
    neck_twist: Vec<usize>,
    knees: Vec<usize>,
    shoulder: [usize; 3],
    elevation: usize,
    elbow: usize,
    wrist: [usize; 2],
}

impl RebaDofs {
    /// The DoFs of `names` (the human model's actuated DoF names, in order); `None` when
    /// one is missing (not the wsm human).
    pub fn new(names: &[String]) -> Option<RebaDofs> {
        let id = |n: &str| names.iter().position(|d| d == n);
        let ids = |ns: &[&str]| ns.iter().map(|n| id(n)).collect::<Option<Vec<_>>>();
        Some(RebaDofs {
            trunk_twist: ids(&[
                "l5s1_lateral_bending",
                "t12l1_lateral_bending",
                "l5s1_axial_rotation",
                "t12l1_axial_rotation",
            ])?,
            neck_flexion: ids(&["c7t1_flexion", "c1_flexion"])?,
            neck_twist: ids(&[
                "c7t1_lateral_bending",
                "c1_lateral_bending",
                "c7t1_axial_rotation",
                "c1_axial_rotation",
            ])?,
            knees: ids(&["left_knee_flexion", "right_knee_flexion"])?,
            shoulder: [
                id("right_shoulder_flexion")?,
                id("right_shoulder_abduction")?,
                id("right_shoulder_internal_rotation")?,
            ],
            elevation: id("right_sternoclavicular_elevation")?,
            elbow: id("right_elbow_flexion")?,
            wrist: [
                id("right_wrist_flexion")?,
                id("right_wrist_radial_deviation")?,
            ],
        })
    }

    /// The posture of actuated joint coordinates `q` [rad] with trunk flexion
    /// `trunk_flexion` [deg].
    pub fn posture(&self, q: &[f64], trunk_flexion: f64) -> RebaPosture {
        let d = |i: usize| q.get(i).copied().unwrap_or(0.0).to_degrees();
        let pair = |v: &[usize]| (d(v[0]) + d(v[1])).abs().max((d(v[2]) + d(v[3])).abs());
        RebaPosture {
            trunk_flexion,
            trunk_twist: pair(&self.trunk_twist),
            neck_flexion: d(self.neck_flexion[0]) + d(self.neck_flexion[1]),
            neck_twist: pair(&self.neck_twist),
            knee_flexion: d(self.knees[0]).max(d(self.knees[1])),
            bilateral: true,
            upper_arm_flexion: d(self.shoulder[0]),
            upper_arm_abduction: d(self.shoulder[1]),
            upper_arm_rotation: d(self.shoulder[2]).abs(),
            shoulder_elevation: d(self.elevation),
            arm_supported: false,
            elbow_flexion: d(self.elbow),
            wrist_flexion: d(self.wrist[0]),
            wrist_deviation: d(self.wrist[1]).abs(),
        }
    }
}

/// The postures of a simulated behaviour, one per sample (what a recorded time series
/// holds: `activity::series::TimeSeries::postures`).
#[derive(Debug, Clone, Copy)]
pub struct Postures<'a> {
    /// Names of the actuated DoFs.
    pub dof_names: &'a [String],
    /// Configuration of each sample: 7 root coordinates then the actuated DoFs.
    pub q: &'a [Vec<f64>],
    /// Trunk (back) flexion of each sample [deg].
    pub back_flexion: &'a [f64],
}

/// The REBA score of every sample of a simulated behaviour, with the task's load.
/// Empty when the DoFs are not the wsm human's.
pub fn reba_series(postures: Postures<'_>, task: &RebaTask) -> Vec<u8> {
    per_posture(postures, |p| assess(p, task).reba)
}

/// `score` of the posture of every sample (empty when the DoFs are not the wsm human's).
fn per_posture<T>(postures: Postures<'_>, score: impl Fn(&RebaPosture) -> T) -> Vec<T> {
    let Some(dofs) = RebaDofs::new(postures.dof_names) else {
        return Vec::new();
    };
    postures
        .q
        .iter()
        .zip(postures.back_flexion)
        .map(|(q, &trunk)| score(&dofs.posture(q.get(7..).unwrap_or(&[]), trunk)))
        .collect()
}

/// Peak and time-weighted mean of a score series sampled at times `t` (each sample
/// holds until the next; the last one for the mean interval of the others).
pub fn peak_and_mean(t: &[f64], scores: &[u8]) -> (f64, f64) {
    let mut acc = RebaAccumulator::default();
    for (&t, &s) in t.iter().zip(scores) {
        acc.add(t, f64::from(s));
    }
    acc.peak_and_mean()
}

/// The trunk's continuous score against its flexion [deg] (extension negative):
/// breakpoints `(angle, score)`, linear between them, constant outside.
pub const TRUNK_RAMP: [(f64, f64); 6] = [
    (-20.0, 3.0),
    (-UPRIGHT_DEG, 2.0),
    (0.0, 1.0),
    (UPRIGHT_DEG, 2.0),
    (20.0, 3.0),
    (60.0, 4.0),
];
/// The neck's continuous score against its flexion (neutral band 0–20°, centre 10°; any
/// extension scores 2).
pub const NECK_RAMP: [(f64, f64); 3] = [(0.0, 2.0), (10.0, 1.0), (20.0, 2.0)];
/// The legs' knee increment against the flexion of the more flexed knee.
pub const KNEE_RAMP: [(f64, f64); 3] = [(0.0, 0.0), (30.0, 1.0), (60.0, 2.0)];
/// The upper arm's continuous score against the shoulder flexion (before adjustments).
pub const UPPER_ARM_RAMP: [(f64, f64); 5] = [
    (-20.0, 2.0),
    (0.0, 1.0),
    (20.0, 2.0),
    (45.0, 3.0),
    (90.0, 4.0),
];
/// The lower arm's continuous score against the elbow flexion (neutral band 60–100°,
/// centre 80°).
pub const LOWER_ARM_RAMP: [(f64, f64); 3] = [(60.0, 2.0), (80.0, 1.0), (100.0, 2.0)];
/// The wrist's continuous score against its flexion (before the deviation adjustment).
pub const WRIST_RAMP: [(f64, f64); 3] = [(-15.0, 2.0), (0.0, 1.0), (15.0, 2.0)];

/// The piecewise-linear function through `points` (increasing angles) at `x`: constant
/// before the first and after the last point; a NaN `x` gets the first point's value.
pub fn ramp(points: &[(f64, f64)], x: f64) -> f64 {
    let Some(&(x0, y0)) = points.first() else {
        return f64::NAN;
    };
    if x.is_nan() || x <= x0 {
        return y0;
    }
    for w in points.windows(2) {
        let ((xa, ya), (xb, yb)) = (w[0], w[1]);
        if x <= xb {
            return ya + (x - xa) / (xb - xa) * (yb - ya);
        }
    }
    points[points.len() - 1].1
}

/// A continuous +1 adjustment: 0 at (or below) 0°, linear to 1 at `threshold` (where the
/// discrete +1 starts), 1 beyond.
pub fn adjustment_ramp(angle: f64, threshold: f64) -> f64 {
    ramp(&[(0.0, 0.0), (threshold, 1.0)], angle)
}

/// The continuous body-part scores of `posture` (see the module doc), in the order
/// trunk, neck, legs, upper arm, lower arm, wrist.
pub fn continuous_parts(p: &RebaPosture) -> [f64; 6] {
    let trunk = ramp(&TRUNK_RAMP, p.trunk_flexion) + adjustment_ramp(p.trunk_twist, TWIST_DEG);
    let neck = ramp(&NECK_RAMP, p.neck_flexion) + adjustment_ramp(p.neck_twist, TWIST_DEG);
    let legs = if p.bilateral { 1.0 } else { 2.0 } + ramp(&KNEE_RAMP, p.knee_flexion);
    let abducted = adjustment_ramp(p.upper_arm_abduction, TWIST_DEG)
        .max(adjustment_ramp(p.upper_arm_rotation, 30.0));
    let upper_arm = (ramp(&UPPER_ARM_RAMP, p.upper_arm_flexion)
        + abducted
        + adjustment_ramp(p.shoulder_elevation, 10.0)
        - if p.arm_supported { 1.0 } else { 0.0 })
    .max(1.0);
    let lower_arm = ramp(&LOWER_ARM_RAMP, p.elbow_flexion);
    let wrist = ramp(&WRIST_RAMP, p.wrist_flexion) + adjustment_ramp(p.wrist_deviation, TWIST_DEG);
    [trunk, neck, legs, upper_arm, lower_arm, wrist]
}

/// A fractional 1-based table index `x` clamped to `[1, n]`: the two 0-based cells
/// around it and the weight of the second.
fn cell(x: f64, n: usize) -> (usize, usize, f64) {
    let x = if x.is_nan() {
        1.0
    } else {
        x.clamp(1.0, n as f64)
    };
    let i = ((x - 1.0).floor() as usize).min(n - 1);
    let j = (i + 1).min(n - 1);
    (i, j, x - 1.0 - i as f64)
}

/// Table `t` (`[i][j][k]`, 1-based scores) at fractional scores by trilinear
/// interpolation, every index clamped to the table.
fn trilinear<const I: usize, const J: usize, const K: usize>(
    t: &[[[u8; K]; J]; I],
    (x, y, z): (f64, f64, f64),
) -> f64 {
    let (i0, i1, wi) = cell(x, I);
    let (j0, j1, wj) = cell(y, J);
    let (k0, k1, wk) = cell(z, K);
    let mut v = 0.0;
    for (i, a) in [(i0, 1.0 - wi), (i1, wi)] {
        for (j, b) in [(j0, 1.0 - wj), (j1, wj)] {
            for (k, c) in [(k0, 1.0 - wk), (k1, wk)] {
                v += a * b * c * f64::from(t[i][j][k]);
            }
        }
    }
    v
}

/// Table C at fractional scores A and B by bilinear interpolation, clamped to the table.
fn bilinear(t: &[[u8; 12]; 12], a: f64, b: f64) -> f64 {
    let (i0, i1, wi) = cell(a, 12);
    let (j0, j1, wj) = cell(b, 12);
    let at = |i: usize, j: usize| f64::from(t[i][j]);
    (1.0 - wi) * ((1.0 - wj) * at(i0, j0) + wj * at(i0, j1))
        + wi * ((1.0 - wj) * at(i1, j0) + wj * at(i1, j1))
}

/// The continuous REBA of `posture` in `task` (module doc, "Continuous REBA"): in
/// [1, 15], never below [`assess`]'s score, equal to it where every angle is at a band
/// start.
pub fn assess_continuous(posture: &RebaPosture, task: &RebaTask) -> f64 {
    let t = tables();
    let [trunk, neck, legs, upper_arm, lower_arm, wrist] = continuous_parts(posture);
    let posture_a = trilinear(&t.table_a, (trunk, neck, legs));
    let posture_b = trilinear(&t.table_b, (upper_arm, lower_arm, wrist));
    let kg = if task.load_kg.is_finite() {
        task.load_kg.max(0.0)
    } else {
        0.0
    };
    let load = f64::from(load_score(kg, task.shock));
    let score_a = (posture_a + load).min(12.0);
    let score_b = (posture_b + f64::from(task.coupling.min(3))).min(12.0);
    bilinear(&t.table_c, score_a, score_b) + f64::from(task.activity.min(3))
}

/// The continuous REBA ([`assess_continuous`]) of every sample of a simulated behaviour,
/// as [`reba_series`]; empty when the DoFs are not the wsm human's.
pub fn reba_continuous_series(postures: Postures<'_>, task: &RebaTask) -> Vec<f64> {
    per_posture(postures, |p| assess_continuous(p, task))
}

/// Peak and time-weighted mean of the continuous scores `scores` sampled at times `t`,
/// as [`peak_and_mean`].
pub fn peak_and_mean_continuous(t: &[f64], scores: &[f64]) -> (f64, f64) {
    let mut acc = RebaAccumulator::default();
    for (&t, &s) in t.iter().zip(scores) {
        acc.add(t, s);
    }
    acc.peak_and_mean()
}

/// Peak and time-weighted mean of a score series, accumulated sample by sample (no
/// storage): each sample holds until the next, the last one counts for the peak only
/// (the mean of a single sample is that sample; NaN when there is none).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RebaAccumulator {
    n: usize,
    peak: f64,
    /// The previous sample (time, score).
    last: (f64, f64),
    area: f64,
    span: f64,
}

impl RebaAccumulator {
    /// Adds the score `score` sampled at time `t` (after the previous sample's time).
    pub fn add(&mut self, t: f64, score: f64) {
        if self.n == 0 {
            self.peak = score;
        } else {
            let dt = t - self.last.0;
            self.area += self.last.1 * dt;
            self.span += dt;
            self.peak = self.peak.max(score);
        }
        self.last = (t, score);
        self.n += 1;
    }

    /// `(peak, time-weighted mean)`; NaN for both when no sample was added.
    pub fn peak_and_mean(&self) -> (f64, f64) {
        match self.n {
            0 => (f64::NAN, f64::NAN),
            1 => (self.peak, self.last.1),
            _ if self.span > 0.0 => (self.peak, self.area / self.span),
            _ => (self.peak, self.peak),
        }
    }
}

/// The REBA of one evaluation, summarised over its samples (every
/// `simulation.record_every` control steps): NaN when no sample was taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RebaSummary {
    /// Largest discrete REBA score ([`assess`]).
    pub peak: f64,
    /// Time-weighted mean of the discrete score.
    pub mean: f64,
    /// Largest continuous REBA ([`assess_continuous`]).
    pub continuous_peak: f64,
    /// Time-weighted mean of the continuous REBA.
    pub continuous_mean: f64,
}

impl Default for RebaSummary {
    /// No sample: every value NaN.
    fn default() -> Self {
        RebaSummary {
            peak: f64::NAN,
            mean: f64::NAN,
            continuous_peak: f64::NAN,
            continuous_mean: f64::NAN,
        }
    }
}

/// Both REBA variants of the postures of an evaluation, sampled one at a time
/// ([`RebaSampler::add`]) and summarised ([`RebaSampler::summary`]); the DoF indices
/// are looked up once.
#[derive(Debug, Clone)]
pub struct RebaSampler {
    dofs: Option<RebaDofs>,
    task: RebaTask,
    discrete: RebaAccumulator,
    continuous: RebaAccumulator,
}

impl RebaSampler {
    /// A sampler for the actuated DoFs named `dof_names` in `task` (samples are ignored
    /// when the DoFs are not the wsm human's).
    pub fn new(dof_names: &[String], task: RebaTask) -> Self {
        RebaSampler {
            dofs: RebaDofs::new(dof_names),
            task,
            discrete: RebaAccumulator::default(),
            continuous: RebaAccumulator::default(),
        }
    }

    /// Adds the posture of actuated joint coordinates `q` [rad] with trunk flexion
    /// `trunk_flexion` [deg] at time `t` [s].
    pub fn add(&mut self, t: f64, q: &[f64], trunk_flexion: f64) {
        let Some(dofs) = &self.dofs else {
            return;
        };
        let p = dofs.posture(q, trunk_flexion);
        self.discrete.add(t, f64::from(assess(&p, &self.task).reba));
        self.continuous.add(t, assess_continuous(&p, &self.task));
    }

    /// Peak and time-weighted mean of both variants over the samples so far.
    pub fn summary(&self) -> RebaSummary {
        let (peak, mean) = self.discrete.peak_and_mean();
        let (continuous_peak, continuous_mean) = self.continuous.peak_and_mean();
        RebaSummary {
            peak,
            mean,
            continuous_peak,
            continuous_mean,
        }
    }
}
