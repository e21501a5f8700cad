//! Sojourn-time distributions of the semi-Markov chain, checked and converted to seconds,
//! sampled with rand_distr (note its argument orders: `Gamma::new(shape, scale)` but
//! `Weibull::new(scale, shape)`), with their exact means for the long-run checks.

use rand::Rng;
use rand_distr::{Distribution, Exp, Gamma, LogNormal, Weibull};

use super::error::OperationError;
use crate::fleet::operation_spec::SojournSpec;
use crate::stats::{draw_empirical, empirical};
use crate::units::MINUTE_S as MINUTE;

/// A checked sojourn distribution, seconds.
#[derive(Debug, Clone, PartialEq)]
pub enum Sojourn {
    Exponential {
        mean_s: f64,
        dist: Exp<f64>,
    },
    Gamma {
        shape: f64,
        scale_s: f64,
        dist: Gamma<f64>,
    },
    Lognormal {
        median_s: f64,
        sigma: f64,
        dist: LogNormal<f64>,
    },
    Weibull {
        shape: f64,
        scale_s: f64,
        dist: Weibull<f64>,
    },
    Deterministic {
        value_s: f64,
    },
    /// Values (s) and cumulative weights (last = 1).
    Empirical {
        values_s: Vec<f64>,
        cumulative: Vec<f64>,
    },
}

fn positive(key: &str, name: &str, v: f64) -> Result<f64, OperationError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(OperationError::Value {
            key: format!("{key}.{name}"),
            value: v,
            reason: "a sojourn parameter must be a positive finite number".into(),
        })
    }
}

fn bad(key: &str, e: impl std::fmt::Display) -> OperationError {
    OperationError::Invalid {
        key: key.to_string(),
        message: e.to_string(),
    }
}

impl Sojourn {
    /// Checks a distribution from a file (`key` names it in errors).
    pub fn from_spec(spec: &SojournSpec, key: &str) -> Result<Self, OperationError> {
        Ok(match spec {
            SojournSpec::Exponential { mean_min } => {
                let mean_s = positive(key, "mean_min", *mean_min)? * MINUTE;
                Sojourn::Exponential {
                    mean_s,
                    dist: Exp::new(1.0 / mean_s).map_err(|e| bad(key, e))?,
                }
            }
            SojournSpec::Gamma { shape, scale_min } => {
                let shape = positive(key, "shape", *shape)?;
                let scale_s = positive(key, "scale_min", *scale_min)? * MINUTE;
                Sojourn::Gamma {
                    shape,
                    scale_s,
                    dist: Gamma::new(shape, scale_s).map_err(|e| bad(key, e))?,
                }
            }
            SojournSpec::Lognormal { median_min, sigma } => {
                let median_s = positive(key, "median_min", *median_min)? * MINUTE;
                let sigma = positive(key, "sigma", *sigma)?;
                Sojourn::Lognormal {
                    median_s,
                    sigma,
                    dist: LogNormal::new(median_s.ln(), sigma).map_err(|e| bad(key, e))?,
                }
            }
            SojournSpec::Weibull { shape, scale_min } => {
                let shape = positive(key, "shape", *shape)?;
                let scale_s = positive(key, "scale_min", *scale_min)? * MINUTE;
                Sojourn::Weibull {
                    shape,
                    scale_s,
                    dist: Weibull::new(scale_s, shape).map_err(|e| bad(key, e))?,
                }
            }
            SojournSpec::Deterministic { value_min } => Sojourn::Deterministic {
                value_s: positive(key, "value_min", *value_min)? * MINUTE,
            },
            SojournSpec::Empirical {
                values_min,
                weights,
            } => {
                let (values, cumulative) =
                    empirical(key, values_min, weights.as_deref()).map_err(|e| bad(key, e))?;
                for (i, v) in values.iter().enumerate() {
                    positive(key, &format!("values_min[{i}]"), *v)?;
                }
                Sojourn::Empirical {
                    values_s: values.iter().map(|v| v * MINUTE).collect(),
                    cumulative,
                }
            }
        })
    }

    /// One sojourn, s.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        match self {
            Sojourn::Exponential { dist, .. } => dist.sample(rng),
            Sojourn::Gamma { dist, .. } => dist.sample(rng),
            Sojourn::Lognormal { dist, .. } => dist.sample(rng),
            Sojourn::Weibull { dist, .. } => dist.sample(rng),
            Sojourn::Deterministic { value_s } => *value_s,
            Sojourn::Empirical {
                values_s,
                cumulative,
            } => draw_empirical(values_s, cumulative, rng),
        }
    }

    /// Exact mean, s.
    pub fn mean_s(&self) -> f64 {
        match self {
            Sojourn::Exponential { mean_s, .. } => *mean_s,
            Sojourn::Gamma { shape, scale_s, .. } => shape * scale_s,
            Sojourn::Lognormal {
                median_s, sigma, ..
            } => median_s * (0.5 * sigma * sigma).exp(),
            Sojourn::Weibull { shape, scale_s, .. } => scale_s * gamma_function(1.0 + 1.0 / shape),
            Sojourn::Deterministic { value_s } => *value_s,
            Sojourn::Empirical {
                values_s,
                cumulative,
            } => {
                let mut previous = 0.0;
                values_s
                    .iter()
                    .zip(cumulative)
                    .map(|(v, c)| {
                        let w = c - previous;
                        previous = *c;
                        v * w
                    })
                    .sum()
            }
        }
    }

    /// Whether every draw is the same value.
    pub fn is_deterministic(&self) -> bool {
        match self {
            Sojourn::Deterministic { .. } => true,
            Sojourn::Empirical { values_s, .. } => values_s.windows(2).all(|w| w[0] == w[1]),
            _ => false,
        }
    }
}

/// Γ(x) for x > 0 by the Lanczos approximation, g = 7, with Godfrey's nine coefficients (the
/// set of the reference implementation in the "Lanczos approximation" literature, e.g. Press
/// et al. cite the method in Numerical Recipes §6.1 with another g); relative error about
/// 1e-15 for real x, far below the Monte Carlo error of any check that uses it. Checked
/// against Γ(n) = (n − 1)! and Γ(½) = √π below.
pub fn gamma_function(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma_function(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_function_at_known_values() {
        // Γ(n) = (n−1)!, Γ(1/2) = √π.
        assert!((gamma_function(5.0) - 24.0).abs() < 1e-11);
        assert!((gamma_function(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-13);
        assert!((gamma_function(1.5) - 0.5 * std::f64::consts::PI.sqrt()).abs() < 1e-13);
    }

    #[test]
    fn bad_parameters_name_the_key() {
        let e = Sojourn::from_spec(
            &SojournSpec::Gamma {
                shape: -1.0,
                scale_min: 1.0,
            },
            "operation.route[0].sojourn",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("operation.route[0].sojourn.shape") && e.contains("-1"),
            "{e}"
        );
        let e = Sojourn::from_spec(
            &SojournSpec::Empirical {
                values_min: vec![1.0, -2.0],
                weights: None,
            },
            "k",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("values_min[1]"), "{e}");
    }
}
