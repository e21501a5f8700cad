//! The step check of issue 15 on the reproduction ring (Manchester coach, R 300 m arcs,
//! 2 days, one profile per vehicle). The coarse/fine pair's estimate of the coarse run's
//! error, 2 |S(h) − S(h/2)| (`planner::step_check`), is exact for a first-order error and
//! conservative for any observed order p ≥ 1 (then e(h) = |S(h) − S(h/2)|·2^p/(2^p − 1)).
//! The order is measured here, not assumed: three runs at wheel steps h, h/2, h/4 (0.1,
//! 0.05, 0.025 mm of depth) give p = log2(|S(h) − S(h/2)| / |S(h/2) − S(h/4)|) of the worst
//! wheel's Sd; the test requires p ≥ 0.9 and that the estimate covers the coarse run's
//! distance from the finest run. Measured (session 17): p ≈ 2.1 (30.9945, 30.9165,
//! 30.9348 mm: not monotone, the h/2 run overshoots), the estimate 0.156 mm against the
//! coarse run's actual distance 0.060 mm from the finest. (Session 8: 30.9945, 30.9357,
//! 30.9348 mm, p ≈ 6.)

use crate::common;

use railwear::planner::engine::plan;
use railwear::planner::step_check::{halved, scaled, StepCheck};
use railwear::planner::Forecast;
use railwear::scenario::Scenario;

fn forecast(scenario: &Scenario) -> Forecast {
    Forecast::fold(&plan(scenario, &common::one_sample(11)).unwrap()).unwrap()
}

#[test]
fn the_step_check_estimate_covers_the_coarse_error_at_the_observed_order() {
    let mut coarse = common::ring_scenario("step-check", 300.0);
    // The ring's own wheel step is 0.05 mm; start at twice that (its caps, far from
    // binding on the ring, double too).
    coarse.planner.step = scaled(&coarse.planner.step, 2.0);
    let mut fine = coarse.clone();
    fine.planner.step = halved(&coarse.planner.step);
    let mut finer = coarse.clone();
    finer.planner.step = halved(&fine.planner.step);
    let runs = [&coarse, &fine, &finer].map(forecast);
    let first = StepCheck::compare(&runs[0], &runs[1]);
    let second = StepCheck::compare(&runs[1], &runs[2]);
    let (a, b) = (&first.measures[0], &second.measures[0]);
    assert!(a.what.starts_with("Sd mean of "), "{}", a.what);
    assert_eq!(a.what, b.what, "the same worst position at both levels");
    assert_eq!(a.fine, b.coarse, "the middle run is the same run");
    let order = ((a.coarse - a.fine).abs() / (b.coarse - b.fine).abs()).log2();
    eprintln!(
        "Sd at h, h/2, h/4: {:.6} {:.6} {:.6} mm; observed order {order:.2}",
        a.coarse * 1e3,
        a.fine * 1e3,
        b.fine * 1e3
    );
    assert!(order >= 0.9, "observed order {order}");
    let actual = (a.coarse - b.fine).abs();
    assert!(
        a.coarse_error() >= actual,
        "estimate {:e} m below the coarse run's distance {actual:e} m from the finest",
        a.coarse_error()
    );
    // The rail measures are reported too: the most worn rail's side wear and worn area, and
    // their means over the rails worn to a tenth of the most worn one's side wear — read
    // here from the forecasts' own rail table (the rails, the threshold and the mean are
    // recounted independently of `StepCheck`).
    assert_eq!(first.measures.len(), 5);
    let coarse = &runs[0];
    let last = coarse.last_snapshot().unwrap();
    let sides: Vec<f64> = coarse
        .rail_measures
        .iter()
        .map(|m| m[last].side.p50)
        .collect();
    let most = sides.iter().cloned().fold(0.0, f64::max);
    let worn: Vec<usize> = (0..sides.len())
        .filter(|&r| sides[r] >= 0.1 * most)
        .collect();
    let mean_side = worn.iter().map(|&r| sides[r]).sum::<f64>() / worn.len() as f64;
    let network = &first.measures[3];
    assert!(
        network.what.starts_with(&format!(
            "mean median side wear of the {} rails",
            worn.len()
        )),
        "{}",
        network.what
    );
    assert!(
        (network.coarse - mean_side).abs() <= 1e-12 * most,
        "{network:?}"
    );
    assert!(first.measures[4].what.contains("worn area"));
    assert!(first.measures[4].coarse > 0.0 && first.measures[4].fine > 0.0);
    // The a-posteriori path estimate of every run (`planner::numerical_error`) sees the
    // smooth truncation part only: on the ring it stays below the coarse/fine estimate
    // (measured: Sd −3.4, +6.6, +1.1 µm at h, h/2, h/4 against 2 |S(h) − S(h/2)| = 156 µm;
    // the ring's step error is dominated by contact jumps, see the module docs of
    // `planner::numerical_error` and the summary's wording).
    let path = railwear::planner::numerical_error::forecast_errors(&runs[0]);
    let sd = &path[0];
    assert_eq!(sd.what, a.what);
    assert!(sd.error.is_finite() && sd.error != 0.0, "{}", sd.error);
    eprintln!(
        "path estimate of Sd at h: {:.2} µm, coarse/fine: {:.2} µm",
        sd.error * 1e6,
        a.coarse_error() * 1e6
    );
    assert!(sd.error.abs() < a.coarse_error());
}
