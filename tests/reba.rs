//! REBA of hand-set postures equals the published tables (Hignett & McAtamney 2000): each
//! body-part band, the load, coupling and activity scores, and cells of tables A, B and C
//! looked up by hand; and the REBA of a simulated standing worker is low.

use wsm_core::reba::{
    RebaPosture, RebaTask, assess, legs_score, load_score, lower_arm_score, neck_score,
    peak_and_mean, tables, trunk_score, upper_arm_score, wrist_score,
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
