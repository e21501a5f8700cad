//! The closed set of the planner's deterministic cores: what turns a vehicle's current wheel
//! profiles, its rails and a load cell into wear loads. The trajectories hold one
//! ([`crate::planner::trajectory`]); the scenario's `[planner] loads` picks which
//! ([`crate::scenario::planner_settings::LoadModel`]).
//!
//! * [`QuasiStaticCore`]: steady curving on ideal track (Newton, warm-started).
//! * [`TimeDomainCore`]: a time-domain run through the cell's curve with an irregularity
//!   realisation.

use crate::contact::ProfileId;
use crate::planner::quasi_static::{CellLoads, CurveCase, QuasiStaticCore};
use crate::planner::record::ConvergedByStage;
use crate::planner::time_domain::TimeDomainCore;
use crate::profile::Profile;
use crate::vehicle::curving::WarmStart;
use crate::vehicle::setup::Rails;
use crate::wear::EvolutionError;

/// A planner core.
#[derive(Debug)]
pub enum LoadCore<'a> {
    QuasiStatic(QuasiStaticCore<'a>),
    TimeDomain(TimeDomainCore<'a>),
}

impl LoadCore<'_> {
    /// The loads of one cell, the contact tables built on `geometry` and the wear placed on
    /// the nodes of `wheels` (fleet order). `allow_settling` and `start` steer the
    /// quasi-static Newton solve ([`QuasiStaticCore::loads_on_geometry`]); a time-domain
    /// run starts centred on its cell track and needs neither.
    pub fn loads_on_geometry(
        &mut self,
        wheels: &[Profile],
        geometry: &[Profile],
        rails: &Rails,
        case: &CurveCase,
        allow_settling: bool,
        start: Option<&WarmStart>,
    ) -> Result<CellLoads, EvolutionError> {
        match self {
            LoadCore::QuasiStatic(core) => {
                core.loads_on_geometry(wheels, geometry, rails, case, allow_settling, start)
            }
            LoadCore::TimeDomain(core) => core.loads_on_geometry(wheels, geometry, rails, case),
        }
    }

    /// One continuation step: the equilibrium on `geometry` and `rails` from `start` alone
    /// ([`QuasiStaticCore::follow_on_geometry`]); `None` for a time-domain core, which has
    /// no equilibrium to follow.
    pub fn follow_on_geometry(
        &mut self,
        geometry: &[Profile],
        rails: &Rails,
        case: &CurveCase,
        start: &WarmStart,
    ) -> Option<Result<WarmStart, EvolutionError>> {
        match self {
            LoadCore::QuasiStatic(core) => {
                Some(core.follow_on_geometry(geometry, rails, case, start))
            }
            LoadCore::TimeDomain(_) => None,
        }
    }

    /// Whether a failed evaluation may succeed when retried with a settling run (Newton's
    /// stalls); a time-domain run is deterministic, so its retry would fail again.
    pub fn can_settle(&self) -> bool {
        matches!(self, LoadCore::QuasiStatic(_))
    }

    /// Largest equilibrium residual accepted so far (0 for time-domain runs).
    pub fn worst_residual(&self) -> f64 {
        match self {
            LoadCore::QuasiStatic(core) => core.worst_residual,
            LoadCore::TimeDomain(_) => 0.0,
        }
    }

    /// Converged solves so far, by stage (none for time-domain runs).
    pub fn converged(&self) -> ConvergedByStage {
        match self {
            LoadCore::QuasiStatic(core) => core.converged,
            LoadCore::TimeDomain(_) => ConvergedByStage::default(),
        }
    }

    /// Drops the contact tables not built on `wheels`.
    pub fn retain_tables(&mut self, wheels: &[ProfileId]) {
        match self {
            LoadCore::QuasiStatic(core) => core.cache.retain_wheels(wheels),
            LoadCore::TimeDomain(core) => core.retain_tables(wheels),
        }
    }

    /// Drops every contact table.
    pub fn clear_tables(&mut self) {
        match self {
            LoadCore::QuasiStatic(core) => core.cache.clear(),
            LoadCore::TimeDomain(core) => core.retain_tables(&[]),
        }
    }
}
