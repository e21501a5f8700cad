//! The Monte Carlo planner (seed 003 §7): sample operation histories, friction states and
//! wear-coefficient factors; drive the deterministic core (steady curving → contact → wear
//! law → profile update) through shared reference trajectories; aggregate the sampled wheel
//! and rail profiles and maintenance measures into manifolds and distributions.
//!
//! | stage | file |
//! |---|---|
//! | `[planner]` settings of a scenario | [`settings`] |
//! | load cells from a reference operation sample | [`cells`] |
//! | wear loads of one cell (steady curving) | [`quasi_static`] |
//! | reference wheel/rail trajectories = the wear-load cache | [`trajectory`] |
//! | the own fleet's wheel states the rails wear against | [`rail_wheels`] |
//! | measured wheels joined to their design's reference trajectory | [`join`] |
//! | the reference wheel read alone (`wheel-states`, validate's wheel sites) | [`reference`] |
//! | one Monte Carlo sample | [`sample`] |
//! | the run: layout, rayon over samples, shards | [`engine`] |
//! | per-sample records (the partial accumulators) | [`record`] |
//! | shard files and merge | [`partial`] |
//! | checkpoints of finished samples (`--resume`) | [`checkpoint`] |
//! | folding records into manifolds and distributions | [`aggregate`] |
//! | the reprofiling-interval study | [`study`] |
//! | the numerical error from a coarse/fine pair of runs | [`step_check`] |
//! | wear check of the virtual track against the full network | [`virtual_check`] |
//! | per-sample random streams, shards | [`seeds`], [`shard`] |

pub mod aggregate;
pub mod build;
pub mod cells;
pub mod checkpoint;
pub mod description;
pub mod engine;
pub mod error;
pub mod join;
pub mod load_cells;
pub mod load_core;
pub mod numerical_error;
pub mod options;
pub mod partial;
pub mod prepare;
pub mod prewarm;
pub mod quasi_static;
pub mod rail_wheels;
pub mod record;
pub mod reference;
pub mod sample;
pub mod seeds;
pub mod shard;
pub mod step_check;
pub mod study;
pub mod time_domain;
pub mod trajectory;
pub mod virtual_check;
pub mod wheel_layout;

pub use aggregate::{FoldError, Forecast};
pub use partial::{
    merge_results, read_and_merge, read_partial, write_partial, MergeError, PartialError,
    ShardFilesError,
};
pub use seeds::{sample_rng, Purpose};
pub use shard::Shard;
