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

mod common;

use std::path::{Path, PathBuf};

use railwear::contact::Side;
use railwear::network::FrictionClass;
use railwear::operation::LeadingEnd;
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::planner::settings::LoadState;
use railwear::profile::{Profile, ProfileKind};
use railwear::scenario::Scenario;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::VehicleModel;
use railwear::wear::WearLoad;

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
