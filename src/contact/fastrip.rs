//! FaStrip (Sichani, Enblom & Berg, "An alternative to FASTSIM for tangential solution of the
//! wheel–rail contact", VSD 54(6) (2016) 748–764): strip theory per lateral strip for the
//! adhesion zone, FASTSIM for the traction direction in the slip zone. More accurate than
//! FASTSIM at similar cost. Original version on a Hertzian ellipse.
//!
//! Algorithm as recorded in REFERENCE Part 2 §2 (read in CONTACT `m_solvpt.f90`,
//! `original_fastrip`), with the "full sliding correction" of CONTACT's M = 7 (a strip slides
//! completely when |φ'| ≥ 1 or the discriminant is negative, instead of producing NaN):
//!
//! 1. Kalker coefficients and FASTSIM flexibilities at (a/b, ν); a single flexibility
//!    L_t = (|ξ|L1 + |η|L2 + sqrt(ab)|φ|L3)/sqrt(ξ² + η² + abφ²) for strips whose leading cell
//!    already slides in the FASTSIM stage.
//! 2. Non-dimensional creepages (p0 = 3N/(2πab)):
//!    ξ' = −2(1−ν)G C11 ξ/(π²μp0), η' = −2(1−ν)G C22 η/(π²μp0), φ' = −3G sqrt(ab) C23 φ/(2πμp0).
//! 3. FASTSIM stage with the parabolic bound for the compensated load
//!    F' = (1 + (1 − a/b)⁴)N when a/b < 1 (else N): it gives the traction **direction** in the
//!    slip zone.
//! 4. Per strip y_j (half-length a_j): slip-zone half-length
//!    d_j = [sqrt(η'² + (1 − φ'²)(ξ' − φ'y_j/a)²) + η'φ']/(1 − φ'²)·a/(1 − ν);
//!    the strip slides fully if d_j < 0, d_j ≥ a_j, |φ'| ≥ 1 or the discriminant is < 0.
//! 5. Adhesion zone x > −a_j + 2d_j (leading side):
//!    q_x = (μp0/a)κ[sqrt(a_j² − x²) − sqrt((a_j − d_j)² − (x − d_j)²)],
//!    q_y = (μp0/a)[λ sqrt(a_j² − x²) − λ' sqrt((a_j − d_j)² − (x − d_j)²)],
//!    S = sqrt((ξ' − φ'y_j/a)² + (η' + φ'd_j/a)²), κ = (ξ' − φ'y_j/a)/S,
//!    λ = (η' + φ'd_j/a)/S, λ' = λ − φ'.
//! 6. Slip zone: magnitude μ·p_n (Hertz), direction from the FASTSIM stage.
//!
//! Pressures and tractions are **cell averages**: the Hertz pressure and both the adhesion
//! (step 5) and slip (step 6) tractions are integrated exactly along x over each cell, so the
//! strip forces do not depend on the grid (the adhesion solution has Carter's 1/sqrt
//! singularity at the trailing edge, which point values would miss by ~sqrt(dx/a)); one factor
//! over all strips makes the grid normal force exactly N, so full sliding gives exactly μN.
//! Per-element slip is not part of the published method: here it is s = w' + L·Δq/Δx (the FASTSIM
//! kinematic relation applied to FaStrip's tractions — rigid slip plus the elastic term, seed 001
//! eq. 2-6) in the slip zone, zero in adhesion; the power density is max(0, −q·s)·V.
//!
//! Signs and grid: [`crate::contact::tangential`], [`crate::contact::local`]. Checked with φ → 0
//! against Carter's strip solution and with small spin against Kalker's linear −G c³ C23 φ.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::error::ContactError;
use super::fastsim::{
    check_grid, march_strip, pressure_scale, summarise, BoundPressure, Flexibilities, TractionBound,
};
use super::kalker::kalker_coefficients_unchecked;
use super::local::{LocalSolution, PatchElement, SlipState};
use super::patch_problem::{PatchProblem, TangentialForces};

/// Grid of a FaStrip solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FastripOptions {
    pub nx: usize,
    pub ny: usize,
}

impl Default for FastripOptions {
    fn default() -> Self {
        Self { nx: 20, ny: 20 }
    }
}

/// Strip-theory creepages (−) of step 2.
#[derive(Debug, Clone, Copy)]
struct StripCreepages {
    xi: f64,
    eta: f64,
    phi: f64,
}

/// Solves `problem` with FaStrip; the local solution is written into `local`.
pub fn fastrip(
    problem: &PatchProblem,
    options: &FastripOptions,
    local: &mut LocalSolution,
) -> Result<TangentialForces, ContactError> {
    problem.validate()?;
    check_grid("FaStrip", options.nx, options.ny)?;
    let (a, b, n) = (problem.a, problem.b, problem.normal_force);
    let nu = problem.material.poisson;
    let g = problem.material.shear_modulus_pa;
    let coeff = kalker_coefficients_unchecked(a / b, nu);
    let flex = Flexibilities::new(a, b, g, coeff);
    local.layout_strips(a, b, options.nx, options.ny);

    // Step 3: FASTSIM with the compensated parabolic bound, for the slip directions.
    let compensated = if a < b {
        (1.0 + (1.0 - a / b).powi(4)) * n
    } else {
        n
    };
    let bound = BoundPressure {
        scale: pressure_scale(local, a, b, compensated, TractionBound::Parabolic),
        inv_a2: 1.0 / (a * a),
        inv_b2: 1.0 / (b * b),
        bound: TractionBound::Parabolic,
    };
    let single = single_flexibility(problem, flex);
    let nx = local.nx;
    for j in 0..local.ny {
        let strip = local.strips[j];
        let row = &mut local.elements[j * nx..(j + 1) * nx];
        march_strip(problem, flex, &strip, bound, row);
        if row.first().is_some_and(|e| e.state == SlipState::Slip) {
            march_strip(problem, single, &strip, bound, row);
        }
    }
    // Keep the FASTSIM directions, then switch the pressure to Hertz.
    for e in &mut local.elements {
        let t = e.traction;
        let norm = t.norm();
        e.traction = if norm > 0.0 { t / norm } else { t };
    }
    // Cell averages of the Hertz pressure, normalised over the strips to a grid sum of N.
    let p0 = problem.hertz_p0();
    let weight = fill_cell_average_pressure(local, a, p0, n);

    let mu = problem.friction;
    let scale_factor = 2.0 * (1.0 - nu) * g / (PI * PI * mu * p0);
    let sc = StripCreepages {
        xi: -scale_factor * coeff.c11 * problem.creepage.longitudinal,
        eta: -scale_factor * coeff.c22 * problem.creepage.lateral,
        phi: -3.0 * g * (a * b).sqrt() * coeff.c23 * problem.creepage.spin / (2.0 * PI * mu * p0),
    };
    for j in 0..local.ny {
        let strip = local.strips[j];
        let row = &mut local.elements[j * nx..(j + 1) * nx];
        strip_tractions(
            row,
            &sc,
            strip.y,
            strip.half_length,
            strip.dx,
            a,
            nu,
            mu,
            weight * p0,
        );
        strip_slip(row, problem, flex, strip.y, strip.half_length);
    }
    Ok(summarise(problem, local))
}

/// The single flexibility L_t of step 1 (falls back to the three when all creepages vanish).
fn single_flexibility(problem: &PatchProblem, flex: Flexibilities) -> Flexibilities {
    let c = problem.creepage;
    let root_ab = (problem.a * problem.b).sqrt();
    let norm = (c.longitudinal.powi(2) + c.lateral.powi(2) + (root_ab * c.spin).powi(2)).sqrt();
    if norm == 0.0 {
        return flex;
    }
    let lt = (c.longitudinal.abs() * flex.l1
        + c.lateral.abs() * flex.l2
        + root_ab * c.spin.abs() * flex.l3)
        / norm;
    Flexibilities {
        l1: lt,
        l2: lt,
        l3: lt,
    }
}

/// Steps 4–6 on one strip: element tractions and states (the FASTSIM direction is in
/// `traction` on entry, the grid Hertz pressure in `pressure`).
///
/// Each cell gets the **cell average** of the closed-form traction: the adhesion part of the
/// cell is integrated exactly (the strip solution has Carter's 1/sqrt singularity at the
/// trailing edge when d → 0, which a midpoint value would miss by ~sqrt(dx/a)), the slip part
/// contributes μ·p_n over its length. A cell is flagged as slipping when the slip zone carries
/// more of its normal load than the adhesion zone.
#[allow(clippy::too_many_arguments)]
fn strip_tractions(
    row: &mut [PatchElement],
    sc: &StripCreepages,
    y: f64,
    half_length: f64,
    dx: f64,
    a: f64,
    nu: f64,
    mu: f64,
    p0: f64,
) {
    let lon = sc.xi - sc.phi * y / a;
    let one_minus = 1.0 - sc.phi * sc.phi;
    let discriminant = sc.eta * sc.eta + one_minus * lon * lon;
    let d = if one_minus > 0.0 && discriminant >= 0.0 {
        (discriminant.sqrt() + sc.eta * sc.phi) / one_minus * a / (1.0 - nu)
    } else {
        f64::INFINITY
    };
    let full_slide = !(d >= 0.0 && d < half_length);
    let lat = sc.eta + sc.phi * d / a;
    let s = lon.hypot(lat);
    let (kappa, lambda) = if s > 0.0 && !full_slide {
        (lon / s, lat / s)
    } else {
        (0.0, 0.0)
    };
    let lambda_prime = lambda - sc.phi;
    let amplitude = mu * p0 / a;
    let boundary = if full_slide {
        f64::INFINITY
    } else {
        -half_length + 2.0 * d
    };
    let inner_radius = half_length - d;
    // ∫ over the full cell of the outer semi-ellipse, from the cell-average pressure.
    let to_outer_integral = dx * a / p0;
    // Primitive of the inner semi-ellipse, carried from cell boundary to cell boundary so that
    // each boundary costs one asin.
    let mut inner_hi = semi_ellipse_primitive(half_length, d, inner_radius);
    for e in row.iter_mut() {
        let (lo, hi) = (e.x - 0.5 * dx, e.x + 0.5 * dx);
        let outer_full = e.pressure * to_outer_integral;
        let (outer_adhesion, inner_adhesion) = if lo >= boundary {
            let inner_lo = semi_ellipse_primitive(lo, d, inner_radius);
            let inner = inner_hi - inner_lo;
            inner_hi = inner_lo;
            (outer_full, inner)
        } else if hi > boundary {
            // The slip boundary cuts this cell; the inner support starts exactly there.
            let outer = semi_ellipse_primitive(hi, 0.0, half_length)
                - semi_ellipse_primitive(boundary, 0.0, half_length);
            let inner = inner_hi - semi_ellipse_primitive(boundary, d, inner_radius);
            (outer, inner)
        } else {
            (0.0, 0.0)
        };
        let outer_slip = (outer_full - outer_adhesion).max(0.0);
        let tx = amplitude * kappa * (outer_adhesion - inner_adhesion) / dx;
        let ty = amplitude * (lambda * outer_adhesion - lambda_prime * inner_adhesion) / dx;
        // traction holds the FASTSIM unit direction on entry; the slip part carries μ·p_n
        // integrated over its length.
        let slip_share = amplitude * outer_slip / dx;
        e.traction.x = tx + slip_share * e.traction.x;
        e.traction.y = ty + slip_share * e.traction.y;
        e.state = if outer_slip > outer_adhesion {
            SlipState::Slip
        } else {
            SlipState::Adhesion
        };
    }
}

/// Sets every element's pressure to the cell average of the Hertz pressure
/// (p0/a)·sqrt(a_j² − x²), exact along x, scaled by one factor for all strips so that the grid
/// sum is N (the strips' midpoint sum in y is the only quadrature). Returns that factor.
fn fill_cell_average_pressure(
    local: &mut LocalSolution,
    a: f64,
    p0: f64,
    normal_force: f64,
) -> f64 {
    let nx = local.nx;
    let mut total = 0.0;
    for (j, strip) in local.strips.iter().enumerate() {
        let r = strip.half_length;
        let mut upper = semi_ellipse_primitive(r, 0.0, r);
        for e in &mut local.elements[j * nx..(j + 1) * nx] {
            let lower = semi_ellipse_primitive(e.x - 0.5 * strip.dx, 0.0, r);
            e.pressure = p0 / a * (upper - lower) / strip.dx;
            upper = lower;
        }
        total += p0 / a * 0.5 * std::f64::consts::PI * r * r * strip.dy;
    }
    let weight = if total > 0.0 {
        normal_force / total
    } else {
        1.0
    };
    for e in &mut local.elements {
        e.pressure *= weight;
    }
    weight
}

/// ∫ from c − r to x of sqrt(r² − (t − c)²) dt, minus πr²/4 (x clamped to the support): the
/// primitive ½[u sqrt(r² − u²) + r² asin(u/r)], u = x − c.
fn semi_ellipse_primitive(x: f64, c: f64, r: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    let u = (x - c).clamp(-r, r);
    0.5 * (u * (r * r - u * u).max(0.0).sqrt() + r * r * (u / r).asin())
}

/// Slip velocity and power density of a strip from its tractions (see the module docs).
fn strip_slip(
    row: &mut [PatchElement],
    problem: &PatchProblem,
    flex: Flexibilities,
    y: f64,
    half_length: f64,
) {
    let c = problem.creepage;
    let speed = problem.rolling_speed;
    let (mut qx, mut qy) = (0.0, 0.0);
    let mut x_prev = half_length;
    for e in row.iter_mut() {
        let step = x_prev - e.x;
        let x_mid = 0.5 * (x_prev + e.x);
        if e.state == SlipState::Slip && step > 0.0 {
            let sx = flex.l1
                * ((e.traction.x - qx) / step + c.longitudinal / flex.l1 - c.spin * y / flex.l3);
            let sy = flex.l2
                * ((e.traction.y - qy) / step + c.lateral / flex.l2 + c.spin * x_mid / flex.l3);
            e.slip_velocity.x = speed * sx;
            e.slip_velocity.y = speed * sy;
            e.friction_power_density = (-(e.traction.x * sx + e.traction.y * sy)).max(0.0) * speed;
        } else {
            e.slip_velocity.x = 0.0;
            e.slip_velocity.y = 0.0;
            e.friction_power_density = 0.0;
        }
        qx = e.traction.x;
        qy = e.traction.y;
        x_prev = e.x;
    }
}
