//! Everything a plan builds before its samples run ([`Prepared`]): the layout of wheels and
//! rails ([`crate::planner::wheel_layout`]), the reference operation sample, the load cells
//! with their rails and curves ([`crate::planner::load_cells`]) and the run's facts
//! ([`crate::planner::description`]). Fixed by the scenario and the seed, so every shard
//! prepares the same.

use crate::operation::SampleSettings;
use crate::planner::cells::REFERENCE_SAMPLE;
use crate::planner::description::{self, CellCounts};
use crate::planner::error::PlannerError;
use crate::planner::load_cells::{
    rail_layout, rail_wheel_sets, wheel_cell_specs, RailLayout, RailWheelSets, WeightedCellSpec,
};
use crate::planner::options::PlanOptions;
use crate::planner::record::{PlanLayout, ProfileGrid};
use crate::planner::wheel_layout::{
    set_grids, start_sets, vehicle_models, wheel_classes, StartSets, VehicleModels,
};
use crate::profile::io::ProfileCache;
use crate::scenario::Scenario;

/// Everything built before the samples run.
pub(super) struct Prepared {
    pub(super) layout: PlanLayout,
    pub(super) vehicles: VehicleModels,
    pub(super) starts: StartSets,
    /// Per start set, per wheel: its grid.
    pub(super) set_grids: Vec<Vec<ProfileGrid>>,
    /// Per vehicle, per wheel: its wheel position class.
    pub(super) wheel_class: Vec<Vec<usize>>,
    /// Per vehicle type: its wheel cells.
    pub(super) wheel_cells: Vec<Vec<WeightedCellSpec>>,
    pub(super) rail_wheel_sets: RailWheelSets,
    pub(super) rails: RailLayout,
    /// The reference operation sample's histories (cell shares, pre-extension targets).
    pub(super) reference: Vec<crate::operation::VehicleHistory>,
}

/// The layout, the load cells and the reference operation of a plan (see the module docs).
pub(super) fn prepare(
    scenario: &Scenario,
    options: &PlanOptions,
) -> Result<Prepared, PlannerError> {
    if scenario.fleet.vehicles.is_empty() {
        return Err(PlannerError::NoVehicles);
    }
    let mut files = ProfileCache::new();
    let vehicles = vehicle_models(scenario)?;
    let starts = start_sets(scenario, &mut files)?;
    let set_grids = set_grids(scenario, &starts)?;
    let classes = wheel_classes(scenario, &starts, &set_grids);
    let reference = scenario
        .sample_operation(SampleSettings {
            seed: options.seed,
            sample: REFERENCE_SAMPLE,
            horizon_days: scenario.run.horizon_days,
        })
        .map_err(|e| PlannerError::Operation(e.to_string()))?
        .histories;
    let wheel_cells = wheel_cell_specs(scenario, &reference, &mut files)?;
    let rail_wheel_sets = rail_wheel_sets(scenario, &mut files, &starts.sets)?;
    let mut rails = rail_layout(
        scenario,
        &reference,
        &mut files,
        &starts.turned_set,
        &rail_wheel_sets,
    )?;
    let counts = CellCounts {
        wheel_cells: wheel_cells.iter().map(Vec::len).collect(),
        curved_rail_curves: rails
            .specs
            .iter()
            .filter(|s| s.cell.radius_m.is_some())
            .count(),
    };
    let layout = PlanLayout {
        scenario: scenario.name.clone(),
        scenario_file: scenario.source.display().to_string(),
        seed: options.seed,
        samples: options.samples,
        horizon_days: scenario.run.horizon_days as f64,
        snapshot_days: scenario.planner.snapshot_days.clone(),
        wheel_classes: classes.classes,
        rails: std::mem::take(&mut rails.rails),
        vehicles: classes.vehicles,
        facts: description::run_facts(scenario, &counts),
    };
    Ok(Prepared {
        layout,
        vehicles,
        starts,
        set_grids,
        wheel_class: classes.wheel_class,
        wheel_cells,
        rail_wheel_sets,
        rails,
        reference,
    })
}
