//! The activity's schedule, fixed before the control loop starts: for every control step
//! its time, phase, hand reference, hold target, CoM and gaze references, and whether its
//! posture is sampled. Nothing here depends on the simulated state; the one reference
//! that does (the CoM offset at the grasp, [`StepPlan::com_fade`]) is a schedule of
//! factors applied to the CoM jump the loop measures.

use nalgebra::{UnitQuaternion, Vector3};
use wbc::{HandReference, min_jerk_profile};

use super::timeline::{ControlledFrame, Phase, Timeline};
use crate::scenario::Scenario;

/// What the controller is asked to do at one control step.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepPlan {
    /// Time [s] (`k · dt`).
    pub t: f64,
    /// The frame the hand reference is for.
    pub frame: ControlledFrame,
    /// The hand / tool-tip reference.
    pub reference: HandReference,
    /// The hole held at this step (position, orientation) when the phase is a hold: ε_p
    /// and ε_r are measured here.
    pub hold: Option<(Vector3<f64>, UnitQuaternion<f64>)>,
    /// The normalised CoM x reference (from where the CoM stood to the behaviour's
    /// `com_x_ref` over settle + reach).
    pub com_x_ref: f64,
    /// From the grasp on: the share of the CoM jump at the grasp still offset (1 at the
    /// grasp, fading to 0 over the approach); `None` before the grasp.
    pub com_fade: Option<f64>,
    /// Where the worker looks.
    pub gaze: Vector3<f64>,
    /// Whether the posture is sampled (REBA, the recorded series): every
    /// `simulation.record_every` steps.
    pub sampled: bool,
}

/// The schedule of a whole activity.
#[derive(Debug, Clone)]
pub(super) struct Schedule {
    /// Control / physics time step [s].
    pub dt: f64,
    /// One plan per control step.
    pub steps: Vec<StepPlan>,
    /// The step at which the grasp is checked and the tool attached (the first at or
    /// after the timeline's grasp time; `None` when the activity ends before).
    pub grasp_step: Option<usize>,
    /// How many steps are hold steps (the denominator of ε_p and ε_r when the activity
    /// completes).
    pub hold_steps: usize,
}

impl Schedule {
    /// The schedule of `timeline` for a worker whose CoM stands at normalised x `com_x0`
    /// and who first looks at `gaze_start`, under a behaviour asking for CoM x
    /// `com_x_ref`.
    pub fn new(
        s: &Scenario,
        timeline: &Timeline,
        com_x0: f64,
        com_x_ref: f64,
        gaze_start: &Vector3<f64>,
    ) -> Schedule {
        let dt = s.simulation.physics.dt;
        let n_steps = (timeline.duration / dt).round() as usize;
        let com_shift = s.timeline.settle + s.timeline.reach;
        let record_every = s.simulation.record_every.max(1);
        let steps: Vec<StepPlan> = (0..n_steps)
            .map(|k| {
                let t = k as f64 * dt;
                let (frame, reference) = timeline.reference(t);
                let hold = match (timeline.phase(t), timeline.hold_target(t)) {
                    (Phase::Hold(_), Some((_, target, rot))) => Some((target, rot)),
                    _ => None,
                };
                let (sc, _, _) = min_jerk_profile(t, com_shift);
                let com_fade = (t >= timeline.grasp_time).then(|| {
                    let (sg, _, _) = min_jerk_profile(t - timeline.grasp_time, s.timeline.approach);
                    1.0 - sg
                });
                StepPlan {
                    t,
                    frame,
                    reference,
                    hold,
                    com_x_ref: com_x0 + (com_x_ref - com_x0) * sc,
                    com_fade,
                    gaze: timeline.gaze_target(t, gaze_start),
                    sampled: k % record_every == 0,
                }
            })
            .collect();
        let hold_steps = steps
            .iter()
            .filter(|p| matches!(timeline.phase(p.t), Phase::Hold(_)))
            .count();
        Schedule {
            dt,
            grasp_step: steps.iter().position(|p| p.com_fade.is_some()),
            steps,
            hold_steps,
        }
    }
}
