//! Wear primitives against closed forms and invariants.

use nalgebra::Vector2;
use railwear::profile::measures::wheel_measures;
use railwear::profile::standard::{s1002, DEFAULT_SPACING_M};
use railwear::profile::wear_ops::{
    depth_area, remove_along_normals, smooth_depth, smooth_depth_gaussian, trapezoid_weights,
    worn_area,
};
use railwear::profile::{GeometryError, Profile, ProfileKind, MM};

fn flat_tread(width_mm: f64, n: usize) -> Profile {
    let pts = (0..n)
        .map(|i| Vector2::new((-0.5 + i as f64 / (n - 1) as f64) * width_mm * MM, 0.0))
        .collect();
    Profile::new(ProfileKind::Wheel, pts).unwrap()
}

#[test]
fn uniform_depth_on_a_flat_tread_lowers_it_by_d_and_removes_d_times_width() {
    // Closed form: a flat surface offset by d is the same line moved by d; worn area d·w.
    let tread = flat_tread(100.0, 501);
    let d = 0.5 * MM;
    let worn = remove_along_normals(&tread, &vec![d; tread.len()]).unwrap();
    for p in worn.points() {
        // Wheel material lies above the curve: removal moves the surface up (radius − d).
        assert!((p.y - d).abs() < 1e-15);
    }
    let area = worn_area(&tread, &worn);
    assert!(
        (area - d * 100.0 * MM).abs() < 1e-12 * area.abs().max(1e-12) + 1e-15,
        "area {area}"
    );
    assert!((depth_area(&tread, &vec![d; tread.len()]) - d * 0.1).abs() < 1e-15);
}

#[test]
fn smoothing_conserves_the_worn_area() {
    // Conservation is exact in exact arithmetic (each point's area is redistributed with
    // weights summing to one); 1e-9 relative leaves room for rounding only.
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let depth: Vec<f64> = wheel
        .arc_length()
        .iter()
        .map(|s| {
            1e-4 * ((s * 800.0).sin().abs() + if (0.05..0.051).contains(s) { 3.0 } else { 0.0 })
        })
        .collect();
    let mut smoothed = Vec::new();
    smooth_depth(wheel.arc_length(), &depth, 3.0 * MM, &mut smoothed).unwrap();
    let before = depth_area(&wheel, &depth);
    let after = depth_area(&wheel, &smoothed);
    assert!(
        ((after - before) / before).abs() < 1e-9,
        "{before} → {after}"
    );
    // Smoothing must actually smooth: the peak drops.
    let peak = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    assert!(peak(&smoothed) < 0.9 * peak(&depth));
}

#[test]
fn gaussian_smoothing_of_a_spike_is_the_normal_density_and_keeps_the_area() {
    // Closed form: a spike of area m at s0 on a uniform grid (spacing h = 0.02 mm ≪ σ = 1 mm,
    // far from the ends) becomes m·φ(s − s0; σ) sampled at the nodes. The discrete kernel's
    // normalisation Σ_k g(s_k − s0)·h equals σ√(2π) to far below 1e-9 for h/σ = 0.02 (the
    // trapezoid rule on a Gaussian is spectrally accurate), and the 4σ truncation removes
    // 6.3e-5 of the weight, which the renormalisation puts back: so the peak is
    // m/(σ√(2π)·(1 − 6.3e-5)). The nodes at exactly ±4σ may or may not be counted (rounding
    // of u = 4) and carry a full node weight where a trapezoid would carry half: ≤ h·e⁻⁸/
    // (σ√(2π)) = 2.7e-6 relative; 1e-5 covers it.
    let h = 0.02 * MM;
    let s: Vec<f64> = (0..2001).map(|i| i as f64 * h).collect();
    let mut depth = vec![0.0; s.len()];
    depth[1000] = 0.1 * MM;
    let mut out = Vec::new();
    let sigma = 1.0 * MM;
    smooth_depth_gaussian(&s, &depth, sigma, &mut out).unwrap();
    let area = 0.1 * MM * h;
    let kept = 1.0 - 6.334e-5; // P(|Z| ≤ 4)
    let expected_peak = area / (sigma * (2.0 * std::f64::consts::PI).sqrt() * kept);
    assert!(
        ((out[1000] - expected_peak) / expected_peak).abs() < 1e-5,
        "{} vs {expected_peak}",
        out[1000]
    );
    // One σ away the density has fallen by e^{−1/2}.
    assert!((out[1050] / out[1000] - (-0.5f64).exp()).abs() < 1e-9);
    let mut w = Vec::new();
    trapezoid_weights(&s, &mut w);
    let after: f64 = out.iter().zip(&w).map(|(d, w)| d * w).sum();
    assert!(((after - area) / area).abs() < 1e-12);
    assert!(out.iter().all(|&d| d >= 0.0));
}

#[test]
fn gaussian_smoothing_conserves_the_area_at_the_profile_ends() {
    // A spike on the first node of a non-uniform S1002 grid: the kernel is cut by the end
    // and renormalised, so no area leaves the profile (exact up to rounding).
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let mut depth = vec![0.0; wheel.len()];
    depth[0] = 0.2 * MM;
    depth[wheel.len() - 2] = 0.1 * MM;
    let mut out = Vec::new();
    smooth_depth_gaussian(wheel.arc_length(), &depth, 1.5 * MM, &mut out).unwrap();
    let (before, after) = (depth_area(&wheel, &depth), depth_area(&wheel, &out));
    assert!(
        ((after - before) / before).abs() < 1e-12,
        "{before} → {after}"
    );
    assert!(smooth_depth_gaussian(wheel.arc_length(), &depth, -1.0, &mut out).is_err());
}

#[test]
fn removing_half_a_millimetre_on_the_flank_thins_the_flange_as_the_offset_circle_says() {
    // The S1002 Sd point lies on section D, an R13 arc centred at (y, z) = (−26.210665,
    // −16.446) mm (REFERENCE.md §5.1). Removing a uniform d along the normal turns it into the
    // concentric arc of radius 13 + d, which meets z = −10 mm at
    // y = −26.210665 − √((13 + d)² − 6.446²): Sd falls from 32.500 to 31.927 mm for d = 0.5.
    // Tolerance 5 µm: discretisation of the 0.2 mm point spacing on an R13 arc is ≪ 1 µm.
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let before = wheel_measures(&wheel).unwrap();
    let d = 0.5;
    // The flank crossing of z = −10 mm (the back face crosses it too, near y = −70 mm).
    let s_sd = *wheel
        .crossings_at_z(-10.0 * MM)
        .iter()
        .find(|&&s| wheel.point_at(s).x > -55.0 * MM)
        .unwrap();
    let depth: Vec<f64> = wheel
        .arc_length()
        .iter()
        .map(|&s| {
            let off = (s - s_sd).abs() / MM;
            d * MM * (1.0 - ((off - 4.0) / 3.0).clamp(0.0, 1.0))
        })
        .collect();
    let after = wheel_measures(&remove_along_normals(&wheel, &depth).unwrap()).unwrap();
    let expected_y = -26.210665 - ((13.0f64 + d).powi(2) - 6.446f64.powi(2)).sqrt();
    let expected_sd = expected_y + 70.0;
    assert!(
        (after.flange_thickness / MM - expected_sd).abs() < 0.005,
        "Sd {} vs {expected_sd}",
        after.flange_thickness / MM
    );
    // About 1 mm per mm of wear, as the issue says (1.15 here: the flank is inclined).
    let ratio = (before.flange_thickness - after.flange_thickness) / (d * MM);
    assert!((1.0..1.2).contains(&ratio), "ΔSd/d = {ratio}");
    // The flange tip was not touched.
    assert!((after.flange_height - before.flange_height).abs() < 1e-9);
}

#[test]
fn negative_depth_and_folding_are_refused() {
    let wheel = s1002(DEFAULT_SPACING_M).unwrap();
    let mut depth = vec![0.0; wheel.len()];
    depth[100] = -1e-6;
    assert!(matches!(
        remove_along_normals(&wheel, &depth),
        Err(GeometryError::NegativeDepth { index: 100, .. })
    ));
    assert!(matches!(
        remove_along_normals(&wheel, &[0.0; 3]),
        Err(GeometryError::DepthLength { got: 3, .. })
    ));
}

#[test]
fn uniform_removal_from_a_circle_shrinks_it_by_the_depth() {
    // Invariant: a convex circular arc of radius R offset inwards by d is the concentric arc
    // of radius R − d; its worn area is ∫ d (1 − κ d / 2) ds = d·θ·(R − d/2) exactly.
    let r = 20.0 * MM;
    let theta = 2.0;
    let pts: Vec<Vector2<f64>> = (0..400)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 + theta / 2.0 - theta * k as f64 / 399.0;
            Vector2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let rail = Profile::new(ProfileKind::Rail, pts).unwrap();
    let d = 2.0 * MM;
    let worn = remove_along_normals(&rail, &vec![d; rail.len()]).unwrap();
    for p in worn.points() {
        // 10 nm: the spline tangent at the knots of a 400-point arc is exact to ~1e-7 rad.
        assert!((p.norm() - (r - d)).abs() < 1e-8, "radius {}", p.norm());
    }
    // Offsetting deeper than the radius turns the arc inside out: refused as a fold.
    assert!(matches!(
        remove_along_normals(&rail, &vec![1.2 * r; rail.len()]),
        Err(GeometryError::Fold { .. })
    ));
    let expected = d * theta * (r - d / 2.0);
    let area = worn_area(&rail, &worn);
    // The end points of the worn arc are offsets of the reference ends, so the whole band is
    // covered; discretisation error of the trapezoid rule on 400 points ≈ 1e-5 relative.
    assert!(
        ((area - expected) / expected).abs() < 1e-4,
        "{area} vs {expected}"
    );
}
