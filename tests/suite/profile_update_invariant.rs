//! The profile update only removes material (issue 21): whatever the depth it is given, a
//! successful update leaves every node of the new profile inside or on the old profile
//! (signed distance ≤ 1e-9 m, rounding) and removes a non-negative area; an update that
//! cannot keep the curve simple (a fold, a loop) is refused, never accepted.
//!
//! Profiles: the new S1002 wheel and 60E1 rail; the same after several random worn steps;
//! ridged ones (sharp ridges cut by unsmoothed one-node spikes); and an overhanging rail head
//! (a circular arc of 240°, whose sides are undercut). Depths: smooth bumps plus one-node
//! spikes, under every smoothing of the closed set.
//!
//! The distance is measured independently of the update: the nearest point of the old
//! spline found by a golden-section search along its arc length, the sign from the old
//! outward normal there. The check is at the new nodes, which the update places itself; the
//! new spline between them deviates from an exact offset by the spline's interpolation
//! error (O(h⁴) in the node spacing, ≈ 10⁻⁸ m for 250 nodes on a rail head).

use crate::common;

use nalgebra::Vector2;
use proptest::prelude::*;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::profile::wear_ops::trim_swallowtails;
use railwear::profile::{GeometryError, Profile, ProfileKind, MM};
use railwear::wear::update::{update_profile, Smoothing, UpdateScratch};

/// Signed distance (m) of `q` from `profile`: negative inside the material.
fn signed_distance(profile: &Profile, q: Vector2<f64>) -> f64 {
    let s = profile.arc_length();
    let nearest = (0..s.len())
        .min_by(|&a, &b| {
            let da = (profile.points()[a] - q).norm();
            let db = (profile.points()[b] - q).norm();
            da.total_cmp(&db)
        })
        .expect("a profile has points");
    let (mut lo, mut hi) = (
        s[nearest.saturating_sub(1)],
        s[(nearest + 1).min(s.len() - 1)],
    );
    let f = |t: f64| (profile.point_at(t) - q).norm_squared();
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(a) < f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let t = 0.5 * (lo + hi);
    let p = profile.point_at(t);
    let distance = (q - p).norm();
    if (q - p).dot(&profile.normal_at(t)) > 0.0 {
        distance
    } else {
        -distance
    }
}

/// Area removed between `old` and `new` (m²): the shoelace area of the region bounded by the
/// old curve and the new one traversed back, signed so that removal is positive for both
/// kinds (a rail is ordered with its material on the right, a wheel on the left).
fn removed_area(old: &Profile, new: &Profile) -> f64 {
    let ring: Vec<Vector2<f64>> = old
        .points()
        .iter()
        .chain(new.points().iter().rev())
        .copied()
        .collect();
    let twice: f64 = ring
        .iter()
        .zip(ring.iter().cycle().skip(1))
        .map(|(a, b)| a.x * b.y - a.y * b.x)
        .sum();
    match old.kind() {
        ProfileKind::Rail => -0.5 * twice,
        ProfileKind::Wheel => 0.5 * twice,
    }
}

/// A 240° arc of radius 10 mm, material inside: a rail head undercut on both sides.
fn overhanging_head() -> Profile {
    let n = 240;
    let points = (0..n)
        .map(|i| {
            // From 210° down to −30°, clockwise over the top.
            let angle = (210.0 - 240.0 * i as f64 / (n - 1) as f64).to_radians();
            Vector2::new(10.0 * MM * angle.cos(), 10.0 * MM * angle.sin())
        })
        .collect();
    Profile::new(ProfileKind::Rail, points).unwrap()
}

/// Gaussian bumps plus one-node spikes `(fraction of the points, amplitude mm)`.
fn bumps(profile: &Profile, spec: &[(f64, f64, f64)], spikes: &[(f64, f64)]) -> Vec<f64> {
    let n = profile.len();
    let mut depth = common::gaussian_bumps(profile, spec);
    for &(at, amp_mm) in spikes {
        let i = ((at * n as f64) as usize).min(n - 1);
        depth[i] += amp_mm * MM;
    }
    depth
}

fn smoothing(choice: u8) -> Smoothing {
    match choice % 4 {
        0 => Smoothing::None,
        1 => Smoothing::Gaussian { sigma_mm: 1.0 },
        2 => Smoothing::MovingAverage { window_mm: 2.0 },
        _ => Smoothing::ParabolicSpline {
            knot_spacing_mm: 2.0,
        },
    }
}

/// The start profile: 0 wheel, 1 rail, 2 overhanging head; then `worn_steps` random worn
/// steps, or ridged by unsmoothed spikes.
fn start_profile(base: u8, worn_steps: &[(f64, f64, f64)], ridged: bool) -> Profile {
    let mut p = match base % 3 {
        0 => s1002(DEFAULT_SPACING_M).unwrap().resampled(250).unwrap(),
        1 => uic60(RailInclination::OneIn40, DEFAULT_SPACING_M)
            .unwrap()
            .resampled(250)
            .unwrap(),
        _ => overhanging_head(),
    };
    let mut scratch = UpdateScratch::default();
    for step in worn_steps {
        let depth = bumps(&p, &[*step], &[]);
        if let Ok(next) = update_profile(&p, &depth, &Smoothing::default(), 250, &mut scratch) {
            p = next;
        }
    }
    if ridged {
        let spikes: Vec<(f64, f64)> = (0..8).map(|k| (0.1 + 0.1 * k as f64, 0.05)).collect();
        let depth = bumps(&p, &[], &spikes);
        if let Ok(next) = update_profile(&p, &depth, &Smoothing::None, 250, &mut scratch) {
            p = next;
        }
    }
    p
}

fn check_update(old: &Profile, depth: &[f64], smoothing: &Smoothing) -> Result<bool, String> {
    let mut scratch = UpdateScratch::default();
    match update_profile(old, depth, smoothing, 250, &mut scratch) {
        Ok(new) => {
            for (i, q) in new.points().iter().enumerate() {
                let d = signed_distance(old, *q);
                if d > 1e-9 {
                    return Err(format!("node {i} stands {d:e} m outside the old profile"));
                }
            }
            let area = removed_area(old, &new);
            if area < -1e-15 {
                return Err(format!("the update removed a negative area {area:e} m²"));
            }
            Ok(true)
        }
        Err(GeometryError::Fold { .. } | GeometryError::SelfIntersection { .. }) => Ok(false),
        Err(e) => Err(format!("unexpected error {e}")),
    }
}

fn steps() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((0.05f64..0.95, 2.0f64..10.0, 0.0f64..0.3), 0..4)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn an_update_never_adds_material(
        base in 0u8..3,
        worn in steps(),
        ridged in any::<bool>(),
        bumps_spec in prop::collection::vec((0.05f64..0.95, 0.5f64..10.0, 0.0f64..0.4), 1..4),
        spikes in prop::collection::vec((0.0f64..1.0, 0.0f64..0.3), 0..3),
        choice in 0u8..4,
    ) {
        let old = start_profile(base, &worn, ridged);
        let depth = bumps(&old, &bumps_spec, &spikes);
        let outcome = check_update(&old, &depth, &smoothing(choice));
        prop_assert!(outcome.is_ok(), "{}", outcome.unwrap_err());
    }
}

#[test]
fn the_default_smoothing_updates_every_bundled_kind_of_profile() {
    // The update must not only be safe but usable: under the default smoothing, a 0.3 mm step
    // with a one-node spike (the seizure region's signature) on each start profile succeeds.
    for base in 0..3 {
        for ridged in [false, true] {
            let old = start_profile(base, &[(0.4, 4.0, 0.2)], ridged);
            let depth = bumps(&old, &[(0.5, 3.0, 0.25)], &[(0.45, 0.3)]);
            let updated = check_update(&old, &depth, &Smoothing::default());
            assert_eq!(updated, Ok(true), "base {base}, ridged {ridged}");
        }
    }
}

/// A fin 2 mm thick and 10 mm tall on a flat base (rail kind: material below), points every
/// 0.05 mm.
fn fin() -> Profile {
    let corners: [(f64, f64); 6] = [
        (-10.0, 0.0),
        (-1.0, 0.0),
        (-1.0, 10.0),
        (1.0, 10.0),
        (1.0, 0.0),
        (10.0, 0.0),
    ];
    let mut points = Vec::new();
    for w in corners.windows(2) {
        let ((y0, z0), (y1, z1)) = (w[0], w[1]);
        let n = ((y1 - y0).hypot(z1 - z0) / 0.05).round() as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            points.push(Vector2::new(y0 + t * (y1 - y0), z0 + t * (z1 - z0)) * MM);
        }
    }
    points.push(Vector2::new(10.0, 0.0) * MM);
    Profile::new(ProfileKind::Rail, points).unwrap()
}

#[test]
fn an_offset_that_crosses_itself_is_refused() {
    // 1.5 mm off both faces of a 2 mm fin, tapered smoothly to zero 1 mm before its tip and
    // its root: no segment turns back (the faces are straight, the depth changes slowly), so
    // only the global check sees that the two faces now cross. Returning that curve would
    // put the fin's far face outside its near face: material where there was air.
    let old = fin();
    let depth: Vec<f64> = old
        .points()
        .iter()
        .map(|p| {
            let (y, z) = (p.x / MM, p.y / MM);
            if y.abs() > 0.999 && y.abs() < 1.001 && (1.0..=9.0).contains(&z) {
                let taper = ((z - 1.0).min(9.0 - z)).min(1.0);
                1.5 * MM * (0.5 - 0.5 * (std::f64::consts::PI * taper).cos())
            } else {
                0.0
            }
        })
        .collect();
    let mut scratch = UpdateScratch::default();
    let outcome = update_profile(&old, &depth, &Smoothing::None, 500, &mut scratch);
    assert!(
        matches!(outcome, Err(GeometryError::SelfIntersection { .. })),
        "{:?}",
        outcome.map(|p| p.len())
    );
    // Half the depth keeps the faces apart: the same update is then accepted and safe.
    let half: Vec<f64> = depth.iter().map(|d| 0.5 * d).collect();
    assert_eq!(check_update(&old, &half, &Smoothing::None), Ok(true));
}

#[test]
fn a_swallowtail_is_cut_at_its_crossing() {
    // A → B → C → D → E … where segment D–E crosses B–C: the loop B–C–D–E closes at the
    // crossing X, and the outer path A, B, X, E, F, G is what is left. X is checked against
    // both segments' lines (cross products, 1e-12).
    let v = |x: f64, y: f64| Vector2::new(x, y);
    let points = vec![
        v(0.0, 0.0),
        v(2.0, 0.0),
        v(3.0, 1.0),
        v(2.5, 1.5),
        v(2.2, -0.5),
        v(4.0, -0.5),
        v(6.0, -0.5),
    ];
    let trimmed = trim_swallowtails(points.clone()).unwrap();
    assert_eq!(trimmed.len(), 6);
    assert_eq!(trimmed[..2], points[..2]);
    assert_eq!(trimmed[3..], points[4..]);
    let x = trimmed[2];
    let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
    assert!(cross(points[2] - points[1], x - points[1]).abs() < 1e-12);
    assert!(cross(points[4] - points[3], x - points[3]).abs() < 1e-12);
    assert!(railwear::profile::curve::find_self_intersection(&trimmed).is_none());
}
