//! Elastic constants of the wheel/rail pair.
//!
//! Both bodies are taken to be the same steel ("quasi-identical" bodies, seed 001 §2.2.1), so
//! the normal and tangential problems decouple and one shear modulus G and Poisson ratio ν
//! describe the pair. SI units: Pa.

use serde::{Deserialize, Serialize};

use super::error::{in_range, positive, ContactError};

/// Combined shear modulus of wheel and rail steel (Pa). 82 GPa is the value of the Manchester
/// contact benchmark and CONTACT's Carter example (REFERENCE §1.1, Part 2 §3.6).
pub const STEEL_SHEAR_MODULUS_PA: f64 = 82.0e9;
/// Poisson ratio of wheel and rail steel (−), REFERENCE §1.1 / Part 2 §3.6 (Manchester benchmark).
pub const STEEL_POISSON: f64 = 0.28;

/// Elastic constants of two identical bodies in contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Shear modulus G (Pa).
    pub shear_modulus_pa: f64,
    /// Poisson ratio ν (−), 0 ≤ ν ≤ 0.5.
    pub poisson: f64,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            shear_modulus_pa: STEEL_SHEAR_MODULUS_PA,
            poisson: STEEL_POISSON,
        }
    }
}

impl Material {
    /// Validated constructor: G > 0, 0 ≤ ν ≤ 0.5 (the range of Kalker's tables).
    pub fn new(shear_modulus_pa: f64, poisson: f64) -> Result<Self, ContactError> {
        let m = Self {
            shear_modulus_pa,
            poisson,
        };
        m.validate()?;
        Ok(m)
    }

    pub fn validate(&self) -> Result<(), ContactError> {
        positive("shear modulus G (Pa)", self.shear_modulus_pa)?;
        in_range("Poisson ratio ν", self.poisson, 0.0, 0.5)?;
        Ok(())
    }

    /// Combined modulus E* = G/(1−ν) (Pa), which for identical bodies equals
    /// E/(2(1−ν²)) = [(1−ν₁²)/E₁ + (1−ν₂²)/E₂]⁻¹ (REFERENCE §2.1, CONTACT `hzcalc3d`).
    pub fn combined_modulus(&self) -> f64 {
        self.shear_modulus_pa / (1.0 - self.poisson)
    }

    /// Young's modulus E = 2G(1+ν) (Pa).
    pub fn youngs_modulus(&self) -> f64 {
        2.0 * self.shear_modulus_pa * (1.0 + self.poisson)
    }
}
