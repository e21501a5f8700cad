//! The generated profiles of seed 001's Tvärbanan pair — the A32 tram wheel and the BV50
//! (50E3) rail — against what the seed and the standard say: slopes and angles of the wheel's
//! straight sections, tangent continuity, the tread datum, the wheel measures; the rail's head
//! width, crown radius, symmetry and inclination; the bundled data files and the CLI.

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{DMatrix, DVector, Vector2};
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::measures::{tread_datum_z, wheel_measures};
use railwear::profile::standard::rail_head::HeadGeometry;
use railwear::profile::standard::{
    a32, bv50, bv50::BV50_HEAD, standard_wheel, RailInclination, Section, DEFAULT_SPACING_M,
};
use railwear::profile::{Profile, MM};
use railwear::vehicle::VehicleModel;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Points of `p` in mm.
fn points_mm(p: &Profile) -> Vec<(f64, f64)> {
    p.points().iter().map(|q| (q.x / MM, q.y / MM)).collect()
}

/// The profile point nearest to `y` among those with `keep(point)` (mm).
fn nearest_in(p: &Profile, y: f64, keep: impl Fn(&(f64, f64)) -> bool) -> (f64, f64) {
    points_mm(p)
        .into_iter()
        .filter(|q| keep(q))
        .min_by(|a, b| (a.0 - y).abs().total_cmp(&(b.0 - y).abs()))
        .expect("a point in range")
}

/// Angle between two headings (rad), folded into [0, π].
fn heading_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}

/// Largest position gap (mm) and heading jump (rad) over the joints of `sections`.
fn worst_joint(sections: &[Section]) -> (f64, f64) {
    sections
        .windows(2)
        .fold((0.0f64, 0.0f64), |(gap, jump), w| {
            let (a, b) = (w[0].end(), w[1].start());
            let g = (a.0 - b.0).hypot(a.1 - b.1);
            (
                gap.max(g),
                jump.max(heading_gap(w[0].end_heading(), w[1].start_heading())),
            )
        })
}

/// Largest turn between consecutive chords of `p` (rad).
fn largest_turn(p: &Profile) -> f64 {
    p.points()
        .windows(3)
        .map(|w| {
            let (u, v) = (w[1] - w[0], w[2] - w[1]);
            (u.x * v.y - u.y * v.x).atan2(u.dot(&v)).abs()
        })
        .fold(0.0, f64::max)
}

// ---- A32 wheel -------------------------------------------------------------------------

#[test]
fn a32_tread_is_inclined_1_in_40() {
    // Two points of the straight tread, 20 mm and 30 mm from the datum (the throat ends at
    // y ≈ −26 mm, the blend starts at y ≈ +38 mm). The points are spline evaluations over
    // collinear construction points, so they lie on the line to rounding (≈ 1e-13 in slope);
    // 1e-9 is the brief's bound and far below the next plausible slope (1:30 differs by 8e-3).
    let w = a32(DEFAULT_SPACING_M).unwrap();
    let a = nearest_in(&w, -20.0, |_| true);
    let b = nearest_in(&w, 30.0, |_| true);
    let slope = (b.1 - a.1) / (b.0 - a.0);
    eprintln!("A32: tread slope − 1/40 = {:.1e}", slope - 1.0 / 40.0);
    assert!((slope - 1.0 / 40.0).abs() < 1e-9, "tread slope {slope}");
}

#[test]
fn a32_outer_section_is_inclined_1_in_10() {
    // Points at 44 mm and 49.5 mm (the R50 blend ends at y ≈ 41.9 mm, the face is at 50 mm);
    // same reasoning and bound as for the tread.
    let w = a32(DEFAULT_SPACING_M).unwrap();
    let a = nearest_in(&w, 44.0, |_| true);
    let b = nearest_in(&w, 49.5, |_| true);
    let slope = (b.1 - a.1) / (b.0 - a.0);
    eprintln!("A32: outer slope − 1/10 = {:.1e}", slope - 1.0 / 10.0);
    assert!((slope - 1.0 / 10.0).abs() < 1e-9, "outer slope {slope}");
}

#[test]
fn a32_flank_is_straight_at_62_degrees() {
    // Two flank points at 19 mm and 11 mm below the datum level (the straight runs from
    // z ≈ −21.2 to −8.6 mm); points on the flank side of the tip (y > −55 mm). Rounding only,
    // so the brief's 1e-6 rad holds with a wide margin.
    let w = a32(DEFAULT_SPACING_M).unwrap();
    let on_flank =
        |z: f64| move |q: &(f64, f64)| q.0 > -55.0 && q.0 < -30.0 && (q.1 - z).abs() < 0.3;
    let a = nearest_in(&w, -47.0, on_flank(-19.0));
    let b = nearest_in(&w, -42.0, on_flank(-11.0));
    let angle = (b.1 - a.1).atan2(b.0 - a.0);
    eprintln!(
        "A32: flank angle − 62° = {:.1e} rad",
        angle - 62f64.to_radians()
    );
    assert!(
        (angle - 62f64.to_radians()).abs() < 1e-6,
        "flank at {}°",
        angle.to_degrees()
    );
    // The seed's two statements of the flank agree: tan 62° = 1.8807 ≈ 1.88 (to its 3
    // digits, ±0.005).
    assert!((62f64.to_radians().tan() - 1.88).abs() < 0.005);
}

#[test]
fn a32_sections_join_tangentially() {
    // Each section ends where the next begins (1e-9 mm: rounding of values ≤ 70 mm) and
    // leaves in the direction the next one starts in (the brief's 1e-6 rad).
    let (gap, jump) = worst_joint(&a32::sections_mm());
    eprintln!("A32: joints: gap {gap:.1e} mm, tangent jump {jump:.1e} rad");
    assert!(gap < 1e-9, "joint gap {gap} mm");
    assert!(jump < 1e-6, "tangent jump {jump} rad");
    // And the generated points have no kink: consecutive chords turn by at most what the
    // tightest arc (the tip, 12.76 mm) turns over one 0.2 mm chord (observed 0.01568 rad);
    // 5 % over that allows for the chord length (total / count, within 0.2 % of 0.2 mm) and
    // stays far below a corner such as the 4.3° tread/outer kink (0.075 rad).
    let turn = largest_turn(&a32(DEFAULT_SPACING_M).unwrap());
    let bound = 1.05 * DEFAULT_SPACING_M / MM / a32::tip_radius_mm();
    eprintln!("A32: largest chord turn {turn:.5} rad (bound {bound:.5})");
    assert!(turn < bound, "largest turn {turn} rad > {bound}");
}

#[test]
fn a32_tread_datum_is_at_z_0_so_the_radius_there_is_315_mm() {
    // The profile does not carry the radius: the vehicle file gives r0 and the rolling radius
    // at y is r0 − z(y). At the datum z = 0 (to 1e-12 m, rounding), so the rolling radius is
    // the nominal 315 mm, half the seed's 630 mm.
    let w = a32(DEFAULT_SPACING_M).unwrap();
    let z0 = tread_datum_z(&w).unwrap();
    assert!(z0.abs() < 1e-12, "z at the datum {z0} m");
    assert!((a32::NOMINAL_RADIUS_M - z0 - 0.630 / 2.0).abs() < 1e-12);
}

#[test]
fn a32_measures_its_assumed_flange() {
    // Sh: the tip is found by golden-section search on the spline over the R12.76 arc
    // (spline error on an arc at 0.2 mm spacing < 1e-6 mm): 1e-4 mm. Sd: a crossing of the
    // straight flank, exact to rounding: 1e-6 mm. qR: the flank point 2 mm above the tip lies
    // on the tip arc, at y = y_c + √(r² − (r − 2)²) with the arc's centre y_c = −70 + r; the
    // spline's crossing there agrees to 1e-3 mm.
    let m = wheel_measures(&a32(DEFAULT_SPACING_M).unwrap()).unwrap();
    let (sh, sd, qr) = (m.flange_height / MM, m.flange_thickness / MM, m.qr / MM);
    eprintln!("A32: Sh {sh:.4}  Sd {sd:.4}  qR {qr:.4} mm");
    assert!((sh - a32::FLANGE_HEIGHT_MM).abs() < 1e-4, "Sh {sh}");
    assert!((sd - a32::FLANGE_THICKNESS_MM).abs() < 1e-6, "Sd {sd}");
    let r = a32::tip_radius_mm();
    let y_qr = -70.0 + r + (r * r - (r - 2.0).powi(2)).sqrt();
    let qr_expected = (a32::FLANGE_THICKNESS_MM - 70.0) - y_qr;
    assert!((qr - qr_expected).abs() < 1e-3, "qR {qr} vs {qr_expected}");
    // Inside the A32 fleet's operator limits (fleets/a32.toml: Sd ≥ 27.5, Sh ≤ 36, qR ≥ 6.5).
    assert!(sd > 27.5 && sh < 36.0 && qr > 6.5);
}

#[test]
fn a_vehicle_file_may_name_the_built_in_a32_wheel() {
    let file = repo("fleets/vehicles/manchester.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let edited = text.replace("\"../wheels/s1002.csv\"", "\"a32\"");
    assert_ne!(text, edited, "the Manchester file names its wheel profile");
    let model = VehicleModel::from_toml_str(&edited, &file).unwrap();
    let wheel = a32(DEFAULT_SPACING_M).unwrap();
    assert_eq!(model.wheelsets[0].profiles[0], wheel);
    assert_eq!(
        standard_wheel("A32", DEFAULT_SPACING_M).unwrap().unwrap(),
        wheel
    );
    assert!(standard_wheel("a33", DEFAULT_SPACING_M).is_none());
}

// ---- BV50 (50E3) rail ----------------------------------------------------------------------

/// Circle fitted (algebraically, least squares by SVD) to `pts` (mm): centre and radius.
fn fitted_circle(pts: &[(f64, f64)]) -> ((f64, f64), f64) {
    // y² + z² + D·y + E·z + F = 0 for every point.
    let a = DMatrix::from_fn(pts.len(), 3, |i, j| match j {
        0 => pts[i].0,
        1 => pts[i].1,
        _ => 1.0,
    });
    let b = DVector::from_fn(pts.len(), |i, _| -(pts[i].0.powi(2) + pts[i].1.powi(2)));
    let x = a.svd(true, true).solve(&b, 1e-14).unwrap();
    let centre = (-x[0] / 2.0, -x[1] / 2.0);
    (centre, (centre.0.powi(2) + centre.1.powi(2) - x[2]).sqrt())
}

/// Line y = a + b·z fitted by least squares to `pts` (mm): (a, b). Suits a steep flank.
fn fitted_steep_line(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let mz = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let szz: f64 = pts.iter().map(|p| (p.1 - mz).powi(2)).sum();
    let szy: f64 = pts.iter().map(|p| (p.1 - mz) * (p.0 - my)).sum();
    let b = szy / szz;
    (my - b * mz, b)
}

/// Points of `p` on one side (`side` = ±1) with `lo < z < hi` (mm).
fn band(p: &Profile, side: f64, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    points_mm(p)
        .into_iter()
        .filter(|q| q.0 * side > 0.0 && q.1 > lo && q.1 < hi)
        .collect()
}

/// The joint of the gauge-corner arc and the straight flank on one side (`side` = ±1) of
/// the upright head (mm), with the fitted corner radius and flank slope dy/dz: the circle
/// fitted to the corner points (13.0 to 3.5 mm below the crown) and the line fitted to the
/// flank points (31 to 17 mm below) are tangent there, so the joint is the foot of the
/// perpendicular from the circle's centre to the line.
fn corner_flank_joint(p: &Profile, side: f64) -> ((f64, f64), f64, f64) {
    let (centre, radius) = fitted_circle(&band(p, side, -13.0, -3.5));
    let (a, b) = fitted_steep_line(&band(p, side, -31.0, -17.0));
    let d = (b / b.hypot(1.0), 1.0 / b.hypot(1.0));
    let t = (centre.0 - a) * d.0 + centre.1 * d.1;
    ((a + t * d.0, t * d.1), radius, b)
}

#[test]
fn bv50_head_width_is_70_mm_at_the_end_of_the_gauge_corner() {
    // The standard's head width is taken where the R13 corner meets the 1:20 flank (60E1:
    // 72.000 mm there, REFERENCE.md §5.2). The joints are found on the generated upright
    // head from fits alone (a circle to the corner, a line to the flank), the fits checked
    // against the drawing's R13 (1e-3 mm) and 1:20 (1e-6). The points lie on the curves to
    // the spline's error (< 1e-6 mm), so the width is good to ≈ 1e-5 mm; the tabulated arc
    // ends (to 0.001 mm) put the drawing 0.00025 mm off the round 70: 1e-3 mm.
    let p = bv50(RailInclination::Upright, DEFAULT_SPACING_M).unwrap();
    let (gauge, r_gauge, b_gauge) = corner_flank_joint(&p, -1.0);
    let (field, r_field, b_field) = corner_flank_joint(&p, 1.0);
    for r in [r_gauge, r_field] {
        assert!((r - 13.0).abs() < 1e-3, "corner radius {r} mm");
    }
    // The flank widens 1 mm per 20 mm downwards on both sides (dy/dz = ∓1/20).
    assert!((b_field + 1.0 / 20.0).abs() < 1e-6, "field flank {b_field}");
    assert!((b_gauge - 1.0 / 20.0).abs() < 1e-6, "gauge flank {b_gauge}");
    assert!(
        (field.1 - gauge.1).abs() < 1e-4,
        "joints {gauge:?}, {field:?}"
    );
    let width = field.0 - gauge.0;
    eprintln!(
        "BV50: head width {width:.5} mm at {:.3} mm below the crown",
        -field.1
    );
    assert!((width - 70.0).abs() < 1e-3, "head width {width} mm");
}

#[test]
fn bv50_crown_radius_is_300_mm() {
    // Fit a circle to the crown points (|y| < 9 mm; the R300 arc ends at |y| = 9.1165 mm).
    // The points lie on the arc to the spline's error (< 1e-9 mm), so the fit recovers 300 mm
    // to far better than the brief's 0.1 %.
    let p = bv50(RailInclination::Upright, DEFAULT_SPACING_M).unwrap();
    let crown: Vec<(f64, f64)> = points_mm(&p)
        .into_iter()
        .filter(|q| q.0.abs() < 9.0)
        .collect();
    assert!(crown.len() > 80, "{} crown points", crown.len());
    let (_, r) = fitted_circle(&crown);
    eprintln!("BV50: crown radius {r:.4} mm from {} points", crown.len());
    assert!((r - 300.0).abs() < 0.3, "crown radius {r} mm");
}

#[test]
fn bv50_sections_join_tangentially_and_the_head_is_symmetric() {
    // Joints: 1e-9 mm and 1e-6 rad as for the wheel. The crown starts level at the axis, so
    // mirroring the half joins it tangentially too.
    let half = BV50_HEAD.field_half_sections_mm();
    let (gap, jump) = worst_joint(&half);
    eprintln!("BV50: joints: gap {gap:.1e} mm, tangent jump {jump:.1e} rad");
    assert!(gap < 1e-9 && jump < 1e-6, "gap {gap} mm, jump {jump} rad");
    assert!(heading_gap(half[0].start_heading(), 0.0) < 1e-12);
    // The upright head is its own mirror image: the resampling runs over a symmetric
    // polyline, so only rounding differs (1e-9 m).
    let p = bv50(RailInclination::Upright, DEFAULT_SPACING_M).unwrap();
    let m = p.mirrored();
    let worst = p
        .points()
        .iter()
        .zip(m.points())
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    eprintln!("BV50: mirror differs by {worst:.1e} m");
    assert!(worst < 1e-9, "mirror differs by {worst} m");
}

#[test]
fn bv50_inclined_1_in_40_rotated_back_is_the_upright_head() {
    // The inclined head is the upright one turned by atan(1/40) towards the track centre and
    // shifted so that its highest point — the crown point whose normal has turned vertical,
    // (300·sin θ, 300·cos θ − 300) mm on the upright head — is the origin. Turning it back and
    // undoing the shift gives the upright head point by point: both are resampled from the same
    // polyline (rotation keeps the arc lengths), so to rounding, 1e-9 m.
    let theta = (1.0f64 / 40.0).atan();
    let upright = bv50(RailInclination::Upright, DEFAULT_SPACING_M).unwrap();
    let inclined = bv50(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    assert_eq!(upright.len(), inclined.len());
    let r = BV50_HEAD.r_crown * MM;
    let top = Vector2::new(r * theta.sin(), r * theta.cos() - r);
    let back = inclined.rotated(-theta, Vector2::zeros());
    let worst = back
        .points()
        .iter()
        .zip(upright.points())
        .map(|(b, u)| (b + top - u).norm())
        .fold(0.0, f64::max);
    eprintln!("BV50: rotated back differs by {worst:.1e} m");
    assert!(worst < 1e-9, "rotated back differs by {worst} m");
    // The origin is the highest point: the 0.2 mm sampling misses the exact top by at most
    // 0.1 mm, a sag of 0.1²/(2·300) mm ≈ 1.7e-5 mm.
    let highest = inclined.points()[inclined.extreme_point_index()];
    assert!(
        highest.y <= 1e-12 && highest.y > -2e-5 * MM,
        "top {highest:?}"
    );
    assert!(highest.x.abs() < 0.2 * MM, "top at y = {} m", highest.x);
}

#[test]
fn bv50_and_60e1_heads_differ_where_the_drawings_do() {
    // Same crown (R300), narrower head (70 against 72 mm) and shallower side (the 50E3
    // underhead line crosses the axis 48 mm below the crown, 60E1's 51 mm).
    let uic: HeadGeometry = railwear::profile::standard::uic60::UIC60_HEAD;
    assert_eq!(uic.r_crown, BV50_HEAD.r_crown);
    let w_uic = 2.0 * uic.corner_flank_joint_mm().0;
    let w_bv = 2.0 * BV50_HEAD.corner_flank_joint_mm().0;
    assert!((w_uic - 72.0).abs() < 1e-3 && (w_bv - 70.0).abs() < 1e-3);
    let (y, z) = BV50_HEAD.flank_underhead_corner_mm();
    eprintln!(
        "BV50: flank meets the underhead line at |y| {y:.3} mm, {:.3} mm down",
        -z
    );
    assert!(z > uic.flank_underhead_corner_mm().1);
}

// ---- data files and CLI --------------------------------------------------------------------

/// Largest distance (m) between corresponding points of two profiles of the same length.
fn worst_point_gap(a: &Profile, b: &Profile) -> f64 {
    assert_eq!(a.len(), b.len(), "point counts");
    a.points()
        .iter()
        .zip(b.points())
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

#[test]
fn bundled_files_are_the_generated_profiles() {
    // The files are written with 6 decimals in mm: rounding ≤ 5e-7 mm per coordinate, so
    // 1e-6 mm between points (as m: 1e-9).
    let wheel = read_profile(&repo("fleets/wheels/a32.csv"), ReadOptions::default()).unwrap();
    let gap = worst_point_gap(&wheel.profile, &a32(DEFAULT_SPACING_M).unwrap());
    assert!(gap < 1e-9, "a32.csv differs by {gap} m");
    let rail = read_profile(
        &repo("networks/rails/bv50_1in40.csv"),
        ReadOptions::default(),
    )
    .unwrap();
    let gap = worst_point_gap(
        &rail.profile,
        &bv50(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap(),
    );
    assert!(gap < 1e-9, "bv50_1in40.csv differs by {gap} m");
}

#[test]
fn the_cli_generates_both_profiles() {
    let dir = std::env::temp_dir().join(format!("railwear-seed-profiles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (args, file) in [
        (vec!["a32"], "a32.csv"),
        (vec!["50e3", "--inclination", "1/40"], "bv50.csv"),
    ] {
        let out = dir.join(file);
        let mut full = vec!["profile", "generate"];
        full.extend(args);
        full.extend(["-o", out.to_str().unwrap()]);
        let run = Command::new(env!("CARGO_BIN_EXE_railwear"))
            .args(&full)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains("y_mm,z_mm"), "{file}: {text:.200}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
