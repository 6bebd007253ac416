//! [`WorldBuilder`]: the human from a `dhm::Model` as a free-floating Rapier multibody, the
//! ground plane and the workstation objects.

use dhm::{CollisionShape, Data, Inertia, Model, Segment, Shape, Side, forward_kinematics};
use nalgebra::{
    DVector, Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};
use rapier3d_f64::dynamics::{
    GenericJoint, GenericJointBuilder, IntegrationParameters, JointAxesMask, MassProperties,
    RigidBodyBuilder, SpringCoefficients,
};
use rapier3d_f64::geometry::{
    ColliderBuilder, ColliderHandle, Group, InteractionGroups, InteractionTestMode,
};
use rapier3d_f64::prelude::{MultibodyIndex, PhysicsWorld};

use crate::physics::error::PhysicsError;
use crate::physics::human::{LinkKind, PhysicsHuman, RapierLink, ToolBody, WorldObject};
use crate::physics::mapping::{convert, orthogonal_axes};
use crate::physics::settings::{JointModel, PhysicsSettings};

/// Collision group of the human's segments.
pub const HUMAN_GROUP: Group = Group::GROUP_1;
/// Collision group of the ground.
pub const GROUND_GROUP: Group = Group::GROUP_2;
/// Collision group of the workstation objects that also stop the held tool (the belt).
pub const STATIC_GROUP: Group = Group::GROUP_3;
/// Collision group of the tool.
pub const TOOL_GROUP: Group = Group::GROUP_4;
/// Collision group of the workstation objects the held tool passes through: the panel,
/// whose holes receive the tool's tip, and the tool holder it is lifted out of.
pub const PANEL_GROUP: Group = Group::GROUP_5;
/// What the held tool collides with: the ground and the [`STATIC_GROUP`] objects.
pub(crate) const HELD_TOOL_FILTER: Group = GROUND_GROUP.union(STATIC_GROUP);

pub(crate) fn groups(member: Group, filter: Group) -> InteractionGroups {
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

/// A rigid tool lying in the world until the grasp (then see [`PhysicsHuman::attach_tool`]).
#[derive(Debug, Clone)]
pub struct ToolSpec {
    /// Name.
    pub name: String,
    /// World pose of the tool frame at the start.
    pub pose: Isometry3<f64>,
    /// Mass properties in the tool frame.
    pub inertia: Inertia,
    /// Collision shapes in the tool frame.
    pub shapes: Vec<CollisionShape>,
}

/// What a fixed box of the workstation does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BoxKind {
    /// Collides with the human and the tool, held or not.
    Solid,
    /// Collides with the human and the loose tool; the held tool passes through it.
    Panel,
    /// Collides with the tool only.
    ToolSupport,
    /// Detects, exerts no force.
    Sensor,
}

struct StaticBox {
    name: String,
    pose: Isometry3<f64>,
    half_extents: Vector3<f64>,
    kind: BoxKind,
}

/// Builds a [`PhysicsHuman`]: the human of a dhm model, the ground plane z = 0 and the
/// workstation (static boxes, sensors, one tool).
///
/// ```no_run
/// # use wsm_core::physics::{WorldBuilder, PhysicsSettings};
/// # let model = dhm::build_human(&dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap()).unwrap();
/// let mut world = WorldBuilder::new(&model, PhysicsSettings::default())
///     .static_box("conveyor", nalgebra::Isometry3::translation(0.7, 0.0, 0.375),
///                 nalgebra::Vector3::new(0.5, 1.0, 0.375))
///     .build()
///     .unwrap();
/// world.step().unwrap();
/// ```
pub struct WorldBuilder<'a> {
    model: &'a Model,
    settings: PhysicsSettings,
    q0: DVector<f64>,
    v0: DVector<f64>,
    statics: Vec<StaticBox>,
    tool: Option<ToolSpec>,
    locked: Vec<usize>,
}

impl<'a> WorldBuilder<'a> {
    /// Starts a world for `model` in its N-pose (`model.neutral`) at rest.
    pub fn new(model: &'a Model, settings: PhysicsSettings) -> Self {
        WorldBuilder {
            model,
            settings,
            q0: model.neutral.clone(),
            v0: DVector::zeros(model.nv()),
            statics: Vec::new(),
            tool: None,
            locked: Vec::new(),
        }
    }

    /// Initial state (q, ν) in dhm conventions.
    pub fn state(mut self, q: &DVector<f64>, v: &DVector<f64>) -> Self {
        self.q0 = q.clone();
        self.v0 = v.clone();
        self
    }

    /// A fixed, solid box (conveyor belt): contacts with the human and the tool, held or not.
    /// `pose` is the box centre and orientation; `half_extents` along its axes.
    pub fn static_box(self, name: &str, pose: Isometry3<f64>, half_extents: Vector3<f64>) -> Self {
        self.with_box(name, pose, half_extents, BoxKind::Solid)
    }

    /// A fixed panel: solid for the human and for the tool lying loose, but the held tool
    /// passes through it (its tip enters the panel's holes; a solid face would push the tip
    /// back by the tool's radius).
    pub fn panel_box(self, name: &str, pose: Isometry3<f64>, half_extents: Vector3<f64>) -> Self {
        self.with_box(name, pose, half_extents, BoxKind::Panel)
    }

    /// A fixed box that supports the tool only: the human passes through it (a tool
    /// holder is a hook or a cradle the hand closes around, not a shelf the hand rests on).
    pub fn tool_support_box(
        self,
        name: &str,
        pose: Isometry3<f64>,
        half_extents: Vector3<f64>,
    ) -> Self {
        self.with_box(name, pose, half_extents, BoxKind::ToolSupport)
    }

    /// A fixed sensor box: detects the bodies inside it, exerts no force.
    pub fn sensor_box(self, name: &str, pose: Isometry3<f64>, half_extents: Vector3<f64>) -> Self {
        self.with_box(name, pose, half_extents, BoxKind::Sensor)
    }

    fn with_box(
        mut self,
        name: &str,
        pose: Isometry3<f64>,
        half_extents: Vector3<f64>,
        kind: BoxKind,
    ) -> Self {
        self.statics.push(StaticBox {
            name: name.into(),
            pose,
            half_extents,
            kind,
        });
        self
    }

    /// The dynamic tool (one per world). It collides with the ground and the workstation,
    /// not with the human.
    pub fn tool(mut self, tool: ToolSpec) -> Self {
        self.tool = Some(tool);
        self
    }

    /// Actuated DoFs (dhm indices) locked for the whole simulation at their initial angle:
    /// they transmit every load rigidly and ignore their torques. Each one's link is welded
    /// to its parent's body: no Rapier link, the same dynamics, fewer links to assemble (a
    /// DoF locked after the build, [`PhysicsHuman::lock_dofs`], becomes a kinematic joint
    /// instead). Only DoFs simulated as their own revolute joint can be locked (the toes,
    /// elbows, knees…).
    pub fn lock(mut self, dofs: &[usize]) -> Self {
        self.locked = dofs.to_vec();
        self
    }

    /// Builds the world, sets the initial state and runs one zero-dt step (Rapier applies
    /// additional mass properties at the first pipeline step).
    pub fn build(self) -> Result<PhysicsHuman, PhysicsError> {
        self.check()?;
        let (model, s) = (self.model, &self.settings);
        let mut world = PhysicsWorld::new();
        world.gravity = convert::vec(&model.gravity);
        world.integration_parameters = integration_parameters(s);
        let ground = world.colliders.insert(
            ColliderBuilder::halfspace(Unit::new_unchecked(rapier3d_f64::math::Vector::Z))
                .friction(s.friction)
                .collision_groups(groups(GROUND_GROUP, HUMAN_GROUP | TOOL_GROUP)),
        );
        let objects = self
            .statics
            .iter()
            .map(|b| add_static(&mut world, b, s.friction))
            .collect();
        let Links {
            mut links,
            link_of_dhm,
            offset,
            welded,
        } = add_links(&mut world, model, &self.q0, &self.locked, s)?;
        let (body_link, human_colliders) =
            add_human_colliders(&mut world, model, &links, &link_of_dhm, &offset, s.friction)?;
        let feet = [Side::Left, Side::Right].map(|side| feet_bodies(model, side));
        let tool = self
            .tool
            .as_ref()
            .map(|t| add_tool(&mut world, t, s.friction));
        let mb = multibody_ids(&mut world, &mut links)?;
        let mut human = PhysicsHuman {
            world,
            settings: self.settings.clone(),
            mb,
            links,
            link_of_dhm,
            link_offset: offset,
            body_link,
            body_links: model.bodies.iter().map(|b| b.link).collect(),
            human_colliders,
            feet,
            body_names: model.bodies.iter().map(|b| b.name.clone()).collect(),
            dof_names: model.dofs.iter().map(|d| d.name.clone()).collect(),
            locked: Vec::new(),
            welded,
            ground,
            objects,
            tool,
            n_dofs: model.n_actuated(),
            tau: DVector::zeros(model.n_actuated()),
            time: 0.0,
            poisoned: false,
        };
        human.zero_damping();
        human.set_state(&self.q0, &self.v0)?;
        // Additional mass properties take effect at the first pipeline step: a zero-dt step.
        human.world.integration_parameters.dt = 0.0;
        human.world.step();
        human.world.integration_parameters.dt = human.settings.dt;
        human.zero_damping();
        human.lock_dofs(&self.locked)?;
        Ok(human)
    }

    /// The settings, the model and the initial state are usable.
    fn check(&self) -> Result<(), PhysicsError> {
        self.settings
            .validate()
            .map_err(PhysicsError::InvalidSettings)?;
        let model = self.model;
        model.check().map_err(PhysicsError::InvalidModel)?;
        if model.links[0].inertia.com.norm() > 1e-12 {
            return Err(PhysicsError::InvalidModel(
                "the root (pelvis) frame must sit at its centre of mass".into(),
            ));
        }
        if self.q0.len() != model.nq() || self.v0.len() != model.nv() {
            return Err(PhysicsError::InvalidInput(
                "initial state has the wrong size".into(),
            ));
        }
        Ok(())
    }
}

/// Adds one static box of the workstation (solid, tool support or sensor).
fn add_static(world: &mut PhysicsWorld, b: &StaticBox, friction: f64) -> WorldObject {
    let e = b.half_extents;
    let sensor = b.kind == BoxKind::Sensor;
    let filter = if b.kind == BoxKind::ToolSupport {
        TOOL_GROUP
    } else {
        HUMAN_GROUP | TOOL_GROUP
    };
    let member = if b.kind == BoxKind::Solid {
        STATIC_GROUP
    } else {
        PANEL_GROUP
    };
    let collider = world.colliders.insert(
        ColliderBuilder::cuboid(e.x, e.y, e.z)
            .position(convert::pose(&b.pose))
            .sensor(sensor)
            .friction(friction)
            .collision_groups(groups(member, filter)),
    );
    WorldObject {
        name: b.name.clone(),
        collider,
        sensor,
    }
}

/// Kind of the Rapier link carrying dhm link `l`, or `None` for an intermediate link of a
/// spherical joint (merged into the joint's last link).
fn link_kind(model: &Model, spherical: &[Option<[usize; 3]>], l: usize) -> Option<LinkKind> {
    if l == 0 {
        return Some(LinkKind::Root);
    }
    let mlink = &model.links[l];
    let dof = mlink.dof.expect("non-root links have a DoF");
    let joint = model.dofs[dof].joint;
    match spherical.get(joint).copied().flatten() {
        Some(dofs) if dofs[2] == dof => Some(LinkKind::Spherical {
            dofs,
            axes: dofs.map(|d| model.links[model.dofs[d].link].axis),
        }),
        Some(_) => None,
        None => Some(LinkKind::Revolute {
            dof,
            axis: mlink.axis,
        }),
    }
}

/// The multibody joint of a link of `kind` placed at `placement` in its parent.
fn joint_of(kind: &LinkKind, placement: &Isometry3<f64>) -> GenericJoint {
    match kind {
        LinkKind::Revolute { axis, .. } => {
            let ra = rotation_from_x(axis);
            GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(convert::pose(&(placement * ra)))
                .local_frame2(convert::pose(&Isometry3::from_parts(
                    Translation3::identity(),
                    ra,
                )))
        }
        _ => GenericJointBuilder::new(JointAxesMask::LOCKED_SPHERICAL_AXES)
            .local_frame1(convert::pose(placement)),
    }
    .contacts_enabled(false)
    .build()
}

/// The Rapier links of a model: each link's Rapier body and its frame's pose in that body.
pub(crate) struct Links {
    /// The Rapier links, parents first.
    pub links: Vec<RapierLink>,
    /// dhm link → Rapier link (`None` for the intermediate links of a spherical joint;
    /// a welded link's is its parent's).
    pub link_of_dhm: Vec<Option<usize>>,
    /// dhm link → pose of its frame in its Rapier body's frame (identity unless welded).
    pub offset: Vec<Isometry3<f64>>,
    /// Welded DoFs and their angle.
    pub welded: Vec<(usize, f64)>,
}

/// Which dhm links become Rapier links (see [`plan_links`]).
struct LinkPlan {
    /// Per dhm link: its joint kind if it is a Rapier link of its own, else `None`.
    kinds: Vec<Option<LinkKind>>,
    /// Per dhm link: its Rapier link (by index).
    host: Vec<Option<usize>>,
    /// Per dhm link: the pose of its frame in its Rapier body's frame.
    offset: Vec<Isometry3<f64>>,
    /// Per Rapier link: the inertia it carries (its own link's and its welded links').
    mass: Vec<Inertia>,
    /// Welded DoFs and their angle in `q0`.
    welded_angles: Vec<(usize, f64)>,
}

/// The first pass of [`add_links`]: each dhm link's Rapier link, its offset in that body,
/// and the mass each Rapier body carries; `link_pose(l)` is link l's pose at `q0`.
///
/// # Errors
/// [`PhysicsError::InvalidModel`] if a DoF of `welded` is not a revolute joint of its own.
fn plan_links(
    model: &Model,
    q0: &DVector<f64>,
    welded: &[usize],
    s: &PhysicsSettings,
    link_pose: &dyn Fn(usize) -> Isometry3<f64>,
) -> Result<LinkPlan, PhysicsError> {
    let spherical = spherical_joints(model, s);
    let n = model.links.len();
    let mut kinds: Vec<Option<LinkKind>> = Vec::with_capacity(n);
    let mut host: Vec<Option<usize>> = vec![None; n];
    let mut offset = vec![Isometry3::identity(); n];
    let mut mass: Vec<Inertia> = Vec::new();
    let mut n_links = 0;
    let mut welded_angles = Vec::new();
    for (l, mlink) in model.links.iter().enumerate() {
        let kind = link_kind(model, &spherical, l);
        let weld = match kind {
            Some(LinkKind::Revolute { dof, .. }) if welded.contains(&dof) => Some(dof),
            _ => None,
        };
        if let Some(dof) = weld {
            let p = mlink.parent.expect("a DoF's link has a parent");
            let r = host[p].expect("parents come first");
            offset[l] = offset[p] * link_pose(p).inv_mul(&link_pose(l));
            mass[r] = mass[r].combine(&mlink.inertia.transformed(&offset[l]));
            host[l] = Some(r);
            welded_angles.push((dof, q0[7 + dof]));
            kinds.push(None);
        } else if kind.is_some() {
            host[l] = Some(n_links);
            mass.push(mlink.inertia);
            n_links += 1;
            kinds.push(kind);
        } else {
            kinds.push(None);
        }
    }
    if let Some(&d) = welded
        .iter()
        .find(|d| !welded_angles.iter().any(|(w, _)| w == *d))
    {
        return Err(PhysicsError::InvalidModel(format!(
            "DoF {d} is not a revolute joint of its own and cannot be locked"
        )));
    }
    Ok(LinkPlan {
        kinds,
        host,
        offset,
        mass,
        welded_angles,
    })
}

/// One Rapier body per dhm link (spherical joints merged, `welded` DoFs' links merged
/// into their parent's body at their angle in `q0`), posed at configuration `q0` and
/// jointed to its parent.
fn add_links(
    world: &mut PhysicsWorld,
    model: &Model,
    q0: &DVector<f64>,
    welded: &[usize],
    s: &PhysicsSettings,
) -> Result<Links, PhysicsError> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q0);
    let link_pose = |l: usize| {
        Isometry3::from_parts(
            Translation3::from(data.pos[l]),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(data.rot[l])),
        )
    };
    let LinkPlan {
        kinds,
        host,
        offset,
        mass,
        welded_angles,
    } = plan_links(model, q0, welded, s, &link_pose)?;
    let n_links = mass.len();
    // Second pass: the bodies and joints.
    let mut links: Vec<RapierLink> = Vec::with_capacity(n_links);
    for (l, kind) in kinds.into_iter().enumerate() {
        let Some(kind) = kind else { continue };
        // The joint's first dhm link (placement, parent) and the body's own link.
        let first = match kind {
            LinkKind::Spherical { dofs, .. } => model.dofs[dofs[0]].link,
            _ => l,
        };
        let dhm_parent = model.links[first].parent;
        let placement = match dhm_parent {
            Some(p) => offset[p] * model.links[first].placement,
            None => model.links[first].placement,
        };
        let parent = dhm_parent.map(|p| host[p].expect("parents come first"));
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(convert::pose(&link_pose(l)))
                .additional_mass_properties(mass_properties(&mass[links.len()]))
                .can_sleep(false),
        );
        if let Some(p) = parent {
            world
                .multibody_joints
                .insert(links[p].body, body, joint_of(&kind, &placement), true)
                .ok_or_else(|| PhysicsError::InvalidModel(format!("cannot joint link {l}")))?;
        }
        links.push(RapierLink {
            body,
            dhm_link: l,
            parent,
            kind,
            joint_rotation: placement.rotation,
            mb_link: 0,
            assembly: 0,
        });
    }
    Ok(Links {
        links,
        link_of_dhm: host,
        offset,
        welded: welded_angles,
    })
}

/// The colliders of every body of the model, on its Rapier link (placed through the
/// link's offset in that body); returns each body's
/// Rapier link and the (collider, body) pairs.
#[allow(clippy::type_complexity)]
fn add_human_colliders(
    world: &mut PhysicsWorld,
    model: &Model,
    links: &[RapierLink],
    link_of_dhm: &[Option<usize>],
    offset: &[Isometry3<f64>],
    friction: f64,
) -> Result<(Vec<usize>, Vec<(ColliderHandle, usize)>), PhysicsError> {
    let mut human_colliders = Vec::new();
    let mut body_link = Vec::new();
    for (bi, b) in model.bodies.iter().enumerate() {
        let r = link_of_dhm[b.link]
            .ok_or_else(|| PhysicsError::InvalidModel(format!("body {} has no link", b.name)))?;
        body_link.push(r);
        for cs in &b.collision {
            let builder = collider_builder(cs)
                .position(convert::pose(&(offset[b.link] * cs.placement)))
                .density(0.0)
                .friction(friction)
                .collision_groups(groups(
                    HUMAN_GROUP,
                    GROUND_GROUP | STATIC_GROUP | PANEL_GROUP,
                ));
            let h = world
                .colliders
                .insert_with_parent(builder, links[r].body, &mut world.bodies);
            human_colliders.push((h, bi));
        }
    }
    Ok((body_link, human_colliders))
}

/// The bodies of one foot (the foot and toes segments of `side`), in body order.
fn feet_bodies(model: &Model, side: Side) -> Vec<usize> {
    model
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.side == side && matches!(b.segment, Some(Segment::Foot | Segment::Toes)))
        .map(|(i, _)| i)
        .collect()
}

/// The free tool body and its colliders.
fn add_tool(world: &mut PhysicsWorld, t: &ToolSpec, friction: f64) -> ToolBody {
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(convert::pose(&t.pose))
            .additional_mass_properties(mass_properties(&t.inertia))
            .can_sleep(false),
    );
    let colliders = t
        .shapes
        .iter()
        .map(|cs| {
            let b = collider_builder(cs)
                .density(0.0)
                .friction(friction)
                .collision_groups(groups(
                    TOOL_GROUP,
                    GROUND_GROUP | STATIC_GROUP | PANEL_GROUP,
                ));
            world
                .colliders
                .insert_with_parent(b, body, &mut world.bodies)
        })
        .collect();
    ToolBody {
        name: t.name.clone(),
        body,
        colliders,
        attached_to: None,
    }
}

/// The human multibody's handle, with self-contacts off, and each link's multibody link
/// and assembly ids filled in.
fn multibody_ids(
    world: &mut PhysicsWorld,
    links: &mut [RapierLink],
) -> Result<MultibodyIndex, PhysicsError> {
    let mb = world
        .multibody_joints
        .rigid_body_link(links[0].body)
        .ok_or_else(|| PhysicsError::InvalidModel("the model has no joint".into()))?
        .multibody;
    world
        .multibody_joints
        .get_multibody_mut(mb)
        .expect("the human multibody exists")
        .set_self_contacts_enabled(false);
    for link in links.iter_mut() {
        link.mb_link = world
            .multibody_joints
            .rigid_body_link(link.body)
            .expect("every link is in the multibody")
            .id;
    }
    let m = world
        .multibody_joints
        .get_multibody(mb)
        .expect("the human multibody exists");
    for link in links.iter_mut() {
        link.assembly = m.link(link.mb_link).expect("link exists").assembly_id();
    }
    Ok(mb)
}

/// Rapier integration parameters from the settings.
pub(crate) fn integration_parameters(s: &PhysicsSettings) -> IntegrationParameters {
    let soft = SpringCoefficients::new(s.contact_frequency, s.contact_damping_ratio);
    IntegrationParameters {
        dt: s.dt,
        num_solver_iterations: s.solver_iterations,
        num_internal_pgs_iterations: s.pgs_iterations,
        num_internal_stabilization_iterations: s.stabilization_iterations,
        contact_softness: soft,
        static_contact_softness: soft,
        normalized_prediction_distance: s.prediction_distance,
        max_ccd_substeps: s.max_ccd_substeps,
        ..IntegrationParameters::default()
    }
}

/// For each anatomical joint, its three DoFs when it becomes a spherical joint.
fn spherical_joints(model: &Model, s: &PhysicsSettings) -> Vec<Option<[usize; 3]>> {
    model
        .joints
        .iter()
        .map(|j| {
            if s.joint_model != JointModel::Hybrid || j.dofs.len() != 3 {
                return None;
            }
            let dofs = [j.dofs[0], j.dofs[1], j.dofs[2]];
            let links = dofs.map(|d| model.dofs[d].link);
            let chained = model.links[links[1]].parent == Some(links[0])
                && model.links[links[2]].parent == Some(links[1])
                && [links[1], links[2]].iter().all(|&l| {
                    let p = &model.links[l].placement;
                    p.translation.vector.norm() == 0.0 && p.rotation.angle() == 0.0
                });
            let axes = links.map(|l| model.links[l].axis);
            let middle = &model.dofs[dofs[1]];
            let limit = s.spherical_max_middle_deg.to_radians();
            let regular = middle.lower.abs() <= limit && middle.upper.abs() <= limit;
            // No other link may hang on the intermediate links.
            let private = model.links.iter().enumerate().all(|(i, l)| {
                (l.parent != Some(links[0]) || i == links[1])
                    && (l.parent != Some(links[1]) || i == links[2])
            });
            (chained && orthogonal_axes(&axes) && regular && private).then_some(dofs)
        })
        .collect()
}

/// Rotation taking the x axis to `axis` (Rapier revolutes turn about the joint frame's x).
fn rotation_from_x(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// Rapier mass properties of a dhm inertia (zero mass stays zero: dhm's massless links).
pub(crate) fn mass_properties(i: &Inertia) -> MassProperties {
    let m: Matrix3<f64> = i.inertia;
    let mat = rapier3d_f64::math::Matrix::from_cols_array(&[
        m[(0, 0)],
        m[(1, 0)],
        m[(2, 0)],
        m[(0, 1)],
        m[(1, 1)],
        m[(2, 1)],
        m[(0, 2)],
        m[(1, 2)],
        m[(2, 2)],
    ]);
    MassProperties::with_inertia_matrix(convert::vec(&i.com), i.mass, mat)
}

/// A collider builder for a dhm collision shape, placed in its body frame.
pub(crate) fn collider_builder(cs: &CollisionShape) -> ColliderBuilder {
    let b = match cs.shape {
        Shape::Capsule {
            radius,
            half_length,
        } => ColliderBuilder::capsule_z(half_length, radius),
        Shape::Box { half_extents: e } => ColliderBuilder::cuboid(e.x, e.y, e.z),
        Shape::Sphere { radius } => ColliderBuilder::ball(radius),
    };
    b.position(convert::pose(&cs.placement))
}
