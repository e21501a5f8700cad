//! Measured wheels joined to their design's reference trajectory (issue 19 item 3): a fleet
//! that starts from a measurement campaign costs what a new fleet costs, because every
//! measured wheel follows the reference trajectory of its design profile from its
//! *equivalent state* instead of a trajectory of its own.
//!
//! * **Equivalent state.** The reference distance `x*` whose state is nearest to the measured
//!   wheel in its maintenance measures (Sd, Sh, qR; least squares, the path linear between
//!   steps as the planner reads it), per wheel position: wheels of one vehicle may have
//!   worn differently (a replaced wheelset is at `x* = 0`). The reference is followed until
//!   it has passed the measured wheels (see `search_done`), not further than the forecast
//!   itself needs when a wheel is near its limits.
//! * **Offsets.** What the reference state at `x*` does not explain is carried along: the
//!   measures' differences (added to every later state's measures until the vehicle is
//!   turned) and the depth differences on the wheel's grid (the reported profile is the
//!   measured profile worn by the reference's later wear). The radius loss counts from the
//!   measured diameter.
//! * **Where it holds.** The wear from `x*` on is the reference's, so the join is as good as
//!   the reference state at `x*` is the measured wheel. The misfit is measured twice: the
//!   largest measure difference, and the shape difference — the median |depth difference|
//!   along the design profile's normals after the best vertical shift (a profile's
//!   vertical datum is the instrument's). A vehicle is joined only where both are
//!   within the scenario's tolerance (`[planner.measured_wheels] tolerance_mm`, default
//!   0.5 mm: a vehicle's misfit is the largest of 36 noisy measures) in the load state that
//!   explains it best — its past ran under some friction history; in the other states the
//!   nearest state and its larger offsets continue it (measured on the bundled synthetic
//!   campaign, made in the μ 0.30 state: misfits ≈ 0.2 mm there, 0.5–0.6 mm in the μ 0.40
//!   state); otherwise it gets a
//!   trajectory of its own from its measured profiles, as `start = "own"` gives every
//!   measured vehicle (the brute force the join is tested against,
//!   `tests/suite/measured_start.rs`).
//!
//! Units: m of reference distance and of depth.

use crate::fleet::ReprofilingPolicy;
use crate::planner::trajectory::{WheelState, WheelTrajectory};
use crate::profile::measures::wheel_measures;
use crate::profile::Profile;

/// Farthest reference distance searched for an equivalent state, m: 500 000 km, six times
/// the ≈ 80 000 km a Minuetto wheel runs to its Sd limit (seed 002) — a search that gets
/// there has a wheel that does not wear along its reference (it is not joined).
pub const MAX_JOIN_DISTANCE_M: f64 = 5e8;

/// One wheel's place on its reference trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct JoinedWheel {
    /// Reference distance of its equivalent state, m.
    pub from_m: f64,
    /// Measured minus reference measures at `from_m` (Sd, Sh, qR); the radius loss offset
    /// is minus the reference's at `from_m`, so the wheel's loss counts from its measured
    /// diameter.
    pub offset: WheelState,
    /// Measured minus reference depths at `from_m` on the wheel's grid, m.
    pub depth_offset_m: Vec<f64>,
    /// Largest |difference| of Sd, Sh, qR at the equivalent state, m.
    pub measure_misfit_m: f64,
    /// Median |depth difference| after the best vertical shift, m.
    pub shape_misfit_m: f64,
}

impl JoinedWheel {
    /// A wheel at its design profile: the reference's start, no offset.
    pub fn at_design(grid_points: usize) -> Self {
        JoinedWheel {
            from_m: 0.0,
            offset: WheelState::default(),
            depth_offset_m: vec![0.0; grid_points],
            measure_misfit_m: 0.0,
            shape_misfit_m: 0.0,
        }
    }

    /// The larger of its two misfits, m.
    pub fn misfit_m(&self) -> f64 {
        self.measure_misfit_m.max(self.shape_misfit_m)
    }

    /// The wheel's measures when its reference is at `reference`.
    pub fn measures(&self, reference: WheelState) -> WheelState {
        WheelState {
            sh_m: reference.sh_m + self.offset.sh_m,
            sd_m: reference.sd_m + self.offset.sd_m,
            qr_m: reference.qr_m + self.offset.qr_m,
            radius_loss_m: reference.radius_loss_m + self.offset.radius_loss_m,
        }
    }

    /// The wheel's depths when its reference has `reference_m`.
    pub fn depths(&self, mut reference_m: Vec<f64>) -> Vec<f64> {
        for (d, o) in reference_m.iter_mut().zip(&self.depth_offset_m) {
            *d += o;
        }
        reference_m
    }
}

/// Sd, Sh, qR of a state, m.
fn measures_of(s: &WheelState) -> [f64; 3] {
    [s.sd_m, s.sh_m, s.qr_m]
}

/// The point of a piecewise-linear path nearest to `target` (Euclidean), as (position,
/// largest |component difference| there); the first such point on ties. `path` holds
/// (position, value) in increasing position and is not empty.
pub fn nearest_on_path(path: &[(f64, [f64; 3])], target: [f64; 3]) -> (f64, f64) {
    let gap = |v: &[f64; 3]| -> [f64; 3] { [v[0] - target[0], v[1] - target[1], v[2] - target[2]] };
    let norm2 = |g: [f64; 3]| g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    let (mut best_x, mut best_gap) = (path[0].0, gap(&path[0].1));
    for pair in path.windows(2) {
        let ((x0, a), (x1, b)) = (pair[0], pair[1]);
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let dd = norm2(d);
        // Minimiser of |a + t·d − target|² on t ∈ [0, 1] (closed form of the quadratic).
        let t = if dd > 0.0 {
            let g = gap(&a);
            (-(g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) / dd).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let at = [a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]];
        let g = gap(&at);
        if norm2(g) < norm2(best_gap) {
            best_x = x0 + t * (x1 - x0);
            best_gap = g;
        }
    }
    let misfit = best_gap.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
    (best_x, misfit)
}

/// The median |difference| of `measured − reference` depths (`None` where either is not
/// defined) after the vertical shift that minimises their squares (a shift δz moves a depth by
/// δz·n_z, n_z the inward normal's vertical component), m. The median, not the RMS: a grid
/// normal that meets a worn flank at another crossing than its neighbours' gives one
/// point a difference of millimetres that is no difference of shape.
fn shape_misfit_m(differences: &[Option<f64>], inward_z: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> = differences
        .iter()
        .zip(inward_z)
        .filter_map(|(d, n)| d.map(|d| (d, *n)))
        .collect();
    if pairs.is_empty() {
        return f64::INFINITY;
    }
    let nn: f64 = pairs.iter().map(|(_, n)| n * n).sum();
    let shift = if nn > 0.0 {
        pairs.iter().map(|(r, n)| r * n).sum::<f64>() / nn
    } else {
        0.0
    };
    let mut residuals: Vec<f64> = pairs.iter().map(|(r, n)| (r - shift * n).abs()).collect();
    residuals.sort_by(f64::total_cmp);
    residuals[residuals.len() / 2]
}

/// Whether the search for equivalent states may stop. It may once every measured wheel's
/// reference Sd is below its measured Sd by more than `tolerance_m` (the reference has
/// passed it), or once one has and every measured wheel has a state within `tolerance_m`
/// of it already — a wheel whose measures hardly move along the reference (one that does
/// not flange) matches many states, and hardly wears whichever it takes — or once a wheel
/// of the reference breaches the policy's limits at `diameter_m` (a measured wheel is
/// inside them), or at [`MAX_JOIN_DISTANCE_M`].
fn search_done(
    steps: &[crate::planner::trajectory::WheelStep],
    targets: &[Option<[f64; 3]>],
    policy: &ReprofilingPolicy,
    diameter_m: f64,
    tolerance_m: f64,
) -> bool {
    let last = steps.last().expect("never empty");
    let passed: Vec<bool> = targets
        .iter()
        .zip(&last.measures)
        .filter_map(|(t, m)| t.map(|t| m.sd_m < t[0] - tolerance_m))
        .collect();
    let matched = || {
        targets.iter().enumerate().all(|(w, t)| {
            t.is_none_or(|t| {
                let path: Vec<(f64, [f64; 3])> = steps
                    .iter()
                    .map(|s| (s.distance_m, measures_of(&s.measures[w])))
                    .collect();
                nearest_on_path(&path, t).1 <= tolerance_m
            })
        })
    };
    let breached = last
        .measures
        .iter()
        .any(|m| !policy.breaches(&m.measures(), diameter_m).is_empty());
    passed.iter().all(|p| *p)
        || (passed.iter().any(|p| *p) && matched())
        || breached
        || last.distance_m >= MAX_JOIN_DISTANCE_M
}

/// The equivalent states of a vehicle's `measured` wheels (fleet order; `None`: at its
/// design profile) on `t`, its design's reference trajectory, which is extended as far as
/// the search needs; `nodes` is the trajectory's profile node count (each measured profile
/// is compared as the trajectory would start from it). An `Err` only for a profile without
/// measures.
pub fn join_vehicle(
    t: &mut WheelTrajectory,
    measured: &[Option<Profile>],
    nodes: usize,
    policy: &ReprofilingPolicy,
    diameter_m: f64,
    tolerance_m: f64,
) -> Result<Vec<JoinedWheel>, String> {
    let measured: Vec<Option<Profile>> = measured
        .iter()
        .map(|p| p.as_ref().map(|p| p.resampled(nodes)).transpose())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("measured wheel profile: {e}"))?;
    let targets: Vec<Option<[f64; 3]>> = measured
        .iter()
        .map(|p| {
            p.as_ref()
                .map(|p| {
                    wheel_measures(p)
                        .map(|m| [m.flange_thickness, m.flange_height, m.qr])
                        .map_err(|e| format!("measured wheel profile: {e}"))
                })
                .transpose()
        })
        .collect::<Result<_, _>>()?;
    loop {
        if t.stop().is_some() || search_done(&t.steps, &targets, policy, diameter_m, tolerance_m) {
            break;
        }
        let next_m = t.steps.last().expect("never empty").distance_m + 1.0;
        t.extend_to(next_m);
    }
    measured
        .iter()
        .zip(&targets)
        .enumerate()
        .map(|(w, (profile, target))| {
            let (Some(profile), Some(target)) = (profile, target) else {
                return Ok(JoinedWheel::at_design(t.grid(w).len()));
            };
            let path: Vec<(f64, [f64; 3])> = t
                .steps
                .iter()
                .map(|s| (s.distance_m, measures_of(&s.measures[w])))
                .collect();
            let (from_m, measure_misfit_m) = nearest_on_path(&path, *target);
            let (depth, reference) = t.at(w, from_m)?;
            let grid = t.grid(w);
            let measured_depth = grid.depths_found(profile);
            // The reference's depths where its bracketing states both have one (the
            // trajectory records 0 where a grid normal misses a state), linear between.
            let k = t
                .steps
                .partition_point(|s| s.distance_m <= from_m)
                .saturating_sub(1);
            let a = grid.depths_found(&t.steps[k].profiles[w]);
            let reference_depth: Vec<Option<f64>> = match t.steps.get(k + 1) {
                None => a,
                Some(next) => {
                    let (x0, x1) = (t.steps[k].distance_m, next.distance_m);
                    let f = if x1 > x0 {
                        (from_m - x0) / (x1 - x0)
                    } else {
                        0.0
                    };
                    a.iter()
                        .zip(grid.depths_found(&next.profiles[w]))
                        .map(|(a, b)| Some(a.as_ref()? + f * (b? - a.as_ref()?)))
                        .collect()
                }
            };
            let both: Vec<Option<f64>> = measured_depth
                .iter()
                .zip(&reference_depth)
                .map(|(m, r)| Some(m.as_ref()? - r.as_ref()?))
                .collect();
            let shape_misfit_m = shape_misfit_m(&both, &grid.inward_z);
            let depth_offset_m = measured_depth
                .iter()
                .zip(&depth)
                .map(|(m, r)| m.map_or(0.0, |m| m - r))
                .collect();
            Ok(JoinedWheel {
                from_m,
                offset: WheelState {
                    sd_m: target[0] - reference.sd_m,
                    sh_m: target[1] - reference.sh_m,
                    qr_m: target[2] - reference.qr_m,
                    radius_loss_m: -reference.radius_loss_m,
                },
                depth_offset_m,
                measure_misfit_m,
                shape_misfit_m,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight path from (0,0,0) at 0 to (2,4,-2) at 10: the nearest point to a target on
    /// it is its own position, and off it the orthogonal projection (closed form).
    #[test]
    fn the_nearest_point_of_a_path_is_the_orthogonal_projection() {
        let path = [(0.0, [0.0, 0.0, 0.0]), (10.0, [2.0, 4.0, -2.0])];
        let (x, misfit) = nearest_on_path(&path, [1.0, 2.0, -1.0]);
        assert!((x - 5.0).abs() < 1e-12 && misfit < 1e-12);
        // (1,2,-1) + (2,-1,0) ⟂ (2,4,-2): the projection is the midpoint, the misfit 2.
        let (x, misfit) = nearest_on_path(&path, [3.0, 1.0, -1.0]);
        assert!((x - 5.0).abs() < 1e-12, "{x}");
        assert!((misfit - 2.0).abs() < 1e-12, "{misfit}");
        // Before the start: the start.
        let (x, _) = nearest_on_path(&path, [-1.0, -2.0, 1.0]);
        assert_eq!(x, 0.0);
    }

    #[test]
    fn a_vertical_shift_is_no_shape_misfit() {
        let inward_z: Vec<f64> = (0..20).map(|i| (i as f64 / 19.0 * 1.5).cos()).collect();
        let shifted: Vec<Option<f64>> = inward_z.iter().map(|n| Some(3e-4 * n)).collect();
        assert!(shape_misfit_m(&shifted, &inward_z) < 1e-15);
        // A difference over most of the profile is one of shape (±0.2 mm alternating: no
        // vertical shift explains it); one odd point is not.
        let rough: Vec<Option<f64>> = (0..20)
            .map(|i| Some(if i % 2 == 0 { 2e-4 } else { -2e-4 }))
            .collect();
        let m = shape_misfit_m(&rough, &inward_z);
        assert!(m > 1e-4 && m < 3e-4, "{m}");
        // A 3 mm spike moves the others only by the least-squares shift it pulls,
        // 3 mm · n₁₀ / Σn² ≈ 0.19 mm times their own n (median ≈ 0.7): ≈ 0.13 mm.
        let spike: Vec<Option<f64>> = (0..20)
            .map(|i| Some(if i == 10 { 3e-3 } else { 0.0 }))
            .collect();
        assert!(shape_misfit_m(&spike, &inward_z) < 2e-4);
    }
}
