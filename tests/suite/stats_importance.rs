//! Importance sampling of a log-normal parameter against the conjugate closed form: a
//! log-normal prior and Gaussian observations of ln κ give a log-normal posterior with
//! 1/s² = 1/s₀² + n/σ² and μ = s²(μ₀/s₀² + Σy/σ²).

use railwear::stats::importance::{importance_posterior, ImportanceError, LogNormal};

/// 1.6449: the standard normal's 95 % quantile.
const Z95: f64 = 1.644_853_626_951_472_2;

#[test]
fn the_posterior_matches_the_conjugate_closed_form() {
    // Prior median 1 (ln 0) with log_sd 0.2, as the scenarios' wear factor; five
    // observations of ln κ near ln 2 with σ = 0.3: the data pull the posterior far from the
    // prior's median, which a proposal of log_sd 1.5 reaches.
    let prior = LogNormal {
        median: 1.0,
        log_sd: 0.2,
    };
    let observations = [0.62, 0.75, 0.70, 0.58, 0.81];
    let sigma: f64 = 0.3;
    let n = observations.len() as f64;
    let precision = 1.0 / prior.log_sd.powi(2) + n / sigma.powi(2);
    let s = precision.sqrt().recip();
    let mu = s * s * (observations.iter().sum::<f64>() / sigma.powi(2));
    let log_likelihood = |kappa: f64| -> f64 {
        observations
            .iter()
            .map(|y| -0.5 * ((y - kappa.ln()) / sigma).powi(2))
            .sum()
    };
    let proposal = LogNormal {
        median: 1.0,
        log_sd: 1.5,
    };
    let p = importance_posterior(prior, proposal, 40_000, 7, log_likelihood).unwrap();
    eprintln!(
        "closed form ln κ {mu:.4} ± {s:.4}; sampled {:.4} ± {:.4}, ESS {:.0}, 90 % [{:.4}, {:.4}]",
        p.log_mean, p.log_sd, p.ess, p.q05, p.q95
    );
    // Monte Carlo error of a weighted mean: ≈ s/√ESS; asserted within 4 of it.
    let mc = 4.0 * s / p.ess.sqrt();
    assert!(p.ess > 1000.0, "ESS {}", p.ess);
    assert!((p.log_mean - mu).abs() < mc, "ln κ {} vs {mu}", p.log_mean);
    assert!((p.log_sd - s).abs() < 2.0 * mc, "sd {} vs {s}", p.log_sd);
    // Quantiles of a weighted sample: within a tenth of the posterior sd (a quantile's MC
    // error is ≈ 1.2–1.7 s/√ESS at these levels, far below).
    for (q, z) in [(p.q05, -Z95), (p.median, 0.0), (p.q95, Z95)] {
        assert!(
            (q.ln() - (mu + z * s)).abs() < 0.1 * s,
            "quantile {q} vs {}",
            (mu + z * s).exp()
        );
    }
    // The same seed gives the same bits.
    let again = importance_posterior(prior, proposal, 40_000, 7, log_likelihood).unwrap();
    assert_eq!(p, again);
}

#[test]
fn impossible_data_and_absurd_sizes_are_refused() {
    let prior = LogNormal {
        median: 1.0,
        log_sd: 0.2,
    };
    let none = importance_posterior(prior, prior, 100, 1, |_| f64::NEG_INFINITY).unwrap_err();
    assert_eq!(none, ImportanceError::NoWeight);
    let many = importance_posterior(prior, prior, usize::MAX, 1, |_| 0.0).unwrap_err();
    assert!(matches!(many, ImportanceError::Draws(_)));
    let bad = LogNormal {
        median: -1.0,
        log_sd: 0.2,
    };
    assert!(matches!(
        importance_posterior(bad, prior, 100, 1, |_| 0.0),
        Err(ImportanceError::Parameter { .. })
    ));
}
