//! The profile update after a step (seed 000 eq. 12, seed 002 §5 steps 5–7, seed 003 §5,
//! seed 004 §2): smooth the scaled wear depth, remove it along the outward normal,
//! re-parameterise by arc length. The geometry lives in [`crate::profile::wear_ops`].
//!
//! Smoothing choices (closed set):
//! * `gaussian` (default): area-conserving Gaussian kernel of a standard deviation in mm,
//!   smooth where the box is not (issue 21; [`crate::profile::wear_ops::smooth_depth_gaussian`]);
//! * `moving_average`: area-conserving moving average of a window in mm (seed 004);
//! * `parabolic_spline`: the C1 piecewise-parabola smoothing of seed 003 §5 — a quadratic
//!   B-spline fitted to the depth by least squares with the trapezoid weights of the nodes.
//!   Because the B-splines sum to one, the residual is orthogonal to a constant and the fit
//!   keeps the worn area; where the fit dips below zero it is clipped and the positive part
//!   rescaled to the same area.

use std::borrow::Cow;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::load::WearLoad;
use super::step::StepDepth;
use crate::profile::wear_ops::{
    check_depth, remove_and_reparameterise, smooth_depth, smooth_depth_gaussian, trapezoid_weights,
};
use crate::profile::{GeometryError, Profile, MM};

/// How a wear-depth distribution is smoothed before removal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum Smoothing {
    None,
    Gaussian { sigma_mm: f64 },
    MovingAverage { window_mm: f64 },
    ParabolicSpline { knot_spacing_mm: f64 },
}

impl Default for Smoothing {
    /// A Gaussian of σ = 1 mm. The contact resolves no feature narrower than its patch, and
    /// the narrowest Hertzian patches of the bundled cases (flange contact) are b ≈ 1–2 mm
    /// across half-width; σ = 1 mm removes the single-strip ripple of a 20-strip FASTSIM grid
    /// and the one-node spikes of the wear map's seizure region, and stays narrow against the
    /// ≈ 10–70 mm width of wear bands. A step sized on the smoothed depth D turns the surface
    /// by at most ≈ 0.61·D/σ (0.18 rad for D = 0.3 mm). (Until issue 21 the default was a
    /// 2 mm box, whose walls one node wide folded the rails' gauge faces into loops.)
    fn default() -> Self {
        Smoothing::Gaussian { sigma_mm: 1.0 }
    }
}

impl Smoothing {
    /// Smoothed depth at the profile nodes.
    pub fn apply(
        &self,
        profile: &Profile,
        depth: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<(), GeometryError> {
        match *self {
            Smoothing::None => {
                out.clear();
                out.extend_from_slice(depth);
                Ok(())
            }
            Smoothing::Gaussian { sigma_mm } => {
                smooth_depth_gaussian(profile.arc_length(), depth, sigma_mm * MM, out)
            }
            Smoothing::MovingAverage { window_mm } => {
                smooth_depth(profile.arc_length(), depth, window_mm * MM, out)
            }
            Smoothing::ParabolicSpline { knot_spacing_mm } => {
                parabolic_spline_fit(profile.arc_length(), depth, knot_spacing_mm * MM, out)
            }
        }
    }
}

/// Quadratic (C1) B-spline basis on uniform knots `t_k = k·h` over [0, L]: value of basis
/// `k` (k = 0 … m+1) at `s`.
fn quadratic_bspline(k: usize, s: f64, h: f64) -> f64 {
    // Basis k is centred at (k − 0.5)·h and spans [(k − 2)h, (k + 1)h].
    let u = s / h - (k as f64 - 2.0);
    if (0.0..1.0).contains(&u) {
        0.5 * u * u
    } else if (1.0..2.0).contains(&u) {
        0.75 - (u - 1.5).powi(2)
    } else if (2.0..3.0).contains(&u) {
        0.5 * (3.0 - u).powi(2)
    } else {
        0.0
    }
}

/// Weighted least-squares quadratic-spline fit of `depth` (see the module docs).
fn parabolic_spline_fit(
    s: &[f64],
    depth: &[f64],
    spacing: f64,
    out: &mut Vec<f64>,
) -> Result<(), GeometryError> {
    if spacing.is_nan() || spacing <= 0.0 {
        return Err(GeometryError::NonPositive {
            what: "parabolic spline knot spacing",
            value: spacing,
        });
    }
    let length = s[s.len() - 1] - s[0];
    let intervals = (length / spacing).ceil().max(1.0) as usize;
    let h = length / intervals as f64;
    let m = intervals + 2;
    let mut w = Vec::new();
    trapezoid_weights(s, &mut w);
    let mut normal = DMatrix::<f64>::zeros(m, m);
    let mut rhs = DVector::<f64>::zeros(m);
    for ((&si, &di), &wi) in s.iter().zip(depth).zip(&w) {
        let x = (si - s[0]).min(length * (1.0 - 1e-15));
        let first = ((x / h).floor() as usize).min(intervals - 1);
        for a in first..first + 3 {
            let ba = quadratic_bspline(a, x, h);
            rhs[a] += wi * ba * di;
            for b in first..first + 3 {
                normal[(a, b)] += wi * ba * quadratic_bspline(b, x, h);
            }
        }
    }
    let coef = normal
        .cholesky()
        .map(|c| c.solve(&rhs))
        .ok_or(GeometryError::NonPositive {
            what: "parabolic spline knot spacing (too fine for the points)",
            value: spacing,
        })?;
    out.clear();
    out.extend(s.iter().map(|&si| {
        let x = (si - s[0]).min(length * (1.0 - 1e-15));
        let first = ((x / h).floor() as usize).min(intervals - 1);
        (first..first + 3)
            .map(|a| coef[a] * quadratic_bspline(a, x, h))
            .sum::<f64>()
    }));
    clip_keeping_area(out, depth, &w);
    Ok(())
}

/// Clips negative depths to zero and rescales to the area of `reference`.
fn clip_keeping_area(values: &mut [f64], reference: &[f64], w: &[f64]) {
    let target: f64 = reference.iter().zip(w).map(|(d, w)| d * w).sum();
    // `f64::max` would turn a NaN into 0; the inputs are checked finite, keep NaN visible.
    values.iter_mut().for_each(|v| {
        if *v < 0.0 {
            *v = 0.0
        }
    });
    let now: f64 = values.iter().zip(w).map(|(d, w)| d * w).sum();
    if now > 0.0 {
        let k = target / now;
        values.iter_mut().for_each(|v| *v *= k);
    }
}

/// The load that sizes a step: the load as computed (`raw`), or smoothed as the update will
/// remove it (`smoothed`). The smoothing is linear in the depth, so a step sized on the
/// smoothed load removes exactly the depth limit at its deepest point. One rule for the
/// planner's trajectories and the single-section evolution.
pub fn sizing_load<'a>(
    step_depth: StepDepth,
    smoothing: &Smoothing,
    profile: &Profile,
    load: &'a WearLoad,
) -> Result<Cow<'a, WearLoad>, GeometryError> {
    match step_depth {
        StepDepth::Raw => Ok(Cow::Borrowed(load)),
        StepDepth::Smoothed => {
            let mut smoothed = load.clone();
            smoothing.apply(profile, &load.depth, &mut smoothed.depth)?;
            Ok(Cow::Owned(smoothed))
        }
    }
}

/// Reusable buffer for [`update_profile`].
#[derive(Debug, Default, Clone)]
pub struct UpdateScratch {
    smoothed: Vec<f64>,
}

/// One profile update: smooth `depth` (m at the nodes), remove it along the normals,
/// re-parameterise at `nodes` points.
pub fn update_profile(
    profile: &Profile,
    depth: &[f64],
    smoothing: &Smoothing,
    nodes: usize,
    scratch: &mut UpdateScratch,
) -> Result<Profile, GeometryError> {
    // Check the raw depth, so an error names the point and value the caller gave.
    check_depth(profile, depth)?;
    smoothing.apply(profile, depth, &mut scratch.smoothed)?;
    remove_and_reparameterise(profile, &scratch.smoothed, nodes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_bsplines_sum_to_one() {
        // Partition of unity inside [0, L]: the property that makes the fit area-conserving.
        let h = 0.7;
        for k in 0..50 {
            let s = 0.1 + k as f64 * 0.123;
            let sum: f64 = (0..20).map(|a| quadratic_bspline(a, s, h)).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{sum} at {s}");
        }
    }

    #[test]
    fn parabolic_fit_conserves_area_and_reproduces_a_parabola() {
        let s: Vec<f64> = (0..400).map(|i| i as f64 * 0.25e-3).collect();
        // A quadratic is in the spline space: reproduced exactly (up to rounding).
        let depth: Vec<f64> = s.iter().map(|x| 1e-4 + 2e-2 * x * x).collect();
        let mut out = Vec::new();
        parabolic_spline_fit(&s, &depth, 5e-3, &mut out).unwrap();
        for (a, b) in out.iter().zip(&depth) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        // A bump: area conserved to rounding.
        let bump: Vec<f64> = s
            .iter()
            .map(|x| 1e-4 * (-((x - 0.05) / 0.004).powi(2)).exp())
            .collect();
        parabolic_spline_fit(&s, &bump, 2e-3, &mut out).unwrap();
        let mut w = Vec::new();
        trapezoid_weights(&s, &mut w);
        let area = |v: &[f64]| v.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>();
        assert!((area(&out) - area(&bump)).abs() < 1e-12 * area(&bump).max(1e-30) + 1e-22);
        assert!(out.iter().all(|v| *v >= 0.0));
    }
}
