//! A worker's morphology: stature, body-mass index and sex.

use serde::{Deserialize, Serialize};

/// Biological sex, selecting the anthropometric and strength tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    /// de Leva's male table, male strength table.
    #[default]
    Male,
    /// de Leva's female table, female strength factors.
    Female,
}

impl std::str::FromStr for Sex {
    type Err = MorphologyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "male" | "m" => Ok(Sex::Male),
            "female" | "f" => Ok(Sex::Female),
            _ => Err(MorphologyError::Sex(s.to_string())),
        }
    }
}

/// Lowest stature accepted [m]: the anthropometric tables are for adults.
pub const MIN_HEIGHT_M: f64 = 1.30;
/// Highest stature accepted [m].
pub const MAX_HEIGHT_M: f64 = 2.20;
/// Lowest BMI accepted [kg/m²].
pub const MIN_BMI: f64 = 14.0;
/// Highest BMI accepted [kg/m²].
pub const MAX_BMI: f64 = 50.0;

/// Why a morphology was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MorphologyError {
    /// Stature outside [`MIN_HEIGHT_M`, `MAX_HEIGHT_M`] or not finite.
    #[error(
        "height {0} m is outside the adult range {MIN_HEIGHT_M}–{MAX_HEIGHT_M} m covered by the anthropometric tables"
    )]
    Height(f64),
    /// BMI outside [`MIN_BMI`, `MAX_BMI`] or not finite.
    #[error(
        "BMI {0} kg/m² is outside the range {MIN_BMI}–{MAX_BMI} kg/m² covered by the mass and strength scaling"
    )]
    Bmi(f64),
    /// Unknown sex string.
    #[error("sex {0:?} is not one of \"male\", \"female\"")]
    Sex(String),
}

/// Height × BMI (× sex): what distinguishes one worker of the population from another.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Morphology {
    /// Stature [m].
    pub height_m: f64,
    /// Body-mass index [kg/m²].
    pub bmi: f64,
    /// Sex (selects the tables).
    #[serde(default)]
    pub sex: Sex,
}

impl Morphology {
    /// A validated morphology.
    pub fn new(height_m: f64, bmi: f64, sex: Sex) -> Result<Self, MorphologyError> {
        let m = Morphology { height_m, bmi, sex };
        m.validate()?;
        Ok(m)
    }

    /// Checks the ranges of validity.
    pub fn validate(&self) -> Result<(), MorphologyError> {
        if !(self.height_m.is_finite() && (MIN_HEIGHT_M..=MAX_HEIGHT_M).contains(&self.height_m)) {
            return Err(MorphologyError::Height(self.height_m));
        }
        if !(self.bmi.is_finite() && (MIN_BMI..=MAX_BMI).contains(&self.bmi)) {
            return Err(MorphologyError::Bmi(self.bmi));
        }
        Ok(())
    }

    /// Body mass = BMI · H² [kg].
    pub fn mass_kg(&self) -> f64 {
        self.bmi * self.height_m * self.height_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_out_of_range() {
        assert!(matches!(
            Morphology::new(0.3, 22.0, Sex::Male),
            Err(MorphologyError::Height(_))
        ));
        assert!(matches!(
            Morphology::new(1.75, 80.0, Sex::Male),
            Err(MorphologyError::Bmi(_))
        ));
        assert!(Morphology::new(f64::NAN, 22.0, Sex::Male).is_err());
        let m = Morphology::new(1.75, 24.0, Sex::Male).unwrap();
        assert!((m.mass_kg() - 73.5).abs() < 1e-12);
        let msg = Morphology::new(0.3, 22.0, Sex::Male)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("0.3"), "{msg}");
    }
}
