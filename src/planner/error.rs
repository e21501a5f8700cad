//! Why a plan cannot start: its input files, its fleet against its models, the reference
//! operation, the trajectories' setup, the worker threads. Each message names the file or
//! the key at fault.

use std::path::{Path, PathBuf};

/// `message` prefixed with the file's name, unless it names the file already.
fn input_text(file: &Path, message: &str) -> String {
    let name = file.display().to_string();
    if message.starts_with(&name) {
        message.to_string()
    } else {
        format!("{name}: {message}")
    }
}

/// A plan that cannot start.
#[derive(Debug, thiserror::Error)]
pub enum PlannerError {
    #[error("{}", input_text(.file, .message))]
    Input { file: PathBuf, message: String },
    #[error(
        "the scenario has no vehicles simulated wheel by wheel (fleet.vehicle_series): nothing \
        to forecast"
    )]
    NoVehicles,
    #[error(
        "vehicle type {vehicle_type}: its model {model} has {model_axles} wheelsets, the fleet \
        says {fleet_axles} axles"
    )]
    AxleMismatch {
        vehicle_type: String,
        model: PathBuf,
        model_axles: usize,
        fleet_axles: u32,
    },
    #[error("reference operation sample: {0}")]
    Operation(String),
    #[error("cannot set up the wear trajectories: {0}")]
    Setup(String),
    #[error("cannot start {0} worker threads: {1}")]
    Threads(usize, String),
    /// A resumed run's finished samples do not fit the plan, or a finished record could
    /// not be kept.
    #[error("{0}")]
    Resume(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_input_error_names_its_file_once() {
        let file = Path::new("fleets/vehicles/x.toml");
        assert_eq!(
            input_text(file, "fleets/vehicles/x.toml: missing field `name`"),
            "fleets/vehicles/x.toml: missing field `name`"
        );
        assert_eq!(
            input_text(file, "no carbody mass"),
            "fleets/vehicles/x.toml: no carbody mass"
        );
    }
}
