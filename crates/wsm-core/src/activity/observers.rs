//! The per-step consumers of the control loop ([`super::evaluate`]): diagnostics, costs,
//! the early stop, REBA and the recorded series, each a [`StepObserver`] that sees every
//! control step and keeps what it measures. The loop calls them in that order; an
//! observer that stops the activity hides the step from the ones after it.

use dhm::{Data, Model, frame_placement};
use nalgebra::{DVector, Isometry3, Vector3};
use wbc::{StepOutput, WbcError};

use super::analysis::{com_margin, lumbar_dofs};
use super::costs::CostAccumulator;
use super::diagnostics::{log_qp, log_state};
use super::evaluate::STOP_MARGINS;
use super::schedule::{Schedule, StepPlan};
use super::series::TimeSeries;
use crate::physics::PhysicsHuman;
use crate::reba::RebaSampler;
use crate::scenario::Scenario;

/// Whether the activity goes on after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Flow {
    /// Next step.
    Continue,
    /// The activity stops after this step (its physics step is not taken).
    Stop,
}

/// The controller's step as computed, solved or not (what the diagnostics read).
pub(super) struct Control<'a> {
    /// The human (without the tool).
    pub human: &'a Model,
    /// The physics before the step.
    pub physics: &'a PhysicsHuman,
    /// Time [s].
    pub t: f64,
    /// Time step [s].
    pub dt: f64,
    /// Configuration.
    pub q: &'a DVector<f64>,
    /// Velocity as the physics measured it.
    pub v_measured: &'a DVector<f64>,
    /// Velocity as the controller used it (after the plastic impact on its contacts).
    pub v: &'a DVector<f64>,
    /// The controller's output.
    pub out: Result<&'a StepOutput, &'a WbcError>,
}

/// One solved control step, as the measures see it: the state the torques were computed
/// for.
pub(super) struct Step<'a> {
    /// What the step was asked for.
    pub plan: &'a StepPlan,
    /// The human (without the tool).
    pub human: &'a Model,
    /// The controller's kinematics and dynamics at this step (of the model with the tool
    /// from the grasp on).
    pub data: &'a Data,
    /// The physics before the step.
    pub physics: &'a PhysicsHuman,
    /// Configuration.
    pub q: &'a DVector<f64>,
    /// Joint torques applied [N·m].
    pub tau: &'a DVector<f64>,
    /// Per anatomical joint, the largest |τ| / τ_max ([`super::analysis::joint_effort`]).
    pub effort: &'a [f64],
    /// Pose of the controlled frame (grip, then tool tip).
    pub hand: Isometry3<f64>,
    /// ε_p [m] and ε_r [deg] of this step when it is a hold step.
    pub hold_error: Option<(f64, f64)>,
    /// Trunk flexion [deg] when the posture is sampled ([`StepPlan::sampled`]).
    pub back_flexion: Option<f64>,
    /// Normal force of the belt at the last physics step [N].
    pub belt_force: f64,
}

/// A consumer of the control loop's steps.
pub(super) trait StepObserver {
    /// The activity's schedule, once before the first step.
    fn begin(&mut self, _schedule: &Schedule) {}

    /// Every controller step, before its output is checked (a failed QP ends the activity
    /// after this call).
    fn controlled(&mut self, _control: &Control<'_>) {}

    /// Every solved step, in order; [`Flow::Stop`] ends the activity after it.
    fn step(&mut self, _step: &Step<'_>) -> Flow {
        Flow::Continue
    }
}

/// `WSM_LOG=debug` / `trace` diagnostics ([`super::diagnostics`]).
#[derive(Default)]
pub(super) struct Diagnostics {
    /// The velocity the last QP predicted for this step (TRACE only).
    predicted: Option<DVector<f64>>,
}

impl StepObserver for Diagnostics {
    fn controlled(&mut self, c: &Control<'_>) {
        log_state(
            c.human,
            c.physics,
            c.t,
            c.q,
            c.v_measured,
            c.v,
            self.predicted.as_ref(),
            c.dt,
            c.out.is_ok(),
        );
        if let Ok(out) = c.out {
            log_qp(c.human, out);
            if tracing::enabled!(tracing::Level::TRACE) {
                self.predicted = Some(c.v + &out.dv * c.dt);
            }
        }
    }
}

/// The terms of the costs: effort at every step, ε_p and ε_r at the hold steps, and the
/// largest torque ratio.
#[derive(Default)]
pub(super) struct CostTerms {
    /// The accumulated terms.
    pub acc: CostAccumulator,
    /// Largest |τ_i| / τ_max,i applied.
    pub max_torque_ratio: f64,
}

impl StepObserver for CostTerms {
    fn step(&mut self, s: &Step<'_>) -> Flow {
        for (t, d) in s.tau.iter().zip(&s.human.dofs) {
            self.max_torque_ratio = self.max_torque_ratio.max(t.abs() / d.tau_max);
        }
        self.acc.add_effort(s.effort);
        if let Some((distance, angle)) = s.hold_error {
            self.acc.add_hold(distance, angle);
        }
        Flow::Continue
    }
}

/// Notes when C_perf goes out of reach by each of [`STOP_MARGINS`], and stops the
/// activity at `simulation.infeasible_margin` when `simulation.stop_when_infeasible`.
pub(super) struct EarlyStop<'a> {
    scenario: &'a Scenario,
    /// The hold errors so far (ε_p, ε_r: all that C_perf and f_perf depend on).
    holds: CostAccumulator,
    /// Hold steps of the whole activity ([`Schedule::hold_steps`]).
    hold_steps: usize,
    /// (margin, time, f_perf so far) when C_perf went out of reach by each margin.
    pub out_of_reach: Vec<(f64, f64, f64)>,
}

impl<'a> EarlyStop<'a> {
    /// The early stop of an activity of `scenario`.
    pub fn new(scenario: &'a Scenario) -> Self {
        EarlyStop {
            scenario,
            holds: CostAccumulator::default(),
            hold_steps: 0,
            out_of_reach: Vec::new(),
        }
    }
}

impl StepObserver for EarlyStop<'_> {
    fn begin(&mut self, schedule: &Schedule) {
        self.hold_steps = schedule.hold_steps;
    }

    fn step(&mut self, s: &Step<'_>) -> Flow {
        let Some((distance, angle)) = s.hold_error else {
            return Flow::Continue;
        };
        self.holds.add_hold(distance, angle);
        let (th, sim) = (&self.scenario.thresholds, &self.scenario.simulation);
        for &m in STOP_MARGINS.iter().skip(self.out_of_reach.len()) {
            if !self.holds.out_of_reach(th, self.hold_steps, m) {
                break;
            }
            let f_perf = self.holds.finish(th, false).f_perf;
            self.out_of_reach.push((m, s.plan.t, f_perf));
        }
        let stop = sim.stop_when_infeasible
            && self
                .holds
                .out_of_reach(th, self.hold_steps, sim.infeasible_margin);
        if stop { Flow::Stop } else { Flow::Continue }
    }
}

impl StepObserver for RebaSampler {
    fn step(&mut self, s: &Step<'_>) -> Flow {
        if let Some(back_flexion) = s.back_flexion {
            self.add(
                s.plan.t,
                s.q.as_slice().get(7..).unwrap_or(&[]),
                back_flexion,
            );
        }
        Flow::Continue
    }
}

/// The time series of the sampled steps (when asked for).
pub(super) struct Recorder {
    /// The series so far.
    pub series: TimeSeries,
    /// The lumbar DoFs (l5s1).
    lumbar: Vec<usize>,
}

impl Recorder {
    /// An empty series of the human `model`.
    pub fn new(model: &Model) -> Self {
        Recorder {
            series: TimeSeries {
                dof_names: model.dofs.iter().map(|d| d.name.clone()).collect(),
                joint_names: model.joints.iter().map(|j| j.name.clone()).collect(),
                body_names: model.bodies.iter().map(|b| b.name.clone()).collect(),
                ..TimeSeries::default()
            },
            lumbar: lumbar_dofs(model),
        }
    }
}

impl StepObserver for Recorder {
    fn step(&mut self, s: &Step<'_>) -> Flow {
        let Some(back_flexion) = s.back_flexion else {
            return Flow::Continue;
        };
        let (model, data, tau) = (s.human, s.data, s.tau);
        let series = &mut self.series;
        let tracking =
            (s.hand.translation.vector - s.plan.reference.pose.translation.vector).norm();
        series.t.push(s.plan.t);
        series.belt_force.push(s.belt_force);
        series.q.push(s.q.iter().cloned().collect());
        series.tau.push(tau.iter().cloned().collect());
        series.tau_normalised.push(
            model
                .dofs
                .iter()
                .enumerate()
                .map(|(i, d)| tau[i] / d.tau_max)
                .collect(),
        );
        series.joint_effort.push(s.effort.to_vec());
        let l = |k: usize| {
            self.lumbar
                .get(k)
                .map_or(0.0, |&d| tau[d] / model.dofs[d].tau_max)
        };
        series.lumbar.push([l(0), l(1), l(2)]);
        series.com.push([data.com.x, data.com.y, data.com.z]);
        series.back_flexion.push(back_flexion);
        series.com_margin.push(com_margin(model, data, &data.com));
        series.tracking_error.push(tracking);
        series.body_poses.push(
            (0..model.bodies.len())
                .map(|b| {
                    frame_placement(
                        model,
                        data,
                        model.frame_id(&model.bodies[b].name).expect("body frame"),
                    )
                })
                .collect(),
        );
        series
            .tool_pose
            .push(s.physics.tool_pose().unwrap_or_else(Isometry3::identity));
        Flow::Continue
    }
}

impl<O: StepObserver> StepObserver for Option<O> {
    fn begin(&mut self, schedule: &Schedule) {
        if let Some(o) = self {
            o.begin(schedule);
        }
    }

    fn controlled(&mut self, control: &Control<'_>) {
        if let Some(o) = self {
            o.controlled(control);
        }
    }

    fn step(&mut self, step: &Step<'_>) -> Flow {
        self.as_mut().map_or(Flow::Continue, |o| o.step(step))
    }
}

/// ε_p [m] and ε_r [deg] of the controlled frame at `pose` against the hole held at
/// (`target`, `rot`), the tool's axis along `tip_offset`.
pub(super) fn hold_error(
    pose: &Isometry3<f64>,
    (target, rot): &(Vector3<f64>, nalgebra::UnitQuaternion<f64>),
    tip_offset: [f64; 3],
) -> (f64, f64) {
    let axis = Vector3::from(tip_offset).normalize();
    let angle = (pose.rotation * axis).angle(&(rot * axis)).to_degrees();
    ((pose.translation.vector - target).norm(), angle)
}
