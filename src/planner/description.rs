//! The run description a forecast carries in its layout: what is sampled per Monte Carlo
//! sample and the settings worth stating, one line each, as `summary.md` prints them.
//!
//! The prose is made here, not in `report`, because the layout carries it into the shards'
//! partial files, and `railwear merge` writes the summary from those alone (without the
//! scenario); `report` sits above the planner and only prints it.

use crate::network::FrictionClass;
use crate::scenario::planner_settings::{CellSource, LoadModel, StepDepth, WheelPositions};
use crate::scenario::Scenario;

/// What the run description counts of the load cells.
pub(super) struct CellCounts {
    /// Per vehicle type: its wheel cells.
    pub wheel_cells: Vec<usize>,
    /// Distinct rail curves that are curved (straight ones do not wear quasi-statically).
    pub curved_rail_curves: usize,
}

/// The sampled inputs, one line each.
pub(super) fn sampled_inputs(scenario: &Scenario) -> Vec<String> {
    let p = &scenario.planner;
    vec![
        "operation history per sample (semi-Markov routing, sojourns, payloads)".into(),
        format!(
            "friction state per sample from the collective {}{}",
            p.friction
                .iter()
                .map(|(m, w)| format!("μ {m:.2} (p {w:.2})"))
                .collect::<Vec<_>>()
                .join(", "),
            lubricated_text(scenario)
        ),
        format!(
            "wear-coefficient factor per sample, log-normal, median 1, log-sd {}",
            p.wear_log_sd
        ),
    ]
    .into_iter()
    .chain(realisation_text(&p.loads))
    .collect()
}

/// The settings, (name, value) each.
pub(super) fn settings(scenario: &Scenario, counts: &CellCounts) -> Vec<(String, String)> {
    let p = &scenario.planner;
    vec![
        ("wear law".into(), format!("{:?}", p.wear_law)),
        ("step".into(), format!("{:?}", p.step)),
        (
            "step depth".into(),
            match p.step_depth {
                StepDepth::Raw => "the wear load's largest depth as computed".into(),
                StepDepth::Smoothed => "the largest depth removed after smoothing".into(),
            },
        ),
        (
            "smoothing of each step's depth".into(),
            format!("{:?}", p.smoothing),
        ),
        (
            "profile nodes (wheel, rail)".into(),
            format!("{}, {}", p.wheel_nodes, p.rail_nodes),
        ),
        ("grid points".into(), p.grid_points.to_string()),
        (
            "wheel positions".into(),
            match p.wheel_positions {
                WheelPositions::Each => "each position on its own loads".into(),
                WheelPositions::VehicleMean => {
                    "one profile per vehicle under the mean load of its wheels".into()
                }
            },
        ),
        (
            "contact geometry".into(),
            format!(
                "a wheelset's table is rebuilt once a wheel has moved {} × the step's \
                 depth limit",
                crate::planner::trajectory::GEOMETRY_REFRESH_FRACTION
            ),
        ),
        ("load cells".into(), cells_text(scenario, counts)),
        ("loads".into(), loads_text(&p.loads)),
        ("payload in the wear loads".into(), payload_text(scenario)),
        ("coupling".into(), coupling_text(p.rail_wheel_states)),
    ]
}

/// The summary's line on the load cells.
fn cells_text(scenario: &Scenario, counts: &CellCounts) -> String {
    format!(
        "{} wheel cells binned {} ({}), {} distinct rail curves",
        counts.wheel_cells.iter().sum::<usize>(),
        match scenario.planner.cells {
            CellSource::Network => "by curve band",
            CellSource::VirtualTrack => "by the virtual track's classes",
        },
        counts
            .wheel_cells
            .iter()
            .zip(&scenario.fleet.vehicle_types)
            .map(|(c, t)| format!("{}: {c}", t.id))
            .collect::<Vec<_>>()
            .join(", "),
        counts.curved_rail_curves
    )
}

/// The summary's line on the loads.
fn loads_text(loads: &LoadModel) -> String {
    match loads {
        LoadModel::QuasiStatic => {
            "quasi-static curving per load cell on ideal track (no irregularities); straight \
             track (R > 3000 m) without wear"
                .into()
        }
        LoadModel::TimeDomain(t) => format!(
            "time-domain run per load cell through its curve (straight {} m, clothoid {} m, \
             {} m settling on the arc, {} m wear window, samples every {} m) with the \
             irregularities of the cell's section; straight track (R > 3000 m) as one more \
             cell per rails and leading end, run on a straight",
            t.lead_in_m, t.transition_m, t.settle_m, t.window_m, t.sample_step_m
        ),
    }
}

/// The lubricated rails' values of the friction states, if the network has any.
fn lubricated_text(scenario: &Scenario) -> String {
    let lubricated = scenario
        .network
        .sections()
        .iter()
        .flat_map(|s| &s.rails)
        .any(|r| r.friction_class == FrictionClass::Lubricated);
    if !lubricated {
        return String::new();
    }
    format!(
        "; on rails of friction class \"lubricated\" the same states take μ {}",
        scenario
            .planner
            .lubricated_friction
            .iter()
            .map(|m| format!("{m:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// How wheels and rails see each other, for the run description.
fn coupling_text(rail_wheel_states: usize) -> String {
    let own = if rail_wheel_states > 1 {
        format!(
            "the own fleet's wheels at {rail_wheel_states} states of their wear (reference \
             trajectory, new to the horizon's mean distance or the first reprofiling limit, \
             weighted by their share of the axle passages)"
        )
    } else {
        "the fleet's initial wheels".to_string()
    };
    format!(
        "wheels wear against the nominal rails; rails against {own} and the other traffic's \
         wheel classes (at their mean probabilities over the horizon)"
    )
}

/// The summary's line on the payload states of the wear loads.
fn payload_text(scenario: &Scenario) -> String {
    let n = scenario.planner.payload_states;
    let per_type = scenario
        .fleet
        .vehicle_types
        .iter()
        .map(|vt| {
            let states = crate::planner::quasi_static::payload_states(vt, n)
                .iter()
                .map(|(kg, p)| format!("{kg:.0} kg (p {p:.2})"))
                .collect::<Vec<_>>()
                .join(", ");
            format!("{}: {states}", vt.id)
        })
        .collect::<Vec<_>>()
        .join("; ");
    if n == 1 {
        format!("the mean payload of each vehicle type ({per_type})")
    } else {
        format!(
            "{n} equal-probability payload states per load cell, loads weighted by their \
             probabilities ({per_type})"
        )
    }
}

/// The summary's line on the sampled irregularity realisation, if any.
fn realisation_text(loads: &LoadModel) -> Option<String> {
    match loads {
        LoadModel::QuasiStatic => None,
        LoadModel::TimeDomain(t) => Some(format!(
            "track-irregularity realisation per sample, uniform over {} realisations of each \
             section's irregularity model (the same index on every section)",
            t.realisations
        )),
    }
}
