//! Errors of the vehicle module: a vehicle file that cannot be used ([`VehicleError`], naming
//! the file, the key and the value) and a run that cannot go on ([`DynamicsError`], naming the
//! distance along the section where it stopped and why).

use std::path::PathBuf;

use crate::contact::{ContactError, Side};

/// A vehicle file (or vehicle data) that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    #[error("{file}: cannot read the file: {message}")]
    Io { file: PathBuf, message: String },
    #[error("{file}: {message}")]
    Syntax { file: PathBuf, message: String },
    #[error("{file}: {key} is missing: {what}")]
    Missing {
        file: PathBuf,
        key: String,
        what: &'static str,
    },
    #[error("{file}: {key} = {value} is invalid: {requirement}")]
    Invalid {
        file: PathBuf,
        key: String,
        value: String,
        requirement: String,
    },
    #[error(
        "{file}: {key} names the body {name:?}, which the file does not define (bodies: {known})"
    )]
    UnknownBody {
        file: PathBuf,
        key: String,
        name: String,
        known: String,
    },
    #[error(
        "{file}: the bodies are not all connected by suspension elements: {{{first}}} is not \
            joined to {{{rest}}}"
    )]
    Unconnected {
        file: PathBuf,
        first: String,
        rest: String,
    },
    #[error("{file}: {key}: cannot use the wheel profile {path:?}: {message}")]
    Profile {
        file: PathBuf,
        key: String,
        path: String,
        message: String,
    },
    #[error(
        "{file}: body {body:?} rests on nothing: give it a suspension element with vertical \
            stiffness (stiffness_kn_per_m.z > 0) that lists it first in `between`"
    )]
    NoSupport { file: PathBuf, body: String },
    #[error(
        "{file}: the vertical load path loops through {bodies}: every body must rest on bodies \
        nearer the wheelsets"
    )]
    SupportCycle { file: PathBuf, bodies: String },
}

/// Why a dynamics run or a curving solve stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    #[error(
        "derailment by flange climb at {distance_m:.2} m: wheelset {wheelset} ({name}), {side} \
            wheel climbed {climb_mm:.1} mm up its flange; Y/Q = {y_over_q:.2} (Nadal limit \
            {nadal_limit:.2})"
    )]
    FlangeClimb {
        distance_m: f64,
        wheelset: usize,
        name: String,
        side: Side,
        climb_mm: f64,
        y_over_q: f64,
        nadal_limit: f64,
    },
    #[error(
        "wheel unloading at {distance_m:.2} m: wheelset {wheelset} ({name}), {side} wheel carries \
            {q_n:.0} N (static {static_n:.0} N)"
    )]
    WheelLift {
        distance_m: f64,
        wheelset: usize,
        name: String,
        side: Side,
        q_n: f64,
        static_n: f64,
    },
    #[error("the run diverged at {distance_m:.2} m: {reason}")]
    Diverged { distance_m: f64, reason: String },
    #[error("contact at wheelset {wheelset} ({name}){}: {source}", where_on_track(*.distance_m))]
    Contact {
        distance_m: f64,
        wheelset: usize,
        name: String,
        source: ContactError,
    },
    #[error("{what} = {value} is invalid: {requirement}")]
    Setting {
        what: &'static str,
        value: f64,
        requirement: &'static str,
    },
    #[error(
        "the section ({length_m:.1} m) is too short: the vehicle needs {needed_m:.1} m between its \
            first and last body plus the run"
    )]
    SectionTooShort { length_m: f64, needed_m: f64 },
    #[error("the section could not be built: {0}")]
    Section(String),
    #[error(
        "steady curving did not converge after {iterations} iterations (residual \
        {residual:.3e} of the weight scale)"
    )]
    NoEquilibrium { iterations: usize, residual: f64 },
    #[error(
        "the time-domain run stopped after its budget of {steps} integration steps, \
        {distance_m:.1} m into the section"
    )]
    StepBudget { steps: u64, distance_m: f64 },
}

impl DynamicsError {
    /// A setting error for a value that must be positive and finite.
    pub(crate) fn positive(what: &'static str, value: f64) -> Result<(), DynamicsError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(DynamicsError::Setting {
                what,
                value,
                requirement: "must be positive and finite",
            })
        }
    }
}

/// " at x m" for a contact error during a run; a table built before the run has no distance
/// (NaN) and says so.
fn where_on_track(distance_m: f64) -> String {
    if distance_m.is_finite() {
        format!(" at {distance_m:.2} m")
    } else {
        " while building its contact table".to_string()
    }
}
