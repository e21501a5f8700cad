//! Kik–Piotrowski (KP) semi-Hertzian normal contact for non-elliptic patches (Piotrowski & Kik,
//! VSD 46 (2008) 27–48; seed 004 §2, eq. 3). Formulas as recorded in REFERENCE Part 2 §1.1–1.3
//! (read in \[PKpy\] and CONTACT's user guide):
//!
//! * Input: the undeformed separation f(y) of the two profiles across the contact, measured
//!   normal to the contact plane at lateral positions y in that plane (min f = 0), and the
//!   radius R(y) of the gap's curvature in the rolling direction (for a wheel on a straight
//!   rail, r/cos γ: the generalisation of KP's constant nominal radius, marked UNCONFIRMED in
//!   REFERENCE Part 2 §1.1).
//! * Virtual penetration δ0 = ε·δ, ε = 0.55 (KP; confirmed in CONTACT's guide and \[PKpy\]).
//!   Interpenetration g(y) = max(0, δ0 − f(y)); each run of g > 0 is one patch.
//! * Outline: |x| ≤ a(y) = sqrt(2 R(y) g(y)). Pressure semi-elliptic along x:
//!   p(x, y) = p0·sqrt(a(y)² − x²)/a0, a0 = a(y₀) at the patch's point of maximum
//!   interpenetration y₀.
//! * Load: F = π E* δᵢ · I2/I1 with I2 = ∫∫ sqrt(a² − x²) = (π/2)∫a(y)² dy and
//!   I1 = ∫∫ sqrt(a² − x²)/sqrt(x² + (y − y₀)²) = ∫ 2 sqrt(a² + η²)[K(m) − E(m)] dy,
//!   η = y − y₀, m = a²/(a² + η²) (closed-form x-integral derived in REFERENCE Part 2 §1.3);
//!   p0 = F·a0/I2. δᵢ = δ − f(y₀) is the true approach at the patch's own origin (δᵢ = δ for
//!   the main patch).
//! * The log-singular I1 integrand at η → 0, 2a[ln(4a/|η|) − 1], is integrated analytically
//!   over the cell containing y₀: 2a·h·ln(8a/h). All other cells use the midpoint rule.
//!
//! Units SI. The separation samples must be uniformly spaced.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::elliptic::complete_integrals_parameter;
use super::error::{positive, ContactError};
use super::material::Material;

/// Samples of the undeformed separation across a contact, uniformly spaced in y.
#[derive(Debug, Clone, Copy)]
pub struct Separation<'a> {
    /// Lateral positions in the contact plane (m), increasing, uniform spacing.
    pub y: &'a [f64],
    /// Gap normal to the contact plane (m); shifted internally so that min = 0.
    pub gap: &'a [f64],
    /// Radius of the gap's curvature along x at each sample (m), > 0.
    pub radius_x: &'a [f64],
}

/// KP parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KikPiotrowskiOptions {
    /// ε in δ0 = εδ (−); 0.55 per Kik & Piotrowski (REFERENCE Part 2 §1.1).
    pub penetration_scaling: f64,
}

impl Default for KikPiotrowskiOptions {
    fn default() -> Self {
        Self {
            penetration_scaling: 0.55,
        }
    }
}

/// One lateral strip of a KP patch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KpStrip {
    /// Lateral position (m).
    pub y: f64,
    /// Half-length a(y) of the patch in the rolling direction (m).
    pub half_length: f64,
    /// Pressure on the lateral axis p(0, y) (Pa).
    pub pressure: f64,
}

/// One KP contact patch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KpPatch {
    /// Strips with a(y) > 0, in increasing y; spacing = the separation's spacing.
    pub strips: Vec<KpStrip>,
    /// Lateral position of maximum interpenetration (m).
    pub origin_y: f64,
    /// Half-length at the origin a0 (m).
    pub a0: f64,
    /// Maximum pressure p0 (Pa) at (0, origin_y).
    pub p0: f64,
    /// Normal force (N).
    pub normal_force: f64,
    /// Patch area Σ 2a(y)·dy (m²).
    pub area: f64,
    /// Equivalent ellipse (same area and L/W), for FASTSIM's flexibilities (CONTACT
    /// `equiv_ellipse`, REFERENCE Part 2 §1.5): semi-axes along x and y (m).
    pub equivalent_a: f64,
    pub equivalent_b: f64,
}

impl KpPatch {
    /// Pressure at (x, strip) (Pa): p0·sqrt(a(y)² − x²)/a0, zero outside.
    pub fn pressure_at(&self, x: f64, strip: &KpStrip) -> f64 {
        let q = strip.half_length * strip.half_length - x * x;
        if q > 0.0 {
            self.p0 * q.sqrt() / self.a0
        } else {
            0.0
        }
    }

    /// Lateral extent (m): first and last strip centres.
    pub fn lateral_range(&self) -> (f64, f64) {
        (
            self.strips.first().map_or(self.origin_y, |s| s.y),
            self.strips.last().map_or(self.origin_y, |s| s.y),
        )
    }
}

/// The KP solution of one contact: the approach and its patches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KpSolution {
    /// True approach δ (m).
    pub approach: f64,
    pub patches: Vec<KpPatch>,
}

impl KpSolution {
    pub fn normal_force(&self) -> f64 {
        self.patches.iter().map(|p| p.normal_force).sum()
    }
}

/// KP patches at a prescribed approach δ > 0.
pub fn kik_piotrowski_at_approach(
    separation: &Separation<'_>,
    material: &Material,
    approach: f64,
    options: &KikPiotrowskiOptions,
) -> Result<KpSolution, ContactError> {
    positive("approach (m)", approach)?;
    let spacing = check_separation(separation)?;
    material.validate()?;
    let floor = separation.gap.iter().copied().fold(f64::INFINITY, f64::min);
    let e_star = material.combined_modulus();
    let virtual_depth = options.penetration_scaling * approach;
    let mut patches = Vec::new();
    let mut start = None;
    for k in 0..=separation.y.len() {
        let inside = k < separation.y.len() && separation.gap[k] - floor < virtual_depth;
        match (inside, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                patches.push(patch(
                    separation,
                    s..k,
                    floor,
                    approach,
                    virtual_depth,
                    spacing,
                    e_star,
                ));
                start = None;
            }
            _ => {}
        }
    }
    if patches.is_empty() {
        return Err(ContactError::NoInterpenetration);
    }
    Ok(KpSolution { approach, patches })
}

/// KP patches carrying a prescribed total normal force N > 0: the approach is found by a
/// safeguarded secant iteration on ln F(ln δ) (F grows like δ^{3/2}).
pub fn kik_piotrowski(
    separation: &Separation<'_>,
    material: &Material,
    normal_force: f64,
    options: &KikPiotrowskiOptions,
) -> Result<KpSolution, ContactError> {
    positive("normal force (N)", normal_force)?;
    positive("KP penetration scaling ε", options.penetration_scaling)?;
    check_separation(separation)?;
    // Start from the Hertz-like estimate with the sample curvature at the minimum.
    let target = normal_force.ln();
    let eval = |t: f64| -> Result<f64, ContactError> {
        Ok(
            kik_piotrowski_at_approach(separation, material, t.exp(), options)?
                .normal_force()
                .ln(),
        )
    };
    let (mut t0, mut t1) = ((1e-5_f64).ln(), (2e-5_f64).ln());
    let (mut f0, mut f1) = (eval(t0)? - target, eval(t1)? - target);
    for _ in 0..60 {
        if f1.abs() < 1e-12 {
            break;
        }
        let slope = if t1 != t0 { (f1 - f0) / (t1 - t0) } else { 1.5 };
        // The exponent of F(δ) lies between 1 and 2 for any patch shape: keep the secant sane.
        let step = -f1 / slope.clamp(0.5, 3.0);
        (t0, f0) = (t1, f1);
        t1 += step.clamp(-3.0, 3.0);
        f1 = eval(t1)? - target;
        if (t1 - t0).abs() < 1e-13 {
            break;
        }
    }
    if f1.abs() > 1e-9 {
        return Err(ContactError::NoConvergence {
            what: "Kik–Piotrowski load–approach iteration",
            iterations: 60,
        });
    }
    kik_piotrowski_at_approach(separation, material, t1.exp(), options)
}

/// Checks lengths, finiteness, uniform spacing and positive radii; returns the spacing.
fn check_separation(s: &Separation<'_>) -> Result<f64, ContactError> {
    let n = s.y.len();
    if n < 3 || s.gap.len() != n || s.radius_x.len() != n {
        return Err(ContactError::OutOfRange {
            what: "separation samples (count, equal lengths)",
            value: n as f64,
            min: 3.0,
            max: f64::INFINITY,
        });
    }
    let spacing = (s.y[n - 1] - s.y[0]) / (n - 1) as f64;
    positive("separation sample spacing (m)", spacing)?;
    for k in 0..n {
        super::error::finite("separation gap (m)", s.gap[k])?;
        positive("separation radius R_x (m)", s.radius_x[k])?;
        let expected = s.y[0] + spacing * k as f64;
        if (s.y[k] - expected).abs() > 1e-6 * spacing {
            return Err(ContactError::OutOfRange {
                what: "separation sample spacing deviation (m)",
                value: s.y[k] - expected,
                min: -1e-6 * spacing,
                max: 1e-6 * spacing,
            });
        }
    }
    Ok(spacing)
}

/// One patch over the sample range `run`.
fn patch(
    s: &Separation<'_>,
    run: std::ops::Range<usize>,
    floor: f64,
    approach: f64,
    virtual_depth: f64,
    h: f64,
    e_star: f64,
) -> KpPatch {
    let half_length =
        |k: usize| (2.0 * s.radius_x[k] * (virtual_depth - (s.gap[k] - floor)).max(0.0)).sqrt();
    let origin = run
        .clone()
        .min_by(|&i, &j| s.gap[i].total_cmp(&s.gap[j]))
        .unwrap_or(run.start);
    let a0 = half_length(origin);
    let own_approach = approach - (s.gap[origin] - floor);
    let (mut i1, mut i2, mut area) = (0.0, 0.0, 0.0);
    let (mut x_extent, mut strips) = (0.0_f64, Vec::with_capacity(run.len()));
    for k in run.clone() {
        let a = half_length(k);
        i2 += 0.5 * PI * a * a * h;
        area += 2.0 * a * h;
        x_extent = x_extent.max(2.0 * a);
        let eta = s.y[k] - s.y[origin];
        i1 += if k == origin {
            // ∫ over the cell of 2a[ln(4a/|η|) − 1] dη.
            2.0 * a * h * (8.0 * a / h).ln().max(0.0)
        } else {
            let r2 = a * a + eta * eta;
            let c = complete_integrals_parameter(a * a / r2);
            2.0 * r2.sqrt() * c.k * c.s * h
        };
        strips.push(KpStrip {
            y: s.y[k],
            half_length: a,
            pressure: 0.0,
        });
    }
    let normal_force = if i1 > 0.0 {
        PI * e_star * own_approach * i2 / i1
    } else {
        0.0
    };
    let p0 = if i2 > 0.0 {
        normal_force * a0 / i2
    } else {
        0.0
    };
    for strip in &mut strips {
        strip.pressure = if a0 > 0.0 {
            p0 * strip.half_length / a0
        } else {
            0.0
        };
    }
    let width = (run.len() as f64) * h;
    let root = (area / PI).sqrt();
    let ratio = if width > 0.0 {
        (x_extent / width).sqrt()
    } else {
        1.0
    };
    KpPatch {
        strips,
        origin_y: s.y[origin],
        a0,
        p0,
        normal_force,
        area,
        equivalent_a: root * ratio,
        equivalent_b: root / ratio,
    }
}
