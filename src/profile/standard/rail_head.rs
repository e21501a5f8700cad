//! The head of an EN 13674-1 Vignole (flat-bottom) rail from its drawing geometry, shared by
//! the 60E1 ([`super::uic60`]) and 50E3 ([`super::bv50`]) generators.
//!
//! Every such head is drawn the same way (the path definitions of the `rohrbecka/EN13674`
//! package, REFERENCE.md §5.2–5.3): from the crown at (0, 0) outwards, a crown arc centred on
//! the rail axis to a tabulated |y|, a tangent shoulder arc to a tabulated |y|, a tangent
//! gauge-corner arc until its tangent reaches the flank slope, the straight flank, a fillet,
//! and the underhead line through a point on the axis. Only the numbers differ between rails;
//! each rail module gives its own with their source.
//!
//! Units: mm in this module (the drawing's unit), the internal frame's axes (y to the field
//! side, z up, material below); [`HeadGeometry::inclined`] returns the profile in metres.
//! The head is symmetric: the field-side half is built and mirrored to the gauge side.

use super::plane::{add, angle, intersect, scale, sub, unit, P};
use super::{profile_from_dense_mm, sample_sections, RailInclination, Section};
use crate::profile::{GeometryError, Profile, ProfileKind};

/// Chord of the construction polyline (mm): the polyline then deviates from an arc of radius
/// r by chord²/(8r), ≤ 6.3e-6 mm on the smallest (50E3's R2) fillet.
const CHORD_MM: f64 = 0.01;

/// The drawing numbers of one rail head (mm, the upright rail, crown at (0, 0)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadGeometry {
    /// Crown radius; its centre is at (0, −r_crown).
    pub r_crown: f64,
    /// |y| where the crown arc ends.
    pub y_crown_end: f64,
    /// Shoulder radius (tangent to the crown).
    pub r_shoulder: f64,
    /// |y| where the shoulder arc ends.
    pub y_shoulder_end: f64,
    /// Gauge-corner radius (tangent to the shoulder, runs until the flank slope).
    pub r_corner: f64,
    /// Flank direction on the field side, (dy, dz): e.g. (1, −20) widens 1 mm per 20 mm down.
    pub flank_slope: P,
    /// Fillet radius between the flank and the underhead line.
    pub r_fillet: f64,
    /// The underhead line passes through this point (on the rail axis).
    pub underhead_point: P,
    /// Underhead rise on the field side, (dy, dz): (3, 1) rises 1 mm per 3 mm outwards.
    pub underhead_slope: P,
    /// |y| where the generated head stops on the underhead line.
    pub y_underhead_end: f64,
}

/// The joints of the crown, shoulder and gauge-corner arcs (mm).
struct UpperJoints {
    crown_centre: P,
    crown_end: P,
    shoulder_centre: P,
    shoulder_end: P,
    corner_centre: P,
    /// Unit outward normal at the start and at the end of the corner arc.
    corner_normal_start: P,
    corner_normal_end: P,
    /// End of the corner arc: the straight flank starts here.
    flank_start: P,
}

/// The joints of the flank–underhead fillet and the end of the half (mm).
struct LowerJoints {
    fillet_start: P,
    fillet_centre: P,
    fillet_end: P,
    end: P,
}

impl HeadGeometry {
    /// Crown, shoulder and gauge-corner arcs: centres and end points.
    fn upper_joints(&self) -> UpperJoints {
        let c1 = (0.0, -self.r_crown);
        let e1 = (
            self.y_crown_end,
            -self.r_crown + (self.r_crown.powi(2) - self.y_crown_end.powi(2)).sqrt(),
        );
        // The shoulder is tangent at e1: its centre lies on the crown's normal through e1.
        let u1 = unit(sub(e1, c1));
        let c2 = sub(e1, scale(u1, self.r_shoulder));
        let dz2 = (self.r_shoulder.powi(2) - (self.y_shoulder_end - c2.0).powi(2)).sqrt();
        let e2 = (self.y_shoulder_end, c2.1 + dz2);
        // The corner is tangent at e2 and ends where its outward normal is the flank's.
        let u2 = unit(sub(e2, c2));
        let c3 = sub(e2, scale(u2, self.r_corner));
        let flank_dir = unit(self.flank_slope);
        let n3 = (-flank_dir.1, flank_dir.0);
        let n3 = if n3.0 > 0.0 { n3 } else { scale(n3, -1.0) };
        UpperJoints {
            crown_centre: c1,
            crown_end: e1,
            shoulder_centre: c2,
            shoulder_end: e2,
            corner_centre: c3,
            corner_normal_start: u2,
            corner_normal_end: n3,
            flank_start: add(c3, scale(n3, self.r_corner)),
        }
    }

    /// The flank–underhead fillet after the flank that starts at `e3`, and the end of the half.
    fn lower_joints(&self, e3: P) -> LowerJoints {
        let flank_dir = unit(self.flank_slope);
        let under_dir = unit(scale(self.underhead_slope, -1.0)); // inwards and down
        let x = intersect(e3, flank_dir, self.underhead_point, under_dir);
        let back = scale(flank_dir, -1.0);
        let half_angle = (back.0 * under_dir.0 + back.1 * under_dir.1).acos() / 2.0;
        let tangent_len = self.r_fillet / half_angle.tan();
        let bisector = unit(add(back, under_dir));
        LowerJoints {
            fillet_start: sub(x, scale(flank_dir, tangent_len)),
            fillet_centre: add(x, scale(bisector, self.r_fillet / half_angle.sin())),
            fillet_end: add(x, scale(under_dir, tangent_len)),
            end: (
                self.y_underhead_end,
                self.underhead_point.1
                    + self.y_underhead_end * self.underhead_slope.1 / self.underhead_slope.0,
            ),
        }
    }

    /// The field-side half of the upright head as analytic sections (mm), from the crown top
    /// outwards and down to the end on the underhead line.
    pub fn field_half_sections_mm(&self) -> Vec<Section> {
        let j = self.upper_joints();
        let k = self.lower_joints(j.flank_start);
        let (a0, mut a1) = (
            angle(sub(k.fillet_start, k.fillet_centre)),
            angle(sub(k.fillet_end, k.fillet_centre)),
        );
        if a1 > a0 {
            a1 -= 2.0 * std::f64::consts::PI; // the fillet turns clockwise seen from outside
        }
        vec![
            Section::Arc {
                centre: j.crown_centre,
                radius: self.r_crown,
                from_angle: angle(sub((0.0, 0.0), j.crown_centre)),
                to_angle: angle(sub(j.crown_end, j.crown_centre)),
            },
            Section::Arc {
                centre: j.shoulder_centre,
                radius: self.r_shoulder,
                from_angle: angle(unit(sub(j.crown_end, j.crown_centre))),
                to_angle: angle(sub(j.shoulder_end, j.shoulder_centre)),
            },
            Section::Arc {
                centre: j.corner_centre,
                radius: self.r_corner,
                from_angle: angle(j.corner_normal_start),
                to_angle: angle(j.corner_normal_end),
            },
            Section::Line {
                from: j.flank_start,
                to: k.fillet_start,
            },
            Section::Arc {
                centre: k.fillet_centre,
                radius: self.r_fillet,
                from_angle: a0,
                to_angle: a1,
            },
            Section::Line {
                from: k.fillet_end,
                to: k.end,
            },
        ]
    }

    /// Field-side end of the gauge-corner arc, where the straight flank begins (mm). The
    /// head width of the EN 13674-1 drawings is twice its |y| (60E1: 72.000 mm).
    pub fn corner_flank_joint_mm(&self) -> P {
        self.upper_joints().flank_start
    }

    /// Where the flank and the underhead line would meet without the fillet (mm): the depth
    /// of the head's side.
    pub fn flank_underhead_corner_mm(&self) -> P {
        let flank_dir = unit(self.flank_slope);
        let under_dir = unit(scale(self.underhead_slope, -1.0));
        let e3 = self.upper_joints().flank_start;
        intersect(e3, flank_dir, self.underhead_point, under_dir)
    }

    /// The field-side half of the upright head as a dense polyline (mm).
    fn field_half_mm(&self) -> Vec<P> {
        sample_sections(&self.field_half_sections_mm(), CHORD_MM)
    }

    /// The whole upright head from the gauge side to the field side (mm), crown at (0, 0).
    pub fn upright_head_mm(&self) -> Vec<P> {
        let half = self.field_half_mm();
        let mut all: Vec<P> = half.iter().rev().map(|&(y, z)| (-y, z)).collect();
        all.extend(half.into_iter().skip(1));
        all
    }

    /// The head in the internal frame, tilted towards the track centre by the inclination
    /// and re-origined at its highest point, points every `spacing_m` of arc length.
    pub fn inclined(
        &self,
        inclination: RailInclination,
        spacing_m: f64,
    ) -> Result<Profile, GeometryError> {
        let theta = inclination.angle_rad();
        let (sin, cos) = theta.sin_cos();
        // The highest point after tilting is where the crown's normal turns vertical: on the
        // crown arc at angle θ towards the field side.
        let top_before = (self.r_crown * sin, -self.r_crown + self.r_crown * cos);
        let rotate = |(y, z): P| (cos * y - sin * z, sin * y + cos * z);
        let top = rotate(top_before);
        let dense: Vec<P> = self
            .upright_head_mm()
            .into_iter()
            .map(|p| sub(rotate(p), top))
            .collect();
        profile_from_dense_mm(ProfileKind::Rail, &dense, spacing_m)
    }
}
