//! Empirical distributions: finite values with non-negative weights, checked, normalised to
//! cumulative weights ending at 1, and drawn by inverse transform (a uniform u ∈ [0, 1) picks
//! the first value whose cumulative weight exceeds u).
//!
//! Shared by the fleet's load factors and the operation's sojourn times; the error names the
//! file key the caller gives, so each caller's message reads as its own.
//! (Hand-written: rand_distr's `WeightedIndex` draws an index from weights but neither checks
//! the values nor keeps the cumulative weights a mean is computed from.)

use rand::Rng;

/// What is wrong with an empirical distribution: the key of the offending entry
/// (`<key>.values`, `<key>.weights[3]`, …), its value where one entry is at fault, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct EmpiricalError {
    pub key: String,
    pub value: Option<f64>,
    pub reason: String,
}

impl std::fmt::Display for EmpiricalError {
    // The format of the file errors that name a key, a value (unit-less here) and a reason.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.value {
            Some(v) => write!(f, "{} = {v} : {}", self.key, self.reason),
            None => write!(f, "{}: {}", self.key, self.reason),
        }
    }
}

impl std::error::Error for EmpiricalError {}

fn whole(key: String, reason: impl Into<String>) -> EmpiricalError {
    EmpiricalError {
        key,
        value: None,
        reason: reason.into(),
    }
}

fn entry(key: String, value: f64, reason: &str) -> EmpiricalError {
    EmpiricalError {
        key,
        value: Some(value),
        reason: reason.into(),
    }
}

/// Checks an empirical distribution's values and weights (all 1 when `None`); returns the
/// values and their cumulative weights normalised to end at 1. `key` names the distribution
/// in errors.
pub fn empirical(
    key: &str,
    values: &[f64],
    weights: Option<&[f64]>,
) -> Result<(Vec<f64>, Vec<f64>), EmpiricalError> {
    if values.is_empty() {
        return Err(whole(
            format!("{key}.values"),
            "an empirical distribution needs at least one value",
        ));
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(entry(format!("{key}.values[{i}]"), *v, "must be finite"));
    }
    let weights: Vec<f64> = match weights {
        Some(w) if w.len() != values.len() => {
            return Err(whole(
                format!("{key}.weights"),
                format!("{} weights for {} values", w.len(), values.len()),
            ))
        }
        Some(w) => w.to_vec(),
        None => vec![1.0; values.len()],
    };
    if let Some((i, w)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(w.is_finite() && **w >= 0.0))
    {
        return Err(entry(
            format!("{key}.weights[{i}]"),
            *w,
            "weights must be finite and not negative",
        ));
    }
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return Err(whole(format!("{key}.weights"), "the weights sum to zero"));
    }
    let mut acc = 0.0;
    let cumulative = weights
        .iter()
        .map(|w| {
            acc += w / total;
            acc
        })
        .collect();
    Ok((values.to_vec(), cumulative))
}

/// Draws from `values` with their `cumulative` weights (last entry 1).
pub fn draw_empirical<R: Rng + ?Sized>(values: &[f64], cumulative: &[f64], rng: &mut R) -> f64 {
    let u: f64 = rng.random();
    let i = cumulative
        .partition_point(|&c| c <= u)
        .min(values.len() - 1);
    values[i]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn cumulative_weights_end_at_one() {
        let (_, c) = empirical("x", &[1.0, 2.0, 3.0], Some(&[1.0, 1.0, 2.0])).unwrap();
        assert_eq!(c, vec![0.25, 0.5, 1.0]);
    }

    #[test]
    fn draws_follow_the_weights() {
        // Weights 1:3; 40 000 draws: the share of the second value is 0.75 within 4 standard
        // errors (√(0.75·0.25/40 000) ≈ 0.0022).
        let (v, c) = empirical("x", &[1.0, 2.0], Some(&[1.0, 3.0])).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let n = 40_000;
        let twos = (0..n)
            .filter(|_| draw_empirical(&v, &c, &mut rng) == 2.0)
            .count();
        assert!((twos as f64 / n as f64 - 0.75).abs() < 4.0 * 0.0022);
    }

    #[test]
    fn errors_name_the_entry() {
        let e = empirical("load", &[1.0, f64::NAN], None).unwrap_err();
        assert_eq!(e.key, "load.values[1]");
        let e = empirical("load", &[1.0], Some(&[-1.0])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "load.weights[0] = -1 : weights must be finite and not negative"
        );
        let e = empirical("load", &[], None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "load.values: an empirical distribution needs at least one value"
        );
    }
}
