//! Hertz normal contact against closed forms and the classical m, n table.

use railwear::contact::{hertz_from_load, hertz_shape, Material, RelativeCurvature};

fn material() -> Material {
    Material::default()
}

/// Sphere of radius R on a plane: a = (3NR/(4E*))^{1/3}, δ = a²/R, p0 = 3N/(2πa²)
/// (Hertz 1882; Johnson, *Contact Mechanics*, eq. 4.22–4.23). The solver's only approximations
/// are the AGM (≈1e-15) and the eccentricity iteration (g = 1 exactly here), so 1e-10 relative.
#[test]
fn sphere_on_plane_matches_closed_form() {
    let m = material();
    let e_star = m.combined_modulus();
    for &(radius, load) in &[(0.01, 100.0), (0.46, 10_000.0), (0.3, 80_000.0)] {
        let c = RelativeCurvature {
            rolling: 1.0 / radius,
            lateral: 1.0 / radius,
        };
        let p = hertz_from_load(c, &m, load).unwrap();
        let a = (3.0 * load * radius / (4.0 * e_star)).cbrt();
        assert!((p.a / a - 1.0).abs() < 1e-10, "a {} vs {}", p.a, a);
        assert!((p.b / a - 1.0).abs() < 1e-10);
        assert!((p.approach / (a * a / radius) - 1.0).abs() < 1e-10);
        let p0 = 3.0 * load / (2.0 * std::f64::consts::PI * a * a);
        assert!((p.p0 / p0 - 1.0).abs() < 1e-10);
        // Stiffness of N ∝ δ^{3/2}: dN/dδ = 2 E* a (Johnson eq. 4.24 rearranged).
        assert!((p.stiffness / (2.0 * e_star * a) - 1.0).abs() < 1e-10);
    }
}

/// Classical Hertz coefficients (Timoshenko & Goodier; Boresi), REFERENCE §2.2 "commonly
/// printed table" (marked from memory there, and corroborated there by an independent
/// evaluation of the elliptic-integral formulas to ~3 digits except at θ = 0.5°, which is
/// therefore left out). With cos θ = |B − A|/(A + B):
/// a = m·[3N/(4E*(A+B))]^{1/3}, b = n·[…]^{1/3}. The printed values have 3–4 significant
/// digits and differ from the exact ones by up to 0.12 % (REFERENCE's own comparison), so the
/// tolerance is 0.3 %.
#[test]
fn semi_axes_match_the_m_n_table() {
    let m = material();
    let e_star = m.combined_modulus();
    let load = 10_000.0;
    let printed = [
        (1.0, 36.89, 0.1314),
        (10.0, 6.604, 0.3112),
        (30.0, 2.731, 0.493),
        (60.0, 1.486, 0.717),
        (90.0, 1.0, 1.0),
    ];
    for &(theta_deg, m_tab, n_tab) in &printed {
        let theta_deg: f64 = theta_deg;
        let cos = theta_deg.to_radians().cos();
        // Hertz constants A, B with A + B = 2 (1/m): A = 1 − cos θ, B = 1 + cos θ, so the
        // curvature sums are twice those.
        let (a_const, b_const) = (1.0 - cos, 1.0 + cos);
        let c = RelativeCurvature {
            rolling: 2.0 * a_const,
            lateral: 2.0 * b_const,
        };
        let p = hertz_from_load(c, &m, load).unwrap();
        let scale = (3.0 * load / (4.0 * e_star * (a_const + b_const))).cbrt();
        // The major axis lies along the smaller curvature (A, rolling direction).
        assert!(p.a >= p.b * (1.0 - 1e-12));
        assert!(
            (p.a / scale / m_tab - 1.0).abs() < 3e-3,
            "θ {theta_deg}: m {} vs {m_tab}",
            p.a / scale
        );
        assert!(
            (p.b / scale / n_tab - 1.0).abs() < 3e-3,
            "θ {theta_deg}: n {} vs {n_tab}",
            p.b / scale
        );
    }
}

/// Approach coefficient r in δ = r·[(3N/(4E*))²(A + B)]^{1/3} (REFERENCE §2.2, COMPUTED there
/// by an independent evaluation: r = 2K(e)/(π m)); at θ = 90° it is the sphere's δ = a²/R.
/// Four printed digits ⇒ 0.1 %.
#[test]
fn approach_matches_the_r_table() {
    let m = material();
    let e_star = m.combined_modulus();
    let load = 10_000.0;
    for &(theta_deg, r_tab) in &[
        (10.0_f64, 0.4280),
        (30.0, 0.7263),
        (60.0, 0.9376),
        (90.0, 1.0),
    ] {
        let cos = theta_deg.to_radians().cos();
        let (a_const, b_const) = (1.0 - cos, 1.0 + cos);
        let c = RelativeCurvature {
            rolling: 2.0 * a_const,
            lateral: 2.0 * b_const,
        };
        let p = hertz_from_load(c, &m, load).unwrap();
        let scale = ((3.0 * load / (4.0 * e_star)).powi(2) * (a_const + b_const)).cbrt();
        assert!(
            (p.approach / scale / r_tab - 1.0).abs() < 1e-3,
            "θ {theta_deg}: r {}",
            p.approach / scale
        );
    }
}

/// Swapping the two curvatures swaps the semi-axes and leaves p0 and δ unchanged.
#[test]
fn swapping_curvatures_swaps_axes() {
    let m = material();
    let c = RelativeCurvature {
        rolling: 2.17,
        lateral: 9.5,
    };
    let swapped = RelativeCurvature {
        rolling: c.lateral,
        lateral: c.rolling,
    };
    let p = hertz_from_load(c, &m, 5e4).unwrap();
    let q = hertz_from_load(swapped, &m, 5e4).unwrap();
    assert!((p.a - q.b).abs() < 1e-15 && (p.b - q.a).abs() < 1e-15);
    assert!((p.p0 - q.p0).abs() < 1e-6 && (p.approach - q.approach).abs() < 1e-18);
    assert!(hertz_shape(c, &m).unwrap().force_coefficient() > 0.0);
}
