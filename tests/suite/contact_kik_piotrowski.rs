//! Kik–Piotrowski semi-Hertzian contact against its closed form for a sphere on a plane.

use railwear::contact::{kik_piotrowski, KikPiotrowskiOptions, Material, Separation};

/// Sphere of radius R on a plane, separation f = y²/(2R), R_x = R. The KP outline is then a
/// circle of radius a0 = sqrt(2εRδ) and the KP load integral has a closed form (derived here
/// from REFERENCE Part 2 §1.3): I2 = 2πa0³/3, I1 = π²a0²/2, so F = πE*δ·I2/I1 = (4/3)E*δa0,
/// i.e. F = (4/3)E*·sqrt(2εR)·δ^{3/2} and p0 = F·a0/I2 = 3F/(2πa0²). (Hertz has the same
/// with 2ε → 1: KP's patch is sqrt(2ε) = 1.049 times Hertz's here.) The code integrates I1
/// numerically with its log singularity on a 0.005 mm lateral grid (observed error ≈ 2e-4):
/// 0.1 % on δ, a0, p0.
#[test]
fn sphere_on_plane_matches_the_kp_closed_form() {
    let m = Material::default();
    let e_star = m.combined_modulus();
    let eps = 0.55;
    for &(radius, load) in &[(0.3_f64, 10_000.0_f64), (0.05, 2_000.0)] {
        let h = 5e-6;
        let y: Vec<f64> = (0..1201).map(|k| -3e-3 + h * k as f64).collect();
        let gap: Vec<f64> = y.iter().map(|y| y * y / (2.0 * radius)).collect();
        let rx = vec![radius; y.len()];
        let sep = Separation {
            y: &y,
            gap: &gap,
            radius_x: &rx,
        };
        let sol = kik_piotrowski(
            &sep,
            &m,
            load,
            &KikPiotrowskiOptions {
                penetration_scaling: eps,
            },
        )
        .unwrap();
        assert_eq!(sol.patches.len(), 1);
        let p = &sol.patches[0];
        let delta = (3.0 * load / (4.0 * e_star * (2.0 * eps * radius).sqrt())).powf(2.0 / 3.0);
        let a0 = (2.0 * eps * radius * delta).sqrt();
        let p0 = 3.0 * load / (2.0 * std::f64::consts::PI * a0 * a0);
        assert!(
            (sol.approach / delta - 1.0).abs() < 1e-3,
            "δ {} vs {delta}",
            sol.approach
        );
        assert!((p.a0 / a0 - 1.0).abs() < 1e-3, "a0 {} vs {a0}", p.a0);
        assert!((p.p0 / p0 - 1.0).abs() < 1e-3, "p0 {} vs {p0}", p.p0);
        assert!((sol.normal_force() / load - 1.0).abs() < 1e-9);
        // Circular outline: equivalent ellipse ≈ circle of radius a0 (grid: one spacing).
        assert!(
            (p.equivalent_a / a0 - 1.0).abs() < 1e-2 && (p.equivalent_b / a0 - 1.0).abs() < 1e-2
        );
        // Lateral pressure profile p(0, y) = p0·sqrt(1 − y²/a0²).
        for s in &p.strips {
            let expected = p0 * (1.0 - (s.y / a0).powi(2)).max(0.0).sqrt();
            assert!((s.pressure - expected).abs() < 1e-2 * p0);
        }
    }
}

/// Two separate interpenetration runs are two patches, each with its own maximum; the deeper
/// one carries more load, and the total is the prescribed load.
#[test]
fn two_runs_are_two_patches() {
    let m = Material::default();
    let h = 1e-5;
    let y: Vec<f64> = (0..2001).map(|k| -10e-3 + h * k as f64).collect();
    // Two parabolic dips 8 mm apart, the second 2 µm higher.
    let gap: Vec<f64> = y
        .iter()
        .map(|&y| {
            let first = (y + 4e-3).powi(2) / (2.0 * 0.1);
            let second = (y - 4e-3).powi(2) / (2.0 * 0.05) + 2e-6;
            first.min(second)
        })
        .collect();
    let rx = vec![0.4; y.len()];
    let sep = Separation {
        y: &y,
        gap: &gap,
        radius_x: &rx,
    };
    let sol = kik_piotrowski(&sep, &m, 20_000.0, &KikPiotrowskiOptions::default()).unwrap();
    assert_eq!(sol.patches.len(), 2);
    assert!(
        (sol.patches[0].origin_y + 4e-3).abs() < 2e-5
            && (sol.patches[1].origin_y - 4e-3).abs() < 2e-5
    );
    assert!(sol.patches[0].normal_force > sol.patches[1].normal_force);
    assert!((sol.normal_force() / 20_000.0 - 1.0).abs() < 1e-9);
}

#[test]
fn bad_input_is_rejected() {
    let m = Material::default();
    let y = [0.0, 1e-4, 2e-4, 3e-4];
    let gap = [1e-6, 0.0, 1e-6, 4e-6];
    let rx = [0.4; 4];
    let sep = Separation {
        y: &y,
        gap: &gap,
        radius_x: &rx,
    };
    assert!(kik_piotrowski(&sep, &m, 0.0, &KikPiotrowskiOptions::default()).is_err());
    let bad_rx = [0.4, -1.0, 0.4, 0.4];
    let sep = Separation {
        y: &y,
        gap: &gap,
        radius_x: &bad_rx,
    };
    assert!(kik_piotrowski(&sep, &m, 1e4, &KikPiotrowskiOptions::default()).is_err());
}
