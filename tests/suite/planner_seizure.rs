//! The planner's seizure watch (issue 15 item 3): each steady-curving cell's loads carry the
//! share of the worn volume from the Archard map's seizure region (p ≥ 0.8 H) and the
//! count of patches whose peak Hertz pressure p0 = 1.5 N/(π a b) exceeds 1.5 × 0.8 H, and of
//! patches narrower (2b) than two node spacings of their rail.
//!
//! Checked against the steady-curving solution itself, solved here separately
//! (`vehicle::curving::steady_curving`): the patch count and the high-pressure count are
//! recounted from its patches' N, a, b; and Hertz's pressure is largest at the patch centre
//! (p ≤ p0 everywhere), so a load whose every patch has p0 below the seizure pressure has
//! no seizure volume at all, exactly, and one with a patch above it has some.
//!
//! Measured (Manchester coach, UIC60 1:40, μ 0.35): new S1002 peaks at p0 1.90 GPa on
//! R 300 m (no seizure) and 2.46 GPa on R 150 m (33 % of the volume from the seizure
//! region); the Sirio's own S1002 after 80 000 km on R 150 m has 42 patches, p0 up to
//! 7.0 GPa, 14 above 1.5 × 0.8 H, 2 narrower than two rail node spacings and 95 % of the
//! volume from the seizure region.

use crate::common;

use std::path::{Path, PathBuf};

use railwear::operation::LeadingEnd;
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::profile::ProfileKind;
use railwear::scenario::Scenario;
use railwear::simulate::HIGH_PRESSURE_FACTOR;
use railwear::vehicle::curving::{steady_curving, CurvingCase};
use railwear::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use railwear::vehicle::{DynamicsSettings, VehicleModel};
use railwear::wear::law::ArchardParams;
use railwear::wear::WearLaw;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn the_seizure_share_and_high_pressure_count_follow_the_patches_hertz_pressures() {
    let scenario = Scenario::load(&root("tests/data/planner_exact/scenario.toml")).unwrap();
    let empty = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
    let model = model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap();
    let rail = common::read_repo_profile("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
    let rails = Rails {
        profiles: [rail.clone(), rail],
        gauge_m: 1.435,
        inclination: Rails::standard().inclination,
    };
    let archard = ArchardParams::default();
    let seizure_pa = archard.seizure_pressure();
    let mut core = QuasiStaticCore::new(&model, WearLaw::Archard(archard));
    let (mut seen_seizure, mut seen_high) = (false, false);
    // New S1002, and the Sirio's S1002 after 80 000 km on Florence T1 (fleets/wheels), whose
    // worn flange root meets the gauge corner in a narrow, high-pressure patch.
    let cases = [
        ("s1002.csv", 300.0, 0.06, 60.0),
        ("s1002.csv", 150.0, 0.1, 50.0),
        ("s1002.csv", 3000.0, 0.0, 100.0),
        ("sirio_s1002_80000km.csv", 150.0, 0.1, 50.0),
    ];
    for (file, radius_m, cant_m, speed_kmh) in cases {
        let wheel = common::read_repo_profile(&format!("fleets/wheels/{file}"), ProfileKind::Wheel);
        let wheels = vec![wheel.clone(); 2 * model.wheelsets.len()];
        let mu = 0.35;
        let case = CurveCase {
            radius_m,
            cant_m,
            speed_mps: speed_kmh / 3.6,
            leading: LeadingEnd::One,
            friction: [mu, mu],
            lubrication: Default::default(),
            track_section: None,
            payload_state: 0,
        };
        let loads = core.loads(&wheels, &rails, &case, true, None).unwrap();
        // The same equilibrium, solved here from the vehicle with S1002 on every wheel.
        let vehicle = model.with_all_wheel_profiles(&wheel, "s1002");
        let settings = DynamicsSettings::new(case.speed_mps, mu);
        let contacts =
            vehicle_contacts(&vehicle, &rails, settings.material, &mut TableCache::new()).unwrap();
        let curve = CurvingCase {
            radius_m,
            cant_m,
            speed_mps: case.speed_mps,
        };
        let solution = steady_curving(&vehicle, &contacts, &curve, &settings).unwrap();
        // Patches narrower (2b) than two node spacings of the rail (both rails alike here).
        let spacing = rails.profiles[0].total_length() / (rails.profiles[0].len() - 1) as f64;
        let narrow = solution
            .wheelsets
            .iter()
            .flat_map(|w| &w.wheels)
            .flat_map(|w| &w.patches)
            .filter(|p| p.b_mm * 1e-3 < spacing)
            .count();
        let p0: Vec<f64> = solution
            .wheelsets
            .iter()
            .flat_map(|w| &w.wheels)
            .flat_map(|w| &w.patches)
            .map(|p| 1.5 * p.normal_force_n / (std::f64::consts::PI * p.a_mm * p.b_mm * 1e-6))
            .collect();
        let high = p0
            .iter()
            .filter(|&&p| p > HIGH_PRESSURE_FACTOR * seizure_pa)
            .count();
        let peak = p0.iter().cloned().fold(0.0, f64::max);
        let d = loads.pressure;
        eprintln!(
            "{file} R {radius_m} m: {} patches, peak p0 {:.2} GPa (0.8 H = {:.2} GPa), seizure share {:.3}, {} high, {} narrow",
            d.patches,
            peak / 1e9,
            seizure_pa / 1e9,
            d.seizure_share(),
            d.high_pressure_patches,
            d.narrow_patches
        );
        assert_eq!(d.patches, p0.len(), "R {radius_m} m");
        assert_eq!(d.high_pressure_patches, high, "R {radius_m} m");
        assert_eq!(d.narrow_patches, narrow, "R {radius_m} m");
        seen_high |= high > 0;
        assert!(d.volume > 0.0);
        if peak < seizure_pa {
            assert_eq!(
                d.seizure_volume, 0.0,
                "R {radius_m} m: no element reaches 0.8 H"
            );
        } else {
            assert!(d.seizure_volume > 0.0, "R {radius_m} m: peak {peak} Pa");
            seen_seizure = true;
        }
        assert!((0.0..=1.0).contains(&d.seizure_share()));
    }
    assert!(
        seen_seizure,
        "the tight curves' flange contact reaches the seizure region"
    );
    assert!(
        seen_high,
        "the worn wheel's flange-root patch lies above 1.5 × 0.8 H"
    );
}
