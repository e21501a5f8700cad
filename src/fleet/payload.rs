//! Payload of a vehicle run: the load factor (fraction of the vehicle's rated payload on
//! board) drawn per route run from a closed set of distributions on [0, 1].

use rand::Rng;
use rand_distr::{Beta, Distribution};
use serde::Deserialize;

use super::error::FleetError;

/// `load_factor = { distribution = …, … }`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum LoadFactorSpec {
    Deterministic {
        value: f64,
    },
    Uniform {
        min: f64,
        max: f64,
    },
    Beta {
        alpha: f64,
        beta: f64,
    },
    /// Values drawn with the given weights (equal weights if none).
    Empirical {
        values: Vec<f64>,
        #[serde(default)]
        weights: Option<Vec<f64>>,
    },
}

/// A checked load-factor distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadFactor {
    Deterministic(f64),
    Uniform(f64, f64),
    Beta {
        alpha: f64,
        beta: f64,
        dist: Beta<f64>,
    },
    /// Values and their cumulative weights (last = 1).
    Empirical(Vec<f64>, Vec<f64>),
}

fn fraction(key: &str, name: &str, v: f64) -> Result<f64, FleetError> {
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(FleetError::value(
            format!("{key}.{name}"),
            v,
            "",
            "a load factor must lie in [0, 1]",
        ))
    }
}

fn positive(key: &str, name: &str, v: f64) -> Result<f64, FleetError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(FleetError::value(
            format!("{key}.{name}"),
            v,
            "",
            "must be a positive finite number",
        ))
    }
}

impl LoadFactorSpec {
    /// Checks the parameters (`key` names the table in errors).
    pub fn resolve(&self, key: &str) -> Result<LoadFactor, FleetError> {
        Ok(match self {
            LoadFactorSpec::Deterministic { value } => {
                LoadFactor::Deterministic(fraction(key, "value", *value)?)
            }
            LoadFactorSpec::Uniform { min, max } => {
                let (lo, hi) = (fraction(key, "min", *min)?, fraction(key, "max", *max)?);
                if lo > hi {
                    return Err(FleetError::value(
                        format!("{key}.max"),
                        hi,
                        "",
                        format!("must not be below min = {lo}"),
                    ));
                }
                LoadFactor::Uniform(lo, hi)
            }
            LoadFactorSpec::Beta { alpha, beta } => {
                let a = positive(key, "alpha", *alpha)?;
                let b = positive(key, "beta", *beta)?;
                let dist = Beta::new(a, b).map_err(|e| FleetError::invalid(key, e.to_string()))?;
                LoadFactor::Beta {
                    alpha: a,
                    beta: b,
                    dist,
                }
            }
            LoadFactorSpec::Empirical { values, weights } => {
                let (values, cumulative) = empirical(key, values, weights.as_deref())?;
                for (i, v) in values.iter().enumerate() {
                    fraction(key, &format!("values[{i}]"), *v)?;
                }
                LoadFactor::Empirical(values, cumulative)
            }
        })
    }
}

/// The checked values and cumulative weights of an empirical load factor
/// ([`crate::stats::empirical`]), its problems as the fleet file's errors.
fn empirical(
    key: &str,
    values: &[f64],
    weights: Option<&[f64]>,
) -> Result<(Vec<f64>, Vec<f64>), FleetError> {
    crate::stats::empirical(key, values, weights).map_err(|e| match e.value {
        Some(v) => FleetError::value(e.key, v, "", e.reason),
        None => FleetError::invalid(e.key, e.reason),
    })
}

impl LoadFactor {
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        match self {
            LoadFactor::Deterministic(v) => *v,
            LoadFactor::Uniform(lo, hi) => lo + (hi - lo) * rng.random::<f64>(),
            LoadFactor::Beta { dist, .. } => dist.sample(rng),
            LoadFactor::Empirical(v, c) => crate::stats::draw_empirical(v, c, rng),
        }
    }

    /// Expected value.
    pub fn mean(&self) -> f64 {
        match self {
            LoadFactor::Deterministic(v) => *v,
            LoadFactor::Uniform(lo, hi) => 0.5 * (lo + hi),
            LoadFactor::Beta { alpha, beta, .. } => alpha / (alpha + beta),
            LoadFactor::Empirical(v, c) => {
                let mut prev = 0.0;
                v.iter()
                    .zip(c)
                    .map(|(x, cum)| {
                        let w = cum - prev;
                        prev = *cum;
                        x * w
                    })
                    .sum()
            }
        }
    }
}
