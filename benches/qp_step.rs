//! QP whole-body controller step for the (1.75 m, BMI 24) human mid-reach (0.75 s into a
//! 1.5 s minimum-jerk reach 35 cm ahead and 10 cm up, gaze on the target):
//! * `qp_full_step`: `Controller::step` from a filled `dhm::Data` (tasks, constraints,
//!   QP assembly, Clarabel update + solve, polishing and checks);
//! * `qp_solve_only`: Clarabel update + solve of the same assembled QP.
//!
//! Target ≤ 0.30 ms median for the full step. Besides criterion's estimates, a plain
//! sampling loop prints the median and p95 (wall clock; check the machine's load), the
//! breakdown and Clarabel's iteration count.

use criterion::{Criterion, criterion_group, criterion_main};
use dhm::{Data, Morphology, Sex, build_human, compute_all_terms};
use nalgebra::{DVector, Vector3};
use std::hint::black_box;
use std::time::Instant;
use wbc::{ContactPlant, Controller, ControllerParams, MinJerk};

const DT: f64 = 0.002;

struct MidReach {
    model: dhm::Model,
    data: Data,
    q: DVector<f64>,
    v: DVector<f64>,
    ctrl: Controller,
}

fn mid_reach() -> MidReach {
    let model = build_human(&Morphology::new(1.75, 24.0, Sex::Male).unwrap()).unwrap();
    let mut data = Data::new(&model);
    let mut q = model.neutral.clone();
    let mut v = DVector::zeros(model.nv());
    compute_all_terms(&model, &mut data, &q, &v);
    let mut plant = ContactPlant::new(&model, DT).unwrap();
    plant.fix_feet_here(&model, &data);
    let mut ctrl = Controller::new(&model, ControllerParams::default()).unwrap();
    let grip = model.frame_id("right_grip").unwrap();
    let start = dhm::frame_placement(&model, &data, grip);
    let mut end = start;
    end.translation.vector += Vector3::new(0.35, 0.0, 0.10);
    let traj = MinJerk {
        start,
        end,
        duration: 1.5,
    };
    ctrl.set_gaze_target(Some(end.translation.vector));
    for i in 0..375 {
        ctrl.set_hand_reference(Some(traj.sample(i as f64 * DT)));
        compute_all_terms(&model, &mut data, &q, &v);
        let out = ctrl.step(&model, &data, &q, &v).expect("step");
        plant
            .step(&model, &data, &mut q, &mut v, &out.tau)
            .expect("plant");
    }
    ctrl.set_hand_reference(Some(traj.sample(0.75)));
    compute_all_terms(&model, &mut data, &q, &v);
    MidReach {
        model,
        data,
        q,
        v,
        ctrl,
    }
}

fn percentile(xs: &mut [f64], p: f64) -> f64 {
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    xs[((xs.len() - 1) as f64 * p).round() as usize]
}

/// Plain sampling loop: median / p95 of wall time, breakdown, iterations.
fn report(s: &mut MidReach) {
    let n = 3000;
    let (mut wall, mut asm, mut sol, mut post) = (vec![], vec![], vec![], vec![]);
    let mut iters = 0;
    for _ in 0..n {
        let t0 = Instant::now();
        let out = s.ctrl.step(&s.model, &s.data, &s.q, &s.v).expect("step");
        wall.push(t0.elapsed().as_secs_f64() * 1e3);
        asm.push(out.timing.assembly * 1e3);
        sol.push(out.timing.solve * 1e3);
        post.push(out.timing.post * 1e3);
        iters = out.iterations;
    }
    let mut swall = vec![];
    for _ in 0..n {
        let t0 = Instant::now();
        black_box(s.ctrl.resolve());
        swall.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let qp = s.ctrl.last_qp().unwrap();
    println!(
        "qp_step: QP n = {}, equalities {}, inequalities {}, nnz(A) = {}; Clarabel iterations {iters}",
        qp.n,
        qp.n_eq,
        qp.n_ineq,
        qp.a_pattern.nnz()
    );
    let line = |name: &str, xs: &mut Vec<f64>| {
        if !xs.is_empty() {
            let med = percentile(xs, 0.5);
            let p95 = percentile(xs, 0.95);
            println!("qp_step: {name:28} median {med:.3} ms  p95 {p95:.3} ms");
        }
    };
    line("full step (wall)", &mut wall);
    line("  assembly (wall)", &mut asm);
    line("  update+solve (wall)", &mut sol);
    line("  polish+checks (wall)", &mut post);
    line("solve only (wall)", &mut swall);
}

fn qp_step(c: &mut Criterion) {
    let mut s = mid_reach();
    report(&mut s);
    c.bench_function("qp_full_step_1.75m_bmi24_mid_reach", |b| {
        b.iter(|| black_box(s.ctrl.step(&s.model, &s.data, &s.q, &s.v).is_ok()))
    });
    c.bench_function("qp_solve_only_1.75m_bmi24_mid_reach", |b| {
        b.iter(|| black_box(s.ctrl.resolve()))
    });
}

criterion_group!(benches, qp_step);
criterion_main!(benches);
