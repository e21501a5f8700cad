//! Hertz normal contact of two quasi-identical elastic bodies with the elliptic-integral
//! solution.
//!
//! **Input**: the principal relative curvatures at the contact point, i.e. the sums of the
//! two bodies' principal curvatures along the rolling direction x and across it (y), taken
//! positive where the gap opens (convex-on-convex). The undeformed gap is
//! h(x, y) = A·x² + B·y² − δ with A = ½·(rolling sum), B = ½·(lateral sum)
//! (REFERENCE §2.1; CONTACT `hzcalc3d`).
//!
//! **Solution** (REFERENCE §2.1, confirmed there against CONTACT `m_hertz.f90`):
//!
//! * g = minor/major semi-axis ratio solves min(A,B)/max(A,B) = (K − E)/(E/g² − K), with K, E
//!   the complete elliptic integrals of modulus k = sqrt(1 − g²). The major axis lies along the
//!   direction of the smaller curvature.
//! * ρ = 2/(A + B), E* = G/(1 − ν); c = sqrt(ab) = [3Nρ·E(k)/(4π E* sqrt g)]^{1/3};
//!   approach δ = 2 (c sqrt g)² K/(ρ E(k)); p0 = 3N/(2πab).
//! * Contact stiffness dN/dδ = (3/2)·N/δ (N ∝ δ^{3/2}).
//!
//! The eccentricity equation is solved by a safeguarded secant iteration in ln g, started
//! from Greenwood's approximation g ≈ (min/max)^{2/3}; each step costs one AGM.
//!
//! Units: SI (1/m, N, m, Pa). Conformal or concave contacts (a curvature sum ≤ 0) have no
//! Hertzian solution and return [`ContactError::NonHertzian`].

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::elliptic::{complete_integrals, CompleteIntegrals};
use super::error::{positive, ContactError};
use super::material::Material;

/// Principal relative curvatures at a contact point (1/m): the sum of the wheel's and the
/// rail's principal curvatures in the rolling direction and laterally (in the contact plane).
/// Positive where the gap between the bodies opens away from the contact point.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RelativeCurvature {
    /// 1/R_wheel,x + 1/R_rail,x (1/m); for a wheel on a straight rail cos γ / r.
    pub rolling: f64,
    /// 1/R_wheel,y + 1/R_rail,y (1/m), from the two profile curvatures.
    pub lateral: f64,
}

/// The Hertzian solution of one contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HertzPatch {
    /// Semi-axis in the rolling direction (m).
    pub a: f64,
    /// Semi-axis across the rolling direction (m).
    pub b: f64,
    /// Maximum pressure 3N/(2πab) (Pa).
    pub p0: f64,
    /// Normal force (N).
    pub normal_force: f64,
    /// Elastic approach (mutual penetration of distant points) δ (m).
    pub approach: f64,
    /// Tangent contact stiffness dN/dδ = 1.5·N/δ (N/m).
    pub stiffness: f64,
}

impl HertzPatch {
    /// Pressure at (x, y) in the patch (Pa), zero outside: p0·sqrt(1 − x²/a² − y²/b²).
    pub fn pressure_at(&self, x: f64, y: f64) -> f64 {
        let q = 1.0 - (x / self.a).powi(2) - (y / self.b).powi(2);
        if q > 0.0 {
            self.p0 * q.sqrt()
        } else {
            0.0
        }
    }

    /// Semi-axis ratio a/b.
    pub fn aspect(&self) -> f64 {
        self.a / self.b
    }
}

/// The load-independent part of a Hertz solution: the ellipse shape for given curvatures.
/// Solving it once lets a caller evaluate many loads or approaches cheaply
/// ([`HertzShape::at_load`], [`HertzShape::at_approach`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzShape {
    /// minor/major semi-axis ratio g ∈ (0, 1].
    pub ratio: f64,
    /// Whether the major axis lies along the rolling direction (A ≤ B).
    pub major_along_rolling: bool,
    /// ρ = 2/(A + B) (m).
    pub rho: f64,
    integrals: CompleteIntegrals,
    combined_modulus: f64,
}

/// Shape of the Hertz ellipse for the curvatures and material.
pub fn hertz_shape(
    curvature: RelativeCurvature,
    material: &Material,
) -> Result<HertzShape, ContactError> {
    let positive_finite = |k: f64| k > 0.0 && k.is_finite();
    if !(positive_finite(curvature.rolling) && positive_finite(curvature.lateral)) {
        return Err(ContactError::NonHertzian {
            rolling: curvature.rolling,
            lateral: curvature.lateral,
        });
    }
    material.validate()?;
    let (a1, b1) = (0.5 * curvature.rolling, 0.5 * curvature.lateral);
    let curvature_ratio = a1.min(b1) / a1.max(b1);
    let ratio = solve_semi_axis_ratio(curvature_ratio)?;
    Ok(HertzShape {
        ratio,
        major_along_rolling: a1 <= b1,
        rho: 2.0 / (a1 + b1),
        integrals: complete_integrals(ratio),
        combined_modulus: material.combined_modulus(),
    })
}

/// Hertz solution for a prescribed normal force N > 0.
pub fn hertz_from_load(
    curvature: RelativeCurvature,
    material: &Material,
    normal_force: f64,
) -> Result<HertzPatch, ContactError> {
    hertz_shape(curvature, material)?.at_load(normal_force)
}

/// Hertz solution for a prescribed approach δ > 0.
pub fn hertz_from_approach(
    curvature: RelativeCurvature,
    material: &Material,
    approach: f64,
) -> Result<HertzPatch, ContactError> {
    hertz_shape(curvature, material)?.at_approach(approach)
}

impl HertzShape {
    /// The patch under a normal force N > 0 (N).
    pub fn at_load(&self, normal_force: f64) -> Result<HertzPatch, ContactError> {
        positive("normal force (N)", normal_force)?;
        let g = self.ratio;
        let CompleteIntegrals { k, e, .. } = self.integrals;
        let c = (3.0 * normal_force * self.rho * e / (4.0 * PI * self.combined_modulus * g.sqrt()))
            .cbrt();
        let approach = 2.0 * c * c * g * k / (self.rho * e);
        Ok(self.patch(c, normal_force, approach))
    }

    /// The patch at an approach δ > 0 (m).
    pub fn at_approach(&self, approach: f64) -> Result<HertzPatch, ContactError> {
        positive("approach (m)", approach)?;
        let g = self.ratio;
        let CompleteIntegrals { k, e, .. } = self.integrals;
        let c = (approach * self.rho * e / (2.0 * k * g)).sqrt();
        let normal_force =
            4.0 * PI * c.powi(3) * self.combined_modulus * g.sqrt() / (3.0 * self.rho * e);
        Ok(self.patch(c, normal_force, approach))
    }

    /// Normal force at approach δ ≥ 0 (N): N = K_H·δ^{3/2}; zero for δ ≤ 0. Used for load
    /// sharing between simultaneous contact points.
    pub fn force_at_approach(&self, approach: f64) -> f64 {
        if approach <= 0.0 {
            return 0.0;
        }
        self.force_coefficient() * approach.powf(1.5)
    }

    /// K_H in N = K_H·δ^{3/2} (N/m^{3/2}).
    pub fn force_coefficient(&self) -> f64 {
        let g = self.ratio;
        let CompleteIntegrals { k, e, .. } = self.integrals;
        // c = sqrt(δρE/(2Kg)) ⇒ N = 4π E* sqrt(g)/(3ρE)·(ρE/(2Kg))^{3/2}·δ^{3/2}.
        4.0 * PI * self.combined_modulus * g.sqrt() / (3.0 * self.rho * e)
            * (self.rho * e / (2.0 * k * g)).powf(1.5)
    }

    fn patch(&self, c: f64, normal_force: f64, approach: f64) -> HertzPatch {
        let root = self.ratio.sqrt();
        let (minor, major) = (c * root, c / root);
        let (a, b) = if self.major_along_rolling {
            (major, minor)
        } else {
            (minor, major)
        };
        HertzPatch {
            a,
            b,
            p0: 3.0 * normal_force / (2.0 * PI * a * b),
            normal_force,
            approach,
            stiffness: 1.5 * normal_force / approach,
        }
    }
}

/// Curvature ratio min/max as a function of the semi-axis ratio g (minor/major):
/// (K − E)/(E/g² − K), written with K − E = K·S (no cancellation).
fn curvature_ratio_of(g: f64) -> f64 {
    if g >= 1.0 {
        return 1.0;
    }
    let c = complete_integrals(g);
    let numerator = c.k * c.s;
    let denominator = c.e / (g * g) - c.k;
    numerator / denominator
}

/// Smallest semi-axis ratio handled (−): a patch 10⁶ times longer than wide, far beyond any
/// wheel/rail contact (flange contacts reach ratios of ~0.05).
const MIN_SEMI_AXIS_RATIO: f64 = 1e-6;

/// Solves curvature_ratio_of(g) = r for g ∈ [1e-6, 1] (r ∈ (0, 1]).
fn solve_semi_axis_ratio(r: f64) -> Result<f64, ContactError> {
    if r >= 1.0 - 1e-12 {
        return Ok(1.0);
    }
    let residual = |t: f64| curvature_ratio_of(t.exp()).ln() - r.ln();
    // The map ln g → ln r is smooth and monotonic; bracket it.
    let (mut lo, mut hi) = (MIN_SEMI_AXIS_RATIO.ln(), 0.0_f64);
    let f_lo = residual(lo);
    if f_lo > 0.0 {
        // r is below the curvature ratio of the most slender ellipse handled.
        return Err(ContactError::OutOfRange {
            what: "Hertz curvature ratio min/max",
            value: r,
            min: curvature_ratio_of(MIN_SEMI_AXIS_RATIO),
            max: 1.0,
        });
    }
    // Greenwood: g ≈ r^{2/3}; a second point slightly closer to g = 1 (t = 0) starts the
    // secant, so that both stay in the domain g ≤ 1.
    let mut t0 = (2.0 / 3.0) * r.ln();
    let mut f0 = residual(t0);
    let mut t1 = 0.95 * t0;
    let mut f1 = residual(t1);
    for _ in 0..60 {
        for (t, f) in [(t0, f0), (t1, f1)] {
            if f < 0.0 && t > lo {
                lo = t;
            } else if f > 0.0 && t < hi {
                hi = t;
            }
        }
        if f1 == 0.0 {
            return Ok(t1.exp());
        }
        let mut t2 = if f1 != f0 {
            t1 - f1 * (t1 - t0) / (f1 - f0)
        } else {
            0.5 * (lo + hi)
        };
        if !(t2 > lo && t2 < hi) {
            // Secant left the bracket: bisect it instead.
            t2 = 0.5 * (lo + hi);
        }
        // Steps below 1e-13 in ln g are at the rounding level of the residual.
        if (t2 - t1).abs() < 1e-13 || hi - lo < 1e-13 {
            return Ok(t2.exp());
        }
        (t0, f0) = (t1, f1);
        t1 = t2;
        f1 = residual(t1);
    }
    Err(ContactError::NoConvergence {
        what: "Hertz eccentricity equation",
        iterations: 60,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratio_equation_inverts() {
        for &g in &[1e-4, 0.01, 0.1, 0.3, 0.5, 0.8, 0.99, 1.0] {
            let r = curvature_ratio_of(g);
            let back = solve_semi_axis_ratio(r).unwrap();
            assert!(
                (back - g).abs() < 1e-9 * g.max(1e-3),
                "g = {g}, back = {back}"
            );
        }
    }

    #[test]
    fn load_and_approach_are_inverse() {
        let m = Material::default();
        let c = RelativeCurvature {
            rolling: 2.0 / 0.46,
            lateral: 1.0 / 0.3,
        };
        let p = hertz_from_load(c, &m, 1e4).unwrap();
        let q = hertz_from_approach(c, &m, p.approach).unwrap();
        assert!((q.normal_force - 1e4).abs() < 1e-8);
        assert!((q.a - p.a).abs() < 1e-15 && (q.b - p.b).abs() < 1e-15);
        let shape = hertz_shape(c, &m).unwrap();
        assert!((shape.force_at_approach(p.approach) - 1e4).abs() < 1e-7);
    }

    #[test]
    fn bad_input_is_an_error() {
        let m = Material::default();
        let c = RelativeCurvature {
            rolling: 1.0,
            lateral: -0.1,
        };
        assert!(matches!(
            hertz_from_load(c, &m, 1e4),
            Err(ContactError::NonHertzian { .. })
        ));
        let c = RelativeCurvature {
            rolling: 1.0,
            lateral: 1.0,
        };
        assert!(hertz_from_load(c, &m, 0.0).is_err());
        assert!(hertz_from_load(c, &m, -1.0).is_err());
        assert!(hertz_from_load(c, &m, f64::NAN).is_err());
    }
}
