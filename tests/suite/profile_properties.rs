//! Property tests of removal + smoothing + re-parameterisation on the S1002 wheel and the
//! 60E1 rail, with random smooth wear distributions (sums of Gaussian bumps).

use crate::common;

use proptest::prelude::*;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::profile::wear_ops::{
    depth_area, remove_along_normals, remove_and_reparameterise, reparameterise, smooth_depth,
    worn_area,
};
use railwear::profile::{Profile, MM};

fn bumps(profile: &Profile, spec: &[(f64, f64, f64)]) -> Vec<f64> {
    common::gaussian_bumps(profile, spec)
}

fn bump_spec() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    // Centres anywhere, widths 2–10 mm, amplitudes up to 0.3 mm: a wear step of the size the
    // seeds use (D_step 0.1 mm) with margin.
    prop::collection::vec((0.05f64..0.95, 2.0f64..10.0, 0.0f64..0.3), 1..4)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn smoothing_conserves_area_and_keeps_depth_non_negative(spec in bump_spec(), window_mm in 0.0f64..6.0) {
        let wheel = s1002(DEFAULT_SPACING_M).unwrap();
        let depth = bumps(&wheel, &spec);
        let mut smoothed = Vec::new();
        smooth_depth(wheel.arc_length(), &depth, window_mm * MM, &mut smoothed).unwrap();
        let (a0, a1) = (depth_area(&wheel, &depth), depth_area(&wheel, &smoothed));
        prop_assert!((a1 - a0).abs() <= 1e-9 * a0.abs() + 1e-18);
        prop_assert!(smoothed.iter().all(|&d| d >= 0.0));
    }

    #[test]
    fn removal_takes_off_the_area_it_was_given(spec in bump_spec(), rail in any::<bool>()) {
        // The area between reference and worn profile, measured along the reference normals,
        // equals the integral of the removed depth up to second-order terms. The curvature
        // term is the offset curve's: an offset by d of an arc of curvature κ sweeps
        // ∫ (d − κ d²/2) ds, so |κ| d²/2 integrated along the profile is allowed on top of
        // 2 % (the depth-gradient terms of these bumps) + 1e-3 mm². (Found by proptest: a
        // 0.24 mm bump 2 mm wide on the rail's field-side corner removes 2.3 % less than
        // given, −0.02846 mm², and the signed term ∫ κ d²/2 ds is 0.02835 mm².)
        let profile = if rail { uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap() } else { s1002(DEFAULT_SPACING_M).unwrap() };
        let depth = bumps(&profile, &spec);
        let worn = remove_along_normals(&profile, &depth).unwrap();
        let given = depth_area(&profile, &depth);
        let measured = worn_area(&profile, &worn);
        let s = profile.arc_length();
        let curvature_term: f64 = (1..s.len())
            .map(|i| {
                let (d, k) = (0.5 * (depth[i] + depth[i - 1]), profile.curvature_at(0.5 * (s[i] + s[i - 1])));
                0.5 * k.abs() * d * d * (s[i] - s[i - 1])
            })
            .sum();
        prop_assert!(
            (measured - given).abs() <= 0.02 * given + curvature_term + 1e-3 * MM * MM,
            "{} vs {} (curvature term {})", measured, given, curvature_term
        );
        // The worn profile is still a valid, non-self-intersecting curve.
        prop_assert!(Profile::new(profile.kind(), worn.points().to_vec()).is_ok());
    }

    #[test]
    fn reparameterisation_keeps_the_curve(spec in bump_spec(), count in 300usize..1500) {
        // Uniform resampling through the spline: points stay on the curve (≤ 1 µm from the
        // worn polyline, far below measurement resolution) and the spacing is uniform.
        let wheel = s1002(DEFAULT_SPACING_M).unwrap();
        let worn = remove_along_normals(&wheel, &bumps(&wheel, &spec)).unwrap();
        let resampled = reparameterise(&worn, count).unwrap();
        prop_assert_eq!(resampled.len(), count);
        let s = resampled.arc_length();
        let step = s[s.len() - 1] / (count - 1) as f64;
        for w in s.windows(2) {
            prop_assert!(((w[1] - w[0]) - step).abs() < 1e-3 * step);
        }
        for p in resampled.points().iter().step_by(7) {
            let d = worn.points().windows(2).map(|w| {
                let e = w[1] - w[0];
                let t = ((p - w[0]).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
                (p - (w[0] + e * t)).norm()
            }).fold(f64::INFINITY, f64::min);
            prop_assert!(d < 1e-3 * MM, "{} mm off", d / MM);
        }
        // Chords of a curve of curvature κ at spacing h are shorter than its arcs by h²κ²/24
        // relative: with h ≤ 0.5 mm and the R12 flange tip (κ = 1/12 mm⁻¹), ≤ 7.3e-5.
        let rel = ((resampled.total_length() - worn.total_length()) / worn.total_length()).abs();
        prop_assert!(rel < 7.3e-5, "length changed by {}", rel);
    }

    #[test]
    fn the_fused_update_matches_removal_then_reparameterisation(spec in bump_spec(), count in 400usize..1200) {
        // Two routes to the same curve: a spline through the offset points, and the offset of
        // the original spline. The curves differ by the spline's O(h⁴) interpolation error of
        // the offset; the points may slide along the
        // curve by a similar amount (the arc-length maps differ), which is not a difference
        // in shape — so measure each fused point's distance to the two-step polyline.
        let wheel = s1002(DEFAULT_SPACING_M).unwrap();
        let depth = bumps(&wheel, &spec);
        let two_step = reparameterise(&remove_along_normals(&wheel, &depth).unwrap(), 8000).unwrap();
        let fused = remove_and_reparameterise(&wheel, &depth, count).unwrap();
        for p in fused.points() {
            let d = two_step.points().windows(2).map(|w| {
                let e = w[1] - w[0];
                let t = ((p - w[0]).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
                (p - (w[0] + e * t)).norm()
            }).fold(f64::INFINITY, f64::min);
            // Inside, the two agree to < 0.05 µm; near the ends the natural end condition (zero
            // curvature) of either spline misfits the R20.5 flange back by about h²κ/8 =
            // (0.2 mm)²/(8·20.5 mm) = 2.4e-4 mm, so allow 5e-4 mm (0.5 µm) overall. The
            // polyline's own chord sag (8000 points on R12) is 7e-6 mm.
            prop_assert!(d < 5e-4 * MM, "{} mm apart", d / MM);
        }
    }
}
