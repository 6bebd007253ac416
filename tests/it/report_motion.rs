//! The motion the report's viewer plays (issue #34): a kept motion holds the simulation's
//! joint angles — the tool tip recomputed with dhm's forward kinematics from the stored,
//! quantised, file-round-tripped angles lands within 1 mm of the tip the simulation
//! recorded, frame after frame, while the tip travels tens of centimetres.
//! Run with `cargo test --release --test it report_motion`.

use wsm_core::recording::evaluate_and_record;
use wsm_core::report::motion::{self, CellMotion, HAND_BODY};
use wsm_core::scenario::Scenario;

/// A hand-tuned behaviour for the 1.75 m / BMI 24 worker on scenario B (as tests/activity.rs).
const HAND_TUNED: &str = "posture_gain=250,hand_gain=6000,torque_weight=1,\
     feet_x_root=0.25,feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,\
     legs_posture_weight=10";

#[test]
fn a_kept_frame_gives_the_simulated_tool_tip_through_dhm() {
    let mut s =
        Scenario::from_file(std::path::Path::new("assets/scenario_b.toml")).expect("scenario B");
    // A short timeline: the grasp, the approach and the first hole are what matters here.
    s.timeline.hold = 0.5;
    s.timeline.transfer = 0.5;
    let morph = dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap();
    let phys = s.search.parse_params(HAND_TUNED).unwrap();
    let mut params = s.controller.clone();
    params.set_optimised_physical(&phys);
    let outcome = evaluate_and_record(&s, &morph, &params, true, None).unwrap();
    let ts = outcome.series.expect("series");
    let grasp = motion::grasp_time(&s);
    let kept = CellMotion::from_series(0, phys.to_vec(), &ts, s.tool.mass, grasp).unwrap();
    assert!(
        (kept.dt - 1.0 / motion::RATE_HZ).abs() < 1e-9,
        "dt {}",
        kept.dt
    );
    assert!(kept.hand_to_tool.is_some(), "the tool was grasped");
    // Through the file, as the report reads it.
    let dir = std::env::temp_dir().join(format!("wsm-motion-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(motion::MOTIONS);
    let bytes = motion::write_motions(
        &file,
        &motion::Motions {
            rate_hz: motion::RATE_HZ,
            cells: vec![kept.clone()],
        },
    )
    .unwrap();
    let back = motion::read_motions(&file).unwrap().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(back.cells[0], kept);
    eprintln!("{} frames kept in {bytes} bytes", kept.frames());
    let cm = &back.cells[0];

    let model = dhm::build_human(&morph).unwrap();
    let mut data = dhm::Data::new(&model);
    let hand = model.frame_id(HAND_BODY).unwrap();
    let tip = nalgebra::Point3::from(nalgebra::Vector3::from(s.tool.tip_offset));
    let (mut worst, mut checked) = (0.0f64, 0);
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for k in 0..cm.frames() {
        let t = cm.time(k);
        if t <= grasp + 0.05 {
            continue;
        }
        let i =
            ts.t.iter()
                .position(|&x| (x - t).abs() < 1e-9)
                .expect("a kept sample");
        dhm::forward_kinematics(&model, &mut data, &cm.configuration(k));
        let hand_pose = dhm::frame_placement(&model, &data, hand);
        let ours = cm.tool_pose(k, &hand_pose) * tip;
        let simulated = ts.tool_pose[i] * tip;
        worst = worst.max((ours - simulated).norm());
        for c in 0..3 {
            lo[c] = lo[c].min(simulated[c]);
            hi[c] = hi[c].max(simulated[c]);
        }
        checked += 1;
    }
    let travel = (0..3).map(|c| hi[c] - lo[c]).fold(0.0, f64::max);
    eprintln!(
        "{checked} frames after the grasp: worst tool-tip difference {:.3} mm, tip travel {:.0} mm",
        worst * 1e3,
        travel * 1e3
    );
    assert!(checked >= 40, "{checked} frames after the grasp");
    assert!(travel > 0.1, "the tip moved only {travel} m");
    assert!(worst < 1e-3, "tool tip {} mm off", worst * 1e3);
}
