//! Kalker's creepage coefficients C11, C22, C23 (Kalker 1990, *Three-dimensional elastic
//! bodies in rolling contact*, Table E.3) as functions of the semi-axis ratio a/b and the
//! Poisson ratio ν, and the linear-theory forces built from them.
//!
//! Source of the numbers: REFERENCE §1.2, read in CONTACT `src/m_hertz.f90`, subroutine
//! `linrol`. Interpolation follows CONTACT's scheme (REFERENCE §1.2), which we adopt:
//!
//! * with g = a/b ≤ 1 (case 1) or g = b/a ≤ 1 (case 2), linear interpolation in g between the
//!   rows at 0.1 spacing;
//! * in ν, a Lagrange parabola through ν = 0, 0.25, 0.5 applied to 1/C:
//!   C(ν) = 1 / Σⱼ ℓⱼ(ν)/Cⱼ;
//! * for g < 0.101 the asymptotic formulas of CONTACT/ORVD (REFERENCE §1.2). There is a small
//!   jump at this edge (e.g. C11 3.290 vs 3.31 at a/b = 0.1, ν = 0.25), as both sources note.
//!
//! C33 (spin moment) is **not** provided: REFERENCE §1.3 marks its column UNCONFIRMED and no
//! source we could read prints it. The linear spin moment therefore is not modelled; FASTSIM
//! and FaStrip obtain M_z by integrating their tractions.
//!
//! Linear theory (REFERENCE §1.1, confirmed against CONTACT): with c = sqrt(ab),
//! F_x = −G c² C11 ξ and F_y = −G c² (C22 η + c C23 φ). Forces act on the wheel (body 1); the
//! creepages are the rigid slip of the wheel relative to the rail divided by the rolling
//! speed (see [`crate::contact::creepage`]).

use std::f64::consts::PI;

use super::error::{in_range, positive, ContactError};
use super::material::Material;

/// Kalker's three linear-theory coefficients at one (a/b, ν).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients {
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
}

/// Columns of one table row: C11 (ν = 0, .25, .5), C22 (…), C23 (…).
type Row = [[f64; 3]; 3];

/// Table E.3, case 1: rows a/b = 0.1, 0.2, …, 1.0 (REFERENCE §1.2). (3.14 is Kalker's printed
/// C22 value, not π.)
#[allow(clippy::approx_constant)]
const CASE_A_OVER_B: [Row; 10] = [
    [
        [2.51, 3.31, 4.85],
        [2.51, 2.52, 2.53],
        [0.334, 0.473, 0.731],
    ],
    [
        [2.59, 3.37, 4.81],
        [2.59, 2.63, 2.66],
        [0.483, 0.603, 0.809],
    ],
    [
        [2.68, 3.44, 4.80],
        [2.68, 2.75, 2.81],
        [0.607, 0.715, 0.889],
    ],
    [
        [2.78, 3.53, 4.82],
        [2.78, 2.88, 2.98],
        [0.720, 0.823, 0.977],
    ],
    [[2.88, 3.62, 4.83], [2.88, 3.01, 3.14], [0.827, 0.929, 1.07]],
    [[2.98, 3.72, 4.91], [2.98, 3.14, 3.31], [0.930, 1.03, 1.18]],
    [[3.09, 3.81, 4.97], [3.09, 3.28, 3.48], [1.03, 1.14, 1.29]],
    [[3.19, 3.91, 5.05], [3.19, 3.41, 3.65], [1.13, 1.25, 1.40]],
    [[3.29, 4.01, 5.12], [3.29, 3.54, 3.82], [1.23, 1.36, 1.51]],
    [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63]],
];

/// Table E.3, case 2: rows b/a = 0.1, 0.2, …, 1.0 (REFERENCE §1.2).
const CASE_B_OVER_A: [Row; 10] = [
    [[10.7, 11.7, 12.9], [10.7, 12.8, 16.0], [12.2, 14.6, 18.0]],
    [[6.96, 7.78, 8.82], [6.96, 8.14, 9.79], [5.72, 6.63, 7.89]],
    [[5.57, 6.34, 7.34], [5.57, 6.40, 7.51], [3.79, 4.32, 5.01]],
    [[4.84, 5.57, 6.57], [4.84, 5.48, 6.31], [2.88, 3.24, 3.70]],
    [[4.37, 5.10, 6.11], [4.37, 4.90, 5.56], [2.35, 2.62, 2.96]],
    [[4.06, 4.78, 5.80], [4.06, 4.50, 5.04], [2.01, 2.23, 2.50]],
    [[3.82, 4.54, 5.58], [3.82, 4.21, 4.67], [1.76, 1.95, 2.18]],
    [[3.65, 4.36, 5.42], [3.65, 3.99, 4.39], [1.58, 1.75, 1.94]],
    [[3.51, 4.22, 5.30], [3.51, 3.81, 4.16], [1.44, 1.59, 1.77]],
    [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63]],
];

/// Element-wise reciprocals of a table (the ν interpolation works on 1/C), at compile time.
const fn reciprocal(table: [Row; 10]) -> [Row; 10] {
    let mut out = table;
    let mut r = 0;
    while r < 10 {
        let mut c = 0;
        while c < 3 {
            let mut j = 0;
            while j < 3 {
                out[r][c][j] = 1.0 / table[r][c][j];
                j += 1;
            }
            c += 1;
        }
        r += 1;
    }
    out
}

const INVERSE_A_OVER_B: [Row; 10] = reciprocal(CASE_A_OVER_B);
const INVERSE_B_OVER_A: [Row; 10] = reciprocal(CASE_B_OVER_A);

/// Below this g the asymptotes replace the table (CONTACT `linrol`: g < 0.101).
const ASYMPTOTE_BELOW: f64 = 0.101;

/// Kalker's coefficients at semi-axis ratio `a_over_b` > 0 and Poisson ratio ν ∈ [0, 0.5].
pub fn kalker_coefficients(
    a_over_b: f64,
    poisson: f64,
) -> Result<KalkerCoefficients, ContactError> {
    positive("semi-axis ratio a/b", a_over_b)?;
    in_range("Poisson ratio ν", poisson, 0.0, 0.5)?;
    Ok(kalker_coefficients_unchecked(a_over_b, poisson))
}

/// As [`kalker_coefficients`] for inputs already validated (a/b > 0 finite, 0 ≤ ν ≤ 0.5).
pub(crate) fn kalker_coefficients_unchecked(a_over_b: f64, nu: f64) -> KalkerCoefficients {
    let (g, inverse) = if a_over_b <= 1.0 {
        (a_over_b, &INVERSE_A_OVER_B)
    } else {
        (1.0 / a_over_b, &INVERSE_B_OVER_A)
    };
    if g < ASYMPTOTE_BELOW {
        return if a_over_b <= 1.0 {
            short_patch_asymptote(g, nu)
        } else {
            long_patch_asymptote(g, nu)
        };
    }
    // CONTACT: irow = int(10g − 0.005), fac = 10g − irow ∈ (0, 1]; 1-based row irow sits at
    // g = irow/10, i.e. at array index irow − 1, and fac weights the next row.
    let position = 10.0 * g;
    let upper = ((position - 0.005).floor() as usize).clamp(1, 9);
    let fac = position - upper as f64;
    let weights = lagrange_weights(nu);
    let at_row = |row: &Row, column: usize| -> f64 {
        let c = &row[column];
        1.0 / (weights[0] * c[0] + weights[1] * c[1] + weights[2] * c[2])
    };
    let column = |c: usize| {
        let lo = at_row(&inverse[upper - 1], c);
        let hi = at_row(&inverse[upper], c);
        lo + (hi - lo) * fac
    };
    KalkerCoefficients {
        c11: column(0),
        c22: column(1),
        c23: column(2),
    }
}

/// Lagrange weights ℓⱼ(ν) of the parabola through ν = 0, 0.25, 0.5.
fn lagrange_weights(nu: f64) -> [f64; 3] {
    let (n0, n1, n2) = (0.0, 0.25, 0.5);
    [
        (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2)),
        (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2)),
        (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1)),
    ]
}

/// a/b = g → 0 (REFERENCE §1.2, CONTACT `linrol`, ORVD).
fn short_patch_asymptote(g: f64, nu: f64) -> KalkerCoefficients {
    KalkerCoefficients {
        c11: PI * PI / (4.0 * (1.0 - nu)),
        c22: PI * PI / 4.0,
        c23: PI * g.sqrt() / (3.0 * (1.0 - nu)) * (1.0 + nu * ((16.0 / g).ln() - 5.0)),
    }
}

/// b/a = g → 0 (REFERENCE §1.2), Λ = ln(16/g²).
fn long_patch_asymptote(g: f64, nu: f64) -> KalkerCoefficients {
    let lambda = (16.0 / (g * g)).ln();
    let three_minus_ln4 = 3.0 - 4.0_f64.ln();
    let c11 = 2.0 * PI / ((lambda - 2.0 * nu) * g) * (1.0 + three_minus_ln4 / (lambda - 2.0 * nu));
    let d22 = (1.0 - nu) * lambda + 2.0 * nu;
    let c22 = 2.0 * PI / g * (1.0 + (1.0 - nu) * three_minus_ln4 / d22) / d22;
    let c23 = 2.0 * PI / (3.0 * g.powf(1.5) * ((1.0 - nu) * lambda - 2.0 + 4.0 * nu));
    KalkerCoefficients { c11, c22, c23 }
}

/// Creepages at a contact point: longitudinal ξ (−), lateral η (−), spin φ (1/m).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Creepage {
    pub longitudinal: f64,
    pub lateral: f64,
    pub spin: f64,
}

/// Kalker's linear-theory forces (N) on the wheel: F_x = −G ab C11 ξ,
/// F_y = −G ab (C22 η + sqrt(ab) C23 φ).
pub fn linear_forces(a: f64, b: f64, creepage: Creepage, material: &Material) -> (f64, f64) {
    let coeff = kalker_coefficients_unchecked(a / b, material.poisson);
    linear_forces_with(a, b, creepage, material, coeff)
}

pub(crate) fn linear_forces_with(
    a: f64,
    b: f64,
    creepage: Creepage,
    material: &Material,
    coeff: KalkerCoefficients,
) -> (f64, f64) {
    let g_ab = material.shear_modulus_pa * a * b;
    let fx = -g_ab * coeff.c11 * creepage.longitudinal;
    let fy = -g_ab * (coeff.c22 * creepage.lateral + (a * b).sqrt() * coeff.c23 * creepage.spin);
    (fx, fy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_nodes_are_reproduced() {
        // At a node (a/b = 0.5, ν = 0.25) the scheme returns the printed value.
        let c = kalker_coefficients(0.5, 0.25).unwrap();
        assert!((c.c11 - 3.62).abs() < 1e-12);
        assert!((c.c22 - 3.01).abs() < 1e-12);
        assert!((c.c23 - 0.929).abs() < 1e-12);
        let c = kalker_coefficients(1.0 / 0.3, 0.5).unwrap();
        assert!((c.c11 - 7.34).abs() < 1e-9);
        assert!((c.c23 - 5.01).abs() < 1e-9);
    }
}
