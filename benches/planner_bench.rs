//! Planner benchmarks (issue 8).
//!
//! * The small planner test scenario (`tests/data/planner/scenario.toml`: two Manchester
//!   coaches, 6 days): a whole plan of one sample (dominated by building the reference
//!   trajectories, i.e. the cold wear-load cache), and three samples on one and on two
//!   threads (thread scaling of a cold run).
//! * The bundled default scenario (Florence T1, 17 Sirio trams) over its first 7 days, the
//!   scaling of issue 18: 1, 4 and 16 samples on two threads and 4 samples on one thread
//!   (cost per sample, speed-up of the second thread), and 4 samples on the network of the
//!   same line repeated 4× ([`network_x4`]: cost per network km). Ten iterations each, no
//!   more ([`SamplingMode::Flat`], short measurement time): the whole year takes about 5 min
//!   per run and the first 30 days 80 s (session 15), too long for ten iterations of five
//!   benchmarks. The first week carries the setup of every trajectory (the first solve of
//!   every cell, the first tables) and so runs every cell and trajectory, only fewer steps.
//! * One load cell's evaluation (`planner_cell_loads`), contact tables already built (the
//!   cost of a step whose geometry is kept): the Manchester coach on the reproduction ring's
//!   R 300 m curve at 60 km/h and a Sirio tram on an R 50 m curve at 20 km/h, each by
//!   steady curving (cold Newton start) and by a time-domain run on its cell track (ideal
//!   track, and German low-disturbance irregularities).

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use railwear::fleet::operation_spec::{RouteSpec, TransitionSpec};
use railwear::network::{Network, NetworkSpec};
use railwear::operation::{LeadingEnd, OperationModel, OperationSpec};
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
    default.run.horizon_days = 7;
    default.planner.snapshot_days = vec![0.0, 7.0];
    let mut group = c.benchmark_group("planner_default_7_days");
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.warm_up_time(Duration::from_millis(1));
    group.measurement_time(Duration::from_secs(1));
    for (samples, threads) in [(1, 2), (4, 2), (16, 2), (4, 1)] {
        group.bench_function(format!("{samples}_samples_{threads}_threads"), |b| {
            b.iter(|| plan(&default, &options(samples, threads)).unwrap())
        });
    }
    let repeated = network_x4(&default);
    group.bench_function("4_samples_2_threads_network_x4", |b| {
        b.iter(|| plan(&repeated, &options(4, 2)).unwrap())
    });
    group.finish();
}

/// Copies of the line in [`network_x4`]; the first is the line itself.
const LINE_COPIES: usize = 4;

/// Nodes the copies share: the depot and the terminus its spur joins.
const SHARED_NODES: [&str; 2] = ["DEP", "VCO"];

/// The default scenario on a network of its line repeated 4×: three more copies of every
/// node and section except the depot spur, branching from the shared terminus VCO, with the
/// same fleet. A tram at VCO takes any copy's outbound route with probability 1/4, so each
/// tram runs as far as on the single line and each copy gets a quarter of the traffic: the
/// network km grow 4×, the fleet's running does not.
fn network_x4(default: &Scenario) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("networks");
    let text = std::fs::read_to_string(root.join("florence_t1.toml")).unwrap();
    let line: NetworkSpec = toml::from_str(&text).unwrap();
    let mut spec = line.clone();
    for copy in 1..LINE_COPIES {
        let rename = |id: &str| copied_id(id, copy);
        for node in line
            .nodes
            .iter()
            .filter(|n| !SHARED_NODES.contains(&n.id.as_str()))
        {
            let mut node = node.clone();
            node.id = rename(&node.id);
            spec.nodes.push(node);
        }
        let own_sections = line.sections.iter().filter(|s| {
            !(SHARED_NODES.contains(&s.from.as_str()) && SHARED_NODES.contains(&s.to.as_str()))
        });
        for section in own_sections {
            let mut section = section.clone();
            section.id = format!("{}_{copy}", section.id);
            section.from = rename(&section.from);
            section.to = rename(&section.to);
            spec.sections.push(section);
        }
    }
    let label = root.join("florence_t1_x4 (planner_bench)");
    let network = Network::from_spec(&spec, &root, &label).unwrap();
    let mut fleet = default.fleet.clone();
    let operation = fleet.operation.as_mut().unwrap();
    repeat_line_routes(operation);
    let model = OperationModel::resolve(operation, &network, fleet.vehicles.len()).unwrap();
    Scenario {
        network,
        fleet,
        operation: Some(model),
        ..default.clone()
    }
}

/// `id` in copy `copy` of the line (copy 0 and the shared nodes keep theirs).
fn copied_id(id: &str, copy: usize) -> String {
    if copy == 0 || SHARED_NODES.contains(&id) {
        id.to_string()
    } else {
        format!("{id}_{copy}")
    }
}

/// The Sirio's routes `to_smn` and `to_vco` once per copy of the line; outbound routes
/// entered (from service entry or from an inbound route) with probability 1/4 each.
fn repeat_line_routes(operation: &mut OperationSpec) {
    let line: Vec<RouteSpec> = operation.routes.clone();
    let route_id = |id: &str, copy: usize| {
        if copy == 0 {
            id.to_string()
        } else {
            format!("{id}_{copy}")
        }
    };
    for copy in 1..LINE_COPIES {
        for route in line.iter().filter(|r| r.id == "to_smn" || r.id == "to_vco") {
            let mut route = route.clone();
            route.id = route_id(&route.id, copy);
            route.nodes = route.nodes.iter().map(|n| copied_id(n, copy)).collect();
            operation.routes.push(route);
        }
    }
    let share = 1.0 / LINE_COPIES as f64;
    let outbound: BTreeMap<String, TransitionSpec> = (0..LINE_COPIES)
        .map(|copy| (route_id("to_smn", copy), TransitionSpec::Probability(share)))
        .collect();
    operation.transition.clear();
    for copy in 0..LINE_COPIES {
        let back = BTreeMap::from([(route_id("to_vco", copy), TransitionSpec::Probability(1.0))]);
        operation.transition.insert(route_id("to_smn", copy), back);
        operation
            .transition
            .insert(route_id("to_vco", copy), outbound.clone());
    }
    let service = operation.service.as_mut().unwrap();
    service.entry = outbound.keys().map(|id| (id.clone(), share)).collect();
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
