//! The step check of issue 15 on the reproduction ring (Manchester coach, R 300 m arcs,
//! 2 days, one profile per vehicle). The coarse/fine pair's estimate of the coarse run's
//! error, 2 |S(h) − S(h/2)| (`planner::step_check`), is exact for a first-order error and
//! conservative for any observed order p ≥ 1 (then e(h) = |S(h) − S(h/2)|·2^p/(2^p − 1)).
//! The order is measured here, not assumed: three runs at wheel steps h, h/2, h/4 (0.1,
//! 0.05, 0.025 mm of depth) give p = log2(|S(h) − S(h/2)| / |S(h/2) − S(h/4)|) of the worst
//! wheel's Sd; the test requires p ≥ 0.9 and that the estimate covers the coarse run's
//! distance from the finest run. Measured: p ≈ 6 (30.9945, 30.9357, 30.9348 mm): the 0.1 mm
//! step is far outside the asymptotic range and 0.05 mm is nearly converged, so the
//! estimate (0.118 mm) is twice the coarse run's actual error (0.060 mm).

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
    // The rail measures are reported too (the most worn rail's side wear and worn area).
    assert_eq!(first.measures.len(), 3);
}

/// The ring over its first day with controlled steps at tolerance `tolerance_mm` (wheels
/// and rails) and depth limits of 0.2 mm (four times the ring's own Euler step: the error
/// control, not the limit, sizes the steps).
fn controlled_ring(tolerance_mm: f64) -> Scenario {
    let mut s = common::ring_scenario("step-check-controlled", 300.0);
    s.run.horizon_days = 1;
    s.planner.snapshot_days = vec![0.0, 1.0];
    s.planner.step = railwear::wear::StepStrategy::Controlled {
        wheel_error_mm: tolerance_mm,
        rail_error_mm: tolerance_mm,
        wheel_depth_mm: 0.2,
        rail_depth_mm: 0.2,
        max_wheel_km: 100000.0,
        max_rail_axle_passages: 1e6,
    };
    s
}

#[test]
fn controlled_steps_converge_at_first_order_in_the_tolerance_on_the_ring() {
    // Independent of the code's own estimate: the midpoint step's global error is second
    // order in the step, and the step grows as the square root of the tolerance, so the
    // error is of first order in the tolerance (the closed-form check is in
    // tests/suite/wear_drivers.rs). Three runs at τ, τ/2, τ/4 measure the order of the worst
    // wheel's Sd; p ≥ 0.9 is asserted, the same bar as the Euler check above.
    let runs = [0.004, 0.002, 0.001].map(|t| forecast(&controlled_ring(t)));
    let first = StepCheck::compare(&runs[0], &runs[1]);
    let second = StepCheck::compare(&runs[1], &runs[2]);
    let (a, b) = (&first.measures[0], &second.measures[0]);
    assert_eq!(a.what, b.what, "the same worst position at every tolerance");
    let order = ((a.coarse - a.fine).abs() / (b.coarse - b.fine).abs()).log2();
    eprintln!(
        "controlled Sd after a day at tolerance 4, 2, 1 µm: {:.6} {:.6} {:.6} mm; observed order {order:.2}",
        a.coarse * 1e3,
        a.fine * 1e3,
        b.fine * 1e3
    );
    assert!(order >= 0.9, "observed order {order}");
    assert!(a.coarse_error() >= (a.coarse - b.fine).abs());
}
