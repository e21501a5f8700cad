//! The seizure share of a patch's worn volume (issue 15's per-step diagnostic) against the
//! Hertz closed form. For an elliptic Hertz pressure p = p0 √(1 − r²) (r the normalised
//! radius), the load inside the region p ≥ p_t is the fraction 1 − (p_t/p0)³ of the total
//! (the load within r = ρ is N [1 − (1 − ρ²)^{3/2}], and p ≥ p_t for 1 − ρ² ≥ (p_t/p0)²).
//! In full sliding every element slides at nearly the rigid slip velocity, and with the map's
//! seizure coefficient set equal to the mild one (k4 = k1) Archard's worn volume is
//! proportional to the load, so the seizure region's share of it is that load fraction.

use railwear::contact::{fastsim, Creepage, LocalSolution, Material, PatchProblem};
use railwear::simulate::wear_fastsim_options;
use railwear::wear::law::{ArchardParams, WearLaw};
use railwear::wear::patch::seizure_volume;

/// Archard with k4 = k1 and the default seizure pressure 0.8 × 2.8 GPa.
fn flat_map() -> (WearLaw, f64) {
    let p = ArchardParams {
        k4: ArchardParams::default().k1,
        ..ArchardParams::default()
    };
    let threshold = p.seizure_pressure_fraction * p.hardness_pa;
    (WearLaw::Archard(p), threshold)
}

/// Seizure share of a 5 mm × 4 mm patch whose Hertz peak pressure is `p0` (Pa), sliding
/// at ξ = 0.5 and 0.2 m/s (slip 0.1 m/s, the map's mild region).
fn share_at(p0: f64) -> f64 {
    let (law, _) = flat_map();
    let (a, b) = (5e-3, 4e-3);
    let problem = PatchProblem {
        a,
        b,
        normal_force: p0 * std::f64::consts::PI * a * b / 1.5,
        creepage: Creepage {
            longitudinal: 0.5,
            lateral: 0.0,
            spin: 0.0,
        },
        friction: 0.3,
        material: Material::default(),
        rolling_speed: 0.2,
    };
    let mut local = LocalSolution::new();
    fastsim(&problem, &wear_fastsim_options(), &mut local).unwrap();
    let (total, seizure) = seizure_volume(&law, &local, problem.rolling_speed);
    assert!(total > 0.0);
    seizure / total
}

/// Tolerance 0.03: FASTSIM's grid samples the pressure at element centres, and the threshold
/// ellipse cuts through elements of 1/20 of the patch width, which moves the counted load
/// fraction by a few per cent.
#[test]
fn the_seizure_share_is_the_hertz_load_fraction_above_the_threshold() {
    let (_, threshold) = flat_map();
    for ratio in [1.25_f64, 1.5, 2.0] {
        let expected = 1.0 - ratio.powi(-3);
        let got = share_at(ratio * threshold);
        eprintln!("p0 = {ratio} × threshold: share {got:.4}, Hertz {expected:.4}");
        assert!(
            (got - expected).abs() < 0.03,
            "p0 = {ratio} × threshold: share {got:.4}, Hertz {expected:.4}"
        );
    }
}

#[test]
fn a_patch_below_the_seizure_pressure_has_no_seizure_wear() {
    let (_, threshold) = flat_map();
    assert_eq!(share_at(0.9 * threshold), 0.0);
}

#[test]
fn laws_without_a_seizure_region_report_none() {
    let mut local = LocalSolution::new();
    let problem = PatchProblem {
        a: 5e-3,
        b: 4e-3,
        normal_force: 5e4,
        creepage: Creepage {
            longitudinal: 0.01,
            lateral: 0.0,
            spin: 0.0,
        },
        friction: 0.3,
        material: Material::default(),
        rolling_speed: 10.0,
    };
    fastsim(&problem, &wear_fastsim_options(), &mut local).unwrap();
    let law = WearLaw::Tgamma(Default::default());
    assert_eq!(seizure_volume(&law, &local, 10.0), (0.0, 0.0));
}
