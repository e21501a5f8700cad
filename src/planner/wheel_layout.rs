//! The wheel side of a plan's layout, fixed by the scenario (every shard builds the same):
//! the vehicle models at their payload states, the distinct initial wheel sets ("start
//! sets") with their grids, and the wheel position classes (vehicle type × axle × side)
//! the report aggregates over.
//!
//! Assumptions: a vehicle's wheels are listed in fleet order (axle 1 side a, axle 1 side b,
//! axle 2 …), the order of the model's wheelsets; a start set is the same vehicle type with
//! the same profile file on every position. A vehicle is turned to its wheels' design
//! profiles (their class or own `profile`); one with measured wheels starts from them
//! ([`crate::planner::join`]).
//!
//! Units: m inside (diameters, flange thickness), as everywhere.

use std::path::PathBuf;

use crate::planner::error::PlannerError;
use crate::planner::quasi_static::models_at_payload_states;
use crate::planner::record::{ProfileGrid, VehicleInfo, WheelClassInfo};
use crate::profile::io::ProfileCache;
use crate::profile::{Profile, ProfileKind, ProfilePoint};
use crate::scenario::planner_settings::MeasuredWheels;
use crate::scenario::Scenario;
use crate::vehicle::VehicleModel;

/// Per vehicle type: its model at each payload state, and the states' probabilities.
pub(super) struct VehicleModels {
    pub models: Vec<Vec<VehicleModel>>,
    pub payload_weights: Vec<Vec<f64>>,
}

/// The distinct wheel sets the fleet's vehicles start on or are turned to, and which
/// vehicle starts on which.
pub(super) struct StartSets {
    /// (vehicle type, profiles in fleet order).
    pub sets: Vec<(usize, Vec<Profile>)>,
    /// Per set: the set of its design profiles (itself for a design set).
    pub design_of: Vec<usize>,
    /// Per vehicle: the set it starts on.
    pub vehicle_set: Vec<usize>,
    /// Per vehicle: the set of its design profiles, which a turning restores.
    pub turned_set: Vec<usize>,
    /// Per vehicle with measured wheels to join to its design set's trajectory
    /// ([`crate::planner::join`]): each wheel's measured profile (`None`: at design).
    pub joining: Vec<Option<Vec<Option<Profile>>>>,
    /// Per vehicle, per wheel: the design profile's flange thickness Sd (what a turning
    /// restores), m.
    pub initial_sd_m: Vec<Vec<f64>>,
    /// Per vehicle, per wheel: the lateral extent of the design profile, m.
    pub wheel_width_m: Vec<Vec<f64>>,
}

/// The wheel position classes and the vehicles that carry them.
pub(super) struct WheelClasses {
    pub classes: Vec<WheelClassInfo>,
    pub vehicles: Vec<VehicleInfo>,
    /// Per vehicle, per wheel: its class.
    pub wheel_class: Vec<Vec<usize>>,
}

/// A profile of the cache, its read error as the planner's input error naming the file.
pub(super) fn cached(
    files: &mut ProfileCache,
    path: &std::path::Path,
    kind: ProfileKind,
) -> Result<Profile, PlannerError> {
    files.get(path, kind).map_err(|e| PlannerError::Input {
        file: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Every vehicle type's model, checked against the fleet's axle count, at the scenario's
/// payload states.
pub(super) fn vehicle_models(scenario: &Scenario) -> Result<VehicleModels, PlannerError> {
    let fleet = &scenario.fleet;
    let mut models = Vec::new();
    let mut payload_weights = Vec::new();
    for vt in &fleet.vehicle_types {
        let m = VehicleModel::load(&vt.model).map_err(|e| PlannerError::Input {
            file: vt.model.clone(),
            message: e.to_string(),
        })?;
        if m.wheelsets.len() != vt.axles as usize {
            return Err(PlannerError::AxleMismatch {
                vehicle_type: vt.id.clone(),
                model: vt.model.clone(),
                model_axles: m.wheelsets.len(),
                fleet_axles: vt.axles,
            });
        }
        let states = models_at_payload_states(&m, vt, scenario.planner.payload_states).map_err(
            |message| PlannerError::Input {
                file: fleet.source.clone(),
                message,
            },
        )?;
        payload_weights.push(states.iter().map(|(_, p)| *p).collect());
        models.push(states.into_iter().map(|(m, _)| m).collect());
    }
    Ok(VehicleModels {
        models,
        payload_weights,
    })
}

/// The start sets of the fleet's vehicles; every wheel must be inside the reprofiling limits
/// today (a forecast cannot start from a wheel due for turning). A vehicle with measured
/// wheels starts on its design set and is joined to it (`measured_wheels = joined`,
/// [`crate::planner::join`]), or on a set of its measured profiles (`own`).
pub(super) fn start_sets(
    scenario: &Scenario,
    files: &mut ProfileCache,
) -> Result<StartSets, PlannerError> {
    let fleet = &scenario.fleet;
    let mut out = StartSets {
        sets: Vec::new(),
        design_of: Vec::new(),
        vehicle_set: Vec::new(),
        turned_set: Vec::new(),
        joining: Vec::new(),
        initial_sd_m: Vec::new(),
        wheel_width_m: Vec::new(),
    };
    let mut keys: Vec<(usize, Vec<PathBuf>)> = Vec::new();
    for v in &fleet.vehicles {
        let design: Vec<PathBuf> = v
            .wheels
            .iter()
            .map(|w| w.design_profile(&fleet.wheel_classes).to_path_buf())
            .collect();
        let current: Vec<PathBuf> = v
            .wheels
            .iter()
            .map(|w| w.current_profile(&fleet.wheel_classes).to_path_buf())
            .collect();
        let design_set = intern(
            &mut out,
            &mut keys,
            files,
            (v.vehicle_type, design.clone()),
            None,
        )?;
        let measured = v.wheels.iter().any(|w| w.measured.is_some());
        let (start, joining) = match (measured, scenario.planner.measured_wheels) {
            (false, _) => (design_set, None),
            (true, MeasuredWheels::Own) => {
                let key = (v.vehicle_type, current.clone());
                (
                    intern(&mut out, &mut keys, files, key, Some(design_set))?,
                    None,
                )
            }
            (true, MeasuredWheels::Joined { .. }) => {
                let profiles = v
                    .wheels
                    .iter()
                    .map(|w| {
                        w.measured
                            .as_ref()
                            .map(|m| cached(files, m, ProfileKind::Wheel))
                            .transpose()
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                (design_set, Some(profiles))
            }
        };
        out.vehicle_set.push(start);
        out.turned_set.push(design_set);
        out.joining.push(joining);
        let today = current
            .iter()
            .map(|p| cached(files, p, ProfileKind::Wheel))
            .collect::<Result<Vec<_>, _>>()?;
        check_within_limits(scenario, v, &today, &current)?;
        let profiles = &out.sets[design_set].1;
        out.initial_sd_m.push(flange_thickness(profiles, &design)?);
        out.wheel_width_m
            .push(profiles.iter().map(width_m).collect());
    }
    Ok(out)
}

/// The index of the set `key` (vehicle type, profile files), added if new; `design`: the
/// set of its design profiles (`None`: it is one).
fn intern(
    out: &mut StartSets,
    keys: &mut Vec<(usize, Vec<PathBuf>)>,
    files: &mut ProfileCache,
    key: (usize, Vec<PathBuf>),
    design: Option<usize>,
) -> Result<usize, PlannerError> {
    if let Some(i) = keys.iter().position(|k| *k == key) {
        return Ok(i);
    }
    let profiles = key
        .1
        .iter()
        .map(|p| cached(files, p, ProfileKind::Wheel))
        .collect::<Result<Vec<_>, _>>()?;
    out.sets.push((key.0, profiles));
    keys.push(key);
    let i = out.sets.len() - 1;
    out.design_of.push(design.unwrap_or(i));
    Ok(i)
}

/// Each profile's flange thickness Sd, m (`paths` name them in errors).
fn flange_thickness(profiles: &[Profile], paths: &[PathBuf]) -> Result<Vec<f64>, PlannerError> {
    profiles
        .iter()
        .zip(paths)
        .map(|(p, path)| {
            crate::profile::measures::wheel_measures(p)
                .map(|m| m.flange_thickness)
                .map_err(|e| PlannerError::Input {
                    file: path.clone(),
                    message: format!("wheel measures of the profile: {e}"),
                })
        })
        .collect()
}

/// An error if a wheel of vehicle `v` on `profiles` today (read from `paths`) is already
/// outside the reprofiling limits.
fn check_within_limits(
    scenario: &Scenario,
    v: &crate::fleet::Vehicle,
    profiles: &[Profile],
    paths: &[PathBuf],
) -> Result<(), PlannerError> {
    let fleet = &scenario.fleet;
    for (p, path) in profiles.iter().zip(paths) {
        let m = crate::profile::measures::wheel_measures(p).map_err(|e| PlannerError::Input {
            file: path.clone(),
            message: format!("wheel measures of the initial profile: {e}"),
        })?;
        let breaches = fleet
            .reprofiling
            .breaches(&m, v.wheels.first().map_or(0.0, |w| w.diameter_m));
        if let Some(b) = breaches.first() {
            return Err(PlannerError::Input {
                file: fleet.source.clone(),
                message: format!(
                    "vehicle {}: its initial wheel profile {} is already outside the \
                     reprofiling limits ({} = {:.2} mm, limit {:.2} mm); set [reprofiling] \
                     limits for this profile",
                    v.id,
                    path.display(),
                    b.measure,
                    b.value * 1e3,
                    b.limit * 1e3
                ),
            });
        }
    }
    Ok(())
}

/// Lateral extent of a profile, m.
fn width_m(p: &Profile) -> f64 {
    let ys = p.points().iter().map(|q| q.y_m());
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    hi - lo
}

/// A grid of `grid_points` on `p` as a trajectory starts from it (resampled to the update's
/// `nodes`), so that a state's depth is zero where it has not worn.
pub(super) fn grid_on(
    p: &Profile,
    nodes: usize,
    grid_points: usize,
) -> Result<ProfileGrid, PlannerError> {
    let start = p
        .resampled(nodes)
        .map_err(|e| PlannerError::Setup(format!("initial profile: {e}")))?;
    Ok(ProfileGrid::on(&start, grid_points))
}

/// Per start set, per wheel: its grid, on the set's design profiles (a set of measured
/// profiles reports its depths on its design's grid, as the joined wheels do).
pub(super) fn set_grids(
    scenario: &Scenario,
    sets: &StartSets,
) -> Result<Vec<Vec<ProfileGrid>>, PlannerError> {
    let p = &scenario.planner;
    sets.design_of
        .iter()
        .map(|&design| {
            sets.sets[design]
                .1
                .iter()
                .map(|q| grid_on(q, p.wheel_nodes, p.grid_points))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect()
}

/// The wheel position classes (one per vehicle type, wheel position), each on the grid of
/// the first vehicle's start set that has it, and the vehicles' records.
pub(super) fn wheel_classes(
    scenario: &Scenario,
    sets: &StartSets,
    set_grids: &[Vec<ProfileGrid>],
) -> WheelClasses {
    let fleet = &scenario.fleet;
    let mut out = WheelClasses {
        classes: Vec::new(),
        vehicles: Vec::new(),
        wheel_class: Vec::new(),
    };
    let mut class_index = std::collections::HashMap::new();
    for (vi, v) in fleet.vehicles.iter().enumerate() {
        let vt = &fleet.vehicle_types[v.vehicle_type];
        let mut classes = Vec::new();
        for (w, wheel) in v.wheels.iter().enumerate() {
            let idx = *class_index.entry((v.vehicle_type, w)).or_insert_with(|| {
                out.classes.push(WheelClassInfo {
                    label: format!("{}/axle{}/{}", vt.id, wheel.axle, wheel.side.name()),
                    vehicle_type: vt.id.clone(),
                    axle: wheel.axle,
                    side: wheel.side.name().to_string(),
                    grid: set_grids[sets.turned_set[vi]][w].clone(),
                });
                out.classes.len() - 1
            });
            classes.push(idx);
        }
        out.vehicles.push(VehicleInfo {
            id: v.id.clone(),
            vehicle_type: vt.id.clone(),
            wheel_classes: classes.clone(),
            initial_diameter_m: v.wheels.first().map_or(0.0, |w| w.diameter_m),
        });
        out.wheel_class.push(classes);
    }
    out
}
