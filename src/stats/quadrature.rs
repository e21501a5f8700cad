//! Quadrature weights for averaging over a sampled interval.

/// Trapezoidal weights of points `x` (increasing), normalised to sum 1: (x_{i+1} − x_{i−1})/2
/// with half intervals at the ends; a single point (or a zero span) weighs 1 each, equally.
pub fn trapezoid_weights(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let span = if n > 1 { x[n - 1] - x[0] } else { 0.0 };
    if span <= 0.0 {
        return vec![1.0 / n.max(1) as f64; n];
    }
    (0..n)
        .map(|i| {
            let before = x[i.saturating_sub(1)];
            let after = x[(i + 1).min(n - 1)];
            0.5 * (after - before) / span
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::trapezoid_weights;

    #[test]
    fn trapezoid_weights_average_a_linear_function_exactly() {
        // Unequal points on [0, 3]: the mean of f(x) = 1 + x over [0, 3] is 2.5.
        let x = [0.0, 0.7, 1.4, 2.8, 3.0];
        let w = trapezoid_weights(&x);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let mean: f64 = x.iter().zip(&w).map(|(x, w)| (1.0 + x) * w).sum();
        assert!((mean - 2.5).abs() < 1e-14, "{mean}");
        assert_eq!(trapezoid_weights(&[2.0]), [1.0]);
        assert_eq!(trapezoid_weights(&[0.0, 0.5, 1.0]), [0.25, 0.5, 0.25]);
    }
}
