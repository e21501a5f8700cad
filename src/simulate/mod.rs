//! The deterministic single-section wear simulation — the seeds' loop for one curve:
//! vehicle dynamics over a representative section with the current profiles → wear loads
//! (any law) → scaled step → profile update, wheel and rail on their own time scales, until a
//! mileage or tonnage is reached.
//!
//! This module composes [`crate::vehicle`] (which does not do wear) with [`crate::wear`]
//! (which does not know the dynamics):
//!
//! | piece | file |
//! |---|---|
//! | the case file (TOML) | [`case`] |
//! | the dynamics-driven `WearLoadProvider` | [`provider`] |
//! | case loading and the run | [`driver`] |
//!
//! The planner (issue 8) uses [`provider::DynamicsWearProvider`] directly with its own
//! sampled inputs; `railwear simulate CASE.toml` uses [`driver`].

pub mod case;
pub mod driver;
pub mod provider;

pub use case::{CaseError, CaseSpec, RunMode};
pub use driver::{
    prepare, rail_wear_series, wear_fastsim_options, PreparedCase, SimulateError, SimulationResult,
};
pub use provider::{
    growing_seizure_run, seizure_pressure_of, DynamicsWearProvider, FrictionState, LocalPatchModel,
    PatchPlace, PatchWear, PressureDiagnostics, ProviderCall, GROWING_EVALUATIONS,
    HIGH_PRESSURE_FACTOR,
};
