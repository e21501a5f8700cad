//! Self-normalised importance sampling of one positive parameter with a log-normal prior
//! (issue 19's calibration of the wear-coefficient factor κ).
//!
//! Draws κ_i from a log-normal proposal q (wider than the prior, so that a likelihood far
//! from the prior's median is still reached), weights them w_i ∝ π(κ_i)·L(κ_i)/q(κ_i) with
//! the prior π and the likelihood L, and summarises the weighted draws: median and
//! quantiles of the weighted empirical distribution, the effective sample size
//! ESS = (Σw)²/Σw² (Kong 1992; Owen, *Monte Carlo theory, methods and examples*, §9.3),
//! and the posterior's log-normal fit (mean and standard deviation of ln κ). Weights are
//! computed in logarithms, shifted by their maximum, so a likelihood of 10⁻³⁰⁰ does not
//! underflow.
//!
//! Assumptions: one parameter; the proposal covers the posterior (the ESS says when it does
//! not: a few draws carrying all the weight). Reproducible: the draws come from a ChaCha8
//! stream of the given seed.

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// A log-normal distribution of a positive parameter: ln κ ~ N(ln median, log_sd²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogNormal {
    pub median: f64,
    pub log_sd: f64,
}

impl LogNormal {
    /// ln of the density in ln κ (up to a constant), at κ.
    fn log_density_of_log(&self, kappa: f64) -> f64 {
        let z = (kappa.ln() - self.median.ln()) / self.log_sd;
        -0.5 * z * z - self.log_sd.ln()
    }
}

/// Most draws of one posterior: 10⁶ likelihood evaluations is minutes for a cheap
/// likelihood; a bound, not a model.
pub const MAX_DRAWS: usize = 1_000_000;

/// Why a posterior could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImportanceError {
    #[error("{what} = {value}: must be positive and finite")]
    Parameter { what: &'static str, value: f64 },
    #[error("draws = {0}: between 10 and {MAX_DRAWS}")]
    Draws(usize),
    #[error("the likelihood is zero or not finite at every draw: the data do not fit any κ the proposal reaches")]
    NoWeight,
}

/// The weighted posterior draws and their summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Posterior {
    /// Draws sorted increasing, with their normalised weights (summing to 1).
    pub draws: Vec<f64>,
    pub weights: Vec<f64>,
    /// Effective sample size (Σw)²/Σw² of the draws.
    pub ess: f64,
    pub median: f64,
    /// 5 % and 95 % quantiles: the 90 % interval.
    pub q05: f64,
    pub q95: f64,
    /// Weighted mean and standard deviation of ln κ: the posterior's log-normal fit.
    pub log_mean: f64,
    pub log_sd: f64,
}

impl Posterior {
    /// The weighted quantile at `p` ∈ [0, 1]: the smallest draw whose cumulative weight
    /// reaches p.
    pub fn quantile(&self, p: f64) -> f64 {
        super::quantile::weighted_quantile_sorted(&self.draws, &self.weights, 1.0, p)
    }
}

/// The posterior of κ under `prior` and `log_likelihood` (ln L(κ)), from `draws` draws of
/// `proposal` seeded by `seed`.
pub fn importance_posterior(
    prior: LogNormal,
    proposal: LogNormal,
    draws: usize,
    seed: u64,
    log_likelihood: impl Fn(f64) -> f64,
) -> Result<Posterior, ImportanceError> {
    for (what, value) in [
        ("prior median", prior.median),
        ("prior log_sd", prior.log_sd),
        ("proposal median", proposal.median),
        ("proposal log_sd", proposal.log_sd),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ImportanceError::Parameter { what, value });
        }
    }
    if !(10..=MAX_DRAWS).contains(&draws) {
        return Err(ImportanceError::Draws(draws));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(proposal.median.ln(), proposal.log_sd).map_err(|_| {
        ImportanceError::Parameter {
            what: "proposal log_sd",
            value: proposal.log_sd,
        }
    })?;
    let mut weighted: Vec<(f64, f64)> = (0..draws)
        .map(|_| {
            let kappa = normal.sample(&mut rng).exp();
            let log_w = prior.log_density_of_log(kappa) + log_likelihood(kappa)
                - proposal.log_density_of_log(kappa);
            (kappa, log_w)
        })
        .collect();
    let top = weighted
        .iter()
        .map(|d| d.1)
        .filter(|w| w.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return Err(ImportanceError::NoWeight);
    }
    for d in &mut weighted {
        d.1 = if d.1.is_finite() {
            (d.1 - top).exp()
        } else {
            0.0
        };
    }
    weighted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = weighted.iter().map(|d| d.1).sum();
    let squares: f64 = weighted.iter().map(|d| d.1 * d.1).sum();
    let (draws, weights): (Vec<f64>, Vec<f64>) =
        weighted.into_iter().map(|(k, w)| (k, w / total)).unzip();
    let log_mean: f64 = draws.iter().zip(&weights).map(|(k, w)| w * k.ln()).sum();
    let log_var: f64 = draws
        .iter()
        .zip(&weights)
        .map(|(k, w)| w * (k.ln() - log_mean).powi(2))
        .sum();
    let mut posterior = Posterior {
        draws,
        weights,
        ess: total * total / squares,
        median: 0.0,
        q05: 0.0,
        q95: 0.0,
        log_mean,
        log_sd: log_var.sqrt(),
    };
    posterior.median = posterior.quantile(0.5);
    posterior.q05 = posterior.quantile(0.05);
    posterior.q95 = posterior.quantile(0.95);
    Ok(posterior)
}
