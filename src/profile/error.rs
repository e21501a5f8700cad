//! Errors of the profile module. Every variant carries the data a user needs to find the
//! problem: the file and line for reading, the point index for geometry.

use std::path::PathBuf;

/// What went wrong with a profile curve itself (no file involved).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("a profile needs at least {min} distinct points, this one has {count}")]
    TooFewPoints { count: usize, min: usize },
    #[error("point {index} is not finite (y = {y}, z = {z})")]
    NonFinite { index: usize, y: f64, z: f64 },
    #[error("points {index} and {next} coincide; drop duplicates first")]
    Coincident { index: usize, next: usize },
    #[error("the profile crosses itself: segment {first} (points {first}–{}) intersects segment \
        {second} (points {second}–{})", first + 1, second + 1)]
    SelfIntersection { first: usize, second: usize },
    #[error(
        "wear depth at point {index} is negative ({depth_mm:.6} mm); wear only removes material"
    )]
    NegativeDepth { index: usize, depth_mm: f64 },
    #[error("wear depth at point {index} is not finite")]
    NonFiniteDepth { index: usize },
    #[error("wear depth has {got} values but the profile has {expected} points")]
    DepthLength { got: usize, expected: usize },
    #[error(
        "removing the wear folds the profile at point {index}: the depth there ({depth_mm:.4} \
        mm) exceeds what the local curvature allows; use smaller steps or more smoothing"
    )]
    Fold { index: usize, depth_mm: f64 },
    #[error(
        "the {points} points zigzag across each other laterally: the self-intersection check \
        gave up after {pairs} pairs of overlapping segments (a wheel or rail profile overlaps \
        itself only at an overhanging flange or head)"
    )]
    Convoluted { points: usize, pairs: usize },
    #[error("{what} must be positive, got {value}")]
    NonPositive { what: &'static str, value: f64 },
}

/// Why a measure could not be taken on a profile.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeasureError {
    #[error("{measure}: {reason}")]
    NotFound {
        measure: &'static str,
        reason: String,
    },
}

/// Errors from reading or writing a profile file.
#[derive(Debug, thiserror::Error)]
pub enum ProfileFileError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:{line}: {message}")]
    Syntax {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{path}: the file holds no profile points")]
    Empty { path: PathBuf },
    #[error("{path}:{line}: cannot determine the profile orientation: {reason}")]
    Orientation {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error("{path}:{line}: {source}")]
    Geometry {
        path: PathBuf,
        line: usize,
        source: GeometryError,
    },
    #[error(
        "{path}: unknown profile format (extension {extension:?}); expected .csv, .txt, .dat, \
        .prw, .prr, .whl or .ban"
    )]
    UnknownFormat { path: PathBuf, extension: String },
}
