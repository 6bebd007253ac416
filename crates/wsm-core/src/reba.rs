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

use std::sync::OnceLock;

use serde::Deserialize;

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
        toml::from_str(include_str!("../../../assets/reba/tables.toml"))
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

/// The REBA score of every sample of a simulated behaviour (`q` of the series: 7 root
/// coordinates then the actuated DoFs named `dof_names`), with the tool's `load_kg`.
/// Empty when the DoFs are not the wsm human's.
pub fn reba_series(ts: &crate::activity::series::TimeSeries, task: &RebaTask) -> Vec<u8> {
    let Some(dofs) = RebaDofs::new(&ts.dof_names) else {
        return Vec::new();
    };
    ts.q.iter()
        .zip(&ts.back_flexion)
        .map(|(q, &trunk)| {
            let actuated = q.get(7..).unwrap_or(&[]);
            assess(&dofs.posture(actuated, trunk), task).reba
        })
        .collect()
}

/// Peak and time-weighted mean of a score series sampled at times `t` (each sample
/// holds until the next; the last one for the mean interval of the others).
pub fn peak_and_mean(t: &[f64], scores: &[u8]) -> (f64, f64) {
    let n = t.len().min(scores.len());
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let peak = scores[..n].iter().copied().max().unwrap_or(0) as f64;
    if n == 1 {
        return (peak, scores[0] as f64);
    }
    let (mut area, mut span) = (0.0, 0.0);
    for k in 0..n - 1 {
        let dt = t[k + 1] - t[k];
        area += scores[k] as f64 * dt;
        span += dt;
    }
    (peak, if span > 0.0 { area / span } else { peak })
}
