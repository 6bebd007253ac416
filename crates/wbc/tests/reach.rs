//! From the N-pose the right hand reaches 35 cm ahead and 10 cm up along a minimum-jerk
//! reference (1.5 s, then 1 s hold): final error < 1 cm and < 3°, for the smallest, the
//! reference and the largest human, with the default (search-centre) parameters.

mod common;

use nalgebra::Vector3;

fn reach(h: f64, bmi: f64) {
    let mut sim = common::Sim::new(h, bmi, Some(wbc::ControllerParams::default()));
    let (ep, er) = sim.reach(Vector3::new(0.35, 0.0, 0.10), 1.5, 1.0);
    let it = &sim.iterations;
    println!(
        "({h}, {bmi}): position error {:.2} mm, orientation error {:.3}°, iterations {}–{}, \
         worst dynamics residual {:.1e}, |τ|/τmax {:.3}",
        ep * 1e3,
        er.to_degrees(),
        it.iter().min().unwrap(),
        it.iter().max().unwrap(),
        sim.worst_dynamics,
        sim.worst_torque_ratio
    );
    assert!(ep < 0.01, "position error {ep} m");
    assert!(
        er.to_degrees() < 3.0,
        "orientation error {}°",
        er.to_degrees()
    );
}

#[test]
fn reach_reference_human() {
    reach(1.75, 24.0);
}

#[test]
fn reach_smallest_human() {
    reach(1.50, 16.0);
}

#[test]
fn reach_largest_human() {
    reach(1.95, 34.0);
}
