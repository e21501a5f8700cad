//! The nominal wheel profile of the A32 tram (Stockholm Tvärbanan), generated from what seed
//! 001 §3.2.1 gives and stated assumptions for the rest.
//!
//! **Given** (seed 001 §3.2.1; its Figure 3-9, the drawing, is not in the seed's text): the
//! tread is inclined 1:40, "a short outer section at the field side is inclined 1:10", the
//! straight flange is inclined "nominally 62 degrees (1:1.88)", the wheels are resilient with
//! a nominal diameter of 630 mm.
//!
//! **Assumed** (no drawing or table of the profile was found; each value is chosen to be
//! plausible for a light-rail wheel and to measure sensibly under railwear's conventions):
//! * **Frame and datum**: the EN 13715 convention that [`crate::profile::measures`] uses —
//!   tread datum 70 mm from the inner face (flange back, y = −70 mm), z = 0 on the tread
//!   there. The 630 mm is taken as the diameter at this datum, so the rolling radius at
//!   y = 0 is 315 mm ([`NOMINAL_RADIUS_M`], the A32 vehicle file's `radius_mm`).
//! * **Flange height Sh = 28 mm**, S1002's nominal: the A32 fleet's operator limits
//!   (Sd ≥ 27.5, Sh ≤ 36, qR ≥ 6.5 mm, `fleets/a32.toml`) were set for the S1002 that stood
//!   in, and keep their Sh margin; the BV50 gauge corner ends 14.2 mm below the crown, so a
//!   28 mm flange meets the rail's corner and flank on its straight part. Tram and light-rail
//!   flanges are commonly 20–30 mm high (from memory, UNCONFIRMED).
//! * **Flange thickness Sd = 30 mm** at 10 mm below the datum level (EN 15313's Sd height):
//!   2.5 mm above the fleet's 27.5 mm limit, thinner than S1002's 32.5 mm as wheels that also
//!   run in grooved rail (Tvärbanan's R60N and G56, seed 001 §3.1.2) usually are; with the
//!   vehicle file's 1360 mm back-to-back it leaves (1435 − 1360 − 2·30)/2 = 7.5 mm flangeway
//!   clearance per side on 1435 mm gauge.
//! * **Flange tip**: one arc, vertical where it leaves the inner-face plane (y = −70 mm),
//!   lowest at z = −Sh and tangent to the 62° flank through the Sd point. Those three
//!   conditions fix its radius, [`tip_radius_mm`] = 12.76 mm (S1002's tip: R12); the flange
//!   back is vertical at the inner face, as S1002's (R20.5) is where that profile begins.
//! * **Throat radius 15 mm**, tangent to the flank and the tread: a little larger than the
//!   BV50's R13 gauge corner, so the new pair does not conform there; its tangent point on
//!   the flank is 8.6 mm below the datum level, so the Sd point (10 mm) is on the straight.
//! * **Tread and outer section**: the 1:40 line passes through the datum and meets the 1:10
//!   line at y = +40 mm; an R50 arc blends them (only for tangent continuity: the kink is
//!   4.28° and the arc spans 3.7 mm); the 1:10 section runs to the outer face at y = +50 mm,
//!   i.e. a rim 120 mm wide, the 1:10 part its outer 10 mm ("short"). With the 1360 mm
//!   back-to-back on 1435 mm gauge, the BV50 head at 1:40 reaches 38.9 mm field-side of the
//!   datum for a centred wheelset: the relief starts at the rail's field-side edge.
//!
//! Every joint is tangent-continuous (arcs tangent to the lines), so the contact code's
//! curvature stays finite: the largest is the tip's, 1/12.76 mm⁻¹.
//!
//! The new wheel measures Sh 28.000, Sd 30.000, qR 10.38 mm (checked in
//! `tests/suite/standard_profiles_seed.rs`).
//!
//! Units: mm in this module's constants and sections (the internal frame's axes: y to the
//! field side, z up, material above), m in the returned [`Profile`].

use std::f64::consts::{FRAC_PI_2, PI};

use super::plane::{add, heading, intersect, scale, sub, P};
use super::{profile_from_dense_mm, sample_sections, Section};
use crate::profile::clean::DATUM_FROM_INNER_FACE_M;
use crate::profile::measures::SD_HEIGHT_M;
use crate::profile::{GeometryError, Profile, ProfileKind, MM};

/// Tread inclination (dz/dy), 1:40 — seed 001 §3.2.1.
pub const TREAD_SLOPE: f64 = 1.0 / 40.0;
/// Inclination of the short field-side section (dz/dy), 1:10 — seed 001 §3.2.1.
pub const CHAMFER_SLOPE: f64 = 1.0 / 10.0;
/// Angle of the straight flange flank to the wheel axis (degrees), 62° (1:1.88) — seed 001
/// §3.2.1.
pub const FLANK_ANGLE_DEG: f64 = 62.0;
/// Rolling radius at the tread datum (m): half the 630 mm nominal diameter, seed 001 §3.2.1
/// (taken at the datum: assumed, the EN 13715 convention).
pub const NOMINAL_RADIUS_M: f64 = 0.315;

/// Flange height Sh (mm) — assumed, S1002's nominal (see the module header).
pub const FLANGE_HEIGHT_MM: f64 = 28.0;
/// Flange thickness Sd at 10 mm below the datum level (mm) — assumed (see the header).
pub const FLANGE_THICKNESS_MM: f64 = 30.0;
/// Throat (flange root) radius (mm) — assumed, just above the BV50's R13 corner.
pub const THROAT_RADIUS_MM: f64 = 15.0;
/// Lateral position where the 1:40 and 1:10 lines meet (mm from the datum) — assumed.
pub const CHAMFER_START_Y_MM: f64 = 40.0;
/// Radius of the arc blending the 1:40 tread into the 1:10 section (mm) — assumed.
pub const CHAMFER_BLEND_RADIUS_MM: f64 = 50.0;
/// Lateral position of the outer face (mm from the datum): a 120 mm rim — assumed.
pub const FIELD_END_Y_MM: f64 = 50.0;

/// Chord of the construction polyline (mm): it deviates from an arc of radius r by
/// chord²/(8r) ≤ 1e-6 mm on the tip arc.
const CHORD_MM: f64 = 0.01;

/// Inner face (flange back) position, y (mm): −70 mm, the datum convention.
fn inner_face_y_mm() -> f64 {
    -DATUM_FROM_INNER_FACE_M / MM
}

/// Flank angle (rad).
fn flank_angle() -> f64 {
    FLANK_ANGLE_DEG.to_radians()
}

/// The flank point at which Sd is measured (mm): Sd from the inner face, 10 mm below the
/// datum level.
pub fn sd_point_mm() -> P {
    (inner_face_y_mm() + FLANGE_THICKNESS_MM, -SD_HEIGHT_M / MM)
}

/// Radius of the flange-tip arc (mm). Its centre is (−70 + r, −Sh + r) (tangent to the
/// inner-face plane, lowest at −Sh); it is tangent to the flank through the Sd point
/// (Sd − 70, −10) at angle α, i.e. its distance to that line is r on the material side:
/// (r − Sd)·sin α + (Sh − 10 − r)·cos α = −r.
pub fn tip_radius_mm() -> f64 {
    let (sin, cos) = flank_angle().sin_cos();
    let sd_height = SD_HEIGHT_M / MM;
    (FLANGE_THICKNESS_MM * sin - (FLANGE_HEIGHT_MM - sd_height) * cos) / (1.0 + sin - cos)
}

/// A fillet of radius `r` between the line through `p1` heading `a1` and the line through
/// `p2` heading `a2` (mm, rad; travel from the first line to the second).
fn fillet(p1: P, a1: f64, p2: P, a2: f64, r: f64) -> (P, Section, P) {
    let (d1, d2) = (heading(a1), heading(a2));
    let corner = intersect(p1, d1, p2, d2);
    let turn = a2 - a1; // > 0: counter-clockwise
    let tangent_len = r * (turn.abs() / 2.0).tan();
    let start = sub(corner, scale(d1, tangent_len));
    let end = add(corner, scale(d2, tangent_len));
    // The centre lies on the inside of the turn; the radius to the start is perpendicular.
    let side = if turn > 0.0 { -FRAC_PI_2 } else { FRAC_PI_2 };
    let centre = sub(start, scale(heading(a1 + side), r));
    let arc = Section::Arc {
        centre,
        radius: r,
        from_angle: a1 + side,
        to_angle: a2 + side,
    };
    (start, arc, end)
}

/// The profile's analytic sections (mm), flange back first: tip arc, flank, throat arc,
/// tread, blend arc, outer section.
pub fn sections_mm() -> Vec<Section> {
    let alpha = flank_angle();
    let beta = TREAD_SLOPE.atan();
    let gamma = CHAMFER_SLOPE.atan();
    let r_tip = tip_radius_mm();
    let tip_centre = (inner_face_y_mm() + r_tip, -FLANGE_HEIGHT_MM + r_tip);
    let flank_start = add(tip_centre, scale(heading(alpha - FRAC_PI_2), r_tip));
    let datum = (0.0, 0.0);
    let (flank_end, throat, tread_start) =
        fillet(sd_point_mm(), alpha, datum, beta, THROAT_RADIUS_MM);
    let knee = (CHAMFER_START_Y_MM, CHAMFER_START_Y_MM * TREAD_SLOPE);
    let (tread_end, blend, chamfer_start) =
        fillet(datum, beta, knee, gamma, CHAMFER_BLEND_RADIUS_MM);
    let end = (
        FIELD_END_Y_MM,
        knee.1 + (FIELD_END_Y_MM - knee.0) * CHAMFER_SLOPE,
    );
    vec![
        Section::Arc {
            centre: tip_centre,
            radius: r_tip,
            from_angle: PI,
            to_angle: 1.5 * PI + alpha,
        },
        Section::Line {
            from: flank_start,
            to: flank_end,
        },
        throat,
        Section::Line {
            from: tread_start,
            to: tread_end,
        },
        blend,
        Section::Line {
            from: chamfer_start,
            to: end,
        },
    ]
}

/// The new A32 wheel in the internal frame, points every `spacing_m` of arc length.
pub fn a32(spacing_m: f64) -> Result<Profile, GeometryError> {
    let dense = sample_sections(&sections_mm(), CHORD_MM);
    profile_from_dense_mm(ProfileKind::Wheel, &dense, spacing_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tip_radius_satisfies_its_three_conditions() {
        // Lowest point at −Sh, vertical at the inner face, tangent to the flank: each holds
        // to rounding (1e-12 mm on values of tens of mm).
        let sections = sections_mm();
        let Section::Arc { centre, radius, .. } = sections[0] else {
            panic!("the profile starts with the tip arc")
        };
        assert!((centre.1 - radius + FLANGE_HEIGHT_MM).abs() < 1e-12);
        assert!((sections[0].start().0 - inner_face_y_mm()).abs() < 1e-12);
        let (y, z) = sections[1].start();
        let (ys, zs) = sd_point_mm();
        let slope = (zs - z) / (ys - y);
        assert!((slope - flank_angle().tan()).abs() < 1e-12, "slope {slope}");
    }

    #[test]
    fn the_sd_point_lies_on_the_straight_flank() {
        // Sd must be measured on the straight 62° flank, not on the tip or throat arcs.
        let flank = sections_mm()[1];
        let z_sd = sd_point_mm().1;
        assert!(flank.start().1 < z_sd && z_sd < flank.end().1);
    }

    #[test]
    fn the_tread_passes_through_the_datum_and_the_sections_are_in_order() {
        let s = sections_mm();
        let (a, b) = (s[3].start(), s[3].end());
        assert!(a.0 < 0.0 && b.0 > 0.0, "tread {a:?} → {b:?}");
        // z at y = 0 on the tread line: 0 to rounding.
        let z0 = a.1 - a.0 * (b.1 - a.1) / (b.0 - a.0);
        assert!(z0.abs() < 1e-12, "z(0) = {z0}");
        assert!(s[5].end().0 == FIELD_END_Y_MM);
    }
}
