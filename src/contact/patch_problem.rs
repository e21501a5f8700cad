//! The input and the global result of the tangential contact problem, shared by every
//! model ([`super::tangential`] dispatches; each model's file reads these types and nothing
//! of the dispatcher, so the arrows run one way).
//!
//! # Sign conventions (all models)
//!
//! Local contact frame (x, y, n), right-handed: x along the track in the running direction
//! (the rolling direction), n the contact normal from the rail into the wheel, y = n × x
//! (to the left of the running direction, tilted by the contact angle). The wheel (body 1)
//! rolls forward, so the **leading edge is at x = +a** and material passes the patch from
//! +a to −a.
//!
//! Creepages ξ, η (−) and spin φ (1/m) are the rigid slip velocity of the wheel relative to
//! the rail at the contact point, divided by the rolling speed V, and the relative angular
//! velocity about n divided by V ([`crate::contact::creepage`]).
//!
//! Forces are those the **rail exerts on the wheel**: they oppose the slip, so for small
//! creepages F_x = −G c² C11 ξ and F_y = −G c² (C22 η + c C23 φ) (Kalker; REFERENCE §1.1).
//! M_z is the moment about n through the patch centre.

use serde::{Deserialize, Serialize};

use super::error::{finite, positive, ContactError};
use super::kalker::Creepage;
use super::material::Material;

/// One tangential contact problem on an elliptic patch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatchProblem {
    /// Semi-axis in the rolling direction (m).
    pub a: f64,
    /// Lateral semi-axis (m).
    pub b: f64,
    /// Normal force (N).
    pub normal_force: f64,
    pub creepage: Creepage,
    /// Coefficient of friction μ (−), > 0.
    pub friction: f64,
    pub material: Material,
    /// Rolling speed V (m/s), > 0: turns slips into slip velocities and powers (and drives
    /// Polach's velocity-dependent friction). Use 1 m/s to get quantities per unit speed.
    pub rolling_speed: f64,
}

impl PatchProblem {
    /// Checks every field: a, b, N, μ, V > 0, creepages finite, material valid.
    pub fn validate(&self) -> Result<(), ContactError> {
        positive("semi-axis a (m)", self.a)?;
        positive("semi-axis b (m)", self.b)?;
        positive("normal force (N)", self.normal_force)?;
        positive("friction coefficient μ", self.friction)?;
        positive("rolling speed (m/s)", self.rolling_speed)?;
        finite("longitudinal creepage", self.creepage.longitudinal)?;
        finite("lateral creepage", self.creepage.lateral)?;
        finite("spin creepage (1/m)", self.creepage.spin)?;
        self.material.validate()
    }

    /// Maximum Hertz pressure 3N/(2πab) (Pa).
    pub fn hertz_p0(&self) -> f64 {
        3.0 * self.normal_force / (2.0 * std::f64::consts::PI * self.a * self.b)
    }
}

/// Global result of a tangential model.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TangentialForces {
    /// Longitudinal force on the wheel (N).
    pub fx: f64,
    /// Lateral force on the wheel (N).
    pub fy: f64,
    /// Spin moment on the wheel about the normal (N·m); 0 for the global models, which do not
    /// model it (Kalker's C33 is unconfirmed, REFERENCE §1.3).
    pub mz: f64,
    /// Fraction of the patch area in slip (−). FASTSIM/FaStrip: slipping elements' area;
    /// Polach: ε²/(1+ε²), the slip share of the patch length in Polach's derivation; SHE: the
    /// Vermeulen–Johnson slip area 1 − (1 − u/3)²; linear theory: 0.
    pub slip_area_fraction: f64,
    /// Frictional power divided by the rolling speed (N): Σ −τ·s dA for the local models,
    /// −(F_x ξ + F_y η + M_z φ) for the global ones (Tγ of the wear laws).
    pub friction_power_per_speed: f64,
}
