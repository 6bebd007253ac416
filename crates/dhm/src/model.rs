//! The immutable kinematic-tree [`Model`]: links (one per DoF, plus the free-floating
//! root), anatomical joints and bodies, frames, limits. Algorithms take a `&Model` and a
//! preallocated [`crate::Data`].

use nalgebra::{DVector, Isometry3, Matrix3, Vector3};

use crate::morphology::Morphology;
use crate::skeleton::{Region, Segment};

/// Index of a link in [`Model::links`].
pub type LinkId = usize;
/// Index of a frame in [`Model::frames`].
pub type FrameId = usize;

/// Mass properties of a rigid body in its link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass in the link frame [m].
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, link-frame axes [kg·m²].
    pub inertia: Matrix3<f64>,
}

impl Inertia {
    /// A massless body (intermediate links of multi-DoF joints).
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same inertia expressed in another frame: `by` maps this inertia's frame into
    /// the new one (centre of mass moved, rotational inertia rotated).
    pub fn transformed(&self, by: &Isometry3<f64>) -> Inertia {
        let r = by.rotation.to_rotation_matrix();
        Inertia {
            mass: self.mass,
            com: by.transform_point(&nalgebra::Point3::from(self.com)).coords,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// Sum of two inertias expressed in the same frame (parallel-axis theorem).
    pub fn combine(&self, other: &Inertia) -> Inertia {
        let m = self.mass + other.mass;
        if m <= 0.0 {
            return Inertia::zero();
        }
        let c = (self.com * self.mass + other.com * other.mass) / m;
        let shift = |i: &Inertia| {
            let d = i.com - c;
            i.inertia + i.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
        };
        Inertia {
            mass: m,
            com: c,
            inertia: shift(self) + shift(other),
        }
    }
}

/// Which side of the body a segment or joint is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// On the sagittal plane.
    Midline,
    /// Left (+y).
    Left,
    /// Right (−y).
    Right,
}

impl Side {
    /// Name prefix: `""`, `"left_"`, `"right_"`.
    pub fn prefix(self) -> &'static str {
        match self {
            Side::Midline => "",
            Side::Left => "left_",
            Side::Right => "right_",
        }
    }
}

/// One node of the kinematic tree. Link 0 is the free-floating root (6 DoF); every other
/// link is one revolute DoF about [`Link::axis`].
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Name (the URDF link name).
    pub name: String,
    /// Parent link (`None` for the root). Parents come before children.
    pub parent: Option<LinkId>,
    /// Joint frame in the parent link frame at zero joint angle.
    pub placement: Isometry3<f64>,
    /// Revolute axis in the joint frame (unit). Unused for the root.
    pub axis: Vector3<f64>,
    /// Mass properties carried by this link (zero on intermediate links).
    pub inertia: Inertia,
    /// The actuated DoF of this link (`None` for the root).
    pub dof: Option<usize>,
}

/// One actuated revolute degree of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct Dof {
    /// Name, e.g. `right_shoulder_flexion` (the URDF joint name).
    pub name: String,
    /// The link it moves.
    pub link: LinkId,
    /// The anatomical joint it belongs to (index in [`Model::joints`]).
    pub joint: usize,
    /// Index in q (7 + k).
    pub idx_q: usize,
    /// Index in ν (6 + k).
    pub idx_v: usize,
    /// Lower position limit [rad].
    pub lower: f64,
    /// Upper position limit [rad].
    pub upper: f64,
    /// Velocity bound [rad/s].
    pub velocity_max: f64,
    /// Torque capacity τ_max [N·m] (symmetric bound).
    pub tau_max: f64,
    /// Body region (postural groups, strength scaling); `None` for models read from URDF.
    pub region: Option<Region>,
}

/// An anatomical joint: a chain of DoFs between two bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name, e.g. `left_hip`.
    pub name: String,
    /// Parent body index.
    pub parent_body: usize,
    /// Child body index.
    pub child_body: usize,
    /// DoF indices, proximal first.
    pub dofs: Vec<usize>,
}

/// Geometry of a collision shape, in the shape's own placement frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Capsule along the local z axis: segment of half-length `half_length` plus radius.
    Capsule {
        /// Radius [m].
        radius: f64,
        /// Half-length of the inner segment [m].
        half_length: f64,
    },
    /// Box with half extents along local x, y, z [m].
    Box {
        /// Half extents [m].
        half_extents: Vector3<f64>,
    },
    /// Sphere.
    Sphere {
        /// Radius [m].
        radius: f64,
    },
}

/// A collision shape attached to a body.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// Geometry.
    pub shape: Shape,
    /// Placement of the shape in the body's link frame.
    pub placement: Isometry3<f64>,
}

/// A rigid body of the human (one of the 21 segments).
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name, e.g. `left_thigh` (the URDF link name of its link).
    pub name: String,
    /// Anatomical segment, when the model is a human.
    pub segment: Option<Segment>,
    /// Side.
    pub side: Side,
    /// The link carrying this body.
    pub link: LinkId,
    /// Segment length, proximal to distal joint (or end point) [m].
    pub length: f64,
    /// Collision shapes (BMI-sized).
    pub collision: Vec<CollisionShape>,
}

/// A named frame rigidly attached to a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Name, e.g. `right_hand`.
    pub name: String,
    /// The link it is attached to.
    pub link: LinkId,
    /// Placement in the link frame.
    pub placement: Isometry3<f64>,
}

/// Rectangular foot sole used for contacts (in each `*_sole` frame, centred, z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoleGeometry {
    /// Heel to metatarsal heads [m] (along the sole frame's x).
    pub length: f64,
    /// Medio-lateral width [m] (along y).
    pub width: f64,
}

/// Immutable description of a floating-base tree of revolute joints.
///
/// Configuration q ∈ ℝ^{nq}, nq = 7 + n: pelvis position in the world [m], pelvis
/// orientation as a unit quaternion (x, y, z, w), then the n joint angles [rad].
/// Velocity ν ∈ ℝ^{nv}, nv = 6 + n: pelvis linear then angular velocity, both expressed
/// in the pelvis frame (Pinocchio's free-flyer convention), then the joint rates.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Model name.
    pub name: String,
    /// Morphology the model was scaled to (`None` for models read from URDF).
    pub morphology: Option<Morphology>,
    /// Links, root first, parents before children.
    pub links: Vec<Link>,
    /// Actuated DoFs, in q/ν order.
    pub dofs: Vec<Dof>,
    /// Anatomical joints.
    pub joints: Vec<Joint>,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Named frames.
    pub frames: Vec<Frame>,
    /// Gravity in the world frame [m/s²].
    pub gravity: Vector3<f64>,
    /// The standing N-pose (soles flat on the ground plane z = 0).
    pub neutral: DVector<f64>,
    /// Foot-sole contact rectangle, when the model has feet.
    pub sole: Option<SoleGeometry>,
}

impl Model {
    /// Configuration size nq = 7 + number of actuated DoFs.
    pub fn nq(&self) -> usize {
        7 + self.dofs.len()
    }

    /// Velocity size nv = 6 + number of actuated DoFs.
    pub fn nv(&self) -> usize {
        6 + self.dofs.len()
    }

    /// Number of actuated DoFs (nv − 6).
    pub fn n_actuated(&self) -> usize {
        self.dofs.len()
    }

    /// Total mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.links.iter().map(|l| l.inertia.mass).sum()
    }

    /// Frame index by name.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// Body index by name.
    pub fn body_id(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// DoF index by name.
    pub fn dof_id(&self, name: &str) -> Option<usize> {
        self.dofs.iter().position(|d| d.name == name)
    }

    /// Names of the actuated DoFs, in ν order (after the 6 root DoFs).
    pub fn dof_names(&self) -> Vec<&str> {
        self.dofs.iter().map(|d| d.name.as_str()).collect()
    }

    /// τ_max of every actuated DoF [N·m].
    pub fn tau_max(&self) -> DVector<f64> {
        DVector::from_iterator(self.dofs.len(), self.dofs.iter().map(|d| d.tau_max))
    }

    /// Adds a frame on a body (e.g. the tool tip after the grasp) and returns its id.
    /// Replaces an existing frame of the same name.
    pub fn add_frame(&mut self, name: &str, body: usize, placement: Isometry3<f64>) -> FrameId {
        let link = self.bodies[body].link;
        let frame = Frame {
            name: name.to_string(),
            link,
            placement,
        };
        match self.frame_id(name) {
            Some(id) => {
                self.frames[id] = frame;
                id
            }
            None => {
                self.frames.push(frame);
                self.frames.len() - 1
            }
        }
    }

    /// Adds a rigid payload (a held tool) to a body's mass properties.
    pub fn add_payload(&mut self, body: usize, payload: &Inertia) {
        let link = self.bodies[body].link;
        self.links[link].inertia = self.links[link].inertia.combine(payload);
    }

    /// Checks that the tree is well formed: parents before children, unit axes, one DoF
    /// per non-root link, finite values, consistent indices.
    pub fn check(&self) -> Result<(), String> {
        if self.links.is_empty() || self.links[0].parent.is_some() {
            return Err("link 0 must be the root".into());
        }
        for (i, l) in self.links.iter().enumerate().skip(1) {
            match l.parent {
                Some(p) if p < i => {}
                _ => return Err(format!("link {} ({}) has no earlier parent", i, l.name)),
            }
            if (l.axis.norm() - 1.0).abs() > 1e-12 {
                return Err(format!("link {} axis is not unit", l.name));
            }
            let Some(d) = l.dof else {
                return Err(format!("link {} has no DoF", l.name));
            };
            if self.dofs[d].link != i || self.dofs[d].idx_v != 6 + d || self.dofs[d].idx_q != 7 + d
            {
                return Err(format!(
                    "DoF {} indices are inconsistent",
                    self.dofs[d].name
                ));
            }
        }
        if self.links.len() != self.dofs.len() + 1 {
            return Err("one link per DoF plus the root expected".into());
        }
        if self.neutral.len() != self.nq() || self.neutral.iter().any(|x| !x.is_finite()) {
            return Err("neutral configuration has the wrong size or is not finite".into());
        }
        Ok(())
    }
}
