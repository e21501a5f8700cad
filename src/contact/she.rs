//! Kalker's linear theory and the Shen–Hedrick–Elkins (SHE) saturation of it.
//!
//! * Linear (REFERENCE §1.1): F_x = −G ab C11 ξ, F_y = −G ab (C22 η + sqrt(ab) C23 φ); not
//!   bounded by friction. M_z is not modelled (C33 unconfirmed, REFERENCE §1.3).
//! * SHE (Shen, Hedrick & Elkins, Proc. 8th IAVSD Symposium 1983; REFERENCE §3.4, Part 2 §5.2, the
//!   standard textbook form — its formula is UNCONFIRMED in a public source): with
//!   F_lin = |(F_x, F_y)_lin| and u = F_lin/(μN), F = μN(u − u²/3 + u³/27) for u ≤ 3, else μN;
//!   both components are scaled by F/F_lin. The polynomial equals 1 − (1 − u/3)³, Vermeulen &
//!   Johnson's (1964) law for an adhesion area of relative size 1 − u/3, so its slip-area
//!   fraction 1 − (1 − u/3)² is reported.
//!
//! Signs: see [`crate::contact::tangential`].

use super::error::ContactError;
use super::kalker::{kalker_coefficients_unchecked, linear_forces_with};
use super::patch_problem::{PatchProblem, TangentialForces};

/// Kalker's linear forces for the patch.
pub fn kalker_linear(problem: &PatchProblem) -> Result<TangentialForces, ContactError> {
    problem.validate()?;
    let coeff = kalker_coefficients_unchecked(problem.a / problem.b, problem.material.poisson);
    let (fx, fy) = linear_forces_with(
        problem.a,
        problem.b,
        problem.creepage,
        &problem.material,
        coeff,
    );
    Ok(global_result(problem, fx, fy, 0.0))
}

/// Shen–Hedrick–Elkins forces for the patch.
pub fn shen_hedrick_elkins(problem: &PatchProblem) -> Result<TangentialForces, ContactError> {
    let linear = kalker_linear(problem)?;
    let limit = problem.friction * problem.normal_force;
    let f_lin = linear.fx.hypot(linear.fy);
    if f_lin == 0.0 {
        return Ok(linear);
    }
    let u = f_lin / limit;
    let (saturated, slip_fraction) = if u <= 3.0 {
        let adhesion = 1.0 - u / 3.0;
        (limit * (1.0 - adhesion.powi(3)), 1.0 - adhesion * adhesion)
    } else {
        (limit, 1.0)
    };
    let scale = saturated / f_lin;
    let mut out = global_result(problem, linear.fx * scale, linear.fy * scale, 0.0);
    out.slip_area_fraction = slip_fraction;
    Ok(out)
}

/// A global result with the Tγ power −(F_x ξ + F_y η + M_z φ).
pub(crate) fn global_result(problem: &PatchProblem, fx: f64, fy: f64, mz: f64) -> TangentialForces {
    let c = problem.creepage;
    TangentialForces {
        fx,
        fy,
        mz,
        slip_area_fraction: 0.0,
        friction_power_per_speed: -(fx * c.longitudinal + fy * c.lateral + mz * c.spin),
    }
}
