//! # dhm — the scaled digital human model
//!
//! A virtual worker of any stature and BMI, with rigid-body dynamics checked against
//! Pinocchio, exportable as URDF.
//!
//! * [`Morphology`] (height, BMI, sex) → [`build_human`] → an immutable [`Model`]:
//!   21 bodies, 20 anatomical joints, a free-floating pelvis and **46 actuated revolute
//!   DoFs** (table below), de Leva (1996) segment parameters, clinical ranges of motion,
//!   BMI/height-scaled torque capacities ([`strength`]), BMI-sized collision shapes.
//! * Algorithms ([`algorithms`]) are free functions on `(&Model, &mut Data, …)`:
//!   [`forward_kinematics`], [`frame_jacobian`], [`frame_drift`], [`center_of_mass`],
//!   [`com_jacobian`], [`crba`] (M), [`rnea`] (inverse dynamics), [`nonlinear_effects`] (h),
//!   [`gravity`] (g), [`forward_dynamics`], [`compute_all_terms`] (one pass for a control step).
//! * [`Model::to_urdf`] / [`Model::from_urdf`].
//!
//! ## Conventions (Pinocchio's free-flyer ones)
//! * World: x forward, y left, z up; gravity −9.81 z.
//! * q ∈ ℝ⁵³ = (pelvis position [m], pelvis orientation quaternion (x, y, z, w), 46 joint
//!   angles [rad]); ν ∈ ℝ⁵² = (pelvis linear velocity, pelvis angular velocity — both in the
//!   pelvis frame —, 46 joint rates). [`integrate`] is q ⊕ ν·dt on SE(3) × ℝ⁴⁶.
//! * The pelvis frame sits at the pelvis centre of mass; every other body frame at its
//!   proximal joint centre, parallel to the world at zero angles.
//! * Frame Jacobians are 6 × nv, LOCAL_WORLD_ALIGNED: (linear velocity of the frame
//!   origin; angular velocity), world axes.
//! * Frames: one per body (its name), plus `gaze` (between the eyes, x = line of sight),
//!   `vertex`, `left_grip` / `right_grip` (power-grip centres), `left_sole` / `right_sole`
//!   (centre of the heel-to-metatarsal sole rectangle, on the sole plane).
//!
//! ## Degrees of freedom (positive direction named; right side mirrored)
//! | joint (parent → child) | DoFs, proximal first |
//! |---|---|
//! | l5s1 pelvis → abdomen | flexion, lateral_bending, axial_rotation |
//! | t12l1 abdomen → thorax | flexion, lateral_bending, axial_rotation |
//! | c7t1 thorax → neck | flexion, lateral_bending, axial_rotation |
//! | c1 neck → head | flexion, lateral_bending, axial_rotation |
//! | sternoclavicular thorax → clavicle | elevation, protraction |
//! | shoulder clavicle → upper_arm | flexion, abduction, internal_rotation |
//! | elbow upper_arm → forearm | flexion, pronation |
//! | wrist forearm → hand | flexion, radial_deviation |
//! | hip pelvis → thigh | flexion, abduction, internal_rotation |
//! | knee thigh → shank | flexion |
//! | ankle shank → foot | dorsiflexion, inversion, adduction |
//! | toe foot → toes | extension |
//!
//! 12 spine + 2 × 9 arm + 2 × 8 leg = 46 DoFs. DoF names are `{side_}{joint}_{dof}`,
//! e.g. `right_shoulder_flexion`.

pub mod algorithms;
pub mod anthropometry;
pub mod data;
pub mod human;
pub mod model;
pub mod morphology;
pub mod sampling;
pub mod skeleton;
pub mod strength;
pub mod urdf;

pub use algorithms::*;
pub use data::Data;
pub use human::build_human;
pub use model::{
    Body, CollisionShape, Dof, Frame, FrameId, Inertia, Joint, Link, LinkId, Model, Shape, Side,
    SoleGeometry,
};
pub use morphology::{Morphology, MorphologyError, Sex};
pub use skeleton::{Region, Segment};
