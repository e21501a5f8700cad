//! Polach's method for creep forces (Polach, VSD 33 suppl. (1999) 728–739; Wear 258 (2005)
//! 992–1000): a fast global model for the vehicle dynamics.
//!
//! Formulas (REFERENCE §3.3 and Part 2 §5.1; parts UNCONFIRMED there are marked):
//!
//! * s_yC = s_y + ψa if |s_y + ψa| > |s_y|, else s_y; s_C = sqrt(s_x² + s_yC²). (The
//!   condition is open in REFERENCE Part 2 §5.1; the rule used here is the commonly quoted one and
//!   the only one of the two with a non-degenerate pure-spin limit: the other makes s_C = 0 under
//!   pure spin.)
//! * Friction μ = μ0[(1 − A)e^{−B w} + A], w = V·s_C (optional; REFERENCE Part 2 §5.1, confirmed in
//!   form by CONTACT's user guide).
//! * ε = π G a b c_jj s_C/(4 Q μ), c_jj = sqrt((C11 s_x/s)² + (C22 s_y/s)²), s = |(s_x, s_y)|.
//! * F = (2Qμ/π)[k_A ε/(1 + (k_A ε)²) + arctan(k_S ε)]; F_x = F s_x/s_C, F_y = F s_y/s_C
//!   (1999 form: k_A = k_S = 1; the 2005 reduction factors k_A, k_S are UNCONFIRMED as to their
//!   exact placement).
//! * Spin (lateral force): K_S = 1 + 6.3(1 − e^{−a/b});
//!   ε_M = (8/3)(G b sqrt(ab)/(Qμ))·C23 s_C/K_S; δ = (ε_M² − 1)/(ε_M² + 1);
//!   K_M = |ε_M|(δ³/3 − δ²/2 + 1/6) − (1/3)(1 − δ²)^{3/2};
//!   F_yS = −(9/16) a Q μ K_M K_S ψ/s_C in Polach's convention (forces along the creepages).
//!
//! Here every force is returned in Kalker's convention (the force on the wheel opposes the
//! creepage, [`crate::contact::tangential`]), i.e. with the opposite sign of Polach's. The
//! limits this reproduces: small creepage → Kalker's linear forces (C11, C22, and −G c³ C23 φ
//! for spin); large creepage → μQ; spin force → 0 at full sliding.
//!
//! The reported slip-area fraction is ε²/(1 + ε²), the slipping share of the patch length in
//! Polach's derivation (linear traction rise meeting the elliptic bound). M_z is not modelled.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::error::{in_range, ContactError};
use super::kalker::kalker_coefficients_unchecked;
use super::patch_problem::{PatchProblem, TangentialForces};
use super::she::global_result;

/// Friction falling with slip velocity: μ = μ0[(1 − A)e^{−B w} + A].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionDecay {
    /// A = μ∞/μ0 (−), 0 < A ≤ 1.
    pub ratio_at_infinite_slip: f64,
    /// B (s/m) — Polach's unit; CONTACT's B is in s/mm (REFERENCE Part 2 §5.1).
    pub decay_s_per_m: f64,
}

/// Polach's parameters. Defaults: the basic 1999 form (k_A = k_S = 1, constant friction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolachParams {
    /// Reduction factor in the area of adhesion k_A (−), 0 < k_S ≤ k_A ≤ 1.
    #[serde(default = "one")]
    pub k_adhesion: f64,
    /// Reduction factor in the area of slip k_S (−).
    #[serde(default = "one")]
    pub k_slip: f64,
    /// Velocity-dependent friction; `None` keeps μ constant.
    #[serde(default)]
    pub friction_decay: Option<FrictionDecay>,
}

fn one() -> f64 {
    1.0
}

impl Default for PolachParams {
    fn default() -> Self {
        Self {
            k_adhesion: 1.0,
            k_slip: 1.0,
            friction_decay: None,
        }
    }
}

impl PolachParams {
    /// Polach 2005 "dry" set: k_A 1.00, k_S 0.40, A 0.40, B 0.60 s/m (μ0 = 0.55);
    /// UNCONFIRMED as a table of the paper, REFERENCE Part 2 §5.1.
    pub fn polach_2005_dry() -> Self {
        Self {
            k_adhesion: 1.0,
            k_slip: 0.4,
            friction_decay: Some(FrictionDecay {
                ratio_at_infinite_slip: 0.4,
                decay_s_per_m: 0.6,
            }),
        }
    }

    /// Polach 2005 "wet" set: k_A 0.30, k_S 0.10, A 0.40, B 0.20 s/m (μ0 = 0.30);
    /// UNCONFIRMED as a table of the paper, REFERENCE Part 2 §5.1.
    pub fn polach_2005_wet() -> Self {
        Self {
            k_adhesion: 0.3,
            k_slip: 0.1,
            friction_decay: Some(FrictionDecay {
                ratio_at_infinite_slip: 0.4,
                decay_s_per_m: 0.2,
            }),
        }
    }

    pub fn validate(&self) -> Result<(), ContactError> {
        in_range("Polach k_A", self.k_adhesion, f64::MIN_POSITIVE, 1.0)?;
        in_range("Polach k_S", self.k_slip, f64::MIN_POSITIVE, 1.0)?;
        if let Some(d) = self.friction_decay {
            in_range(
                "Polach A (μ∞/μ0)",
                d.ratio_at_infinite_slip,
                f64::MIN_POSITIVE,
                1.0,
            )?;
            in_range("Polach B (s/m)", d.decay_s_per_m, 0.0, f64::MAX)?;
        }
        Ok(())
    }
}

/// Polach's creep forces for the patch (μ of the problem is μ0).
pub fn polach(
    problem: &PatchProblem,
    params: &PolachParams,
) -> Result<TangentialForces, ContactError> {
    problem.validate()?;
    params.validate()?;
    Ok(polach_unchecked(problem, params))
}

/// Polach for validated inputs (the hot path of the dynamics).
pub fn polach_unchecked(problem: &PatchProblem, params: &PolachParams) -> TangentialForces {
    let (a, b, q) = (problem.a, problem.b, problem.normal_force);
    let g = problem.material.shear_modulus_pa;
    let (sx, sy, psi) = (
        problem.creepage.longitudinal,
        problem.creepage.lateral,
        problem.creepage.spin,
    );
    let with_spin = sy + psi * a;
    let syc = if with_spin.abs() > sy.abs() {
        with_spin
    } else {
        sy
    };
    let sc = (sx * sx + syc * syc).sqrt();
    if sc == 0.0 {
        return global_result(problem, 0.0, 0.0, 0.0);
    }
    let mu = friction_at(problem.friction, params, problem.rolling_speed * sc);
    let coeff = kalker_coefficients_unchecked(a / b, problem.material.poisson);
    let s = (sx * sx + sy * sy).sqrt();
    let (mut fx, mut fy, mut epsilon) = (0.0, 0.0, 0.0);
    if s > 0.0 {
        let cjj = ((coeff.c11 * sx).powi(2) + (coeff.c22 * sy).powi(2)).sqrt() / s;
        epsilon = PI * g * a * b * cjj * sc / (4.0 * q * mu);
        let ka_eps = params.k_adhesion * epsilon;
        let magnitude = 2.0 * q * mu / PI
            * (ka_eps / (1.0 + ka_eps * ka_eps) + (params.k_slip * epsilon).atan());
        fx = -magnitude * sx / sc;
        fy = -magnitude * sy / sc;
    }
    if psi != 0.0 {
        let ks = 1.0 + 6.3 * (1.0 - (-a / b).exp());
        let eps_m = 8.0 / 3.0 * g * b * (a * b).sqrt() / (q * mu) * coeff.c23 * sc / ks;
        let delta = (eps_m * eps_m - 1.0) / (eps_m * eps_m + 1.0);
        let km = eps_m.abs() * (delta.powi(3) / 3.0 - delta * delta / 2.0 + 1.0 / 6.0) - {
            let q = (1.0 - delta * delta).max(0.0);
            q * q.sqrt() / 3.0
        };
        // Kalker's sign: the opposite of Polach's −(9/16) a Q μ K_M K_S ψ/s_C.
        fy += 9.0 / 16.0 * a * q * mu * km * ks * psi / sc;
    }
    let mut out = global_result(problem, fx, fy, 0.0);
    out.slip_area_fraction = epsilon * epsilon / (1.0 + epsilon * epsilon);
    out
}

fn friction_at(mu0: f64, params: &PolachParams, slip_speed: f64) -> f64 {
    match params.friction_decay {
        None => mu0,
        Some(d) => {
            let ratio = d.ratio_at_infinite_slip;
            mu0 * ((1.0 - ratio) * (-d.decay_s_per_m * slip_speed).exp() + ratio)
        }
    }
}
