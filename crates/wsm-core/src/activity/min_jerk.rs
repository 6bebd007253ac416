//! Minimum-jerk interpolation (Flash & Hogan 1985): s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.

use nalgebra::{UnitQuaternion, Vector3};

/// Normalised min-jerk profile and its first two time derivatives at time t of a motion of
/// duration `duration` started at t = 0: (s, ṡ, s̈). Clamped outside [0, duration].
pub fn profile(t: f64, duration: f64) -> (f64, f64, f64) {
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

/// A pose reference with its first and second derivatives (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseRef {
    /// Position [m].
    pub position: Vector3<f64>,
    /// Linear velocity [m/s].
    pub velocity: Vector3<f64>,
    /// Linear acceleration [m/s²].
    pub acceleration: Vector3<f64>,
    /// Orientation.
    pub orientation: UnitQuaternion<f64>,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration [rad/s²].
    pub angular_acceleration: Vector3<f64>,
}

impl PoseRef {
    /// A motionless pose.
    pub fn fixed(position: Vector3<f64>, orientation: UnitQuaternion<f64>) -> Self {
        PoseRef {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            orientation,
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }
}

/// Min-jerk from pose a to pose b (position straight line, orientation along the geodesic
/// R(s) = R_a exp(s·log(R_aᵀ R_b))), at time t of a motion of duration `duration`.
pub fn interpolate(
    pa: &Vector3<f64>,
    ra: &UnitQuaternion<f64>,
    pb: &Vector3<f64>,
    rb: &UnitQuaternion<f64>,
    t: f64,
    duration: f64,
) -> PoseRef {
    let (s, ds, dds) = profile(t, duration);
    let dp = pb - pa;
    let w_body = (ra.inverse() * rb).scaled_axis();
    let w_world = ra * w_body;
    PoseRef {
        position: pa + dp * s,
        velocity: dp * ds,
        acceleration: dp * dds,
        orientation: ra * UnitQuaternion::from_scaled_axis(w_body * s),
        angular_velocity: w_world * ds,
        angular_acceleration: w_world * dds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_boundary_conditions_and_derivatives() {
        let d = 2.0;
        assert_eq!(profile(0.0, d), (0.0, 0.0, 0.0));
        assert_eq!(profile(d, d), (1.0, 0.0, 0.0));
        let (s, _, _) = profile(1.0, d);
        assert!((s - 0.5).abs() < 1e-15);
        let h = 1e-6;
        for t in [0.3, 0.9, 1.7] {
            let (s0, ds, dds) = profile(t, d);
            let (sp, dsp, _) = profile(t + h, d);
            let (sm, dsm, _) = profile(t - h, d);
            assert!(((sp - sm) / (2.0 * h) - ds).abs() < 1e-8);
            assert!(((dsp - dsm) / (2.0 * h) - dds).abs() < 1e-6);
            assert!((0.0..=1.0).contains(&s0));
        }
    }

    #[test]
    fn orientation_reaches_target_and_velocity_is_consistent() {
        let ra = UnitQuaternion::from_euler_angles(0.1, -0.4, 0.3);
        let rb = UnitQuaternion::from_euler_angles(-0.5, 0.2, 1.0);
        let p = Vector3::zeros();
        let end = interpolate(&p, &ra, &p, &rb, 3.0, 2.0);
        assert!(end.orientation.angle_to(&rb) < 1e-12);
        let h = 1e-6;
        let a = interpolate(&p, &ra, &p, &rb, 0.8 - h, 2.0);
        let b = interpolate(&p, &ra, &p, &rb, 0.8 + h, 2.0);
        let w_fd = (b.orientation * a.orientation.inverse()).scaled_axis() / (2.0 * h);
        let mid = interpolate(&p, &ra, &p, &rb, 0.8, 2.0);
        assert!((w_fd - mid.angular_velocity).norm() < 1e-6);
    }
}
