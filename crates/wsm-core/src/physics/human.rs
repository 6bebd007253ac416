//! [`PhysicsHuman`]: the scaled human as a Rapier multibody in its world — state exchange
//! in dhm conventions, joint torques, guarded stepping.

use std::panic::{AssertUnwindSafe, catch_unwind};

use nalgebra::{DVector, Isometry3, Matrix3, Quaternion, UnitQuaternion, Vector3};
use rapier3d_f64::dynamics::{Multibody, RigidBodyHandle};
use rapier3d_f64::geometry::ColliderHandle;
use rapier3d_f64::prelude::{MultibodyIndex, PhysicsWorld};

use crate::physics::error::PhysicsError;
use crate::physics::mapping::{convert, euler_angles, euler_rate_matrix, euler_rotation};
use crate::physics::settings::PhysicsSettings;

/// How one Rapier link is jointed to its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LinkKind {
    /// The free-floating pelvis (6 DoF).
    Root,
    /// One dhm DoF.
    Revolute {
        /// dhm DoF index.
        dof: usize,
        /// Axis in the joint frame (= the dhm link's axis).
        axis: Vector3<f64>,
    },
    /// Three dhm DoFs (an Euler chain) as one spherical joint.
    Spherical {
        /// dhm DoF indices, proximal first.
        dofs: [usize; 3],
        /// Their axes in the joint frame.
        axes: [Vector3<f64>; 3],
    },
}

/// One Rapier multibody link.
#[derive(Debug, Clone)]
pub(crate) struct RapierLink {
    /// Its rigid body.
    pub body: RigidBodyHandle,
    /// The dhm link whose frame this body's frame is.
    pub dhm_link: usize,
    /// Parent in [`PhysicsHuman::links`].
    pub parent: Option<usize>,
    /// Joint to the parent.
    pub kind: LinkKind,
    /// Rotation of the joint frame in the parent body frame (dhm placement rotation).
    pub joint_rotation: UnitQuaternion<f64>,
    /// Multibody link id.
    pub mb_link: usize,
    /// Offset of its DoFs in the generalized velocity.
    pub assembly: usize,
}

/// A world object added by the builder (static box or sensor).
#[derive(Debug, Clone)]
pub(crate) struct WorldObject {
    pub name: String,
    pub collider: ColliderHandle,
    pub sensor: bool,
}

/// The held (or not yet held) tool.
#[derive(Debug, Clone)]
pub(crate) struct ToolBody {
    pub name: String,
    pub body: RigidBodyHandle,
    pub colliders: Vec<ColliderHandle>,
    pub attached_to: Option<usize>,
}

/// The human in the Rapier world: build it with [`crate::physics::WorldBuilder`].
///
/// q and ν follow dhm's conventions: q = (pelvis position, quaternion x y z w, joint
/// angles), ν = (pelvis linear and angular velocity in the pelvis frame, joint rates).
pub struct PhysicsHuman {
    pub(crate) world: PhysicsWorld,
    pub(crate) settings: PhysicsSettings,
    pub(crate) mb: MultibodyIndex,
    pub(crate) links: Vec<RapierLink>,
    /// dhm link → Rapier link (None for links merged into a spherical joint; a welded
    /// link's is its parent's).
    pub(crate) link_of_dhm: Vec<Option<usize>>,
    /// dhm link → pose of its frame in its Rapier body's frame (identity unless welded).
    pub(crate) link_offset: Vec<Isometry3<f64>>,
    /// dhm body → Rapier link.
    pub(crate) body_link: Vec<usize>,
    /// dhm body → its dhm link.
    pub(crate) body_links: Vec<usize>,
    /// Human colliders and their dhm body.
    pub(crate) human_colliders: Vec<(ColliderHandle, usize)>,
    /// dhm bodies of the left and right foot (foot, toes).
    pub(crate) feet: [Vec<usize>; 2],
    /// Body names (dhm order).
    pub(crate) body_names: Vec<String>,
    /// Actuated DoF names (dhm order), for messages.
    pub(crate) dof_names: Vec<String>,
    /// Multibody links locked by [`PhysicsHuman::lock_dofs`].
    pub(crate) locked: Vec<usize>,
    /// DoFs welded at build time ([`crate::physics::WorldBuilder::lock`]) and their angle.
    pub(crate) welded: Vec<(usize, f64)>,
    pub(crate) ground: ColliderHandle,
    pub(crate) objects: Vec<WorldObject>,
    pub(crate) tool: Option<ToolBody>,
    pub(crate) n_dofs: usize,
    pub(crate) tau: DVector<f64>,
    pub(crate) time: f64,
    pub(crate) poisoned: bool,
}

impl PhysicsHuman {
    /// The settings the world was built with.
    pub fn settings(&self) -> &PhysicsSettings {
        &self.settings
    }

    /// Simulated time since the build or the last [`PhysicsHuman::set_time`] [s]; the
    /// time that errors report.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the clock (the activity restarts it at 0 after the contact settle, so that
    /// errors report activity time).
    pub fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    /// Number of actuated DoFs (46 for the dhm human).
    pub fn n_actuated(&self) -> usize {
        self.n_dofs
    }

    /// Number of Rapier multibody links of the human (47 revolute, 31 hybrid, two fewer
    /// with the toes welded).
    pub fn n_links(&self) -> usize {
        self.links.len()
    }

    /// The dhm links that are Rapier bodies, in Rapier link order (all links for
    /// [`crate::physics::JointModel::Revolute`]; the hybrid model merges the intermediate
    /// links of its spherical joints).
    pub fn simulated_links(&self) -> Vec<usize> {
        self.links.iter().map(|l| l.dhm_link).collect()
    }

    /// Name of the tool, if the world has one.
    pub fn tool_name(&self) -> Option<&str> {
        self.tool.as_ref().map(|t| t.name.as_str())
    }

    /// Whether a previous step failed (every later step returns an error).
    pub fn is_poisoned(&self) -> bool {
        self.poisoned
    }

    /// The Rapier world, read-only (for inspection, rendering, extra queries).
    pub fn rapier(&self) -> &PhysicsWorld {
        &self.world
    }

    pub(crate) fn multibody(&self) -> &Multibody {
        self.world
            .multibody_joints
            .get_multibody(self.mb)
            .expect("the human multibody exists")
    }

    fn multibody_mut(&mut self) -> &mut Multibody {
        self.world
            .multibody_joints
            .get_multibody_mut(self.mb)
            .expect("the human multibody exists")
    }

    /// World pose of a Rapier link's frame.
    pub(crate) fn rapier_link_pose(&self, link: usize) -> Isometry3<f64> {
        let mb = self.multibody();
        let l = mb.link(self.links[link].mb_link).expect("link exists");
        convert::na_pose(l.local_to_world())
    }

    /// World pose of the frame of dhm link `link` (`None` for the intermediate links that
    /// the hybrid model merges into a spherical joint).
    pub fn link_pose(&self, link: usize) -> Option<Isometry3<f64>> {
        let r = (*self.link_of_dhm.get(link)?)?;
        Some(self.rapier_link_pose(r) * self.link_offset[link])
    }

    /// World pose of the frame of dhm body `body` (its link frame, as in dhm's kinematics).
    pub fn body_pose(&self, body: usize) -> Option<Isometry3<f64>> {
        let r = *self.body_link.get(body)?;
        let link = self.body_dhm_link(body);
        Some(self.rapier_link_pose(r) * self.link_offset[link])
    }

    /// The dhm link of dhm body `body`.
    pub(crate) fn body_dhm_link(&self, body: usize) -> usize {
        self.body_links[body]
    }

    /// The current state (q ∈ ℝ^{7+n}, ν ∈ ℝ^{6+n}) in dhm conventions, read from the
    /// multibody's joint coordinates and generalized velocity.
    pub fn state(&self) -> (DVector<f64>, DVector<f64>) {
        let mb = self.multibody();
        let gv = mb.generalized_velocity();
        let mut q = DVector::zeros(7 + self.n_dofs);
        let mut v = DVector::zeros(6 + self.n_dofs);
        for link in &self.links {
            let l = mb.link(link.mb_link).expect("link exists");
            let a = link.assembly;
            match link.kind {
                LinkKind::Root => {
                    let p = convert::na_pose(l.local_to_world());
                    let r = p.rotation;
                    q.fixed_rows_mut::<3>(0).copy_from(&p.translation.vector);
                    let c = r.quaternion().coords;
                    q.fixed_rows_mut::<4>(3).copy_from(&c);
                    let lin = Vector3::new(gv[a], gv[a + 1], gv[a + 2]);
                    let ang = Vector3::new(gv[a + 3], gv[a + 4], gv[a + 5]);
                    v.fixed_rows_mut::<3>(0).copy_from(&(r.inverse() * lin));
                    v.fixed_rows_mut::<3>(3).copy_from(&(r.inverse() * ang));
                }
                LinkKind::Revolute { dof, .. } => {
                    q[7 + dof] = l.joint().coords()[3];
                    v[6 + dof] = gv[a];
                }
                LinkKind::Spherical { dofs, axes } => {
                    let rot = convert::na_rot(l.joint().joint_rot()).to_rotation_matrix();
                    let th = euler_angles(&axes, &rot);
                    let w = Vector3::new(gv[a], gv[a + 1], gv[a + 2]);
                    let e = euler_rate_matrix(&axes, &th);
                    let rate = e
                        .try_inverse()
                        .map(|ei| ei * w)
                        .unwrap_or_else(|| Vector3::repeat(f64::NAN));
                    for k in 0..3 {
                        q[7 + dofs[k]] = th[k];
                        v[6 + dofs[k]] = rate[k];
                    }
                }
            }
        }
        for &(dof, angle) in &self.welded {
            q[7 + dof] = angle;
        }
        (q, v)
    }

    /// Sets the state (q, ν) in dhm conventions: joint coordinates, link poses, colliders
    /// and generalized velocities. Contacts are re-detected at the next [`Self::step`].
    /// Welded DoFs ([`crate::physics::WorldBuilder::lock`]) keep their angle, whatever q says.
    pub fn set_state(&mut self, q: &DVector<f64>, v: &DVector<f64>) -> Result<(), PhysicsError> {
        if q.len() != 7 + self.n_dofs || v.len() != 6 + self.n_dofs {
            return Err(PhysicsError::InvalidInput(format!(
                "state sizes ({}, {}), expected ({}, {})",
                q.len(),
                v.len(),
                7 + self.n_dofs,
                6 + self.n_dofs
            )));
        }
        if q.iter().chain(v.iter()).any(|x| !x.is_finite()) {
            return Err(PhysicsError::InvalidInput("non-finite state".into()));
        }
        let qn = Quaternion::new(q[6], q[3], q[4], q[5]);
        if qn.norm() < 1e-9 {
            return Err(PhysicsError::InvalidInput("zero pelvis quaternion".into()));
        }
        let r0 = UnitQuaternion::from_quaternion(qn);
        let ndofs = self.multibody().ndofs();
        let mut disp = vec![0.0; ndofs];
        let mut vel = vec![0.0; ndofs];
        {
            let mb = self.multibody();
            for link in &self.links {
                let joint = mb.link(link.mb_link).expect("link exists").joint();
                let a = link.assembly;
                match link.kind {
                    LinkKind::Root => {
                        let c = joint.coords();
                        let cur = convert::na_rot(joint.joint_rot());
                        let d = (r0 * cur.inverse()).scaled_axis();
                        let lin = r0 * Vector3::new(v[0], v[1], v[2]);
                        let ang = r0 * Vector3::new(v[3], v[4], v[5]);
                        for k in 0..3 {
                            disp[a + k] = q[k] - c[k];
                            disp[a + 3 + k] = d[k];
                            vel[a + k] = lin[k];
                            vel[a + 3 + k] = ang[k];
                        }
                    }
                    LinkKind::Revolute { dof, .. } => {
                        disp[a] = q[7 + dof] - joint.coords()[3];
                        vel[a] = v[6 + dof];
                    }
                    LinkKind::Spherical { dofs, axes } => {
                        let th = [q[7 + dofs[0]], q[7 + dofs[1]], q[7 + dofs[2]]];
                        let target =
                            UnitQuaternion::from_rotation_matrix(&euler_rotation(&axes, &th));
                        let cur = convert::na_rot(joint.joint_rot());
                        let d = (target * cur.inverse()).scaled_axis();
                        let rate = Vector3::new(v[6 + dofs[0]], v[6 + dofs[1]], v[6 + dofs[2]]);
                        let w = euler_rate_matrix(&axes, &th) * rate;
                        for k in 0..3 {
                            disp[a + k] = d[k];
                            vel[a + k] = w[k];
                        }
                    }
                }
            }
        }
        let world = &mut self.world;
        let mb = world
            .multibody_joints
            .get_multibody_mut(self.mb)
            .expect("the human multibody exists");
        mb.apply_displacements(&disp);
        mb.generalized_velocity_mut().copy_from_slice(&vel);
        mb.forward_kinematics(&world.bodies, false);
        sync_bodies(mb, &mut world.bodies);
        Ok(())
    }

    /// Sets the joint torques τ ∈ ℝⁿ (dhm DoF order) [N·m], held until the next call
    /// (zero-order hold). They are re-mapped to body torques from the current
    /// configuration at every step. The free root gets no torque.
    pub fn apply_torques(&mut self, tau: &DVector<f64>) -> Result<(), PhysicsError> {
        if tau.len() != self.n_dofs {
            return Err(PhysicsError::InvalidInput(format!(
                "{} torques, expected {}",
                tau.len(),
                self.n_dofs
            )));
        }
        if tau.iter().any(|x| !x.is_finite()) {
            return Err(PhysicsError::InvalidInput("non-finite torque".into()));
        }
        self.tau.copy_from(tau);
        Ok(())
    }

    /// The torques currently held (dhm DoF order) [N·m].
    pub fn torques(&self) -> &DVector<f64> {
        &self.tau
    }

    /// Body torques (world frame) equivalent to the joint torques at the current
    /// configuration: for each joint, +t on the child and −t on the parent.
    fn write_torques(&mut self) {
        let mut per_link = vec![Vector3::zeros(); self.links.len()];
        {
            let mb = self.multibody();
            for (i, link) in self.links.iter().enumerate() {
                let Some(p) = link.parent else { continue };
                let parent_rot = convert::na_rot(
                    mb.link(self.links[p].mb_link)
                        .expect("link exists")
                        .local_to_world()
                        .rotation,
                );
                let frame1 = parent_rot * link.joint_rotation;
                let t = match link.kind {
                    LinkKind::Root => Vector3::zeros(),
                    LinkKind::Revolute { dof, axis } => frame1 * axis * self.tau[dof],
                    LinkKind::Spherical { dofs, axes } => {
                        let joint = mb.link(link.mb_link).expect("link exists").joint();
                        let rot = convert::na_rot(joint.joint_rot()).to_rotation_matrix();
                        let th = euler_angles(&axes, &rot);
                        let tau =
                            Vector3::new(self.tau[dofs[0]], self.tau[dofs[1]], self.tau[dofs[2]]);
                        let et: Matrix3<f64> = euler_rate_matrix(&axes, &th).transpose();
                        let tw = et.lu().solve(&tau).unwrap_or_else(Vector3::zeros);
                        frame1 * tw
                    }
                };
                per_link[i] += t;
                per_link[p] -= t;
            }
        }
        for (link, t) in self.links.iter().zip(&per_link) {
            let rb = &mut self.world.bodies[link.body];
            rb.reset_torques(false);
            rb.add_torque(convert::vec(t), false);
        }
    }

    /// One physics step of `settings.dt`: maps the held torques, steps Rapier inside
    /// `catch_unwind`, then checks the velocities. Never panics; on failure the world is
    /// poisoned.
    pub fn step(&mut self) -> Result<(), PhysicsError> {
        if self.poisoned {
            return Err(PhysicsError::Poisoned);
        }
        self.write_torques();
        let world = &mut self.world;
        let result = catch_unwind(AssertUnwindSafe(|| world.step()));
        self.time += self.settings.dt;
        if let Err(payload) = result {
            self.poisoned = true;
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            return Err(PhysicsError::SolverPanicked {
                time: self.time,
                message,
            });
        }
        if let Err(reason) = self.check_velocities() {
            self.poisoned = true;
            return Err(PhysicsError::Diverged {
                time: self.time,
                reason,
            });
        }
        Ok(())
    }

    /// Non-finite or implausible generalized velocities, or a spherical joint at its
    /// Euler singularity.
    fn check_velocities(&self) -> Result<(), String> {
        let mb = self.multibody();
        let gv = mb.generalized_velocity();
        if gv.iter().any(|x| !x.is_finite()) {
            return Err("non-finite velocity".into());
        }
        let s = &self.settings;
        for link in &self.links {
            let a = link.assembly;
            let l = mb.link(link.mb_link).expect("link exists");
            let pose = l.local_to_world();
            if !pose.is_finite() {
                return Err("non-finite link pose".into());
            }
            match link.kind {
                LinkKind::Root => {
                    let lin = Vector3::new(gv[a], gv[a + 1], gv[a + 2]).norm();
                    let ang = Vector3::new(gv[a + 3], gv[a + 4], gv[a + 5]).norm();
                    if lin > s.max_linear_speed {
                        return Err(format!("pelvis speed {lin:.1} m/s"));
                    }
                    if ang > s.max_angular_rate {
                        return Err(format!("pelvis angular rate {ang:.1} rad/s"));
                    }
                }
                LinkKind::Revolute { dof, .. } => {
                    if gv[a].abs() > s.max_angular_rate {
                        return Err(format!("{} rate {:.1} rad/s", self.dof_names[dof], gv[a]));
                    }
                }
                LinkKind::Spherical { dofs, axes } => {
                    let w = Vector3::new(gv[a], gv[a + 1], gv[a + 2]).norm();
                    if w > s.max_angular_rate {
                        return Err(format!(
                            "joint of {} rate {w:.1} rad/s",
                            self.dof_names[dofs[0]]
                        ));
                    }
                    let rot = convert::na_rot(l.joint().joint_rot()).to_rotation_matrix();
                    let th = euler_angles(&axes, &rot);
                    if th[1].abs() > 85f64.to_radians() {
                        return Err(format!(
                            "{} at its Euler singularity",
                            self.dof_names[dofs[1]]
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Holds every joint at its current angle (`true`): the joints become kinematic with
    /// zero rate, so the human is a rigid statue on its free pelvis (joint torques are then
    /// ignored). Used to let the worker settle on its feet before the controller starts,
    /// and by the contact tests. `false` releases the joints.
    pub fn hold_joints(&mut self, held: bool) {
        let links: Vec<(usize, usize, usize)> = self
            .links
            .iter()
            .filter(|l| l.kind != LinkKind::Root && !self.locked.contains(&l.mb_link))
            .map(|l| {
                let n = if matches!(l.kind, LinkKind::Spherical { .. }) {
                    3
                } else {
                    1
                };
                (l.mb_link, l.assembly, n)
            })
            .collect();
        let mb = self.multibody_mut();
        for (id, a, n) in links {
            if let Some(link) = mb.link_mut(id) {
                link.joint.kinematic = held;
            }
            if held {
                mb.generalized_velocity_mut().rows_mut(a, n).fill(0.0);
            }
        }
    }

    /// Locks actuated DoFs (dhm indices) for good: their joints become kinematic at their
    /// current angle with zero rate, so they transmit every load rigidly and ignore their
    /// torques; [`PhysicsHuman::hold_joints`]`(false)` does not release them. Only DoFs
    /// simulated as their own revolute joint can be locked (the toes, elbows, knees…).
    /// Welded DoFs are locked already.
    pub fn lock_dofs(&mut self, dofs: &[usize]) -> Result<(), PhysicsError> {
        let mut ids = Vec::new();
        for &d in dofs {
            if self.welded.iter().any(|&(w, _)| w == d) {
                continue;
            }
            let l = self
                .links
                .iter()
                .find(|l| matches!(l.kind, LinkKind::Revolute { dof, .. } if dof == d))
                .ok_or_else(|| {
                    PhysicsError::InvalidModel(format!(
                        "DoF {d} is not a revolute joint of its own and cannot be locked"
                    ))
                })?;
            ids.push((l.mb_link, l.assembly));
        }
        let mb = self.multibody_mut();
        for &(id, a) in &ids {
            if let Some(link) = mb.link_mut(id) {
                link.joint.kinematic = true;
            }
            mb.generalized_velocity_mut()[a] = 0.0;
        }
        self.locked.extend(ids.iter().map(|(id, _)| *id));
        Ok(())
    }

    /// Makes sure the multibody has no joint damping (Rapier's default is 0.1 per angular
    /// DoF, the root's included).
    pub(crate) fn zero_damping(&mut self) {
        self.multibody_mut().damping_mut().fill(0.0);
    }
}

/// Moves the rigid bodies of a multibody to its link poses through `set_position`, which
/// flags the position change so that Rapier also moves the colliders and refreshes their
/// contacts at the next step. (`Multibody::update_rigid_bodies` does not: after a teleport
/// the next step would still solve the old contacts with their warm-start impulses.)
pub(crate) fn sync_bodies(mb: &Multibody, bodies: &mut rapier3d_f64::dynamics::RigidBodySet) {
    for link in mb.links() {
        if let Some(rb) = bodies.get_mut(link.rigid_body_handle()) {
            rb.set_position(*link.local_to_world(), false);
        }
    }
}
