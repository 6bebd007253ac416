//! Cross-check of the two QP solvers: along the reference reach, driven by the default
//! solver (the dual active set on the reduced QP), steps picked at random are solved again
//! by Clarabel (the reference, on the full sparse QP, tight tolerances) from the same state
//! and references. Torques, accelerations and wrenches must agree to 1e-4 (relative to
//! their largest entry). They agree only to ~1e-5: the QP is nearly flat in some
//! directions (1e-6 acceleration regularisation), where an objective within Clarabel's
//! tolerance still leaves the two solutions 1e-5 apart.

mod common;

use nalgebra::Vector3;
use wbc::{Controller, ControllerParams, Foot, QpMethod};

#[test]
fn dual_active_set_matches_clarabel_along_the_reach() {
    let params = ControllerParams::default();
    assert_eq!(params.solver.method, QpMethod::DualActiveSet);
    let mut sim = common::Sim::new(1.75, 24.0, Some(params.clone()));
    let mut reference = params.clone();
    reference.solver.method = QpMethod::Clarabel;
    reference.solver.tol_feas = 1e-10;
    reference.solver.tol_gap = 1e-10;
    reference.solver.iterative_refinement = true;
    let mut clarabel = Controller::new(&sim.model, reference).unwrap();

    let start = sim.placement("right_grip");
    let mut end = start;
    end.translation.vector += Vector3::new(0.35, 0.0, 0.10);
    let traj = wbc::MinJerk {
        start,
        end,
        duration: 1.5,
    };
    sim.ctrl.set_gaze_target(Some(end.translation.vector));
    clarabel.set_gaze_target(Some(end.translation.vector));
    // A fixed pseudo-random sample of the 1000 steps (LCG).
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut picked: Vec<usize> = (0..12)
        .map(|_| {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            1 + (seed >> 33) as usize % 999
        })
        .collect();
    picked.sort_unstable();
    let mut worst: [f64; 3] = [0.0; 3];
    for i in 0..1000 {
        let r = traj.sample(i as f64 * common::DT);
        sim.ctrl.set_hand_reference(Some(r));
        if picked.binary_search(&i).is_ok() {
            dhm::compute_all_terms(&sim.model, &mut sim.data, &sim.q, &sim.v);
            for f in Foot::BOTH {
                clarabel.set_foot_placement(f, sim.ctrl.foot_placement(f).unwrap());
            }
            clarabel.set_hand_reference(Some(r));
            let a = sim
                .ctrl
                .step(&sim.model, &sim.data, &sim.q, &sim.v)
                .expect("dual active set");
            let b = clarabel
                .step(&sim.model, &sim.data, &sim.q, &sim.v)
                .expect("clarabel");
            let rel = |x: &nalgebra::DVector<f64>, y: &nalgebra::DVector<f64>| {
                (x - y).amax() / y.amax().max(1.0)
            };
            let wa = nalgebra::DVector::from_iterator(
                12,
                a.wrenches
                    .iter()
                    .flat_map(|w| w.unwrap().iter().copied().collect::<Vec<_>>()),
            );
            let wb = nalgebra::DVector::from_iterator(
                12,
                b.wrenches
                    .iter()
                    .flat_map(|w| w.unwrap().iter().copied().collect::<Vec<_>>()),
            );
            let e = [rel(&a.tau, &b.tau), rel(&a.dv, &b.dv), rel(&wa, &wb)];
            println!(
                "step {i}: relative differences τ {:.1e}, ν̇ {:.1e}, f {:.1e} \
                 (active-set changes {}, Clarabel iterations {})",
                e[0], e[1], e[2], a.iterations, b.iterations
            );
            for k in 0..3 {
                worst[k] = worst[k].max(e[k]);
            }
        }
        sim.step();
    }
    println!("worst relative differences τ, ν̇, f: {worst:?}");
    for w in worst {
        assert!(w < 1e-4, "solvers disagree: {worst:?}");
    }
}
