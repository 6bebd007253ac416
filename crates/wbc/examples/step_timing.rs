//! Timing of the full control step with different QP solvers and Clarabel settings, at
//! the state of `benches/qp_step.rs` (mid-reach of the 1.75 m, BMI 24 human). The
//! variants run interleaved (round robin) so that they see the same machine load.
//! Run: `cargo run --release -p wbc --example step_timing [name filter]`.

use clarabel::solver::DefaultSettings;
use std::time::Instant;
use wbc::scenes::{DT, Reach};
use wbc::{AnyQp, ClarabelQp, Controller, ControllerParams, QpMethod, StepOutput};

/// Timed steps per variant.
const ROUNDS: usize = 2000;

/// The mid-reach state every variant steps from: the [`Reach`] scene 0.75 s into the
/// reach, driven by the default controller (`scene.ctrl`, whose foot anchors are shared).
struct MidReach {
    scene: Reach,
}

impl MidReach {
    /// Drives the human with the default controller and the rigid-contact plant 0.75 s
    /// into the reach.
    fn new() -> Self {
        let mut scene = Reach::new(ControllerParams::default()).unwrap();
        for i in 0..375 {
            scene.prepare(i as f64 * DT);
            let s = &mut scene;
            let out = s.ctrl.step(&s.model, &s.data, &s.q, &s.v).expect("step");
            scene.advance(&out.tau).unwrap();
        }
        scene.prepare(0.75);
        MidReach { scene }
    }

    /// A controller with solver `s` set up like the driver at mid-reach.
    fn controller(&self, s: AnyQp) -> Controller {
        let scene = &self.scene;
        let mut c = Controller::with_solver(&scene.model, ControllerParams::default(), s).unwrap();
        for f in wbc::Foot::BOTH {
            c.set_foot_placement(f, scene.ctrl.foot_placement(f).unwrap());
        }
        c.set_gaze_target(Some(scene.traj.end.translation.vector));
        c.set_hand_reference(Some(scene.traj.sample(0.75)));
        c
    }

    /// One step of `c` at the mid-reach state.
    fn step(&self, c: &mut Controller) -> Result<StepOutput, wbc::WbcError> {
        let s = &self.scene;
        c.step(&s.model, &s.data, &s.q, &s.v)
    }
}

/// The committed Clarabel settings.
fn base_settings() -> DefaultSettings<f64> {
    DefaultSettings::<f64> {
        verbose: false,
        max_iter: 50,
        tol_feas: 1e-7,
        tol_gap_abs: 1e-7,
        tol_gap_rel: 1e-7,
        iterative_refinement_enable: false,
        ..DefaultSettings::default()
    }
}

/// The solver variants: Clarabel with the committed settings first (the reference).
fn variants(base: &DefaultSettings<f64>) -> Vec<(&'static str, AnyQp)> {
    let clar = |f: &dyn Fn(&mut DefaultSettings<f64>)| {
        let mut s = base.clone();
        f(&mut s);
        AnyQp::Clarabel(Box::new(ClarabelQp::with_clarabel_settings(s)))
    };
    let mut params = ControllerParams::default();
    params.solver.method = QpMethod::DualActiveSet;
    vec![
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
    ]
}

/// Timings and last outcome of one variant.
#[derive(Clone, Default)]
struct Samples {
    /// [wall, assembly, solve] per successful step [ms].
    times: Vec<[f64; 3]>,
    iterations: u32,
    /// |Δτ|/|τ| against the reference.
    tau_error: f64,
    error: String,
}

/// Steps every controller `ROUNDS` times, round robin.
fn time_rounds(
    state: &MidReach,
    ctrls: &mut [(&str, Controller)],
    reference: &StepOutput,
) -> Vec<Samples> {
    let mut samples = vec![Samples::default(); ctrls.len()];
    for _ in 0..ROUNDS {
        for (k, (_, c)) in ctrls.iter_mut().enumerate() {
            let t0 = Instant::now();
            let r = state.step(c);
            let wall = t0.elapsed().as_secs_f64() * 1e3;
            let s = &mut samples[k];
            match r {
                Ok(out) => {
                    s.times
                        .push([wall, out.timing.assembly * 1e3, out.timing.solve * 1e3]);
                    s.iterations = out.iterations;
                    s.tau_error = (&out.tau - &reference.tau).amax() / reference.tau.amax();
                }
                Err(e) => s.error = format!("{e}"),
            }
        }
    }
    samples
}

/// Objectives of the reference (Clarabel), a tight Clarabel and the dual active-set
/// solutions on the reduced QP.
fn print_objectives(
    state: &MidReach,
    ctrls: &mut [(&str, Controller)],
    reference: &StepOutput,
    base: &DefaultSettings<f64>,
) {
    let Some((_, gi)) = ctrls.iter_mut().find(|(n, _)| n.starts_with("dual")) else {
        return;
    };
    let out = state.step(gi).unwrap();
    let p = gi.last_qp().unwrap().reduced.clone().unwrap();
    let y = |o: &StepOutput| {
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
    let mut ct = state.controller(AnyQp::Clarabel(Box::new(
        ClarabelQp::with_clarabel_settings(tight),
    )));
    let tight_out = state.step(&mut ct).unwrap();
    for (name, o) in [
        ("clarabel 1e-7", reference),
        ("clarabel 1e-10+IR", &tight_out),
        ("dual active set", &out),
    ] {
        let (obj, viol) = (p.objective(&y(o)), p.max_violation(&y(o)));
        println!("{name:20} reduced objective {obj:.12e}  max violation {viol:.1e}");
    }
}

/// Median of a sample (NaN when empty).
fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if xs.is_empty() {
        f64::NAN
    } else {
        xs[xs.len() / 2]
    }
}

/// One line per variant: median wall, assembly and solve times, iterations, τ error.
fn print_medians(ctrls: &[(&str, Controller)], samples: &[Samples]) {
    for ((name, c), s) in ctrls.iter().zip(samples) {
        let column = |i: usize| median(s.times.iter().map(|t| t[i]).collect());
        let qp = c.last_qp().unwrap();
        println!(
            "{name:34} full {:.3} ms  assembly {:.3}  solve {:.3}  iters {:3}  |Δτ|/|τ| {:.1e}  ok {}/{ROUNDS} {}  (n {}, eq {}, ineq {})",
            column(0),
            column(1),
            column(2),
            s.iterations,
            s.tau_error,
            s.times.len(),
            s.error,
            qp.n,
            qp.n_eq,
            qp.n_ineq
        );
    }
}

fn main() {
    let state = MidReach::new();
    let base = base_settings();
    let filter = std::env::args().nth(1).unwrap_or_default();
    let mut ctrls: Vec<(&str, Controller)> = variants(&base)
        .into_iter()
        .filter(|(name, _)| name.contains(&filter) || name.starts_with("clarabel (committed"))
        .map(|(name, s)| (name, state.controller(s)))
        .collect();
    let reference = state.step(&mut ctrls[0].1).expect("reference");
    let samples = time_rounds(&state, &mut ctrls, &reference);
    print_objectives(&state, &mut ctrls, &reference, &base);
    print_medians(&ctrls, &samples);
}
