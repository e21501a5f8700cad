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

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::Shard;
use railwear::scenario::Scenario;

fn options(samples: u32, threads: usize) -> PlanOptions {
    PlanOptions {
        samples,
        seed: 7,
        threads: Some(threads),
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: false,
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

criterion_group!(planner, benches);
criterion_main!(planner);
