//! Timing of the full control step with different QP solvers and Clarabel settings, at
//! the state of `benches/qp_step.rs` (mid-reach of the 1.75 m, BMI 24 human). The
//! variants run interleaved (round robin) so that they see the same machine load.
//! Run: `cargo run --release -p wbc --example step_timing [name filter]`.

use clarabel::solver::DefaultSettings;
use dhm::{Data, Morphology, Sex, build_human, compute_all_terms};
use nalgebra::{DVector, Vector3};
use std::time::Instant;
use wbc::{AnyQp, ClarabelQp, ContactPlant, Controller, ControllerParams, MinJerk, QpMethod};

const DT: f64 = 0.002;

fn main() {
    let model = build_human(&Morphology::new(1.75, 24.0, Sex::Male).unwrap()).unwrap();
    let mut data = Data::new(&model);
    let mut q = model.neutral.clone();
    let mut v = DVector::zeros(model.nv());
    compute_all_terms(&model, &mut data, &q, &v);
    let mut plant = ContactPlant::new(&model, DT).unwrap();
    plant.fix_feet_here(&model, &data);
    let mut driver = Controller::new(&model, ControllerParams::default()).unwrap();
    let grip = model.frame_id("right_grip").unwrap();
    let start = dhm::frame_placement(&model, &data, grip);
    let mut end = start;
    end.translation.vector += Vector3::new(0.35, 0.0, 0.10);
    let traj = MinJerk {
        start,
        end,
        duration: 1.5,
    };
    driver.set_gaze_target(Some(end.translation.vector));
    for i in 0..375 {
        driver.set_hand_reference(Some(traj.sample(i as f64 * DT)));
        compute_all_terms(&model, &mut data, &q, &v);
        let out = driver.step(&model, &data, &q, &v).expect("step");
        plant.step(&model, &data, &mut q, &mut v, &out.tau).unwrap();
    }
    compute_all_terms(&model, &mut data, &q, &v);
    let base = DefaultSettings::<f64> {
        verbose: false,
        max_iter: 50,
        tol_feas: 1e-7,
        tol_gap_abs: 1e-7,
        tol_gap_rel: 1e-7,
        iterative_refinement_enable: false,
        ..DefaultSettings::default()
    };
    let clar = |f: &dyn Fn(&mut DefaultSettings<f64>)| {
        let mut s = base.clone();
        f(&mut s);
        AnyQp::Clarabel(Box::new(ClarabelQp::with_clarabel_settings(s)))
    };
    let mut params = ControllerParams::default();
    params.solver.method = QpMethod::DualActiveSet;
    let variants: Vec<(&str, AnyQp)> = vec![
        ("clarabel (committed settings)", clar(&|_| {})),
        (
            "clarabel tol 1e-6",
            clar(&|s| {
                s.tol_feas = 1e-6;
                s.tol_gap_abs = 1e-6;
                s.tol_gap_rel = 1e-6;
                s.tol_ktratio = 1e-6;
            }),
        ),
        (
            "clarabel static reg 1e-7",
            clar(&|s| s.static_regularization_constant = 1e-7),
        ),
        (
            "clarabel equilibrate_max_iter 3",
            clar(&|s| s.equilibrate_max_iter = 3),
        ),
        (
            "clarabel equilibration off",
            clar(&|s| s.equilibrate_enable = false),
        ),
        ("dual active set (reduced)", AnyQp::new(&params.solver)),
    ];
    let filter = std::env::args().nth(1).unwrap_or_default();
    let mut ctrls: Vec<(&str, Controller)> = variants
        .into_iter()
        .filter(|(name, _)| name.contains(&filter) || name.starts_with("clarabel (committed"))
        .map(|(name, s)| {
            let mut c = Controller::with_solver(&model, ControllerParams::default(), s).unwrap();
            for f in wbc::Foot::BOTH {
                c.set_foot_placement(f, driver.foot_placement(f).unwrap());
            }
            c.set_gaze_target(Some(end.translation.vector));
            c.set_hand_reference(Some(traj.sample(0.75)));
            (name, c)
        })
        .collect();
    let reference = ctrls[0].1.step(&model, &data, &q, &v).expect("reference");
    let rounds = 2000;
    let mut times: Vec<Vec<[f64; 3]>> = vec![Vec::new(); ctrls.len()];
    let mut info = vec![(0u32, 0.0f64, String::new()); ctrls.len()];
    for _ in 0..rounds {
        for (k, (_, c)) in ctrls.iter_mut().enumerate() {
            let t0 = Instant::now();
            let r = c.step(&model, &data, &q, &v);
            let wall = t0.elapsed().as_secs_f64() * 1e3;
            match r {
                Ok(out) => {
                    times[k].push([wall, out.timing.assembly * 1e3, out.timing.solve * 1e3]);
                    info[k].0 = out.iterations;
                    info[k].1 = (&out.tau - &reference.tau).amax() / reference.tau.amax();
                }
                Err(e) => info[k].2 = format!("{e}"),
            }
        }
    }
    // Objectives of the reference (Clarabel) and dual active-set solutions on the reduced QP.
    if let Some((_, gi)) = ctrls.iter_mut().find(|(n, _)| n.starts_with("dual")) {
        let out = gi.step(&model, &data, &q, &v).unwrap();
        let p = gi.last_qp().unwrap().reduced.clone().unwrap();
        let y = |o: &wbc::StepOutput| {
            let mut y: Vec<f64> = o.dv.iter().copied().collect();
            for w in o.wrenches.iter().flatten() {
                y.extend(w.iter());
            }
            y
        };
        let mut tight = base.clone();
        tight.tol_feas = 1e-10;
        tight.tol_gap_abs = 1e-10;
        tight.tol_gap_rel = 1e-10;
        tight.iterative_refinement_enable = true;
        let mut ct = Controller::with_solver(
            &model,
            ControllerParams::default(),
            AnyQp::Clarabel(Box::new(ClarabelQp::with_clarabel_settings(tight))),
        )
        .unwrap();
        for f in wbc::Foot::BOTH {
            ct.set_foot_placement(f, driver.foot_placement(f).unwrap());
        }
        ct.set_gaze_target(Some(end.translation.vector));
        ct.set_hand_reference(Some(traj.sample(0.75)));
        let tight_out = ct.step(&model, &data, &q, &v).unwrap();
        for (name, o) in [
            ("clarabel 1e-7", &reference),
            ("clarabel 1e-10+IR", &tight_out),
            ("dual active set", &out),
        ] {
            let (obj, viol) = (p.objective(&y(o)), p.max_violation(&y(o)));
            println!("{name:20} reduced objective {obj:.12e}  max violation {viol:.1e}");
        }
    }
    let med = |xs: &mut Vec<f64>| {
        xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        if xs.is_empty() {
            f64::NAN
        } else {
            xs[xs.len() / 2]
        }
    };
    for (k, (name, c)) in ctrls.iter().enumerate() {
        let mut w: Vec<f64> = times[k].iter().map(|t| t[0]).collect();
        let mut a: Vec<f64> = times[k].iter().map(|t| t[1]).collect();
        let mut s: Vec<f64> = times[k].iter().map(|t| t[2]).collect();
        let qp = c.last_qp().unwrap();
        println!(
            "{name:34} full {:.3} ms  assembly {:.3}  solve {:.3}  iters {:3}  |Δτ|/|τ| {:.1e}  ok {}/{rounds} {}  (n {}, eq {}, ineq {})",
            med(&mut w),
            med(&mut a),
            med(&mut s),
            info[k].0,
            info[k].1,
            times[k].len(),
            info[k].2,
            qp.n,
            qp.n_eq,
            qp.n_ineq
        );
    }
}
