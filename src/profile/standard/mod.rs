//! Standard profiles generated from their definitions: the S1002 wheel (EN 13715 / UIC 510-2),
//! the A32 tram wheel (seed 001 §3.2.1 with stated assumptions), and the 60E1 (UIC60) and
//! 50E3 (BV50) rail heads (EN 13674-1), the rails with their inclination in track.
//!
//! All are built as dense polylines from the analytic sections (chords ≤ 0.01 mm, so the
//! polyline deviates from the exact curve by < 1e-5 mm) and then resampled uniformly in arc
//! length at the requested spacing through the profile spline.

pub mod a32;
pub mod bv50;
mod plane;
pub mod rail_head;
pub mod s1002;
pub mod uic60;

pub use a32::a32;
pub use bv50::bv50;
pub use s1002::s1002;
pub use uic60::{uic60, RailInclination};

/// Names of the built-in wheel profiles, as vehicle files and the CLI spell them.
pub const STANDARD_WHEELS: [&str; 2] = ["s1002", "a32"];

/// The built-in wheel profile called `name` (case-insensitive, [`STANDARD_WHEELS`]) at
/// `spacing_m`, or `None` when no built-in has that name.
pub fn standard_wheel(
    name: &str,
    spacing_m: f64,
) -> Option<Result<super::Profile, super::GeometryError>> {
    if name.eq_ignore_ascii_case(STANDARD_WHEELS[0]) {
        Some(s1002(spacing_m))
    } else if name.eq_ignore_ascii_case(STANDARD_WHEELS[1]) {
        Some(a32(spacing_m))
    } else {
        None
    }
}

/// Default point spacing of generated profiles (m): 0.2 mm, fine enough that the spline
/// through the points reproduces the R12 flange tip to < 1e-4 mm.
pub const DEFAULT_SPACING_M: f64 = 0.2e-3;

/// One analytic section of a generated profile (mm, the internal frame), in the order the
/// profile runs (from the track-centre side to the field side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// Straight segment from `from` to `to`.
    Line { from: (f64, f64), to: (f64, f64) },
    /// Circular arc about `centre` from angle `from_angle` to `to_angle` (rad, counter-clockwise
    /// from +y); it turns counter-clockwise when `to_angle > from_angle`.
    Arc {
        centre: (f64, f64),
        radius: f64,
        from_angle: f64,
        to_angle: f64,
    },
}

impl Section {
    /// Point at the angle `a` of an arc (mm).
    fn arc_point(centre: (f64, f64), radius: f64, a: f64) -> (f64, f64) {
        (centre.0 + radius * a.cos(), centre.1 + radius * a.sin())
    }

    /// First point (mm).
    pub fn start(&self) -> (f64, f64) {
        match *self {
            Section::Line { from, .. } => from,
            Section::Arc {
                centre,
                radius,
                from_angle,
                ..
            } => Self::arc_point(centre, radius, from_angle),
        }
    }

    /// Last point (mm).
    pub fn end(&self) -> (f64, f64) {
        match *self {
            Section::Line { to, .. } => to,
            Section::Arc {
                centre,
                radius,
                to_angle,
                ..
            } => Self::arc_point(centre, radius, to_angle),
        }
    }

    /// Direction of travel at the start, as an angle (rad, counter-clockwise from +y).
    pub fn start_heading(&self) -> f64 {
        self.heading_at(true)
    }

    /// Direction of travel at the end, as an angle (rad, counter-clockwise from +y).
    pub fn end_heading(&self) -> f64 {
        self.heading_at(false)
    }

    fn heading_at(&self, start: bool) -> f64 {
        use std::f64::consts::FRAC_PI_2;
        match *self {
            Section::Line { from, to } => (to.1 - from.1).atan2(to.0 - from.0),
            Section::Arc {
                from_angle,
                to_angle,
                ..
            } => {
                let a = if start { from_angle } else { to_angle };
                // Counter-clockwise travel runs 90° ahead of the radius, clockwise 90° behind.
                if to_angle > from_angle {
                    a + FRAC_PI_2
                } else {
                    a - FRAC_PI_2
                }
            }
        }
    }

    /// Appends the section's points with chords of at most `chord` mm.
    pub(crate) fn sample(&self, out: &mut Vec<(f64, f64)>, chord: f64) {
        match *self {
            Section::Line { from, to } => sample_line(out, from, to, chord),
            Section::Arc {
                centre,
                radius,
                from_angle,
                to_angle,
            } => sample_arc(out, centre, radius, from_angle, to_angle, chord),
        }
    }
}

/// Samples every section in turn (mm, chords of at most `chord` mm; joint points repeat and
/// are dropped by [`profile_from_dense_mm`]).
pub(crate) fn sample_sections(sections: &[Section], chord: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for s in sections {
        s.sample(&mut out, chord);
    }
    out
}

/// Samples an arc of radius `r` (mm) about `(cy, cz)` from angle `a0` to `a1` (rad, measured
/// counter-clockwise from +y) with chords of at most `chord` mm, appending to `out` (mm).
pub(crate) fn sample_arc(
    out: &mut Vec<(f64, f64)>,
    centre: (f64, f64),
    r: f64,
    a0: f64,
    a1: f64,
    chord: f64,
) {
    let steps = ((a1 - a0).abs() * r / chord).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let a = a0 + (a1 - a0) * k as f64 / steps as f64;
        out.push((centre.0 + r * a.cos(), centre.1 + r * a.sin()));
    }
}

/// Appends the straight segment from `a` to `b` (mm) with chords of at most `chord` mm.
pub(crate) fn sample_line(out: &mut Vec<(f64, f64)>, a: (f64, f64), b: (f64, f64), chord: f64) {
    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let steps = (len / chord).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let t = k as f64 / steps as f64;
        out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
    }
}

/// Turns a dense mm polyline into a profile: drops joint duplicates, converts to m, and
/// resamples at `spacing_m`.
pub(crate) fn profile_from_dense_mm(
    kind: super::ProfileKind,
    dense_mm: &[(f64, f64)],
    spacing_m: f64,
) -> Result<super::Profile, super::GeometryError> {
    let mut pts: Vec<nalgebra::Vector2<f64>> = Vec::with_capacity(dense_mm.len());
    for &(y, z) in dense_mm {
        let p = nalgebra::Vector2::new(y * super::MM, z * super::MM);
        if pts.last().is_none_or(|q: &nalgebra::Vector2<f64>| {
            (p - q).norm() > super::curve::DUPLICATE_DISTANCE_M
        }) {
            pts.push(p);
        }
    }
    super::Profile::new(kind, pts)?.resampled_at_spacing(spacing_m)
}
