//! The profile curve: an ordered 2-D polyline in the internal profile frame (see the module
//! docs of [`crate::profile`]), with its cumulative arc length and a natural cubic spline
//! through the points for evaluation, tangents, outward normals and curvature.
//!
//! Arc length `s` is the cumulative chord length of the points (m). For the point densities
//! used here (≤ 0.5 mm spacing) it differs from the spline's true length by less than 1e-5
//! relative; every function that takes or returns `s` means this chord length.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::error::GeometryError;
use super::spline::{CurveSample, CurveSpline};

/// Fewest points a profile may have: below this the spline and the measures are meaningless.
pub const MIN_POINTS: usize = 8;
/// Points closer than this (m) are duplicates (1e-7 m = 0.1 µm, far below any measurement
/// resolution, far above rounding of mm-valued files).
pub const DUPLICATE_DISTANCE_M: f64 = 1e-7;

/// Work allowed to the self-intersection sweep of [`Profile::new`]: this many segment pairs
/// per point, plus [`SWEEP_PAIRS_BASE`]. A wheel or rail profile overlaps itself laterally
/// only where its flange or head overhangs, so the sweep meets a few pairs per segment (a
/// measured profile of 10⁴ points: ~10⁵ pairs); a polyline that zigzags across its whole
/// width meets n²/2 (10⁵ points: 5·10⁹ pairs, minutes) and is refused instead.
pub const SWEEP_PAIRS_PER_POINT: usize = 1000;
/// See [`SWEEP_PAIRS_PER_POINT`].
pub const SWEEP_PAIRS_BASE: usize = 1_000_000;

/// A profile point's coordinates by their names in the profile frame: the points are
/// `nalgebra::Vector2` values (for the geometry's vector algebra) whose `x` is the lateral
/// y and whose `y` is the vertical z. Code outside the geometry reads them by these names.
pub trait ProfilePoint {
    /// Lateral coordinate y, m (towards the field side).
    fn y_m(&self) -> f64;
    /// Vertical coordinate z, m (up).
    fn z_m(&self) -> f64;
}

impl ProfilePoint for Vector2<f64> {
    fn y_m(&self) -> f64 {
        self.x
    }
    fn z_m(&self) -> f64 {
        self.y
    }
}

/// Whether the material lies above the curve (wheel) or below it (rail).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProfileKind {
    /// Material above the curve (towards the axle); outward normal points down at the tread.
    Wheel,
    /// Material below the curve; outward normal points up at the crown.
    Rail,
}

impl std::fmt::Display for ProfileKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ProfileKind::Wheel => "wheel",
            ProfileKind::Rail => "rail",
        })
    }
}

/// A validated profile: points (m) in the internal frame, ordered from the track-centre side to
/// the field side, with their arc length and spline.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    kind: ProfileKind,
    points: Vec<Vector2<f64>>,
    arc_length: Vec<f64>,
    spline: CurveSpline,
}

impl Profile {
    /// Builds a profile and validates it fully: enough points, all finite, no coincident
    /// neighbours, no self-intersection. Points are `(y, z)` in metres.
    pub fn new(kind: ProfileKind, points: Vec<Vector2<f64>>) -> Result<Self, GeometryError> {
        let arc_length = checked_arc_length(&points)?;
        let budget = SWEEP_PAIRS_PER_POINT
            .saturating_mul(points.len())
            .saturating_add(SWEEP_PAIRS_BASE);
        match sweep_self_intersection(&points, budget) {
            Ok(None) => {}
            Ok(Some((first, second))) => {
                return Err(GeometryError::SelfIntersection { first, second })
            }
            Err(pairs) => {
                return Err(GeometryError::Convoluted {
                    points: points.len(),
                    pairs,
                })
            }
        }
        Ok(Self::from_parts(kind, points, arc_length))
    }

    /// Builds a profile after the local checks only (count, finiteness, distinct neighbours),
    /// skipping the O(n log n) global self-intersection test. The wear update uses it: its own
    /// fold guard already rules out the local loops that normal offsetting can create.
    pub fn new_locally_checked(
        kind: ProfileKind,
        points: Vec<Vector2<f64>>,
    ) -> Result<Self, GeometryError> {
        let arc_length = checked_arc_length(&points)?;
        Ok(Self::from_parts(kind, points, arc_length))
    }

    fn from_checked(kind: ProfileKind, points: Vec<Vector2<f64>>) -> Self {
        let arc_length = cumulative_chord_length(&points);
        Self::from_parts(kind, points, arc_length)
    }

    fn from_parts(kind: ProfileKind, points: Vec<Vector2<f64>>, arc_length: Vec<f64>) -> Self {
        let spline = CurveSpline::natural(&arc_length, &points);
        Self {
            kind,
            points,
            arc_length,
            spline,
        }
    }

    pub fn kind(&self) -> ProfileKind {
        self.kind
    }

    /// The points `(y, z)` in metres; `p.x` is y, `p.y` is z.
    pub fn points(&self) -> &[Vector2<f64>] {
        &self.points
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Cumulative arc length at each point (m), starting at 0.
    pub fn arc_length(&self) -> &[f64] {
        &self.arc_length
    }

    /// The points with their arc length, in order: (point, s in m).
    pub fn points_with_arc_length(&self) -> impl Iterator<Item = (&Vector2<f64>, &f64)> {
        self.points.iter().zip(&self.arc_length)
    }

    /// Total arc length (m).
    pub fn total_length(&self) -> f64 {
        *self.arc_length.last().unwrap_or(&0.0)
    }

    fn clamp_s(&self, s: f64) -> f64 {
        s.clamp(0.0, self.total_length())
    }

    /// Spline value and derivatives at arc length `s` (clamped to the profile).
    pub fn sample_at(&self, s: f64) -> CurveSample {
        self.spline
            .sample(&self.arc_length, &self.points, self.clamp_s(s))
    }

    /// Point on the spline at arc length `s` (clamped to the profile).
    pub fn point_at(&self, s: f64) -> Vector2<f64> {
        self.sample_at(s).point
    }

    /// Unit tangent at `s`, pointing towards increasing arc length (to the field side).
    pub fn tangent_at(&self, s: f64) -> Vector2<f64> {
        self.sample_at(s).first.normalize()
    }

    /// Unit outward normal at `s`: from the material into the air (down at a wheel tread, up
    /// at a rail crown).
    pub fn normal_at(&self, s: f64) -> Vector2<f64> {
        outward_normal(self.kind, self.tangent_at(s))
    }

    /// Curvature at `s` (1/m), positive where the surface is convex (centre of curvature inside
    /// the material: rail crown, wheel flange tip), negative where it is concave (flange root).
    pub fn curvature_at(&self, s: f64) -> f64 {
        let c = self.sample_at(s);
        let (y1, z1, y2, z2) = (c.first.x, c.first.y, c.second.x, c.second.y);
        let turning = (y1 * z2 - z1 * y2) / (y1 * y1 + z1 * z1).powf(1.5);
        match self.kind {
            // Ordered towards +y with material below, a convex head turns clockwise.
            ProfileKind::Rail => -turning,
            // With material above, a convex flange tip turns counter-clockwise.
            ProfileKind::Wheel => turning,
        }
    }

    /// Spline value and derivatives at `t` known to lie in interval `i` (no search): for
    /// callers that walk the profile in order.
    pub fn sample_in_interval(&self, i: usize, t: f64) -> CurveSample {
        self.spline.sample_in(&self.arc_length, &self.points, i, t)
    }

    /// Outward unit normal at point `i` (spline derivative at the knot, no search).
    pub fn normal_at_point(&self, i: usize) -> Vector2<f64> {
        let t = self
            .spline
            .derivative_at_knot(&self.arc_length, &self.points, i);
        outward_normal(self.kind, t.normalize())
    }

    /// Outward unit normals at every point, written into `out` (cleared first) so that hot
    /// loops can reuse the buffer.
    pub fn normals_into(&self, out: &mut Vec<Vector2<f64>>) {
        out.clear();
        out.extend((0..self.points.len()).map(|i| self.normal_at_point(i)));
    }

    /// Arc lengths where the curve crosses the line `{p : direction·p = offset}`, in increasing
    /// order, refined on the spline. Handles overhangs: every crossing is returned.
    pub fn line_crossings(&self, direction: Vector2<f64>, offset: f64) -> Vec<f64> {
        let f = |p: &Vector2<f64>| direction.dot(p) - offset;
        let mut found = Vec::new();
        for i in 0..self.points.len() - 1 {
            let (f0, f1) = (f(&self.points[i]), f(&self.points[i + 1]));
            let touches_end = f1 == 0.0 && i + 2 < self.points.len();
            if f0 == 0.0 {
                found.push(self.arc_length[i]);
            } else if f0 * f1 < 0.0 && !touches_end {
                let (s0, s1) = (self.arc_length[i], self.arc_length[i + 1]);
                let guess = s0 + (s1 - s0) * f0 / (f0 - f1);
                found.push(self.refine_crossing(direction, offset, guess, s0, s1));
            }
        }
        if let Some(last) = self.points.last() {
            if f(last) == 0.0 {
                found.push(self.total_length());
            }
        }
        found
    }

    /// Newton iterations on the spline for `direction·p(s) = offset`, kept inside `[s0, s1]`.
    fn refine_crossing(
        &self,
        direction: Vector2<f64>,
        offset: f64,
        guess: f64,
        s0: f64,
        s1: f64,
    ) -> f64 {
        let mut s = guess;
        for _ in 0..4 {
            let c = self.sample_at(s);
            let g = direction.dot(&c.point) - offset;
            let dg = direction.dot(&c.first);
            if dg.abs() < 1e-12 {
                break;
            }
            s = (s - g / dg).clamp(s0, s1);
        }
        s
    }

    /// Arc lengths where the profile passes the lateral position `y` (m).
    pub fn crossings_at_y(&self, y: f64) -> Vec<f64> {
        self.line_crossings(Vector2::new(1.0, 0.0), y)
    }

    /// Arc lengths where the profile passes the height `z` (m).
    pub fn crossings_at_z(&self, z: f64) -> Vec<f64> {
        self.line_crossings(Vector2::new(0.0, 1.0), z)
    }

    /// `z(y)` of the surface the counterpart sees at `y`: the lowest crossing for a wheel, the
    /// highest for a rail. `None` outside the profile's lateral range. Where the profile is
    /// single-valued this is simply z(y); at an overhang it is the contact-relevant branch.
    pub fn surface_z_at_y(&self, y: f64) -> Option<f64> {
        let zs = self
            .crossings_at_y(y)
            .into_iter()
            .map(|s| self.point_at(s).y);
        match self.kind {
            ProfileKind::Wheel => zs.reduce(f64::min),
            ProfileKind::Rail => zs.reduce(f64::max),
        }
    }

    /// `z(y)` where the profile is single-valued at `y`; `None` if it does not reach `y` or
    /// passes it more than once (an overhanging flange).
    pub fn z_at_y(&self, y: f64) -> Option<f64> {
        match self.crossings_at_y(y).as_slice() {
            [s] => Some(self.point_at(*s).y),
            _ => None,
        }
    }

    /// The profile resampled at `count` points uniformly spaced in arc length (spline
    /// evaluation; the end points are kept exactly).
    pub fn resampled(&self, count: usize) -> Result<Profile, GeometryError> {
        if count < MIN_POINTS {
            return Err(GeometryError::TooFewPoints {
                count,
                min: MIN_POINTS,
            });
        }
        let length = self.total_length();
        let last = self.points.len() - 2;
        let mut interval = 0;
        let mut points = Vec::with_capacity(count);
        // The targets increase, so the interval index only walks forward: O(n), no search.
        for k in 0..count {
            let t = length * k as f64 / (count - 1) as f64;
            while interval < last && self.arc_length[interval + 1] <= t {
                interval += 1;
            }
            let p = self
                .spline
                .sample_in(&self.arc_length, &self.points, interval, t)
                .point;
            points.push(p);
        }
        // Keep the ends exactly where they were.
        points[0] = self.points[0];
        points[count - 1] = self.points[self.points.len() - 1];
        Profile::new_locally_checked(self.kind, points)
    }

    /// The profile resampled at (about) `spacing` metres in arc length.
    pub fn resampled_at_spacing(&self, spacing: f64) -> Result<Profile, GeometryError> {
        if spacing.is_nan() || spacing <= 0.0 {
            return Err(GeometryError::NonPositive {
                what: "resampling spacing",
                value: spacing,
            });
        }
        let count = (self.total_length() / spacing).round() as usize + 1;
        self.resampled(count.max(MIN_POINTS))
    }

    /// The same curve mirrored laterally (y → −y) and re-ordered, i.e. the profile of the
    /// opposite side expressed in its own frame. Mirroring twice gives back the original.
    pub fn mirrored(&self) -> Profile {
        let points = self
            .points
            .iter()
            .rev()
            .map(|p| Vector2::new(-p.x, p.y))
            .collect();
        Self::from_checked(self.kind, points)
    }

    /// The curve a fraction `s` of the way from `self` to `other`, point by point:
    /// (1 − s)·pᵢ + s·qᵢ. For two states of one profile a wear step apart, which keep the
    /// update's node count and lie within a step's depth of each other, this is the
    /// intermediate state of a continuation along the wear (the planner follows a steady
    /// curving equilibrium through such states when a solve on the new state fails). Equal
    /// profiles give `self` unchanged (no rounding, so contact tables keyed by the points
    /// are reused). The kinds and point counts must agree.
    pub fn blended(&self, other: &Profile, s: f64) -> Result<Profile, GeometryError> {
        if self == other {
            return Ok(self.clone());
        }
        if self.kind != other.kind || self.points.len() != other.points.len() {
            return Err(GeometryError::DepthLength {
                got: other.points.len(),
                expected: self.points.len(),
            });
        }
        let points = self
            .points
            .iter()
            .zip(&other.points)
            .map(|(p, q)| p * (1.0 - s) + q * s)
            .collect();
        Profile::new_locally_checked(self.kind, points)
    }

    /// The same curve shifted by `offset` (m).
    pub fn translated(&self, offset: Vector2<f64>) -> Profile {
        Self::from_checked(self.kind, self.points.iter().map(|p| p + offset).collect())
    }

    /// The curve rotated by `angle` (rad, counter-clockwise in the (y, z) plane) about `centre`.
    pub fn rotated(&self, angle: f64, centre: Vector2<f64>) -> Profile {
        let (sin, cos) = angle.sin_cos();
        let points = self
            .points
            .iter()
            .map(|p| {
                let d = p - centre;
                centre + Vector2::new(cos * d.x - sin * d.y, sin * d.x + cos * d.y)
            })
            .collect();
        Self::from_checked(self.kind, points)
    }

    /// Index of the highest point (rail) or lowest point (wheel: the flange tip).
    pub fn extreme_point_index(&self) -> usize {
        let better = |a: f64, b: f64| match self.kind {
            ProfileKind::Rail => a > b,
            ProfileKind::Wheel => a < b,
        };
        let mut best = 0;
        for (i, p) in self.points.iter().enumerate() {
            if better(p.y, self.points[best].y) {
                best = i;
            }
        }
        best
    }
}

/// Outward normal from a unit tangent that points towards increasing arc length.
pub fn outward_normal(kind: ProfileKind, tangent: Vector2<f64>) -> Vector2<f64> {
    match kind {
        ProfileKind::Rail => Vector2::new(-tangent.y, tangent.x),
        ProfileKind::Wheel => Vector2::new(tangent.y, -tangent.x),
    }
}

fn cumulative_chord_length(points: &[Vector2<f64>]) -> Vec<f64> {
    let mut arc_length = Vec::with_capacity(points.len());
    let mut s = 0.0;
    arc_length.push(0.0);
    for w in points.windows(2) {
        s += (w[1] - w[0]).norm();
        arc_length.push(s);
    }
    arc_length
}

/// Cumulative chord length after the local checks: enough points, all finite, no coincident
/// neighbours (one pass, so the hot path measures each segment once).
fn checked_arc_length(points: &[Vector2<f64>]) -> Result<Vec<f64>, GeometryError> {
    if points.len() < MIN_POINTS {
        return Err(GeometryError::TooFewPoints {
            count: points.len(),
            min: MIN_POINTS,
        });
    }
    // One pass: finiteness, distinct neighbours and the running chord length.
    let mut arc_length = Vec::with_capacity(points.len());
    let mut s = 0.0;
    for (index, p) in points.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(GeometryError::NonFinite {
                index,
                y: p.x,
                z: p.y,
            });
        }
        if index > 0 {
            let step = (p - points[index - 1]).norm();
            if step < DUPLICATE_DISTANCE_M {
                return Err(GeometryError::Coincident {
                    index: index - 1,
                    next: index,
                });
            }
            s += step;
        }
        arc_length.push(s);
    }
    Ok(arc_length)
}

/// First pair of non-adjacent segments that intersect, by a sweep over the lateral extent of
/// the segments (O(n log n) for a profile whose segments overlap laterally only a few at a
/// time, which holds even with an overhanging flange).
pub fn find_self_intersection(points: &[Vector2<f64>]) -> Option<(usize, usize)> {
    sweep_self_intersection(points, usize::MAX).unwrap_or(None)
}

/// [`find_self_intersection`] that gives up after examining `max_pairs` pairs of segments
/// (`Err` with the pairs examined).
fn sweep_self_intersection(
    points: &[Vector2<f64>],
    max_pairs: usize,
) -> Result<Option<(usize, usize)>, usize> {
    let mut examined = 0usize;
    let n_seg = points.len().saturating_sub(1);
    let lateral_range = |i: usize| {
        let (a, b) = (points[i].x, points[i + 1].x);
        (a.min(b), a.max(b))
    };
    let mut order: Vec<usize> = (0..n_seg).collect();
    order.sort_by(|&a, &b| lateral_range(a).0.total_cmp(&lateral_range(b).0));
    let mut hits: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        let (_, max_i) = lateral_range(i);
        for &j in &order[k + 1..] {
            if lateral_range(j).0 > max_i {
                break;
            }
            examined += 1;
            if examined > max_pairs {
                return Err(examined);
            }
            if i.abs_diff(j) <= 1 {
                continue;
            }
            if segments_intersect(points[i], points[i + 1], points[j], points[j + 1]) {
                let pair = (i.min(j), i.max(j));
                hits = Some(hits.map_or(pair, |h| h.min(pair)));
            }
        }
    }
    Ok(hits)
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Proper or touching intersection of segments p0p1 and q0q1.
fn segments_intersect(
    p0: Vector2<f64>,
    p1: Vector2<f64>,
    q0: Vector2<f64>,
    q1: Vector2<f64>,
) -> bool {
    let d1 = cross(p1 - p0, q0 - p0);
    let d2 = cross(p1 - p0, q1 - p0);
    let d3 = cross(q1 - q0, p0 - q0);
    let d4 = cross(q1 - q0, p1 - q0);
    (d1 * d2 <= 0.0) && (d3 * d4 <= 0.0) && !(d1 == 0.0 && d2 == 0.0 && d3 == 0.0 && d4 == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle_arc(radius: f64, n: usize, kind: ProfileKind) -> Profile {
        // Upper half circle from the left to the right: a convex "rail head".
        let pts = (0..n)
            .map(|k| {
                let t = std::f64::consts::PI * (1.0 - k as f64 / (n - 1) as f64);
                Vector2::new(radius * t.cos(), radius * t.sin())
            })
            .collect();
        Profile::new(kind, pts).unwrap()
    }

    #[test]
    fn curvature_of_a_circle_is_one_over_radius() {
        // 200 points on a 10 mm radius: chord-length parameter error is O(h²/R²) ≈ 6e-4;
        // allow 0.5 % on κ in the interior.
        let p = circle_arc(0.010, 200, ProfileKind::Rail);
        let mid = p.total_length() / 2.0;
        assert!((p.curvature_at(mid) - 100.0).abs() < 0.5);
        assert!((p.normal_at(mid) - Vector2::new(0.0, 1.0)).norm() < 1e-6);
    }

    #[test]
    fn a_blend_of_two_translated_copies_is_the_copy_translated_part_way() {
        // Independent reference: translation is affine, so blending p and p + d at s gives
        // p + s·d exactly up to rounding (1e-15 m on 10 mm coordinates).
        let p = circle_arc(0.010, 50, ProfileKind::Wheel);
        let d = Vector2::new(3e-4, -2e-4);
        let q = p.translated(d);
        let half = p.blended(&q, 0.25).unwrap();
        for (a, b) in half.points().iter().zip(p.points()) {
            assert!((a - (b + 0.25 * d)).norm() < 1e-15);
        }
        assert_eq!(p.blended(&q, 0.0).unwrap().points(), p.points());
        assert!(p.blended(&p, 0.5).unwrap() == p);
        let fewer = circle_arc(0.010, 40, ProfileKind::Wheel);
        assert!(p.blended(&fewer, 0.5).is_err());
    }

    #[test]
    fn self_intersection_is_found_with_its_segments() {
        let mut pts: Vec<Vector2<f64>> = (0..10).map(|i| Vector2::new(i as f64, 0.0)).collect();
        pts.push(Vector2::new(5.5, 1.0));
        pts.push(Vector2::new(5.5, -1.0));
        let err = Profile::new(ProfileKind::Rail, pts).unwrap_err();
        assert_eq!(
            err,
            GeometryError::SelfIntersection {
                first: 5,
                second: 10
            }
        );
    }

    #[test]
    fn overhang_gives_two_crossings_and_no_unique_z() {
        // A loop-free S-shaped curve passing y = 0.5 three times.
        let pts = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(1.0, 0.5),
            Vector2::new(0.2, 0.6),
            Vector2::new(0.2, 1.0),
            Vector2::new(1.0, 1.2),
            Vector2::new(2.0, 1.3),
            Vector2::new(3.0, 1.4),
        ];
        let p = Profile::new(ProfileKind::Rail, pts).unwrap();
        assert_eq!(p.crossings_at_y(0.5).len(), 3);
        assert!(p.z_at_y(0.5).is_none());
        assert!(p.z_at_y(2.5).is_some());
    }
}
