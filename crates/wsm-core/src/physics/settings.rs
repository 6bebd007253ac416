//! [`PhysicsSettings`]: time step, solver and contact parameters, joint parametrisation and
//! divergence thresholds, with the defaults chosen by measurement (see `docs/physics.md`).

use serde::{Deserialize, Serialize};

/// How dhm's chains of revolute DoFs become Rapier multibody joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointModel {
    /// One Rapier revolute joint per dhm DoF, with dhm's massless intermediate links as
    /// zero-mass Rapier links: the exact same tree as dhm.
    Revolute,
    /// Three-DoF joints whose Euler chain stays regular over its range of motion (middle
    /// DoF within ±[`PhysicsSettings::spherical_max_middle_deg`]) become one spherical joint
    /// (fewer links: cheaper); the others (shoulders, 1- and 2-DoF joints) stay revolute chains.
    Hybrid,
}

/// Parameters of the activity's physics.
///
/// Defaults (measured on the project's 2-core machine, see `docs/physics.md`): dt = 2 ms,
/// one solver iteration (= one substep), the hybrid joint model, Coulomb friction 1.0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhysicsSettings {
    /// Time step [s] (default 0.002).
    pub dt: f64,
    /// Rapier solver iterations; each is a substep of dt / iterations (default 1).
    pub solver_iterations: usize,
    /// Internal PGS iterations per solver iteration (Rapier default 1).
    pub pgs_iterations: usize,
    /// Stabilisation (position-bias) iterations per solver iteration (Rapier default 1).
    pub stabilization_iterations: usize,
    /// Joint parametrisation (default [`JointModel::Hybrid`]).
    pub joint_model: JointModel,
    /// Largest |middle angle| [deg] over a 3-DoF joint's range of motion for which the
    /// hybrid model uses a spherical joint (default 60°: the Euler map's condition number
    /// 1/cos θ₂ stays ≤ 2).
    pub spherical_max_middle_deg: f64,
    /// Coulomb friction coefficient of the human, the ground and the workstation (default 1.0).
    pub friction: f64,
    /// Natural frequency [Hz] of the contact constraints against fixed bodies (ground,
    /// workstation) (Rapier default 60).
    pub contact_frequency: f64,
    /// Damping ratio of the contact constraints (Rapier default 10).
    pub contact_damping_ratio: f64,
    /// A body "touches" an object when a contact point is closer than this [m]
    /// (negative: penetrating) (default 0.001).
    pub touch_distance: f64,
    /// Rapier's speculative-contact distance [m] (`normalized_prediction_distance`):
    /// contact points closer than this enter the contact solver (default 0.02, Rapier's).
    /// Below the toes' 3 mm ground clearance (`dhm::human::TOES_GROUND_CLEARANCE`) the toe
    /// boxes stop adding contact rows while the sole is flat: measured no faster, and not
    /// exact once a foot tips (docs/physics.md), so not the default.
    pub prediction_distance: f64,
    /// Rapier's `max_ccd_substeps` (default 1, Rapier's): 0 turns continuous collision
    /// detection off world-wide; measured no faster (docs/physics.md).
    pub max_ccd_substeps: usize,
    /// Divergence threshold on the pelvis linear speed [m/s] (default 20).
    pub max_linear_speed: f64,
    /// Divergence threshold on every angular rate: pelvis, joint rates, spherical |ω|
    /// [rad/s] (default 50).
    pub max_angular_rate: f64,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            dt: 0.002,
            solver_iterations: 1,
            pgs_iterations: 1,
            stabilization_iterations: 1,
            joint_model: JointModel::Hybrid,
            spherical_max_middle_deg: 60.0,
            friction: 1.0,
            contact_frequency: 60.0,
            contact_damping_ratio: 10.0,
            touch_distance: 0.001,
            prediction_distance: 0.02,
            max_ccd_substeps: 1,
            max_linear_speed: 20.0,
            max_angular_rate: 50.0,
        }
    }
}

impl PhysicsSettings {
    /// Checks that every value is usable (positive time step, at least one iteration…).
    pub fn validate(&self) -> Result<(), String> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(format!("dt must be positive, got {}", self.dt));
        }
        if self.solver_iterations == 0 {
            return Err("solver_iterations must be at least 1".into());
        }
        if !(self.friction >= 0.0
            && self.contact_frequency > 0.0
            && self.contact_damping_ratio >= 0.0)
        {
            return Err(
                "friction, contact_frequency and contact_damping_ratio must be positive".into(),
            );
        }
        if !(self.max_linear_speed > 0.0 && self.max_angular_rate > 0.0) {
            return Err("divergence thresholds must be positive".into());
        }
        if !(0.0..90.0).contains(&self.spherical_max_middle_deg) {
            return Err("spherical_max_middle_deg must be in [0, 90)".into());
        }
        Ok(())
    }
}
