//! Tangential contact models against independent references: Kalker's linear theory in the
//! small-creepage limit, Coulomb saturation at μN, Carter's exact creep curve for a slender
//! patch, and Polach's published limits.

use railwear::contact::fastsim::{fastsim, FastsimOptions, TractionBound};
use railwear::contact::kalker::{kalker_coefficients, Creepage};
use railwear::contact::{
    fastrip, kalker_linear, polach, shen_hedrick_elkins, ContactError, FastripOptions,
    LocalSolution, Material, PatchProblem, PolachParams, SlipState,
};

fn problem(a: f64, b: f64, creepage: Creepage) -> PatchProblem {
    PatchProblem {
        a,
        b,
        normal_force: 10_000.0,
        creepage,
        friction: 0.3,
        material: Material::default(),
        rolling_speed: 1.0,
    }
}

fn fastsim_grid(nx: usize, ny: usize, bound: TractionBound) -> FastsimOptions {
    FastsimOptions { nx, ny, bound }
}

/// Kalker's linear forces computed here from the coefficients (REFERENCE §1.1):
/// F_x = −G ab C11 ξ, F_y = −G ab (C22 η + sqrt(ab) C23 φ).
fn kalker_reference(p: &PatchProblem) -> (f64, f64) {
    let c = kalker_coefficients(p.a / p.b, p.material.poisson).unwrap();
    let g_ab = p.material.shear_modulus_pa * p.a * p.b;
    (
        -g_ab * c.c11 * p.creepage.longitudinal,
        -g_ab * (c.c22 * p.creepage.lateral + (p.a * p.b).sqrt() * c.c23 * p.creepage.spin),
    )
}

/// Small creepages: FASTSIM's flexibilities are chosen (Kalker 1982) so that full adhesion
/// reproduces the linear theory. On our grid the x-march is exact for ξ, η and the midpoint sum
/// over the strips errs by dy²/(8b²) = 1/(2ny²) = 0.125 % at ny = 20; spin adds the midpoint
/// error of a quadratic along x (1/(2nx²)) and of (1 − y²/b²)^{3/2} across: 0.3 % / 1 %.
#[test]
fn fastsim_small_creepage_matches_kalker_linear() {
    let mut local = LocalSolution::new();
    for &(a, b) in &[(6e-3, 4e-3), (3e-3, 6e-3), (2e-3, 10e-3)] {
        for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
            // An odd strip count exercises the unpaired last strip of the interleaved march.
            let grid = fastsim_grid(
                20,
                if bound == TractionBound::Parabolic {
                    20
                } else {
                    21
                },
                bound,
            );
            for (creep, tol) in [
                (
                    Creepage {
                        longitudinal: 1e-7,
                        lateral: 0.0,
                        spin: 0.0,
                    },
                    3e-3,
                ),
                (
                    Creepage {
                        longitudinal: 0.0,
                        lateral: -1e-7,
                        spin: 0.0,
                    },
                    3e-3,
                ),
                (
                    Creepage {
                        longitudinal: 0.0,
                        lateral: 0.0,
                        spin: 1e-5,
                    },
                    1e-2,
                ),
            ] {
                let p = problem(a, b, creep);
                let f = fastsim(&p, &grid, &mut local).unwrap();
                let (fx, fy) = kalker_reference(&p);
                let scale = fx.abs().max(fy.abs());
                assert!(
                    (f.fx - fx).abs() <= tol * scale,
                    "a {a} b {b} {creep:?}: fx {} vs {fx}",
                    f.fx
                );
                assert!(
                    (f.fy - fy).abs() <= tol * scale,
                    "a {a} b {b} {creep:?}: fy {} vs {fy}",
                    f.fy
                );
                assert!(local
                    .elements
                    .iter()
                    .all(|e| e.state == SlipState::Adhesion));
                assert_eq!(f.slip_area_fraction, 0.0);
            }
        }
    }
}

/// Full sliding: every element at its bound, all in one direction, so |F| = μ·Σp dA = μN
/// (the grid pressure is normalised to N). 1e-9 relative: rounding only.
#[test]
fn every_model_saturates_at_mu_n() {
    let mut local = LocalSolution::new();
    let creep = Creepage {
        longitudinal: 0.5,
        lateral: 0.0,
        spin: 0.0,
    };
    let p = problem(5e-3, 7e-3, creep);
    let limit = p.friction * p.normal_force;
    for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
        let f = fastsim(&p, &fastsim_grid(20, 20, bound), &mut local).unwrap();
        assert!(
            (f.fx.hypot(f.fy) / limit - 1.0).abs() < 1e-9,
            "{bound:?}: {}",
            f.fx
        );
        assert!(f.fx < 0.0, "force opposes the creepage");
        assert_eq!(f.slip_area_fraction, 1.0);
        // In full sliding the frictional power equals −F·ξ: the elastic term of the slip
        // integrates to ½L[τ²] = 0 over a strip (τ = 0 at both edges). The cell-wise form leaves
        // ½L·Σ(Δτ)²/dx, first order in dx: 8e-5 here, so 1e-3.
        let ratio = f.friction_power_per_speed / (-f.fx * creep.longitudinal);
        assert!((ratio - 1.0).abs() < 1e-3, "{bound:?}: power ratio {ratio}");
    }
    let f = fastrip(&p, &FastripOptions::default(), &mut local).unwrap();
    assert!((f.fx.hypot(f.fy) / limit - 1.0).abs() < 1e-9);
    // SHE reaches μN exactly for u ≥ 3; Polach approaches it as 1 − 2/(πε): ε ≈ 4e4 here.
    let f = shen_hedrick_elkins(&p).unwrap();
    assert!((f.fx.hypot(f.fy) / limit - 1.0).abs() < 1e-12);
    let f = polach(&p, &PolachParams::default()).unwrap();
    assert!((f.fx.hypot(f.fy) / limit - 1.0).abs() < 1e-4);
    assert!(f.fx < 0.0);
}

/// Carter's exact 2-D solution (REFERENCE §3.5; CONTACT user guide "The 2D Carter/Fromm
/// problem") applied to every lateral strip of a slender ellipse (a/b → 0: Kalker's strip
/// theory, exact in that limit). Per strip the adhesion zone shrinks by d = |ξ| R/μ with
/// R = E* a/(2p0), the same for every strip since p0_j/a_j = p0/a; strip force
/// μ f_n,j (1 − ((a_j − d)₊/a_j)²) with f_n,j ∝ a_j². Integrated here by a 20 000-point
/// midpoint rule (error < 1e-6).
fn strip_carter(p: &PatchProblem) -> f64 {
    let e_star = p.material.combined_modulus();
    let d = p.creepage.longitudinal.abs() * e_star * p.a / (2.0 * p.friction * p.hertz_p0());
    let n = 20_000;
    let (mut force, mut load) = (0.0, 0.0);
    for k in 0..n {
        let t = -1.0 + (k as f64 + 0.5) * 2.0 / n as f64;
        let aj = p.a * (1.0 - t * t).sqrt();
        let stick = ((aj - d).max(0.0) / aj).powi(2);
        force += aj * aj * (1.0 - stick);
        load += aj * aj;
    }
    force / load
}

/// FASTSIM against Carter on a long narrow patch (a/b = 0.05, the rolling direction short):
/// the simplified theory is known to deviate from the exact theory by up to ~10 % (Kalker 1990;
/// seed 001 §2.2.2 quotes "at most 15 %" for the general 3-D case), so |ΔF| < 0.10 μN over the
/// whole creep curve. FaStrip is Carter's solution per strip for pure ξ, so it must agree to
/// the grid quadrature: 2 % of μN on 40 × 40.
#[test]
fn carter_creep_curve_for_a_slender_patch() {
    let mut local = LocalSolution::new();
    let (a, b) = (0.5e-3, 10e-3);
    let mut worst_fastsim: f64 = 0.0;
    let mut worst_fastrip: f64 = 0.0;
    for k in 1..=30 {
        // Creepages from 5 % to 150 % of the value where the strip theory saturates.
        let probe = problem(
            a,
            b,
            Creepage {
                longitudinal: 1.0,
                lateral: 0.0,
                spin: 0.0,
            },
        );
        let saturation =
            2.0 * probe.friction * probe.hertz_p0() / (probe.material.combined_modulus());
        let xi = saturation * 0.05 * k as f64;
        let p = problem(
            a,
            b,
            Creepage {
                longitudinal: xi,
                lateral: 0.0,
                spin: 0.0,
            },
        );
        let exact = strip_carter(&p);
        let limit = p.friction * p.normal_force;
        let f = fastsim(
            &p,
            &fastsim_grid(40, 40, TractionBound::Parabolic),
            &mut local,
        )
        .unwrap();
        worst_fastsim = worst_fastsim.max((-f.fx / limit - exact).abs());
        let f = fastrip(&p, &FastripOptions { nx: 40, ny: 40 }, &mut local).unwrap();
        worst_fastrip = worst_fastrip.max((-f.fx / limit - exact).abs());
    }
    println!("max deviation from strip-Carter: FASTSIM {worst_fastsim:.4}, FaStrip {worst_fastrip:.4} (×μN)");
    assert!(worst_fastsim < 0.10);
    assert!(worst_fastrip < 0.02);
}

/// Polach's published limits (Polach 1999 §2; REFERENCE §3.3/Part 2 §5.1):
/// * small creepage: F = (2Qμ/π)(k_A + k_S)ε + O(ε³) → Kalker's linear forces for
///   k_A = k_S = 1 (ε ∝ creepage, so at ξ = 1e-8 the cubic term is ~1e-12 relative);
/// * with the 2005 reduction factors the initial slope is reduced by (k_A + k_S)/2;
/// * small pure spin: F_yS → −G c³ C23 φ (Kalker) since K_M → −(2/3)ε_M;
/// * large creepage: F → μQ, the spin force → 0 (K_M → 0 as ε_M → ∞);
/// * velocity-dependent friction: F → A·μ0·Q at large slip velocity.
#[test]
fn polach_meets_its_published_limits() {
    let (a, b) = (4e-3, 6e-3);
    let basic = PolachParams::default();
    for creep in [
        Creepage {
            longitudinal: 1e-8,
            lateral: 0.0,
            spin: 0.0,
        },
        Creepage {
            longitudinal: 0.0,
            lateral: -1e-8,
            spin: 0.0,
        },
        Creepage {
            longitudinal: 0.0,
            lateral: 0.0,
            spin: 1e-6,
        },
    ] {
        let p = problem(a, b, creep);
        let f = polach(&p, &basic).unwrap();
        let (fx, fy) = kalker_reference(&p);
        let scale = fx.abs().max(fy.abs());
        assert!(
            (f.fx - fx).abs() < 1e-6 * scale,
            "{creep:?}: fx {} vs {fx}",
            f.fx
        );
        assert!(
            (f.fy - fy).abs() < 1e-6 * scale,
            "{creep:?}: fy {} vs {fy}",
            f.fy
        );
    }
    // Combined creepage: Polach's magnitude is G ab c_jj s with c_jj = |(C11 s_x, C22 s_y)|/s and
    // the force follows the creepage direction (his approximation of Kalker's anisotropy).
    let p = problem(
        a,
        b,
        Creepage {
            longitudinal: 6e-9,
            lateral: 8e-9,
            spin: 0.0,
        },
    );
    let f = polach(&p, &basic).unwrap();
    let c = kalker_coefficients(a / b, p.material.poisson).unwrap();
    let expected = p.material.shear_modulus_pa * a * b * (c.c11 * 6e-9).hypot(c.c22 * 8e-9);
    assert!((f.fx.hypot(f.fy) / expected - 1.0).abs() < 1e-6);
    assert!((f.fx / f.fy - 6.0 / 8.0).abs() < 1e-12 && f.fx < 0.0);

    let reduced = PolachParams {
        k_adhesion: 0.8,
        k_slip: 0.4,
        friction_decay: None,
    };
    let p = problem(
        a,
        b,
        Creepage {
            longitudinal: 1e-8,
            lateral: 0.0,
            spin: 0.0,
        },
    );
    let ratio = polach(&p, &reduced).unwrap().fx / polach(&p, &basic).unwrap().fx;
    assert!((ratio - 0.6).abs() < 1e-6, "slope ratio {ratio}");

    let big = problem(
        a,
        b,
        Creepage {
            longitudinal: 0.0,
            lateral: 0.0,
            spin: 50.0,
        },
    );
    let f = polach(&big, &basic).unwrap();
    assert!(
        f.fy.abs() < 0.01 * big.friction * big.normal_force,
        "spin force at full sliding {}",
        f.fy
    );

    let decay = PolachParams {
        friction_decay: Some(railwear::contact::polach::FrictionDecay {
            ratio_at_infinite_slip: 0.4,
            decay_s_per_m: 0.6,
        }),
        ..basic
    };
    let mut fast = problem(
        a,
        b,
        Creepage {
            longitudinal: 0.5,
            lateral: 0.0,
            spin: 0.0,
        },
    );
    fast.rolling_speed = 100.0; // slip velocity 50 m/s: e^{−30} ≈ 1e-13
    let f = polach(&fast, &decay).unwrap();
    assert!((f.fx.abs() / (0.4 * fast.friction * fast.normal_force) - 1.0).abs() < 1e-4);
}

/// SHE: the linear forces for small creepage (F/F_lin = 1 − u/3 + u²/27, u ≈ 6e-7 here, so
/// 1e-6), and the direction of the linear force kept at every level.
#[test]
fn she_keeps_the_linear_limit_and_direction() {
    let creep = Creepage {
        longitudinal: 1e-10,
        lateral: 2e-10,
        spin: 0.0,
    };
    let p = problem(5e-3, 5e-3, creep);
    let f = shen_hedrick_elkins(&p).unwrap();
    let lin = kalker_linear(&p).unwrap();
    assert!((f.fx / lin.fx - 1.0).abs() < 1e-6 && (f.fy / lin.fy - 1.0).abs() < 1e-6);
    let p = problem(
        5e-3,
        5e-3,
        Creepage {
            longitudinal: 1e-3,
            lateral: 2e-3,
            spin: 0.0,
        },
    );
    let f = shen_hedrick_elkins(&p).unwrap();
    let lin = kalker_linear(&p).unwrap();
    assert!((f.fx / f.fy - lin.fx / lin.fy).abs() < 1e-12);
    assert!(f.fx.hypot(f.fy) <= p.friction * p.normal_force * (1.0 + 1e-12));
}

/// FaStrip in the linear limit: pure ξ is Carter per strip with the 3-D C11, whose initial slope
/// is G ab C11 exactly for an elliptic patch; small spin gives F_y = −G c³ C23 φ (strip theory
/// with Kalker's C23; derivation in the fastrip module docs). The adhesion tractions are the
/// difference of two semi-ellipses, so a slip zone of relative size d/a ∝ creepage remains:
/// at these creepages (d/a ≈ 1e-4) the forces are linear to ~1e-3; grid quadrature ~0.3 %.
#[test]
fn fastrip_small_creepage_matches_kalker_linear() {
    let mut local = LocalSolution::new();
    for &(a, b) in &[(6e-3, 4e-3), (3e-3, 6e-3)] {
        for creep in [
            Creepage {
                longitudinal: 1e-7,
                lateral: 0.0,
                spin: 0.0,
            },
            Creepage {
                longitudinal: 0.0,
                lateral: 1e-7,
                spin: 0.0,
            },
            Creepage {
                longitudinal: 0.0,
                lateral: 0.0,
                spin: 1e-5,
            },
        ] {
            let p = problem(a, b, creep);
            let f = fastrip(&p, &FastripOptions { nx: 40, ny: 40 }, &mut local).unwrap();
            let (fx, fy) = kalker_reference(&p);
            let scale = fx.abs().max(fy.abs());
            assert!(
                (f.fx - fx).abs() < 1e-2 * scale,
                "a {a} b {b} {creep:?}: fx {} vs {fx}",
                f.fx
            );
            assert!(
                (f.fy - fy).abs() < 1e-2 * scale,
                "a {a} b {b} {creep:?}: fy {} vs {fy}",
                f.fy
            );
        }
    }
}

/// Mirror symmetry y → −y: η, φ change sign, so must F_y and M_z; F_x stays. Exact for the
/// symmetric grid (up to rounding).
#[test]
fn lateral_mirror_flips_fy_and_mz() {
    let mut local = LocalSolution::new();
    let c = Creepage {
        longitudinal: 1e-3,
        lateral: 2e-3,
        spin: 0.4,
    };
    let m = Creepage {
        longitudinal: c.longitudinal,
        lateral: -c.lateral,
        spin: -c.spin,
    };
    for solve in [0, 1] {
        let run = |creep: Creepage, local: &mut LocalSolution| {
            let p = problem(4e-3, 6e-3, creep);
            if solve == 0 {
                fastsim(&p, &FastsimOptions::default(), local).unwrap()
            } else {
                fastrip(&p, &FastripOptions::default(), local).unwrap()
            }
        };
        let f = run(c, &mut local);
        let g = run(m, &mut local);
        let tol = 1e-9 * f.fx.abs().max(f.fy.abs());
        assert!((f.fx - g.fx).abs() < tol && (f.fy + g.fy).abs() < tol);
        assert!((f.mz + g.mz).abs() < 1e-9 * f.mz.abs().max(1e-6));
    }
}

/// The local solution is consistent: Coulomb's law holds in every element (|τ| ≤ μp, = μp in
/// slip); slip velocity opposes the traction in slip (−τ·v ≥ 0); forces are the sums.
#[test]
fn local_solution_obeys_coulomb() {
    let mut local = LocalSolution::new();
    let p = problem(
        4e-3,
        6e-3,
        Creepage {
            longitudinal: 1e-4,
            lateral: -1.5e-4,
            spin: 0.08,
        },
    );
    for which in 0..2 {
        let f = if which == 0 {
            fastsim(&p, &FastsimOptions::default(), &mut local).unwrap()
        } else {
            fastrip(&p, &FastripOptions::default(), &mut local).unwrap()
        };
        assert!(f.slip_area_fraction > 0.0 && f.slip_area_fraction < 1.0);
        let mut slip_power = 0.0;
        for e in &local.elements {
            let limit = p.friction * e.pressure;
            // FASTSIM enforces Coulomb per element; FaStrip's cells are averages that may
            // straddle the slip boundary, and its adhesion tractions are unchecked (original
            // FaStrip), so only its slip power sign is checked.
            if which == 0 {
                assert!(e.traction.norm() <= limit * (1.0 + 1e-9));
            }
            if e.state == SlipState::Slip {
                if which == 0 {
                    assert!((e.traction.norm() - limit).abs() <= 1e-9 * limit.max(1.0));
                }
                slip_power += e.friction_power_density;
            } else {
                assert_eq!(e.slip_velocity.norm(), 0.0);
            }
            assert!(e.friction_power_density >= 0.0);
        }
        assert!(slip_power > 0.0);
        let fx = local.sum(|e| e.traction.x);
        assert!((fx - f.fx).abs() < 1e-9 * f.fx.abs());
        // The grid normal force is N by construction; FaStrip's exact cell integrals use an
        // asin primitive whose rounding near the strip ends is ~1e-11 relative: 1e-9.
        let ratio = local.normal_force() / p.normal_force;
        assert!(
            (ratio - 1.0).abs() < 1e-9,
            "model {which}: normal force ratio {ratio}"
        );
    }
}

/// Bad input is a clear error, never NaN.
#[test]
fn bad_input_is_rejected() {
    let mut local = LocalSolution::new();
    let good = problem(
        4e-3,
        6e-3,
        Creepage {
            longitudinal: 1e-3,
            lateral: 0.0,
            spin: 0.0,
        },
    );
    let mut p = good;
    p.friction = 0.0;
    assert!(matches!(
        fastsim(&p, &FastsimOptions::default(), &mut local),
        Err(ContactError::NonPositive { .. })
    ));
    assert!(polach(&p, &PolachParams::default()).is_err());
    p = good;
    p.normal_force = -5.0;
    assert!(shen_hedrick_elkins(&p).is_err());
    assert!(fastrip(&p, &FastripOptions::default(), &mut local).is_err());
    p = good;
    p.creepage.spin = f64::NAN;
    assert!(kalker_linear(&p).is_err());
    let empty = FastsimOptions {
        nx: 0,
        ny: 20,
        bound: TractionBound::Parabolic,
    };
    assert!(matches!(
        fastsim(&good, &empty, &mut local),
        Err(ContactError::EmptyGrid { nx: 0, ny: 20 })
    ));
    assert!(fastrip(&good, &FastripOptions { nx: 5, ny: 0 }, &mut local).is_err());
}
