//! Joint torque capacities τ_max, scaled from the reference table of
//! [`crate::skeleton`] to a morphology.
//!
//! τ_max = τ_ref · (H / H_ref) · (1 + β·(BMI − BMI_ref)) · s(sex, region)
//!
//! * **Height**, linear at a given BMI ([method §2.6](../../../docs/method.md#26-joint-torque-capacities): the fat-free-mass proportion is constant at
//!   a given BMI, and torque is taken proportional to stature).
//! * **BMI**, linear with slope β = [`BMI_SLOPE`] = 0.015 /(kg/m²): +16.5 % absolute torque
//!   from BMI 22 to 33, within the +0–30 % reported for obese vs lean adults (Hulens et al.
//!   2001, Int. J. Obes. 25:676; Lafortuna et al. 2005, Eur. J. Appl. Physiol.; Koushyar et
//!   al. 2017, J. Appl. Biomech.): obese workers are stronger in absolute terms, much less
//!   than in proportion to their mass. Below BMI 22 the same line applies (−9 % at BMI 16).
//! * **Sex**: women's peak torques relative to men's, by region (Miller et al. 1993, Eur.
//!   J. Appl. Physiol. 66:254: about 52 % upper body and 66 % lower body; trunk and neck
//!   taken as 60 %): [`female_factor`].

use crate::morphology::{Morphology, Sex};
use crate::skeleton::Region;

/// Stature of the reference torque table [m].
pub const REFERENCE_HEIGHT_M: f64 = 1.75;
/// BMI of the reference torque table [kg/m²].
pub const REFERENCE_BMI: f64 = 22.0;
/// Relative change of torque capacity per BMI unit [1/(kg/m²)].
pub const BMI_SLOPE: f64 = 0.015;

/// Women's torque capacity relative to men's, for a body region.
pub fn female_factor(region: Region) -> f64 {
    match region {
        Region::LeftArm | Region::RightArm => 0.52,
        Region::Legs => 0.66,
        Region::Torso | Region::Neck => 0.60,
    }
}

/// Multiplier from the reference table to this morphology, for a region.
pub fn torque_scale(m: &Morphology, region: Region) -> f64 {
    let sex = match m.sex {
        Sex::Male => 1.0,
        Sex::Female => female_factor(region),
    };
    (m.height_m / REFERENCE_HEIGHT_M) * (1.0 + BMI_SLOPE * (m.bmi - REFERENCE_BMI)) * sex
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_is_monotone_and_bounded() {
        let a = Morphology::new(1.75, 22.0, Sex::Male).unwrap();
        let b = Morphology::new(1.75, 33.0, Sex::Male).unwrap();
        let c = Morphology::new(1.95, 22.0, Sex::Male).unwrap();
        let s0 = torque_scale(&a, Region::Legs);
        assert!((s0 - 1.0).abs() < 1e-15);
        let gain = torque_scale(&b, Region::Legs) / s0 - 1.0;
        assert!(gain > 0.0 && gain < 0.30);
        assert!(torque_scale(&c, Region::Legs) > s0);
    }
}
