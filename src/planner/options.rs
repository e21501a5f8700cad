//! How to run a plan: samples, seed, threads, shard, time limit, and who is told of the
//! progress.

use crate::planner::shard::Shard;
use crate::progress::SharedProgress;

/// How to run a plan.
#[derive(Debug, Clone)]
pub struct PlanOptions {
    pub samples: u32,
    pub seed: u64,
    /// Worker threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
    pub shard: Shard,
    pub max_minutes: Option<f64>,
    /// Told of each sample done and of the reference trajectories' extension.
    pub progress: SharedProgress,
}
