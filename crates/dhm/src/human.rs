//! Building the scaled human [`Model`] from a [`Morphology`].
//!
//! Geometry (N-pose frame: x forward, y left, z up; every body frame is parallel to the
//! world at zero joint angles and sits at the body's proximal joint centre, except the
//! pelvis whose frame is at its centre of mass):
//!
//! * Vertical chain (head + neck, the three trunk parts, thigh, shank) uses de Leva's
//!   lengths multiplied by one **stature correction** factor k so that the standing vertex
//!   is exactly at the stature H: de Leva's segment lengths plus the ankle height
//!   [`ANKLE_HEIGHT`]·H do not add up to the stature (k = 1.026 male, 1.059 female).
//!   Arms, hands and feet use de Leva's lengths unchanged.
//! * Segment masses are de Leva's fractions of BMI·H²; the neck, clavicles and toes, which
//!   de Leva does not separate, are split off their parent segment with the fractions
//!   below, keeping the combined segment's mass and centre of mass exactly.
//! * Rotational inertias: m·(r·L)² with de Leva's radii of gyration about the sagittal (x),
//!   transverse (y) and longitudinal axes; simple solid shapes for the split-off parts.
//! * Widths (hip and shoulder joint spacing, foot breadth, eye position) are fractions of
//!   stature from standard anthropometric proportions (Drillis & Contini 1966; Winter,
//!   *Biomechanics and Motor Control of Human Movement*, 4th ed., Fig. 4.1).
//! * Collision shapes are sized from each segment's volume, mass / density, with the
//!   BMI-dependent density of [`crate::anthropometry::body_density`]: a higher BMI gives a
//!   thicker trunk and thicker limbs at the same segment lengths.

use nalgebra::{DVector, Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::algorithms::kinematics::{forward_kinematics, frame_placement};
use crate::anthropometry::{SegmentParameters, SegmentTable, body_density, de_leva};
use crate::data::Data;
use crate::model::{
    Body, CollisionShape, Dof, Frame, Inertia, Joint, Link, Model, Shape, Side, SoleGeometry,
};
use crate::morphology::{Morphology, MorphologyError};
use crate::skeleton::{
    ARM_JOINTS, JointSpec, LEG_JOINTS, MIDLINE_JOINTS, Region, Segment, mirror_axis,
};
use crate::strength::torque_scale;

/// Ankle joint height above the sole, fraction of stature (Winter 2009, Fig. 4.1: 0.039).
pub const ANKLE_HEIGHT: f64 = 0.039;
/// Neck (C7 → C1) share of de Leva's head + neck length.
pub const NECK_LENGTH_SHARE: f64 = 0.45;
/// Neck share of de Leva's head + neck mass.
pub const NECK_MASS_SHARE: f64 = 0.15;
/// Mass of each clavicle / shoulder-girdle body, fraction of body mass (taken from the
/// upper trunk).
pub const CLAVICLE_MASS: f64 = 0.005;
/// Toes length share of the foot length (metatarsophalangeal joint → toe tip).
pub const TOES_LENGTH_SHARE: f64 = 0.22;
/// Toes share of the foot mass.
pub const TOES_MASS_SHARE: f64 = 0.10;
/// Gap between the toes' collision box and the ground when the sole is flat [m]. The
/// controller's contact model is the foot sole alone ([method §5.3](../../../docs/method.md#53-constraints): CoP inside each sole);
/// toes resting on the ground would carry load the QP does not know about (measured in
/// Rapier: 30–40 rad/s² of toe acceleration the QP cannot explain), so they touch it
/// only when the foot rolls forward by more than ≈ 1°.
pub const TOES_GROUND_CLEARANCE: f64 = 0.003;
/// Heel behind the ankle joint, share of foot length.
pub const HEEL_SHARE: f64 = 0.20;
/// Half the distance between the hip joint centres, fraction of stature.
pub const HIP_HALF_SPACING: f64 = 0.0485;
/// Half the distance between the shoulder joint centres, fraction of stature.
pub const SHOULDER_HALF_SPACING: f64 = 0.10;
/// Shoulder joint centres below the C7 (cervicale) level, fraction of stature.
pub const SHOULDER_BELOW_C7: f64 = 0.065;
/// Sternoclavicular joints: forward of the trunk axis, lateral, below C7 (fractions of H).
pub const STERNOCLAVICULAR_OFFSET: [f64; 3] = [0.03, 0.012, 0.045];
/// Foot breadth, fraction of stature (Drillis & Contini 1966: 0.055).
pub const FOOT_BREADTH: f64 = 0.055;
/// Grip centre offset towards the palm, fraction of stature.
pub const GRIP_PALM_OFFSET: f64 = 0.012;
/// Eyes (gaze frame) relative to the C1 joint: forward and up, fractions of stature.
pub const EYES_FROM_C1: [f64; 2] = [0.05, 0.01];
/// Trunk boxes: depth / width ratio of pelvis, abdomen, thorax.
pub const TRUNK_DEPTH_RATIO: [f64; 3] = [0.65, 0.70, 0.65];

fn t(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

fn diag(x: f64, y: f64, z: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(x, y, z))
}

/// de Leva inertia of a segment whose long axis is the body z axis.
fn leva_inertia(mass: f64, com: Vector3<f64>, p: &SegmentParameters, length: f64) -> Inertia {
    let i = |r: f64| mass * (r * length).powi(2);
    Inertia {
        mass,
        com,
        inertia: diag(i(p.r_sagittal), i(p.r_transverse), i(p.r_longitudinal)),
    }
}

/// Solid cylinder of radius r and length l along `axis` (unit, body frame), centred at com.
fn cylinder_inertia(mass: f64, com: Vector3<f64>, r: f64, l: f64, axis: Vector3<f64>) -> Inertia {
    let il = 0.5 * mass * r * r;
    let ip = mass * (3.0 * r * r + l * l) / 12.0;
    let a = axis.normalize();
    Inertia {
        mass,
        com,
        inertia: Matrix3::identity() * ip + a * a.transpose() * (il - ip),
    }
}

fn box_inertia(mass: f64, com: Vector3<f64>, e: Vector3<f64>) -> Inertia {
    let f = mass / 12.0;
    Inertia {
        mass,
        com,
        inertia: diag(
            f * (e.y * e.y + e.z * e.z),
            f * (e.x * e.x + e.z * e.z),
            f * (e.x * e.x + e.y * e.y),
        ),
    }
}

/// Capsule from point a to point b (body frame) whose volume-equivalent cylinder of length
/// |b − a| holds `volume`.
fn capsule_between(a: Vector3<f64>, b: Vector3<f64>, volume: f64) -> CollisionShape {
    let d = b - a;
    let l = d.norm();
    let r = (volume / (std::f64::consts::PI * l)).sqrt();
    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &d)
        .unwrap_or_else(UnitQuaternion::identity);
    CollisionShape {
        shape: Shape::Capsule {
            radius: r,
            half_length: (0.5 * l - r).max(0.1 * l),
        },
        placement: Isometry3::from_parts(Translation3::from((a + b) * 0.5), rot),
    }
}

fn boxed(center: Vector3<f64>, half: Vector3<f64>) -> CollisionShape {
    CollisionShape {
        shape: Shape::Box { half_extents: half },
        placement: t(center.x, center.y, center.z),
    }
}

/// Trunk box of length `l` from z0 to z0 + l (body frame), width from the volume.
fn trunk_box(z0: f64, l: f64, volume: f64, depth_ratio: f64) -> CollisionShape {
    let w = (volume / (depth_ratio * l)).sqrt();
    boxed(
        Vector3::new(0.0, 0.0, z0 + 0.5 * l),
        Vector3::new(0.5 * depth_ratio * w, 0.5 * w, 0.5 * l),
    )
}

struct BodyDef {
    segment: Segment,
    side: Side,
    inertia: Inertia,
    length: f64,
    collision: Vec<CollisionShape>,
}

#[derive(Default)]
struct Builder {
    links: Vec<Link>,
    dofs: Vec<Dof>,
    joints: Vec<Joint>,
    bodies: Vec<Body>,
    frames: Vec<Frame>,
    neutral: Vec<f64>,
}

impl Builder {
    fn add_body_frame(&mut self, body: usize) {
        let b = &self.bodies[body];
        self.frames.push(Frame {
            name: b.name.clone(),
            link: b.link,
            placement: Isometry3::identity(),
        });
    }

    fn add_frame(&mut self, name: &str, body: usize, placement: Isometry3<f64>) {
        let link = self.bodies[body].link;
        self.frames.push(Frame {
            name: name.to_string(),
            link,
            placement,
        });
    }

    /// Adds an anatomical joint and its child body; returns the child body index.
    fn add_joint(
        &mut self,
        spec: &JointSpec,
        side: Side,
        parent_body: usize,
        origin: Vector3<f64>,
        child: BodyDef,
        morph: &Morphology,
    ) -> usize {
        let joint_name = format!("{}{}", side.prefix(), spec.name);
        let child_name = format!("{}{}", child.side.prefix(), child.segment.name());
        let region = match (spec.region, side) {
            (Region::LeftArm, Side::Right) => Region::RightArm,
            (r, _) => r,
        };
        let scale = torque_scale(morph, region);
        let joint_index = self.joints.len();
        let mut parent_link = self.bodies[parent_body].link;
        let mut dof_ids = Vec::new();
        for (k, d) in spec.dofs.iter().enumerate() {
            let last = k + 1 == spec.dofs.len();
            let axis = if side == Side::Right {
                mirror_axis(d.axis)
            } else {
                d.axis
            };
            let dof_name = format!("{joint_name}_{}", d.suffix);
            let link_id = self.links.len();
            let dof_id = self.dofs.len();
            self.links.push(Link {
                name: if last {
                    child_name.clone()
                } else {
                    format!("{dof_name}_link")
                },
                parent: Some(parent_link),
                placement: if k == 0 {
                    t(origin.x, origin.y, origin.z)
                } else {
                    Isometry3::identity()
                },
                axis: Vector3::new(axis[0], axis[1], axis[2]),
                inertia: if last { child.inertia } else { Inertia::zero() },
                dof: Some(dof_id),
            });
            self.dofs.push(Dof {
                name: dof_name,
                link: link_id,
                joint: joint_index,
                idx_q: 7 + dof_id,
                idx_v: 6 + dof_id,
                lower: d.lower_deg.to_radians(),
                upper: d.upper_deg.to_radians(),
                velocity_max: d.velocity_max,
                tau_max: d.tau_ref * scale,
                region: Some(region),
            });
            self.neutral.push(d.neutral_deg.to_radians());
            dof_ids.push(dof_id);
            parent_link = link_id;
        }
        let body = self.bodies.len();
        self.bodies.push(Body {
            name: child_name,
            segment: Some(child.segment),
            side: child.side,
            link: parent_link,
            length: child.length,
            collision: child.collision,
        });
        self.joints.push(Joint {
            name: joint_name,
            parent_body,
            child_body: body,
            dofs: dof_ids,
        });
        self.add_body_frame(body);
        body
    }
}

/// The scale of one morphology: stature, body mass, density and de Leva's segments turned
/// into lengths [m] (vertical chain with the stature correction, see the module
/// documentation).
struct Dimensions {
    morph: Morphology,
    /// Stature H [m].
    h: f64,
    /// Body mass renormalised by de Leva's mass fractions [kg].
    mass: f64,
    /// Body density [kg/m³].
    rho: f64,
    tab: &'static SegmentTable,
    l_hn: f64,
    l_upt: f64,
    l_mpt: f64,
    l_lpt: f64,
    l_th: f64,
    l_sh: f64,
    l_ua: f64,
    l_fa: f64,
    l_hand: f64,
    l_foot: f64,
    /// Ankle joint height above the sole [m].
    h_a: f64,
}

impl Dimensions {
    fn new(morph: &Morphology) -> Self {
        let h = morph.height_m;
        // de Leva's female fractions sum to 0.9999: renormalise so the segments add up to BMI·H².
        let mass = morph.mass_kg() / de_leva(morph.sex).total_mass_fraction();
        let rho = body_density(morph.bmi, morph.sex);
        let tab = de_leva(morph.sex);
        let vertical = tab.head_neck.length
            + tab.upper_trunk.length
            + tab.middle_trunk.length
            + tab.lower_trunk.length
            + tab.thigh.length
            + tab.shank.length;
        let k = (1.0 - ANKLE_HEIGHT) / vertical;
        let lv = |p: &SegmentParameters| k * p.length * h;
        let ln = |p: &SegmentParameters| p.length * h;
        Dimensions {
            morph: *morph,
            h,
            mass,
            rho,
            tab,
            l_hn: lv(&tab.head_neck),
            l_upt: lv(&tab.upper_trunk),
            l_mpt: lv(&tab.middle_trunk),
            l_lpt: lv(&tab.lower_trunk),
            l_th: lv(&tab.thigh),
            l_sh: lv(&tab.shank),
            l_ua: ln(&tab.upper_arm),
            l_fa: ln(&tab.forearm),
            l_hand: ln(&tab.hand),
            l_foot: ln(&tab.foot),
            h_a: ANKLE_HEIGHT * h,
        }
    }

    /// Omphalion (L5S1 joint) above the pelvis centre of mass.
    fn z_omph(&self) -> f64 {
        self.tab.lower_trunk.com * self.l_lpt
    }

    /// Mid-hip joint centre relative to the pelvis centre of mass (negative: below).
    fn z_midh(&self) -> f64 {
        self.z_omph() - self.l_lpt
    }

    /// Sternoclavicular joint of side sign `s` (+1 left, −1 right), thorax frame.
    fn sternoclavicular(&self, s: f64) -> Vector3<f64> {
        let h = self.h;
        Vector3::new(
            STERNOCLAVICULAR_OFFSET[0] * h,
            s * STERNOCLAVICULAR_OFFSET[1] * h,
            self.l_upt - STERNOCLAVICULAR_OFFSET[2] * h,
        )
    }

    /// Shoulder joint centre of side sign `s`, thorax frame.
    fn shoulder_centre(&self, s: f64) -> Vector3<f64> {
        let h = self.h;
        Vector3::new(
            0.0,
            s * SHOULDER_HALF_SPACING * h,
            self.l_upt - SHOULDER_BELOW_C7 * h,
        )
    }

    /// Clavicle centre of mass of side sign `s` (middle of its two joints), thorax frame.
    fn clavicle_com(&self, s: f64) -> Vector3<f64> {
        (self.sternoclavicular(s) + self.shoulder_centre(s)) * 0.5
    }

    /// A limb segment hanging along −z from its proximal joint: de Leva's mass, CoM and
    /// inertia over length `l`, a capsule of the segment's volume down to `extent`.
    fn limb(
        &self,
        segment: Segment,
        side: Side,
        p: &SegmentParameters,
        l: f64,
        extent: f64,
    ) -> BodyDef {
        let z = Vector3::z();
        let m = p.mass * self.mass;
        BodyDef {
            segment,
            side,
            inertia: leva_inertia(m, -z * (p.com * l), p, l),
            length: l,
            collision: vec![capsule_between(Vector3::zeros(), -z * extent, m / self.rho)],
        }
    }
}

/// The foot's landmarks in the foot frame (at the ankle joint centre) [m].
struct FootGeometry {
    width: f64,
    x_heel: f64,
    l_toes: f64,
    x_mtp: f64,
    /// Metatarsophalangeal (toe) joint.
    mtp: Vector3<f64>,
    /// Centre of the heel-to-metatarsal sole rectangle, on the sole plane.
    sole_center: Vector3<f64>,
}

impl FootGeometry {
    fn new(dim: &Dimensions) -> Self {
        let (h, l_foot, h_a) = (dim.h, dim.l_foot, dim.h_a);
        let x_heel = -HEEL_SHARE * l_foot;
        let l_toes = TOES_LENGTH_SHARE * l_foot;
        let x_tip = x_heel + l_foot;
        let x_mtp = x_tip - l_toes;
        FootGeometry {
            width: FOOT_BREADTH * h,
            x_heel,
            l_toes,
            x_mtp,
            mtp: Vector3::new(x_mtp, 0.0, -0.7 * h_a),
            sole_center: Vector3::new(0.5 * (x_heel + x_mtp), 0.0, -h_a),
        }
    }
}

/// The pelvis (lower trunk), root link and body 0, frame at its centre of mass.
fn add_pelvis(b: &mut Builder, dim: &Dimensions) -> usize {
    let (tab, l_lpt) = (dim.tab, dim.l_lpt);
    let m_lpt = tab.lower_trunk.mass * dim.mass;
    b.links.push(Link {
        name: "pelvis".into(),
        parent: None,
        placement: Isometry3::identity(),
        axis: Vector3::z(),
        inertia: leva_inertia(m_lpt, Vector3::zeros(), &tab.lower_trunk, l_lpt),
        dof: None,
    });
    b.bodies.push(Body {
        name: "pelvis".into(),
        segment: Some(Segment::Pelvis),
        side: Side::Midline,
        link: 0,
        length: l_lpt,
        collision: vec![trunk_box(
            dim.z_midh(),
            l_lpt,
            m_lpt / dim.rho,
            TRUNK_DEPTH_RATIO[0],
        )],
    });
    b.add_body_frame(0);
    0
}

/// Abdomen and thorax above the pelvis; returns the thorax body.
fn add_trunk(b: &mut Builder, dim: &Dimensions, pelvis: usize) -> usize {
    let (tab, mass, rho, z) = (dim.tab, dim.mass, dim.rho, Vector3::z());
    let (l_mpt, l_upt) = (dim.l_mpt, dim.l_upt);
    // Abdomen (middle trunk), frame at the L5S1 joint (omphalion level).
    let m_mpt = tab.middle_trunk.mass * mass;
    let abdomen = b.add_joint(
        &MIDLINE_JOINTS[0],
        Side::Midline,
        pelvis,
        Vector3::new(0.0, 0.0, dim.z_omph()),
        BodyDef {
            segment: Segment::Abdomen,
            side: Side::Midline,
            inertia: leva_inertia(
                m_mpt,
                z * ((1.0 - tab.middle_trunk.com) * l_mpt),
                &tab.middle_trunk,
                l_mpt,
            ),
            length: l_mpt,
            collision: vec![trunk_box(0.0, l_mpt, m_mpt / rho, TRUNK_DEPTH_RATIO[1])],
        },
        &dim.morph,
    );
    // Thorax (upper trunk less the clavicles), frame at T12L1 (xiphoid level).
    let m_upt = tab.upper_trunk.mass * mass;
    let m_cl = CLAVICLE_MASS * mass;
    let upt_com = z * ((1.0 - tab.upper_trunk.com) * l_upt);
    let thorax_com = (upt_com * m_upt - (dim.clavicle_com(1.0) + dim.clavicle_com(-1.0)) * m_cl)
        / (m_upt - 2.0 * m_cl);
    b.add_joint(
        &MIDLINE_JOINTS[1],
        Side::Midline,
        abdomen,
        Vector3::new(0.0, 0.0, l_mpt),
        BodyDef {
            segment: Segment::Thorax,
            side: Side::Midline,
            inertia: leva_inertia(m_upt - 2.0 * m_cl, thorax_com, &tab.upper_trunk, l_upt),
            length: l_upt,
            collision: vec![trunk_box(0.0, l_upt, m_upt / rho, TRUNK_DEPTH_RATIO[2])],
        },
        &dim.morph,
    )
}

/// Neck and head, split from de Leva's head + neck keeping its centre of mass, and the
/// `gaze` and `vertex` frames.
fn add_neck_and_head(b: &mut Builder, dim: &Dimensions, thorax: usize) {
    let (tab, h, rho, z) = (dim.tab, dim.h, dim.rho, Vector3::z());
    let l_hn = dim.l_hn;
    let m_hn = tab.head_neck.mass * dim.mass;
    let (m_neck, m_head) = (NECK_MASS_SHARE * m_hn, (1.0 - NECK_MASS_SHARE) * m_hn);
    let l_neck = NECK_LENGTH_SHARE * l_hn;
    let l_head = l_hn - l_neck;
    let neck_volume = m_neck / rho;
    let r_neck = (neck_volume / (std::f64::consts::PI * l_neck)).sqrt();
    let neck = b.add_joint(
        &MIDLINE_JOINTS[2],
        Side::Midline,
        thorax,
        Vector3::new(0.0, 0.0, dim.l_upt),
        BodyDef {
            segment: Segment::Neck,
            side: Side::Midline,
            inertia: cylinder_inertia(m_neck, z * (0.5 * l_neck), r_neck, l_neck, z),
            length: l_neck,
            collision: vec![capsule_between(Vector3::zeros(), z * l_neck, neck_volume)],
        },
        &dim.morph,
    );
    // Head CoM from the vertex so that the combined CoM is de Leva's.
    let neck_com_from_vertex = l_head + 0.5 * l_neck;
    let head_com_from_vertex = (tab.head_neck.com * l_hn - NECK_MASS_SHARE * neck_com_from_vertex)
        / (1.0 - NECK_MASS_SHARE);
    let head_com = z * (l_head - head_com_from_vertex);
    let r_head = (3.0 * (m_head / rho) / (4.0 * std::f64::consts::PI)).cbrt();
    let head = b.add_joint(
        &MIDLINE_JOINTS[3],
        Side::Midline,
        neck,
        Vector3::new(0.0, 0.0, l_neck),
        BodyDef {
            segment: Segment::Head,
            side: Side::Midline,
            inertia: leva_inertia(m_head, head_com, &tab.head_neck, l_hn),
            length: l_head,
            collision: vec![CollisionShape {
                shape: Shape::Sphere { radius: r_head },
                placement: t(0.0, 0.0, head_com.z),
            }],
        },
        &dim.morph,
    );
    b.add_frame(
        "gaze",
        head,
        t(EYES_FROM_C1[0] * h, 0.0, EYES_FROM_C1[1] * h),
    );
    b.add_frame("vertex", head, t(0.0, 0.0, l_head));
}

/// One arm (side sign `s`: +1 left, −1 right) on the thorax: clavicle, upper arm,
/// forearm, hand, and its grip frame.
fn add_arm(b: &mut Builder, dim: &Dimensions, thorax: usize, side: Side, s: f64) {
    let (tab, h, z) = (dim.tab, dim.h, Vector3::z());
    let (l_ua, l_fa, l_hand) = (dim.l_ua, dim.l_fa, dim.l_hand);
    let m_cl = CLAVICLE_MASS * dim.mass;
    let sc = dim.sternoclavicular(s);
    let cl_vec = dim.shoulder_centre(s) - sc;
    let clavicle = b.add_joint(
        &ARM_JOINTS[0],
        side,
        thorax,
        sc,
        BodyDef {
            segment: Segment::Clavicle,
            side,
            inertia: cylinder_inertia(m_cl, cl_vec * 0.5, 0.02 * h, cl_vec.norm(), cl_vec),
            length: cl_vec.norm(),
            collision: vec![capsule_between(Vector3::zeros(), cl_vec, m_cl / dim.rho)],
        },
        &dim.morph,
    );
    let upper_arm = dim.limb(Segment::UpperArm, side, &tab.upper_arm, l_ua, l_ua);
    let ua = b.add_joint(
        &ARM_JOINTS[1],
        side,
        clavicle,
        cl_vec,
        upper_arm,
        &dim.morph,
    );
    let forearm = dim.limb(Segment::Forearm, side, &tab.forearm, l_fa, l_fa);
    let fa = b.add_joint(&ARM_JOINTS[2], side, ua, -z * l_ua, forearm, &dim.morph);
    // The hand's capsule runs to the fingertips (about twice wrist → 3rd metacarpale).
    let hand_def = dim.limb(Segment::Hand, side, &tab.hand, l_hand, 2.0 * l_hand);
    let hand = b.add_joint(&ARM_JOINTS[3], side, fa, -z * l_fa, hand_def, &dim.morph);
    b.add_frame(
        &format!("{}grip", side.prefix()),
        hand,
        t(0.0, -s * GRIP_PALM_OFFSET * h, -tab.hand.com * l_hand),
    );
}

/// The foot and toes bodies of one side: de Leva's foot mass and CoM (along the sole,
/// 0.4·ankle height up) kept by the pair; the foot's box is the sole, the toes' box
/// clears the ground by [`TOES_GROUND_CLEARANCE`].
fn foot_and_toes(dim: &Dimensions, foot: &FootGeometry, side: Side) -> (BodyDef, BodyDef) {
    let (tab, l_foot, h_a, z) = (dim.tab, dim.l_foot, dim.h_a, Vector3::z());
    let (x_heel, x_mtp, l_toes, mtp) = (foot.x_heel, foot.x_mtp, foot.l_toes, foot.mtp);
    let m_foot_all = tab.foot.mass * dim.mass;
    let m_toes = TOES_MASS_SHARE * m_foot_all;
    let m_foot = m_foot_all - m_toes;
    let foot_com_all = Vector3::new(x_heel + tab.foot.com * l_foot, 0.0, -0.6 * h_a);
    let toes_com = Vector3::new(x_mtp + 0.5 * l_toes, 0.0, -0.85 * h_a);
    let foot_com = (foot_com_all * m_foot_all - toes_com * m_toes) / m_foot;
    let i = |r: f64| m_foot * (r * l_foot).powi(2);
    let foot_inertia = Inertia {
        mass: m_foot,
        com: foot_com,
        inertia: diag(
            i(tab.foot.r_longitudinal),
            i(tab.foot.r_transverse),
            i(tab.foot.r_sagittal),
        ),
    };
    let sole_half = Vector3::new(0.5 * (x_mtp - x_heel), 0.5 * foot.width, 0.3 * h_a);
    let foot_def = BodyDef {
        segment: Segment::Foot,
        side,
        inertia: foot_inertia,
        length: l_foot - l_toes,
        collision: vec![boxed(foot.sole_center + z * sole_half.z, sole_half)],
    };
    let toes_half = Vector3::new(0.5 * l_toes, 0.5 * foot.width, 0.15 * h_a);
    let toes_center_in_toes = Vector3::new(
        0.5 * l_toes,
        0.0,
        -h_a + toes_half.z + TOES_GROUND_CLEARANCE - mtp.z,
    );
    let toes_def = BodyDef {
        segment: Segment::Toes,
        side,
        inertia: box_inertia(m_toes, toes_com - mtp, toes_half * 2.0),
        length: l_toes,
        collision: vec![boxed(toes_center_in_toes, toes_half)],
    };
    (foot_def, toes_def)
}

/// One leg (side sign `s`: +1 left, −1 right) on the pelvis: thigh, shank, foot, toes,
/// and its sole frame.
fn add_leg(
    b: &mut Builder,
    dim: &Dimensions,
    foot: &FootGeometry,
    pelvis: usize,
    side: Side,
    s: f64,
) {
    let (tab, morph, z) = (dim.tab, &dim.morph, Vector3::z());
    let (l_th, l_sh) = (dim.l_th, dim.l_sh);
    let hip = Vector3::new(0.0, s * HIP_HALF_SPACING * dim.h, dim.z_midh());
    let thigh_def = dim.limb(Segment::Thigh, side, &tab.thigh, l_th, l_th);
    let thigh = b.add_joint(&LEG_JOINTS[0], side, pelvis, hip, thigh_def, morph);
    let shank_def = dim.limb(Segment::Shank, side, &tab.shank, l_sh, l_sh);
    let shank = b.add_joint(&LEG_JOINTS[1], side, thigh, -z * l_th, shank_def, morph);
    let (foot_def, toes_def) = foot_and_toes(dim, foot, side);
    let foot_body = b.add_joint(&LEG_JOINTS[2], side, shank, -z * l_sh, foot_def, morph);
    b.add_joint(&LEG_JOINTS[3], side, foot_body, foot.mtp, toes_def, morph);
    let c = foot.sole_center;
    b.add_frame(
        &format!("{}sole", side.prefix()),
        foot_body,
        t(c.x, c.y, c.z),
    );
}

/// The model of the built tree, with the neutral configuration of the joints and the
/// pelvis at the world origin (identity orientation).
fn assemble(b: Builder, dim: &Dimensions, foot: &FootGeometry) -> Model {
    let mut neutral = vec![0.0; 7];
    neutral[6] = 1.0; // identity quaternion (x, y, z, w)
    neutral.extend_from_slice(&b.neutral);
    let morph = &dim.morph;
    Model {
        name: format!(
            "wsm_human_{}_{:.2}m_bmi{:.1}",
            match morph.sex {
                crate::Sex::Male => "male",
                crate::Sex::Female => "female",
            },
            dim.h,
            morph.bmi
        ),
        morphology: Some(*morph),
        links: b.links,
        dofs: b.dofs,
        joints: b.joints,
        bodies: b.bodies,
        frames: b.frames,
        gravity: Vector3::new(0.0, 0.0, -9.81),
        neutral: DVector::from_vec(neutral),
        sole: Some(SoleGeometry {
            length: foot.x_mtp - foot.x_heel,
            width: foot.width,
        }),
    }
}

/// Stands the N-pose on the ground: soles at z = 0, feet midpoint under the pelvis origin
/// (moves the pelvis of the neutral configuration).
fn stand_on_ground(model: &mut Model) {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &model.neutral);
    let l = model.frame_id("left_sole").expect("left_sole");
    let r = model.frame_id("right_sole").expect("right_sole");
    let pl = frame_placement(model, &data, l).translation.vector;
    let pr = frame_placement(model, &data, r).translation.vector;
    let mid = (pl + pr) * 0.5;
    model.neutral[0] = -mid.x;
    model.neutral[1] = -mid.y;
    model.neutral[2] = -mid.z;
}

/// Builds the scaled 21-body, 46-DoF human of a morphology, standing in the N-pose with
/// both soles flat on the ground plane z = 0 at the world origin (feet midpoint under the
/// pelvis).
pub fn build_human(morph: &Morphology) -> Result<Model, MorphologyError> {
    morph.validate()?;
    let dim = Dimensions::new(morph);
    let foot = FootGeometry::new(&dim);
    let mut b = Builder::default();
    let pelvis = add_pelvis(&mut b, &dim);
    let thorax = add_trunk(&mut b, &dim, pelvis);
    add_neck_and_head(&mut b, &dim, thorax);
    for (side, s) in [(Side::Left, 1.0), (Side::Right, -1.0)] {
        add_arm(&mut b, &dim, thorax, side, s);
    }
    for (side, s) in [(Side::Left, 1.0), (Side::Right, -1.0)] {
        add_leg(&mut b, &dim, &foot, pelvis, side, s);
    }
    let mut model = assemble(b, &dim, &foot);
    stand_on_ground(&mut model);
    debug_assert!(model.check().is_ok(), "{:?}", model.check());
    Ok(model)
}
