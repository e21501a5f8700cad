//! Friction per rail in the planner: a rail's friction class picks which value of the
//! sample's friction state applies (`[planner.friction] values` on dry rails,
//! `lubricated_values` on lubricated ones).
//!
//! * Physics: on the R 300 m curve (coach at 60 km/h, new S1002 on UIC60 1:40), lubricating
//!   the outer rail (μ 0.15 instead of 0.35) lowers its wear: the flange contact's
//!   friction-limited creep forces fall with μ (seed 001 §4.3 runs its curves with a
//!   lubricated collective for this reason). The inner rail, still dry, changes less than the
//!   outer one.
//! * Settings: three states without `lubricated_values` take seed 001's lubricated
//!   collective; a list of the wrong length is rejected by name.

use crate::common;

use std::path::{Path, PathBuf};

use railwear::contact::Side;
use railwear::network::FrictionClass;
use railwear::operation::LeadingEnd;
use railwear::operation::SampleSettings;
use railwear::planner::cells::{wheel_cells, REFERENCE_SAMPLE};
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::profile::{Profile, ProfileKind};
use railwear::scenario::planner_settings::LoadState;
use railwear::scenario::Scenario;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::VehicleModel;
use railwear::wear::law::ArchardParams;
use railwear::wear::{Lubrication, WearLaw, WearLoad};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn read(rel: &str, kind: ProfileKind) -> Profile {
    common::read_repo_profile(rel, kind)
}

fn total(load: &WearLoad) -> f64 {
    load.depth.iter().sum()
}

#[test]
fn a_lubricated_outer_rail_wears_less() {
    let scenario = Scenario::load(&root("tests/data/planner_exact/scenario.toml")).unwrap();
    let empty = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
    let model = model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap();
    let wheel = read("fleets/wheels/s1002.csv", ProfileKind::Wheel);
    let rail = read("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
    let wheels = vec![wheel; 2 * model.wheelsets.len()];
    let rails = Rails {
        profiles: [rail.clone(), rail],
        gauge_m: 1.435,
        inclination: Rails::standard().inclination,
    };
    // A left curve: the right rail is the outer one.
    let case = |friction| CurveCase {
        radius_m: 300.0,
        cant_m: 0.06,
        speed_mps: 60.0 / 3.6,
        leading: LeadingEnd::One,
        friction,
        lubrication: Default::default(),
        track_section: None,
        payload_state: 0,
    };
    let mut core = QuasiStaticCore::new(&model, scenario.planner.wear_law);
    let dry = core
        .loads(&wheels, &rails, &case([0.35, 0.35]), true, None)
        .unwrap();
    let lubricated = core
        .loads(&wheels, &rails, &case([0.35, 0.15]), true, None)
        .unwrap();
    let (outer, inner) = (Side::Right.index(), Side::Left.index());
    let outer_ratio = total(&lubricated.rails[outer]) / total(&dry.rails[outer]);
    let inner_ratio = total(&lubricated.rails[inner]) / total(&dry.rails[inner]);
    eprintln!(
        "outer rail wear ×{outer_ratio:.3}, inner ×{inner_ratio:.3} with the outer rail lubricated"
    );
    assert!(outer_ratio < 0.9, "outer rail wear ratio {outer_ratio}");
    assert!(
        (inner_ratio - 1.0).abs() < (outer_ratio - 1.0).abs(),
        "inner {inner_ratio} against outer {outer_ratio}"
    );
}

#[test]
fn friction_classes_pick_their_values_of_a_state() {
    let scenario = Scenario::load(&root("tests/data/planner/scenario.toml")).unwrap();
    let p = &scenario.planner;
    // Two dry states, no lubricated values: seed 001's middle lubricated value.
    assert_eq!(p.lubricated_friction, vec![0.15, 0.15]);
    let state = LoadState {
        friction: 1,
        realisation: None,
    };
    assert_eq!(
        p.friction_on([FrictionClass::Lubricated, FrictionClass::Dry], state),
        [0.15, p.friction[1].0]
    );
}

#[test]
fn lubricated_values_of_the_wrong_length_are_rejected_by_name() {
    let (_, err) = common::rejected_scenario_variant(
        "tests/data/planner/scenario.toml",
        &[(
            "weights = [0.5, 0.5]",
            "weights = [0.5, 0.5]\nlubricated_values = [0.1]",
        )],
        "lubricated-bad",
    );
    assert!(
        err.contains("bad.toml") && err.contains("planner.friction.lubricated_values"),
        "{err}"
    );
}

/// The reproduction ring with `lubrication` on every rail (its friction class stays "dry").
fn ring_with_lubrication(name: &str, lubrication: &str) -> Scenario {
    let dir = common::temp_dir(name);
    let source = root("tests/data/planner_exact");
    let repo = format!("{}/", root("").display());
    for file in ["scenario.toml", "fleet.toml", "network.toml"] {
        let text = std::fs::read_to_string(source.join(file))
            .unwrap()
            .replace("../../../", &repo)
            .replace(
                "lubrication = \"none\"",
                &format!("lubrication = \"{lubrication}\""),
            );
        std::fs::write(dir.join(file), text).unwrap();
    }
    Scenario::load(&dir.join("scenario.toml")).unwrap()
}

#[test]
fn natural_lubrication_in_the_network_divides_the_archard_wear_by_5_5() {
    // Seed 001 §4.5: the KTH wear map is dry laboratory data; on naturally lubricated rails
    // its coefficients are divided by 5.5 (Jendel). The network's `lubrication = "natural"`
    // must reach the wear law through the load cells. Natural lubrication keeps the rail's
    // friction class ("dry" here), so the dynamics are the same and Archard's wear, linear
    // in k, falls by exactly 5.5 at every node of both rails and every wheel: the
    // tolerance 1e-12 of the largest depth is rounding.
    let scenario = ring_with_lubrication("lubrication-natural", "natural");
    let reference = scenario
        .sample_operation(SampleSettings {
            seed: scenario.run.seed,
            sample: REFERENCE_SAMPLE,
            horizon_days: scenario.run.horizon_days,
        })
        .unwrap();
    let histories: Vec<_> = reference.histories.iter().collect();
    let cells = wheel_cells(&scenario.network, &histories, false, None).unwrap();
    assert!(cells
        .iter()
        .all(|c| c.lubrication == [Lubrication::Natural; 2]
            && c.friction_classes == [FrictionClass::Dry; 2]));
    let curve = cells
        .iter()
        .find(|c| c.radius_m.is_finite())
        .expect("the ring has curved cells");
    let empty = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
    let model = model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap();
    let wheels =
        vec![read("fleets/wheels/s1002.csv", ProfileKind::Wheel); 2 * model.wheelsets.len()];
    let rail = read("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
    let rails = Rails {
        profiles: [rail.clone(), rail],
        gauge_m: curve.gauge_m,
        inclination: Rails::standard().inclination,
    };
    let case = |lubrication| CurveCase {
        radius_m: curve.radius_m,
        cant_m: curve.cant_m,
        speed_mps: curve.speed_mps,
        leading: curve.leading,
        friction: [0.35; 2],
        lubrication,
        track_section: None,
        payload_state: 0,
    };
    let mut core = QuasiStaticCore::new(&model, WearLaw::Archard(ArchardParams::default()));
    let dry = core
        .loads(&wheels, &rails, &case([Lubrication::Dry; 2]), true, None)
        .unwrap();
    let natural = core
        .loads(&wheels, &rails, &case(curve.lubrication), true, None)
        .unwrap();
    let pairs = dry
        .rails
        .iter()
        .zip(&natural.rails)
        .chain(dry.wheels.iter().zip(&natural.wheels));
    for (d, n) in pairs {
        let scale = d.depth.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        assert!(scale > 0.0, "a loaded profile wears");
        for (a, b) in d.depth.iter().zip(&n.depth) {
            assert!(
                (a / 5.5 - b).abs() <= 1e-12 * scale,
                "{a} / 5.5 against {b}"
            );
        }
    }
}

#[test]
fn an_unlubricated_rail_keeps_the_laws_own_lubrication() {
    // `WearLaw::on_rail(Dry)` leaves a law given with its own lubrication as it is; a
    // lubricated rail sets it; the energy laws have no factor (seeds 000, 002–004).
    let own = WearLaw::Archard(ArchardParams {
        lubrication: Lubrication::NaturalEnblom,
        ..ArchardParams::default()
    });
    assert_eq!(own.on_rail(Lubrication::Dry), own);
    let WearLaw::Archard(p) = own.on_rail(Lubrication::Deliberate) else {
        panic!("still Archard");
    };
    assert_eq!(p.lubrication.reduction(), 11.0);
    let tgamma = WearLaw::default_named("tgamma").unwrap();
    assert_eq!(tgamma.on_rail(Lubrication::Deliberate), tgamma);
}
