//! [`Controller`]: the per-step whole-body controller. It holds the tasks, the contact
//! states and one QP solver; [`Controller::step`] turns a `dhm::Data` (filled by
//! `dhm::compute_all_terms` at the current state) into torques.

use std::time::Instant;

use dhm::{Data, FrameId, Model, frame_drift, frame_jacobian, frame_placement, frame_velocity};
use nalgebra::{Cholesky, DMatrix, DVector, Dyn, Isometry3, Matrix6xX, Vector3, Vector6};

use crate::constraints::bounds::{JointBounds, acceleration_bounds};
use crate::constraints::contact::{placement_error, wrench_constraints, wrench_violation};
use crate::error::WbcError;
use crate::formulation::{Formulation, Terms};
use crate::params::ControllerParams;
use crate::reference::{Foot, HandReference};
use crate::solver::{AnyQp, QpProblem, QpSolver, SolveStatus};
use crate::tasks::com::{com_target, support_extent};
use crate::tasks::posture::PostureTask;
use crate::tasks::torque::TorqueTask;
use crate::tasks::{N_ROW_TASKS, RowTasks, TaskErrors};

/// Relative tolerance of the wrench-constraint output check.
pub const OUTPUT_TOLERANCE: f64 = 1e-6;
/// Relative excess over ±τ_max (interior-point residual) that is clamped; more is an error.
pub const CLAMP_TOLERANCE: f64 = 1e-4;

/// Wall-clock breakdown of a step [s].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepTiming {
    /// Tasks, constraints and QP assembly from `dhm::Data`.
    pub assembly: f64,
    /// Solver data update and interior-point solve (and a setup after a structure change).
    pub solve: f64,
    /// Polishing, checks and output.
    pub post: f64,
}

/// Result of a solved control step.
#[derive(Debug, Clone)]
pub struct StepOutput {
    /// Joint torques (na) [N·m], within ±τ_max.
    pub tau: DVector<f64>,
    /// Generalized accelerations ν̇ (nv).
    pub dv: DVector<f64>,
    /// Contact wrench per foot (left, right): (force, moment about the sole origin),
    /// world axes; `None` for a foot without contact.
    pub wrenches: [Option<Vector6<f64>>; 2],
    /// Solver status (always `Solved` in an `Ok`).
    pub status: SolveStatus,
    /// Solver iterations: interior-point iterations (Clarabel) or active-set changes,
    /// equalities included (dual active set).
    pub iterations: u32,
    /// Task errors.
    pub errors: TaskErrors,
    /// Largest |M ν̇ + h − S τ − Σ Jᵀ f| of the returned solution.
    pub dynamics_residual: f64,
    /// Largest violation of the wrench inequalities [N, N·m].
    pub wrench_violation: f64,
    /// The QP was infeasible with the joint position/velocity-limit bounds and was solved
    /// again without them (torque, contact, friction and CoP constraints kept): a joint
    /// pushed against its limits faster than its torques can stop it.
    pub limits_relaxed: bool,
    /// Time breakdown.
    pub timing: StepTiming,
}

#[derive(Debug, Clone)]
struct ContactState {
    frame: FrameId,
    active: bool,
    anchor: Option<Isometry3<f64>>,
}

/// What the QP's structure depends on: the active feet, and the column support of every
/// row task (their rows are fixed, [`RowTasks::ROWS`]).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Structure {
    active: [bool; 2],
    supports: [Vec<usize>; N_ROW_TASKS],
}

/// The TSID-style QP whole-body controller ([method §5](../../../docs/method.md#5-the-qp-whole-body-controller)).
///
/// ```no_run
/// use wbc::{Controller, ControllerParams, HandReference, MinJerk};
/// let m = dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap();
/// let model = dhm::build_human(&m).unwrap();
/// let mut data = dhm::Data::new(&model);
/// let (q, v) = (model.neutral.clone(), nalgebra::DVector::zeros(model.nv()));
/// let mut ctrl = Controller::new(&model, ControllerParams::default()).unwrap();
/// dhm::compute_all_terms(&model, &mut data, &q, &v);
/// let grip = model.frame_id("right_grip").unwrap();
/// let start = dhm::frame_placement(&model, &data, grip);
/// let mut end = start;
/// end.translation.vector += nalgebra::Vector3::new(0.35, 0.0, 0.10);
/// let traj = MinJerk { start, end, duration: 1.5 };
/// ctrl.set_hand_reference(Some(traj.sample(0.0)));
/// ctrl.set_gaze_target(Some(end.translation.vector));
/// let out = ctrl.step(&model, &data, &q, &v).unwrap(); // Err → early termination
/// println!("τ = {}, {} iterations", out.tau, out.iterations);
/// ```
pub struct Controller<S: QpSolver = AnyQp> {
    params: ControllerParams,
    tasks: RowTasks,
    posture: PostureTask,
    torque: TorqueTask,
    contacts: [ContactState; 2],
    sole_half: (f64, f64),
    terms: Option<Terms>,
    formulation: Option<Formulation>,
    structure: Option<Structure>,
    solver: S,
    needs_setup: bool,
    x: Vec<f64>,
    jac: Matrix6xX<f64>,
    a_post: Vec<f64>,
    locked: Vec<bool>,
    com_offset: nalgebra::Vector2<f64>,
    /// The last mass matrix factored and its Cholesky factor (shared by the velocity
    /// estimate and the polishing of a step).
    mass_factor: Option<(DMatrix<f64>, Cholesky<f64, Dyn>)>,
    /// Workspaces of a step (sized at the first step; a step allocates only its output).
    work: Workspace,
}

/// The scratch vectors of a step.
#[derive(Default)]
struct Workspace {
    /// A task's support, to compare the structure.
    support: Vec<usize>,
    /// Σ Jᵀ f over the feet (nv).
    jt_f: DVector<f64>,
    /// Dynamics residual (nv).
    residual: DVector<f64>,
    /// The locked DoFs, ascending.
    locked: Vec<usize>,
    /// Matrices of the velocity estimate.
    projection: crate::estimation::ProjectionWorkspace,
}

impl Controller<AnyQp> {
    /// A controller for `model` with the QP solver of `params.solver.method`. The hand task starts on
    /// `right_grip` and off (no reference); both feet are in contact, anchored where they
    /// are at the first step unless [`Controller::set_foot_placement`] says otherwise.
    pub fn new(model: &Model, params: ControllerParams) -> Result<Self, WbcError> {
        let solver = AnyQp::new(&params.solver);
        Controller::with_solver(model, params, solver)
    }
}

impl<S: QpSolver> Controller<S> {
    /// A controller with a given QP solver.
    pub fn with_solver(
        model: &Model,
        params: ControllerParams,
        solver: S,
    ) -> Result<Self, WbcError> {
        let sole = model
            .sole
            .ok_or_else(|| WbcError::Model("no sole geometry".into()))?;
        let contact = |foot: Foot| -> Result<ContactState, WbcError> {
            let name = foot.sole_frame();
            Ok(ContactState {
                frame: model
                    .frame_id(name)
                    .ok_or_else(|| WbcError::UnknownFrame(name.to_string()))?,
                active: true,
                anchor: None,
            })
        };
        let mut c = Controller {
            tasks: RowTasks::new(model)?,
            posture: PostureTask::new(model, 0.0, [0.0; 5]),
            torque: TorqueTask { weight: 0.0 },
            contacts: [contact(Foot::Left)?, contact(Foot::Right)?],
            sole_half: (0.5 * sole.length, 0.5 * sole.width),
            terms: None,
            formulation: None,
            structure: None,
            solver,
            needs_setup: true,
            x: Vec::new(),
            jac: Matrix6xX::zeros(model.nv()),
            a_post: vec![0.0; model.n_actuated()],
            locked: vec![false; model.n_actuated()],
            com_offset: nalgebra::Vector2::zeros(),
            mass_factor: None,
            work: Workspace::default(),
            params: params.clone(),
        };
        c.set_params(params);
        Ok(c)
    }

    /// The current parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Replaces the parameters (gains, weights, bounds). Solver settings take effect at
    /// the next structure change (the solver method is fixed at construction).
    pub fn set_params(&mut self, p: ControllerParams) {
        self.tasks.set_params(&p);
        self.posture.gain = p.posture_gain;
        self.posture.weights = [
            p.torso_posture_weight,
            p.legs_posture_weight,
            p.left_arm_posture_weight,
            p.right_arm_posture_weight,
            p.neck_posture_weight,
        ];
        self.torque.weight = p.torque_weight;
        self.params = p;
    }

    /// Sets the hand reference for this step (`None` turns the hand task off).
    pub fn set_hand_reference(&mut self, r: Option<HandReference>) {
        self.tasks.hand.reference = r;
    }

    /// Moves the hand task to another frame (e.g. the tool tip added with
    /// `Model::add_frame` after the grasp). The QP is rebuilt if the frame is on another
    /// body.
    pub fn set_hand_frame(&mut self, model: &Model, name: &str) -> Result<(), WbcError> {
        self.tasks.hand.frame = model
            .frame_id(name)
            .ok_or_else(|| WbcError::UnknownFrame(name.to_string()))?;
        Ok(())
    }

    /// The frame the hand task controls.
    pub fn hand_frame(&self) -> FrameId {
        self.tasks.hand.frame
    }

    /// Sets the point the gaze axis should aim at (`None` turns the head task off).
    pub fn set_gaze_target(&mut self, target: Option<Vector3<f64>>) {
        self.tasks.gaze.target = target;
    }

    /// Sets the normalised CoM x reference (−1 heel, 0 centre, +1 toe).
    pub fn set_com_x_ref(&mut self, x: f64) {
        self.params.com_x_ref = x;
    }

    /// Sets the posture target (na joint angles; the N-pose by default).
    pub fn set_posture_target(&mut self, target: DVector<f64>) {
        self.posture.target = target;
    }

    /// Sets where a foot's sole is on the ground (its contact anchor and its part of the
    /// support polygon).
    pub fn set_foot_placement(&mut self, foot: Foot, placement: Isometry3<f64>) {
        self.contacts[foot.index()].anchor = Some(placement);
    }

    /// The anchor of a foot (known once set or after the first step in contact).
    pub fn foot_placement(&self, foot: Foot) -> Option<Isometry3<f64>> {
        self.contacts[foot.index()].anchor
    }

    /// Turns a foot contact on or off (the QP is rebuilt). A contact turned on without a
    /// placement is anchored where the sole is at the next step.
    pub fn set_contact(&mut self, foot: Foot, active: bool) {
        let c = &mut self.contacts[foot.index()];
        if c.active != active && active {
            c.anchor = None;
        }
        c.active = active;
    }

    /// A world (x, y) offset [m] added to the CoM target (default 0). Used to keep the
    /// target continuous when the model changes under the controller (a payload picked
    /// up moves the CoM at once): set it to the jump, then bring it back to 0 smoothly.
    pub fn set_com_offset(&mut self, offset: nalgebra::Vector2<f64>) {
        self.com_offset = offset;
    }

    /// Locks actuated DoFs (indices into `model.dofs`): their acceleration is bounded to
    /// exactly −ν_j / dt (their velocity is brought to zero, then they stay still), their
    /// torque becomes whatever holds them. For joints the plant also locks (the toes in
    /// the activity: Rapier holds them kinematically). Replaces any previous set.
    pub fn set_locked_dofs(&mut self, dofs: &[usize]) {
        self.locked.fill(false);
        for &j in dofs {
            if let Some(l) = self.locked.get_mut(j) {
                *l = true;
            }
        }
        self.work.locked = (0..self.locked.len()).filter(|&j| self.locked[j]).collect();
    }

    /// Whether a foot is in contact.
    pub fn contact_active(&self, foot: Foot) -> bool {
        self.contacts[foot.index()].active
    }

    /// The measured velocity as this controller's rigid-contact model sees it: `v` with
    /// the velocity of the active contact frames and of the locked DoFs
    /// ([`Controller::set_locked_dofs`]) removed by a plastic impact
    /// ([`crate::estimation::contact_consistent_velocity`]). Use it, with the terms of
    /// `data` recomputed, when the plant's contacts are compliant.
    pub fn contact_consistent_velocity(
        &mut self,
        model: &Model,
        data: &Data,
        v: &DVector<f64>,
    ) -> Result<DVector<f64>, WbcError> {
        let mut frames = [0; 2];
        let mut n = 0;
        for c in self.contacts.iter().filter(|c| c.active) {
            frames[n] = c.frame;
            n += 1;
        }
        let chol = mass_factor(&mut self.mass_factor, &data.mass_matrix)?;
        crate::estimation::contact_consistent_velocity_in(
            model,
            data,
            chol,
            &frames[..n],
            &self.work.locked,
            v,
            &mut self.work.projection,
        )
    }

    /// The QP of the last step (for inspection and benchmarks).
    pub fn last_qp(&self) -> Option<&QpProblem> {
        self.formulation.as_ref().map(|f| &f.qp)
    }

    /// Solves the last assembled QP again (solve-only benchmark); returns the status and
    /// the iterations.
    pub fn resolve(&mut self) -> (SolveStatus, u32) {
        match &self.formulation {
            Some(f) => self.solver.solve(&f.qp, &mut self.x),
            None => (SolveStatus::Unsolved, 0),
        }
    }

    /// One control step at state (q, ν); `data` must hold `dhm::compute_all_terms(model,
    /// data, q, v)`. Returns torques within ±τ_max or an error (never panics).
    pub fn step(
        &mut self,
        model: &Model,
        data: &Data,
        q: &DVector<f64>,
        v: &DVector<f64>,
    ) -> Result<StepOutput, WbcError> {
        let t0 = Instant::now();
        check_inputs(model, data, q, v)?;
        if !self.contacts.iter().any(|c| c.active) {
            return Err(WbcError::Model("no foot in contact".into()));
        }
        self.ensure_structure(model, data);
        let errors = self.compute_terms(model, data, q, v);
        let (Some(f), Some(terms)) = (self.formulation.as_mut(), self.terms.as_ref()) else {
            return Err(WbcError::Setup("no formulation".into()));
        };
        f.fill(data, terms);
        if !f.qp.is_finite() {
            return Err(WbcError::NonFinite("QP data"));
        }
        let t1 = Instant::now();
        if self.needs_setup {
            self.solver.setup(&f.qp)?;
            self.x = vec![0.0; f.qp.n];
            self.needs_setup = false;
        }
        let (mut status, mut iterations) = self.solver.solve(&f.qp, &mut self.x);
        let mut limits_relaxed = false;
        if status != SolveStatus::Solved {
            // The position/velocity-limit bounds can conflict with the torque limits (a
            // joint moving toward its limit faster than τ_max can brake it): solve once
            // more with only the acceleration cap on the unlocked joints.
            if let Some(terms) = self.terms.as_mut() {
                let amax = self.params.bounds.acceleration_max;
                for j in 0..terms.acc_lb.len() {
                    if !self.locked.get(j).copied().unwrap_or(false) {
                        terms.acc_lb[j] = -amax;
                        terms.acc_ub[j] = amax;
                    }
                }
                f.fill(data, terms);
                self.x.fill(0.0);
                (status, iterations) = self.solver.solve(&f.qp, &mut self.x);
                limits_relaxed = true;
            }
        }
        let t2 = Instant::now();
        if status != SolveStatus::Solved {
            return Err(WbcError::NotSolved { status, iterations });
        }
        let mut out = self.finish(model, data, errors, status, iterations)?;
        out.limits_relaxed = limits_relaxed;
        let t3 = Instant::now();
        out.timing = StepTiming {
            assembly: (t1 - t0).as_secs_f64(),
            solve: (t2 - t1).as_secs_f64(),
            post: (t3 - t2).as_secs_f64(),
        };
        Ok(out)
    }

    /// Rebuilds the formulation when the structure (active feet, task rows and supports)
    /// changed.
    fn ensure_structure(&mut self, model: &Model, data: &Data) {
        let active = [self.contacts[0].active, self.contacts[1].active];
        if let (Some(s), true) = (&self.structure, self.formulation.is_some()) {
            let support = &mut self.work.support;
            let same = s.active == active
                && s.supports.iter().enumerate().all(|(k, cols)| {
                    self.tasks.support_into(k, model, support);
                    support == cols
                });
            if same {
                return;
            }
        }
        let blocks = self.tasks.blocks(model);
        let s = Structure {
            active,
            supports: std::array::from_fn(|k| blocks[k].cols.clone()),
        };
        let terms = Terms::new(model, blocks);
        self.formulation = Some(Formulation::new(
            model,
            s.active,
            &terms,
            &data.mass_matrix,
            self.solver.wants_reduced(),
        ));
        self.terms = Some(terms);
        self.structure = Some(s);
        self.needs_setup = true;
    }

    /// Computes every task and constraint term of the step into `self.terms`; returns the
    /// position-level task errors.
    fn compute_terms(
        &mut self,
        model: &Model,
        data: &Data,
        q: &DVector<f64>,
        v: &DVector<f64>,
    ) -> TaskErrors {
        let mut errors = TaskErrors::default();
        if self.terms.is_none() {
            return errors;
        }
        let (anchors, n_anchors) = self.contact_terms(model, data);
        self.tasks.com.target = com_target(
            self.params.com_x_ref,
            support_extent(&anchors[..n_anchors], self.sole_half),
        ) + self.com_offset;
        if let Some(t) = self.terms.as_mut() {
            self.tasks
                .fill(model, data, &mut self.jac, &mut t.tasks, &mut errors);
        }
        errors.posture = self.diagonal_terms(model, q, v);
        self.bound_terms(model, q, v);
        errors
    }

    /// Contact Jacobians, accelerations and wrench constraints of the active feet (a foot
    /// without an anchor is anchored where it is); returns the anchors of the active feet.
    fn contact_terms(&mut self, model: &Model, data: &Data) -> ([Isometry3<f64>; 2], usize) {
        let p = &self.params;
        let mut anchors = ([Isometry3::identity(); 2], 0);
        let Some(t) = self.terms.as_mut() else {
            return anchors;
        };
        let (hl, hw) = (
            self.sole_half.0 * p.contact.cop_margin,
            self.sole_half.1 * p.contact.cop_margin,
        );
        for (k, c) in self.contacts.iter_mut().enumerate() {
            if !c.active {
                continue;
            }
            let x = frame_placement(model, data, c.frame);
            let anchor = *c.anchor.get_or_insert(x);
            anchors.0[anchors.1] = anchor;
            anchors.1 += 1;
            frame_jacobian(model, data, c.frame, &mut t.contact_jac[k]);
            let e = placement_error(&anchor, &x);
            let vel = frame_velocity(model, data, c.frame);
            t.contact_rhs[k] =
                e * p.contact.kp - vel * p.contact.kd - frame_drift(model, data, c.frame);
            let rot = x.rotation.to_rotation_matrix();
            (t.wrench_g[k], t.wrench_rhs[k]) = wrench_constraints(rot.matrix(), hl, hw, &p.contact);
        }
        anchors
    }

    /// Posture, torque and regularisation terms (diagonal of P, and q); returns the RMS
    /// postural angle error per group.
    fn diagonal_terms(&mut self, model: &Model, q: &DVector<f64>, v: &DVector<f64>) -> [f64; 5] {
        let p = &self.params;
        let errors = self.posture.desired(q, v, &mut self.a_post);
        let Some(t) = self.terms.as_mut() else {
            return errors;
        };
        let reg = p.regularization.acceleration;
        t.p_dv[..6].fill(reg);
        t.q_dv[..6].fill(0.0);
        for j in 0..model.n_actuated() {
            let w = self.posture.weight(j);
            t.p_dv[6 + j] = reg + w;
            t.q_dv[6 + j] = -w * self.a_post[j];
        }
        t.p_f = p.regularization.force;
        for (j, d) in model.dofs.iter().enumerate() {
            t.p_tau[j] = self.torque.diagonal(d.tau_max);
        }
        errors
    }

    /// Torque bounds and joint-acceleration bounds (locked DoFs held still).
    fn bound_terms(&mut self, model: &Model, q: &DVector<f64>, v: &DVector<f64>) {
        let b = &self.params.bounds;
        let Some(t) = self.terms.as_mut() else {
            return;
        };
        for (j, d) in model.dofs.iter().enumerate() {
            let jb = JointBounds {
                vmax: d.velocity_max * b.velocity_limit_scale,
                amax: b.acceleration_max,
                brake: b.viability_deceleration,
                dt: b.dt,
            };
            t.tau_max[j] = d.tau_max * b.torque_limit_scale;
            let (lb, ub) = if self.locked.get(j).copied().unwrap_or(false) {
                let a = -v[d.idx_v] / b.dt;
                (a, a)
            } else {
                acceleration_bounds(q[d.idx_q], v[d.idx_v], d.lower, d.upper, &jb)
            };
            t.acc_lb[j] = lb;
            t.acc_ub[j] = ub;
        }
    }

    /// Extracts, polishes and checks the solution.
    fn finish(
        &mut self,
        model: &Model,
        data: &Data,
        mut errors: TaskErrors,
        status: SolveStatus,
        iterations: u32,
    ) -> Result<StepOutput, WbcError> {
        let (Some(f), Some(t)) = (self.formulation.as_ref(), self.terms.as_ref()) else {
            return Err(WbcError::Setup("no formulation".into()));
        };
        let l = &f.layout;
        let (nv, na) = (l.nv, l.na);
        if self.x.iter().any(|x| !x.is_finite()) {
            return Err(WbcError::NonFinite("QP solution"));
        }
        let mut dv = DVector::from_column_slice(&self.x[..nv]);
        let mut wrenches = [None; 2];
        let Workspace {
            jt_f, residual: r, ..
        } = &mut self.work;
        if jt_f.len() == nv {
            jt_f.fill(0.0);
        } else {
            *jt_f = DVector::zeros(nv);
        }
        let mut viol: f64 = 0.0;
        for (slot, &foot) in l.feet.iter().enumerate() {
            let w = Vector6::from_column_slice(&self.x[l.c_f + 6 * slot..l.c_f + 6 * slot + 6]);
            jt_f.gemv_tr(1.0, &t.contact_jac[foot], &w, 1.0);
            let scale = w.norm().max(1.0);
            viol = viol.max(wrench_violation(&t.wrench_g[foot], &t.wrench_rhs[foot], &w) / scale);
            wrenches[foot] = Some(w);
        }
        if viol > OUTPUT_TOLERANCE {
            return Err(WbcError::InvalidOutput(format!(
                "wrench constraint violated by {viol:e}"
            )));
        }
        // τ from the QP, clamped onto its bounds (it may exceed them by the interior-point
        // residual only), then ν̇ polished so that M ν̇ + h = S τ + Σ Jᵀ f holds to
        // rounding: M δ = −r (δ is of the order of the solver tolerance).
        let tau = clamped_torques(model, &self.x[l.c_tau..l.c_tau + na], &t.tau_max)?;
        let mass = &data.mass_matrix;
        crate::constraints::dynamics::residual_into(r, mass, &data.bias, &dv, &tau, jt_f);
        mass_factor(&mut self.mass_factor, mass)?.solve_mut(r);
        dv -= &*r;
        crate::constraints::dynamics::residual_into(r, mass, &data.bias, &dv, &tau, jt_f);
        let dynamics_residual = r.amax();
        // Acceleration-level task errors of the returned ν̇.
        RowTasks::record_residuals(&t.tasks, dv.as_slice(), &mut errors);
        errors.posture_acceleration =
            posture_acceleration_errors(&self.posture.group[..na], &self.a_post, &dv);
        errors.torque_cost = TorqueTask::cost(tau.as_slice(), t.tau_max.as_slice());
        Ok(StepOutput {
            tau,
            dv,
            wrenches,
            status,
            iterations,
            errors,
            dynamics_residual,
            wrench_violation: viol,
            limits_relaxed: false,
            timing: StepTiming::default(),
        })
    }
}

/// The QP's joint torques `x_tau` (na) clamped onto `±tau_max` (na): the interior-point
/// solution may exceed a bound by its residual only.
///
/// # Errors
/// [`WbcError::InvalidOutput`] for a torque beyond its bound by more than that.
fn clamped_torques(
    model: &Model,
    x_tau: &[f64],
    tau_max: &[f64],
) -> Result<DVector<f64>, WbcError> {
    let mut tau = DVector::from_column_slice(x_tau);
    for (k, tk) in tau.iter_mut().enumerate() {
        let lim = tau_max[k];
        if tk.abs() > lim * (1.0 + CLAMP_TOLERANCE) + 1e-6 {
            return Err(WbcError::InvalidOutput(format!(
                "torque {} = {tk} beyond ±{lim}",
                model.dofs[k].name
            )));
        }
        *tk = tk.clamp(-lim, lim);
    }
    Ok(tau)
}

/// The RMS error of the posture task's joint accelerations per group: `group[j]` is joint
/// j's group (of 5) or `None`, `a_post` (na) the task's reference, `dv` (nv = 6 + na) the
/// returned ν̇. A group without a joint has error 0.
fn posture_acceleration_errors(
    group: &[Option<usize>],
    a_post: &[f64],
    dv: &DVector<f64>,
) -> [f64; 5] {
    let mut sq = [0.0; 5];
    let mut n = [0usize; 5];
    for (j, g) in group.iter().enumerate() {
        if let Some(g) = *g {
            sq[g] += (dv[6 + j] - a_post[j]).powi(2);
            n[g] += 1;
        }
    }
    crate::tasks::posture::rms_by_group(&sq, &n)
}

/// The Cholesky factor of `mass`, from `cache` when it holds the factor of this very
/// matrix (the velocity estimate and the polishing of a step share one factorisation).
fn mass_factor<'a>(
    cache: &'a mut Option<(DMatrix<f64>, Cholesky<f64, Dyn>)>,
    mass: &DMatrix<f64>,
) -> Result<&'a Cholesky<f64, Dyn>, WbcError> {
    let fresh = cache.as_ref().is_none_or(|(m, _)| m != mass);
    if fresh {
        // The buffers of the previous factor are reused: no allocation once sized.
        let (mut copy, mut work) = match cache.take() {
            Some((m, c)) if m.shape() == mass.shape() => (m, c.unpack_dirty()),
            _ => (mass.clone(), mass.clone()),
        };
        copy.copy_from(mass);
        work.copy_from(mass);
        let chol = work
            .cholesky()
            .ok_or_else(|| WbcError::Model("mass matrix not positive definite".into()))?;
        *cache = Some((copy, chol));
    }
    Ok(&cache.as_ref().expect("just set").1)
}

/// Rejects non-finite or mis-sized inputs.
fn check_inputs(
    model: &Model,
    data: &Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> Result<(), WbcError> {
    if q.len() != model.nq() || v.len() != model.nv() {
        return Err(WbcError::Model(
            "state size does not match the model".into(),
        ));
    }
    if q.iter().chain(v.iter()).any(|x| !x.is_finite()) {
        return Err(WbcError::NonFinite("state"));
    }
    let finite = |s: &[f64]| s.iter().all(|x| x.is_finite());
    if !finite(data.mass_matrix.as_slice())
        || !finite(data.bias.as_slice())
        || !finite(data.com_jacobian.as_slice())
        || !data.com.iter().all(|x| x.is_finite())
    {
        return Err(WbcError::NonFinite("dhm::Data"));
    }
    Ok(())
}
