//! Exact quantiles of a finite sample set. A Monte Carlo forecast holds at most a few thousand
//! samples per quantity, so keeping the values is cheap and makes merges exact and
//! order-independent (a union of multisets), unlike a sketch.

use serde::{Deserialize, Serialize};

/// Quantile `p` ∈ [0, 1] of sorted values by linear interpolation between order statistics
/// (Hyndman & Fan 1996, definition 7, the default of R and NumPy). NaN when empty.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// Quantile `p` of weighted values sorted increasing (`values[i]` with weight
/// `weights[i]`, the weights summing to `total`): the smallest value whose cumulative
/// weight reaches p·total. NaN when empty.
pub fn weighted_quantile_sorted(values: &[f64], weights: &[f64], total: f64, p: f64) -> f64 {
    let mut cumulative = 0.0;
    for (x, w) in values.iter().zip(weights) {
        cumulative += w;
        if cumulative >= p * total {
            return *x;
        }
    }
    values.last().copied().unwrap_or(f64::NAN)
}

/// A multiset of values with exact quantiles; merging is a union.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SampleSet {
    values: Vec<f64>,
    sorted: bool,
}

impl SampleSet {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn push(&mut self, x: f64) {
        self.values.push(x);
        self.sorted = false;
    }

    pub fn merge(&mut self, other: &SampleSet) {
        self.values.extend_from_slice(&other.values);
        self.sorted = false;
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    fn sort(&mut self) {
        if !self.sorted {
            self.values.sort_by(f64::total_cmp);
            self.sorted = true;
        }
    }

    /// Quantile `p` (definition 7); sorting once makes later calls O(1).
    pub fn quantile(&mut self, p: f64) -> f64 {
        self.sort();
        quantile_sorted(&self.values, p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn definition_7_on_a_known_set() {
        // R: quantile(c(1,2,3,4,5,6,7,8,9,10), c(0.05, 0.5, 0.95)) = 1.45, 5.5, 9.55.
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert!((quantile_sorted(&v, 0.05) - 1.45).abs() < 1e-12);
        assert!((quantile_sorted(&v, 0.5) - 5.5).abs() < 1e-12);
        assert!((quantile_sorted(&v, 0.95) - 9.55).abs() < 1e-12);
    }

    #[test]
    fn merge_order_does_not_matter() {
        let mut a = SampleSet::new();
        let mut b = SampleSet::new();
        (0..50).for_each(|i| a.push(i as f64));
        (50..100).for_each(|i| b.push(i as f64));
        let mut ab = a.clone();
        ab.merge(&b);
        let mut ba = b.clone();
        ba.merge(&a);
        for p in [0.05, 0.5, 0.95] {
            assert_eq!(ab.quantile(p).to_bits(), ba.quantile(p).to_bits());
        }
    }
}
