//! The run description of `summary.md`, worded from the facts a forecast's layout carries
//! ([`RunFacts`], gathered by [`crate::planner::description`]): what is sampled per Monte
//! Carlo sample, one line each, and the settings worth stating, (name, value) each.

use crate::planner::record::{RunFacts, TimeDomainFacts};

/// The sampled inputs, one line each.
pub fn sampled_inputs(f: &RunFacts) -> Vec<String> {
    vec![
        "operation history per sample (semi-Markov routing, sojourns, payloads)".into(),
        format!(
            "friction state per sample from the collective {}{}",
            f.friction
                .iter()
                .map(|(m, w)| format!("μ {m:.2} (p {w:.2})"))
                .collect::<Vec<_>>()
                .join(", "),
            lubricated_text(f)
        ),
        format!(
            "wear-coefficient factor per sample, log-normal, median {}, log-sd {}",
            f.wear_median, f.wear_log_sd
        ),
    ]
    .into_iter()
    .chain(f.time_domain.as_ref().map(realisation_text))
    .collect()
}

/// The settings, (name, value) each.
pub fn settings(f: &RunFacts) -> Vec<(String, String)> {
    vec![
        ("wear law".into(), f.wear_law.clone()),
        ("step".into(), f.step.clone()),
        (
            "step depth".into(),
            if f.step_depth_smoothed {
                "the largest depth removed after smoothing".into()
            } else {
                "the wear load's largest depth as computed".into()
            },
        ),
        ("smoothing of each step's depth".into(), f.smoothing.clone()),
        (
            "profile nodes (wheel, rail)".into(),
            format!("{}, {}", f.wheel_nodes, f.rail_nodes),
        ),
        ("grid points".into(), f.grid_points.to_string()),
        (
            "wheel positions".into(),
            if f.vehicle_mean_positions {
                "one profile per vehicle under the mean load of its wheels".into()
            } else {
                "each position on its own loads".into()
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
        ("load cells".into(), cells_text(f)),
        ("loads".into(), loads_text(f.time_domain.as_ref())),
        ("payload in the wear loads".into(), payload_text(f)),
        ("coupling".into(), coupling_text(f.rail_wheel_states)),
    ]
}

/// The summary's line on the load cells.
fn cells_text(f: &RunFacts) -> String {
    format!(
        "{} wheel cells binned {} ({}), {} distinct rail curves",
        f.wheel_cells.iter().map(|c| c.1).sum::<usize>(),
        if f.cells_on_virtual_track {
            "by the virtual track's classes"
        } else {
            "by curve band"
        },
        f.wheel_cells
            .iter()
            .map(|(id, c)| format!("{id}: {c}"))
            .collect::<Vec<_>>()
            .join(", "),
        f.curved_rail_curves
    )
}

/// The summary's line on the loads.
fn loads_text(time_domain: Option<&TimeDomainFacts>) -> String {
    match time_domain {
        None => "quasi-static curving per load cell on ideal track (no irregularities); \
                 straight track (R > 3000 m) without wear"
            .into(),
        Some(t) => format!(
            "time-domain run per load cell through its curve (straight {} m, clothoid {} m, \
             {} m settling on the arc, {} m wear window, samples every {} m) with the \
             irregularities of the cell's section; straight track (R > 3000 m) as one more \
             cell per rails and leading end, run on a straight",
            t.lead_in_m, t.transition_m, t.settle_m, t.window_m, t.sample_step_m
        ),
    }
}

/// The lubricated rails' values of the friction states, if the network has any.
fn lubricated_text(f: &RunFacts) -> String {
    let Some(values) = &f.lubricated_friction else {
        return String::new();
    };
    format!(
        "; on rails of friction class \"lubricated\" the same states take μ {}",
        values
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
fn payload_text(f: &RunFacts) -> String {
    let n = f.payload_states;
    let per_type = f
        .payloads
        .iter()
        .map(|(id, states)| {
            let states = states
                .iter()
                .map(|(kg, p)| format!("{kg:.0} kg (p {p:.2})"))
                .collect::<Vec<_>>()
                .join(", ");
            format!("{id}: {states}")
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

/// The summary's line on the sampled irregularity realisation.
fn realisation_text(t: &TimeDomainFacts) -> String {
    format!(
        "track-irregularity realisation per sample, uniform over {} realisations of each \
         section's irregularity model (the same index on every section)",
        t.realisations
    )
}
