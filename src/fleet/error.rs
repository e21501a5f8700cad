//! Errors of fleet files: the file, the key path (0-based indices) and the value.

use std::path::PathBuf;

use crate::profile::ProfileFileError;

/// A fleet file that cannot be read or is not a usable fleet.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct FleetFileError {
    pub path: PathBuf,
    pub problem: FleetError,
}

/// What is wrong, with the key path and value.
#[derive(Debug, thiserror::Error)]
pub enum FleetError {
    #[error("cannot read the file: {0}")]
    Io(std::io::Error),
    #[error("{0}")]
    Syntax(String),
    #[error("{key} = \"{id}\": the id is empty or contains whitespace or commas")]
    BadId { key: String, id: String },
    #[error("{key} = \"{id}\": duplicate id (first used at {first_key})")]
    DuplicateId {
        key: String,
        id: String,
        first_key: String,
    },
    #[error("{key} = \"{id}\": unknown {what} (known: {known})")]
    Unknown {
        key: String,
        id: String,
        what: &'static str,
        known: String,
    },
    #[error("{key} = {value} {unit}: {reason}")]
    Value {
        key: String,
        value: f64,
        unit: &'static str,
        reason: String,
    },
    #[error("{key} = \"{file}\": the file does not exist ({resolved})")]
    MissingFile {
        key: String,
        file: String,
        resolved: PathBuf,
    },
    #[error("{key} = \"{file}\": {source}")]
    BadProfile {
        key: String,
        file: String,
        source: Box<ProfileFileError>,
    },
    #[error("{key} = \"{file}\": the profile is a rail profile; wheels need a wheel profile")]
    RailProfileOnWheel { key: String, file: String },
    #[error("{key}: {message}")]
    Invalid { key: String, message: String },
    #[error("{key}: probabilities sum to {sum}, not 1 (within 1e-9)")]
    ProbabilitySum { key: String, sum: f64 },
}

impl FleetError {
    pub fn in_file(self, path: impl Into<PathBuf>) -> FleetFileError {
        FleetFileError {
            path: path.into(),
            problem: self,
        }
    }

    pub(crate) fn value(
        key: impl Into<String>,
        value: f64,
        unit: &'static str,
        reason: impl Into<String>,
    ) -> Self {
        FleetError::Value {
            key: key.into(),
            value,
            unit,
            reason: reason.into(),
        }
    }

    pub(crate) fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        FleetError::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }
}
