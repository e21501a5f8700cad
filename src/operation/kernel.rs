//! The semi-Markov kernel Q_ij(t) = p_ij F_ij(t) (REFERENCE.md §9.1): the embedded chain's
//! transition matrix P and the sojourn distribution of every state, optionally overridden per
//! transition. A step from state i draws the next state j from row i of P, then the sojourn
//! τ ~ F_ij (option A of §9.1), so the sojourn may depend on where the chain goes next.
//!
//! The long-run fraction of time in state i is π_i m_i / Σ_k π_k m_k, with π the stationary
//! vector of P (πP = π, Σπ = 1) and m_i = Σ_j p_ij E[τ_ij] the mean sojourn in i;
//! [`SemiMarkovKernel::stationary`] solves for π with nalgebra (LU).

use nalgebra::{DMatrix, DVector};
use rand::Rng;

use super::distribution::Sojourn;
use super::error::OperationError;

/// Tolerance on row sums of P (the 1e-9).
pub const ROW_SUM_TOLERANCE: f64 = 1e-9;

/// A checked semi-Markov kernel over states 0..n.
#[derive(Debug, Clone, PartialEq)]
pub struct SemiMarkovKernel {
    /// Rows of P.
    p: Vec<Vec<f64>>,
    /// Cumulative rows of P (last entry of a row is exactly 1).
    cumulative: Vec<Vec<f64>>,
    /// Sojourn of each state.
    sojourn: Vec<Sojourn>,
    /// Per-transition overrides F_ij.
    overrides: Vec<Vec<Option<Sojourn>>>,
}

impl SemiMarkovKernel {
    /// Builds a kernel; `names[i]` name the rows in errors (`row_key(i)` gives the key path).
    pub fn new(
        p: Vec<Vec<f64>>,
        sojourn: Vec<Sojourn>,
        overrides: Vec<Vec<Option<Sojourn>>>,
        row_key: &dyn Fn(usize) -> String,
    ) -> Result<Self, OperationError> {
        let n = p.len();
        if n == 0 || sojourn.len() != n || overrides.len() != n {
            return Err(OperationError::Invalid {
                key: row_key(0),
                message: "the kernel needs one row, one sojourn and one override row per state"
                    .into(),
            });
        }
        let mut cumulative = Vec::with_capacity(n);
        for (i, row) in p.iter().enumerate() {
            if row.len() != n || overrides[i].len() != n {
                return Err(OperationError::Invalid {
                    key: row_key(i),
                    message: format!("the row has {} entries, the matrix {n} states", row.len()),
                });
            }
            for (j, &v) in row.iter().enumerate() {
                if !(0.0..=1.0).contains(&v) {
                    return Err(OperationError::Value {
                        key: format!("{} (entry {j})", row_key(i)),
                        value: v,
                        reason: "a transition probability must lie in [0, 1]".into(),
                    });
                }
            }
            let sum: f64 = row.iter().sum();
            if (sum - 1.0).abs() > ROW_SUM_TOLERANCE {
                return Err(OperationError::RowSum {
                    key: row_key(i),
                    sum,
                });
            }
            cumulative.push(cumulative_row(row));
        }
        Ok(SemiMarkovKernel {
            p,
            cumulative,
            sojourn,
            overrides,
        })
    }

    pub fn states(&self) -> usize {
        self.p.len()
    }

    pub fn p(&self, i: usize, j: usize) -> f64 {
        self.p[i][j]
    }

    pub fn matrix(&self) -> &[Vec<f64>] {
        &self.p
    }

    /// F_ij (the override, else the state's sojourn).
    pub fn sojourn(&self, i: usize, j: usize) -> &Sojourn {
        self.overrides[i][j].as_ref().unwrap_or(&self.sojourn[i])
    }

    /// One step from `i`: (next state, sojourn in `i` in s).
    pub fn step<R: Rng + ?Sized>(&self, i: usize, rng: &mut R) -> (usize, f64) {
        let j = draw_index(&self.cumulative[i], rng);
        (j, self.sojourn(i, j).sample(rng))
    }

    /// m_i = Σ_j p_ij E[τ_ij], s.
    pub fn mean_sojourn_s(&self, i: usize) -> f64 {
        (0..self.states())
            .filter(|&j| self.p[i][j] > 0.0)
            .map(|j| self.p[i][j] * self.sojourn(i, j).mean_s())
            .sum()
    }

    /// Whether every step is certain: each row has one entry 1 and every sojourn used is
    /// deterministic.
    pub fn is_deterministic(&self) -> bool {
        (0..self.states()).all(|i| {
            let used: Vec<usize> = (0..self.states()).filter(|&j| self.p[i][j] > 0.0).collect();
            used.len() == 1 && self.sojourn(i, used[0]).is_deterministic()
        })
    }

    /// The stationary vector π of P: πP = π, Σπ = 1, solved by LU on (Pᵀ − I) with its last
    /// equation replaced by Σπ = 1. An error if that system is singular (no unique π).
    pub fn stationary(&self) -> Result<Vec<f64>, OperationError> {
        let n = self.states();
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(j, i)] = self.p[i][j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        for j in 0..n {
            a[(n - 1, j)] = 1.0;
        }
        let mut b = DVector::<f64>::zeros(n);
        b[n - 1] = 1.0;
        let pi = a.lu().solve(&b).ok_or(OperationError::NoStationary)?;
        let residual = (0..n)
            .map(|j| ((0..n).map(|i| pi[i] * self.p[i][j]).sum::<f64>() - pi[j]).abs())
            .fold(0.0, f64::max);
        if !residual.is_finite() || residual > 1e-9 || pi.iter().any(|&v| v < -1e-12) {
            return Err(OperationError::NoStationary);
        }
        Ok(pi.iter().map(|v| v.max(0.0)).collect())
    }

    /// Long-run fraction of time in each state: π_i m_i / Σ_k π_k m_k.
    pub fn time_fractions(&self) -> Result<Vec<f64>, OperationError> {
        let pi = self.stationary()?;
        let weighted: Vec<f64> = (0..self.states())
            .map(|i| pi[i] * self.mean_sojourn_s(i))
            .collect();
        let total: f64 = weighted.iter().sum();
        Ok(weighted.iter().map(|w| w / total).collect())
    }
}

/// Cumulative sums of a probability row, the last forced to 1 (rows sum to 1 within 1e-9).
pub fn cumulative_row(row: &[f64]) -> Vec<f64> {
    let mut acc = 0.0;
    let mut out: Vec<f64> = row
        .iter()
        .map(|p| {
            acc += p;
            acc
        })
        .collect();
    // Entries after the last positive one keep their (equal) cumulative value below 1 only
    // through rounding; force the tail to 1 so a draw never falls past the end.
    if let Some(last) = row.iter().rposition(|&p| p > 0.0) {
        for c in &mut out[last..] {
            *c = 1.0;
        }
    }
    out
}

/// Index drawn from a cumulative row: the first c_j > u, u uniform in [0, 1); zero-probability
/// entries are never drawn.
pub fn draw_index<R: Rng + ?Sized>(cumulative: &[f64], rng: &mut R) -> usize {
    let u: f64 = rng.random();
    cumulative
        .partition_point(|&c| c <= u)
        .min(cumulative.len() - 1)
}
