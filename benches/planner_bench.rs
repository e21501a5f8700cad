//! Planner benchmarks (issue 8).
//!
//! * The small planner test scenario (`tests/data/planner/scenario.toml`: two Manchester
//!   coaches, 6 days): a whole plan of one sample (dominated by building the reference
//!   trajectories, i.e. the cold wear-load cache), and three samples on one and on two
//!   threads (thread scaling of a cold run).
//! * The bundled default scenario (Florence T1, 17 Sirio trams) over its first 30 days: 2 and
//!   4 samples on two threads, and 4 samples on one thread. The whole year takes ≈ 3 minutes
//!   per run, too long for criterion's ten iterations; 30 days run the same cells, steps and
//!   trajectories, only fewer of them (≈ 8 000 km of the most-run tram).
//! * One load cell's evaluation (`planner_cell_loads`), contact tables already built (the
//!   cost of a step whose geometry is kept): the Manchester coach on the reproduction ring's
//!   R 300 m curve at 60 km/h and a Sirio tram on an R 50 m curve at 20 km/h, each by
//!   steady curving (cold Newton start) and by a time-domain run on its cell track (ideal
//!   track, and German low-disturbance irregularities).

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use railwear::operation::LeadingEnd;
use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::planner::time_domain::TimeDomainCore;
use railwear::planner::Shard;
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::ProfileKind;
use railwear::scenario::planner_settings::TimeDomainSettings;
use railwear::scenario::Scenario;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::VehicleModel;

fn options(samples: u32, threads: usize) -> PlanOptions {
    PlanOptions {
        samples,
        seed: 7,
        threads: Some(threads),
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    }
}

fn benches(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner/scenario.toml");
    let scenario = Scenario::load(&file).unwrap();
    let mut group = c.benchmark_group("planner");
    group.sample_size(10);
    group.bench_function("test_scenario_1_sample", |b| {
        b.iter(|| plan(&scenario, &options(1, 1)).unwrap())
    });
    for threads in [1, 2] {
        group.bench_function(format!("test_scenario_3_samples_{threads}_threads"), |b| {
            b.iter(|| plan(&scenario, &options(3, threads)).unwrap())
        });
    }
    group.finish();

    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("networks/default_scenario.toml");
    let mut default = Scenario::load(&file).unwrap();
    default.run.horizon_days = 30;
    default.planner.snapshot_days = vec![0.0, 15.0, 30.0];
    let mut group = c.benchmark_group("planner_default_30_days");
    group.sample_size(10);
    for (samples, threads) in [(2, 2), (4, 2), (4, 1)] {
        group.bench_function(format!("{samples}_samples_{threads}_threads"), |b| {
            b.iter(|| plan(&default, &options(samples, threads)).unwrap())
        });
    }
    group.finish();
}

/// One cell of `vehicle` (a bundled vehicle file and its fleet type in `fleet`) on a curve.
fn cell_benches(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // The ring's network (German low-disturbance irregularities) supplies the realisation.
    let ring =
        Scenario::load(&root.join("tests/data/planner_exact_dynamics/scenario.toml")).unwrap();
    let default = Scenario::load(&root.join("networks/default_scenario.toml")).unwrap();
    let read = |rel: &str, kind| {
        let options = ReadOptions {
            kind: Some(kind),
            ..Default::default()
        };
        read_profile(&root.join(rel), options).unwrap().profile
    };
    let rail = read("networks/rails/uic60_1in40.csv", ProfileKind::Rail);
    let rails = Rails {
        profiles: [rail.clone(), rail],
        gauge_m: 1.435,
        inclination: Rails::standard().inclination,
    };
    let cases = [
        (
            "coach_r300",
            "fleets/vehicles/manchester.toml",
            &ring,
            300.0,
            0.06,
            60.0,
        ),
        (
            "sirio_r50",
            "fleets/vehicles/sirio.toml",
            &default,
            50.0,
            0.0,
            20.0,
        ),
    ];
    let mut group = c.benchmark_group("planner_cell_loads");
    group.sample_size(10);
    for (name, vehicle, scenario, radius_m, cant_m, speed_kmh) in cases {
        let empty = VehicleModel::load(&root.join(vehicle)).unwrap();
        let model = model_at_mean_payload(&empty, &scenario.fleet.vehicle_types[0]).unwrap();
        let wheel = read("fleets/wheels/s1002.csv", ProfileKind::Wheel);
        let wheels = vec![wheel; 2 * model.wheelsets.len()];
        let case = |track_section| CurveCase {
            radius_m,
            cant_m,
            speed_mps: speed_kmh / 3.6,
            leading: LeadingEnd::One,
            friction: [0.35; 2],
            lubrication: Default::default(),
            track_section,
            payload_state: 0,
        };
        let law = ring.planner.wear_law;
        let mut steady = QuasiStaticCore::new(&model, law);
        group.bench_function(format!("{name}_steady_curving"), |b| {
            b.iter(|| {
                steady
                    .loads(&wheels, &rails, &case(None), true, None)
                    .unwrap()
            })
        });
        for (label, section) in [("ideal", None), ("irregular", Some(0))] {
            let mut core = TimeDomainCore::new(
                &model,
                law,
                TimeDomainSettings::default(),
                &ring.network,
                ring.run.seed,
                0,
            );
            group.bench_function(format!("{name}_time_domain_{label}"), |b| {
                b.iter(|| {
                    core.loads_on_geometry(&wheels, &wheels, &rails, &case(section))
                        .unwrap()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(planner, benches, cell_benches);
criterion_main!(planner);
