//! References the activity sets every step: the hand pose with its velocity and
//! acceleration (e.g. from [`MinJerk`]), the gaze target, and which foot is which.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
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

/// Minimum-jerk interpolation between two poses over `duration` seconds: the position
/// follows p₀ + (p₁ − p₀)·s(t), the orientation the geodesic R₀·exp(s(t)·log(R₀ᵀR₁)), with
/// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity and acceleration at both ends).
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
        let d = self.duration.max(1e-9);
        let tau = (t / d).clamp(0.0, 1.0);
        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let sd = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / d;
        let sdd = 60.0 * tau * (1.0 - 2.0 * tau) * (1.0 - tau) / (d * d);
        let dp: Vector3<f64> = self.end.translation.vector - self.start.translation.vector;
        let r0 = self.start.rotation;
        // Rotation from start to end as a world-frame rotation vector: R₁ = exp(w)·R₀.
        let w = (self.end.rotation * r0.inverse()).scaled_axis();
        let p = self.start.translation.vector + dp * s;
        let r = UnitQuaternion::from_scaled_axis(w * s) * r0;
        let (v, a) = (dp * sd, dp * sdd);
        let (om, al) = (w * sd, w * sdd);
        HandReference {
            pose: Isometry3::from_parts(Translation3::from(p), r),
            velocity: Vector6::new(v.x, v.y, v.z, om.x, om.y, om.z),
            acceleration: Vector6::new(a.x, a.y, a.z, al.x, al.y, al.z),
        }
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
}
