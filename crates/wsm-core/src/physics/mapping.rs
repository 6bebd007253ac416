//! The joint parametrisation between dhm and Rapier.
//!
//! dhm writes every anatomical joint as a chain of revolute DoFs with coincident centres
//! (URDF-compatible). In Rapier a three-DoF chain R(θ) = Rot(a₁, θ₁)·Rot(a₂, θ₂)·Rot(a₃, θ₃)
//! with mutually orthogonal axes can be one spherical joint whose orientation
//! (`joint_rot()`) is R(θ) and whose velocity is the relative angular velocity ω expressed
//! in the parent-side joint frame:
//!
//! * ω = E(θ)·θ̇ with E(θ) = [a₁, Rot(a₁, θ₁)·a₂, Rot(a₁, θ₁)·Rot(a₂, θ₂)·a₃];
//! * torques: a joint torque vector τ_ω (parent-side joint frame) does the power
//!   τ_ωᵀ ω = (Eᵀ τ_ω)ᵀ θ̇, so τ_θ = Eᵀ τ_ω and the controller's τ_θ is applied as
//!   τ_ω = E⁻ᵀ τ_θ;
//! * θ is recovered from R by an Euler (Tait–Bryan) decomposition about (a₁, a₂, a₃), unique
//!   while |θ₂| < 90°. E is singular at |θ₂| = 90°, which is why only joints whose middle
//!   DoF stays well inside ±90° over its range of motion are made spherical.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Rotation about a unit axis.
pub fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), angle)
}

/// R(θ) = Rot(a₁, θ₁)·Rot(a₂, θ₂)·Rot(a₃, θ₃).
pub fn euler_rotation(axes: &[Vector3<f64>; 3], theta: &[f64; 3]) -> Rotation3<f64> {
    axis_rotation(&axes[0], theta[0])
        * axis_rotation(&axes[1], theta[1])
        * axis_rotation(&axes[2], theta[2])
}

/// Whether three unit axes are mutually orthogonal (to 1e-9), the condition for
/// [`euler_angles`].
pub fn orthogonal_axes(axes: &[Vector3<f64>; 3]) -> bool {
    let tol = 1e-9;
    axes[0].dot(&axes[1]).abs() < tol
        && axes[1].dot(&axes[2]).abs() < tol
        && axes[0].dot(&axes[2]).abs() < tol
}

/// The Euler angles θ with [`euler_rotation`]`(axes, θ) = r`, θ₁, θ₃ ∈ (−π, π],
/// θ₂ ∈ [−π/2, π/2]; the axes must be mutually orthogonal unit vectors.
pub fn euler_angles(axes: &[Vector3<f64>; 3], r: &Rotation3<f64>) -> [f64; 3] {
    // In the basis B = [a₁, a₂, ±a₃] (made proper), R = B·Rx(θ₁)·Ry(θ₂)·Rz(±θ₃)·Bᵀ.
    let flip = axes[0].cross(&axes[1]).dot(&axes[2]) < 0.0;
    let a3 = if flip { -axes[2] } else { axes[2] };
    let b = Matrix3::from_columns(&[axes[0], axes[1], a3]);
    let m = b.transpose() * r.matrix() * b;
    let t2 = m[(0, 2)].clamp(-1.0, 1.0).asin();
    let t1 = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let t3 = (-m[(0, 1)]).atan2(m[(0, 0)]);
    [t1, t2, if flip { -t3 } else { t3 }]
}

/// E(θ): ω = E(θ)·θ̇ in the parent-side joint frame.
pub fn euler_rate_matrix(axes: &[Vector3<f64>; 3], theta: &[f64; 3]) -> Matrix3<f64> {
    let r1 = axis_rotation(&axes[0], theta[0]);
    let r12 = r1 * axis_rotation(&axes[1], theta[1]);
    Matrix3::from_columns(&[axes[0], r1 * axes[1], r12 * axes[2]])
}

/// nalgebra ↔ Rapier (glam) conversions.
pub(crate) mod convert {
    use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
    use rapier3d_f64::math::{Pose, Rotation, Vector};

    /// nalgebra vector → Rapier vector.
    pub fn vec(v: &Vector3<f64>) -> Vector {
        Vector::new(v.x, v.y, v.z)
    }

    /// Rapier vector → nalgebra vector.
    pub fn na_vec(v: Vector) -> Vector3<f64> {
        Vector3::new(v.x, v.y, v.z)
    }

    /// nalgebra unit quaternion → Rapier rotation.
    pub fn rot(q: &UnitQuaternion<f64>) -> Rotation {
        Rotation::from_xyzw(q.i, q.j, q.k, q.w)
    }

    /// Rapier rotation → nalgebra unit quaternion.
    pub fn na_rot(r: Rotation) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z))
    }

    /// nalgebra isometry → Rapier pose.
    pub fn pose(p: &Isometry3<f64>) -> Pose {
        Pose::from_parts(vec(&p.translation.vector), rot(&p.rotation))
    }

    /// Rapier pose → nalgebra isometry.
    pub fn na_pose(p: &Pose) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(na_vec(p.translation)),
            na_rot(p.rotation),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes_sets() -> Vec<[Vector3<f64>; 3]> {
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        vec![
            [y, x, z],
            [-y, x, -z],
            [-y, -x, -z],
            [y, -x, z],
            [x, y, z],
            [z, -x, y],
        ]
    }

    #[test]
    fn euler_round_trip() {
        for axes in axes_sets() {
            for th in [
                [0.3, -0.7, 1.2],
                [-2.5, 1.2, -3.0],
                [0.0, 0.0, 0.0],
                [1.0, -1.5, 0.2],
            ] {
                let r = euler_rotation(&axes, &th);
                let back = euler_angles(&axes, &r);
                for k in 0..3 {
                    assert!((back[k] - th[k]).abs() < 1e-12, "{axes:?} {th:?} {back:?}");
                }
            }
        }
    }

    #[test]
    fn rate_matrix_matches_finite_differences() {
        let axes = axes_sets()[1];
        let th = [0.4, -0.3, 0.8];
        let rate = [0.7, -1.1, 0.5];
        let h = 1e-7;
        let r0 = euler_rotation(&axes, &th);
        let th1 = [
            th[0] + h * rate[0],
            th[1] + h * rate[1],
            th[2] + h * rate[2],
        ];
        let r1 = euler_rotation(&axes, &th1);
        // Quaternion log: the matrix one (acos of the trace) is inaccurate near identity.
        let w_fd =
            nalgebra::UnitQuaternion::from_rotation_matrix(&(r1 * r0.inverse())).scaled_axis() / h;
        let w = euler_rate_matrix(&axes, &th) * Vector3::from(rate);
        assert!((w - w_fd).norm() < 1e-6, "{w} vs {w_fd}");
    }
}
