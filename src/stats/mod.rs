//! Statistics for the Monte Carlo aggregation, free of railway terms: mergeable mean and
//! variance accumulators (Welford's update, Chan et al.'s pairwise merge), exact quantiles of
//! a sample set, quadrature weights, empirical distributions, manifolds — one accumulator per
//! position of a common grid — and importance sampling of one log-normal parameter (the
//! calibration's posterior).
//!
//! Reproducibility: floating-point merges depend on their order, so callers reduce in a
//! fixed order (by sample index); then one pass, any thread count and any sharding give the
//! same bits.

pub mod empirical;
pub mod importance;
pub mod manifold;
pub mod moments;
pub mod quadrature;
pub mod quantile;

pub use empirical::{draw_empirical, empirical, EmpiricalError};
pub use manifold::Manifold;
pub use moments::MeanVariance;
pub use quadrature::trapezoid_weights;
pub use quantile::{quantile_sorted, weighted_quantile_sorted, SampleSet};
