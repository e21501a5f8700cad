//! Wear only removes material (issue 21): in a forecast, no rail's worn area and no wheel's
//! radius loss falls between two snapshots of the same sample (for wheels, between
//! turnings), checked on every sample record, not on the aggregated manifolds.
//!
//! Scenario: the bundled default (Florence T1, Sirio fleet) cut to 150 days with a snapshot
//! every 15 days, 2 samples. Before the fix, the same forecast had rails whose gauge face
//! folded into loops within the year (worn area falling by up to 5 mm² between snapshots,
//! side wear down to −1.3 mm).
//!
//! Tolerances: worn area 10⁻¹² m² (10⁻⁶ mm²), below anything a step removes. Radius loss
//! 5·10⁻⁸ m: it is read on the spline at the tread datum, between nodes, and where a step
//! removes nothing there the re-parameterisation still moves the nodes along the curve, so
//! the spline through them differs from the old one by its interpolation error (measured:
//! up to 1.4·10⁻⁸ m on S1002 with 250 nodes); 5·10⁻⁸ m is 1/2000 of the smallest step.

use crate::common;

use railwear::planner::engine::{plan, PlanOptions};
use railwear::planner::record::SampleOutcome;
use railwear::planner::Shard;
use railwear::scenario::Scenario;
use std::collections::BTreeMap;

/// Per snapshot: (snapshot index, a distance or area, a measure).
type Series = Vec<(usize, f64, f64)>;

fn short_default_scenario() -> Scenario {
    let repo = common::repo();
    let text = std::fs::read_to_string(repo.join("networks/default_scenario.toml")).unwrap();
    let days: Vec<String> = (0..=10).map(|k| (15 * k).to_string()).collect();
    let text = text
        .replace(
            "network = \"florence_t1.toml\"",
            &format!(
                "network = {:?}",
                repo.join("networks/florence_t1.toml").display().to_string()
            ),
        )
        .replace(
            "fleet = \"../fleets/sirio.toml\"",
            &format!(
                "fleet = {:?}",
                repo.join("fleets/sirio.toml").display().to_string()
            ),
        )
        .replace("horizon_days = 365", "horizon_days = 150")
        .replace(
            "snapshot_days = [0, 91, 182, 273, 365]",
            &format!("snapshot_days = [{}]", days.join(", ")),
        );
    assert!(
        text.contains("horizon_days = 150"),
        "the default scenario's keys moved"
    );
    let dir = common::temp_dir("wear-monotone");
    let path = dir.join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    Scenario::load(&path).unwrap()
}

#[test]
fn worn_area_and_radius_loss_never_fall_between_snapshots() {
    let scenario = short_default_scenario();
    let options = PlanOptions {
        samples: 2,
        seed: 2016,
        threads: None,
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    };
    let result = plan(&scenario, &options).unwrap();
    let (mut rail_pairs, mut wheel_pairs) = (0, 0);
    let mut worn_rails = 0;
    for record in &result.records {
        let out = match &record.outcome {
            SampleOutcome::Done(o) => o,
            SampleOutcome::Failed(f) => panic!("sample {} failed: {f:?}", record.sample),
        };
        let mut rails: BTreeMap<usize, Series> = BTreeMap::new();
        for m in &out.rail_measures {
            rails
                .entry(m.rail)
                .or_default()
                .push((m.snapshot, m.worn_area_m2, m.side_wear_m));
        }
        for (rail, mut rows) in rails {
            rows.sort_by_key(|r| r.0);
            worn_rails += usize::from(rows.last().is_some_and(|r| r.1 > 1e-6));
            for pair in rows.windows(2) {
                rail_pairs += 1;
                assert!(
                    pair[1].1 >= pair[0].1 - 1e-12,
                    "sample {}, rail {rail}: worn area falls from {:.4} to {:.4} mm² \
                     (snapshot {} → {})",
                    record.sample,
                    pair[0].1 * 1e6,
                    pair[1].1 * 1e6,
                    pair[0].0,
                    pair[1].0
                );
            }
        }
        let mut wheels: BTreeMap<(usize, usize), Series> = BTreeMap::new();
        for m in &out.wheel_measures {
            wheels.entry((m.vehicle, m.class)).or_default().push((
                m.snapshot,
                m.distance_since_turning_m,
                m.radius_loss_m,
            ));
        }
        for (wheel, mut rows) in wheels {
            rows.sort_by_key(|r| r.0);
            for pair in rows.windows(2) {
                if pair[1].1 < pair[0].1 {
                    continue; // turned in between
                }
                wheel_pairs += 1;
                assert!(
                    pair[1].2 >= pair[0].2 - 5e-8,
                    "sample {}, wheel {wheel:?}: radius loss falls from {:.6} to {:.6} mm",
                    record.sample,
                    pair[0].2 * 1e3,
                    pair[1].2 * 1e3
                );
            }
        }
    }
    // The check saw real wear: many rails worn, and snapshot pairs of every wheel.
    assert!(worn_rails > 50, "only {worn_rails} rails wore");
    assert!(
        rail_pairs > 1000 && wheel_pairs > 500,
        "{rail_pairs} {wheel_pairs}"
    );
}
