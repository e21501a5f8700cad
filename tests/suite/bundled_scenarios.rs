//! Every bundled scenario gets through the planner's set-up (fleet, vehicle models at their
//! payload, initial wheels inside the reprofiling limits, load cells, rail traffic mixes,
//! trajectories) — the part a user's first `railwear run` needs before any sample.
//! Zero samples: only the set-up runs.

use std::path::{Path, PathBuf};

use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::Shard;
use railwear::scenario::Scenario;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn set_up(rel: &str) -> Result<(), String> {
    let scenario = Scenario::load(&root(rel)).map_err(|e| e.to_string())?;
    let options = PlanOptions {
        samples: 0,
        seed: scenario.run.seed,
        threads: Some(1),
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    };
    plan(&scenario, &options)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

#[test]
fn the_default_tvarbanan_and_minuetto_scenarios_set_up() {
    for rel in [
        "networks/default_scenario.toml",
        "networks/tvarbanan_scenario.toml",
        "networks/minuetto_scenario.toml",
    ] {
        if let Err(e) = set_up(rel) {
            panic!("{rel}: {e}");
        }
    }
}

/// The bundled measured state (issue 19 item 5): the Sirio fleet imported from the synthetic
/// campaign loads with every wheel measured and its design class kept, and the measured
/// scenario loads with it (a forecast of it is the README's, "fleet import").
#[test]
fn the_measured_scenario_loads_with_every_wheel_measured() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let s =
        railwear::scenario::Scenario::load(&root.join("networks/measured_scenario.toml")).unwrap();
    assert_eq!(s.fleet.vehicles.len(), 17);
    let wheels: Vec<_> = s.fleet.vehicles.iter().flat_map(|v| &v.wheels).collect();
    assert_eq!(wheels.len(), 204);
    assert!(wheels.iter().all(|w| w.measured.is_some()));
    assert!(wheels
        .iter()
        .all(|w| w.initial == railwear::fleet::InitialProfile::Class(0)));
    // Staggered: the first tram new at the first campaign, the last 33 000 km old then,
    // each measured 10 000 km later at the third campaign.
    let km: Vec<f64> = s
        .fleet
        .vehicles
        .iter()
        .map(|v| v.odometer_m / 1e3)
        .collect();
    assert!(
        (km[0] - 10_000.0).abs() < 0.1 && (km[16] - 43_000.0).abs() < 0.1,
        "{km:?}"
    );
}
