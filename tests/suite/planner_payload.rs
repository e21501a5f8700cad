//! Payload states of the planner's wear loads (`[planner] payload_states`): the load-factor
//! distribution cut into equal-probability bins at their conditional means.
//!
//! * One state is the mean payload exactly (the planner's default load state).
//! * n states have probabilities 1/n, increase, lie inside [0, rated payload], and keep the
//!   distribution's mean: for the test fleet's Beta(2, 3) load factor the analytic mean is
//!   α/(α + β) = 0.4; the states' weighted mean is that of 4096 draws, whose standard error is
//!   σ/√4096 = 0.2/64 ≈ 0.003 of the rated payload (σ² = αβ/((α+β)²(α+β+1)) = 0.04), so the
//!   tolerance is 0.012 (four standard errors).
//! * The states are those of the distribution: the lowest bin's mean lies below the
//!   distribution's 1/n quantile, the highest above its (n−1)/n quantile, checked against a
//!   fine midpoint integration of the Beta(2, 3) density (an independent computation).
//! * `payload_states = 0` stops the scenario, naming the key.

use std::path::{Path, PathBuf};

use crate::common;

use railwear::planner::quasi_static::payload_states;
use railwear::scenario::Scenario;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn scenario() -> Scenario {
    Scenario::load(&root("tests/data/planner/scenario.toml")).unwrap()
}

/// The p-quantile of Beta(2, 3) by midpoint integration of its density 12 x (1 − x)².
fn beta23_quantile(p: f64) -> f64 {
    let n = 100_000;
    let dx = 1.0 / n as f64;
    let mut cdf = 0.0;
    for i in 0..n {
        let x = (i as f64 + 0.5) * dx;
        cdf += 12.0 * x * (1.0 - x) * (1.0 - x) * dx;
        if cdf >= p {
            return x;
        }
    }
    1.0
}

#[test]
fn one_state_is_the_mean_payload() {
    let s = scenario();
    let vt = &s.fleet.vehicle_types[0];
    assert_eq!(payload_states(vt, 1), vec![(vt.mean_payload_kg(), 1.0)]);
}

#[test]
fn the_states_keep_the_mean_and_span_the_distribution() {
    let s = scenario();
    let vt = &s.fleet.vehicle_types[0];
    let rated = vt.payload.max_payload_kg;
    for n in [2, 3, 5] {
        let states = payload_states(vt, n);
        assert_eq!(states.len(), n);
        let total: f64 = states.iter().map(|(_, p)| p).sum();
        assert!((total - 1.0).abs() < 1e-12, "probabilities sum to {total}");
        assert!(states
            .iter()
            .all(|(_, p)| (p - 1.0 / n as f64).abs() < 1e-3));
        assert!(states.windows(2).all(|w| w[0].0 < w[1].0), "{states:?}");
        assert!(states.iter().all(|(kg, _)| (0.0..=rated).contains(kg)));
        let mean: f64 = states.iter().map(|(kg, p)| kg * p).sum::<f64>() / rated;
        assert!(
            (mean - 0.4).abs() < 0.012,
            "n = {n}: mean load factor {mean}"
        );
        let low = states[0].0 / rated;
        let high = states[n - 1].0 / rated;
        let q_low = beta23_quantile(1.0 / n as f64);
        let q_high = beta23_quantile(1.0 - 1.0 / n as f64);
        assert!(
            low < q_low,
            "n = {n}: lowest state {low} ≥ quantile {q_low}"
        );
        assert!(
            high > q_high,
            "n = {n}: highest state {high} ≤ quantile {q_high}"
        );
    }
}

#[test]
fn zero_payload_states_are_rejected_by_name() {
    let (_, err) = common::rejected_scenario_variant(
        "tests/data/planner/scenario.toml",
        &[("rail_nodes = 200", "rail_nodes = 200\npayload_states = 0")],
        "payload-bad",
    );
    assert!(
        err.contains("bad.toml") && err.contains("planner.payload_states"),
        "{err}"
    );
}
