//! Heap allocations of a control step, counted by a global allocator: after the first
//! steps (which size the workspaces), the velocity estimate and the step of the default
//! controller allocate nothing but their outputs (the estimated ν, and τ and ν̇ of
//! `StepOutput`). Run with `cargo test --release -p wbc --test allocations`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

use wbc::ControllerParams;
use wbc::scenes::{DT, Reach};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_control_step_allocates_only_its_outputs() {
    // The reach of the `qp_step` benchmark: 35 cm ahead and 10 cm up in 1.5 s.
    let mut s = Reach::new(ControllerParams::default()).expect("scene");
    // The toes locked, as in the activity (their rows enter the velocity estimate).
    let toes = ["left_toe_extension", "right_toe_extension"].map(|n| s.model.dof_id(n).unwrap());
    s.ctrl.set_locked_dofs(&toes);
    let (warm_up, counted) = (50, 200);
    let mut per_step = Vec::new();
    for i in 0..warm_up + counted {
        s.prepare(i as f64 * DT);
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        COUNTING.with(|c| c.set(true));
        let v_est = s
            .ctrl
            .contact_consistent_velocity(&s.model, &s.data, &s.v)
            .expect("estimate");
        let out = s.ctrl.step(&s.model, &s.data, &s.q, &v_est).expect("step");
        COUNTING.with(|c| c.set(false));
        if i >= warm_up {
            per_step.push(ALLOCATIONS.load(Ordering::Relaxed) - before);
        }
        s.advance(&out.tau).expect("plant");
    }
    let max = per_step.iter().max().copied().unwrap_or(0);
    let mean = per_step.iter().sum::<u64>() as f64 / per_step.len() as f64;
    eprintln!("allocations per control step: mean {mean:.1}, max {max}");
    assert!(
        max <= 3,
        "a step allocates {max} times (mean {mean:.1}): more than its outputs ν, τ and ν̇"
    );
}
