//! Maintenance measures taken on profiles in the internal frame.
//!
//! Wheel (EN 15313 measuring definitions, REFERENCE.md §6.1; the tread datum is 70 mm from
//! the inner face, i.e. y = 0, inner face at y = −70 mm):
//! * **Sh**, flange height: radial (vertical) distance from the tread at the datum to the
//!   flange tip (the lowest point of the flange);
//! * **Sd**, flange thickness: lateral distance from the inner face to the flange flank at
//!   10 mm radially outside the tread datum level;
//! * **qR**: lateral distance between that Sd point and the flank point 2 mm radially inside
//!   the flange tip;
//! * radius loss at the tread datum against a reference profile in the same frame.
//!
//! The flank points are found by walking the curve by arc length from the flange tip towards
//! the tread ([`Profile::crossings_at_z`]), never through z(y), so an overhanging flange
//! (worn, steep flank) is measured correctly.
//!
//! Rail (against a reference profile in the same frame):
//! * vertical wear at the rail centreline (the lateral mid-point of the reference head at the
//!   gauge-measuring height);
//! * side wear at the gauge-measuring height, 14 mm below the reference top of rail
//!   (EN 13848-1 gauge point; REFERENCE.md §5.2);
//! * wear at 45° on the gauge corner: normal depth at the reference point whose outward
//!   normal points up and towards the track centre at 45°;
//! * worn area ([`super::wear_ops::worn_area`]).

use nalgebra::Vector2;
use serde::Serialize;

use super::clean::DATUM_FROM_INNER_FACE_M;
use super::curve::{Profile, ProfileKind, ProfilePoint};
use super::error::MeasureError;
use super::wear_ops::{depth_at, worn_area};
use super::MM;

/// Height of the Sd point above the tread datum level (m), EN 15313.
pub const SD_HEIGHT_M: f64 = 0.010;
/// Distance of the qR point from the flange tip (m), EN 15313.
pub const QR_FROM_TIP_M: f64 = 0.002;
/// Gauge-measuring depth below the top of rail (m), EN 13848-1 / REFERENCE.md §5.2.
pub const GAUGE_DEPTH_M: f64 = 0.014;

/// Sh, Sd, qR of a wheel (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WheelMeasures {
    pub flange_height: f64,
    pub flange_thickness: f64,
    pub qr: f64,
}

/// Rail wear against a reference (m, m²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RailWear {
    pub vertical_wear: f64,
    pub side_wear: f64,
    pub wear_45: f64,
    pub worn_area: f64,
}

fn not_found(measure: &'static str, reason: impl Into<String>) -> MeasureError {
    MeasureError::NotFound {
        measure,
        reason: reason.into(),
    }
}

fn require_kind(p: &Profile, kind: ProfileKind, measure: &'static str) -> Result<(), MeasureError> {
    if p.kind() == kind {
        Ok(())
    } else {
        Err(not_found(
            measure,
            format!("needs a {kind} profile, got a {}", p.kind()),
        ))
    }
}

/// Height of the tread at the datum (y = 0), m.
pub fn tread_datum_z(p: &Profile) -> Result<f64, MeasureError> {
    p.surface_z_at_y(0.0).ok_or_else(|| {
        not_found(
            "tread datum",
            "the profile does not reach y = 0 (the tread datum, 70 mm from the inner face)",
        )
    })
}

/// Arc length and height of the flange tip: the minimum of z on the spline near the lowest
/// point, by golden-section search over the neighbouring segments.
pub fn flange_tip(p: &Profile) -> (f64, f64) {
    let i = p.extreme_point_index();
    let s = p.arc_length();
    let lo = s[i.saturating_sub(1)];
    let hi = s[(i + 1).min(p.len() - 1)];
    let s_min = golden_min(|t| p.point_at(t).y, lo, hi);
    (s_min, p.point_at(s_min).y)
}

fn golden_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    for _ in 0..60 {
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - INV_PHI * (b - a);
        d = a + INV_PHI * (b - a);
    }
    0.5 * (a + b)
}

/// First crossing of height `z` after arc length `s_from` (towards the tread), if any before
/// `s_to`.
fn flank_crossing(p: &Profile, z: f64, s_from: f64, s_to: f64) -> Option<Vector2<f64>> {
    p.crossings_at_z(z)
        .into_iter()
        .find(|&s| s > s_from && s < s_to)
        .map(|s| p.point_at(s))
}

/// Sh, Sd and qR of a wheel profile in the internal frame.
pub fn wheel_measures(p: &Profile) -> Result<WheelMeasures, MeasureError> {
    require_kind(p, ProfileKind::Wheel, "wheel measures")?;
    let z_datum = tread_datum_z(p)?;
    let (s_tip, z_tip) = flange_tip(p);
    let s_datum = p
        .crossings_at_y(0.0)
        .into_iter()
        .find(|&s| s > s_tip)
        .ok_or_else(|| {
            not_found(
                "Sd",
                "no tread at y = 0 on the field side of the flange tip",
            )
        })?;
    let sd_point = flank_crossing(p, z_datum - SD_HEIGHT_M, s_tip, s_datum).ok_or_else(|| {
        not_found(
            "Sd",
            "the flank never reaches 10 mm above the tread datum level: flange too low",
        )
    })?;
    let qr_point = flank_crossing(p, z_tip + QR_FROM_TIP_M, s_tip, s_datum)
        .ok_or_else(|| not_found("qR", "no flank point 2 mm from the flange tip"))?;
    Ok(WheelMeasures {
        flange_height: z_datum - z_tip,
        flange_thickness: sd_point.x + DATUM_FROM_INNER_FACE_M,
        qr: sd_point.x - qr_point.x,
    })
}

/// Radius loss at the tread datum of `worn` against `reference` (m, positive when the worn
/// wheel is smaller). Both profiles must share the frame (inner face at y = −70 mm and the
/// same radial origin), as simulated profiles do.
pub fn radius_loss(worn: &Profile, reference: &Profile) -> Result<f64, MeasureError> {
    require_kind(worn, ProfileKind::Wheel, "radius loss")?;
    require_kind(reference, ProfileKind::Wheel, "radius loss")?;
    Ok(tread_datum_z(worn)? - tread_datum_z(reference)?)
}

/// Highest z of a rail profile (m).
pub fn top_of_rail(p: &Profile) -> f64 {
    p.points()[p.extreme_point_index()].z_m()
}

/// Gauge-side (most negative y) and field-side crossings of the height `z` (m).
fn head_sides_at(p: &Profile, z: f64) -> Option<(f64, f64)> {
    let ys: Vec<f64> = p
        .crossings_at_z(z)
        .into_iter()
        .map(|s| p.point_at(s).x)
        .collect();
    let lo = ys.iter().cloned().reduce(f64::min)?;
    let hi = ys.iter().cloned().reduce(f64::max)?;
    (ys.len() >= 2).then_some((lo, hi))
}

/// Point of the reference head whose outward normal is (−1, 1)/√2, by bisection on the
/// spline along the gauge side.
fn gauge_corner_45(p: &Profile) -> Option<(Vector2<f64>, Vector2<f64>)> {
    let g = |s: f64| {
        let n = p.normal_at(s);
        n.x + n.y
    };
    let s_top = p.arc_length()[p.extreme_point_index()];
    // Walk from the top towards the gauge side until the normal passes 45°.
    let arc = p.arc_length();
    let mut k = p.extreme_point_index();
    while k > 0 && g(arc[k - 1]) > 0.0 {
        k -= 1;
    }
    if k == 0 || arc[k] > s_top {
        return None;
    }
    let (mut a, mut b) = (arc[k - 1], arc[k]);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if g(m) > 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    let s = 0.5 * (a + b);
    Some((p.point_at(s), p.normal_at(s)))
}

/// Rail wear of `worn` against `reference`, both in the same frame.
pub fn rail_wear(worn: &Profile, reference: &Profile) -> Result<RailWear, MeasureError> {
    require_kind(worn, ProfileKind::Rail, "rail wear")?;
    require_kind(reference, ProfileKind::Rail, "rail wear")?;
    let gauge_z = top_of_rail(reference) - GAUGE_DEPTH_M;
    let (ref_gauge, ref_field) = head_sides_at(reference, gauge_z).ok_or_else(|| {
        not_found(
            "side wear",
            "the reference head does not reach 14 mm below its top",
        )
    })?;
    let (worn_gauge, _) = head_sides_at(worn, gauge_z).ok_or_else(|| {
        not_found(
            "side wear",
            "the worn head does not reach 14 mm below the reference top",
        )
    })?;
    let centre = 0.5 * (ref_gauge + ref_field);
    let z_ref = reference.surface_z_at_y(centre);
    let z_worn = worn.surface_z_at_y(centre);
    let vertical_wear = match (z_ref, z_worn) {
        (Some(r), Some(w)) => r - w,
        _ => {
            return Err(not_found(
                "vertical wear",
                format!(
                    "a profile does not reach the rail centreline y = {:.2} mm",
                    centre / MM
                ),
            ))
        }
    };
    let (corner, normal) = gauge_corner_45(reference).ok_or_else(|| {
        not_found(
            "45° wear",
            "the reference head has no gauge corner whose normal reaches 45°",
        )
    })?;
    let wear_45 = depth_at(normal, corner, worn).ok_or_else(|| {
        not_found(
            "45° wear",
            "the worn profile does not cross the 45° line through the gauge corner",
        )
    })?;
    Ok(RailWear {
        vertical_wear,
        side_wear: worn_gauge - ref_gauge,
        wear_45,
        worn_area: worn_area(reference, worn),
    })
}
