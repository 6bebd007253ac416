//! One evaluation end to end: the scaled human steps into place, grasps the screwdriver,
//! brings its tip to the holes and holds it there, under the QP controller in Rapier.
//! Ends early, with a reason, at the step something goes wrong; never panics.

use std::time::Instant;

use dhm::{
    Data, Model, Morphology, build_human, compute_all_terms, frame_placement, update_velocity_terms,
};
use nalgebra::{DVector, Isometry3, Vector3};
use serde::{Deserialize, Serialize};
use wbc::{Controller, ControllerParams, Foot};

use super::analysis::{back_flexion_deg, joint_effort};
use super::costs::{Costs, Termination};
use super::observers::{
    Control, CostTerms, Diagnostics, EarlyStop, Flow, Recorder, Step, StepObserver, hold_error,
};
use super::schedule::{Schedule, StepPlan};
use super::series::TimeSeries;
use super::stance::{feet_placements, standing_configuration};
use super::timeline::{ControlledFrame, Timeline};
use super::world::{add_workstation, tool_payload};
use crate::physics::{PhysicsHuman, WorldBuilder};
use crate::reba::{RebaSampler, RebaSummary};
use crate::scenario::Scenario;

/// Name of the tool-tip frame added to the model at the grasp.
pub const TOOL_TIP_FRAME: &str = "tool_tip";

/// Where the wall time of an evaluation went [s].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// QP controller (`dhm::compute_all_terms` + assembly + solve).
    pub controller: f64,
    /// Rapier steps.
    pub physics: f64,
    /// Everything else (set-up, stance, costs, recording).
    pub other: f64,
}

/// An early termination.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ended {
    /// Reason.
    pub reason: Termination,
    /// Simulated time [s].
    pub time: f64,
    /// Human-readable detail.
    pub detail: String,
}

/// The result of one evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Costs (f_suit = p1 when `ended` is set).
    pub costs: Costs,
    /// Early termination, if any.
    pub ended: Option<Ended>,
    /// Simulated duration [s].
    pub simulated: f64,
    /// Control/physics steps done.
    pub steps: usize,
    /// Largest horizontal displacement of either foot from where it was placed [m]
    /// (physics; the controller assumes 0).
    pub foot_slide: f64,
    /// Largest tilt of either sole from flat over the run [deg] (physics).
    pub foot_tilt_deg: f64,
    /// Largest |τ_i| / τ_max,i applied over the run.
    pub max_torque_ratio: f64,
    /// How long the upper body or the tool touched the conveyor belt [s]: the steps with a
    /// contact point within `touch_distance` or a contact force (allowed: the physics
    /// resolves the contact, which the controller does not know about; only a lower-body
    /// segment touching the belt ends the activity).
    pub belt_contact_time: f64,
    /// Largest normal force between the belt and the upper body or the tool [N].
    pub belt_peak_force: f64,
    /// When C_perf went out of reach by each factor of [`STOP_MARGINS`]
    /// ([`super::CostAccumulator::out_of_reach`]): (margin, activity time [s], f_perf over the
    /// hold steps so far), in increasing margin, for the margins reached. A stop at
    /// margin m (`simulation.stop_when_infeasible`, `simulation.infeasible_margin`) ends
    /// the evaluation at that time and reports that f_perf.
    pub out_of_reach: Vec<(f64, f64, f64)>,
    /// REBA of the postures (every `simulation.record_every` control steps, the samples
    /// of the series, kept or not; the tool's mass as load: [`crate::reba::tool_task`]):
    /// peak and time-weighted mean of the discrete and the continuous score, NaN when no
    /// sample was taken.
    pub reba: RebaSummary,
    /// Wall time breakdown.
    pub timing: Timing,
    /// Time series, when asked for.
    pub series: Option<TimeSeries>,
}

/// What to keep of an evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EvalOptions {
    /// Keep the time series (every `simulation.record_every` steps).
    pub series: bool,
}

/// Controller parameters of a normalised genome: the scenario's fixed values with the ten
/// optimised ones mapped from [0, 1]^10 onto the scenario's search ranges.
pub fn params_from_genome(scenario: &Scenario, genome: &[f64]) -> ControllerParams {
    let mut p = scenario.controller.clone();
    p.set_optimised_physical(&scenario.search.to_physical(genome));
    p
}

struct Run<'a> {
    scenario: &'a Scenario,
    timing: Timing,
    steps: usize,
    foot_slide: f64,
    foot_tilt_deg: f64,
    belt: BeltContact,
    /// Per dhm body, whether it is a lower-body segment.
    lower_body: Vec<bool>,
    /// The per-step consumers.
    measures: Measures<'a>,
}

/// The per-step consumers of an evaluation ([`super::observers`]), in the order the loop
/// calls them.
struct Measures<'a> {
    diagnostics: Diagnostics,
    costs: CostTerms,
    early_stop: EarlyStop<'a>,
    /// REBA of the sampled postures.
    reba: RebaSampler,
    /// The time series, when asked for.
    recorder: Option<Recorder>,
}

impl Measures<'_> {
    fn all(&mut self) -> [&mut dyn StepObserver; 5] {
        [
            &mut self.diagnostics,
            &mut self.costs,
            &mut self.early_stop,
            &mut self.reba,
            &mut self.recorder,
        ]
    }
}

/// The upper body's and the tool's contact with the belt, accumulated per step.
#[derive(Debug, Clone, Copy, Default)]
struct BeltContact {
    time: f64,
    peak_force: f64,
    /// The force of the last step [N] (for the time series).
    force: f64,
}

/// Evaluates one behaviour (controller parameters `params`, physical units) for one
/// morphology on a scenario. Bad morphologies are reported as `Err`; everything that goes
/// wrong during the activity is an `Outcome` with `ended` set and f_suit = p1.
pub fn evaluate(
    scenario: &Scenario,
    morphology: &Morphology,
    params: &ControllerParams,
    opts: EvalOptions,
) -> Result<Outcome, String> {
    let t_start = Instant::now();
    let model = build_human(morphology).map_err(|e| e.to_string())?;
    let dof_names: Vec<String> = model.dofs.iter().map(|d| d.name.clone()).collect();
    let mut run = Run {
        scenario,
        timing: Timing::default(),
        steps: 0,
        foot_slide: 0.0,
        foot_tilt_deg: 0.0,
        belt: BeltContact::default(),
        lower_body: model
            .bodies
            .iter()
            .map(|b| b.segment.is_none_or(|seg| seg.is_lower_body()))
            .collect(),
        measures: Measures {
            diagnostics: Diagnostics::default(),
            costs: CostTerms::default(),
            early_stop: EarlyStop::new(scenario),
            reba: RebaSampler::new(&dof_names, crate::reba::tool_task(scenario.tool.mass)),
            recorder: opts.series.then(|| Recorder::new(&model)),
        },
    };
    let result = run.simulate(model, params);
    let (simulated, ended) = match result {
        Ok(t) => (t, None),
        Err(e) => (e.time, Some(e)),
    };
    let m = run.measures;
    let costs = m.costs.acc.finish(&scenario.thresholds, ended.is_some());
    let total = t_start.elapsed().as_secs_f64();
    run.timing.other = (total - run.timing.controller - run.timing.physics).max(0.0);
    Ok(Outcome {
        costs,
        ended,
        simulated,
        steps: run.steps,
        foot_slide: run.foot_slide,
        foot_tilt_deg: run.foot_tilt_deg,
        max_torque_ratio: m.costs.max_torque_ratio,
        belt_contact_time: run.belt.time,
        belt_peak_force: run.belt.peak_force,
        out_of_reach: m.early_stop.out_of_reach,
        reba: m.reba.summary(),
        timing: run.timing,
        series: m.recorder.map(|r| r.series),
    })
}

/// The margins by which an evaluation notes that C_perf is out of reach
/// ([`Outcome::out_of_reach`]).
pub const STOP_MARGINS: [f64; 4] = [1.0, 1.5, 2.0, 3.0];

/// How far the pelvis can shift over fixed feet when reaching [m] (a generous bound).
const PELVIS_SHIFT: f64 = 0.2;

/// Whether `point` is beyond any reach from the standing posture in `data`: farther from
/// the hips' midpoint than the trunk (hips → sternoclavicular joint) plus the straight
/// right arm (sternoclavicular joint → grip) plus [`PELVIS_SHIFT`]. A conservative test
/// (it never rejects a reachable point); without it an unreachable tool drags the worker
/// to its joint limits until the simulation diverges.
fn out_of_reach(model: &Model, data: &Data, point: &Vector3<f64>) -> Option<String> {
    let origin = |joint: &str| -> Option<Vector3<f64>> {
        let j = model.joints.iter().find(|j| j.name == joint)?;
        Some(data.pos[model.dofs[*j.dofs.first()?].link])
    };
    let hips = (origin("left_hip")? + origin("right_hip")?) * 0.5;
    let clavicle = origin("right_sternoclavicular")?;
    let grip = frame_placement(model, data, model.frame_id("right_grip")?)
        .translation
        .vector;
    let reach = (clavicle - hips).norm() + (grip - clavicle).norm() + PELVIS_SHIFT;
    let d = (point - hips).norm();
    (d > reach).then(|| format!("the handle is {d:.2} m from the hips, the reach is {reach:.2} m"))
}

fn end(reason: Termination, time: f64, detail: impl Into<String>) -> Ended {
    Ended {
        reason,
        time,
        detail: detail.into(),
    }
}

/// The two sole frames (the controller's contact frames) as the physics moves them, and
/// where they stood when the activity began.
struct Soles {
    bodies: [usize; 2],
    placements: [Isometry3<f64>; 2],
    start: [Vector3<f64>; 2],
}

impl Soles {
    fn new(model: &Model, physics: &PhysicsHuman) -> Self {
        let bodies = ["left_foot", "right_foot"].map(|b| model.body_id(b).expect("foot body"));
        let placements = ["left_sole", "right_sole"]
            .map(|f| model.frames[model.frame_id(f).expect("sole frame")].placement);
        let mut soles = Soles {
            bodies,
            placements,
            start: [Vector3::zeros(); 2],
        };
        soles.start = [0, 1].map(|k| soles.pose(physics, k).translation.vector);
        soles
    }

    fn pose(&self, physics: &PhysicsHuman, k: usize) -> Isometry3<f64> {
        physics
            .body_pose(self.bodies[k])
            .map_or(Isometry3::identity(), |p| p * self.placements[k])
    }
}

/// The human standing in place in its workstation, before the controller starts.
struct Stance {
    /// Sole placements (left, right) of the behaviour.
    feet: (Isometry3<f64>, Isometry3<f64>),
    /// The standing configuration.
    q0: DVector<f64>,
    /// The physics world with the human at q0.
    physics: PhysicsHuman,
    /// Locked DoFs (indices into the model's DoFs).
    locked: Vec<usize>,
    /// Index of the conveyor among the workstation objects.
    conveyor: usize,
}

/// The controller of a behaviour for a stance: feet placed, DoFs locked, posture target.
fn controller_for(
    model: &Model,
    params: &ControllerParams,
    stance: &Stance,
) -> Result<Controller, Ended> {
    let mut ctrl = Controller::new(model, params.clone())
        .map_err(|e| end(Termination::ControllerFailure, 0.0, e.to_string()))?;
    ctrl.set_locked_dofs(&stance.locked);
    ctrl.set_foot_placement(Foot::Left, stance.feet.0);
    ctrl.set_foot_placement(Foot::Right, stance.feet.1);
    // Postural target: the N-pose as reached by stepping into place (legs as placed).
    ctrl.set_posture_target(stance.q0.rows(7, model.n_actuated()).into_owned());
    Ok(ctrl)
}

impl Run<'_> {
    /// Places the feet, builds the physics world at the standing configuration and locks
    /// the scenario's locked DoFs.
    fn stand(&self, model: &Model, params: &ControllerParams) -> Result<Stance, Ended> {
        let s = self.scenario;
        let (left, right) = feet_placements(
            s,
            params.feet_dx,
            params.feet_dy,
            params.feet_x_root,
            params.feet_y_root,
        );
        let q0 = standing_configuration(model, &left, &right).ok_or_else(|| {
            end(
                Termination::Fall,
                0.0,
                "the feet placement cannot be reached with both soles flat",
            )
        })?;
        let v0 = DVector::zeros(model.nv());
        let locked =
            s.simulation
                .locked_dofs
                .iter()
                .map(|n| {
                    model.dofs.iter().position(|d| &d.name == n).ok_or_else(|| {
                        end(Termination::Numerical, 0.0, format!("no DoF named {n}"))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
        let physics = add_workstation(
            WorldBuilder::new(model, s.simulation.physics.clone())
                .state(&q0, &v0)
                .lock(&locked),
            s,
        )
        .build()
        .map_err(|e| end(Termination::Numerical, 0.0, e.to_string()))?;
        let conveyor = physics
            .object_id("conveyor")
            .expect("the workstation has a conveyor");
        Ok(Stance {
            feet: (left, right),
            q0,
            physics,
            locked,
            conveyor,
        })
    }

    /// The statue settles on its soft contacts (joints held) before the controller takes
    /// over; the physics clock then restarts at 0.
    fn settle(&mut self, stance: &mut Stance) -> Result<(), Ended> {
        let s = self.scenario;
        let pelvis_z0 = stance.q0[2];
        let physics = &mut stance.physics;
        physics.hold_joints(true);
        let settle_steps = (s.simulation.contact_settle / s.simulation.physics.dt).round() as usize;
        for _ in 0..settle_steps {
            let tp = Instant::now();
            let stepped = physics.step();
            self.timing.physics += tp.elapsed().as_secs_f64();
            stepped.map_err(|e| end(Termination::Numerical, 0.0, e.to_string()))?;
            self.check_safety(physics, stance.conveyor, pelvis_z0, 0.0, 0.0)?;
        }
        physics.hold_joints(false);
        physics.set_time(0.0);
        Ok(())
    }

    /// Runs the activity; Ok(simulated time) when it completes. In stages: the stance and
    /// its settle, the controller and the schedule of references (all fixed before the
    /// first step), then the control loop ([`Self::control_step`]).
    fn simulate(&mut self, model: Model, params: &ControllerParams) -> Result<f64, Ended> {
        let mut stance = self.stand(&model, params)?;
        self.settle(&mut stance)?;
        let (q0, v0) = (stance.q0.clone(), DVector::zeros(model.nv()));
        let (left, right) = stance.feet;
        let (conveyor, pelvis_z0) = (stance.conveyor, q0[2]);
        let mut ctrl = controller_for(&model, params, &stance)?;
        let mut physics = stance.physics;
        // The controller's model without the tool and its Data (until the grasp).
        let mut free = Data::new(&model);
        compute_all_terms(&model, &mut free, &q0, &v0);
        let schedule = self.schedule(&model, &free, (left, right), params)?;
        let grip = model.frame_id("right_grip").expect("right_grip");
        let hand_body = model.body_id("right_hand").expect("right_hand");
        let soles = Soles::new(&model, &physics);
        for o in self.measures.all() {
            o.begin(&schedule);
        }
        // The controller's model with the tool, built at the grasp (the tool's pose in the
        // hand is where the physics has the hand then), with its Data.
        let mut tooled: Option<(Model, Data)> = None;
        // The CoM jump when the tool is picked up, faded out over the approach.
        let mut com_jump = nalgebra::Vector2::zeros();
        let mut effort = Vec::new();
        let dt = schedule.dt;
        for (k, plan) in schedule.steps.iter().enumerate() {
            let t = plan.t;
            let state = physics.state();
            if schedule.grasp_step == Some(k) {
                let (q, v_measured) = &state;
                let with_tool = self.grasp(&mut physics, &model, &mut ctrl, hand_body, grip, t)?;
                let mut data = Data::new(&with_tool);
                compute_all_terms(&with_tool, &mut data, q, v_measured);
                com_jump = (data.com - free.com).xy();
                tooled = Some((with_tool, data));
            }
            debug_assert!(tooled.is_some() || plan.frame == ControlledFrame::Grip);
            ctrl.set_hand_reference(Some(plan.reference));
            ctrl.set_com_x_ref(plan.com_x_ref);
            if let Some(fade) = plan.com_fade {
                ctrl.set_com_offset(com_jump * fade);
            }
            ctrl.set_gaze_target(Some(plan.gaze));
            let (ctrl_model, data) = match &mut tooled {
                Some((m, d)) => (&*m, d),
                None => (&model, &mut free),
            };
            let stepped = self.control_step(
                &model,
                (ctrl_model, data),
                &mut ctrl,
                &physics,
                state,
                plan,
                &mut effort,
            )?;
            let Some(tau) = stepped else {
                return Ok(t + dt);
            };
            let tp = Instant::now();
            let stepped = physics.apply_torques(&tau).and_then(|_| physics.step());
            self.timing.physics += tp.elapsed().as_secs_f64();
            self.steps += 1;
            stepped.map_err(|e| end(Termination::Numerical, t, e.to_string()))?;
            self.check_feet(&physics, &soles, t + dt)?;
            self.check_safety(&physics, conveyor, pelvis_z0, t + dt, dt)?;
        }
        Ok(schedule.steps.len() as f64 * dt)
    }

    /// The schedule of the activity for the human `model` standing on `feet` (its
    /// kinematics at the standing configuration in `data`): the timeline from where its
    /// grip is, the CoM from where it stands to the behaviour's reference during settle +
    /// reach, the gaze from 1 m straight ahead along its line of sight. A tool holder out
    /// of any reach ends the activity before it starts.
    fn schedule(
        &self,
        model: &Model,
        data: &Data,
        (left, right): (Isometry3<f64>, Isometry3<f64>),
        params: &ControllerParams,
    ) -> Result<Schedule, Ended> {
        let s = self.scenario;
        let sole = model.sole.expect("the human has soles");
        let extent =
            wbc::tasks::com::support_extent(&[left, right], (0.5 * sole.length, 0.5 * sole.width));
        let com_x0 = wbc::tasks::com::normalized_x(data.com.x, extent);
        let grip = model.frame_id("right_grip").expect("right_grip");
        let start = frame_placement(model, data, grip);
        if let Some(detail) = out_of_reach(model, data, &Vector3::from(s.tool.holder_position)) {
            return Err(end(Termination::ToolNotReached, 0.0, detail));
        }
        let timeline = Timeline::new(s, (start.translation.vector, start.rotation));
        let gaze_frame = frame_placement(model, data, model.frame_id("gaze").expect("gaze"));
        let gaze_start = (gaze_frame * nalgebra::Point3::new(1.0, 0.0, 0.0)).coords;
        Ok(Schedule::new(
            s,
            &timeline,
            com_x0,
            params.com_x_ref,
            &gaze_start,
        ))
    }

    /// One control step on the physics' `state` (q, ν measured): the controller's
    /// dynamics (on `ctrl_model`, the human with or without the tool, and its `data`) and
    /// torques, then the measures ([`Measures`]). The torques to apply, `None` when a
    /// measure stops the activity here.
    #[allow(clippy::too_many_arguments)]
    fn control_step(
        &mut self,
        human: &Model,
        (ctrl_model, data): (&Model, &mut Data),
        ctrl: &mut Controller,
        physics: &PhysicsHuman,
        (q, v_measured): (DVector<f64>, DVector<f64>),
        plan: &StepPlan,
        effort: &mut Vec<f64>,
    ) -> Result<Option<DVector<f64>>, Ended> {
        let s = self.scenario;
        let (t, dt) = (plan.t, s.simulation.physics.dt);
        let tc = Instant::now();
        // The rigid-contact controller sees the velocity after a plastic impact on its
        // contacts (wbc::estimation: Rapier's soft contacts let the feet rock).
        compute_all_terms(ctrl_model, data, &q, &v_measured);
        let v = ctrl
            .contact_consistent_velocity(ctrl_model, data, &v_measured)
            .map_err(|e| end(Termination::Numerical, t, e.to_string()))?;
        update_velocity_terms(ctrl_model, data, &v);
        let out = ctrl.step(ctrl_model, data, &q, &v);
        self.timing.controller += tc.elapsed().as_secs_f64();
        let control = Control {
            human,
            physics,
            t,
            dt,
            q: &q,
            v_measured: &v_measured,
            v: &v,
            out: out.as_ref(),
        };
        for o in self.measures.all() {
            o.controlled(&control);
        }
        let out = out.map_err(|e| end(Termination::ControllerFailure, t, e.to_string()))?;
        // The measures, on the state the torques were computed for.
        joint_effort(human, &out.tau, effort);
        let hand = frame_placement(ctrl_model, data, ctrl.hand_frame());
        let step = Step {
            plan,
            human,
            data,
            physics,
            q: &q,
            tau: &out.tau,
            effort,
            hand,
            hold_error: plan
                .hold
                .as_ref()
                .map(|target| hold_error(&hand, target, s.tool.tip_offset)),
            back_flexion: plan.sampled.then(|| back_flexion_deg(human, data)),
            belt_force: self.belt.force,
        };
        for o in self.measures.all() {
            if o.step(&step) == Flow::Stop {
                return Ok(None);
            }
        }
        Ok(Some(out.tau))
    }

    /// Checks the grasp and welds the tool to the hand where it is (no jump); the
    /// controller's model with the tool (`human` with the tool's inertia on the hand and
    /// the [`TOOL_TIP_FRAME`]), which the hand task then controls.
    fn grasp(
        &self,
        physics: &mut PhysicsHuman,
        human: &Model,
        ctrl: &mut Controller,
        hand_body: usize,
        grip: usize,
        t: f64,
    ) -> Result<Model, Ended> {
        let s = self.scenario;
        let hand = physics
            .body_pose(hand_body)
            .ok_or_else(|| end(Termination::Numerical, t, "no hand pose"))?;
        let grip_world = hand * human.frames[grip].placement;
        let handle = Vector3::from(s.tool.holder_position);
        let miss = (grip_world.translation.vector - handle).norm();
        if miss > s.thresholds.grasp_tolerance {
            return Err(end(
                Termination::ToolNotReached,
                t,
                format!("grip {miss:.3} m from the handle at the grasp"),
            ));
        }
        let tool_world = physics
            .tool_pose()
            .ok_or_else(|| end(Termination::Numerical, t, "no tool"))?;
        let hand_to_tool = hand.inverse() * tool_world;
        physics
            .attach_tool(hand_body, &hand_to_tool)
            .map_err(|e| end(Termination::Numerical, t, e.to_string()))?;
        let mut with_tool = human.clone();
        with_tool.add_payload(hand_body, &tool_payload(s, &hand_to_tool));
        let tip = hand_to_tool
            * Isometry3::translation(
                s.tool.tip_offset[0],
                s.tool.tip_offset[1],
                s.tool.tip_offset[2],
            );
        with_tool.add_frame(TOOL_TIP_FRAME, hand_body, tip);
        ctrl.set_hand_frame(&with_tool, TOOL_TIP_FRAME)
            .map_err(|e| end(Termination::ControllerFailure, t, e.to_string()))?;
        Ok(with_tool)
    }
    /// The feet as the physics moves them: records the largest slide and tilt, and ends
    /// the activity as a fall when a sole has rolled over (tilt beyond
    /// `thresholds.foot_tilt_deg`) or lifted (beyond `thresholds.foot_lift`): the flat
    /// foot contacts the controller relies on are lost ([method §4.7](../../../../docs/method.md#47-early-terminations): "feet lose contact").
    fn check_feet(&mut self, physics: &PhysicsHuman, soles: &Soles, t: f64) -> Result<(), Ended> {
        let th = &self.scenario.thresholds;
        for (k, side) in ["left", "right"].into_iter().enumerate() {
            let pose = soles.pose(physics, k);
            let shift = pose.translation.vector - soles.start[k];
            let slide = shift.xy().norm();
            if slide > self.foot_slide {
                tracing::trace!(t, foot = k, slide, "foot slide");
                self.foot_slide = slide;
            }
            let tilt = (pose.rotation * Vector3::z())
                .angle(&Vector3::z())
                .to_degrees();
            self.foot_tilt_deg = self.foot_tilt_deg.max(tilt);
            if tilt > th.foot_tilt_deg {
                return Err(end(
                    Termination::Fall,
                    t,
                    format!(
                        "the {side} sole tilted {tilt:.1}° from flat: the foot rolls over its edge"
                    ),
                ));
            }
            if shift.z > th.foot_lift {
                return Err(end(
                    Termination::Fall,
                    t,
                    format!(
                        "the {side} sole lifted {:.0} mm off the ground",
                        shift.z * 1e3
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Ends the activity when a lower-body segment touches the conveyor ([method §3.5](../../../../docs/method.md#35-contact-with-the-conveyor-belt): the
    /// worker may not lean on the belt with the legs or hips) or the worker falls; the
    /// upper body's and the tool's contacts with the belt are allowed and accumulated over
    /// `dt` (0 during the contact settle).
    fn check_safety(
        &mut self,
        physics: &PhysicsHuman,
        conveyor: usize,
        pelvis_z0: f64,
        t: f64,
        dt: f64,
    ) -> Result<(), Ended> {
        let contact = physics
            .object_contact(conveyor)
            .map_err(|e| end(Termination::Numerical, t, e.to_string()))?;
        let lower = contact
            .bodies
            .iter()
            .find(|&&b| self.lower_body.get(b).copied().unwrap_or(true));
        if let Some(b) = lower {
            return Err(end(
                Termination::ConveyorCollision,
                t,
                format!(
                    "{} touches the conveyor",
                    physics.body_name(*b).unwrap_or("?")
                ),
            ));
        }
        // A contact point within `touch_distance`, or a force: Rapier's solver also pushes
        // on predicted contacts a little farther apart (fast approaches), and a force the
        // belt exerts is a contact whatever the distance, so the recorded series, the time
        // and the peak all count the same steps.
        let touching = contact.tool || !contact.bodies.is_empty() || contact.normal_force > 0.0;
        self.belt.force = contact.normal_force;
        if touching {
            self.belt.time += dt;
            self.belt.peak_force = self.belt.peak_force.max(contact.normal_force);
        }
        let fallen = physics.non_foot_ground_contacts();
        if let Some(b) = fallen.first() {
            return Err(end(
                Termination::Fall,
                t,
                format!(
                    "{} touches the ground",
                    physics.body_name(*b).unwrap_or("?")
                ),
            ));
        }
        let (q, _) = physics.state();
        if pelvis_z0 - q[2] > self.scenario.thresholds.fall_pelvis_drop {
            return Err(end(
                Termination::Fall,
                t,
                format!("pelvis dropped {:.2} m", pelvis_z0 - q[2]),
            ));
        }
        Ok(())
    }
}
