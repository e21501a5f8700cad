//! Building a plan's wear trajectories from its prepared layout: one wheel trajectory per
//! (start set, load state) over its vehicle type's wheel cells, one rail trajectory per
//! (distinct rail curve, load state) under its traffic mix, and the deterministic core each
//! runs on (quasi-static or time-domain, [`crate::planner::load_core`]).
//!
//! The rails run against the own fleet's wheel states ([`crate::planner::rail_wheels`]),
//! found from the wheel trajectories before any rail is built, and the other traffic's
//! wheel classes.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::operation::LeadingEnd;
use crate::planner::error::PlannerError;
use crate::planner::join::{join_vehicle, JoinedWheel};
use crate::planner::load_cells::RailSpec;
use crate::planner::load_core::LoadCore;
use crate::planner::prepare::Prepared;
use crate::planner::quasi_static::{CurveCase, QuasiStaticCore};
use crate::planner::rail_wheels::{states_of_all, RailWheelState, WheelLife, WheelStates};
use crate::planner::record::MeasuredStart;
use crate::planner::sample::Trajectories;
use crate::planner::time_domain::TimeDomainCore;
use crate::planner::trajectory::{
    RailTraffic, RailTrajectory, StepSettings, WeightedCell, WheelTrajectory,
};
use crate::progress::SharedProgress;
use crate::scenario::planner_settings::{LoadModel, LoadState, MeasuredWheels};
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
            let measured = p.starts.design_of[set] != set;
            wheel_trajectories(scenario, p, *t, set, profiles, measured, observer)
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
    let vehicles = scenario.fleet.vehicles.len();
    Ok(Trajectories {
        wheels,
        vehicle_set: p.starts.vehicle_set.clone(),
        turned_set: p.starts.turned_set.clone(),
        joins: vec![vec![None; states.len()]; vehicles],
        new_diameter_m: new_diameters(scenario),
        rails,
        rail_of: p.rails.rail_of.clone(),
        rail_track: p.rails.rail_track.clone(),
        initial_sd_m: p.starts.initial_sd_m.clone(),
        wheel_width_m: p.starts.wheel_width_m.clone(),
        wheel_class: p.wheel_class.clone(),
    })
}

/// The trajectories of start set `set` (vehicle type `t`, `profiles` in fleet order) in
/// every load state; `measured`: the profiles are measured ones, whose depths on the
/// design's grids are not zero at the start.
fn wheel_trajectories<'a>(
    scenario: &'a Scenario,
    p: &'a Prepared,
    t: usize,
    set: usize,
    profiles: &[crate::profile::Profile],
    measured: bool,
    observer: &SharedProgress,
) -> Result<Vec<Mutex<WheelTrajectory<'a>>>, PlannerError> {
    let steps = step_settings(scenario);
    scenario
        .planner
        .load_states()
        .iter()
        .map(|&state| {
            let payload = &p.vehicles.payload_weights[t];
            let cells = p.wheel_cells[t]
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
                    at_payload_states(case, c.share, payload).map(|(case, share)| WeightedCell {
                        case,
                        rails: c.rails.clone(),
                        share,
                    })
                })
                .collect();
            WheelTrajectory::new(
                load_core(scenario, &p.vehicles.models[t], state),
                cells,
                p.set_grids[set].clone(),
                profiles.to_vec(),
                steps,
                observer.clone(),
            )
            .map(|traj| match measured {
                true => traj.with_start_depths_on_grids(),
                false => traj,
            })
            .map(Mutex::new)
            .map_err(|m| PlannerError::Setup(format!("wheel trajectory: {m}")))
        })
        .collect()
}

/// Per vehicle: the diameter of a new wheelset that replaces a scrapped one, m — its first
/// wheel's design class's, else its type's.
fn new_diameters(scenario: &Scenario) -> Vec<f64> {
    let fleet = &scenario.fleet;
    fleet
        .vehicles
        .iter()
        .map(|v| {
            let class = v.wheels.first().and_then(|w| match w.initial {
                crate::fleet::InitialProfile::Class(c) => fleet.wheel_classes[c].diameter_m,
                crate::fleet::InitialProfile::File(_) => None,
            });
            class.unwrap_or(fleet.vehicle_types[v.vehicle_type].wheel_diameter_m)
        })
        .collect()
}

/// Joins every vehicle with measured wheels to its design set's reference trajectory in
/// every load state ([`crate::planner::join`]), in parallel over the load states (each its
/// own trajectory, extended as far as the search needs); a vehicle whose wheels are not
/// within the tolerance in any load state gets trajectories of its own from its measured
/// profiles instead. What happened is the returned [`MeasuredStart`].
pub(super) fn join_measured<'a>(
    scenario: &'a Scenario,
    p: &'a Prepared,
    t: &mut Trajectories<'a>,
    observer: &SharedProgress,
) -> Result<MeasuredStart, PlannerError> {
    let MeasuredWheels::Joined { tolerance_mm } = scenario.planner.measured_wheels else {
        let own = (0..t.vehicle_set.len()).filter(|&v| t.vehicle_set[v] != t.turned_set[v]);
        return Ok(MeasuredStart {
            own_vehicles: own.count() as u32,
            ..Default::default()
        });
    };
    let tolerance_m = tolerance_mm * 1e-3;
    let joining: Vec<(usize, &Vec<Option<crate::profile::Profile>>)> = p
        .starts
        .joining
        .iter()
        .enumerate()
        .filter_map(|(v, j)| j.as_ref().map(|j| (v, j)))
        .collect();
    if joining.is_empty() {
        return Ok(MeasuredStart::default());
    }
    let states = scenario.planner.load_states().len();
    let nodes = scenario.planner.wheel_nodes;
    let policy = &scenario.fleet.reprofiling;
    let wheels = &t.wheels;
    let per_state: Vec<Vec<Result<Vec<JoinedWheel>, String>>> = (0..states)
        .into_par_iter()
        .map(|ls| {
            joining
                .iter()
                .map(|&(v, measured)| {
                    let diameter_m = scenario.fleet.vehicles[v]
                        .wheels
                        .first()
                        .map_or(0.0, |w| w.diameter_m);
                    let mut traj = wheels[p.starts.turned_set[v]][ls]
                        .lock()
                        .map_err(|_| "a worker panicked".to_string())?;
                    join_vehicle(&mut traj, measured, nodes, policy, diameter_m, tolerance_m)
                })
                .collect()
        })
        .collect();
    let mut out = MeasuredStart {
        tolerance_m,
        ..Default::default()
    };
    for (k, &(v, measured)) in joining.iter().enumerate() {
        let mut joins = Vec::with_capacity(states);
        for state in &per_state {
            joins.push(state[k].clone().map_err(|m| {
                PlannerError::Setup(format!(
                    "vehicle {}: measured wheels: {m}",
                    scenario.fleet.vehicles[v].id
                ))
            })?);
        }
        // The vehicle's misfit in the load state that explains its wheels best: their past
        // ran under some friction history, and in the other states the nearest state with
        // its offsets continues it.
        let misfit = joins
            .iter()
            .map(|state| state.iter().map(JoinedWheel::misfit_m).fold(0.0, f64::max))
            .fold(f64::INFINITY, f64::min);
        if misfit <= tolerance_m {
            out.joined_vehicles += 1;
            out.largest_joined_misfit_m = out.largest_joined_misfit_m.max(misfit);
            t.joins[v] = joins.into_iter().map(Some).collect();
            continue;
        }
        out.own_vehicles += 1;
        out.smallest_own_misfit_m = match out.smallest_own_misfit_m {
            0.0 => misfit,
            m => m.min(misfit),
        };
        let design = p.starts.turned_set[v];
        let (vehicle_type, design_profiles) = &p.starts.sets[design];
        let profiles: Vec<crate::profile::Profile> = measured
            .iter()
            .zip(design_profiles)
            .map(|(m, d)| m.clone().unwrap_or_else(|| d.clone()))
            .collect();
        observer.note(&format!(
            "vehicle {}: measured wheels {:.2} mm from their reference (tolerance {:.2} mm): \
             own trajectory",
            scenario.fleet.vehicles[v].id,
            misfit * 1e3,
            tolerance_mm
        ));
        t.wheels.push(wheel_trajectories(
            scenario,
            p,
            *vehicle_type,
            design,
            &profiles,
            true,
            observer,
        )?);
        t.vehicle_set[v] = t.wheels.len() - 1;
    }
    Ok(out)
}

/// Each start set's wheel life within the horizon for [`states_of_all`]: the reference
/// operation's mean distance per vehicle of the set, the set's wheel diameter, the fleet's
/// reprofiling policy.
fn wheel_lives<'s>(scenario: &'s Scenario, p: &Prepared) -> Vec<WheelLife<'s>> {
    let days = scenario.run.horizon_days as usize;
    let traffic = crate::planner::sample::daily_traffic(scenario, &p.reference, days);
    (0..p.starts.sets.len())
        .map(|set| {
            let vehicles: Vec<usize> = (0..p.starts.turned_set.len())
                .filter(|&v| p.starts.turned_set[v] == set)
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
