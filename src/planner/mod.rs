//! The Monte Carlo planner: the sample plan and its random streams, shards, and (with the
//! operation and vehicle layers) the deterministic-core calls per sample.
//!
//! This module is being built up in stages; today it holds the reproducibility machinery
//! that every other part relies on: per-sample streams ([`seeds`]) and shards ([`shard`]).

pub mod cells;
pub mod engine;
pub mod quasi_static;
pub mod record;
pub mod sample;
pub mod seeds;
pub mod settings;
pub mod shard;
pub mod trajectory;

pub use seeds::{sample_rng, Purpose};
pub use shard::Shard;
