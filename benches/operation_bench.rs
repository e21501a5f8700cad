//! Speed of operation sampling (issue 7 target ≤ 10 ms): one vehicle-year on the Florence T1
//! tram network of the default scenario — the vehicle's semi-Markov history over 365 days
//! with its service pattern — alone, and with its passage accounting.

use criterion::{criterion_group, criterion_main, Criterion};
use railwear::operation::{sample_vehicle, PassageAccount, SampleSettings};
use railwear::scenario::Scenario;

fn vehicle_year(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("networks/default_scenario.toml");
    let scenario = Scenario::load(&path).expect("the default scenario loads");
    let model = scenario
        .operation
        .as_ref()
        .expect("the default scenario has an operation model");
    let mut sample = 0u32;
    let mut settings = move || {
        sample = sample.wrapping_add(1);
        SampleSettings {
            seed: 1,
            sample,
            horizon_days: 365,
        }
    };
    let runs = sample_vehicle(&scenario.fleet, model, settings(), 0)
        .unwrap()
        .runs
        .len();
    eprintln!("one vehicle-year: {runs} section runs");
    c.bench_function(
        "operation: one vehicle-year on Florence T1 (history)",
        |b| {
            b.iter(|| {
                std::hint::black_box(sample_vehicle(&scenario.fleet, model, settings(), 0).unwrap())
            })
        },
    );
    c.bench_function(
        "operation: one vehicle-year on Florence T1 (history + accounting)",
        |b| {
            b.iter(|| {
                let h = sample_vehicle(&scenario.fleet, model, settings(), 0).unwrap();
                let mut account = PassageAccount::new(&scenario.network, &scenario.fleet);
                account.add_history(&scenario.network, &scenario.fleet, &h);
                std::hint::black_box(account)
            })
        },
    );
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion's plotters backend needs a system font (see track_bench).
    config = Criterion::default().without_plots();
    targets = vehicle_year
}
criterion_main!(benches);
