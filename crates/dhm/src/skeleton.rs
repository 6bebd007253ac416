//! The skeleton as data: anatomical joints, their degrees of freedom, axes, ranges of
//! motion, reference torque capacities and the N-pose.
//!
//! Axes are written for the midline and the **left** side in the N-pose frame (x forward,
//! y left, z up; every body frame is parallel to the world frame in the N-pose). The right
//! side is the mirror image through the sagittal plane: an axis (a pseudo-vector)
//! (aₓ, a_y, a_z) becomes (−aₓ, a_y, −a_z), so that a positive angle means the same
//! anatomical motion (flexion, abduction, internal rotation…) on both sides.
//!
//! Every multi-DoF joint is a chain of revolute DoFs with coincident centres (in the order
//! listed), which is exactly what URDF (and so Pinocchio) can express.
//!
//! **Ranges of motion** (degrees, positive direction first): American Academy of
//! Orthopaedic Surgeons, *Joint Motion: Method of Measuring and Recording* (1965), as
//! tabulated by Norkin & White, *Measurement of Joint Motion* (5th ed., 2016); lumbar and
//! cervical spine totals (flexion 75 / extension 30 / lateral 35 lumbar, flexion 80 /
//! extension 70 cervical) split evenly between the two joints of each region;
//! sternoclavicular ranges from Kapandji, *The Physiology of the Joints*, vol. 1.
//!
//! **Reference torque capacities** τ_ref [N·m], one symmetric bound per DoF (the mean of
//! the two directions' peak isometric torques), for the reference male of
//! [`crate::strength::REFERENCE_HEIGHT_M`] and [`crate::strength::REFERENCE_BMI`]:
//! representative values rounded from Anderson, Madigan & Nussbaum (2007, J. Biomech.
//! 40:3105, lower limb, peak torques ∝ m·g·H), McGill et al. (1990s) and Kumar (2001,
//! trunk), Vasavada, Li & Delp (2001, neck), Holzbaur, Murray & Delp (2005, upper limb).
//! They are engineering estimates of population means, not a person's measurements.

/// Body-region of a DoF, used for strength scaling by sex and for postural task groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Region {
    /// Lumbar and thoracic spine (L5S1, T12L1).
    Torso,
    /// Cervical spine (C7T1, C1).
    Neck,
    /// Left shoulder girdle and arm.
    LeftArm,
    /// Right shoulder girdle and arm.
    RightArm,
    /// Both legs (hip, knee, ankle, toes).
    Legs,
}

/// One revolute degree of freedom of an anatomical joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofSpec {
    /// Name suffix (`flexion`, `abduction`…); the DoF is named `{joint}_{suffix}`.
    pub suffix: &'static str,
    /// Rotation axis in the joint frame (midline / left side), a unit vector.
    pub axis: [f64; 3],
    /// Lower range-of-motion limit [deg].
    pub lower_deg: f64,
    /// Upper range-of-motion limit [deg].
    pub upper_deg: f64,
    /// Angle in the N-pose [deg].
    pub neutral_deg: f64,
    /// Reference torque capacity [N·m] (see module docs).
    pub tau_ref: f64,
    /// Velocity bound [rad/s] (a generous bound on voluntary motion, for the controller).
    pub velocity_max: f64,
}

/// The bodies of the model, in tree (parent-before-child) order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Segment {
    /// Pelvis = de Leva's lower trunk; the free-floating root.
    Pelvis,
    /// Abdomen = de Leva's middle trunk.
    Abdomen,
    /// Thorax = de Leva's upper trunk less the clavicles.
    Thorax,
    /// Neck (cervical part of de Leva's head + neck).
    Neck,
    /// Head (cranial part of de Leva's head + neck).
    Head,
    /// Clavicle / shoulder girdle (taken from the upper trunk).
    Clavicle,
    /// Upper arm.
    UpperArm,
    /// Forearm.
    Forearm,
    /// Hand.
    Hand,
    /// Thigh.
    Thigh,
    /// Shank.
    Shank,
    /// Foot (rear- and mid-foot, heel to metatarsal heads).
    Foot,
    /// Toes (phalanges, distal to the metatarsophalangeal joint).
    Toes,
}

impl Segment {
    /// Base name of the segment (`upper_arm`); sided segments get a `left_`/`right_` prefix.
    pub fn name(self) -> &'static str {
        match self {
            Segment::Pelvis => "pelvis",
            Segment::Abdomen => "abdomen",
            Segment::Thorax => "thorax",
            Segment::Neck => "neck",
            Segment::Head => "head",
            Segment::Clavicle => "clavicle",
            Segment::UpperArm => "upper_arm",
            Segment::Forearm => "forearm",
            Segment::Hand => "hand",
            Segment::Thigh => "thigh",
            Segment::Shank => "shank",
            Segment::Foot => "foot",
            Segment::Toes => "toes",
        }
    }

    /// Whether the segment belongs to the lower body (pelvis, thighs, shanks, feet, toes):
    /// the segments whose contact with a conveyor belt ends an activity.
    pub fn is_lower_body(self) -> bool {
        matches!(
            self,
            Segment::Pelvis | Segment::Thigh | Segment::Shank | Segment::Foot | Segment::Toes
        )
    }

    /// Whether the segment exists on both sides.
    pub fn sided(self) -> bool {
        !matches!(
            self,
            Segment::Pelvis | Segment::Abdomen | Segment::Thorax | Segment::Neck | Segment::Head
        )
    }
}

/// One anatomical joint (parent segment → child segment) and its DoF chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpec {
    /// Joint name (`l5s1`, `hip`…); sided joints get a `left_`/`right_` prefix.
    pub name: &'static str,
    /// Parent segment (same side as the child for sided joints, unless the parent is midline).
    pub parent: Segment,
    /// Child segment.
    pub child: Segment,
    /// Body region, for strength scaling and postural groups (arm regions are for the left
    /// side; the right side maps `LeftArm` to `RightArm`).
    pub region: Region,
    /// The revolute DoFs, proximal first.
    pub dofs: &'static [DofSpec],
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const NX: [f64; 3] = [-1.0, 0.0, 0.0];
const NY: [f64; 3] = [0.0, -1.0, 0.0];
const NZ: [f64; 3] = [0.0, 0.0, -1.0];

const fn dof(
    suffix: &'static str,
    axis: [f64; 3],
    lower_deg: f64,
    upper_deg: f64,
    neutral_deg: f64,
    tau_ref: f64,
    velocity_max: f64,
) -> DofSpec {
    DofSpec {
        suffix,
        axis,
        lower_deg,
        upper_deg,
        neutral_deg,
        tau_ref,
        velocity_max,
    }
}

/// Lumbar joint between pelvis and abdomen (at de Leva's omphalion level).
pub const L5S1: JointSpec = JointSpec {
    name: "l5s1",
    parent: Segment::Pelvis,
    child: Segment::Abdomen,
    region: Region::Torso,
    dofs: &[
        dof("flexion", Y, -15.0, 37.5, 0.0, 190.0, 3.0),
        dof("lateral_bending", X, -17.5, 17.5, 0.0, 150.0, 3.0),
        dof("axial_rotation", Z, -22.5, 22.5, 0.0, 70.0, 3.0),
    ],
};

/// Thoraco-lumbar joint between abdomen and thorax (xiphoid level).
pub const T12L1: JointSpec = JointSpec {
    name: "t12l1",
    parent: Segment::Abdomen,
    child: Segment::Thorax,
    region: Region::Torso,
    dofs: &[
        dof("flexion", Y, -15.0, 37.5, 0.0, 190.0, 3.0),
        dof("lateral_bending", X, -17.5, 17.5, 0.0, 150.0, 3.0),
        dof("axial_rotation", Z, -22.5, 22.5, 0.0, 70.0, 3.0),
    ],
};

/// Cervico-thoracic joint between thorax and neck (C7).
pub const C7T1: JointSpec = JointSpec {
    name: "c7t1",
    parent: Segment::Thorax,
    child: Segment::Neck,
    region: Region::Neck,
    dofs: &[
        dof("flexion", Y, -35.0, 40.0, 0.0, 32.0, 4.0),
        dof("lateral_bending", X, -22.5, 22.5, 0.0, 30.0, 4.0),
        dof("axial_rotation", Z, -40.0, 40.0, 0.0, 15.0, 4.0),
    ],
};

/// Atlanto-occipital joint between neck and head (C1).
pub const C1: JointSpec = JointSpec {
    name: "c1",
    parent: Segment::Neck,
    child: Segment::Head,
    region: Region::Neck,
    dofs: &[
        dof("flexion", Y, -35.0, 40.0, 0.0, 25.0, 4.0),
        dof("lateral_bending", X, -22.5, 22.5, 0.0, 22.0, 4.0),
        dof("axial_rotation", Z, -40.0, 40.0, 0.0, 12.0, 4.0),
    ],
};

/// Sternoclavicular joint (thorax → clavicle), left side axes.
pub const STERNOCLAVICULAR: JointSpec = JointSpec {
    name: "sternoclavicular",
    parent: Segment::Thorax,
    child: Segment::Clavicle,
    region: Region::LeftArm,
    dofs: &[
        dof("elevation", X, -10.0, 45.0, 0.0, 60.0, 4.0),
        dof("protraction", NZ, -15.0, 15.0, 0.0, 50.0, 4.0),
    ],
};

/// Gleno-humeral joint (clavicle → upper arm), left side axes.
pub const SHOULDER: JointSpec = JointSpec {
    name: "shoulder",
    parent: Segment::Clavicle,
    child: Segment::UpperArm,
    region: Region::LeftArm,
    dofs: &[
        dof("flexion", NY, -60.0, 180.0, 0.0, 80.0, 8.0),
        dof("abduction", X, -30.0, 180.0, 5.0, 70.0, 8.0),
        dof("internal_rotation", NZ, -90.0, 70.0, 0.0, 42.0, 8.0),
    ],
};

/// Elbow and radio-ulnar joints (upper arm → forearm), left side axes.
pub const ELBOW: JointSpec = JointSpec {
    name: "elbow",
    parent: Segment::UpperArm,
    child: Segment::Forearm,
    region: Region::LeftArm,
    dofs: &[
        dof("flexion", NY, 0.0, 150.0, 10.0, 65.0, 10.0),
        dof("pronation", NZ, -80.0, 80.0, 0.0, 9.0, 10.0),
    ],
};

/// Wrist (forearm → hand), left side axes.
pub const WRIST: JointSpec = JointSpec {
    name: "wrist",
    parent: Segment::Forearm,
    child: Segment::Hand,
    region: Region::LeftArm,
    dofs: &[
        dof("flexion", NX, -70.0, 80.0, 0.0, 12.0, 10.0),
        dof("radial_deviation", NY, -30.0, 20.0, 0.0, 12.0, 10.0),
    ],
};

/// Hip (pelvis → thigh), left side axes.
pub const HIP: JointSpec = JointSpec {
    name: "hip",
    parent: Segment::Pelvis,
    child: Segment::Thigh,
    region: Region::Legs,
    dofs: &[
        dof("flexion", NY, -15.0, 125.0, 1.5, 200.0, 8.0),
        dof("abduction", X, -30.0, 45.0, 0.0, 130.0, 8.0),
        dof("internal_rotation", NZ, -45.0, 45.0, 0.0, 70.0, 8.0),
    ],
};

/// Knee (thigh → shank).
pub const KNEE: JointSpec = JointSpec {
    name: "knee",
    parent: Segment::Thigh,
    child: Segment::Shank,
    region: Region::Legs,
    dofs: &[dof("flexion", Y, 0.0, 140.0, 3.0, 190.0, 10.0)],
};

/// Ankle and subtalar joints (shank → foot), left side axes.
pub const ANKLE: JointSpec = JointSpec {
    name: "ankle",
    parent: Segment::Shank,
    child: Segment::Foot,
    region: Region::Legs,
    dofs: &[
        dof("dorsiflexion", NY, -50.0, 20.0, 1.5, 110.0, 8.0),
        dof("inversion", NX, -15.0, 35.0, 0.0, 40.0, 8.0),
        dof("adduction", NZ, -10.0, 20.0, 0.0, 30.0, 8.0),
    ],
};

/// Metatarsophalangeal joint (foot → toes).
pub const TOE: JointSpec = JointSpec {
    name: "toe",
    parent: Segment::Foot,
    child: Segment::Toes,
    region: Region::Legs,
    dofs: &[dof("extension", NY, -40.0, 70.0, 0.0, 25.0, 10.0)],
};

/// Midline joints, in tree order.
pub const MIDLINE_JOINTS: [JointSpec; 4] = [L5S1, T12L1, C7T1, C1];
/// Arm joints (each side), in tree order.
pub const ARM_JOINTS: [JointSpec; 4] = [STERNOCLAVICULAR, SHOULDER, ELBOW, WRIST];
/// Leg joints (each side), in tree order.
pub const LEG_JOINTS: [JointSpec; 4] = [HIP, KNEE, ANKLE, TOE];

/// Mirror a left-side axis to the right side.
pub fn mirror_axis(a: [f64; 3]) -> [f64; 3] {
    [-a[0], a[1], -a[2]]
}

/// Number of actuated DoFs of the model (46).
pub fn actuated_dof_count() -> usize {
    MIDLINE_JOINTS.iter().map(|j| j.dofs.len()).sum::<usize>()
        + 2 * ARM_JOINTS.iter().map(|j| j.dofs.len()).sum::<usize>()
        + 2 * LEG_JOINTS.iter().map(|j| j.dofs.len()).sum::<usize>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dof_table_is_consistent() {
        assert_eq!(actuated_dof_count(), 46);
        for j in MIDLINE_JOINTS.iter().chain(&ARM_JOINTS).chain(&LEG_JOINTS) {
            for d in j.dofs {
                assert!(d.lower_deg < d.upper_deg, "{}_{}", j.name, d.suffix);
                assert!(
                    d.lower_deg <= d.neutral_deg && d.neutral_deg <= d.upper_deg,
                    "{}_{} neutral outside range",
                    j.name,
                    d.suffix
                );
                assert!(d.tau_ref > 0.0 && d.velocity_max > 0.0);
                let n: f64 = d.axis.iter().map(|a| a * a).sum();
                assert!((n - 1.0).abs() < 1e-15);
            }
        }
    }
}
