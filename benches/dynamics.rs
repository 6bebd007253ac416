//! Rigid-body dynamics of one control step for the (1.75 m, BMI 24) human: M, h, CoM and
//! its Jacobian and drift, six frame Jacobians with their drifts. Target ≤ 20 µs.

use criterion::{Criterion, criterion_group, criterion_main};
use dhm::{Data, Morphology, Sex, build_human, compute_all_terms, frame_drift, frame_jacobian};
use nalgebra::{DVector, Matrix6xX};
use std::hint::black_box;

fn dynamics(c: &mut Criterion) {
    let model = build_human(&Morphology::new(1.75, 24.0, Sex::Male).unwrap()).unwrap();
    let mut data = Data::new(&model);
    // A mid-reach state: every joint 30 % into its range, moderate velocities.
    let mut q = model.neutral.clone();
    for d in &model.dofs {
        q[d.idx_q] = d.lower + 0.3 * (d.upper - d.lower);
    }
    let v = DVector::from_fn(model.nv(), |i, _| 0.3 * ((i as f64) * 0.7).sin());
    let frames: Vec<usize> = [
        "right_grip",
        "left_grip",
        "gaze",
        "left_sole",
        "right_sole",
        "pelvis",
    ]
    .iter()
    .map(|n| model.frame_id(n).unwrap())
    .collect();
    let mut jacs = vec![Matrix6xX::zeros(model.nv()); frames.len()];
    c.bench_function("dynamics_step_terms_1.75m_bmi24", |b| {
        b.iter(|| {
            compute_all_terms(&model, &mut data, black_box(&q), black_box(&v));
            let mut acc = 0.0;
            for (f, j) in frames.iter().zip(jacs.iter_mut()) {
                frame_jacobian(&model, &data, *f, j);
                acc += frame_drift(&model, &data, *f)[0];
            }
            black_box((
                acc,
                data.mass_matrix[(0, 0)],
                data.bias[0],
                data.com_jacobian[(0, 0)],
            ))
        })
    });
    c.bench_function("crba_only", |b| {
        b.iter(|| black_box(dhm::crba(&model, &mut data, black_box(&q))[(0, 0)]))
    });
    c.bench_function("nonlinear_effects_only", |b| {
        b.iter(|| {
            black_box(dhm::nonlinear_effects(&model, &mut data, black_box(&q), black_box(&v))[0])
        })
    });
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
