//! The planner's narrower contact tables (±12 mm instead of the dynamics' ±20 mm) give the
//! same quasi-static wear loads: their rows are the wider table's rows inside the range, so
//! the steady-curving residuals, hence the equilibria and the loads, agree. Tolerance 1e-6
//! of the largest depth: the node shifts differ in their last bits (the step is the span over
//! the node count), and Newton stops at a residual of 1e-8 of the weight, so the two
//! equilibria differ by that much (observed: 2e-11 for the coach, 2e-8 for the tram).

use std::path::Path;

use railwear::operation::LeadingEnd;
use railwear::planner::quasi_static::{CurveCase, QuasiStaticCore};
use railwear::profile::Profile;
use railwear::vehicle::setup::{Rails, TableCache};
use railwear::vehicle::VehicleModel;
use railwear::wear::WearLaw;

fn model(name: &str) -> VehicleModel {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("fleets/vehicles/{name}.toml"));
    VehicleModel::load(&file).unwrap()
}

/// The model's own wheels in fleet order (axle 1 side a, axle 1 side b, …).
fn wheels(model: &VehicleModel) -> Vec<Profile> {
    model
        .wheelsets
        .iter()
        .flat_map(|w| [w.profiles[0].clone(), w.profiles[1].clone()])
        .collect()
}

fn assert_same_loads(name: &str, case: CurveCase) {
    let model = model(name);
    let wheels = wheels(&model);
    let rails = Rails::standard();
    let mut narrow = QuasiStaticCore::new(&model, WearLaw::default_named("tgamma").unwrap());
    let mut wide = QuasiStaticCore::new(&model, WearLaw::default_named("tgamma").unwrap());
    wide.cache = TableCache::new();
    let a = narrow.loads(&wheels, &rails, &case, true, None).unwrap();
    let b = wide.loads(&wheels, &rails, &case, true, None).unwrap();
    for (la, lb) in a.wheels.iter().zip(&b.wheels) {
        let scale = lb.max_depth();
        assert!(scale > 0.0, "{name}: no wear to compare");
        for (x, y) in la.depth.iter().zip(&lb.depth) {
            assert!((x - y).abs() <= 1e-6 * scale, "{name}: {x} vs {y}");
        }
    }
}

#[test]
fn narrow_tables_give_the_same_coach_loads() {
    let case = CurveCase {
        radius_m: 400.0,
        cant_m: 0.08,
        speed_mps: 70.0 / 3.6,
        leading: LeadingEnd::One,
        friction: [0.3; 2],
        lubrication: Default::default(),
        track_section: None,
        payload_state: 0,
    };
    assert_same_loads("manchester", case);
}

#[test]
fn narrow_tables_give_the_same_tram_loads() {
    let case = CurveCase {
        radius_m: -45.0,
        cant_m: 0.0,
        speed_mps: 14.0 / 3.6,
        leading: LeadingEnd::Two,
        friction: [0.3; 2],
        lubrication: Default::default(),
        track_section: None,
        payload_state: 0,
    };
    assert_same_loads("sirio", case);
}
