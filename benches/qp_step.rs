//! QP whole-body controller step for the (1.75 m, BMI 24) human mid-reach (0.75 s into a
//! 1.5 s minimum-jerk reach 35 cm ahead and 10 cm up, gaze on the target), with the
//! default solver (dense dual active set on the reduced QP) and with Clarabel (the
//! reference, full sparse QP):
//! * `qp_full_step`: `Controller::step` from a filled `dhm::Data` (tasks, constraints,
//!   QP assembly, solver update + solve, polishing and checks);
//! * `qp_solve_only`: solver update + solve of the same assembled QP.
//!
//! The dual active set runs warm (the default: the previous step's active inequalities are
//! tried first) and cold (`solver.warm_start = false`) side by side.
//!
//! Target ≤ 0.30 ms median for the full step. Besides criterion's estimates, a plain
//! sampling loop prints the median and p95 (wall clock; check the machine's load), the
//! breakdown and the iteration count (active-set changes / interior-point iterations),
//! the set-ups interleaved in one run; and the whole 1.5 s reach (750 steps from rest, the
//! realistic case for a warm start: each step starts from the previous step's active set)
//! timed warm and cold, interleaved, with the mean active-set changes per step.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Instant;
use wbc::scenes::{DT, Reach};
use wbc::{ControllerParams, QpMethod};

fn params(method: QpMethod, warm: bool) -> ControllerParams {
    let mut params = ControllerParams::default();
    params.solver.method = method;
    params.solver.warm_start = warm;
    params
}

/// Runs `steps` control steps of the reach from rest ([`Reach`]: 1.75 m / BMI 24 human,
/// feet fixed by the contact plant); returns the scene after them, and the controller
/// time of the steps [ms] and their active-set changes.
fn reach(method: QpMethod, warm: bool, steps: usize) -> (Reach, f64, u64) {
    let mut s = Reach::new(params(method, warm)).expect("scene");
    let (mut time, mut iters) = (0.0, 0u64);
    for i in 0..steps {
        s.prepare(i as f64 * DT);
        let t0 = Instant::now();
        let out = s.ctrl.step(&s.model, &s.data, &s.q, &s.v).expect("step");
        time += t0.elapsed().as_secs_f64() * 1e3;
        iters += u64::from(out.iterations);
        s.advance(&out.tau).expect("plant");
    }
    (s, time, iters)
}

/// The scene 0.75 s into the reach, with the reference of that instant set.
fn mid_reach(method: QpMethod, warm: bool) -> Reach {
    let (mut s, _, _) = reach(method, warm, 375);
    s.prepare(0.75);
    s
}

fn percentile(xs: &mut [f64], p: f64) -> f64 {
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    xs[((xs.len() - 1) as f64 * p).round() as usize]
}

/// Plain sampling loop, the two set-ups interleaved: median / p95 of wall time,
/// breakdown, iterations.
fn report(setups: &mut [(&str, &mut Reach)]) {
    let n = 3000;
    let k = setups.len();
    let mut wall = vec![vec![]; k];
    let mut asm = vec![vec![]; k];
    let mut sol = vec![vec![]; k];
    let mut post = vec![vec![]; k];
    let mut swall = vec![vec![]; k];
    let mut iters = vec![0; k];
    for _ in 0..n {
        for (i, (_, s)) in setups.iter_mut().enumerate() {
            let t0 = Instant::now();
            let out = s.ctrl.step(&s.model, &s.data, &s.q, &s.v).expect("step");
            wall[i].push(t0.elapsed().as_secs_f64() * 1e3);
            asm[i].push(out.timing.assembly * 1e3);
            sol[i].push(out.timing.solve * 1e3);
            post[i].push(out.timing.post * 1e3);
            iters[i] = out.iterations;
        }
    }
    for _ in 0..n {
        for (i, (_, s)) in setups.iter_mut().enumerate() {
            let t0 = Instant::now();
            black_box(s.ctrl.resolve());
            swall[i].push(t0.elapsed().as_secs_f64() * 1e3);
        }
    }
    let line = |name: &str, xs: &mut Vec<f64>| {
        if !xs.is_empty() {
            let med = percentile(xs, 0.5);
            let p95 = percentile(xs, 0.95);
            println!("qp_step: {name:28} median {med:.3} ms  p95 {p95:.3} ms");
        }
    };
    for (i, (name, s)) in setups.iter().enumerate() {
        let qp = s.ctrl.last_qp().unwrap();
        println!(
            "qp_step: [{name}] full QP n = {}, equalities {}, inequalities {}, nnz(A) = {}; \
             iterations {}",
            qp.n,
            qp.n_eq,
            qp.n_ineq,
            qp.a_pattern.nnz(),
            iters[i]
        );
        if let Some(r) = &qp.reduced {
            println!(
                "qp_step: [{name}] reduced QP n = {}, equalities {}, inequalities {} + {} bounds",
                r.ny,
                r.n_eq(),
                r.n_in(),
                r.bounds.len()
            );
        }
        line("full step (wall)", &mut wall[i]);
        line("  assembly (wall)", &mut asm[i]);
        line("  update+solve (wall)", &mut sol[i]);
        line("  polish+checks (wall)", &mut post[i]);
        line("solve only (wall)", &mut swall[i]);
    }
}

fn qp_step(c: &mut Criterion) {
    let mut s = mid_reach(QpMethod::DualActiveSet, true);
    let mut cold = mid_reach(QpMethod::DualActiveSet, false);
    let mut r = mid_reach(QpMethod::Clarabel, true);
    report(&mut [
        ("dual active set, warm", &mut s),
        ("dual active set, cold", &mut cold),
        ("clarabel", &mut r),
    ]);
    let mut runs = [vec![], vec![]];
    let mut mean_iters = [0.0; 2];
    for _ in 0..5 {
        for (k, warm) in [true, false].into_iter().enumerate() {
            let (_, t, it) = reach(QpMethod::DualActiveSet, warm, 750);
            runs[k].push(t);
            mean_iters[k] = it as f64 / 750.0;
        }
    }
    for (k, name) in ["warm", "cold"].into_iter().enumerate() {
        let med = percentile(&mut runs[k], 0.5);
        println!(
            "qp_step: reach of 750 steps, {name}: controller {med:.1} ms median of 5 \
             ({:.3} ms/step), {:.2} active-set changes per step",
            med / 750.0,
            mean_iters[k]
        );
    }
    c.bench_function("qp_full_step_1.75m_bmi24_mid_reach", |b| {
        b.iter(|| black_box(s.ctrl.step(&s.model, &s.data, &s.q, &s.v).is_ok()))
    });
    c.bench_function("qp_full_step_1.75m_bmi24_mid_reach_cold", |b| {
        b.iter(|| {
            black_box(
                cold.ctrl
                    .step(&cold.model, &cold.data, &cold.q, &cold.v)
                    .is_ok(),
            )
        })
    });
    c.bench_function("qp_solve_only_1.75m_bmi24_mid_reach", |b| {
        b.iter(|| black_box(s.ctrl.resolve()))
    });
    c.bench_function("qp_full_step_1.75m_bmi24_mid_reach_clarabel", |b| {
        b.iter(|| black_box(r.ctrl.step(&r.model, &r.data, &r.q, &r.v).is_ok()))
    });
}

criterion_group!(benches, qp_step);
criterion_main!(benches);
