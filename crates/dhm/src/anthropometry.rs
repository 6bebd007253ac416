//! Anthropometric data tables, each with its source.
//!
//! * [`DE_LEVA_MALE`] / [`DE_LEVA_FEMALE`]: de Leva, P. (1996). *Adjustments to
//!   Zatsiorsky-Seluyanov's segment inertia parameters.* Journal of Biomechanics 29(9),
//!   1223–1230, **Table 4**. Lengths are the reference subjects' segment lengths divided by
//!   their stature (1741 mm male, 1735 mm female); masses are fractions of body mass; centre
//!   of mass positions are fractions of the segment length from the proximal end point
//!   (the origin in de Leva's table); radii of gyration are fractions of segment length
//!   about the sagittal (antero-posterior), transverse (medio-lateral) and longitudinal axes.
//! * [`body_density`]: Deurenberg, Weststrate & Seidell (1991) body-fat percentage from
//!   BMI, converted to whole-body density with Siri's (1961) two-compartment equation.

use crate::morphology::Sex;

/// One row of de Leva's Table 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentParameters {
    /// Segment length as a fraction of stature (end point to end point).
    pub length: f64,
    /// Segment mass as a fraction of body mass.
    pub mass: f64,
    /// Centre of mass from the proximal end point, as a fraction of segment length.
    pub com: f64,
    /// Radius of gyration about the sagittal (antero-posterior) axis, fraction of length.
    pub r_sagittal: f64,
    /// Radius of gyration about the transverse (medio-lateral) axis, fraction of length.
    pub r_transverse: f64,
    /// Radius of gyration about the longitudinal axis, fraction of length.
    pub r_longitudinal: f64,
}

/// De Leva's segments, in the order of the fields of [`SegmentTable`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentTable {
    /// Reference stature of the subjects [mm].
    pub stature_mm: f64,
    /// Head + neck, vertex (VERT) → 7th cervical vertebra (CERV).
    pub head_neck: SegmentParameters,
    /// Upper trunk, CERV → xiphoid process (XYPH).
    pub upper_trunk: SegmentParameters,
    /// Middle trunk, XYPH → omphalion (OMPH).
    pub middle_trunk: SegmentParameters,
    /// Lower trunk, OMPH → mid-hip joint centre (MIDH).
    pub lower_trunk: SegmentParameters,
    /// Upper arm, shoulder joint centre → elbow joint centre.
    pub upper_arm: SegmentParameters,
    /// Forearm, elbow joint centre → stylion (wrist joint centre).
    pub forearm: SegmentParameters,
    /// Hand, wrist joint centre → 3rd metacarpale.
    pub hand: SegmentParameters,
    /// Thigh, hip joint centre → knee joint centre.
    pub thigh: SegmentParameters,
    /// Shank, knee joint centre → lateral malleolus.
    pub shank: SegmentParameters,
    /// Foot, heel → tip of the longest toe.
    pub foot: SegmentParameters,
}

const fn seg(
    len_mm: f64,
    stature_mm: f64,
    mass_pct: f64,
    com_pct: f64,
    rs: f64,
    rt: f64,
    rl: f64,
) -> SegmentParameters {
    SegmentParameters {
        length: len_mm / stature_mm,
        mass: mass_pct / 100.0,
        com: com_pct / 100.0,
        r_sagittal: rs / 100.0,
        r_transverse: rt / 100.0,
        r_longitudinal: rl / 100.0,
    }
}

/// de Leva (1996) Table 4, males (stature 1741 mm, mass 73.0 kg).
pub const DE_LEVA_MALE: SegmentTable = SegmentTable {
    stature_mm: 1741.0,
    head_neck: seg(242.9, 1741.0, 6.94, 50.02, 30.3, 31.5, 26.1),
    upper_trunk: seg(170.7, 1741.0, 15.96, 50.66, 50.5, 32.0, 46.5),
    middle_trunk: seg(215.5, 1741.0, 16.33, 45.02, 48.2, 38.3, 46.8),
    lower_trunk: seg(145.7, 1741.0, 11.17, 61.15, 61.5, 55.1, 58.7),
    upper_arm: seg(281.7, 1741.0, 2.71, 57.72, 28.5, 26.9, 15.8),
    forearm: seg(268.9, 1741.0, 1.62, 45.74, 27.6, 26.5, 12.1),
    hand: seg(86.2, 1741.0, 0.61, 79.00, 62.8, 51.3, 40.1),
    thigh: seg(422.2, 1741.0, 14.16, 40.95, 32.9, 32.9, 14.9),
    shank: seg(434.0, 1741.0, 4.33, 44.59, 25.5, 24.9, 10.3),
    foot: seg(258.1, 1741.0, 1.37, 44.15, 25.7, 24.5, 12.4),
};

/// de Leva (1996) Table 4, females (stature 1735 mm, mass 61.9 kg).
pub const DE_LEVA_FEMALE: SegmentTable = SegmentTable {
    stature_mm: 1735.0,
    head_neck: seg(243.7, 1735.0, 6.68, 48.41, 27.1, 29.5, 26.1),
    upper_trunk: seg(142.5, 1735.0, 15.45, 50.50, 46.6, 31.4, 44.9),
    middle_trunk: seg(205.3, 1735.0, 14.65, 45.12, 43.3, 35.4, 41.5),
    lower_trunk: seg(181.5, 1735.0, 12.47, 49.20, 43.3, 40.2, 44.4),
    upper_arm: seg(275.1, 1735.0, 2.55, 57.54, 27.8, 26.0, 14.8),
    forearm: seg(264.3, 1735.0, 1.38, 45.59, 26.1, 25.7, 9.4),
    hand: seg(78.0, 1735.0, 0.56, 74.74, 53.1, 45.4, 33.5),
    thigh: seg(368.5, 1735.0, 14.78, 36.12, 36.9, 36.4, 16.2),
    shank: seg(432.3, 1735.0, 4.81, 44.16, 27.1, 26.7, 9.3),
    foot: seg(228.3, 1735.0, 1.29, 40.14, 29.9, 27.9, 13.9),
};

/// The de Leva table for a sex.
pub fn de_leva(sex: Sex) -> &'static SegmentTable {
    match sex {
        Sex::Male => &DE_LEVA_MALE,
        Sex::Female => &DE_LEVA_FEMALE,
    }
}

impl SegmentTable {
    /// Sum of all segment mass fractions (both sides counted): 1 up to table rounding.
    pub fn total_mass_fraction(&self) -> f64 {
        self.head_neck.mass
            + self.upper_trunk.mass
            + self.middle_trunk.mass
            + self.lower_trunk.mass
            + 2.0 * (self.upper_arm.mass + self.forearm.mass + self.hand.mass)
            + 2.0 * (self.thigh.mass + self.shank.mass + self.foot.mass)
    }
}

/// Age assumed in the body-fat estimate of [`body_density`] [years].
pub const REFERENCE_AGE_YEARS: f64 = 40.0;

/// Whole-body density [kg/m³] from BMI and sex.
///
/// Body fat % = 1.2·BMI + 0.23·age − 10.8·sex − 5.4 (Deurenberg et al. 1991, sex = 1 for
/// men, age [`REFERENCE_AGE_YEARS`]), density = 495 / (fat% + 450) g/cm³ (Siri 1961).
/// A BMI-22 man: ≈ 1.054 g/cm³; a BMI-34 man: ≈ 1.023 g/cm³.
pub fn body_density(bmi: f64, sex: Sex) -> f64 {
    let s = match sex {
        Sex::Male => 1.0,
        Sex::Female => 0.0,
    };
    let fat_pct = (1.2 * bmi + 0.23 * REFERENCE_AGE_YEARS - 10.8 * s - 5.4).clamp(3.0, 60.0);
    495.0 / (fat_pct + 450.0) * 1000.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_fractions_sum_to_one() {
        assert!((DE_LEVA_MALE.total_mass_fraction() - 1.0).abs() < 2e-4);
        assert!((DE_LEVA_FEMALE.total_mass_fraction() - 1.0).abs() < 2e-4);
    }

    #[test]
    fn spec_reference_values() {
        let m = &DE_LEVA_MALE;
        assert!((m.head_neck.length - 0.1395).abs() < 1e-4);
        assert!((m.upper_arm.length - 0.1618).abs() < 1e-4);
        assert!((m.thigh.length - 0.2425).abs() < 1e-4);
        assert!((m.foot.length - 0.1482).abs() < 1e-4);
    }

    #[test]
    fn density_decreases_with_bmi() {
        assert!(body_density(34.0, Sex::Male) < body_density(22.0, Sex::Male));
        assert!(body_density(22.0, Sex::Female) < body_density(22.0, Sex::Male));
    }
}
