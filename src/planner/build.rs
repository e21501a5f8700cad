//! Building a plan's wear trajectories from its prepared layout: one wheel trajectory per
//! (start set, load state) over its vehicle type's wheel cells, one rail trajectory per
//! (distinct rail curve, load state) under its traffic mix, and the deterministic core each
//! runs on (quasi-static or time-domain, [`crate::planner::load_core`]).
//!
//! The rails run against the own fleet's wheel states ([`crate::planner::rail_wheels`]),
//! found from the wheel trajectories before any rail is built, and the other traffic's
//! wheel classes.

use std::sync::Mutex;

use crate::operation::LeadingEnd;
use crate::planner::error::PlannerError;
use crate::planner::load_cells::RailSpec;
use crate::planner::load_core::LoadCore;
use crate::planner::prepare::Prepared;
use crate::planner::quasi_static::{CurveCase, QuasiStaticCore};
use crate::planner::rail_wheels::{states_of_all, RailWheelState, WheelLife, WheelStates};
use crate::planner::sample::Trajectories;
use crate::planner::time_domain::TimeDomainCore;
use crate::planner::trajectory::{
    RailTraffic, RailTrajectory, StepSettings, WeightedCell, WheelTrajectory,
};
use crate::progress::SharedProgress;
use crate::scenario::planner_settings::{LoadModel, LoadState};
use crate::scenario::Scenario;
use crate::vehicle::VehicleModel;

pub(super) fn step_settings(scenario: &Scenario) -> StepSettings {
    StepSettings {
        step: scenario.planner.step,
        smoothing: scenario.planner.smoothing,
        wheel_nodes: scenario.planner.wheel_nodes,
        rail_nodes: scenario.planner.rail_nodes,
        wheel_positions: scenario.planner.wheel_positions,
        step_depth: scenario.planner.step_depth,
    }
}

/// The core of one trajectory under load state `state`.
pub(super) fn load_core<'a>(
    scenario: &'a Scenario,
    models: &'a [VehicleModel],
    state: LoadState,
) -> LoadCore<'a> {
    let law = scenario.planner.wear_law;
    match scenario.planner.loads {
        LoadModel::QuasiStatic => {
            LoadCore::QuasiStatic(QuasiStaticCore::with_payload_states(models, law))
        }
        LoadModel::TimeDomain(settings) => {
            LoadCore::TimeDomain(TimeDomainCore::with_payload_states(
                models,
                law,
                settings,
                &scenario.network,
                scenario.run.seed,
                state.realisation.unwrap_or(0),
            ))
        }
    }
}

pub(super) fn build_trajectories<'a>(
    scenario: &'a Scenario,
    p: &'a Prepared,
    observer: &SharedProgress,
) -> Result<Trajectories<'a>, PlannerError> {
    let steps = step_settings(scenario);
    let states = scenario.planner.load_states();
    let wheels = p
        .starts
        .sets
        .iter()
        .enumerate()
        .map(|(set, (t, profiles))| {
            states
                .iter()
                .map(|&state| {
                    let payload = &p.vehicles.payload_weights[*t];
                    let cells = p.wheel_cells[*t]
                        .iter()
                        .flat_map(|c| {
                            let case = CurveCase {
                                radius_m: c.radius_m,
                                cant_m: c.cant_m,
                                speed_mps: c.speed_mps,
                                leading: c.leading,
                                friction: scenario.planner.friction_on(c.friction_classes, state),
                                lubrication: c.lubrication,
                                track_section: Some(c.section),
                                payload_state: 0,
                            };
                            at_payload_states(case, c.share, payload).map(|(case, share)| {
                                WeightedCell {
                                    case,
                                    rails: c.rails.clone(),
                                    share,
                                }
                            })
                        })
                        .collect();
                    WheelTrajectory::new(
                        load_core(scenario, &p.vehicles.models[*t], state),
                        cells,
                        p.set_grids[set].clone(),
                        profiles.clone(),
                        steps,
                        observer.clone(),
                    )
                    .map(Mutex::new)
                    .map_err(|m| PlannerError::Setup(format!("wheel trajectory: {m}")))
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let own_states = states_of_all(
        &wheels,
        &wheel_lives(scenario, p),
        scenario.planner.rail_wheel_states,
    )
    .map_err(|m| PlannerError::Setup(format!("the wheel states the rails run against: {m}")))?;
    let rails = p
        .rails
        .specs
        .iter()
        .map(|spec| {
            states
                .iter()
                .enumerate()
                .map(|(i, &state)| {
                    let own: Vec<&WheelStates> = own_states.iter().map(|s| &s[i]).collect();
                    rail_trajectory(scenario, p, spec, (state, &own), steps, observer)
                        .map(Mutex::new)
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Trajectories {
        wheels,
        vehicle_set: p.starts.vehicle_set.clone(),
        rails,
        rail_of: p.rails.rail_of.clone(),
        rail_track: p.rails.rail_track.clone(),
        initial_sd_m: p.starts.initial_sd_m.clone(),
        wheel_width_m: p.starts.wheel_width_m.clone(),
        wheel_class: p.wheel_class.clone(),
    })
}

/// Each start set's wheel life within the horizon for [`states_of_all`]: the reference
/// operation's mean distance per vehicle of the set, the set's wheel diameter, the fleet's
/// reprofiling policy.
fn wheel_lives<'s>(scenario: &'s Scenario, p: &Prepared) -> Vec<WheelLife<'s>> {
    let days = scenario.run.horizon_days as usize;
    let traffic = crate::planner::sample::daily_traffic(scenario, &p.reference, days);
    (0..p.starts.sets.len())
        .map(|set| {
            let vehicles: Vec<usize> = (0..p.starts.vehicle_set.len())
                .filter(|&v| p.starts.vehicle_set[v] == set)
                .collect();
            let total: f64 = vehicles
                .iter()
                .map(|&v| traffic.vehicle_m[v].iter().sum::<f64>())
                .sum();
            let diameter_m = vehicles.first().map_or(0.0, |&v| {
                scenario.fleet.vehicles[v]
                    .wheels
                    .first()
                    .map_or(0.0, |w| w.diameter_m)
            });
            WheelLife {
                horizon_m: total / vehicles.len().max(1) as f64,
                diameter_m,
                policy: &scenario.fleet.reprofiling,
            }
        })
        .collect()
}

/// The rail trajectory of `spec` in load state `state.0`; `state.1` holds, per start set,
/// the own fleet's wheel states in that load state.
pub(super) fn rail_trajectory<'a>(
    scenario: &'a Scenario,
    p: &'a Prepared,
    spec: &RailSpec,
    (state, own): (LoadState, &[&WheelStates]),
    steps: StepSettings,
    observer: &SharedProgress,
) -> Result<RailTrajectory<'a>, PlannerError> {
    let friction = scenario.planner.friction_on(spec.friction_classes, state);
    // Straight sections wear under time-domain loads only (steady curving has no creepage
    // there); their cell track is straight.
    let radius = match (spec.cell.radius_m, scenario.planner.loads) {
        (Some(r), _) => Some(r),
        (None, LoadModel::TimeDomain(_)) => Some(f64::INFINITY),
        (None, LoadModel::QuasiStatic) => None,
    };
    let traffic = match radius {
        None => Vec::new(),
        Some(radius_m) => spec
            .mix
            .iter()
            .map(|m| {
                let (t, set, share) = (m.vehicle_type, m.wheel_set, m.axle_share);
                let two = spec.cell.leading_two_share;
                let payload = &p.vehicles.payload_weights[t];
                let cases = [(LeadingEnd::One, 1.0 - two), (LeadingEnd::Two, two)]
                    .into_iter()
                    .filter(|(_, s)| *s > 0.0)
                    .flat_map(|(leading, s)| {
                        let case = CurveCase {
                            radius_m,
                            cant_m: spec.cell.cant_m,
                            speed_mps: spec.cell.speed_mps,
                            leading,
                            friction,
                            lubrication: spec.lubrication,
                            track_section: Some(spec.cell.section),
                            payload_state: 0,
                        };
                        at_payload_states(case, s, payload)
                    })
                    .collect();
                RailTraffic {
                    core: load_core(scenario, &p.vehicles.models[t], state),
                    wheel_states: match own.get(set) {
                        Some(states) => (*states).clone(),
                        None => vec![RailWheelState::only(p.rail_wheel_sets.sets[set].1.clone())],
                    },
                    cases,
                    axle_share: share,
                }
            })
            .collect(),
    };
    RailTrajectory::new(
        traffic,
        spec.grids.clone(),
        spec.rails.profiles.clone(),
        spec.rails.gauge_m,
        steps,
        observer.clone(),
    )
    .map_err(|message| PlannerError::Setup(format!("rail trajectory: {message}")))
}

/// `case` once per payload state, each with `share` times the state's probability.
fn at_payload_states(
    case: CurveCase,
    share: f64,
    weights: &[f64],
) -> impl Iterator<Item = (CurveCase, f64)> + '_ {
    weights.iter().enumerate().map(move |(k, w)| {
        (
            CurveCase {
                payload_state: k,
                ..case
            },
            share * w,
        )
    })
}
