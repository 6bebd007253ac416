//! REBA of hand-set postures equals the published tables (Hignett & McAtamney 2000): each
//! body-part band, the load, coupling and activity scores, and cells of tables A, B and C
//! looked up by hand; and the REBA of a simulated standing worker is low. The continuous
//! variant equals the discrete REBA where every angle is at a band start, has no jump,
//! lies in 1–15 and never below the discrete score.

use wsm_core::reba::{
    RebaAccumulator, RebaPosture, RebaSampler, RebaTask, assess, assess_continuous,
    continuous_parts, legs_score, load_score, lower_arm_score, neck_score, peak_and_mean,
    peak_and_mean_continuous, tables, trunk_score, upper_arm_score, wrist_score,
};

/// A neutral standing posture: every body-part score 1 (elbow at 80°).
fn neutral() -> RebaPosture {
    RebaPosture {
        bilateral: true,
        elbow_flexion: 80.0,
        neck_flexion: 10.0,
        ..RebaPosture::default()
    }
}

#[test]
fn the_tables_have_the_published_shape_and_cells() {
    let t = tables();
    assert!(t.source.contains("Hignett") && t.source.contains("2000"));
    // Table A: trunk 1 neck 1 legs 1 → 1; trunk 5 neck 3 legs 4 → 9; trunk 3 neck 2 legs 2 → 5.
    assert_eq!(t.table_a[0][0][0], 1);
    assert_eq!(t.table_a[4][2][3], 9);
    assert_eq!(t.table_a[2][1][1], 5);
    assert_eq!(t.table_a[0][2], [3, 3, 5, 6]);
    // Table B: upper arm 1 lower arm 1 wrist 1 → 1; 6/2/3 → 9; 4/2/3 → 7.
    assert_eq!(t.table_b[0][0][0], 1);
    assert_eq!(t.table_b[5][1][2], 9);
    assert_eq!(t.table_b[3][1][2], 7);
    // Table C: (1,1) → 1, (12,12) → 12, (6,9) → 10, (4,5) → 5; monotone in both scores.
    assert_eq!(t.table_c[0][0], 1);
    assert_eq!(t.table_c[11][11], 12);
    assert_eq!(t.table_c[5][8], 10);
    assert_eq!(t.table_c[3][4], 5);
    for a in 0..12 {
        for b in 0..12 {
            if a > 0 {
                assert!(t.table_c[a][b] >= t.table_c[a - 1][b]);
            }
            if b > 0 {
                assert!(t.table_c[a][b] >= t.table_c[a][b - 1]);
            }
        }
    }
}

#[test]
fn body_part_bands() {
    // Trunk: upright 1, 0–20° either way 2, 20–60° flexion or > 20° extension 3, > 60° 4.
    assert_eq!(trunk_score(0.0, 0.0), 1);
    assert_eq!(trunk_score(15.0, 0.0), 2);
    assert_eq!(trunk_score(-15.0, 0.0), 2);
    assert_eq!(trunk_score(45.0, 0.0), 3);
    assert_eq!(trunk_score(-30.0, 0.0), 3);
    assert_eq!(trunk_score(75.0, 0.0), 4);
    assert_eq!(trunk_score(75.0, 25.0), 5);
    // Neck: 0–20° flexion 1, > 20° or extension 2, +1 twisted.
    assert_eq!(neck_score(10.0, 0.0), 1);
    assert_eq!(neck_score(30.0, 0.0), 2);
    assert_eq!(neck_score(-5.0, 0.0), 2);
    assert_eq!(neck_score(30.0, 20.0), 3);
    // Legs: bilateral 1 / unilateral 2, knees 30–60° +1, > 60° +2.
    assert_eq!(legs_score(true, 10.0), 1);
    assert_eq!(legs_score(true, 45.0), 2);
    assert_eq!(legs_score(false, 70.0), 4);
    // Upper arm: ±20° 1, extension > 20° or 20–45° 2, 45–90° 3, > 90° 4, adjustments.
    let arm = |f: f64, abd: f64, elev: f64, sup: bool| {
        upper_arm_score(&RebaPosture {
            upper_arm_flexion: f,
            upper_arm_abduction: abd,
            shoulder_elevation: elev,
            arm_supported: sup,
            ..RebaPosture::default()
        })
    };
    assert_eq!(arm(10.0, 0.0, 0.0, false), 1);
    assert_eq!(arm(-30.0, 0.0, 0.0, false), 2);
    assert_eq!(arm(30.0, 0.0, 0.0, false), 2);
    assert_eq!(arm(60.0, 0.0, 0.0, false), 3);
    assert_eq!(arm(120.0, 0.0, 0.0, false), 4);
    assert_eq!(arm(120.0, 30.0, 20.0, false), 6);
    assert_eq!(arm(10.0, 0.0, 0.0, true), 1, "never below 1");
    assert_eq!(arm(60.0, 0.0, 0.0, true), 2);
    // Lower arm: 60–100° 1, else 2. Wrist: ±15° 1, beyond 2, +1 deviated.
    assert_eq!(lower_arm_score(80.0), 1);
    assert_eq!(lower_arm_score(30.0), 2);
    assert_eq!(lower_arm_score(120.0), 2);
    assert_eq!(wrist_score(10.0, 0.0), 1);
    assert_eq!(wrist_score(-25.0, 0.0), 2);
    assert_eq!(wrist_score(-25.0, 15.0), 3);
    // Load: < 5 kg 0, 5–10 kg 1, > 10 kg 2, +1 shock.
    assert_eq!(load_score(2.0, false), 0);
    assert_eq!(load_score(7.0, false), 1);
    assert_eq!(load_score(12.0, true), 3);
}

/// (posture, task, expected trunk, neck, legs, upper arm, lower arm, wrist, REBA),
/// the REBA worked by hand through tables A, B and C.
#[test]
// long: one table of 16 postures, each with its hand-worked scores.
fn whole_assessments_equal_the_tables_worked_by_hand() {
    let n = neutral();
    let task = RebaTask::default();
    let cases: Vec<(RebaPosture, RebaTask, [u8; 7])> = vec![
        // 1. Neutral: A = T(1,1,1) = 1, B = T(1,1,1) = 1, C(1,1) = 1.
        (n, task, [1, 1, 1, 1, 1, 1, 1]),
        // 2. Trunk 45°: A = T(3,1,1) = 2; C(2,1) = 1.
        (
            RebaPosture {
                trunk_flexion: 45.0,
                ..n
            },
            task,
            [3, 1, 1, 1, 1, 1, 1],
        ),
        // 3. Trunk 75° twisted, neck 30°: A = T(5,2,1) = 6; C(6,1) = 6.
        (
            RebaPosture {
                trunk_flexion: 75.0,
                trunk_twist: 20.0,
                neck_flexion: 30.0,
                ..n
            },
            task,
            [5, 2, 1, 1, 1, 1, 6],
        ),
        // 4. Knees 70°: legs 3; A = T(1,1,3) = 3; C(3,1) = 2.
        (
            RebaPosture {
                knee_flexion: 70.0,
                ..n
            },
            task,
            [1, 1, 3, 1, 1, 1, 2],
        ),
        // 5. Arm raised 120°, abducted: UA 5; B = T(5,1,1) = 6; C(1,6) = 3.
        (
            RebaPosture {
                upper_arm_flexion: 120.0,
                upper_arm_abduction: 30.0,
                ..n
            },
            task,
            [1, 1, 1, 5, 1, 1, 3],
        ),
        // 6. Elbow 30°, wrist 25° deviated: LA 2, W 3; B = T(1,2,3) = 3; C(1,3) = 1.
        (
            RebaPosture {
                elbow_flexion: 30.0,
                wrist_flexion: 25.0,
                wrist_deviation: 15.0,
                ..n
            },
            task,
            [1, 1, 1, 1, 2, 3, 1],
        ),
        // 7. Load 12 kg with shock: load 3; A = 1 + 3 = 4; C(4,1) = 3.
        (
            n,
            RebaTask {
                load_kg: 12.0,
                shock: true,
                ..task
            },
            [1, 1, 1, 1, 1, 1, 3],
        ),
        // 8. Poor coupling: B = 1 + 2 = 3; C(1,3) = 1.
        (
            n,
            RebaTask {
                coupling: 2,
                ..task
            },
            [1, 1, 1, 1, 1, 1, 1],
        ),
        // 9. Activity +2: C(1,1) + 2 = 3.
        (
            n,
            RebaTask {
                activity: 2,
                ..task
            },
            [1, 1, 1, 1, 1, 1, 3],
        ),
        // 10. Trunk 30°, neck 25°, knees 40°: T(3,2,2) = 5; arm 60°: T(3,1,1) = 3;
        //     C(5,3) = 4.
        (
            RebaPosture {
                trunk_flexion: 30.0,
                neck_flexion: 25.0,
                knee_flexion: 40.0,
                upper_arm_flexion: 60.0,
                ..n
            },
            task,
            [3, 2, 2, 3, 1, 1, 4],
        ),
        // 11. Everything at its worst (unilateral, knees 90°, trunk 80° twisted, neck
        //     extended and twisted, arm 150° abducted raised, elbow 10°, wrist 40°
        //     deviated), 15 kg with shock, unacceptable coupling, activity 3:
        //     A = T(5,3,4) = 9 + 3 = 12, B = T(6,2,3) = 9 + 3 = 12, C(12,12) = 12, + 3.
        (
            RebaPosture {
                trunk_flexion: 80.0,
                trunk_twist: 30.0,
                neck_flexion: -10.0,
                neck_twist: 30.0,
                knee_flexion: 90.0,
                bilateral: false,
                upper_arm_flexion: 150.0,
                upper_arm_abduction: 40.0,
                upper_arm_rotation: 40.0,
                shoulder_elevation: 20.0,
                arm_supported: false,
                elbow_flexion: 10.0,
                wrist_flexion: 40.0,
                wrist_deviation: 20.0,
            },
            RebaTask {
                load_kg: 15.0,
                shock: true,
                coupling: 3,
                activity: 3,
            },
            [5, 3, 4, 6, 2, 3, 15],
        ),
        // 12. Trunk extended 25°, neck extended: T(3,2,1) = 4; C(4,1) = 3.
        (
            RebaPosture {
                trunk_flexion: -25.0,
                neck_flexion: -10.0,
                ..n
            },
            task,
            [3, 2, 1, 1, 1, 1, 3],
        ),
        // 13. Screw driving at shoulder height: trunk 15°, arm 80°, elbow 90°, wrist 20°,
        //     2 kg tool: A = T(2,1,1) = 2, B = T(3,1,2) = 4; C(2,4) = 3.
        (
            RebaPosture {
                trunk_flexion: 15.0,
                upper_arm_flexion: 80.0,
                elbow_flexion: 90.0,
                wrist_flexion: 20.0,
                ..n
            },
            RebaTask {
                load_kg: 2.0,
                ..task
            },
            [2, 1, 1, 3, 1, 2, 3],
        ),
        // 14. Reaching far: trunk 50°, arm 100° raised shoulder, elbow 150°: A = T(3,1,1)
        //     = 2, UA 5, B = T(5,2,1) = 7; C(2,7) = 5.
        (
            RebaPosture {
                trunk_flexion: 50.0,
                upper_arm_flexion: 100.0,
                shoulder_elevation: 15.0,
                elbow_flexion: 150.0,
                ..n
            },
            task,
            [3, 1, 1, 5, 2, 1, 5],
        ),
        // 15. Load 7 kg, trunk 65°, knees 35°: A = T(4,1,2) = 5 + 1 = 6; C(6,1) = 6.
        (
            RebaPosture {
                trunk_flexion: 65.0,
                knee_flexion: 35.0,
                ..n
            },
            RebaTask {
                load_kg: 7.0,
                ..task
            },
            [4, 1, 2, 1, 1, 1, 6],
        ),
        // 16. Arm supported at 60°: UA 2, B = T(2,1,1) = 1; C(1,1) = 1.
        (
            RebaPosture {
                upper_arm_flexion: 60.0,
                arm_supported: true,
                ..n
            },
            task,
            [1, 1, 1, 2, 1, 1, 1],
        ),
    ];
    assert!(cases.len() >= 15);
    for (i, (p, t, want)) in cases.iter().enumerate() {
        let s = assess(p, t);
        let got = [
            s.trunk,
            s.neck,
            s.legs,
            s.upper_arm,
            s.lower_arm,
            s.wrist,
            s.reba,
        ];
        assert_eq!(got, *want, "case {}: {s:?}", i + 1);
    }
}

#[test]
fn peak_and_time_weighted_mean() {
    let t = [0.0, 1.0, 3.0, 4.0];
    let s = [2, 4, 1, 9];
    // (2·1 + 4·2 + 1·1) / 4 = 2.75; the last sample only counts for the peak.
    assert_eq!(peak_and_mean(&t, &s), (9.0, 2.75));
    assert!(peak_and_mean(&[], &[]).0.is_nan());
}

/// A small deterministic generator (SplitMix64) for the sampled postures.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, v: &[T]) -> T {
        v[(self.next() % v.len() as u64) as usize]
    }
    fn task(&mut self) -> RebaTask {
        RebaTask {
            load_kg: self.pick(&[0.0, 2.0, 7.0, 12.0]),
            shock: self.next().is_multiple_of(2),
            coupling: self.pick(&[0, 1, 2, 3]),
            activity: self.pick(&[0, 1, 2, 3]),
        }
    }
}

/// How far past a band edge its band starts in these tests [deg] (the discrete bands
/// include their upper edge, so the next band starts just past it): the continuous score
/// there is the band's score to ~1e-9.
const IN: f64 = 1e-9;

#[test]
// long: a table of hand-set postures, then the sampled combinations of band starts.
fn continuous_reba_equals_the_discrete_at_band_starts() {
    let task = RebaTask::default();
    // Hand-set postures whose every angle is at a band start: the neutral angles (trunk 0,
    // neck 10°, elbow 80°), just past an edge, or past the last edge.
    let n = neutral();
    let hand_set = [
        n,
        // Trunk just past 20° (3), neck just past 20° (2), knees at 30° (legs 2).
        RebaPosture {
            trunk_flexion: 20.0 + IN,
            neck_flexion: 20.0 + IN,
            knee_flexion: 30.0,
            ..n
        },
        // Trunk 75° twisted 20°, neck 30°: case 3 of the hand-worked table (REBA 6).
        RebaPosture {
            trunk_flexion: 75.0,
            trunk_twist: 20.0,
            neck_flexion: 30.0,
            ..n
        },
        // Arm just past 90° and abducted 30°, elbow just past 100°, wrist just past 15°
        // and deviated 15°.
        RebaPosture {
            upper_arm_flexion: 90.0 + IN,
            upper_arm_abduction: 30.0,
            elbow_flexion: 100.0 + IN,
            wrist_flexion: -15.0 - IN,
            wrist_deviation: 15.0,
            ..n
        },
        // Case 11: everything at its worst (REBA 15).
        RebaPosture {
            trunk_flexion: 80.0,
            trunk_twist: 30.0,
            neck_flexion: -10.0,
            neck_twist: 30.0,
            knee_flexion: 90.0,
            bilateral: false,
            upper_arm_flexion: 150.0,
            upper_arm_abduction: 40.0,
            upper_arm_rotation: 40.0,
            shoulder_elevation: 20.0,
            arm_supported: false,
            elbow_flexion: 10.0,
            wrist_flexion: 40.0,
            wrist_deviation: 20.0,
        },
        // Trunk extended past 5° (2), elbow below 60° (2), supported arm just past 45°.
        RebaPosture {
            trunk_flexion: -5.0 - IN,
            elbow_flexion: 60.0 - IN,
            upper_arm_flexion: 45.0 + IN,
            arm_supported: true,
            ..n
        },
    ];
    for (i, p) in hand_set.iter().enumerate() {
        let d = assess(p, &task).reba as f64;
        let c = assess_continuous(p, &task);
        assert!((c - d).abs() < 1e-6, "posture {i}: {c} vs {d}");
    }
    assert_eq!(assess_continuous(&hand_set[0], &task), 1.0);
    assert_eq!(
        assess(&hand_set[4], &task).reba,
        11,
        "A = T(5,3,4) = 9, B = T(6,2,3) = 9"
    );
    // Every combination of band starts (sampled), in every task.
    let trunk = [
        0.0,
        5.0 + IN,
        20.0 + IN,
        60.0 + IN,
        80.0,
        -5.0 - IN,
        -20.0 - IN,
    ];
    let neck = [10.0, 20.0 + IN, -IN, -30.0];
    let knee = [0.0, 30.0, 60.0 + IN, 100.0];
    let arm = [0.0, 20.0 + IN, 45.0 + IN, 90.0 + IN, -20.0 - IN, 170.0];
    let elbow = [80.0, 100.0 + IN, 60.0 - IN, 0.0];
    let wrist = [0.0, 15.0 + IN, -15.0 - IN];
    let adjust = [0.0, 10.0 + IN, 45.0];
    let rotation = [0.0, 30.0 + IN, 60.0];
    let mut rng = Rng(17);
    for k in 0..2000 {
        let p = RebaPosture {
            trunk_flexion: rng.pick(&trunk),
            trunk_twist: rng.pick(&adjust),
            neck_flexion: rng.pick(&neck),
            neck_twist: rng.pick(&adjust),
            knee_flexion: rng.pick(&knee),
            bilateral: rng.next().is_multiple_of(2),
            upper_arm_flexion: rng.pick(&arm),
            upper_arm_abduction: rng.pick(&adjust),
            upper_arm_rotation: rng.pick(&rotation),
            shoulder_elevation: rng.pick(&adjust),
            arm_supported: rng.next().is_multiple_of(2),
            elbow_flexion: rng.pick(&elbow),
            wrist_flexion: rng.pick(&wrist),
            wrist_deviation: rng.pick(&adjust),
        };
        let t = rng.task();
        let d = assess(&p, &t);
        let c = assess_continuous(&p, &t);
        assert!(
            (c - d.reba as f64).abs() < 1e-6,
            "sample {k}: {c} vs {d:?} for {p:?}"
        );
        let parts = continuous_parts(&p);
        let discrete = [d.trunk, d.neck, d.legs, d.upper_arm, d.lower_arm, d.wrist];
        for (x, y) in parts.iter().zip(discrete) {
            assert!(
                (x - y as f64).abs() < 1e-6,
                "sample {k}: {parts:?} vs {d:?}"
            );
        }
    }
}

/// The angle fields of a posture, each with a setter.
type Field = (&'static str, fn(&mut RebaPosture, f64));

const FIELDS: [Field; 13] = [
    ("trunk flexion", |p, x| p.trunk_flexion = x),
    ("trunk twist", |p, x| p.trunk_twist = x),
    ("neck flexion", |p, x| p.neck_flexion = x),
    ("neck twist", |p, x| p.neck_twist = x),
    ("knee flexion", |p, x| p.knee_flexion = x),
    ("upper-arm flexion", |p, x| p.upper_arm_flexion = x),
    ("upper-arm abduction", |p, x| p.upper_arm_abduction = x),
    ("upper-arm rotation", |p, x| p.upper_arm_rotation = x),
    ("shoulder elevation", |p, x| p.shoulder_elevation = x),
    ("elbow flexion", |p, x| p.elbow_flexion = x),
    ("wrist flexion", |p, x| p.wrist_flexion = x),
    ("wrist deviation", |p, x| p.wrist_deviation = x),
    ("trunk flexion (twisted)", |p, x| {
        p.trunk_flexion = x;
        p.trunk_twist = 15.0;
    }),
];

#[test]
fn continuous_reba_has_no_jump_across_any_band_edge() {
    // Each angle swept over −40…160° in 0.01° steps (every band edge of every part lies
    // inside) from three base postures and tasks: no step moves the continuous REBA by
    // more than 0.05, while the discrete REBA jumps by whole points.
    let bases = [
        (neutral(), RebaTask::default()),
        (
            RebaPosture {
                trunk_flexion: 30.0,
                neck_flexion: 25.0,
                knee_flexion: 40.0,
                upper_arm_flexion: 60.0,
                elbow_flexion: 110.0,
                wrist_flexion: 20.0,
                ..neutral()
            },
            RebaTask {
                load_kg: 7.0,
                coupling: 1,
                ..RebaTask::default()
            },
        ),
        (
            RebaPosture {
                trunk_flexion: 70.0,
                trunk_twist: 20.0,
                neck_flexion: -10.0,
                knee_flexion: 70.0,
                bilateral: false,
                upper_arm_flexion: 100.0,
                upper_arm_abduction: 20.0,
                elbow_flexion: 30.0,
                wrist_flexion: 30.0,
                wrist_deviation: 20.0,
                ..neutral()
            },
            RebaTask {
                load_kg: 12.0,
                shock: true,
                coupling: 2,
                activity: 1,
            },
        ),
    ];
    let (mut largest_step, mut largest_discrete_jump) = (0.0_f64, 0.0_f64);
    for (base, task) in &bases {
        for (name, set) in FIELDS {
            let at = |x: f64| {
                let mut p = *base;
                set(&mut p, x);
                (
                    assess_continuous(&p, task),
                    f64::from(assess(&p, task).reba),
                )
            };
            let (mut prev, mut prev_d) = at(-40.0);
            for k in 1..=20_000 {
                let x = -40.0 + 0.01 * k as f64;
                let (c, d) = at(x);
                assert!(
                    (c - prev).abs() <= 0.05,
                    "{name}: {prev} → {c} at {x:.2}° from {base:?}"
                );
                largest_step = largest_step.max((c - prev).abs());
                largest_discrete_jump = largest_discrete_jump.max((d - prev_d).abs());
                (prev, prev_d) = (c, d);
            }
        }
    }
    eprintln!("largest 0.01° step: continuous {largest_step}, discrete {largest_discrete_jump}");
    assert!(largest_discrete_jump >= 1.0, "{largest_discrete_jump}");
}

#[test]
fn continuous_reba_lies_in_1_to_15_and_never_below_the_discrete() {
    // Tables A and B, like C, never decrease along an index: what keeps the interpolated
    // score at or above the discrete one.
    let t = tables();
    for i in 0..5 {
        for j in 0..3 {
            for k in 0..4 {
                let v = t.table_a[i][j][k];
                assert!(i == 0 || t.table_a[i - 1][j][k] <= v);
                assert!(j == 0 || t.table_a[i][j - 1][k] <= v);
                assert!(k == 0 || t.table_a[i][j][k - 1] <= v);
            }
        }
    }
    for i in 0..6 {
        for j in 0..2 {
            for k in 0..3 {
                let v = t.table_b[i][j][k];
                assert!(i == 0 || t.table_b[i - 1][j][k] <= v);
                assert!(j == 0 || t.table_b[i][j - 1][k] <= v);
                assert!(k == 0 || t.table_b[i][j][k - 1] <= v);
            }
        }
    }
    let mut rng = Rng(2026);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..20_000 {
        // Near neutral, moderate or anywhere.
        let r = rng.pick(&[10.0, 45.0, 180.0]);
        let mut a = || rng.uniform(-r, r);
        let p = RebaPosture {
            trunk_flexion: a(),
            trunk_twist: a().abs(),
            neck_flexion: a(),
            neck_twist: a().abs(),
            knee_flexion: a(),
            bilateral: true,
            upper_arm_flexion: a(),
            upper_arm_abduction: a(),
            upper_arm_rotation: a().abs(),
            shoulder_elevation: a(),
            arm_supported: false,
            elbow_flexion: a(),
            wrist_flexion: a(),
            wrist_deviation: a().abs(),
        };
        let p = RebaPosture {
            bilateral: rng.next().is_multiple_of(2),
            arm_supported: rng.next().is_multiple_of(2),
            ..p
        };
        let task = rng.task();
        let c = assess_continuous(&p, &task);
        let d = f64::from(assess(&p, &task).reba);
        assert!((1.0..=15.0).contains(&c), "sample {k}: {c} for {p:?}");
        assert!(c >= d - 1e-9, "sample {k}: continuous {c} < discrete {d}");
        (lo, hi) = (lo.min(c), hi.max(c));
    }
    assert!(
        lo < 3.0 && hi == 15.0,
        "the samples span the scale: {lo}..{hi}"
    );
    // A posture of NaN angles still scores (as neutral angles would, at the first point).
    let nan = RebaPosture {
        trunk_flexion: f64::NAN,
        ..neutral()
    };
    assert!((1.0..=15.0).contains(&assess_continuous(&nan, &RebaTask::default())));
}

#[test]
fn the_accumulator_gives_the_peak_and_time_weighted_mean_of_the_series() {
    let t = [0.0, 1.0, 3.0, 4.0];
    let s = [2u8, 4, 1, 9];
    let mut acc = RebaAccumulator::default();
    assert!(acc.peak_and_mean().0.is_nan() && acc.peak_and_mean().1.is_nan());
    acc.add(0.0, 2.0);
    assert_eq!(acc.peak_and_mean(), (2.0, 2.0), "one sample");
    for (&t, &s) in t.iter().zip(&s).skip(1) {
        acc.add(t, f64::from(s));
    }
    assert_eq!(acc.peak_and_mean(), peak_and_mean(&t, &s));
    assert_eq!(
        peak_and_mean_continuous(&t, &[2.0, 4.5, 1.0, 9.25]),
        (9.25, (2.0 + 4.5 * 2.0 + 1.0) / 4.0)
    );
    // Not the wsm human's DoFs: the samples are ignored.
    let mut sampler = RebaSampler::new(&["a".to_string()], RebaTask::default());
    sampler.add(0.0, &[0.0], 0.0);
    let summary = sampler.summary();
    assert!(summary.peak.is_nan() && summary.continuous_mean.is_nan());
}
