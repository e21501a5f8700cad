//! Normal contact of a wheel with all its contact points: the wheel's vertical load shared
//! among simultaneous points by the elastic approach, with Hertz or Kik–Piotrowski patches.
//!
//! **Load sharing** (as with a prescribed vertical force, CONTACT's Manchester set-up,
//! REFERENCE Part 2 §3.2): the wheel moves down by δ_v beyond the rigid contact. Point i, with
//! rigid vertical separation gᵢ and contact angle γᵢ, is then compressed along its normal by
//! δᵢ = (δ_v − gᵢ)·cos γᵢ (zero if negative) and carries Nᵢ(δᵢ) — Hertz: Nᵢ = Kᵢ δᵢ^{3/2}.
//! δ_v solves Σ Nᵢ cos γᵢ = Q (the normal forces' vertical components carry the vertical load;
//! tangential forces are not part of the normal problem). Σ is increasing in δ_v: for Hertz
//! points (Σ convex) Newton's method finds the root; for Kik–Piotrowski points it is bracketed
//! and bisected to 1e-12 relative.
//!
//! Units SI. Signs: contact angles as in [`crate::contact::geometry`].

use serde::{Deserialize, Serialize};

use super::error::{positive, ContactError, Side};
use super::geometry::{
    ContactGeometry, ContactPoint, LocalSeparation, SideContacts, WheelsetContact,
    MAX_POINTS_PER_WHEEL,
};
use super::hertz::{hertz_shape, HertzPatch, HertzShape};
use super::kik_piotrowski::{
    kik_piotrowski_at_approach, KikPiotrowskiOptions, KpPatch, Separation,
};
use super::material::Material;

/// Normal contact models (closed set; serde-tagged by `model`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum NormalModel {
    /// Hertz with the elliptic-integral solution.
    Hertz,
    /// Kik–Piotrowski semi-Hertzian, on the profiles' separation across each point.
    KikPiotrowski(KikPiotrowskiOptions),
}

/// Lateral half-width of the separation window of a Kik–Piotrowski patch (m): 15 mm covers
/// the widest conformal patches of worn profiles (≈ 20 mm across).
pub const KP_WINDOW_HALF_WIDTH_M: f64 = 0.015;
/// Samples of that window: 0.02 mm spacing (the KP sphere test converges to 2e-4 at 0.005 mm
/// with a patch of 2 mm; wheel patches are ≥ 5 mm wide).
pub const KP_WINDOW_SAMPLES: usize = 1501;

/// The Hertz patches of a wheel's points under vertical load Q.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HertzWheelLoad {
    /// Vertical approach δ_v beyond rigid contact (m).
    pub vertical_approach: f64,
    /// Patch per contact point (same order as the points); `None` where the point is not
    /// compressed (its separation exceeds δ_v).
    pub patches: [Option<HertzPatch>; MAX_POINTS_PER_WHEEL],
}

/// One loaded patch of a wheel, whatever the normal model.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalPatch {
    /// Index of the contact point in [`SideContacts::points`].
    pub point: usize,
    pub normal_force: f64,
    /// Semi-axes (m): Hertz's, or the KP patch's equivalent ellipse.
    pub a: f64,
    pub b: f64,
    /// Maximum pressure (Pa).
    pub p0: f64,
    /// Normal approach at the point (m).
    pub approach: f64,
    /// The KP patch (outline and lateral pressure) when that model was used.
    pub kik_piotrowski: Option<KpPatch>,
}

/// Shares vertical load Q among a wheel's contact points with Hertz patches. Does not allocate.
pub fn hertz_load_sharing(
    points: &SideContacts,
    vertical_load: f64,
    material: &Material,
) -> Result<HertzWheelLoad, ContactError> {
    positive("vertical wheel load (N)", vertical_load)?;
    material.validate()?;
    let pts = points.points();
    // A point without a Hertzian solution (conformal) is an error only if it ends up loaded.
    let mut shapes: [Option<HertzShape>; MAX_POINTS_PER_WHEEL] = [None; MAX_POINTS_PER_WHEEL];
    let mut first_error = None;
    for (i, p) in pts.iter().enumerate() {
        match hertz_shape(p.curvature, material) {
            Ok(shape) => shapes[i] = Some(shape),
            Err(e) => first_error = first_error.or(Some((i, e))),
        }
    }
    let delta_v = hertz_vertical_approach(pts, &shapes, vertical_load)?;
    if let Some((i, e)) = first_error {
        if normal_approach(&pts[i], delta_v) > 0.0 {
            return Err(e);
        }
    }
    let mut out = HertzWheelLoad {
        vertical_approach: delta_v,
        ..Default::default()
    };
    for (i, p) in pts.iter().enumerate() {
        let approach = normal_approach(p, delta_v);
        if approach > 0.0 {
            if let Some(shape) = shapes[i] {
                out.patches[i] = Some(shape.at_approach(approach)?);
            }
        }
    }
    Ok(out)
}

/// Normal contact of one wheel of a solved wheelset with `model`: every loaded patch.
pub fn normal_contact(
    model: &NormalModel,
    geometry: &ContactGeometry,
    contact: &WheelsetContact,
    side: Side,
    vertical_load: f64,
    material: &Material,
) -> Result<Vec<NormalPatch>, ContactError> {
    let points = contact.side(side);
    match model {
        NormalModel::Hertz => {
            let loads = hertz_load_sharing(points, vertical_load, material)?;
            Ok(loads
                .patches
                .iter()
                .enumerate()
                .filter_map(|(i, p)| {
                    p.map(|h| NormalPatch {
                        point: i,
                        normal_force: h.normal_force,
                        a: h.a,
                        b: h.b,
                        p0: h.p0,
                        approach: h.approach,
                        kik_piotrowski: None,
                    })
                })
                .collect())
        }
        NormalModel::KikPiotrowski(options) => {
            kp_normal_contact(geometry, contact, side, vertical_load, material, options)
        }
    }
}

fn kp_normal_contact(
    geometry: &ContactGeometry,
    contact: &WheelsetContact,
    side: Side,
    vertical_load: f64,
    material: &Material,
    options: &KikPiotrowskiOptions,
) -> Result<Vec<NormalPatch>, ContactError> {
    positive("vertical wheel load (N)", vertical_load)?;
    let pts = contact.side(side).points();
    let windows: Vec<LocalSeparation> = pts
        .iter()
        .map(|p| point_window(geometry, contact, side, p))
        .collect();
    let force = |i: usize, approach: f64| -> Result<f64, ContactError> {
        if approach <= 0.0 {
            return Ok(0.0);
        }
        Ok(kp_patch(&windows[i], material, approach, options)?.map_or(0.0, |p| p.normal_force))
    };
    let delta_v = solve_vertical_approach(pts, vertical_load, force)?;
    let mut out = Vec::new();
    for (i, p) in pts.iter().enumerate() {
        let approach = normal_approach(p, delta_v);
        if approach <= 0.0 {
            continue;
        }
        if let Some(kp) = kp_patch(&windows[i], material, approach, options)? {
            out.push(NormalPatch {
                point: i,
                normal_force: kp.normal_force,
                a: kp.equivalent_a,
                b: kp.equivalent_b,
                p0: kp.p0,
                approach,
                kik_piotrowski: Some(kp),
            });
        }
    }
    Ok(out)
}

/// The separation window of one point, cut at the ridges on either side of it so that a
/// neighbouring point's dip is not counted twice, and shifted so the point's own minimum is 0.
fn point_window(
    geometry: &ContactGeometry,
    contact: &WheelsetContact,
    side: Side,
    p: &ContactPoint,
) -> LocalSeparation {
    let mut w = LocalSeparation::default();
    geometry.local_separation(
        contact,
        side,
        p,
        KP_WINDOW_HALF_WIDTH_M,
        KP_WINDOW_SAMPLES,
        &mut w,
    );
    let n = w.gap.len();
    let centre = n / 2;
    // The point's own minimum within ±0.5 mm of the centre.
    let reach = ((0.5e-3 / (2.0 * KP_WINDOW_HALF_WIDTH_M)) * (n - 1) as f64).ceil() as usize;
    let (lo, hi) = (centre.saturating_sub(reach), (centre + reach).min(n - 1));
    let own = (lo..=hi)
        .min_by(|&i, &j| w.gap[i].total_cmp(&w.gap[j]))
        .unwrap_or(centre);
    let floor = w.gap[own];
    // Walk outwards while the gap keeps rising (or stays flat): the ridge ends the window.
    let mut start = own;
    while start > 0 && w.gap[start - 1] >= w.gap[start] {
        start -= 1;
    }
    let mut end = own;
    while end + 1 < n && w.gap[end + 1] >= w.gap[end] {
        end += 1;
    }
    LocalSeparation {
        y: w.y[start..=end].to_vec(),
        gap: w.gap[start..=end].iter().map(|g| g - floor).collect(),
        radius_x: w.radius_x[start..=end].to_vec(),
    }
}

/// The KP patch of a window at a normal approach, if any.
fn kp_patch(
    window: &LocalSeparation,
    material: &Material,
    approach: f64,
    options: &KikPiotrowskiOptions,
) -> Result<Option<KpPatch>, ContactError> {
    if window.y.len() < 3 {
        return Ok(None);
    }
    let sep = Separation {
        y: &window.y,
        gap: &window.gap,
        radius_x: &window.radius_x,
    };
    match kik_piotrowski_at_approach(&sep, material, approach, options) {
        Ok(sol) => Ok(sol
            .patches
            .into_iter()
            .min_by(|a, b| a.origin_y.abs().total_cmp(&b.origin_y.abs()))),
        Err(ContactError::NoInterpenetration) => Ok(None),
        Err(e) => Err(e),
    }
}

/// δ_v for Hertz points: Σ kᵢ (δ_v − gᵢ)₊^{3/2} = Q with kᵢ = K_H,ᵢ cos^{5/2} γᵢ, by Newton's
/// method. The sum is convex and increasing in δ_v, so starting from the lower bound
/// g_min + (Q/Σk)^{2/3} the first step lands right of the root and the rest converge
/// monotonically from the right (to 1e-13 relative in a few steps).
fn hertz_vertical_approach(
    points: &[ContactPoint],
    shapes: &[Option<HertzShape>; MAX_POINTS_PER_WHEEL],
    load: f64,
) -> Result<f64, ContactError> {
    let mut k = [0.0; MAX_POINTS_PER_WHEEL];
    for (i, p) in points.iter().enumerate() {
        let cos = p.contact_angle.cos().max(0.0);
        k[i] = shapes[i].map_or(0.0, |s| s.force_coefficient() * cos * cos * cos.sqrt());
    }
    let total: f64 = k.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return Err(ContactError::NonPositive {
            what: "vertical stiffness of the wheel's contact points",
            value: total,
        });
    }
    let floor = points
        .iter()
        .map(|p| p.separation)
        .fold(f64::INFINITY, f64::min)
        .max(0.0);
    let mut delta = floor + (load / total).powf(2.0 / 3.0);
    for _ in 0..50 {
        let (mut f, mut df) = (-load, 0.0);
        for (i, p) in points.iter().enumerate() {
            let d = delta - p.separation;
            if d > 0.0 && k[i] > 0.0 {
                let root = d.sqrt();
                f += k[i] * d * root;
                df += 1.5 * k[i] * root;
            }
        }
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        delta -= step;
        if step.abs() <= 1e-13 * delta.abs() {
            return Ok(delta);
        }
    }
    if delta.is_finite() && delta > 0.0 {
        Ok(delta)
    } else {
        Err(ContactError::NoConvergence {
            what: "Hertz load sharing (vertical approach)",
            iterations: 50,
        })
    }
}

/// δᵢ = (δ_v − gᵢ)·cos γᵢ, ≥ 0.
fn normal_approach(p: &ContactPoint, delta_v: f64) -> f64 {
    ((delta_v - p.separation) * p.contact_angle.cos()).max(0.0)
}

/// δ_v with Σ Nᵢ(δᵢ)·cos γᵢ = Q, by bracketing and bisection in ln δ_v.
fn solve_vertical_approach(
    points: &[ContactPoint],
    load: f64,
    force: impl Fn(usize, f64) -> Result<f64, ContactError>,
) -> Result<f64, ContactError> {
    if points.is_empty() {
        return Err(ContactError::NonPositive {
            what: "number of contact points",
            value: 0.0,
        });
    }
    let vertical = |delta_v: f64| -> Result<f64, ContactError> {
        let mut total = 0.0;
        for (i, p) in points.iter().enumerate() {
            let approach = normal_approach(p, delta_v);
            if approach > 0.0 {
                total += force(i, approach)? * p.contact_angle.cos();
            }
        }
        Ok(total)
    };
    let floor = points
        .iter()
        .map(|p| p.separation)
        .fold(f64::INFINITY, f64::min)
        .max(0.0);
    // Bracket: grow the approach beyond the first touching point until the load is exceeded.
    let mut lo = floor;
    let mut hi = floor + 1e-6;
    let mut grown = 0;
    while vertical(hi)? < load {
        lo = hi;
        hi = floor + (hi - floor) * 4.0;
        grown += 1;
        if grown > 40 {
            return Err(ContactError::NoConvergence {
                what: "vertical approach bracket",
                iterations: grown,
            });
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if vertical(mid)? < load {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::hertz::RelativeCurvature;

    fn point(separation: f64, contact_angle: f64) -> ContactPoint {
        ContactPoint {
            contact_angle,
            rolling_radius: 0.46,
            curvature: RelativeCurvature {
                rolling: 2.0 / 0.46,
                lateral: 5.0,
            },
            separation,
            ..ContactPoint::default()
        }
    }

    /// Two identical touching points share the load equally; a point whose separation exceeds
    /// the approach carries nothing; with a point at contact angle γ alone, N·cos γ = Q.
    #[test]
    fn load_sharing_closed_cases() {
        let m = Material::default();
        let both = SideContacts::from_slice(&[point(0.0, 0.02), point(0.0, 0.02)]);
        let l = hertz_load_sharing(&both, 1e4, &m).unwrap();
        let (n0, n1) = (
            l.patches[0].unwrap().normal_force,
            l.patches[1].unwrap().normal_force,
        );
        assert!((n0 - n1).abs() < 1e-9 * n0 && ((n0 + n1) * 0.02_f64.cos() - 1e4).abs() < 1e-8);
        let far = SideContacts::from_slice(&[point(0.0, 0.0), point(1e-3, 0.0)]);
        let l = hertz_load_sharing(&far, 1e4, &m).unwrap();
        assert!(l.patches[1].is_none() && (l.patches[0].unwrap().normal_force - 1e4).abs() < 1e-8);
        let flange = SideContacts::from_slice(&[point(0.0, 1.1)]);
        let l = hertz_load_sharing(&flange, 1e4, &m).unwrap();
        assert!((l.patches[0].unwrap().normal_force * 1.1_f64.cos() - 1e4).abs() < 1e-8);
        assert!(hertz_load_sharing(&flange, 0.0, &m).is_err());
    }
}
