//! Operation: the semi-Markov model of how vehicles run over the network (seed 003 §7,
//! REFERENCE.md §9), sampled operation histories and the passage accounting they give.
//!
//! **States are routes** — node paths over the network — not nodes: a route fixes the
//! sections run and their directions, so the chain's states carry the curvature, speed and
//! load statistics that matter for wear, and transitions are only allowed where one route
//! ends at the node where the next starts.
//!
//! Stages, one file each:
//!
//! * [`crate::fleet::operation_spec`] — the `[operation]` table of fleet files (documented
//!   there; it is part of the fleet file, so it sits below this module);
//! * [`distribution`] — sojourn distributions (rand_distr) with exact means;
//! * [`kernel`] — [`SemiMarkovKernel`]: P, F_ij, stationary vector (nalgebra), long-run
//!   time fractions π_i m_i / Σ π_k m_k;
//! * [`model`] — [`OperationModel`]: routes resolved on the network, the daily service
//!   pattern with pull-out and pull-in, the rotating roster;
//! * [`history`] — per-vehicle histories, reproducible from (seed, sample, vehicle);
//! * [`accounting`] — [`PassageAccount`]: per rail passages, tonnage, type and class mix; per
//!   wheel km per section and curve class.
//!
//! Randomness enters only through the ChaCha8 streams of [`operation_rng`].

pub mod accounting;
pub mod distribution;
pub mod error;
pub mod history;
pub mod kernel;
pub mod model;

pub use crate::fleet::operation_spec::{OperationSpec, SojournSpec};
pub use accounting::{
    curve_class_label, curve_class_of, rail_of_side_a, ExposureCell, PassageAccount, RailTraffic,
    WheelSectionKm, CURVE_BANDS_M, CURVE_CLASSES,
};
pub use distribution::{gamma_function, Sojourn};
pub use error::OperationError;
pub use history::{
    operation_rng, sample_fleet, sample_vehicle, LeadingEnd, RouteVisit, SampleSettings,
    SectionRun, VehicleHistory, VisitKind,
};
pub use kernel::SemiMarkovKernel;
pub use model::{OperationModel, Route, Service, ServicePeriod, DAY_S, HOUR_S};
