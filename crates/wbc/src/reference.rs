//! References the activity sets every step: the hand pose with its velocity and
//! acceleration (e.g. from [`MinJerk`]), the gaze target, and which foot is which.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector6};
use serde::{Deserialize, Serialize};

/// One of the two feet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Foot {
    /// Left foot (`left_sole` frame).
    Left,
    /// Right foot (`right_sole` frame).
    Right,
}

impl Foot {
    /// Both feet, left first (the order of the contact wrenches).
    pub const BOTH: [Foot; 2] = [Foot::Left, Foot::Right];

    /// Index 0 (left) or 1 (right).
    pub fn index(self) -> usize {
        match self {
            Foot::Left => 0,
            Foot::Right => 1,
        }
    }

    /// Name of the sole frame in the dhm model.
    pub fn sole_frame(self) -> &'static str {
        match self {
            Foot::Left => "left_sole",
            Foot::Right => "right_sole",
        }
    }
}

/// Desired motion of the hand-task frame, world axes (LOCAL_WORLD_ALIGNED, like the
/// dhm Jacobians): pose, twist (v, ω) and classical acceleration (a, ω̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandReference {
    /// Desired world placement of the task frame.
    pub pose: Isometry3<f64>,
    /// Desired (linear, angular) velocity [m/s, rad/s].
    pub velocity: Vector6<f64>,
    /// Desired (linear, angular) acceleration [m/s², rad/s²].
    pub acceleration: Vector6<f64>,
}

impl HandReference {
    /// A still pose (zero velocity and acceleration).
    pub fn hold(pose: Isometry3<f64>) -> Self {
        HandReference {
            pose,
            velocity: Vector6::zeros(),
            acceleration: Vector6::zeros(),
        }
    }
}

/// Normalised minimum-jerk profile (Flash & Hogan 1985) s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its
/// first two time derivatives at time `t` [s] of a motion of `duration` seconds started at
/// t = 0: (s, ṡ, s̈). Clamped outside [0, duration]; a motion of zero duration is done.
pub fn min_jerk_profile(t: f64, duration: f64) -> (f64, f64, f64) {
    if duration <= 0.0 || t >= duration {
        return (1.0, 0.0, 0.0);
    }
    if t <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let x = t / duration;
    let s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
    let ds = 30.0 * x * x * (1.0 - x) * (1.0 - x) / duration;
    let dds = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (duration * duration);
    (s, ds, dds)
}

/// Minimum-jerk motion from pose `start` to pose `end` at time `t` of a motion of
/// `duration` seconds: the position on the straight line p₀ + (p₁ − p₀)·s(t), the
/// orientation on the geodesic R₀·exp(s(t)·log(R₀ᵀR₁)) ([`min_jerk_profile`]); velocities
/// and accelerations in world axes, zero at both ends.
pub fn min_jerk_pose(
    start: &Isometry3<f64>,
    end: &Isometry3<f64>,
    t: f64,
    duration: f64,
) -> HandReference {
    let (s, ds, dds) = min_jerk_profile(t, duration);
    let (pa, ra) = (&start.translation.vector, &start.rotation);
    let (pb, rb) = (&end.translation.vector, &end.rotation);
    let dp = pb - pa;
    let w_body = (ra.inverse() * rb).scaled_axis();
    let w_world = ra * w_body;
    let p = pa + dp * s;
    let r = ra * UnitQuaternion::from_scaled_axis(w_body * s);
    let (v, a) = (dp * ds, dp * dds);
    let (om, al) = (w_world * ds, w_world * dds);
    HandReference {
        pose: Isometry3::from_parts(Translation3::from(p), r),
        velocity: Vector6::new(v.x, v.y, v.z, om.x, om.y, om.z),
        acceleration: Vector6::new(a.x, a.y, a.z, al.x, al.y, al.z),
    }
}

/// Minimum-jerk interpolation between two poses over `duration` seconds
/// ([`min_jerk_pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinJerk {
    /// Start pose.
    pub start: Isometry3<f64>,
    /// End pose.
    pub end: Isometry3<f64>,
    /// Duration [s] (> 0).
    pub duration: f64,
}

impl MinJerk {
    /// Reference at time `t` [s] from the start (clamped to [0, duration]).
    pub fn sample(&self, t: f64) -> HandReference {
        min_jerk_pose(&self.start, &self.end, t, self.duration)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_jerk_endpoints_and_derivatives() {
        let a = Isometry3::translation(0.1, 0.2, 0.3);
        let b = Isometry3::from_parts(
            Translation3::new(0.5, -0.1, 0.9),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5),
        );
        let mj = MinJerk {
            start: a,
            end: b,
            duration: 1.5,
        };
        let r0 = mj.sample(0.0);
        let r1 = mj.sample(1.5);
        assert!((r0.pose.translation.vector - a.translation.vector).norm() < 1e-12);
        assert!((r1.pose.translation.vector - b.translation.vector).norm() < 1e-12);
        assert!(r1.pose.rotation.angle_to(&b.rotation) < 1e-9);
        assert!(r0.velocity.norm() < 1e-12 && r1.velocity.norm() < 1e-12);
        // Velocity and acceleration are the derivatives of the pose (central differences).
        let (t, h) = (0.6, 1e-5);
        let (m, c, p) = (mj.sample(t - h), mj.sample(t), mj.sample(t + h));
        let v_fd = (p.pose.translation.vector - m.pose.translation.vector) / (2.0 * h);
        assert!((v_fd - c.velocity.fixed_rows::<3>(0)).norm() < 1e-6);
        let w_fd = (p.pose.rotation * m.pose.rotation.inverse()).scaled_axis() / (2.0 * h);
        assert!((w_fd - c.velocity.fixed_rows::<3>(3)).norm() < 1e-6);
        let a_fd = (p.velocity - m.velocity) / (2.0 * h);
        assert!((a_fd - c.acceleration).norm() < 1e-5);
    }

    #[test]
    fn profile_boundary_conditions_and_derivatives() {
        let d = 2.0;
        assert_eq!(min_jerk_profile(0.0, d), (0.0, 0.0, 0.0));
        assert_eq!(min_jerk_profile(d, d), (1.0, 0.0, 0.0));
        let (s, _, _) = min_jerk_profile(1.0, d);
        assert!((s - 0.5).abs() < 1e-15);
        let h = 1e-6;
        for t in [0.3, 0.9, 1.7] {
            let (s0, ds, dds) = min_jerk_profile(t, d);
            let (sp, dsp, _) = min_jerk_profile(t + h, d);
            let (sm, dsm, _) = min_jerk_profile(t - h, d);
            assert!(((sp - sm) / (2.0 * h) - ds).abs() < 1e-8);
            assert!(((dsp - dsm) / (2.0 * h) - dds).abs() < 1e-6);
            assert!((0.0..=1.0).contains(&s0));
        }
    }
}
