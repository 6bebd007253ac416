//! Contact queries: forces under each foot (normal, tangential, centre of pressure), which
//! human bodies touch a workstation object or the ground, and the grasp
//! ([`PhysicsHuman::attach_tool`]).

use nalgebra::{DVector, Isometry3, Rotation3, Unit, Vector3};
use rapier3d_f64::dynamics::{GenericJointBuilder, JointAxesMask};
use rapier3d_f64::geometry::{ColliderHandle, ContactPair};

use crate::physics::build::{HELD_TOOL_FILTER, TOOL_GROUP, groups};
use crate::physics::error::PhysicsError;
use crate::physics::human::PhysicsHuman;
use crate::physics::mapping::convert;

/// Contact wrench of the ground on one foot (foot + toes) over the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootContact {
    /// Sum of the normal contact forces [N] (≥ 0).
    pub normal_force: f64,
    /// Total contact force on the foot, world frame [N]: normal plus friction.
    pub force: Vector3<f64>,
    /// Centre of pressure (normal-force-weighted contact point), world frame, when
    /// `normal_force > 0`.
    pub cop: Option<Vector3<f64>>,
    /// Number of contact points that carried force.
    pub points: usize,
}

impl FootContact {
    fn zero() -> Self {
        FootContact {
            normal_force: 0.0,
            force: Vector3::zeros(),
            cop: None,
            points: 0,
        }
    }
}

/// What touches a workstation object ([`PhysicsHuman::object_contact`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ObjectContact {
    /// The dhm bodies touching it, sorted.
    pub bodies: Vec<usize>,
    /// Whether the tool touches it.
    pub tool: bool,
    /// Total normal force between the object and the human and tool [N].
    pub normal_force: f64,
}

/// Ground reaction on both feet over the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootContacts {
    /// Left foot (foot + toes).
    pub left: FootContact,
    /// Right foot (foot + toes).
    pub right: FootContact,
}

impl FootContacts {
    /// Total normal force of both feet [N].
    pub fn total_normal_force(&self) -> f64 {
        self.left.normal_force + self.right.normal_force
    }
}

/// The friction impulse of a contact in world axes. Rapier keeps the step's total friction
/// impulse in a private tangent basis (t₁, n × t₁) and the last substep's impulse both in
/// that basis and in world axes; the rotation between the two gives the total in world axes.
fn tangent_world(
    normal: &Vector3<f64>,
    last_local: [f64; 2],
    last_world: &Vector3<f64>,
    total_local: [f64; 2],
) -> Vector3<f64> {
    let norm_last = (last_local[0].powi(2) + last_local[1].powi(2)).sqrt();
    let norm_total = (total_local[0].powi(2) + total_local[1].powi(2)).sqrt();
    if norm_last < 1e-300 || norm_total == 0.0 {
        return Vector3::zeros();
    }
    let angle = total_local[1].atan2(total_local[0]) - last_local[1].atan2(last_local[0]);
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(*normal), angle);
    rot * last_world * (norm_total / norm_last)
}

impl PhysicsHuman {
    /// Ground reaction on each foot (foot + toes bodies) over the last step: normal
    /// impulses / dt, friction, centre of pressure.
    pub fn foot_contacts(&self) -> FootContacts {
        let mut out = [FootContact::zero(), FootContact::zero()];
        let dt = self.settings.dt;
        for (side, bodies) in self.feet.iter().enumerate() {
            let mut moment = Vector3::zeros();
            let acc = &mut out[side];
            for &(c, body) in &self.human_colliders {
                if !bodies.contains(&body) {
                    continue;
                }
                let Some(pair) = self.world.narrow_phase.contact_pair(c, self.ground) else {
                    continue;
                };
                let foot_first = pair.collider1 == c;
                let pos1 = convert::na_pose(self.world.colliders[pair.collider1].position());
                for m in pair.solver_manifolds() {
                    let n = convert::na_vec(m.data.normal);
                    // The normal points from collider 1 to collider 2.
                    let n_on_foot = if foot_first { -n } else { n };
                    for p in &m.points {
                        let fn_ = p.data.impulse / dt;
                        if fn_ <= 0.0 {
                            continue;
                        }
                        let tl = p.data.tangent_impulse;
                        let wl = p.data.warmstart_tangent_impulse;
                        let t = tangent_world(
                            &n,
                            [wl[0], wl[1]],
                            &convert::na_vec(p.data.warmstart_tangent_world),
                            [tl[0], tl[1]],
                        ) / dt;
                        let t_on_foot = if foot_first { t } else { -t };
                        let point = pos1 * nalgebra::Point3::from(convert::na_vec(p.local_p1));
                        acc.normal_force += fn_;
                        acc.force += n_on_foot * fn_ + t_on_foot;
                        moment += point.coords * fn_;
                        acc.points += 1;
                    }
                }
            }
            if acc.normal_force > 0.0 {
                acc.cop = Some(moment / acc.normal_force);
            }
        }
        FootContacts {
            left: out[0],
            right: out[1],
        }
    }

    fn pair_touches(&self, pair: &ContactPair) -> bool {
        let d = self.settings.touch_distance;
        pair.manifolds()
            .iter()
            .any(|m| m.points.iter().any(|p| p.dist <= d))
    }

    fn collider_touches(&self, human: ColliderHandle, other: ColliderHandle, sensor: bool) -> bool {
        let np = &self.world.narrow_phase;
        if sensor {
            np.intersection_pair(human, other).unwrap_or(false)
        } else {
            np.contact_pair(human, other)
                .is_some_and(|pair| self.pair_touches(pair))
        }
    }

    /// Index of a workstation object (static box or sensor) by name.
    pub fn object_id(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// Names of the workstation objects, in the order they were added.
    pub fn object_names(&self) -> Vec<&str> {
        self.objects.iter().map(|o| o.name.as_str()).collect()
    }

    /// The dhm bodies touching object `object` (contact closer than
    /// `settings.touch_distance`, or inside a sensor), sorted, as of the last step.
    pub fn bodies_touching(&self, object: usize) -> Result<Vec<usize>, PhysicsError> {
        Ok(self.object_contact(object)?.bodies)
    }

    /// What touches object `object` as of the last step: the dhm bodies and the tool
    /// (contact closer than `settings.touch_distance`, or inside a sensor) and the total
    /// normal force the object exerts on them (normal impulses / dt; 0 for a sensor).
    pub fn object_contact(&self, object: usize) -> Result<ObjectContact, PhysicsError> {
        let o = self
            .objects
            .get(object)
            .ok_or_else(|| PhysicsError::Unknown(format!("object {object}")))?;
        let mut contact = ObjectContact::default();
        for &(c, b) in &self.human_colliders {
            if self.collider_touches(c, o.collider, o.sensor) {
                contact.bodies.push(b);
            }
            contact.normal_force += self.normal_force(c, o.collider, o.sensor);
        }
        contact.bodies.dedup();
        if let Some(tool) = &self.tool {
            for &c in &tool.colliders {
                contact.tool |= self.collider_touches(c, o.collider, o.sensor);
                contact.normal_force += self.normal_force(c, o.collider, o.sensor);
            }
        }
        Ok(contact)
    }

    /// Total normal force between two colliders over the last step [N].
    fn normal_force(&self, a: ColliderHandle, b: ColliderHandle, sensor: bool) -> f64 {
        if sensor {
            return 0.0;
        }
        let Some(pair) = self.world.narrow_phase.contact_pair(a, b) else {
            return 0.0;
        };
        let impulse: f64 = pair
            .solver_manifolds()
            .iter()
            .flat_map(|m| m.points.iter())
            .map(|p| p.data.impulse.max(0.0))
            .sum();
        impulse / self.settings.dt
    }

    /// The dhm bodies touching the ground, sorted, as of the last step.
    pub fn bodies_touching_ground(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self
            .human_colliders
            .iter()
            .filter(|(c, _)| self.collider_touches(*c, self.ground, false))
            .map(|&(_, b)| b)
            .collect();
        out.dedup();
        out
    }

    /// Bodies other than the feet and toes touching the ground (a fall), as of the last step.
    pub fn non_foot_ground_contacts(&self) -> Vec<usize> {
        self.bodies_touching_ground()
            .into_iter()
            .filter(|b| !self.feet.iter().any(|f| f.contains(b)))
            .collect()
    }

    /// Name of a dhm body.
    pub fn body_name(&self, body: usize) -> Option<&str> {
        self.body_names.get(body).map(String::as_str)
    }

    /// World pose of the tool frame, if there is a tool.
    pub fn tool_pose(&self) -> Option<Isometry3<f64>> {
        let t = self.tool.as_ref()?;
        Some(convert::na_pose(self.world.bodies[t.body].position()))
    }

    /// Whether the tool is held, and by which dhm body.
    pub fn tool_holder(&self) -> Option<usize> {
        self.tool.as_ref()?.attached_to
    }

    /// The grasp: welds the tool to dhm body `hand` with a fixed multibody joint, the tool
    /// frame at `hand_to_tool` in the hand's body frame (the tool jumps there). The tool
    /// becomes a 0-DoF link of the human multibody (state sizes do not change) and then
    /// collides with the ground and the solid boxes ([`crate::physics::WorldBuilder::static_box`]),
    /// not with panels. The controller's model must get the payload
    /// (`dhm::Model::add_payload`) at the same time.
    pub fn attach_tool(
        &mut self,
        hand: usize,
        hand_to_tool: &Isometry3<f64>,
    ) -> Result<(), PhysicsError> {
        let r = *self
            .body_link
            .get(hand)
            .ok_or_else(|| PhysicsError::Unknown(format!("body {hand}")))?;
        let in_body = self.link_offset[self.body_dhm_link(hand)] * hand_to_tool;
        let tool = self
            .tool
            .as_mut()
            .ok_or_else(|| PhysicsError::Unknown("tool (the world has none)".into()))?;
        if tool.attached_to.is_some() {
            return Err(PhysicsError::InvalidInput(
                "the tool is already held".into(),
            ));
        }
        let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
            .local_frame1(convert::pose(&in_body))
            .contacts_enabled(false)
            .build();
        let hand_body = self.links[r].body;
        self.world
            .multibody_joints
            .insert(hand_body, tool.body, joint, true)
            .ok_or_else(|| PhysicsError::InvalidInput("cannot attach the tool".into()))?;
        tool.attached_to = Some(hand);
        for &c in &tool.colliders {
            self.world.colliders[c].set_collision_groups(groups(TOOL_GROUP, HELD_TOOL_FILTER));
        }
        let world = &mut self.world;
        let mb = world
            .multibody_joints
            .get_multibody_mut(self.mb)
            .expect("the human multibody exists");
        mb.forward_kinematics(&world.bodies, false);
        crate::physics::human::sync_bodies(mb, &mut world.bodies);
        self.zero_damping();
        Ok(())
    }

    /// The joint torques that hold the current configuration against gravity in a
    /// contact-free world: dhm's g(q) restricted to the actuated DoFs (the free root's part
    /// is left unbalanced). A helper for tests and for starting a controller.
    pub fn gravity_torques(model: &dhm::Model, q: &DVector<f64>) -> DVector<f64> {
        let mut data = dhm::Data::new(model);
        let g = dhm::gravity(model, &mut data, q);
        g.rows(6, model.n_actuated()).into_owned()
    }
}
