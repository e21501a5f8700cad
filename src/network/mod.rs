//! The railway network: nodes and sections in a petgraph directed graph, loaded from network
//! files and validated, and the statistical virtual track derived from it and its traffic.
//!
//! Stages, one file each:
//!
//! * [`spec`] — the network file format (TOML, units in the keys; documented there);
//! * [`graph`] — [`Network`]: validation with errors naming the file and key path, SI values,
//!   the directed graph (two edges per section, one per direction), routes as node paths;
//! * [`layout`] — plan coordinates of the whole network for drawing;
//! * [`pieces`] — sections cut into constant-curvature pieces for traffic statistics;
//! * [`virtual_track`] — traffic-weighted classes in the form of seed 002 Table 1, with the
//!   error of the virtual track against the full network.
//!
//! Section geometry and irregularity models are the track module's (`railwear::track`); the
//! network only places sections between nodes and adds rails, lubrication, steel and speed.

pub mod error;
pub mod graph;
pub mod layout;
pub mod pieces;
pub mod spec;
pub mod virtual_track;

pub use error::{NetworkError, NetworkFileError, RouteError};
pub use graph::{
    Direction, IrregularitySource, Lubrication, Network, Node, Rail, RailSide, TrackSection,
    TrackUse, Traversal,
};
pub use layout::{plan_layout, PlanLayout, SectionPlan};
pub use pieces::{section_pieces, Piece};
pub use spec::{FrictionClass, NetworkSpec, NodeKind, RailSteel, TrackLayout};
pub use virtual_track::{
    virtual_track, StatisticComparison, VirtualTrack, VirtualTrackClass, VirtualTrackError,
    VirtualTrackOptions,
};
