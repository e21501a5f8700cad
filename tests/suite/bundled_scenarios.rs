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
