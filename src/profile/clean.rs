//! Turning raw measured points into a valid profile in the internal frame, the way a user
//! expects: convert the file's axes and units, drop duplicate points, bring the points into
//! the internal order, detect a flipped vertical axis or a mirrored wheel, place the wheel's
//! lateral origin at the tread datum — and report every change made.
//!
//! Orientation rules (internal frame, see [`crate::profile`]):
//! * vertical: a wheel's flange tip is an interior extreme that stands out from the median
//!   height (the tread) further than anything on the other side (≈ 28 mm against a hollow
//!   tread's few mm or a flange back's ≈ 20 mm); it must point down. A rail's crown is its
//!   highest point, inside the profile, and its lowest point an end (flank or underhead). If
//!   the file's points show the opposite, the vertical axis is flipped; if they show neither,
//!   the orientation cannot be determined. A rail's lateral sense is not detected (a new head
//!   is symmetric): rail files must follow their format's convention;
//! * lateral (wheels only): the flange tip lies on the track-centre side (−y) of the median
//!   lateral position; otherwise the profile is mirrored;
//! * wheel datum: when the file's origin lies near the flange back (flange tip less than
//!   [`ORIGIN_AT_FLANGE_BACK_TIP_MAX_MM`] from it, as in MiniProf files and CONTACT's
//!   FBPOS = 0 convention) the profile is shifted by 70 mm so that the origin is the tread
//!   datum; otherwise the file's origin is taken to be the datum (SIMPACK / EN 13715).

use nalgebra::Vector2;

use super::curve::{Profile, ProfileKind, DUPLICATE_DISTANCE_M};
use super::error::GeometryError;
use super::MM;

/// Lateral distance from the inner face (flange back) to the tread datum, m (EN 13715;
/// REFERENCE.md §6.1, GENSYS "70 mm").
pub const DATUM_FROM_INNER_FACE_M: f64 = 0.070;
/// If the flange tip lies within this lateral distance (mm) of the file origin, the origin is
/// the flange back (S1002: tip 15 mm from the back, 55 mm from the datum).
pub const ORIGIN_AT_FLANGE_BACK_TIP_MAX_MM: f64 = 40.0;

/// How the file's axes relate to the internal frame, before any detection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FileAxes {
    /// Multiply file values by this to get metres (1e-3 for mm).
    pub to_metres: f64,
    /// File y grows towards the track centre (mirror it).
    pub mirror_y: bool,
    /// File z grows downwards (flip it).
    pub z_down: bool,
}

/// Where the lateral origin of a wheel file is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WheelOrigin {
    /// Decide from the shape (see the module docs).
    Detect,
    /// The inner face is at this file lateral coordinate (mm, after mirroring).
    InnerFaceAtMm(f64),
}

/// What cleaning did to a measured profile.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CleaningReport {
    pub points_read: usize,
    pub duplicates_dropped: usize,
    pub order_reversed: bool,
    pub vertical_flipped: bool,
    pub mirrored: bool,
    /// Lateral shift applied to put the wheel origin at the tread datum (mm).
    pub lateral_shift_mm: f64,
    pub notes: Vec<String>,
}

impl CleaningReport {
    /// True when nothing but the declared unit/axis conversion was applied.
    pub fn is_clean(&self) -> bool {
        self.duplicates_dropped == 0
            && !self.order_reversed
            && !self.vertical_flipped
            && !self.mirrored
            && self.lateral_shift_mm == 0.0
    }
}

impl std::fmt::Display for CleaningReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} points read", self.points_read)?;
        if self.duplicates_dropped > 0 {
            write!(f, ", {} duplicate points dropped", self.duplicates_dropped)?;
        }
        if self.order_reversed {
            write!(f, ", point order reversed")?;
        }
        if self.vertical_flipped {
            write!(f, ", vertical axis flipped")?;
        }
        if self.mirrored {
            write!(f, ", mirrored laterally")?;
        }
        if self.lateral_shift_mm != 0.0 {
            write!(f, ", shifted {:+.3} mm laterally", self.lateral_shift_mm)?;
        }
        for note in &self.notes {
            write!(f, "; {note}")?;
        }
        Ok(())
    }
}

/// The transformation from a file's coordinates to the internal frame, kept so results can
/// be reported back in the file's own coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FileFrame {
    pub axes: FileAxes,
    pub vertical_flipped: bool,
    pub mirrored: bool,
    pub lateral_shift_m: f64,
}

impl FileFrame {
    /// Internal point (m) → the file's own axes and origin, in mm.
    pub fn to_file_mm(&self, p: Vector2<f64>) -> (f64, f64) {
        let mut y = p.x - self.lateral_shift_m;
        let mut z = p.y;
        if self.mirrored {
            y = -y;
        }
        if self.vertical_flipped {
            z = -z;
        }
        if self.axes.mirror_y {
            y = -y;
        }
        if self.axes.z_down {
            z = -z;
        }
        (y / MM, z / MM)
    }

    /// The file's own coordinates in mm → internal point (m); the inverse of
    /// [`FileFrame::to_file_mm`].
    pub fn from_file_mm(&self, y_mm: f64, z_mm: f64) -> Vector2<f64> {
        let mut y = y_mm * MM;
        let mut z = z_mm * MM;
        if self.axes.mirror_y {
            y = -y;
        }
        if self.axes.z_down {
            z = -z;
        }
        if self.mirrored {
            y = -y;
        }
        if self.vertical_flipped {
            z = -z;
        }
        Vector2::new(y + self.lateral_shift_m, z)
    }
}

/// Why cleaning failed; `point` indexes the raw points (the caller maps it to a line).
#[derive(Debug, Clone, PartialEq)]
pub enum CleanError {
    Orientation { point: usize, reason: String },
    Geometry { point: usize, source: GeometryError },
}

/// Cleans raw file points (file units, file axes) into a profile of `kind`.
pub fn clean_points(
    kind: ProfileKind,
    raw: &[(f64, f64)],
    axes: FileAxes,
    origin: WheelOrigin,
) -> Result<(Profile, CleaningReport, FileFrame), CleanError> {
    let mut report = CleaningReport {
        points_read: raw.len(),
        ..Default::default()
    };
    let (mut pts, mut source) = convert_and_dedup(raw, axes, &mut report);
    if pts.len() < super::curve::MIN_POINTS {
        let source_err = GeometryError::TooFewPoints {
            count: pts.len(),
            min: super::curve::MIN_POINTS,
        };
        return Err(CleanError::Geometry {
            point: raw.len().saturating_sub(1),
            source: source_err,
        });
    }
    fix_vertical(&mut pts, kind, &mut report).map_err(|e| match e {
        // The point index refers to the de-duplicated points: map it to the raw point.
        CleanError::Orientation { point, reason } => CleanError::Orientation {
            point: source[point.min(source.len() - 1)],
            reason,
        },
        other => other,
    })?;
    if kind == ProfileKind::Wheel {
        fix_wheel_side(&mut pts, &mut report);
    }
    if pts[0].x > pts[pts.len() - 1].x {
        pts.reverse();
        source.reverse();
        report.order_reversed = true;
    }
    if kind == ProfileKind::Wheel {
        place_wheel_origin(&mut pts, origin, &mut report);
    }
    let profile = Profile::new(kind, pts).map_err(|e| CleanError::Geometry {
        point: geometry_error_point(&e).map_or(0, |i| source[i]),
        source: e,
    })?;
    let frame = FileFrame {
        axes,
        vertical_flipped: report.vertical_flipped,
        mirrored: report.mirrored,
        lateral_shift_m: report.lateral_shift_mm * MM,
    };
    Ok((profile, report, frame))
}

fn convert_and_dedup(
    raw: &[(f64, f64)],
    axes: FileAxes,
    report: &mut CleaningReport,
) -> (Vec<Vector2<f64>>, Vec<usize>) {
    let mut pts: Vec<Vector2<f64>> = Vec::with_capacity(raw.len());
    let mut source = Vec::with_capacity(raw.len());
    for (i, &(y, z)) in raw.iter().enumerate() {
        let y = if axes.mirror_y { -y } else { y } * axes.to_metres;
        let z = if axes.z_down { -z } else { z } * axes.to_metres;
        let p = Vector2::new(y, z);
        if pts
            .last()
            .is_some_and(|q| (p - q).norm() < DUPLICATE_DISTANCE_M)
        {
            report.duplicates_dropped += 1;
            continue;
        }
        pts.push(p);
        source.push(i);
    }
    (pts, source)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Fraction of the points at either end within which an extreme counts as "at an end".
const END_FRACTION: f64 = 0.05;

fn fix_vertical(
    pts: &mut [Vector2<f64>],
    kind: ProfileKind,
    report: &mut CleaningReport,
) -> Result<(), CleanError> {
    let n = pts.len();
    let (mut lo, mut hi) = (0, 0);
    for (i, p) in pts.iter().enumerate() {
        if p.y < pts[lo].y {
            lo = i;
        }
        if p.y > pts[hi].y {
            hi = i;
        }
    }
    let at_end = |i: usize| {
        (i as f64) < END_FRACTION * n as f64 || (i as f64) > (1.0 - END_FRACTION) * n as f64
    };
    let flip = match kind {
        ProfileKind::Wheel => wheel_is_upside_down(pts, lo, hi, &at_end),
        // The crown (highest point) lies inside the profile, the lowest point at an end.
        ProfileKind::Rail => match (at_end(hi), at_end(lo)) {
            (false, true) => Some(false),
            (true, false) => Some(true),
            _ => None,
        },
    };
    match flip {
        Some(false) => Ok(()),
        Some(true) => {
            for p in pts.iter_mut() {
                p.y = -p.y;
            }
            report.vertical_flipped = true;
            Ok(())
        }
        None => {
            let what = match kind {
                ProfileKind::Wheel => {
                    "a wheel's flange tip must be an interior extreme that \
                    stands out from the tread further than anything on the other side"
                }
                ProfileKind::Rail => {
                    "a rail's crown (its highest point) must lie inside the \
                    profile and its lowest point at an end"
                }
            };
            Err(CleanError::Orientation {
                point: if at_end(hi) { lo } else { hi },
                reason: format!(
                    "lowest point is point {lo}, highest point {hi} of {n}; {what}, \
                    with z either up or down"
                ),
            })
        }
    }
}

/// A wheel's flange tip is an interior extreme standing out from the median height (the
/// tread) further than anything on the other side: ≈ 28 mm against a hollow tread's few mm
/// or the flange back's ≈ 20 mm. `Some(true)` when the tip points up (z down in the file).
fn wheel_is_upside_down(
    pts: &[Vector2<f64>],
    lo: usize,
    hi: usize,
    at_end: &dyn Fn(usize) -> bool,
) -> Option<bool> {
    let med = median(pts.iter().map(|p| p.y).collect());
    let below = med - pts[lo].y;
    let above = pts[hi].y - med;
    if !at_end(lo) && below > above {
        Some(false)
    } else if !at_end(hi) && above > below {
        Some(true)
    } else {
        None
    }
}

fn fix_wheel_side(pts: &mut [Vector2<f64>], report: &mut CleaningReport) {
    let tip = lowest_point(pts);
    let med_y = median(pts.iter().map(|p| p.x).collect());
    if tip.x > med_y {
        for p in pts.iter_mut() {
            p.x = -p.x;
        }
        report.mirrored = true;
    }
}

fn lowest_point(pts: &[Vector2<f64>]) -> Vector2<f64> {
    *pts.iter()
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .expect("cleaning keeps at least MIN_POINTS points")
}

fn place_wheel_origin(pts: &mut [Vector2<f64>], origin: WheelOrigin, report: &mut CleaningReport) {
    let inner_face = match origin {
        WheelOrigin::InnerFaceAtMm(y) => y * MM,
        WheelOrigin::Detect => {
            let tip = lowest_point(pts);
            if tip.x > -ORIGIN_AT_FLANGE_BACK_TIP_MAX_MM * MM {
                report
                    .notes
                    .push("file origin taken as the flange back (inner face)".into());
                0.0
            } else {
                return;
            }
        }
    };
    let shift = -DATUM_FROM_INNER_FACE_M - inner_face;
    if shift != 0.0 {
        for p in pts.iter_mut() {
            p.x += shift;
        }
        report.lateral_shift_mm = shift / MM;
    }
}

fn geometry_error_point(e: &GeometryError) -> Option<usize> {
    match *e {
        GeometryError::NonFinite { index, .. } => Some(index),
        GeometryError::Coincident { index, .. } => Some(index),
        GeometryError::SelfIntersection { second, .. } => Some(second),
        _ => None,
    }
}
