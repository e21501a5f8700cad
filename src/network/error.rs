//! Errors of the network module. A network file error names the file and the key path inside
//! it (0-based array indices, as the track module's element indices): e.g.
//! `networks/t1.toml: section[3].to = "X": unknown node`.

use std::path::PathBuf;

use crate::profile::ProfileFileError;
use crate::track::{IrregularityError, MeasuredFileError, SectionError, SectionFileError};

/// A network file that cannot be read or is not a usable network.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct NetworkFileError {
    pub path: PathBuf,
    /// Boxed: a section error carries the element data and keeps the result small.
    pub problem: Box<NetworkError>,
}

/// What is wrong, with the key path and value.
#[derive(Debug, thiserror::Error)]
pub enum NetworkError {
    #[error("cannot read the file: {0}")]
    Io(std::io::Error),
    #[error("{0}")]
    Syntax(String),
    #[error("the network has no nodes; give at least two [[node]] tables")]
    NoNodes,
    #[error("the network has no sections; give at least one [[section]] table")]
    NoSections,
    #[error("{key} = \"{id}\": the id is empty or contains whitespace or commas")]
    BadId { key: String, id: String },
    #[error("{key} = \"{id}\": duplicate id (first used at {first_key})")]
    DuplicateId {
        key: String,
        id: String,
        first_key: String,
    },
    #[error("{key} = \"{id}\": unknown node (known nodes: {known})")]
    UnknownNode {
        key: String,
        id: String,
        known: String,
    },
    #[error(
        "{key}: the section starts and ends at node \"{node}\" (a self-loop); split it with a \
        junction node"
    )]
    SelfLoop { key: String, node: String },
    #[error("{key}: give exactly one of `geometry` and `geometry_file` (found {found})")]
    GeometrySource { key: String, found: usize },
    #[error("{key}: {source}")]
    Geometry { key: String, source: SectionError },
    #[error("{key}: {source}")]
    GeometryFile {
        key: String,
        source: Box<SectionFileError>,
    },
    #[error("{key}: the section has zero length")]
    ZeroLength { key: String },
    #[error("{key} = {value} {unit}: {reason}")]
    Value {
        key: String,
        value: f64,
        unit: &'static str,
        reason: &'static str,
    },
    #[error("{key} is missing: give it in the section or in [defaults]{default_key}")]
    Missing {
        key: String,
        default_key: &'static str,
    },
    #[error("{key} = \"{file}\": the profile file does not exist ({resolved})")]
    MissingProfile {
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
    #[error("{key} = \"{file}\": the profile is a wheel profile; rails need a rail profile")]
    WheelProfileOnRail { key: String, file: String },
    #[error("{key}: lubricator_distance_m is given but lubrication is not \"deliberate\"")]
    LubricatorWithoutLubrication { key: String },
    #[error(
        "{key}: lubrication = \"deliberate\" needs lubricator_distance_m (distance from the \
        lubricator to the section start, m)"
    )]
    LubricatorDistanceMissing { key: String },
    #[error(
        "{key}: give at most one of `irregularity`, `irregularity_spec` and \
        `irregularity_file` (found {found})"
    )]
    IrregularitySource { key: String, found: usize },
    #[error("{key} = \"{name}\": {source}")]
    Irregularity {
        key: String,
        name: String,
        source: IrregularityError,
    },
    #[error("{key}: {source}")]
    IrregularityFile {
        key: String,
        source: Box<MeasuredFileError>,
    },
    #[error(
        "{key}: the network's sections make {pieces} pieces of constant curvature with this \
        one, more than {max} (transitions are cut into pieces of at most 1 m; that many is \
        {max_km} km of transition curves)"
    )]
    TooManyPieces {
        key: String,
        pieces: f64,
        max: usize,
        max_km: f64,
    },
}

impl NetworkError {
    /// Attaches the file name.
    pub fn in_file(self, path: impl Into<PathBuf>) -> NetworkFileError {
        NetworkFileError {
            path: path.into(),
            problem: Box::new(self),
        }
    }
}

/// A route (a node path) that the network cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RouteError {
    #[error("{key}: a route needs at least two nodes")]
    TooShort { key: String },
    #[error("{key} = \"{id}\": unknown node")]
    UnknownNode { key: String, id: String },
    #[error(
        "{key}: no section joins \"{from}\" and \"{to}\" (a route through a missing section, \
        or parts of the network that are not connected)"
    )]
    NoSection {
        key: String,
        from: String,
        to: String,
    },
    #[error(
        "{key}: {count} sections join \"{from}\" and \"{to}\" ({ids}); a route must be \
        unambiguous: add a junction node to one of them"
    )]
    Ambiguous {
        key: String,
        from: String,
        to: String,
        count: usize,
        ids: String,
    },
}
