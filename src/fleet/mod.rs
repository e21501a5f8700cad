//! The fleet: vehicle types (referring to their dynamics model files), vehicles with the
//! initial profile and diameter of every wheel, wheel-profile classes with the probabilities
//! p_j of traffic not simulated wheel by wheel (seed 003 §7), the payload distribution, and
//! the reprofiling policy (EN 15313 limits by diameter per seed 002 Fig. 7, operator limits,
//! turning loss, scrap diameter).
//!
//! Stages, one file each:
//!
//! * [`spec`] — the fleet file format (TOML; documented there);
//! * [`model`] — [`Fleet`]: validation with errors naming the file and key path, SI values;
//! * [`payload`] — load-factor distributions;
//! * [`reprofiling`] — limits, turning and scrap;
//! * [`campaign`] — wheel measurement campaigns and the fleet at its latest measurement.
//!
//! * [`operation_spec`] — the operation model as the fleet file writes it (`[operation]`),
//!   which the operation module resolves against the network.

pub mod campaign;
pub mod error;
pub mod model;
pub mod operation_spec;
pub mod payload;
pub mod reprofiling;
pub mod spec;

pub use error::{FleetError, FleetFileError};
pub use model::{
    ClassVariation, Fleet, InitialProfile, OtherTraffic, Payload, Vehicle, VehicleType, Wheel,
    WheelClass,
};
pub use payload::{LoadFactor, LoadFactorSpec};
pub use reprofiling::{
    en15313_limits, LimitBreach, ReprofilingPolicy, TurningOutcome, WheelLimits,
};
pub use spec::VehicleSide;
