//! railwear: network-level Monte Carlo forecasts of railway wheel and rail profile wear.
//!
//! The library is organised as one module per stage of the pipeline (see `DESIGN.md`
//! in the shared design notes): [`profile`] owns the 2-D wheel and rail curves, [`contact`]
//! the wheel–rail contact, [`wear`] the wear laws and profile evolution, [`track`] section
//! geometry and track irregularities, [`network`] the railway network graph and statistical
//! virtual tracks, [`fleet`] vehicles, wheel classes and reprofiling, [`operation`] the
//! semi-Markov operation model, histories and passage accounting, [`scenario`] ties a
//! network, a fleet and run settings together, [`simulate`] runs one section's wear loop,
//! [`planner`] the fleet forecast, [`validate`] the field validation against the seeds'
//! measurements, [`calibrate`] the wear coefficient fitted to a fleet's own measurement
//! campaigns, [`report`] draws and writes results, [`cli`] maps the command line onto the
//! library.
//!
//! Cargo features: `report` (tables with polars, plots with plotters) and `cli` (the
//! binary; implies `report`) are on by default; without them the library is the physics
//! and the planner alone.

pub mod calibrate;
#[cfg(feature = "cli")]
pub mod cli;
pub mod contact;
pub mod fleet;
pub mod network;
pub mod operation;
pub mod planner;
pub mod profile;
pub mod progress;
#[cfg(feature = "report")]
pub mod report;
pub mod scenario;
pub mod simulate;
pub mod stats;
pub mod track;
pub mod units;
pub mod validate;
pub mod vehicle;
pub mod wear;
