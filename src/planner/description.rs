//! The run's facts a forecast carries in its layout ([`RunFacts`]): what is sampled per
//! Monte Carlo sample and the settings worth stating, gathered from the scenario and the
//! prepared load cells. `report` words them ([`crate::report::run_description`]); they travel
//! with the layout into the shards' partial files, so `railwear merge` states them without
//! the scenario.

use crate::network::FrictionClass;
use crate::planner::record::{RunFacts, TimeDomainFacts};
use crate::scenario::planner_settings::{CellSource, LoadModel, StepDepth, WheelPositions};
use crate::scenario::Scenario;

/// What the run description counts of the load cells.
pub(super) struct CellCounts {
    /// Per vehicle type: its wheel cells.
    pub wheel_cells: Vec<usize>,
    /// Distinct rail curves that are curved (straight ones do not wear quasi-statically).
    pub curved_rail_curves: usize,
}

/// The facts of a run of `scenario` with load cells `counts`.
pub(super) fn run_facts(scenario: &Scenario, counts: &CellCounts) -> RunFacts {
    let p = &scenario.planner;
    let types = &scenario.fleet.vehicle_types;
    RunFacts {
        friction: p.friction.clone(),
        lubricated_friction: has_lubricated_rails(scenario).then(|| p.lubricated_friction.clone()),
        wear_log_sd: p.wear_log_sd,
        wear_median: p.wear_median,
        wear_law: format!("{:?}", p.wear_law),
        step: format!("{:?}", p.step),
        smoothing: format!("{:?}", p.smoothing),
        step_depth_smoothed: matches!(p.step_depth, StepDepth::Smoothed),
        wheel_nodes: p.wheel_nodes,
        rail_nodes: p.rail_nodes,
        grid_points: p.grid_points,
        vehicle_mean_positions: matches!(p.wheel_positions, WheelPositions::VehicleMean),
        wheel_cells: types
            .iter()
            .zip(&counts.wheel_cells)
            .map(|(t, &n)| (t.id.clone(), n))
            .collect(),
        cells_on_virtual_track: matches!(p.cells, CellSource::VirtualTrack),
        curved_rail_curves: counts.curved_rail_curves,
        time_domain: match p.loads {
            LoadModel::QuasiStatic => None,
            LoadModel::TimeDomain(t) => Some(TimeDomainFacts {
                lead_in_m: t.lead_in_m,
                transition_m: t.transition_m,
                settle_m: t.settle_m,
                window_m: t.window_m,
                sample_step_m: t.sample_step_m,
                realisations: t.realisations,
            }),
        },
        payload_states: p.payload_states,
        payloads: types
            .iter()
            .map(|vt| {
                let states = crate::planner::quasi_static::payload_states(vt, p.payload_states);
                (vt.id.clone(), states)
            })
            .collect(),
        rail_wheel_states: p.rail_wheel_states,
    }
}

/// Whether any rail of the network is of friction class "lubricated".
fn has_lubricated_rails(scenario: &Scenario) -> bool {
    scenario
        .network
        .sections()
        .iter()
        .flat_map(|s| &s.rails)
        .any(|r| r.friction_class == FrictionClass::Lubricated)
}
