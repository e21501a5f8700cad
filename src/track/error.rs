//! Errors of the track module. Every variant carries what a user needs to find the problem:
//! the element index and key for section files, the file, line, column and value for measured
//! irregularity files, the offending value and the allowed range with its unit.

use std::path::PathBuf;

/// A section definition (element list) that cannot be a real track.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SectionError {
    #[error("the section has no elements; give at least one [[element]]")]
    Empty,
    #[error("element {index} ({kind}): {key} = {value} must be a finite number")]
    NotFinite {
        index: usize,
        kind: &'static str,
        key: &'static str,
        value: f64,
    },
    #[error("element {index} ({kind}): length_m = {value} m must be positive")]
    NonPositiveLength {
        index: usize,
        kind: &'static str,
        value: f64,
    },
    #[error(
        "element {index} ({kind}): {key} = {value} m is tighter than the plausible minimum \
        radius of {min_m} m (the tightest tram curves); a typo?"
    )]
    RadiusTooSmall {
        index: usize,
        kind: &'static str,
        key: &'static str,
        value: f64,
        min_m: f64,
    },
    #[error(
        "element {index} ({kind}): {key} = {value} mm is outside 0..={max_mm} mm (the raise of \
        the outer rail; the largest cant in service)"
    )]
    CantOutOfRange {
        index: usize,
        kind: &'static str,
        key: &'static str,
        value: f64,
        max_mm: f64,
    },
    #[error(
        "element {index} ({kind}): {key} = {value} mm is given where the track is straight; \
        cant needs a curve to say which rail is the outer one"
    )]
    CantOnStraight {
        index: usize,
        kind: &'static str,
        key: &'static str,
        value: f64,
    },
    #[error(
        "element {index} ({kind}): {key} = {value} mm is outside 0..={max_mm} mm of plausible \
        gauge widening"
    )]
    WideningOutOfRange {
        index: usize,
        kind: &'static str,
        key: &'static str,
        value: f64,
        max_mm: f64,
    },
    #[error(
        "element {index} (transition): {key} gives curvature {value_per_km:.6} 1/km but the \
        {neighbour} element {neighbour_index} ({neighbour_kind}) has {neighbour_per_km:.6} 1/km \
        there; a transition must join its neighbours' curvature"
    )]
    TransitionMismatch {
        index: usize,
        key: &'static str,
        value_per_km: f64,
        neighbour: &'static str,
        neighbour_index: usize,
        neighbour_kind: &'static str,
        neighbour_per_km: f64,
    },
    #[error(
        "element {index} (transition): {key} = {value} mm does not join the {neighbour} \
        element {neighbour_index}, which has cant {neighbour_mm} mm there"
    )]
    TransitionCantMismatch {
        index: usize,
        key: &'static str,
        value: f64,
        neighbour: &'static str,
        neighbour_index: usize,
        neighbour_mm: f64,
    },
    #[error(
        "elements {index} and {next}: transitions {index} and {next} meet, so {key} of element \
        {index} must be given (nothing else fixes the state where they join)"
    )]
    AdjacentTransitionsUnresolved {
        index: usize,
        next: usize,
        key: &'static str,
    },
    #[error(
        "cant jumps from {before_mm} mm (element {index}, {kind}) to {after_mm} mm (element \
        {next}, {next_kind}) (signed: > 0 right rail higher); rails are continuous: put a \
        transition between them"
    )]
    CantJump {
        index: usize,
        kind: &'static str,
        next: usize,
        next_kind: &'static str,
        before_mm: f64,
        after_mm: f64,
    },
    #[error(
        "element {index} ({kind}): length_m = {value:e} m is longer than {max_m} m (1000 km, \
        about twice the longest straight track in service); a typo?"
    )]
    TooLong {
        index: usize,
        kind: &'static str,
        value: f64,
        max_m: f64,
    },
    #[error(
        "element {index} ({kind}): length_m = {length_m} m at a curvature of up to \
        {curvature_per_m} 1/m turns the track {turns:.1} full turns; at most {max_turns} are \
        plausible (a spiral loop turns once)"
    )]
    TooMuchTurning {
        index: usize,
        kind: &'static str,
        length_m: f64,
        curvature_per_m: f64,
        turns: f64,
        max_turns: f64,
    },
    #[error("{key} = {value} {unit} is outside the plausible range {min}..={max} {unit}")]
    SectionValueOutOfRange {
        key: &'static str,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    },
}

/// A distance outside the section was queried.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("distance s = {s_m} m is outside the section 0..={length_m} m")]
pub struct OutOfSection {
    pub s_m: f64,
    pub length_m: f64,
}

/// A section file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SectionFileError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Syntax { path: PathBuf, message: String },
    #[error("{path}: {source}")]
    Invalid { path: PathBuf, source: SectionError },
}

/// An irregularity model or generation set-up that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IrregularityError {
    #[error("unknown irregularity model '{name}'; known models: {known}")]
    UnknownModel { name: String, known: String },
    #[error("FRA track class {class} does not exist; classes are 1 (worst) to 6 (best)")]
    UnknownFraClass { class: u8 },
    #[error("{key} = {value} must be a positive finite number")]
    NonPositive { key: &'static str, value: f64 },
    #[error(
        "the wavelength band {min_m} m .. {max_m} m is empty: wavelength_min_m must be smaller \
        than wavelength_max_m"
    )]
    EmptyBand { min_m: f64, max_m: f64 },
    #[error("wavelength_min_m = {min_m} m is not resolved at step_m = {step_m} m: it must exceed \
        two steps ({} m, the Nyquist wavelength)", 2.0 * step_m)]
    BandAboveNyquist { min_m: f64, step_m: f64 },
    #[error("length_m = {length_m} m at step_m = {step_m} m gives {samples} samples, more than the \
        limit of {max} (keep a realisation below ~{} km at this step)",
        (*max as f64) * step_m / 1000.0)]
    TooManySamples {
        length_m: f64,
        step_m: f64,
        samples: usize,
        max: usize,
    },
}

/// A measured irregularity file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MeasuredFileError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:{line}: the header must be exactly '{expected}', found '{found}'")]
    Header {
        path: PathBuf,
        line: usize,
        expected: &'static str,
        found: String,
    },
    #[error("{path}:{line}: expected {expected} comma-separated values, found {found}")]
    FieldCount {
        path: PathBuf,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{path}:{line}: column '{column}': '{value}' is not a finite number")]
    Value {
        path: PathBuf,
        line: usize,
        column: &'static str,
        value: String,
    },
    #[error(
        "{path}:{line}: column 's_m': the step from the previous row is {found_m} m but the \
        file started with {expected_m} m; samples must be equally spaced and increasing"
    )]
    NonUniformStep {
        path: PathBuf,
        line: usize,
        expected_m: f64,
        found_m: f64,
    },
    #[error("{path}: the file holds {rows} data rows; at least {min} are needed")]
    TooFewRows {
        path: PathBuf,
        rows: usize,
        min: usize,
    },
}

/// A PSD estimate that cannot be made from the given signal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WelchError {
    #[error("Welch segments need at least {min} samples, got {got}")]
    SegmentTooShort { got: usize, min: usize },
    #[error("the signal has {samples} samples, fewer than one segment of {segment}")]
    SignalTooShort { samples: usize, segment: usize },
    #[error("step_m = {step_m} must be a positive finite number")]
    BadStep { step_m: f64 },
}
