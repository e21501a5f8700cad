//! Dynamics benchmarks (issue 6): simulated distance per CPU-second of the Manchester coach
//! on a curved track with irregularities (goal: 1 km at 100 km/h in ≤ 0.36 s, 100× real
//! time), one quasi-static curving solve (goal ≤ 1 ms), one single-section wear step — the
//! dynamics-driven wear loads of one wheel/rail state (goal ≤ 1 s).

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use railwear::contact::Side;
use railwear::simulate::{DynamicsWearProvider, FrictionState, LocalPatchModel};
use railwear::track::{
    irregularity_rng, IrregularityGenerator, IrregularityModel, IrregularitySpec, Section,
};
use railwear::vehicle::curving::{steady_curving, CurvingCase};
use railwear::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use railwear::vehicle::{run, DynamicsSettings, RunOptions, TrackTable, VehicleModel};
use railwear::wear::{WearLaw, WearLoadProvider};

fn root(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn benches(c: &mut Criterion) {
    let model = VehicleModel::load(&root("fleets/vehicles/manchester.toml")).unwrap();
    let rails = Rails::standard();
    let contacts =
        vehicle_contacts(&model, &rails, Default::default(), &mut TableCache::new()).unwrap();

    // 1 km of curve (R 1000 m, 80 mm cant, with its transitions) at 100 km/h with German
    // low-disturbance irregularities.
    let section = Section::load(&root("networks/sections/manchester_r1000.toml")).unwrap();
    let spec = IrregularitySpec::new(IrregularityModel::from_name("german-low").unwrap());
    let irregularities = IrregularityGenerator::new(&spec, section.length_m())
        .unwrap()
        .generate(&mut irregularity_rng(1, 0, 0));
    let track = TrackTable::new(&section, Some(irregularities)).unwrap();
    let settings = DynamicsSettings::new(100.0 / 3.6, 0.3);
    let (rear, front) = model.extent_m();
    let options = RunOptions {
        from_m: Some(-rear),
        to_m: Some(-rear + 1000.0),
        output_step_m: 1.0,
        record_contacts: false,
        ..Default::default()
    };
    assert!(track.length_m() - front >= -rear + 1000.0);
    let mut group = c.benchmark_group("dynamics");
    group.sample_size(10);
    group.bench_function("manchester_1km_100kmh_curve_irregular", |b| {
        b.iter(|| run(&model, &contacts, &track, &settings, &options).unwrap())
    });

    let case = CurvingCase {
        radius_m: 1200.0,
        cant_m: 0.150,
        speed_mps: 50.0,
    };
    group.sample_size(30);
    group.bench_function("manchester_steady_curving_r1200", |b| {
        b.iter(|| steady_curving(&model, &contacts, &case, &settings).unwrap())
    });

    // One wear step's loads: the Manchester coach on R 600 m at 120 km/h, one friction state,
    // T-gamma with FASTSIM; the contact tables are cached (a planner keeps them), the
    // dynamics runs in full.
    let section = Section::load(&root("networks/sections/manchester_r600.toml")).unwrap();
    let track = TrackTable::new(&section, None).unwrap();
    let mut provider = DynamicsWearProvider::new(
        &model,
        &track,
        DynamicsSettings::new(120.0 / 3.6, 0.3),
        rails.clone(),
        Side::Right,
        vec![FrictionState {
            friction: [0.3; 2],
            weight: 1.0,
        }],
        WearLaw::default_named("tgamma").unwrap(),
        LocalPatchModel::Fastsim(Default::default()),
    );
    provider.window_m = Some((100.0, 260.0));
    let wheel = model.wheelsets[0].profiles[0].clone();
    let rail = rails.profiles[1].clone();
    group.sample_size(10);
    group.bench_function("manchester_wear_step_loads_r600", |b| {
        b.iter(|| provider.loads(&wheel, &rail).unwrap())
    });
    group.finish();
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
