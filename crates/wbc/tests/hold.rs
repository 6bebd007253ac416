//! The (1.75 m, BMI 24) human holds the N-pose for 5 s on the rigid-contact plant.

mod common;

#[test]
fn holds_n_pose_for_five_seconds() {
    let mut sim = common::Sim::new(1.75, 24.0, None);
    let c0 = sim.com();
    let mut drift: f64 = 0.0;
    for _ in 0..(5.0 / common::DT) as usize {
        sim.step();
        let c = sim.com();
        drift = drift.max((c - c0).xy().norm());
    }
    println!(
        "CoM drift {drift:.2e} m, worst dynamics residual {:.1e}, wrench {:.1e}, |τ|/τmax {:.3}",
        sim.worst_dynamics, sim.worst_wrench, sim.worst_torque_ratio
    );
    assert!(drift < 0.01, "CoM drifted {drift} m");
    // Standing still the pelvis stays where it was.
    assert!((sim.q[2] - sim.model.neutral[2]).abs() < 0.01);
}
