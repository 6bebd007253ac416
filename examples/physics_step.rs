//! Per-step cost of the physics: the standing human (joints free, contact-consistent static
//! torques, both feet on the ground) for each joint model, solver iteration count and time
//! step. Prints the median wall time of 300 steps.
//!
//! `cargo run --release --example physics_step`

use std::time::Instant;

use dhm::{Data, Model, Morphology, Sex, build_human};
use nalgebra::{DMatrix, DVector, Matrix6xX};
use wsm_core::physics::{JointModel, PhysicsSettings, WorldBuilder};

/// Joint torques holding q in static equilibrium on both soles (minimum-norm sole wrenches
/// balancing the free root's rows of g(q)).
fn standing_torques(model: &Model, q: &DVector<f64>) -> DVector<f64> {
    let mut data = Data::new(model);
    let g = dhm::gravity(model, &mut data, q).clone();
    dhm::forward_kinematics(model, &mut data, q);
    let nv = model.nv();
    let mut jc = DMatrix::zeros(12, nv);
    for (k, name) in ["left_sole", "right_sole"].iter().enumerate() {
        let mut j = Matrix6xX::zeros(nv);
        dhm::frame_jacobian(model, &data, model.frame_id(name).unwrap(), &mut j);
        jc.view_mut((6 * k, 0), (6, nv)).copy_from(&j);
    }
    let jct = jc.transpose();
    let f = jct.rows(0, 6).into_owned().pseudo_inverse(1e-12).unwrap() * g.rows(0, 6);
    (&g - &jct * &f).rows(6, model.n_actuated()).into_owned()
}

fn main() {
    let model = build_human(&Morphology::new(1.75, 24.0, Sex::Male).unwrap()).unwrap();
    let tau = standing_torques(&model, &model.neutral);
    println!("joint_model  iterations  dt[ms]  links  median[ms]  p90[ms]  foot force / m·g");
    for joint_model in [JointModel::Hybrid, JointModel::Revolute] {
        for iterations in [1, 2, 4] {
            for dt in [0.001, 0.002, 0.004] {
                let settings = PhysicsSettings {
                    joint_model,
                    solver_iterations: iterations,
                    dt,
                    ..PhysicsSettings::default()
                };
                let mut world = WorldBuilder::new(&model, settings).build().unwrap();
                world.apply_torques(&tau).unwrap();
                let mut times = Vec::new();
                let mut force = f64::NAN;
                for k in 0..330 {
                    let t0 = Instant::now();
                    if world.step().is_err() {
                        break;
                    }
                    if k >= 30 {
                        times.push(t0.elapsed().as_secs_f64() * 1e3);
                    }
                    force = world.foot_contacts().total_normal_force();
                }
                times.sort_by(|a, b| a.total_cmp(b));
                let n = times.len();
                if n == 0 {
                    println!("{joint_model:?} {iterations} {dt}: diverged");
                    continue;
                }
                println!(
                    "{:<11}  {:>10}  {:>6.0}  {:>5}  {:>10.3}  {:>7.3}  {:.3}{}",
                    format!("{joint_model:?}"),
                    iterations,
                    dt * 1e3,
                    world.n_links(),
                    times[n / 2],
                    times[n * 9 / 10],
                    force / (model.total_mass() * 9.81),
                    if n < 300 { "  (diverged early)" } else { "" }
                );
            }
        }
    }
}
