//! The activity's timeline: phases and the hand / tool-tip reference at any time.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::scenario::Scenario;
use wbc::{HandReference, min_jerk_pose, min_jerk_profile};

/// Which frame the hand task controls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlledFrame {
    /// The right grip centre (before the grasp).
    Grip,
    /// The tool tip (after the grasp).
    ToolTip,
}

/// A phase of the activity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Standing still.
    Settle,
    /// Hand to the handle.
    Reach,
    /// Dwell at the handle; the grasp is checked at its end.
    Grasp,
    /// Tool tip to the approach point of the first hole.
    Approach,
    /// Tool tip into the first hole.
    Insert,
    /// Tool tip held on hole k (0-based): ε_p and ε_r are measured here.
    Hold(usize),
    /// Tool tip from hole k to hole k + 1.
    Transfer(usize),
    /// After the last hold.
    Done,
}

#[derive(Debug, Clone)]
struct Segment {
    phase: Phase,
    start: f64,
    duration: f64,
    frame: ControlledFrame,
    from: (Vector3<f64>, UnitQuaternion<f64>),
    to: (Vector3<f64>, UnitQuaternion<f64>),
}

/// The activity's timeline for one worker: built from the scenario and the worker's
/// initial grip pose.
#[derive(Debug, Clone)]
pub struct Timeline {
    segments: Vec<Segment>,
    /// Gaze destinations: (time the gaze starts moving to it, point).
    gaze: Vec<(f64, Vector3<f64>)>,
    gaze_shift: f64,
    /// Time at which the grasp is checked and the tool attached [s].
    pub grasp_time: f64,
    /// Total duration [s].
    pub duration: f64,
}

/// Orientation of the grip frame that points the tool axis `axis` (grip frame) along −n.
pub fn orientation_for_hole(axis: &Vector3<f64>, normal: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(axis, &(-normal)).unwrap_or_else(|| {
        // Anti-parallel: half a turn about any axis orthogonal to `axis`.
        let ortho = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        UnitQuaternion::from_scaled_axis(axis.cross(&ortho).normalize() * std::f64::consts::PI)
    })
}

impl Timeline {
    /// Timeline for a worker whose grip starts at `grip_start` (world pose).
    // long: one block per phase of the activity, in their order (docs/method.md §4.3).
    pub fn new(scenario: &Scenario, grip_start: (Vector3<f64>, UnitQuaternion<f64>)) -> Timeline {
        let tl = &scenario.timeline;
        let tool = &scenario.tool;
        let tip = Vector3::from(tool.tip_offset);
        let axis = tip.normalize();
        let handle = Vector3::from(tool.holder_position);
        let handle_rot = super::world::holder_orientation(scenario);
        let tip_at_holder = handle + handle_rot * tip;
        let holes: Vec<(Vector3<f64>, UnitQuaternion<f64>, Vector3<f64>)> = scenario
            .holes
            .iter()
            .map(|h| {
                let n = Vector3::from(h.normal);
                (
                    Vector3::from(h.position),
                    orientation_for_hole(&axis, &n),
                    n,
                )
            })
            .collect();
        let mut segs = Vec::new();
        let mut t = 0.0;
        let mut push = |phase, duration: f64, frame, from, to, t: &mut f64| {
            segs.push(Segment {
                phase,
                start: *t,
                duration,
                frame,
                from,
                to,
            });
            *t += duration;
        };
        push(
            Phase::Settle,
            tl.settle,
            ControlledFrame::Grip,
            grip_start,
            grip_start,
            &mut t,
        );
        push(
            Phase::Reach,
            tl.reach,
            ControlledFrame::Grip,
            grip_start,
            (handle, handle_rot),
            &mut t,
        );
        push(
            Phase::Grasp,
            tl.grasp,
            ControlledFrame::Grip,
            (handle, handle_rot),
            (handle, handle_rot),
            &mut t,
        );
        let grasp_time = t;
        let (h0, r0, n0) = holes[0];
        let approach = h0 + n0 * tl.approach_distance;
        push(
            Phase::Approach,
            tl.approach,
            ControlledFrame::ToolTip,
            (tip_at_holder, handle_rot),
            (approach, r0),
            &mut t,
        );
        push(
            Phase::Insert,
            tl.insert,
            ControlledFrame::ToolTip,
            (approach, r0),
            (h0, r0),
            &mut t,
        );
        for (k, (p, r, _)) in holes.iter().enumerate() {
            if k > 0 {
                let (pp, rp, _) = holes[k - 1];
                push(
                    Phase::Transfer(k - 1),
                    tl.transfer,
                    ControlledFrame::ToolTip,
                    (pp, rp),
                    (*p, *r),
                    &mut t,
                );
            }
            push(
                Phase::Hold(k),
                tl.hold,
                ControlledFrame::ToolTip,
                (*p, *r),
                (*p, *r),
                &mut t,
            );
        }
        let mut gaze: Vec<(f64, Vector3<f64>)> = Vec::new();
        for seg in &segs {
            if (seg.to.0 - seg.from.0).norm() > 1e-9 {
                let start = if gaze.is_empty() { 0.0 } else { seg.start };
                gaze.push((start, seg.to.0));
            }
        }
        Timeline {
            gaze,
            gaze_shift: tl.gaze_shift,
            segments: segs,
            grasp_time,
            duration: t,
        }
    }

    fn segment(&self, t: f64) -> Option<&Segment> {
        self.segments
            .iter()
            .find(|s| t >= s.start && t < s.start + s.duration)
    }

    /// The phase at time t.
    pub fn phase(&self, t: f64) -> Phase {
        self.segment(t).map_or(Phase::Done, |s| s.phase)
    }

    /// The controlled frame and its reference at time t.
    pub fn reference(&self, t: f64) -> (ControlledFrame, HandReference) {
        let pose = |p: &(Vector3<f64>, UnitQuaternion<f64>)| Isometry3::from_parts(p.0.into(), p.1);
        let Some(s) = self.segment(t) else {
            let last = self.segments.last().expect("a timeline has segments");
            return (last.frame, HandReference::hold(pose(&last.to)));
        };
        (
            s.frame,
            min_jerk_pose(&pose(&s.from), &pose(&s.to), t - s.start, s.duration),
        )
    }

    /// Where the worker looks at time t: the destination of the current hand motion (the
    /// handle from the start, then the approach point, the holes), reached from the
    /// previous one by a minimum-jerk shift of `timeline.gaze_shift` seconds (a jump of
    /// the target would ask the neck for hundreds of rad/s²). `start` is the point looked
    /// at in the initial posture.
    pub fn gaze_target(&self, t: f64, start: &Vector3<f64>) -> Vector3<f64> {
        let Some(k) = self.gaze.iter().rposition(|(t0, _)| *t0 <= t) else {
            return *start;
        };
        let from = if k == 0 { *start } else { self.gaze[k - 1].1 };
        let (t0, to) = self.gaze[k];
        let (s, _, _) = min_jerk_profile(t - t0, self.gaze_shift);
        from + (to - from) * s
    }

    /// The hole targeted during a hold at time t (index, position, orientation).
    pub fn hold_target(&self, t: f64) -> Option<(usize, Vector3<f64>, UnitQuaternion<f64>)> {
        match self.segment(t) {
            Some(Segment {
                phase: Phase::Hold(k),
                to,
                ..
            }) => Some((*k, to.0, to.1)),
            _ => None,
        }
    }
}
