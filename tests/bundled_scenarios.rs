//! Every bundled scenario gets through the planner's set-up (fleet, vehicle models at their
//! payload, initial wheels inside the reprofiling limits, load cells, rail traffic mixes,
//! trajectories) — the part a user's first `railwear run` needs before any sample — or, for
//! the one whose vehicle model is a placeholder, stops with an error naming the model file.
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
        progress: false,
    };
    plan(&scenario, &options)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

#[test]
fn the_default_and_tvarbanan_scenarios_set_up() {
    for rel in [
        "networks/default_scenario.toml",
        "networks/tvarbanan_scenario.toml",
    ] {
        if let Err(e) = set_up(rel) {
            panic!("{rel}: {e}");
        }
    }
}

#[test]
fn the_minuetto_scenario_names_its_placeholder_model() {
    let err = set_up("networks/minuetto_scenario.toml").unwrap_err();
    assert!(err.contains("fleets/vehicles/minuetto.toml"), "{err}");
}
