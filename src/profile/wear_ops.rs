//! Wear primitives on a profile: removal of a wear-depth distribution along the outward
//! normal, area-conserving smoothing of a depth distribution, re-parameterisation by arc
//! length, and the worn area / volume between two profiles.
//!
//! Depths are in metres, given at the profile points, positive where material is removed.
//! The worn area of a depth distribution is its trapezoidal integral over arc length,
//! `A = Σ d_i w_i` with `w_i` the trapezoid weights; smoothing conserves exactly that sum.

use nalgebra::Vector2;

use super::curve::Profile;
use super::error::GeometryError;
use super::MM;

/// Trapezoid weights `w_i` of the points over arc length (m): half the distance to each
/// neighbour.
pub fn trapezoid_weights(arc_length: &[f64], out: &mut Vec<f64>) {
    out.clear();
    let n = arc_length.len();
    out.extend((0..n).map(|i| {
        let lo = arc_length[i.saturating_sub(1)];
        let hi = arc_length[(i + 1).min(n - 1)];
        0.5 * (hi - lo)
    }));
}

/// Worn area (m²) of a depth distribution given at the points of `profile`: Σ d_i w_i.
pub fn depth_area(profile: &Profile, depth: &[f64]) -> f64 {
    let mut w = Vec::new();
    trapezoid_weights(profile.arc_length(), &mut w);
    depth.iter().zip(&w).map(|(d, w)| d * w).sum()
}

/// Checks a depth distribution for a profile: one finite, non-negative value per point.
pub fn check_depth(profile: &Profile, depth: &[f64]) -> Result<(), GeometryError> {
    if depth.len() != profile.len() {
        return Err(GeometryError::DepthLength {
            got: depth.len(),
            expected: profile.len(),
        });
    }
    for (index, &d) in depth.iter().enumerate() {
        if !d.is_finite() {
            return Err(GeometryError::NonFiniteDepth { index });
        }
        if d < 0.0 {
            return Err(GeometryError::NegativeDepth {
                index,
                depth_mm: d / MM,
            });
        }
    }
    Ok(())
}

/// Moves every point inwards (against the outward normal) by its depth. Refuses negative
/// depths, and refuses a removal that folds the curve: a new segment pointing against its
/// old direction is the signature of an offset deeper than the local convex radius.
pub fn remove_along_normals(profile: &Profile, depth: &[f64]) -> Result<Profile, GeometryError> {
    check_depth(profile, depth)?;
    let old = profile.points();
    let moved: Vec<Vector2<f64>> = old
        .iter()
        .zip(depth)
        .enumerate()
        .map(|(i, (p, d))| p - profile.normal_at_point(i) * *d)
        .collect();
    for i in 0..moved.len() - 1 {
        if (moved[i + 1] - moved[i]).dot(&(old[i + 1] - old[i])) <= 0.0 {
            let index = if depth[i] >= depth[i + 1] { i } else { i + 1 };
            return Err(GeometryError::Fold {
                index,
                depth_mm: depth[index] / MM,
            });
        }
    }
    // The full check: see [`remove_and_reparameterise`].
    Profile::new(profile.kind(), moved)
}

/// The point count of a smoothing's input, or why it is refused: a width (m) that is NaN or
/// negative (`what` names it), or one depth per point missing.
fn check_smoothing_input(
    what: &'static str,
    width_m: f64,
    arc_length: &[f64],
    depth: &[f64],
) -> Result<usize, GeometryError> {
    if width_m.is_nan() || width_m < 0.0 {
        return Err(GeometryError::NonPositive {
            what,
            value: width_m,
        });
    }
    if depth.len() != arc_length.len() {
        return Err(GeometryError::DepthLength {
            got: depth.len(),
            expected: arc_length.len(),
        });
    }
    Ok(arc_length.len())
}

/// Smooths a depth distribution with a moving average of total width `window_m` over arc
/// length, conserving the worn area Σ d_i w_i exactly (to rounding).
///
/// Each point's worn area `m_i = d_i w_i` is spread uniformly (per unit arc length) over the
/// points within ±window/2 of it, truncated at the profile ends and renormalised there, so
/// nothing is lost at the ends: `d'_j = Σ_{|s_i − s_j| ≤ h} m_i / W_i` with `W_i = Σ_{|s_k −
/// s_i| ≤ h} w_k`. Two running pointers make it O(n). A window narrower than the point spacing
/// returns the depth unchanged.
pub fn smooth_depth(
    arc_length: &[f64],
    depth: &[f64],
    window_m: f64,
    out: &mut Vec<f64>,
) -> Result<(), GeometryError> {
    let n = check_smoothing_input("smoothing window", window_m, arc_length, depth)?;
    let h = 0.5 * window_m;
    // Cell boundaries: the trapezoid weight of point k is b(k+1) − b(k), and the weight of a
    // window lo..=hi telescopes to b(hi+1) − b(lo), so no prefix sum of weights is needed.
    let boundary = |k: usize| match k {
        0 => arc_length[0],
        k if k >= n => arc_length[n - 1],
        k => 0.5 * (arc_length[k - 1] + arc_length[k]),
    };
    // q_i = m_i / W_i, summed into prefix sums so each output is one difference.
    let mut prefix_q = Vec::with_capacity(n + 1);
    prefix_q.push(0.0);
    let mut window = WindowWalker::default();
    let mut running = 0.0;
    for (i, d) in depth.iter().enumerate() {
        let (lo, hi) = window.advance(arc_length, i, h);
        running += d * (boundary(i + 1) - boundary(i)) / (boundary(hi + 1) - boundary(lo));
        prefix_q.push(running);
    }
    out.clear();
    let mut window = WindowWalker::default();
    out.extend((0..n).map(|j| {
        let (lo, hi) = window.advance(arc_length, j, h);
        prefix_q[hi + 1] - prefix_q[lo]
    }));
    Ok(())
}

/// Truncation of the Gaussian kernel of [`smooth_depth_gaussian`], in standard deviations: the
/// weight beyond 4σ is 6·10⁻⁵ of the total, and the truncated kernel is renormalised, so the
/// area is still conserved exactly.
pub const GAUSSIAN_TRUNCATION_SIGMAS: f64 = 4.0;

/// Smooths a depth distribution with a Gaussian kernel of standard deviation `sigma_m` over
/// arc length, conserving the worn area Σ d_i w_i exactly (to rounding) and keeping the depth
/// non-negative.
///
/// Same construction as [`smooth_depth`] with a Gaussian in place of the box: each point's
/// worn area `m_i = d_i w_i` is spread over its neighbours with weights `g(s_j − s_i) w_j`
/// normalised to one over the points that exist (so nothing is lost at the profile ends):
/// `d'_j = Σ_i m_i g(s_j − s_i) / W_i`, `W_i = Σ_k g(s_k − s_i) w_k`. Unlike the box, whose
/// output of a one-node spike is a rectangle with walls one node spacing wide, the output is
/// smooth: its slope is at most ≈ 0.61·d'_max/σ, so a removal along the normals turns the
/// surface by a small angle instead of cutting a wall into it (issue 21: walls folded over
/// step after step into loops on the rails' gauge faces). `sigma_m = 0` returns the depth.
///
/// Written by hand: the kernel runs over a non-uniform arc-length grid with a per-point
/// normalisation, which no convolution crate offers; O(n·k) with k the points within 4σ.
pub fn smooth_depth_gaussian(
    arc_length: &[f64],
    depth: &[f64],
    sigma_m: f64,
    out: &mut Vec<f64>,
) -> Result<(), GeometryError> {
    let n = check_smoothing_input("Gaussian smoothing width", sigma_m, arc_length, depth)?;
    out.clear();
    if sigma_m == 0.0 {
        out.extend_from_slice(depth);
        return Ok(());
    }
    let reach = GAUSSIAN_TRUNCATION_SIGMAS * sigma_m;
    let kernel = |ds: f64| {
        let u = ds / sigma_m;
        if u.abs() > GAUSSIAN_TRUNCATION_SIGMAS {
            0.0
        } else {
            (-0.5 * u * u).exp()
        }
    };
    let mut w = Vec::with_capacity(n);
    trapezoid_weights(arc_length, &mut w);
    out.resize(n, 0.0);
    let mut window = WindowWalker::default();
    for i in 0..n {
        let (lo, hi) = window.advance(arc_length, i, reach);
        if depth[i] == 0.0 {
            continue;
        }
        let s = arc_length[i];
        let total: f64 = (lo..=hi).map(|k| kernel(arc_length[k] - s) * w[k]).sum();
        if total <= 0.0 {
            out[i] += depth[i];
            continue;
        }
        let q = depth[i] * w[i] / total;
        for j in lo..=hi {
            out[j] += q * kernel(arc_length[j] - s);
        }
    }
    Ok(())
}

/// Two running pointers giving, for increasing `i`, the inclusive index range of points
/// within `h` of point `i` in arc length.
#[derive(Default)]
struct WindowWalker {
    lo: usize,
    hi: usize,
}

impl WindowWalker {
    fn advance(&mut self, arc_length: &[f64], i: usize, h: f64) -> (usize, usize) {
        let s = arc_length[i];
        // Differences, not shifted bounds: `s_i − s_j` is the exact negation of `s_j − s_i`,
        // so j is in i's window exactly when i is in j's, which the conservation needs.
        while s - arc_length[self.lo] > h {
            self.lo += 1;
        }
        self.hi = self.hi.max(i);
        while self.hi + 1 < arc_length.len() && arc_length[self.hi + 1] - s <= h {
            self.hi += 1;
        }
        (self.lo, self.hi)
    }
}

/// Re-parameterises a profile by arc length: `count` points at uniform spacing.
pub fn reparameterise(profile: &Profile, count: usize) -> Result<Profile, GeometryError> {
    profile.resampled(count)
}

/// Largest depth (m) [`depth_along_normals`] looks for: beyond it two surfaces are taken as
/// unrelated (more than any wheel or rail wears before scrapping).
pub const MAX_NORMAL_DEPTH_M: f64 = 0.030;

/// Depth of `worn` below `reference`, measured along the reference's inward normal at each
/// reference point (m; positive = material removed, negative = worn surface stands proud).
/// `None` where the normal line does not meet `worn` within [`MAX_NORMAL_DEPTH_M`].
pub fn depth_along_normals(reference: &Profile, worn: &Profile) -> Vec<Option<f64>> {
    reference
        .points()
        .iter()
        .enumerate()
        .map(|(i, p)| depth_at(reference.normal_at_point(i), *p, worn))
        .collect()
}

/// Depth of `worn` along the inward direction `-n` from the point `p` (see above).
pub fn depth_at(n: Vector2<f64>, p: Vector2<f64>, worn: &Profile) -> Option<f64> {
    let across = Vector2::new(n.y, -n.x);
    worn.line_crossings(across, across.dot(&p))
        .into_iter()
        .map(|s| (p - worn.point_at(s)).dot(&n))
        .filter(|t| t.abs() <= MAX_NORMAL_DEPTH_M)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
}

/// Worn area between a reference and a worn profile (m²): ∫ t (1 − κ t / 2) ds along the
/// reference, with t the normal depth and κ the reference curvature — exact for a worn
/// surface that is a parallel offset of the reference. Points where no depth is found
/// (outside the worn profile's extent) contribute nothing.
pub fn worn_area(reference: &Profile, worn: &Profile) -> f64 {
    let depth = depth_along_normals(reference, worn);
    let mut w = Vec::new();
    trapezoid_weights(reference.arc_length(), &mut w);
    depth
        .iter()
        .zip(&w)
        .zip(reference.arc_length())
        .filter_map(|((t, w), &s)| t.map(|t| t * (1.0 - 0.5 * reference.curvature_at(s) * t) * w))
        .sum()
}

/// Worn volume of a wheel (m³) between a reference and a worn profile, by Pappus' theorem:
/// each element of worn area revolves at its own radius `r0 − z`.
pub fn worn_volume_wheel(reference: &Profile, worn: &Profile, nominal_radius_m: f64) -> f64 {
    let depth = depth_along_normals(reference, worn);
    let mut w = Vec::new();
    trapezoid_weights(reference.arc_length(), &mut w);
    depth
        .iter()
        .zip(&w)
        .zip(reference.points())
        .filter_map(|((t, w), p)| {
            t.map(|t| t * w * 2.0 * std::f64::consts::PI * (nominal_radius_m - p.y))
        })
        .sum()
}

/// Reusable buffers for [`apply_wear`], so that repeated updates do not allocate for the
/// smoothing.
#[derive(Debug, Default, Clone)]
pub struct WearScratch {
    smoothed: Vec<f64>,
}

/// One profile update as the seeds do it (seed 002 §5, seed 004 §2): smooth the wear depth
/// with an area-conserving moving average of `window_m`, remove it along the outward normals,
/// and re-parameterise at `count` points uniform in arc length.
pub fn apply_wear(
    profile: &Profile,
    depth: &[f64],
    window_m: f64,
    count: usize,
    scratch: &mut WearScratch,
) -> Result<Profile, GeometryError> {
    check_depth(profile, depth)?;
    smooth_depth(profile.arc_length(), depth, window_m, &mut scratch.smoothed)?;
    remove_and_reparameterise(profile, &scratch.smoothed, count)
}

/// Removal along the normals and re-parameterisation in one pass, without building a spline
/// for the intermediate worn points: the worn curve is the offset `w(σ) = p(σ) − d(σ)·n(σ)`
/// of the original spline (σ its arc length, d interpolated linearly between the points),
/// sampled at `count` points uniform in the worn curve's own arc length. Same guards as
/// [`remove_along_normals`]. Used by the wear update (half the cost of the two-step form).
pub fn remove_and_reparameterise(
    profile: &Profile,
    depth: &[f64],
    count: usize,
) -> Result<Profile, GeometryError> {
    check_depth(profile, depth)?;
    if count < super::curve::MIN_POINTS {
        return Err(GeometryError::TooFewPoints {
            count,
            min: super::curve::MIN_POINTS,
        });
    }
    let sigma = profile.arc_length();
    let old = profile.points();
    let n = old.len();
    // Worn knots, the fold guard, and the worn curve's chord length at each knot.
    let mut worn_length = Vec::with_capacity(n);
    let mut previous = old[0] - profile.normal_at_point(0) * depth[0];
    worn_length.push(0.0);
    for i in 1..n {
        let moved = old[i] - profile.normal_at_point(i) * depth[i];
        let step = moved - previous;
        if step.dot(&(old[i] - old[i - 1])) <= 0.0 {
            let index = if depth[i - 1] >= depth[i] { i - 1 } else { i };
            return Err(GeometryError::Fold {
                index,
                depth_mm: depth[index] / MM,
            });
        }
        worn_length.push(worn_length[i - 1] + step.norm());
        previous = moved;
    }
    let total = worn_length[n - 1];
    let mut points = Vec::with_capacity(count);
    let mut i = 0;
    for k in 0..count {
        let t = total * k as f64 / (count - 1) as f64;
        while i + 2 < n && worn_length[i + 1] <= t {
            i += 1;
        }
        // σ from the worn length by linear interpolation inside interval i.
        let f = ((t - worn_length[i]) / (worn_length[i + 1] - worn_length[i])).clamp(0.0, 1.0);
        let s = sigma[i] + f * (sigma[i + 1] - sigma[i]);
        let c = profile.sample_in_interval(i, s);
        let normal = super::curve::outward_normal(profile.kind(), c.first.normalize());
        let d = depth[i] + f * (depth[i + 1] - depth[i]);
        points.push(c.point - normal * d);
    }
    // The full check, self-intersection included: the fold guard above sees one segment
    // against its own old direction only, and a wall turned a little further every step can
    // close into a loop that no single step reverses (issue 21). A looped profile has inward
    // normals pointing into the air, and the next removal would add material. A loop of a
    // few segments is the swallowtail of an offset deeper than a local radius, and is cut
    // off (the surface a removal along the normals leaves is the offset's inner envelope);
    // a larger one is refused.
    let trimmed = trim_swallowtails(points)?;
    if trimmed.len() == count {
        // Nothing was cut, and `trim_swallowtails` has just found no crossing: the global
        // check is done.
        return Profile::new_locally_checked(profile.kind(), trimmed);
    }
    let resampled = Profile::new(profile.kind(), trimmed)?.resampled(count)?;
    match super::curve::find_self_intersection(resampled.points()) {
        None => Ok(resampled),
        Some((first, second)) => Err(GeometryError::SelfIntersection { first, second }),
    }
}

/// Most segments a self-intersection of an updated profile may enclose to be cut off as a
/// swallowtail: 8 (with 250 nodes, ≈ 5 mm of a wheel, far less than a wear band); a larger
/// loop is a fold of the surface, not of the offset, and is refused.
pub const MAX_SWALLOWTAIL_SEGMENTS: usize = 8;
/// Most swallowtails cut from one profile.
const MAX_SWALLOWTAILS: usize = 16;

/// Cuts every small loop from a polyline: the points between two crossing segments i < j
/// (j − i ≤ [`MAX_SWALLOWTAIL_SEGMENTS`]) are replaced by the crossing point. The result is
/// the polyline's outer path around the loop, every point of which lies on the original
/// polyline.
pub fn trim_swallowtails(
    mut points: Vec<Vector2<f64>>,
) -> Result<Vec<Vector2<f64>>, GeometryError> {
    for _ in 0..MAX_SWALLOWTAILS {
        let Some((first, second)) = super::curve::find_self_intersection(&points) else {
            return Ok(points);
        };
        if second - first > MAX_SWALLOWTAIL_SEGMENTS {
            return Err(GeometryError::SelfIntersection { first, second });
        }
        let crossing = segment_crossing(
            points[first],
            points[first + 1],
            points[second],
            points[second + 1],
        );
        points.splice(first + 1..=second, [crossing]);
        // A crossing at a segment's end coincides with a point: keep one of them.
        points.dedup_by(|a, b| (*a - *b).norm() <= 1e-12);
    }
    match super::curve::find_self_intersection(&points) {
        None => Ok(points),
        Some((first, second)) => Err(GeometryError::SelfIntersection { first, second }),
    }
}

/// Crossing point of segments p0p1 and q0q1 (which intersect); for collinear overlapping
/// segments, the end p1.
fn segment_crossing(
    p0: Vector2<f64>,
    p1: Vector2<f64>,
    q0: Vector2<f64>,
    q1: Vector2<f64>,
) -> Vector2<f64> {
    let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
    let denominator = cross(p1 - p0, q1 - q0);
    if denominator == 0.0 {
        return p1;
    }
    let t = (cross(q0 - p0, q1 - q0) / denominator).clamp(0.0, 1.0);
    p0 + (p1 - p0) * t
}
