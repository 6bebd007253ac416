//! Conversions from nalgebra poses to Foxglove's geometry messages, and time stamps.

use foxglove::messages::{Color, Pose, Quaternion, Timestamp, Vector3};
use nalgebra::{Isometry3, UnitQuaternion};

/// Foxglove vector from components.
pub(super) fn vector(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

/// Foxglove quaternion (x, y, z, w).
pub(super) fn quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

/// Foxglove pose of an isometry.
pub(super) fn pose(p: &Isometry3<f64>) -> Pose {
    Pose {
        position: Some(vector(&p.translation.vector)),
        orientation: Some(quaternion(&p.rotation)),
    }
}

/// Size vector with the same value along x and y (cylinders, spheres).
pub(super) fn size(xy: f64, z: f64) -> Vector3 {
    Vector3 { x: xy, y: xy, z }
}

/// Foxglove colour from RGBA components.
pub(super) fn color(rgba: [f32; 4]) -> Color {
    Color {
        r: f64::from(rgba[0]),
        g: f64::from(rgba[1]),
        b: f64::from(rgba[2]),
        a: f64::from(rgba[3]),
    }
}

/// Time stamp of a log time in ns since the epoch.
pub(super) fn timestamp(ns: u64) -> Timestamp {
    // `validate` keeps times below 1e9 s, so the seconds fit in u32.
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_split_seconds_and_nanoseconds() {
        let t = timestamp(2_500_000_001);
        assert_eq!((t.sec(), t.nsec()), (2, 500_000_001));
        assert_eq!(t.total_nanos(), 2_500_000_001);
    }

    #[test]
    fn quaternions_keep_their_components() {
        let r = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let q = quaternion(&r);
        assert_eq!([q.x, q.y, q.z, q.w], [r.i, r.j, r.k, r.w]);
    }
}
