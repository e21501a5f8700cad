//! The Monte Carlo planner: the sample plan and its random streams, shards, and (with the
//! operation and vehicle layers) the deterministic-core calls per sample.
//!
//! This module is being built up in stages; today it holds the reproducibility machinery
//! that every other part relies on: per-sample streams ([`seeds`]) and shards ([`shard`]).

pub mod aggregate;
pub mod partial;
pub mod record;
pub mod seeds;
pub mod shard;

pub use aggregate::{FoldError, Forecast};
pub use partial::{
    merge_results, read_and_merge, read_partial, write_partial, MergeError, PartialError,
    ShardFilesError,
};
pub use seeds::{sample_rng, Purpose};
pub use shard::Shard;
