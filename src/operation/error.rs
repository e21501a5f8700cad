//! Errors of the operation model (key paths inside the fleet file's `[operation]` table) and
//! of sampling.

use crate::network::RouteError;

/// An operation model that cannot run on the network.
#[derive(Debug, thiserror::Error)]
pub enum OperationError {
    #[error("{key} = {value}: {reason}")]
    Value {
        key: String,
        value: f64,
        reason: String,
    },
    #[error("{key}: {message}")]
    Invalid { key: String, message: String },
    #[error("{key} = \"{id}\": unknown route (known routes: {known})")]
    UnknownRoute {
        key: String,
        id: String,
        known: String,
    },
    #[error("{key} = \"{id}\": duplicate route id")]
    DuplicateRoute { key: String, id: String },
    #[error("{0}")]
    Route(#[from] RouteError),
    #[error("{key}: the row of P sums to {sum:.10}, not 1 (within 1e-9)")]
    RowSum { key: String, sum: f64 },
    #[error(
        "{key}: route \"{to}\" starts at \"{to_start}\" but route \"{from}\" ends at \
        \"{from_end}\": the network parts they need are not connected by this transition"
    )]
    Disconnected {
        key: String,
        from: String,
        from_end: String,
        to: String,
        to_start: String,
    },
    #[error(
        "the transition matrix has no unique stationary distribution (it is reducible or \
        periodic in a way that leaves πP = π singular)"
    )]
    NoStationary,
    #[error(
        "vehicle {vehicle}: no pull-in route was reached within {steps} routes after its \
        service ended (day {day})"
    )]
    NoPullIn {
        vehicle: String,
        steps: usize,
        day: u64,
    },
}
