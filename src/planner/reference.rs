//! The planner's reference wheel trajectories read on their own, outside a forecast: the
//! vehicle-mean wheel of each start set in the friction collective's most probable state, at
//! the median wear factor, without turning — the wheel `railwear wheel-states` writes after
//! given distances (worn wheel classes for cases, e.g. seed 001's A32 at ≈ 28 000 and
//! ≈ 51 000 km), and the path of its measures until a limit (`railwear validate`'s wheel
//! sites, e.g. seed 002's Minuetto reaching Sd 22 mm).
//!
//! Units: m of reference distance; profiles in the wheel's own frame.

use std::sync::Mutex;

use crate::planner::build::{build_trajectories, join_measured};
use crate::planner::error::PlannerError;
use crate::planner::options::PlanOptions;
use crate::planner::prepare::prepare;
use crate::planner::rail_wheels::nearest_step;
use crate::planner::record::MeasuredStart;
use crate::planner::sample::Trajectories;
use crate::planner::shard::Shard;
use crate::planner::trajectory::{WheelState, WheelTrajectory};
use crate::profile::Profile;
use crate::scenario::planner_settings::WheelPositions;
use crate::scenario::Scenario;

/// A wheel state of a reference trajectory, as `railwear wheel-states` writes it.
#[derive(Debug, Clone)]
pub struct ReferenceWheelState {
    pub vehicle_type: String,
    /// Index of the vehicle type's start set (distinct initial wheels) in fleet order.
    pub start_set: usize,
    /// The distance asked for and the trajectory step's own distance (nearest step), m.
    pub asked_m: f64,
    pub distance_m: f64,
    /// The vehicle's mean wheel (`wheel_positions = "vehicle_mean"`: every position alike).
    pub profile: Profile,
}

/// The reference wheel profile of every start set of `scenario` after each distance of
/// `distances_m`, on the planner's own wheel trajectory: the vehicle-mean wheel (one
/// profile per vehicle under the mean load of its wheels, as seeds 000 and 002 average
/// their wear), in the friction collective's most probable state, at the median wear
/// factor, without turning. For cases that need a fleet's worn wheels (e.g. seed 001's
/// wheel classes at ≈ 28 000 and ≈ 51 000 km) from railwear's own wheel evolution.
pub fn reference_wheel_states(
    scenario: &Scenario,
    distances_m: &[f64],
) -> Result<Vec<ReferenceWheelState>, PlannerError> {
    with_reference_trajectories(scenario, |start_sets, trajectories| {
        let mut out = Vec::new();
        for (set, (vehicle_type, traj)) in start_sets.iter().zip(trajectories).enumerate() {
            let mut traj = lock(traj)?;
            for &asked_m in distances_m {
                if let Some(failure) = traj.extend_to(asked_m).failure("wheel") {
                    return Err(PlannerError::Setup(format!("wheel trajectory: {failure}")));
                }
                let step = &traj.steps[nearest_step(&traj, asked_m)];
                out.push(ReferenceWheelState {
                    vehicle_type: vehicle_type.clone(),
                    start_set: set,
                    asked_m,
                    distance_m: step.distance_m,
                    profile: step.profiles[0].clone(),
                });
            }
        }
        Ok(out)
    })
}

/// The measures of the first start set's reference wheel (as [`reference_wheel_states`]:
/// vehicle mean, most probable friction state, median wear factor, no turning) at every wear
/// step, (distance m, state), from new until the first step at which `reached` holds, or
/// until `max_m`: the distance a fleet's wheels take to reach a limit (seed 002: Sd 22 mm
/// after ≈ 80 000 km on the Minuetto's mean line).
pub fn reference_wheel_path(
    scenario: &Scenario,
    reached: &dyn Fn(&WheelState) -> bool,
    max_m: f64,
) -> Result<Vec<(f64, WheelState)>, PlannerError> {
    with_reference_trajectories(scenario, |_, trajectories| {
        let first = trajectories
            .first()
            .ok_or_else(|| PlannerError::Setup("the fleet has no wheels to follow".into()))?;
        let mut traj = lock(first)?;
        let mut path = Vec::new();
        let mut k = 0;
        loop {
            while traj.steps.len() <= k && traj.stop().is_none() {
                let next_m = traj.steps.last().map_or(0.0, |s| s.distance_m) + 1.0;
                traj.extend_to(next_m);
            }
            if let Some(failure) = traj.stop().and_then(|e| e.failure("wheel")) {
                return Err(PlannerError::Setup(format!("wheel trajectory: {failure}")));
            }
            let Some(step) = traj.steps.get(k) else {
                // Stationary: no further wear.
                return Ok(path);
            };
            let state = step.measures[0];
            path.push((step.distance_m, state));
            if reached(&state) || step.distance_m >= max_m {
                return Ok(path);
            }
            k += 1;
        }
    })
}

/// Every wheel position's measures along its vehicle's reference trajectory (as
/// [`reference_wheel_states`], but with `wheel_positions = "each"`: each wheel under its
/// own loads, so that measured wheels of one vehicle may start from different profiles).
/// A vehicle with measured wheels follows its design's trajectory from its wheels'
/// equivalent states, or a trajectory of its own ([`crate::planner::join`]).
#[derive(Debug, Clone)]
pub struct ReferenceWheelPaths {
    /// Per fleet vehicle, per wheel (fleet order): (distance from the vehicle's start m,
    /// measures) at its start and at every later step of its trajectory, to the distance
    /// asked for or to where the trajectory stopped.
    pub paths: Vec<Vec<Vec<(f64, WheelState)>>>,
    /// Per fleet vehicle: why its trajectory stopped before the distance asked for.
    pub stopped: Vec<Option<String>>,
    /// How the measured wheels started.
    pub measured_start: MeasuredStart,
}

/// [`ReferenceWheelPaths`] of `scenario`'s fleet, each vehicle `v` followed `until_m[v]`
/// from its start (fleet order; 0 leaves it at its start).
pub fn reference_wheel_paths(
    scenario: &Scenario,
    until_m: &[f64],
) -> Result<ReferenceWheelPaths, PlannerError> {
    with_trajectories(
        scenario,
        WheelPositions::Each,
        |_, t, state, measured_start| {
            let mut paths = Vec::with_capacity(until_m.len());
            let mut stopped = Vec::with_capacity(until_m.len());
            for (v, &until) in until_m.iter().enumerate() {
                let mut traj = lock(&t.wheels[t.vehicle_set[v]][state])?;
                let join = t.joins[v][state].as_deref();
                let from = |w: usize| join.map_or(0.0, |j| j[w].from_m);
                let wheels = traj.steps.first().map_or(0, |s| s.measures.len());
                let farthest = (0..wheels).map(from).fold(0.0, f64::max) + until;
                stopped.push(match until > 0.0 {
                    true => traj.extend_to(farthest).failure("wheel"),
                    false => None,
                });
                let path = |w: usize| -> Result<Vec<(f64, WheelState)>, PlannerError> {
                    let start = traj
                        .measures_at(w, from(w))
                        .map_err(|e| PlannerError::Setup(format!("wheel trajectory: {e}")))?;
                    let shifted = |m: WheelState| join.map_or(m, |j| j[w].measures(m));
                    let mut out = vec![(0.0, shifted(start))];
                    out.extend(
                        traj.steps
                            .iter()
                            .filter(|s| s.distance_m > from(w))
                            .map(|s| (s.distance_m - from(w), shifted(s.measures[w]))),
                    );
                    Ok(out)
                };
                paths.push((0..wheels).map(path).collect::<Result<Vec<_>, _>>()?);
            }
            Ok(ReferenceWheelPaths {
                paths,
                stopped,
                measured_start,
            })
        },
    )
}

/// A reference state of a start set's wheels: (the step's own distance m, profiles in fleet
/// order).
pub type ReferenceProfiles = (f64, Vec<Profile>);

/// Reference wheel states of every start set, and the design set of each fleet vehicle.
#[derive(Debug, Clone)]
pub struct ReferenceStates {
    /// Per start set, per distance asked for.
    pub per_set: Vec<Vec<ReferenceProfiles>>,
    /// Per fleet vehicle: the start set of its design profiles.
    pub vehicle_set: Vec<usize>,
}

/// Every wheel position's profile (fleet order) of each start set after each distance of
/// `distances_m` on its reference trajectory with `wheel_positions = "each"`, at the step
/// nearest to it. For campaigns made by the planner itself (a calibration whose true factor
/// is known, [`crate::calibrate::synthetic`]).
pub fn reference_wheel_profiles(
    scenario: &Scenario,
    distances_m: &[f64],
) -> Result<ReferenceStates, PlannerError> {
    with_trajectories(scenario, WheelPositions::Each, |sets, t, state, _| {
        let mut per_set = Vec::with_capacity(sets.len());
        for per_state in &t.wheels[..sets.len()] {
            let mut traj = lock(&per_state[state])?;
            let farthest = distances_m.iter().copied().fold(0.0, f64::max);
            if let Some(failure) = traj.extend_to(farthest).failure("wheel") {
                return Err(PlannerError::Setup(format!("wheel trajectory: {failure}")));
            }
            per_set.push(
                distances_m
                    .iter()
                    .map(|&x| {
                        let step = &traj.steps[nearest_step(&traj, x)];
                        (step.distance_m, step.profiles.clone())
                    })
                    .collect(),
            );
        }
        Ok(ReferenceStates {
            per_set,
            vehicle_set: t.turned_set.clone(),
        })
    })
}

/// Runs `read` on the reference wheel trajectories of `scenario` — per start set (its
/// vehicle type's id), the trajectory in the friction collective's most probable state,
/// with every wheel position on the vehicle mean and the rails against one wheel state.
fn with_reference_trajectories<T>(
    scenario: &Scenario,
    read: impl FnOnce(&[String], &[&Mutex<WheelTrajectory<'_>>]) -> Result<T, PlannerError>,
) -> Result<T, PlannerError> {
    with_trajectories(
        scenario,
        WheelPositions::VehicleMean,
        |types, t, state, _| {
            let trajectories: Vec<_> = (0..types.len()).map(|set| &t.wheels[set][state]).collect();
            read(types, &trajectories)
        },
    )
}

/// Runs `read` on the trajectories of `scenario` with the wheel positions given and the
/// measured wheels joined: `read` gets each start set's vehicle type id (the sets of the
/// layout; trajectories of measured vehicles that did not join come after them), the
/// trajectories, the load state of the friction collective's most probable state, and how
/// the measured wheels started.
fn with_trajectories<T>(
    scenario: &Scenario,
    positions: WheelPositions,
    read: impl FnOnce(&[String], &Trajectories<'_>, usize, MeasuredStart) -> Result<T, PlannerError>,
) -> Result<T, PlannerError> {
    let mut scenario = scenario.clone();
    scenario.planner.wheel_positions = positions;
    scenario.planner.rail_wheel_states = 1;
    let options = PlanOptions {
        samples: 1,
        seed: scenario.run.seed,
        threads: None,
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    };
    let p = prepare(&scenario, &options)?;
    let mut t = build_trajectories(&scenario, &p, &options.progress)?;
    let measured_start = join_measured(&scenario, &p, &mut t, &options.progress)?;
    let friction = &scenario.planner.friction;
    let best = friction.iter().map(|f| f.1).fold(0.0, f64::max);
    let state = scenario
        .planner
        .load_states()
        .iter()
        .position(|s| friction[s.friction].1 == best)
        .unwrap_or(0);
    let types: Vec<String> = p
        .starts
        .sets
        .iter()
        .map(|(vehicle_type, _)| scenario.fleet.vehicle_types[*vehicle_type].id.clone())
        .collect();
    read(&types, &t, state, measured_start)
}

fn lock<'g, T>(m: &'g Mutex<T>) -> Result<std::sync::MutexGuard<'g, T>, PlannerError> {
    m.lock()
        .map_err(|_| PlannerError::Setup("a worker panicked".into()))
}
