//! The `/scene` entities: the human's collision shapes (frame-locked to the body frames),
//! the workstation's boxes (in `world`), the centre-of-mass marker and the tool.

use foxglove::messages::{
    CubePrimitive, CylinderPrimitive, SceneEntity, SceneUpdate, SpherePrimitive,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::geometry::{color, pose, size, timestamp, vector};
use super::{COM_FRAME, StaticBox, TOOL_FRAME, ToolGeometry, WORLD_FRAME};

/// Colours of the human by side: midline, left (bluish), right (reddish).
const SKIN: [[f32; 4]; 3] = [
    [0.86, 0.74, 0.62, 1.0],
    [0.62, 0.72, 0.90, 1.0],
    [0.92, 0.62, 0.56, 1.0],
];
/// Colour of the tool.
const TOOL_RGBA: [f32; 4] = [0.95, 0.55, 0.10, 1.0];
/// Colour of the centre-of-mass marker.
const COM_RGBA: [f32; 4] = [0.10, 0.10, 0.10, 0.9];
/// Diameter of the centre-of-mass marker [m].
const COM_DIAMETER: f64 = 0.05;

/// The one scene update of a recording, time-stamped at `t0_ns`.
pub(super) fn scene_update(
    model: &dhm::Model,
    world: &[StaticBox],
    tool: Option<&ToolGeometry>,
    t0_ns: u64,
) -> SceneUpdate {
    let mut entities: Vec<SceneEntity> =
        model.bodies.iter().map(|b| body_entity(b, t0_ns)).collect();
    entities.extend(world.iter().map(|b| box_entity(b, t0_ns)));
    let mut com = entity(COM_FRAME, COM_FRAME, t0_ns);
    com.spheres
        .push(sphere(&Isometry3::identity(), COM_DIAMETER, COM_RGBA));
    entities.push(com);
    if let Some(tool) = tool {
        entities.push(tool_entity(tool, t0_ns));
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// An empty entity `id` locked to `frame` (lifetime zero: it stays until replaced).
fn entity(id: &str, frame: &str, ns: u64) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(ns)),
        frame_id: frame.to_string(),
        id: id.to_string(),
        frame_locked: true,
        ..Default::default()
    }
}

fn side_color(side: dhm::model::Side) -> [f32; 4] {
    match side {
        dhm::model::Side::Midline => SKIN[0],
        dhm::model::Side::Left => SKIN[1],
        dhm::model::Side::Right => SKIN[2],
    }
}

/// A body's collision shapes in its link frame (a capsule is a cylinder and two spheres).
fn body_entity(body: &dhm::model::Body, ns: u64) -> SceneEntity {
    let mut e = entity(&format!("body/{}", body.name), &body.name, ns);
    let rgba = side_color(body.side);
    for c in &body.collision {
        let p = &c.placement;
        match c.shape {
            dhm::model::Shape::Capsule {
                radius,
                half_length,
            } => {
                e.cylinders
                    .push(cylinder(p, 2.0 * radius, 2.0 * half_length, rgba));
                for s in [-1.0, 1.0] {
                    let end = p * Translation3::new(0.0, 0.0, s * half_length);
                    e.spheres.push(sphere(&end, 2.0 * radius, rgba));
                }
            }
            dhm::model::Shape::Box { half_extents } => e.cubes.push(CubePrimitive {
                pose: Some(pose(p)),
                size: Some(vector(&(2.0 * half_extents))),
                color: Some(color(rgba)),
            }),
            dhm::model::Shape::Sphere { radius } => e.spheres.push(sphere(p, 2.0 * radius, rgba)),
        }
    }
    e
}

fn cylinder(p: &Isometry3<f64>, diameter: f64, height: f64, rgba: [f32; 4]) -> CylinderPrimitive {
    CylinderPrimitive {
        pose: Some(pose(p)),
        size: Some(size(diameter, height)),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(color(rgba)),
    }
}

fn sphere(p: &Isometry3<f64>, diameter: f64, rgba: [f32; 4]) -> SpherePrimitive {
    SpherePrimitive {
        pose: Some(pose(p)),
        size: Some(size(diameter, diameter)),
        color: Some(color(rgba)),
    }
}

/// A workstation box, fixed in the world.
fn box_entity(b: &StaticBox, ns: u64) -> SceneEntity {
    let mut e = entity(&format!("world/{}", b.name), WORLD_FRAME, ns);
    e.cubes.push(CubePrimitive {
        pose: Some(pose(&Isometry3::translation(
            b.center[0],
            b.center[1],
            b.center[2],
        ))),
        size: Some(vector(&(2.0 * Vector3::from(b.half_extents)))),
        color: Some(color(b.rgba)),
    });
    e
}

/// The tool: a cylinder from the handle frame's origin to the tip.
fn tool_entity(tool: &ToolGeometry, ns: u64) -> SceneEntity {
    let tip = Vector3::from(tool.tip_offset);
    // Cylinder axis (local z) along the handle → tip direction, centred on the segment.
    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &tip).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    let p = Isometry3::from_parts(Translation3::from(0.5 * tip), rot);
    let mut e = entity(TOOL_FRAME, TOOL_FRAME, ns);
    e.cylinders
        .push(cylinder(&p, 2.0 * tool.radius, tip.norm(), TOOL_RGBA));
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn human() -> dhm::Model {
        dhm::build_human(&dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap()).unwrap()
    }

    #[test]
    fn capsules_become_a_cylinder_and_two_spheres() {
        let m = human();
        let up = m
            .bodies
            .iter()
            .find(|b| b.name == "right_upper_arm")
            .unwrap();
        let e = body_entity(up, 0);
        let caps = up
            .collision
            .iter()
            .filter(|c| matches!(c.shape, dhm::model::Shape::Capsule { .. }))
            .count();
        assert!(caps > 0);
        assert_eq!(e.cylinders.len(), caps);
        assert!(e.spheres.len() >= 2 * caps);
        assert_eq!(e.frame_id, "right_upper_arm");
        assert!(e.frame_locked);
    }

    #[test]
    fn every_body_box_com_and_tool_is_an_entity() {
        let m = human();
        let world = [StaticBox {
            name: "belt".into(),
            center: [1.0, 0.0, 0.5],
            half_extents: [0.5, 0.5, 0.25],
            rgba: [0.3, 0.3, 0.3, 1.0],
        }];
        let tool = ToolGeometry {
            radius: 0.02,
            tip_offset: [0.0, 0.0, -0.25],
        };
        let u = scene_update(&m, &world, Some(&tool), 5);
        assert_eq!(u.entities.len(), m.bodies.len() + 3);
        let t = u.entities.iter().find(|e| e.id == "tool").unwrap();
        let c = &t.cylinders[0];
        let z = c.pose.unwrap().position.unwrap().z;
        assert!((z + 0.125).abs() < 1e-12 && (c.size.unwrap().z - 0.25).abs() < 1e-12);
        let b = u.entities.iter().find(|e| e.id == "world/belt").unwrap();
        assert_eq!(
            (b.frame_id.as_str(), b.cubes[0].size.unwrap().x),
            ("world", 1.0)
        );
    }
}
