//! The workstation of a scenario as physics objects (and as boxes, which recordings draw).

use dhm::{CollisionShape, Inertia, Shape};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::physics::{ToolSpec, WorldBuilder};
use crate::scenario::Scenario;

/// A named axis-aligned box of the workstation: (name, centre, half extents).
pub type WorkstationBox = (&'static str, Vector3<f64>, Vector3<f64>);

/// The conveyor belt, the panel and the tool holder shelf.
pub fn workstation_boxes(s: &Scenario) -> Vec<WorkstationBox> {
    let c = &s.conveyor;
    let p = &s.panel;
    let far = c.front_x + c.depth;
    let belt = (
        "conveyor",
        Vector3::new(c.front_x + 0.5 * c.depth, c.center_y, 0.5 * c.height),
        Vector3::new(0.5 * c.depth, 0.5 * c.length, 0.5 * c.height),
    );
    let panel = (
        "panel",
        Vector3::new(
            far + 0.5 * p.thickness,
            c.center_y,
            0.5 * (c.height + p.top),
        ),
        Vector3::new(0.5 * p.thickness, 0.5 * p.width, 0.5 * (p.top - c.height)),
    );
    let t = &s.tool;
    let tip = holder_orientation(s) * Vector3::from(t.tip_offset);
    let h = Vector3::from(t.holder_position);
    let mid = h + tip * 0.5;
    let shelf_half = Vector3::new(0.5 * tip.norm().max(0.1) + 0.02, 0.06, 0.01);
    let shelf = (
        "tool_holder",
        Vector3::new(mid.x, mid.y, h.z - t.radius - shelf_half.z - 0.001),
        shelf_half,
    );
    vec![belt, panel, shelf]
}

/// Mass properties of the tool in its handle frame: a solid cylinder along the tool axis
/// from the handle to the tip, its centre of mass moved to `tool.com_offset`.
pub fn tool_inertia(s: &Scenario) -> Inertia {
    let t = &s.tool;
    let tip = Vector3::from(t.tip_offset);
    let (l, r, m) = (tip.norm(), t.radius.max(0.03), t.mass);
    let a = tip / l;
    let ip = m * (3.0 * r * r + l * l) / 12.0;
    let il = 0.5 * m * r * r;
    Inertia {
        mass: m,
        com: Vector3::from(t.com_offset),
        inertia: Matrix3::identity() * ip + a * a.transpose() * (il - ip),
    }
}

/// The held tool as a payload of the hand body ([`dhm::Model::add_payload`]):
/// [`tool_inertia`] moved into the hand's body frame, where `hand_to_tool` places the
/// tool's handle frame (the weld of the grasp). The centre of mass is moved by the whole
/// isometry, translation included: the controller's model must carry the tool where the
/// physics carries it (tests/physics_dynamics.rs compares the two).
pub fn tool_payload(s: &Scenario, hand_to_tool: &Isometry3<f64>) -> Inertia {
    tool_inertia(s).transformed(hand_to_tool)
}

/// Orientation of the tool's handle frame on its holder: the tool lies horizontally,
/// its axis (`tool.tip_offset`) pointing forward (+x), by the smallest rotation.
pub fn holder_orientation(s: &Scenario) -> UnitQuaternion<f64> {
    let tip = Vector3::from(s.tool.tip_offset);
    let flat = Vector3::new(tip.x, tip.y, 0.0);
    let flat = if flat.norm() > 1e-9 {
        flat
    } else {
        Vector3::x()
    };
    UnitQuaternion::rotation_between(&tip, &Vector3::new(flat.norm(), 0.0, 0.0))
        .unwrap_or_else(UnitQuaternion::identity)
}

/// The tool's physics description, resting on its holder ([`holder_orientation`]).
pub fn tool_spec(s: &Scenario) -> ToolSpec {
    let t = &s.tool;
    let tip = Vector3::from(t.tip_offset);
    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &tip)
        .unwrap_or_else(UnitQuaternion::identity);
    ToolSpec {
        name: "tool".into(),
        pose: Isometry3::from_parts(
            Translation3::from(Vector3::from(t.holder_position)),
            holder_orientation(s),
        ),
        inertia: tool_inertia(s),
        shapes: vec![CollisionShape {
            shape: Shape::Capsule {
                radius: t.radius,
                half_length: 0.5 * tip.norm(),
            },
            placement: Isometry3::from_parts(Translation3::from(tip * 0.5), rot),
        }],
    }
}

/// Adds the workstation to a physics world builder.
pub fn add_workstation<'a>(mut b: WorldBuilder<'a>, s: &Scenario) -> WorldBuilder<'a> {
    for (name, c, h) in workstation_boxes(s) {
        let pose = Isometry3::translation(c.x, c.y, c.z);
        b = match name {
            "tool_holder" => b.tool_support_box(name, pose, h),
            "panel" => b.panel_box(name, pose, h),
            _ => b.static_box(name, pose, h),
        };
    }
    b.tool(tool_spec(s))
}
