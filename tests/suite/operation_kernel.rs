//! The semi-Markov kernel against independent references: empirical transition frequencies
//! of a long sampled path converge to P, mean sojourns to their closed-form means, and the
//! long-run fraction of time per state to π_i m_i / Σ π_k m_k with π from nalgebra power
//! iteration (independent of the library's LU solve).
//!
//! Tolerances are Monte Carlo z-score bounds of 4.5: for a normal estimate the chance of
//! |z| > 4.5 is 6.8e-6 per check, so the few dozen checks below pass by chance failure with
//! probability < 3e-4 — and, the streams being fixed, the outcome is reproducible.

// Matrix entries P[i][j] and counts[i][j] read as in the formulas.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, RowDVector};
use railwear::operation::{gamma_function, OperationError, SemiMarkovKernel, Sojourn, SojournSpec};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const Z_BOUND: f64 = 4.5;

fn p_matrix() -> Vec<Vec<f64>> {
    vec![
        vec![0.0, 0.6, 0.3, 0.1],
        vec![0.5, 0.0, 0.25, 0.25],
        vec![0.2, 0.2, 0.0, 0.6],
        vec![0.7, 0.1, 0.2, 0.0],
    ]
}

fn sojourns() -> Vec<Sojourn> {
    let specs = [
        SojournSpec::Exponential { mean_min: 10.0 },
        SojournSpec::Gamma {
            shape: 4.0,
            scale_min: 3.0,
        },
        SojournSpec::Lognormal {
            median_min: 8.0,
            sigma: 0.5,
        },
        SojournSpec::Weibull {
            shape: 1.7,
            scale_min: 20.0,
        },
    ];
    specs
        .iter()
        .map(|s| Sojourn::from_spec(s, "test").unwrap())
        .collect()
}

fn kernel() -> SemiMarkovKernel {
    let mut overrides = vec![vec![None; 4]; 4];
    // Q_23 has its own sojourn: deterministic 30 min; Q_01 an empirical one.
    overrides[2][3] =
        Some(Sojourn::from_spec(&SojournSpec::Deterministic { value_min: 30.0 }, "t").unwrap());
    overrides[0][1] = Some(
        Sojourn::from_spec(
            &SojournSpec::Empirical {
                values_min: vec![5.0, 15.0, 40.0],
                weights: Some(vec![1.0, 2.0, 1.0]),
            },
            "t",
        )
        .unwrap(),
    );
    SemiMarkovKernel::new(p_matrix(), sojourns(), overrides, &|i| format!("row {i}")).unwrap()
}

/// π by power iteration with nalgebra (P is irreducible and aperiodic: it converges).
fn stationary_by_power_iteration(p: &[Vec<f64>]) -> Vec<f64> {
    let n = p.len();
    let m = DMatrix::from_fn(n, n, |i, j| p[i][j]);
    let mut pi = RowDVector::from_element(n, 1.0 / n as f64);
    for _ in 0..10_000 {
        pi = &pi * &m;
    }
    pi.iter().copied().collect()
}

struct Path {
    counts: Vec<Vec<f64>>,
    time_in: Vec<f64>,
    sojourn_sum: Vec<f64>,
    sojourn_sq: Vec<f64>,
    visits: Vec<f64>,
    batch_fractions: Vec<Vec<f64>>,
}

fn sample_path(k: &SemiMarkovKernel, steps: usize, batches: usize) -> Path {
    let n = k.states();
    let mut rng = ChaCha8Rng::seed_from_u64(20_240_607);
    let mut path = Path {
        counts: vec![vec![0.0; n]; n],
        time_in: vec![0.0; n],
        sojourn_sum: vec![0.0; n],
        sojourn_sq: vec![0.0; n],
        visits: vec![0.0; n],
        batch_fractions: Vec::new(),
    };
    let mut state = 0;
    let mut batch_time = vec![0.0; n];
    for step in 0..steps {
        let (next, tau) = k.step(state, &mut rng);
        path.counts[state][next] += 1.0;
        path.time_in[state] += tau;
        batch_time[state] += tau;
        path.sojourn_sum[state] += tau;
        path.sojourn_sq[state] += tau * tau;
        path.visits[state] += 1.0;
        if (step + 1) % (steps / batches) == 0 {
            let total: f64 = batch_time.iter().sum();
            path.batch_fractions
                .push(batch_time.iter().map(|t| t / total).collect());
            batch_time = vec![0.0; n];
        }
        state = next;
    }
    path
}

#[test]
fn library_stationary_vector_matches_power_iteration() {
    let k = kernel();
    let reference = stationary_by_power_iteration(&p_matrix());
    let pi = k.stationary().unwrap();
    for (a, b) in pi.iter().zip(&reference) {
        // Both are exact up to rounding (LU vs 10 000 products of a contraction).
        assert!((a - b).abs() < 1e-12, "{pi:?} vs {reference:?}");
    }
}

#[test]
fn long_path_converges_to_p_sojourn_means_and_time_fractions() {
    let k = kernel();
    let path = sample_path(&k, 400_000, 100);
    let p = p_matrix();
    // Transition frequencies: binomial z-scores.
    let mut worst = 0.0_f64;
    for i in 0..4 {
        let n_i: f64 = path.counts[i].iter().sum();
        for j in 0..4 {
            let f = path.counts[i][j] / n_i;
            if p[i][j] == 0.0 {
                assert_eq!(
                    path.counts[i][j], 0.0,
                    "a zero-probability transition {i}->{j} happened"
                );
                continue;
            }
            let z = (f - p[i][j]) / (p[i][j] * (1.0 - p[i][j]) / n_i).sqrt();
            worst = worst.max(z.abs());
            assert!(
                z.abs() < Z_BOUND,
                "P[{i}][{j}] = {}, observed {f} (z = {z})",
                p[i][j]
            );
        }
    }
    eprintln!("transition frequencies: largest |z| = {worst:.2}");
    // Mean sojourns: m_i = Σ_j p_ij E[τ_ij] from closed forms (independent of the library's
    // mean_s for the four families).
    let closed_form_state_mean = [
        10.0 * 60.0,
        4.0 * 3.0 * 60.0,
        8.0 * 60.0 * (0.125_f64).exp(),
        20.0 * 60.0 * gamma_function(1.0 + 1.0 / 1.7),
    ];
    let empirical_mean = (5.0 * 1.0 + 15.0 * 2.0 + 40.0 * 1.0) / 4.0 * 60.0;
    let mut m = [0.0; 4];
    for i in 0..4 {
        for j in 0..4 {
            let e = match (i, j) {
                (2, 3) => 30.0 * 60.0,
                (0, 1) => empirical_mean,
                _ => closed_form_state_mean[i],
            };
            m[i] += p[i][j] * e;
        }
        assert!(
            (k.mean_sojourn_s(i) - m[i]).abs() < 1e-9 * m[i],
            "state {i}: {} vs {}",
            k.mean_sojourn_s(i),
            m[i]
        );
        let n = path.visits[i];
        let mean = path.sojourn_sum[i] / n;
        let sd = (path.sojourn_sq[i] / n - mean * mean).sqrt();
        let z = (mean - m[i]) / (sd / n.sqrt());
        eprintln!(
            "state {i}: mean sojourn {mean:.2} s vs {:.2} s (z = {z:.2})",
            m[i]
        );
        assert!(z.abs() < Z_BOUND, "state {i}: z = {z}");
    }
    // Long-run time fractions: batch means (100 batches of 4000 steps, long against the
    // chain's mixing time of a few steps) give the Monte Carlo error.
    let pi = stationary_by_power_iteration(&p);
    let total: f64 = (0..4).map(|i| pi[i] * m[i]).sum();
    let fractions = k.time_fractions().unwrap();
    let whole: f64 = path.time_in.iter().sum();
    for i in 0..4 {
        let expected = pi[i] * m[i] / total;
        assert!((fractions[i] - expected).abs() < 1e-12);
        let batches: Vec<f64> = path.batch_fractions.iter().map(|b| b[i]).collect();
        let b = batches.len() as f64;
        let mean = batches.iter().sum::<f64>() / b;
        let sd = (batches.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (b - 1.0)).sqrt();
        let observed = path.time_in[i] / whole;
        let z = (observed - expected) / (sd / b.sqrt());
        eprintln!("state {i}: time fraction {observed:.5} vs π m / Σ = {expected:.5} (z = {z:.2})");
        assert!(z.abs() < Z_BOUND, "state {i}: z = {z}");
    }
}

#[test]
fn rows_not_summing_to_one_name_the_row() {
    let mut p = p_matrix();
    p[2][3] = 0.6 + 2e-9;
    let err = SemiMarkovKernel::new(p, sojourns(), vec![vec![None; 4]; 4], &|i| {
        format!("operation.transition.r{i}")
    })
    .unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, OperationError::RowSum { .. }), "{text}");
    assert!(text.contains("operation.transition.r2"), "{text}");
    // Within 1e-9 is accepted.
    let mut p = p_matrix();
    p[2][3] = 0.6 + 5e-10;
    assert!(
        SemiMarkovKernel::new(p, sojourns(), vec![vec![None; 4]; 4], &|i| format!("r{i}")).is_ok()
    );
}

#[test]
fn probabilities_outside_the_unit_interval_are_rejected() {
    let mut p = p_matrix();
    p[0] = vec![0.0, 1.2, -0.2, 0.0];
    let text = SemiMarkovKernel::new(p, sojourns(), vec![vec![None; 4]; 4], &|i| format!("r{i}"))
        .unwrap_err()
        .to_string();
    assert!(text.contains("r0") && text.contains("1.2"), "{text}");
}

#[test]
fn invalid_distribution_parameters_are_rejected_with_their_key() {
    let cases = [
        (SojournSpec::Exponential { mean_min: 0.0 }, "mean_min"),
        (
            SojournSpec::Gamma {
                shape: 2.0,
                scale_min: f64::NAN,
            },
            "scale_min",
        ),
        (
            SojournSpec::Lognormal {
                median_min: 5.0,
                sigma: -1.0,
            },
            "sigma",
        ),
        (
            SojournSpec::Weibull {
                shape: 0.0,
                scale_min: 2.0,
            },
            "shape",
        ),
        (SojournSpec::Deterministic { value_min: -3.0 }, "value_min"),
        (
            SojournSpec::Empirical {
                values_min: vec![],
                weights: None,
            },
            "values",
        ),
        (
            SojournSpec::Empirical {
                values_min: vec![1.0, 2.0],
                weights: Some(vec![1.0]),
            },
            "weights",
        ),
    ];
    for (spec, key) in cases {
        let text = Sojourn::from_spec(&spec, "operation.route[1].sojourn")
            .unwrap_err()
            .to_string();
        assert!(
            text.contains("operation.route[1].sojourn") && text.contains(key),
            "{spec:?}: {text}"
        );
    }
}

#[test]
fn reducible_chain_has_no_unique_stationary_vector() {
    // Two closed classes {0, 1} and {2, 3}.
    let p = vec![
        vec![0.0, 1.0, 0.0, 0.0],
        vec![1.0, 0.0, 0.0, 0.0],
        vec![0.0, 0.0, 0.0, 1.0],
        vec![0.0, 0.0, 1.0, 0.0],
    ];
    let k =
        SemiMarkovKernel::new(p, sojourns(), vec![vec![None; 4]; 4], &|i| format!("r{i}")).unwrap();
    assert!(matches!(k.stationary(), Err(OperationError::NoStationary)));
}
