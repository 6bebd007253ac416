//! The activity's physics: the scaled human as a Rapier multibody in the workstation world.
//!
//! * [`WorldBuilder`] turns a [`dhm::Model`] into a free-floating Rapier multibody (the
//!   pelvis is the dynamic root, every segment a link with dhm's mass and inertia, dhm's
//!   BMI-sized collision shapes, self-contacts off, no joint damping) on the ground plane
//!   z = 0, with workstation boxes, sensors and a tool.
//! * [`PhysicsHuman`] exchanges the state in dhm conventions ([`PhysicsHuman::state`],
//!   [`PhysicsHuman::set_state`]), takes joint torques ([`PhysicsHuman::apply_torques`]),
//!   steps with a blow-up guard ([`PhysicsHuman::step`]), reports foot contact forces
//!   ([`PhysicsHuman::foot_contacts`]) and which bodies touch what
//!   ([`PhysicsHuman::bodies_touching`], [`PhysicsHuman::non_foot_ground_contacts`]),
//!   and welds the tool to the hand ([`PhysicsHuman::attach_tool`]).
//! * [`PhysicsSettings`] holds the time step, solver iterations, contact parameters and
//!   the joint parametrisation ([`JointModel`]); `docs/physics.md` explains the choices.
//!
//! ```no_run
//! use wsm_core::physics::{PhysicsHuman, PhysicsSettings, WorldBuilder};
//! let model = dhm::build_human(&dhm::Morphology::new(1.75, 24.0, dhm::Sex::Male).unwrap()).unwrap();
//! let mut world = WorldBuilder::new(&model, PhysicsSettings::default()).build().unwrap();
//! let (q, _v) = world.state();
//! world.apply_torques(&PhysicsHuman::gravity_torques(&model, &q)).unwrap();
//! world.step().unwrap();
//! let feet = world.foot_contacts();
//! println!("{:.1} N under the feet", feet.total_normal_force());
//! ```

mod build;
mod contacts;
mod error;
mod human;
pub mod mapping;
mod settings;

pub use build::{
    GROUND_GROUP, HUMAN_GROUP, PANEL_GROUP, STATIC_GROUP, TOOL_GROUP, ToolSpec, WorldBuilder,
};
pub use contacts::{FootContact, FootContacts, ObjectContact};
pub use error::PhysicsError;
pub use human::PhysicsHuman;
pub use settings::{JointModel, PhysicsSettings};
