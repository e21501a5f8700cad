//! The wear core: wear laws, the wear of a patch strip by strip, its distribution onto the
//! wheel and rail profiles, integration along a run, step scaling, profile update and the
//! evolution drivers (seed 000 eq. 1–12, seed 001 §2.3 and §4.5–4.6, seed 002 §5, seed 003
//! §3 and §5, seed 004 §2).
//!
//! The wear core does not know the vehicle dynamics: it works from contact patches (the
//! contact module's local or global solutions), so that contact histories from other tools
//! serve as well ([`history`]).
//!
//! Units: SI (m, Pa, N, m/s). Depths are positive where material is removed. Wheel loads are
//! depth per metre run, rail loads depth per axle passage.

pub mod accumulate;
pub mod evolution;
pub mod history;
pub mod law;
pub mod load;
pub mod patch;
pub mod step;
pub mod step_control;
pub mod step_error;
pub mod update;

pub use evolution::{
    evolve_combined, evolve_rail, evolve_wheel, EvolutionError, EvolutionSettings, PairLoads,
    Snapshot, WearLoadProvider,
};
pub use law::{Lubrication, WearLaw};
pub use load::{LoadBasis, WearGrid, WearLoad};
pub use step::{StepDepth, StepEstimate, StepStrategy};
pub use update::Smoothing;
