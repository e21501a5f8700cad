//! Generated standard profiles against independent data: the Manchester contact benchmark
//! point files (CONTACT distribution, tests/data/profiles/README.md) and the EN 13715 nominal
//! dimensions of a new S1002.

use std::path::Path;

use nalgebra::Vector2;
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::measures::wheel_measures;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::profile::{Profile, MM};

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/profiles")
        .join(name)
}

/// Distance from `p` to the polyline of `curve` (m).
fn distance_to_polyline(p: Vector2<f64>, curve: &Profile) -> f64 {
    curve
        .points()
        .windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let t = ((p - w[0]).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (p - (w[0] + d * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Largest distance of the file's points from the generated curve, over the file points
/// less than `depth_mm` below the highest (rail) or above the lowest (wheel) point.
fn max_deviation_mm(file: &Profile, generated: &Profile, depth_mm: f64) -> (f64, usize) {
    let extreme = file.points()[file.extreme_point_index()].y;
    let mut worst = 0.0f64;
    let mut compared = 0;
    for p in file
        .points()
        .iter()
        .filter(|p| (p.y - extreme).abs() < depth_mm * MM)
    {
        worst = worst.max(distance_to_polyline(*p, generated));
        compared += 1;
    }
    (worst / MM, compared)
}

#[test]
fn generated_s1002_matches_the_manchester_benchmark_file() {
    // The benchmark file is a 400-point sampling of the same definition, written with 8
    // significant digits: only sampling and rounding differ, so 5 µm (observed 0.4 µm; the
    // issue asks for 0.05 mm).
    let read = read_profile(&data("MBench_S1002_v3.prw"), ReadOptions::default()).unwrap();
    let generated = s1002(DEFAULT_SPACING_M).unwrap();
    // Every point of the file (it spans 28 mm above the flange tip to 9.5 mm, the back face).
    let (dev, n) = max_deviation_mm(&read.profile, &generated, 40.0);
    eprintln!("S1002: {n} points, max deviation {dev:.4} mm");
    assert!(n > 390, "compared only {n} points");
    assert!(dev < 0.005, "max deviation {dev} mm");
}

#[test]
fn generated_uic60_at_1_in_40_matches_the_manchester_benchmark_file() {
    // The benchmark rail is "already canted" 1:40 with its origin at the highest point, the
    // convention the generator follows. The file runs the flank straight into the
    // flank/underhead corner without the drawing's R3 fillet, whose tangent point lies about
    // 34.6 mm below the top on the field side: compare the 33 mm above it. The largest
    // deviation, 0.04 mm, is systematic at both shoulders (|y| ≈ 19 mm, the R80 arcs): the
    // benchmark file's head differs there from the EN 13674-1 arcs by that much, so the issue's
    // 0.05 mm holds but with little margin.
    let read = read_profile(&data("MBench_UIC60_v3.prr"), ReadOptions::default()).unwrap();
    let generated = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let (dev, n) = max_deviation_mm(&read.profile, &generated, 33.0);
    eprintln!("UIC60 1:40: {n} points, max deviation {dev:.4} mm");
    assert!(n > 370, "compared only {n} points");
    assert!(dev < 0.05, "max deviation {dev} mm");
}

#[test]
fn new_s1002_has_the_nominal_en_13715_dimensions() {
    // Nominal S1002: Sh 28.0, Sd 32.5, qR 10.8 (REFERENCE.md §5.1 computes 10.79); the
    // issue asks for 0.05 mm.
    let m = wheel_measures(&s1002(DEFAULT_SPACING_M).unwrap()).unwrap();
    assert!(
        (m.flange_height / MM - 28.0).abs() < 0.05,
        "Sh {}",
        m.flange_height / MM
    );
    assert!(
        (m.flange_thickness / MM - 32.5).abs() < 0.05,
        "Sd {}",
        m.flange_thickness / MM
    );
    assert!((m.qr / MM - 10.8).abs() < 0.05, "qR {}", m.qr / MM);
}

#[test]
fn manchester_wheel_file_measures_as_a_new_s1002() {
    // The file is an independent sampling of S1002: the same measures within 0.05 mm.
    let read = read_profile(&data("MBench_S1002_v3.prw"), ReadOptions::default()).unwrap();
    let m = wheel_measures(&read.profile).unwrap();
    assert!(
        (m.flange_height / MM - 28.0).abs() < 0.05,
        "Sh {}",
        m.flange_height / MM
    );
    assert!(
        (m.flange_thickness / MM - 32.5).abs() < 0.05,
        "Sd {}",
        m.flange_thickness / MM
    );
    assert!((m.qr / MM - 10.8).abs() < 0.05, "qR {}", m.qr / MM);
}

#[test]
fn uic60_head_is_72_mm_wide_at_the_flank_start() {
    // EN 13674-1 catalogue head width 72 mm (REFERENCE.md §5.2) at the end of the R13 arc,
    // z = −14.300 mm; below it the flank widens 1 in 20 (as the Manchester file shows).
    // REFERENCE.md's computed end point (z = −15.598, normal (20, −1)) has the flank leaning
    // inwards, which neither the drawing path nor the benchmark file support.
    let upright = uic60(RailInclination::Upright, DEFAULT_SPACING_M).unwrap();
    let z = -14.300 * MM;
    let ys: Vec<f64> = upright
        .crossings_at_z(z)
        .iter()
        .map(|&s| upright.point_at(s).x)
        .collect();
    let width = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - ys.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!((width / MM - 72.0).abs() < 0.01, "width {}", width / MM);
}
