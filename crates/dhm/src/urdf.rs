//! URDF export (urdf-rs) and import of floating-base revolute trees.
//!
//! Export: every link of the [`Model`] is a URDF link (intermediate links of multi-DoF
//! joints are massless, named `{dof}_link`), every DoF a `revolute` joint with its limits
//! (effort = τ_max, velocity bound), every extra frame a massless link on a `fixed` joint.
//! The root link is `pelvis`; load it with a free-flyer root joint (Pinocchio:
//! `pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())`). Capsules are written as
//! cylinders (URDF has no capsule).
//!
//! Import: revolute and continuous joints become DoFs, fixed joints are merged into their
//! parent (mass properties combined, the child becomes a frame), as Pinocchio does.

use std::collections::HashMap;

use nalgebra::{DVector, Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use urdf_rs::{
    Axis, Collision, Geometry, Inertial, JointLimit, JointType, LinkName, Mass, Pose, Robot, Vec3,
    Visual,
};

use crate::model::{Body, Dof, Frame, Inertia, Link, Model, Shape, Side};

/// URDF reading errors.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    /// The XML could not be parsed.
    #[error("URDF parse error: {0}")]
    Parse(String),
    /// The tree is not a single-rooted tree of revolute/fixed joints.
    #[error("unsupported URDF: {0}")]
    Unsupported(String),
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let (r, p, y) = iso.rotation.euler_angles();
    let t = iso.translation.vector;
    Pose {
        xyz: Vec3([t.x, t.y, t.z]),
        rpy: Vec3([r, p, y]),
    }
}

fn iso(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

fn inertial(i: &Inertia) -> Inertial {
    let m = &i.inertia;
    Inertial {
        origin: Pose {
            xyz: Vec3([i.com.x, i.com.y, i.com.z]),
            rpy: Vec3([0.0; 3]),
        },
        mass: Mass { value: i.mass },
        inertia: urdf_rs::Inertia {
            ixx: m[(0, 0)],
            ixy: m[(0, 1)],
            ixz: m[(0, 2)],
            iyy: m[(1, 1)],
            iyz: m[(1, 2)],
            izz: m[(2, 2)],
        },
    }
}

fn empty_link(name: &str) -> urdf_rs::Link {
    urdf_rs::Link {
        name: name.to_string(),
        inertial: inertial(&Inertia::zero()),
        visual: vec![],
        collision: vec![],
    }
}

/// The geometry of a collision shape (a capsule is written as its cylinder).
fn geometry(shape: &Shape) -> Geometry {
    match *shape {
        Shape::Capsule {
            radius,
            half_length,
        } => Geometry::Cylinder {
            radius,
            length: 2.0 * half_length,
        },
        Shape::Box { half_extents: e } => Geometry::Box {
            size: Vec3([2.0 * e.x, 2.0 * e.y, 2.0 * e.z]),
        },
        Shape::Sphere { radius } => Geometry::Sphere { radius },
    }
}

/// Link `i` of the model with its inertia and the collision shapes of its bodies (also as
/// visuals).
fn link_of(model: &Model, i: usize) -> urdf_rs::Link {
    let mut ul = empty_link(&model.links[i].name);
    ul.inertial = inertial(&model.links[i].inertia);
    for c in model
        .bodies
        .iter()
        .filter(|b| b.link == i)
        .flat_map(|b| &b.collision)
    {
        ul.collision.push(Collision {
            name: None,
            origin: pose(&c.placement),
            geometry: geometry(&c.shape),
        });
        ul.visual.push(Visual {
            name: None,
            origin: pose(&c.placement),
            geometry: geometry(&c.shape),
            material: None,
        });
    }
    ul
}

/// A joint of `joint_type` from link `parent` to link `child` placed at `origin`.
fn joint(
    name: String,
    joint_type: JointType,
    origin: &Isometry3<f64>,
    parent: &str,
    child: &str,
) -> urdf_rs::Joint {
    urdf_rs::Joint {
        name,
        joint_type,
        origin: pose(origin),
        parent: LinkName {
            link: parent.to_string(),
        },
        child: LinkName {
            link: child.to_string(),
        },
        axis: Axis::default(),
        limit: JointLimit::default(),
        calibration: None,
        dynamics: None,
        mimic: None,
        safety_controller: None,
    }
}

/// The model as a urdf-rs [`Robot`].
pub fn to_urdf(model: &Model) -> Robot {
    let mut links: Vec<urdf_rs::Link> = Vec::new();
    let mut joints: Vec<urdf_rs::Joint> = Vec::new();
    for (i, l) in model.links.iter().enumerate() {
        links.push(link_of(model, i));
        if let (Some(p), Some(d)) = (l.parent, l.dof) {
            let dof = &model.dofs[d];
            let mut j = joint(
                dof.name.clone(),
                JointType::Revolute,
                &l.placement,
                &model.links[p].name,
                &l.name,
            );
            j.axis = Axis {
                xyz: Vec3([l.axis.x, l.axis.y, l.axis.z]),
            };
            j.limit = JointLimit {
                lower: dof.lower,
                upper: dof.upper,
                effort: dof.tau_max,
                velocity: dof.velocity_max,
                ..JointLimit::default()
            };
            joints.push(j);
        }
    }
    for f in &model.frames {
        let is_body_frame =
            model.links[f.link].name == f.name && f.placement == Isometry3::identity();
        if is_body_frame {
            continue;
        }
        links.push(empty_link(&f.name));
        joints.push(joint(
            format!("{}_fixed", f.name),
            JointType::Fixed,
            &f.placement,
            &model.links[f.link].name,
            &f.name,
        ));
    }
    Robot {
        name: model.name.clone(),
        version: None,
        links,
        joints,
        materials: vec![],
    }
}

impl Model {
    /// URDF text of the model (see [`crate::urdf`]).
    pub fn to_urdf(&self) -> String {
        urdf_rs::write_to_string(&to_urdf(self)).expect("urdf-rs serialises a well-formed robot")
    }

    /// Reads a floating-base tree of revolute and fixed joints from URDF text.
    pub fn from_urdf(text: &str) -> Result<Model, UrdfError> {
        from_urdf(text)
    }
}

fn link_inertia(l: &urdf_rs::Link) -> Inertia {
    let i = &l.inertial;
    let r = iso(&i.origin).rotation.to_rotation_matrix();
    let t = &i.inertia;
    let local = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    Inertia {
        mass: i.mass.value,
        com: Vector3::new(i.origin.xyz[0], i.origin.xyz[1], i.origin.xyz[2]),
        inertia: r.matrix() * local * r.matrix().transpose(),
    }
}

/// The one root link of the tree (the link that is no joint's child).
fn single_root(robot: &Robot) -> Result<&urdf_rs::Link, UrdfError> {
    let is_child: std::collections::HashSet<&str> =
        robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&urdf_rs::Link> = robot
        .links
        .iter()
        .filter(|l| !is_child.contains(l.name.as_str()))
        .collect();
    if roots.len() != 1 {
        return Err(UrdfError::Unsupported(format!(
            "{} root links",
            roots.len()
        )));
    }
    Ok(roots[0])
}

/// A model of the root link alone (link 0 and its frame), named after the robot.
fn root_model(robot: &Robot, root: &urdf_rs::Link) -> Model {
    let mut model = Model {
        name: robot.name.clone(),
        morphology: None,
        links: vec![],
        dofs: vec![],
        joints: vec![],
        bodies: vec![],
        frames: vec![],
        gravity: Vector3::new(0.0, 0.0, -9.81),
        neutral: DVector::zeros(0),
        sole: None,
    };
    model.links.push(Link {
        name: root.name.clone(),
        parent: None,
        placement: Isometry3::identity(),
        axis: Vector3::z(),
        inertia: link_inertia(root),
        dof: None,
    });
    model.frames.push(Frame {
        name: root.name.clone(),
        link: 0,
        placement: Isometry3::identity(),
    });
    model
}

/// One entry of the depth-first stack: a joint, the model link of its parent, and the
/// placement of the parent URDF link in that model link.
type Pending<'a> = (&'a urdf_rs::Joint, usize, Isometry3<f64>);

/// The joints whose parent is the URDF link `name`, in reverse file order (so that
/// popping them from a stack visits them in file order).
fn child_joints<'a>(
    robot: &'a Robot,
    name: &str,
    mlink: usize,
    offset: Isometry3<f64>,
) -> Vec<Pending<'a>> {
    robot
        .joints
        .iter()
        .filter(|j| j.parent.link == name)
        .rev()
        .map(move |j| (j, mlink, offset))
        .collect::<Vec<_>>()
}

/// Merges the child of a fixed joint into model link `mlink`: its mass properties are
/// added to the link's, and it becomes a frame at `placement`.
fn merge_fixed(model: &mut Model, child: &urdf_rs::Link, mlink: usize, placement: Isometry3<f64>) {
    let inertia = link_inertia(child).transformed(&placement);
    model.links[mlink].inertia = model.links[mlink].inertia.combine(&inertia);
    model.frames.push(Frame {
        name: child.name.clone(),
        link: mlink,
        placement,
    });
}

/// Adds the child of a revolute or continuous joint as a new link with its DoF and body
/// frame; returns the new link.
fn add_revolute(
    model: &mut Model,
    j: &urdf_rs::Joint,
    child: &urdf_rs::Link,
    mlink: usize,
    placement: Isometry3<f64>,
) -> usize {
    let id = model.links.len();
    let d = model.dofs.len();
    let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
    let (lower, upper) = if j.joint_type == JointType::Continuous {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (j.limit.lower, j.limit.upper)
    };
    model.links.push(Link {
        name: child.name.clone(),
        parent: Some(mlink),
        placement,
        axis: a.normalize(),
        inertia: link_inertia(child),
        dof: Some(d),
    });
    model.dofs.push(Dof {
        name: j.name.clone(),
        link: id,
        joint: d,
        idx_q: 7 + d,
        idx_v: 6 + d,
        lower,
        upper,
        velocity_max: j.limit.velocity,
        tau_max: j.limit.effort,
        region: None,
    });
    model.frames.push(Frame {
        name: child.name.clone(),
        link: id,
        placement: Isometry3::identity(),
    });
    id
}

/// Walks the tree below the root depth-first, pre-order, children in file order (as
/// Pinocchio's parser), adding a link per revolute joint and merging fixed ones.
fn add_tree(model: &mut Model, robot: &Robot, root: &urdf_rs::Link) -> Result<(), UrdfError> {
    let link_by_name: HashMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let mut stack = child_joints(robot, &root.name, 0, Isometry3::identity());
    while let Some((j, mlink, offset)) = stack.pop() {
        let child = *link_by_name.get(j.child.link.as_str()).ok_or_else(|| {
            UrdfError::Unsupported(format!(
                "joint {} names unknown link {}",
                j.name, j.child.link
            ))
        })?;
        let placement = offset * iso(&j.origin);
        match j.joint_type {
            JointType::Fixed => {
                merge_fixed(model, child, mlink, placement);
                stack.extend(child_joints(robot, &child.name, mlink, placement));
            }
            JointType::Revolute | JointType::Continuous => {
                let id = add_revolute(model, j, child, mlink, placement);
                stack.extend(child_joints(robot, &child.name, id, Isometry3::identity()));
            }
            _ => {
                return Err(UrdfError::Unsupported(format!(
                    "joint {} of type {:?}",
                    j.name, j.joint_type
                )));
            }
        }
    }
    Ok(())
}

/// Reads a floating-base tree of revolute and fixed joints from URDF text.
pub fn from_urdf(text: &str) -> Result<Model, UrdfError> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse(e.to_string()))?;
    let root = single_root(&robot)?;
    let mut model = root_model(&robot, root);
    add_tree(&mut model, &robot, root)?;
    // Depth-first order from a stack is already parents-before-children.
    for (i, l) in model.links.iter().enumerate() {
        if l.inertia.mass > 0.0 {
            model.bodies.push(Body {
                name: l.name.clone(),
                segment: None,
                side: Side::Midline,
                link: i,
                length: 0.0,
                collision: vec![],
            });
        }
    }
    let mut q = DVector::zeros(model.nq());
    q[6] = 1.0;
    model.neutral = q;
    model.check().map_err(UrdfError::Unsupported)?;
    Ok(model)
}
