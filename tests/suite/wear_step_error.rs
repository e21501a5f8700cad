//! The a-posteriori Euler error estimate (`wear::step_error`, issue 15) against a closed
//! form: a worn band whose depth rate falls e-fold every w_s = 0.5 mm worn,
//! w' = r₀ e^{−w/w_s}, so w(x) = w_s ln(1 + r₀x/w_s) — the running-in of a profile becoming
//! conformal (the same law as `wear_drivers.rs`, 0.97296 mm at 3000 km). Euler steps from
//! w = 0 give a path; the estimate read from that path alone is compared with the true error
//! w(x_k) − w_k at every state. Tolerances: the estimate is of leading order in h, so its
//! relative error falls with h — measured 5.0 %, 1.1 %, 0.2 % at 5, 10 and 25 equal steps
//! (bounds 6 %, 2 %, 0.5 %); with steps growing by 1.5× each (as adaptive steps do while the
//! rate falls) 10 steps 1.2 % (bound 5 %). Without the propagation term the estimate would be
//! 2.4–3.1× the true error here.

use railwear::wear::step_error::euler_error_path;

const W_S: f64 = 0.5e-3; // m, e-folding depth of the rate
const X_END: f64 = 3.0e6; // m run
const W_END: f64 = 0.97296e-3; // m at X_END

fn r0() -> f64 {
    W_S * ((W_END / W_S).exp() - 1.0) / X_END
}

fn exact(x: f64) -> f64 {
    W_S * (1.0 + r0() * x / W_S).ln()
}

/// Euler states at `positions` from w = 0.
fn euler(positions: &[f64]) -> Vec<f64> {
    let mut w = vec![0.0];
    for k in 1..positions.len() {
        let last = w[k - 1];
        w.push(last + (positions[k] - positions[k - 1]) * r0() * (-last / W_S).exp());
    }
    w
}

/// The relative gap between the estimate and the true error at the state at X_END (the
/// horizon; `positions` go one state past it, so that its local term is known).
fn relative_gap_at_end(positions: &[f64]) -> f64 {
    let w = euler(positions);
    let estimate = euler_error_path(positions, &w);
    let k = positions
        .iter()
        .position(|&x| (x - X_END).abs() < 1e-6 * X_END)
        .expect("a state at X_END");
    let truth = exact(positions[k]) - w[k];
    (estimate[k] - truth).abs() / truth.abs()
}

#[test]
fn the_estimate_follows_the_true_euler_error_of_a_running_in_band() {
    for (n, bound) in [(5usize, 0.06), (10, 0.02), (25, 0.005)] {
        // One state past the end, so the state at X_END has its local term.
        let positions: Vec<f64> = (0..=n + 1).map(|k| X_END * k as f64 / n as f64).collect();
        let gap = relative_gap_at_end(&positions);
        eprintln!(
            "{n} equal steps: estimate within {:.2} % of the true error",
            gap * 100.0
        );
        assert!(gap <= bound, "{n} steps: {gap}");
    }
    // Steps growing 1.5× each, ten of them up to X_END (and one past it).
    let first = X_END * 0.5 / (1.5f64.powi(10) - 1.0);
    let mut positions = vec![0.0];
    for k in 0..11 {
        positions.push(positions[k] + first * 1.5f64.powi(k as i32));
    }
    positions[10] = X_END;
    let gap = relative_gap_at_end(&positions);
    eprintln!(
        "growing steps: estimate within {:.2} % of the true error",
        gap * 100.0
    );
    assert!(gap <= 0.05, "growing steps: {gap}");
}

#[test]
fn the_estimate_has_the_sign_and_size_of_the_error_at_the_end() {
    // The true error is negative here (Euler over-wears: it applies each step's start
    // rate, the highest of the step), and halving the step halves it.
    let at = |n: usize| {
        let positions: Vec<f64> = (0..=n + 1).map(|k| X_END * k as f64 / n as f64).collect();
        let w = euler(&positions);
        euler_error_path(&positions, &w)[n]
    };
    let (coarse, fine) = (at(20), at(40));
    assert!(coarse < 0.0 && fine < 0.0);
    let ratio = coarse / fine;
    assert!((ratio - 2.0).abs() < 0.1, "first order: ratio {ratio}");
}
