//! The planner run: from a loaded scenario to a [`PlanResult`].
//!
//! 1. **Layout**: wheel position classes (vehicle type × axle × side) with grids on their
//!    initial profiles, rails (section × track × side) with grids on theirs, vehicles,
//!    snapshot times — fixed by the scenario, so every shard has the same.
//! 2. **Load cells** from the reference operation sample ([`crate::planner::cells`]).
//! 3. **Trajectories** ([`crate::planner::trajectory`]): one per (vehicle start set,
//!    friction state) and per (distinct rail curve, friction state), created empty and
//!    extended on demand by the samples — the wear-load cache. Their states are a pure
//!    function of their inputs, whichever sample or thread extends them first, so results do
//!    not depend on the thread count.
//! 4. **Samples** in parallel (rayon, `--threads`), collected in sample order; a sample that
//!    starts after `--max-minutes` is not run and is listed in `not_run`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::fleet::{ClassVariation, InitialProfile};
use crate::network::{Direction, FrictionClass, RailSide, TrackUse};
use crate::operation::{LeadingEnd, SampleSettings};
use crate::planner::cells::{
    rail_cells, travel_friction_classes, travel_lubrication, travel_rails, wheel_cells, RailCell,
    REFERENCE_SAMPLE,
};
use crate::planner::load_core::LoadCore;
use crate::planner::prewarm::prewarm;
use crate::planner::quasi_static::{models_at_payload_states, CurveCase, QuasiStaticCore};
use crate::planner::rail_wheels::{states_of_all, RailWheelState, WheelLife, WheelStates};
use crate::planner::record::{
    CacheStats, ConvergedByStage, PlanLayout, PlanResult, ProfileGrid, RailInfo, SampleRecord,
    SeizureWatch, StepCounts, VehicleInfo, WheelClassInfo,
};
use crate::planner::sample::{
    draw_load_state, other_traffic_tracks, run_sample, SampleContext, Trajectories,
};
use crate::planner::shard::Shard;
use crate::planner::time_domain::TimeDomainCore;
use crate::planner::trajectory::{
    RailTraffic, RailTrajectory, StepSettings, WeightedCell, WheelTrajectory,
};
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::{Profile, ProfileKind};
use crate::scenario::planner_settings::{
    CellSource, LoadModel, LoadState, StepDepth, WheelPositions,
};
use crate::scenario::Scenario;
use crate::vehicle::setup::Rails;
use crate::vehicle::VehicleModel;
use crate::wear::Lubrication;

/// `file: message`, without repeating the file when the message (a loader's error) already
/// starts with it.
fn input_text(file: &Path, message: &str) -> String {
    let name = file.display().to_string();
    if message.starts_with(&name) {
        message.to_string()
    } else {
        format!("{name}: {message}")
    }
}

/// How to run a plan.
#[derive(Debug, Clone)]
pub struct PlanOptions {
    pub samples: u32,
    pub seed: u64,
    /// Worker threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
    pub shard: Shard,
    pub max_minutes: Option<f64>,
    pub progress: bool,
}

/// A plan that cannot start.
#[derive(Debug, thiserror::Error)]
pub enum PlannerError {
    #[error("{}", input_text(.file, .message))]
    Input { file: PathBuf, message: String },
    #[error("the scenario has no vehicles simulated wheel by wheel (fleet.vehicle_series): nothing to forecast")]
    NoVehicles,
    #[error("vehicle type {vehicle_type}: its model {model} has {model_axles} wheelsets, the fleet says {fleet_axles} axles")]
    AxleMismatch {
        vehicle_type: String,
        model: PathBuf,
        model_axles: usize,
        fleet_axles: u32,
    },
    #[error("reference operation sample: {0}")]
    Operation(String),
    #[error("cannot set up the wear trajectories: {0}")]
    Setup(String),
    #[error("cannot start {0} worker threads: {1}")]
    Threads(usize, String),
}

/// Profiles read once per file.
pub(crate) struct ProfileFiles(HashMap<PathBuf, Profile>);

impl ProfileFiles {
    pub(crate) fn new() -> Self {
        ProfileFiles(HashMap::new())
    }

    pub(crate) fn get(&mut self, path: &Path, kind: ProfileKind) -> Result<Profile, PlannerError> {
        if let Some(p) = self.0.get(path) {
            return Ok(p.clone());
        }
        let options = ReadOptions {
            kind: Some(kind),
            ..Default::default()
        };
        let p = read_profile(path, options)
            .map_err(|e| PlannerError::Input {
                file: path.to_path_buf(),
                message: e.to_string(),
            })?
            .profile;
        self.0.insert(path.to_path_buf(), p.clone());
        Ok(p)
    }
}

/// Everything built before the samples run.
pub(super) struct Prepared {
    layout: PlanLayout,
    /// Per vehicle type: the model at each payload state.
    models: Vec<Vec<VehicleModel>>,
    /// Per vehicle type: the payload states' probabilities.
    payload_weights: Vec<Vec<f64>>,
    /// Distinct initial wheel sets: (vehicle type, profiles in fleet order).
    pub(super) start_sets: Vec<(usize, Vec<Profile>)>,
    /// Wheel sets the rails see: the start sets (same indices), then other traffic's wheel
    /// classes, each class profile on every wheel of its vehicle type.
    rail_wheel_sets: Vec<(usize, Vec<Profile>)>,
    vehicle_set: Vec<usize>,
    set_grids: Vec<Vec<ProfileGrid>>,
    wheel_cells: Vec<Vec<WeightedCellSpec>>,
    rail_specs: Vec<RailSpec>,
    rail_of: Vec<(usize, usize)>,
    rail_track: Vec<(usize, usize)>,
    initial_sd_m: Vec<Vec<f64>>,
    wheel_width_m: Vec<Vec<f64>>,
    wheel_class: Vec<Vec<usize>>,
    /// The reference operation sample's histories (cell shares, pre-extension targets).
    reference: Vec<crate::operation::VehicleHistory>,
}

/// A wheel cell with its rails loaded.
#[derive(Debug, Clone)]
struct WeightedCellSpec {
    radius_m: f64,
    cant_m: f64,
    speed_mps: f64,
    leading: LeadingEnd,
    rails: Rails,
    friction_classes: [FrictionClass; 2],
    lubrication: [Lubrication; 2],
    share: f64,
    /// Section whose irregularities stand for the cell's (time-domain loads).
    section: usize,
}

/// A distinct rail curve: geometry, rails, traffic mix.
#[derive(Debug, Clone)]
struct RailSpec {
    cell: RailCell,
    rails: Rails,
    friction_classes: [FrictionClass; 2],
    lubrication: [Lubrication; 2],
    grids: [ProfileGrid; 2],
    /// (vehicle type, rail wheel set used as its wheels, axle share).
    mix: Vec<(usize, usize, f64)>,
}

/// The rails of profile files `paths` (left, right of travel) at gauge `gauge_m`, with the
/// standard inclination.
pub(crate) fn rails_of(
    files: &mut ProfileFiles,
    paths: &[PathBuf; 2],
    gauge_m: f64,
) -> Result<Rails, PlannerError> {
    Ok(Rails {
        profiles: [
            files.get(&paths[0], ProfileKind::Rail)?,
            files.get(&paths[1], ProfileKind::Rail)?,
        ],
        gauge_m,
        inclination: Rails::standard().inclination,
    })
}

fn width_m(p: &Profile) -> f64 {
    let ys = p.points().iter().map(|q| q.x);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    hi - lo
}

pub(super) fn prepare(
    scenario: &Scenario,
    options: &PlanOptions,
) -> Result<Prepared, PlannerError> {
    let fleet = &scenario.fleet;
    if fleet.vehicles.is_empty() {
        return Err(PlannerError::NoVehicles);
    }
    let mut files = ProfileFiles::new();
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
    // Initial wheel sets, their grids, and the wheel position classes.
    let mut start_sets: Vec<(usize, Vec<Profile>)> = Vec::new();
    let mut set_paths: Vec<(usize, Vec<PathBuf>)> = Vec::new();
    let mut vehicle_set = Vec::new();
    let mut initial_sd_m = Vec::new();
    let mut wheel_width_m = Vec::new();
    for v in &fleet.vehicles {
        let paths: Vec<PathBuf> = v
            .wheels
            .iter()
            .map(|w| match &w.initial {
                InitialProfile::Class(c) => fleet.wheel_classes[*c].profile.clone(),
                InitialProfile::File(p) => p.clone(),
            })
            .collect();
        let key = (v.vehicle_type, paths.clone());
        let set = match set_paths.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                let profiles = paths
                    .iter()
                    .map(|p| files.get(p, ProfileKind::Wheel))
                    .collect::<Result<Vec<_>, _>>()?;
                set_paths.push(key);
                start_sets.push((v.vehicle_type, profiles));
                start_sets.len() - 1
            }
        };
        vehicle_set.push(set);
        let profiles = &start_sets[set].1;
        let mut sd = Vec::new();
        for (p, path) in profiles.iter().zip(&paths) {
            let m =
                crate::profile::measures::wheel_measures(p).map_err(|e| PlannerError::Input {
                    file: path.clone(),
                    message: format!("wheel measures of the initial profile: {e}"),
                })?;
            sd.push(m.flange_thickness);
            let breaches = fleet
                .reprofiling
                .breaches(&m, v.wheels.first().map_or(0.0, |w| w.diameter_m));
            if let Some(b) = breaches.first() {
                return Err(PlannerError::Input {
                    file: fleet.source.clone(),
                    message: format!(
                        "vehicle {}: its initial wheel profile {} is already outside the reprofiling limits ({} = {:.2} mm, limit {:.2} mm); set [reprofiling] limits for this profile",
                        v.id,
                        path.display(),
                        b.measure,
                        b.value * 1e3,
                        b.limit * 1e3
                    ),
                });
            }
        }
        initial_sd_m.push(sd);
        wheel_width_m.push(profiles.iter().map(width_m).collect());
    }
    let grid_points = scenario.planner.grid_points;
    // Grids on the profiles as the trajectories start from them (resampled to the update's
    // node count), so that a state's depth is zero where it has not worn.
    let grid_on = |p: &Profile, nodes: usize| -> Result<ProfileGrid, PlannerError> {
        let start = p
            .resampled(nodes)
            .map_err(|e| PlannerError::Setup(format!("initial profile: {e}")))?;
        Ok(ProfileGrid::on(&start, grid_points))
    };
    let set_grids: Vec<Vec<ProfileGrid>> = start_sets
        .iter()
        .map(|(_, ps)| {
            ps.iter()
                .map(|p| grid_on(p, scenario.planner.wheel_nodes))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut wheel_classes = Vec::new();
    let mut class_index: HashMap<(usize, usize), usize> = HashMap::new();
    let mut wheel_class = Vec::new();
    let mut vehicles = Vec::new();
    for (vi, v) in fleet.vehicles.iter().enumerate() {
        let vt = &fleet.vehicle_types[v.vehicle_type];
        let mut classes = Vec::new();
        for (w, wheel) in v.wheels.iter().enumerate() {
            let idx = *class_index.entry((v.vehicle_type, w)).or_insert_with(|| {
                wheel_classes.push(WheelClassInfo {
                    label: format!("{}/axle{}/{}", vt.id, wheel.axle, wheel.side.name()),
                    vehicle_type: vt.id.clone(),
                    axle: wheel.axle,
                    side: wheel.side.name().to_string(),
                    grid: set_grids[vehicle_set[vi]][w].clone(),
                });
                wheel_classes.len() - 1
            });
            classes.push(idx);
        }
        vehicles.push(VehicleInfo {
            id: v.id.clone(),
            vehicle_type: vt.id.clone(),
            wheel_classes: classes.clone(),
            initial_diameter_m: v.wheels.first().map_or(0.0, |w| w.diameter_m),
        });
        wheel_class.push(classes);
    }
    // Reference exposure.
    let reference = scenario
        .sample_operation(SampleSettings {
            seed: options.seed,
            sample: REFERENCE_SAMPLE,
            horizon_days: scenario.run.horizon_days,
        })
        .map_err(|e| PlannerError::Operation(e.to_string()))?;
    let gauge_of = |section: usize| scenario.network.section(section).geometry.nominal_gauge_m();
    let mut wheel_cells_by_type = Vec::new();
    for t in 0..fleet.vehicle_types.len() {
        let hs: Vec<_> = reference
            .histories
            .iter()
            .filter(|h| fleet.vehicles[h.vehicle].vehicle_type == t)
            .collect();
        let mut specs = Vec::new();
        let time_domain = matches!(scenario.planner.loads, LoadModel::TimeDomain(_));
        let bins = match scenario.planner.cells {
            CellSource::Network => None,
            CellSource::VirtualTrack => Some(&scenario.virtual_track),
        };
        let cells = wheel_cells(&scenario.network, &hs, time_domain, bins).map_err(|e| {
            PlannerError::Setup(format!("wheel cells of {}: {e}", fleet.vehicle_types[t].id))
        })?;
        for c in cells {
            specs.push(WeightedCellSpec {
                radius_m: c.radius_m,
                cant_m: c.cant_m,
                speed_mps: c.speed_mps,
                leading: c.leading,
                // The cell's own gauge: until issue 17's review every wheel cell had the
                // gauge of section 0.
                rails: rails_of(&mut files, &c.rails, c.gauge_m)?,
                friction_classes: c.friction_classes,
                lubrication: c.lubrication,
                share: c.share,
                section: c.section,
            });
        }
        wheel_cells_by_type.push(specs);
    }
    // Other traffic's wheel classes as wheel sets of the rails.
    let mut rail_wheel_sets = start_sets.clone();
    let mut class_sets: HashMap<(usize, usize), usize> = HashMap::new();
    for o in &fleet.other_traffic {
        let vt = &fleet.vehicle_types[o.vehicle_type];
        for (j, p) in o.class_probabilities.iter().enumerate() {
            if *p <= 0.0 || class_sets.contains_key(&(o.vehicle_type, j)) {
                continue;
            }
            let profile = files.get(&fleet.wheel_classes[j].profile, ProfileKind::Wheel)?;
            rail_wheel_sets.push((o.vehicle_type, vec![profile; 2 * vt.axles as usize]));
            class_sets.insert((o.vehicle_type, j), rail_wheel_sets.len() - 1);
        }
    }
    // Rails of the layout and their distinct curves.
    let mut rails_info = Vec::new();
    let mut rail_of = Vec::new();
    let mut rail_track = Vec::new();
    let mut rail_specs: Vec<RailSpec> = Vec::new();
    let mut rail_keys: Vec<String> = Vec::new();
    for cell in rail_cells(&scenario.network, &reference.histories) {
        let section = scenario.network.section(cell.section);
        let paths = travel_rails(section, cell.direction);
        let friction_classes = travel_friction_classes(section, cell.direction);
        let lubrication = travel_lubrication(section, cell.direction);
        let rails = rails_of(&mut files, &paths, gauge_of(cell.section))?;
        let mix = traffic_mix(
            scenario,
            &reference.histories,
            &cell,
            &vehicle_set,
            &class_sets,
        );
        // Curves of one radius band, hand, cant (to 10 mm) and speed (to 5 km/h) share a
        // rail trajectory (the first one's geometry): the rail-side analogue of the wheel
        // cells' bands.
        // With time-domain loads every section keeps its own rails: its irregularity
        // realisation is its own.
        let own_track = match scenario.planner.loads {
            LoadModel::TimeDomain(_) => Some(cell.section),
            LoadModel::QuasiStatic => None,
        };
        let key = format!(
            "{own_track:?}|{friction_classes:?}|{lubrication:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            cell.radius_m
                .map(|r| (crate::operation::curve_class_of(r.abs()), r > 0.0)),
            (cell.cant_m / 0.010).round() as i64,
            (cell.speed_mps * 3.6 / 5.0).round() as i64,
            (cell.leading_two_share * 10.0).round() as i64,
            paths,
            rails.gauge_m.to_bits(),
            mix.iter()
                .map(|m| (m.0, m.1, m.2.to_bits()))
                .collect::<Vec<_>>()
        );
        let spec_index = match rail_keys.iter().position(|k| *k == key) {
            Some(i) => i,
            None => {
                let grids = [
                    grid_on(&rails.profiles[0], scenario.planner.rail_nodes)?,
                    grid_on(&rails.profiles[1], scenario.planner.rail_nodes)?,
                ];
                rail_specs.push(RailSpec {
                    cell,
                    rails: rails.clone(),
                    friction_classes,
                    lubrication,
                    grids,
                    mix,
                });
                rail_keys.push(key);
                rail_specs.len() - 1
            }
        };
        for side in [RailSide::Left, RailSide::Right] {
            // Index of this section rail among the rails left/right of travel.
            let travel_index = match (cell.direction, side) {
                (Direction::Forward, RailSide::Left) | (Direction::Reverse, RailSide::Right) => 0,
                _ => 1,
            };
            let track_name = match cell.track {
                TrackUse::Single => "single",
                TrackUse::ForwardTrack => "up",
                TrackUse::ReverseTrack => "down",
            };
            rails_info.push(RailInfo {
                label: format!("{}/{}/{}", section.id, track_name, side.name()),
                section: section.id.clone(),
                track: track_name.into(),
                side: side.name().into(),
                min_radius_m: cell.radius_m.map(f64::abs),
                grid: rail_specs[spec_index].grids[travel_index].clone(),
            });
            rail_of.push((spec_index, travel_index));
            rail_track.push((cell.section, cell.track.index()));
        }
    }
    let p = &scenario.planner;
    let smoothing = format!("{:?}", p.smoothing);
    let layout = PlanLayout {
        scenario: scenario.name.clone(),
        scenario_file: scenario.source.display().to_string(),
        seed: options.seed,
        samples: options.samples,
        horizon_days: scenario.run.horizon_days as f64,
        snapshot_days: p.snapshot_days.clone(),
        wheel_classes,
        rails: rails_info,
        vehicles,
        sampled_inputs: vec![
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
        .collect(),
        settings: vec![
            ("wear law".into(), format!("{:?}", p.wear_law)),
            ("step".into(), format!("{:?}", p.step)),
            (
                "step depth".into(),
                match p.step_depth {
                    StepDepth::Raw => "the wear load's largest depth as computed".into(),
                    StepDepth::Smoothed => "the largest depth removed after smoothing".into(),
                },
            ),
            ("smoothing of each step's depth".into(), smoothing),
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
            (
                "load cells".into(),
                format!(
                    "{} wheel cells binned {} ({}), {} distinct rail curves",
                    wheel_cells_by_type.iter().map(Vec::len).sum::<usize>(),
                    match scenario.planner.cells {
                        CellSource::Network => "by curve band",
                        CellSource::VirtualTrack => "by the virtual track's classes",
                    },
                    wheel_cells_by_type
                        .iter()
                        .zip(&fleet.vehicle_types)
                        .map(|(c, t)| format!("{}: {}", t.id, c.len()))
                        .collect::<Vec<_>>()
                        .join(", "),
                    rail_specs
                        .iter()
                        .filter(|s| s.cell.radius_m.is_some())
                        .count()
                ),
            ),
            ("loads".into(), loads_text(&p.loads)),
            ("payload in the wear loads".into(), payload_text(scenario)),
            ("coupling".into(), coupling_text(p.rail_wheel_states)),
        ],
    };
    Ok(Prepared {
        layout,
        models,
        payload_weights,
        start_sets,
        rail_wheel_sets,
        vehicle_set,
        set_grids,
        wheel_cells: wheel_cells_by_type,
        rail_specs,
        rail_of,
        rail_track,
        initial_sd_m,
        wheel_width_m,
        wheel_class,
        reference: reference.histories,
    })
}

/// Axle shares on a track: the fleet's vehicle types from the reference sample, each with
/// the start set of its first vehicle as its wheels, and the other traffic at its daily rate
/// over the horizon, split over its wheel classes by their mean probabilities
/// ([`mean_class_probabilities`]).
fn traffic_mix(
    scenario: &Scenario,
    reference: &[crate::operation::VehicleHistory],
    cell: &RailCell,
    vehicle_set: &[usize],
    class_sets: &HashMap<(usize, usize), usize>,
) -> Vec<(usize, usize, f64)> {
    let fleet = &scenario.fleet;
    let section = scenario.network.section(cell.section);
    let mut axles = vec![0.0; fleet.vehicle_types.len()];
    for h in reference {
        let t = fleet.vehicles[h.vehicle].vehicle_type;
        let n = h
            .runs
            .iter()
            .filter(|r| {
                r.section as usize == cell.section && section.track_use(r.direction) == cell.track
            })
            .count();
        axles[t] += n as f64 * f64::from(fleet.vehicle_types[t].axles);
    }
    let mut out: Vec<(usize, usize, f64)> = (0..axles.len())
        .filter(|&t| axles[t] > 0.0)
        .filter_map(|t| {
            let v = fleet.vehicles.iter().position(|v| v.vehicle_type == t)?;
            Some((t, vehicle_set[v], axles[t]))
        })
        .collect();
    let days = scenario.run.horizon_days as f64;
    for (o, route) in fleet
        .other_traffic
        .iter()
        .zip(&scenario.other_traffic_routes)
    {
        let uses = route
            .iter()
            .filter(|t| t.section == cell.section)
            .flat_map(|t| other_traffic_tracks(section, t, o.both_directions))
            .filter(|&u| u == cell.track)
            .count();
        if uses == 0 {
            continue;
        }
        let vt = &fleet.vehicle_types[o.vehicle_type];
        let total = uses as f64 * o.runs_per_day * days * f64::from(vt.axles);
        let p = mean_class_probabilities(o, days);
        for (j, pj) in p.iter().enumerate() {
            if let Some(&set) = class_sets.get(&(o.vehicle_type, j)) {
                out.push((o.vehicle_type, set, total * pj));
            }
        }
    }
    let total: f64 = out.iter().map(|m| m.2).sum();
    out.into_iter()
        .filter(|m| m.2 > 0.0)
        .map(|(t, set, a)| (t, set, a / total))
        .collect()
}

/// An other traffic's wheel-class probabilities averaged over the horizon: its p_j when
/// fixed or Dirichlet-varying (the Dirichlet's mean), the day-weighted mean of a schedule's
/// periods. The rail trajectories are shared by all samples and states of one curve depend on
/// axle passages only, so a mix that changes from day to day enters with its mean.
fn mean_class_probabilities(o: &crate::fleet::OtherTraffic, days: f64) -> Vec<f64> {
    match &o.variation {
        ClassVariation::Fixed | ClassVariation::Dirichlet { .. } => o.class_probabilities.clone(),
        ClassVariation::Schedule(periods) => {
            let mut mean = vec![0.0; o.class_probabilities.len()];
            let whole = days.max(f64::MIN_POSITIVE);
            for (k, (from, p)) in periods.iter().enumerate() {
                let to = periods.get(k + 1).map_or(days, |next| next.0).min(days);
                let span = (to - from.min(days)).max(0.0);
                for (m, pj) in mean.iter_mut().zip(p) {
                    *m += pj * span / whole;
                }
            }
            mean
        }
    }
}

fn step_settings(scenario: &Scenario) -> StepSettings {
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
fn load_core<'a>(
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
) -> Result<Trajectories<'a>, PlannerError> {
    let steps = step_settings(scenario);
    let states = scenario.planner.load_states();
    let wheels = p
        .start_sets
        .iter()
        .enumerate()
        .map(|(set, (t, profiles))| {
            states
                .iter()
                .map(|&state| {
                    let payload = &p.payload_weights[*t];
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
                        load_core(scenario, &p.models[*t], state),
                        cells,
                        p.set_grids[set].clone(),
                        profiles.clone(),
                        steps,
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
        .rail_specs
        .iter()
        .map(|spec| {
            states
                .iter()
                .enumerate()
                .map(|(i, &state)| {
                    let own: Vec<&WheelStates> = own_states.iter().map(|s| &s[i]).collect();
                    rail_trajectory(scenario, p, spec, (state, &own), steps).map(Mutex::new)
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Trajectories {
        wheels,
        vehicle_set: p.vehicle_set.clone(),
        rails,
        rail_of: p.rail_of.clone(),
        rail_track: p.rail_track.clone(),
        initial_sd_m: p.initial_sd_m.clone(),
        wheel_width_m: p.wheel_width_m.clone(),
        wheel_class: p.wheel_class.clone(),
    })
}

/// Each start set's wheel life within the horizon for [`states_of_all`]: the reference
/// operation's mean distance per vehicle of the set, the set's wheel diameter, the fleet's
/// reprofiling policy.
fn wheel_lives<'s>(scenario: &'s Scenario, p: &Prepared) -> Vec<WheelLife<'s>> {
    let days = scenario.run.horizon_days as usize;
    let traffic = crate::planner::sample::daily_traffic(scenario, &p.reference, days);
    (0..p.start_sets.len())
        .map(|set| {
            let vehicles: Vec<usize> = (0..p.vehicle_set.len())
                .filter(|&v| p.vehicle_set[v] == set)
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
fn rail_trajectory<'a>(
    scenario: &'a Scenario,
    p: &'a Prepared,
    spec: &RailSpec,
    (state, own): (LoadState, &[&WheelStates]),
    steps: StepSettings,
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
            .map(|&(t, set, share)| {
                let two = spec.cell.leading_two_share;
                let payload = &p.payload_weights[t];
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
                    core: load_core(scenario, &p.models[t], state),
                    wheel_states: match own.get(set) {
                        Some(states) => (*states).clone(),
                        None => vec![RailWheelState::only(p.rail_wheel_sets[set].1.clone())],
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

/// Runs the plan's samples of `options.shard`.
pub fn plan(scenario: &Scenario, options: &PlanOptions) -> Result<PlanResult, PlannerError> {
    let policy = scenario.fleet.reprofiling.clone();
    let mut results = plan_policies(scenario, options, std::slice::from_ref(&policy))?;
    Ok(results.remove(0))
}

/// Runs the plan once per reprofiling policy, sharing the wear trajectories (the policy
/// decides when wheels are turned, not how they wear): the reprofiling study.
pub fn plan_policies(
    scenario: &Scenario,
    options: &PlanOptions,
    policies: &[crate::fleet::ReprofilingPolicy],
) -> Result<Vec<PlanResult>, PlannerError> {
    let started = Instant::now();
    let prepared = prepare(scenario, options)?;
    let mut scenario = scenario.clone();
    scenario.run.seed = options.seed;
    let indices: Vec<u32> = options
        .shard
        .samples(u64::from(options.samples))
        .map(|i| i as u32)
        .collect();
    if indices.is_empty() {
        // No sample reads a rail: the wheel states need not be found (they extend every
        // wheel trajectory over the horizon).
        scenario.planner.rail_wheel_states = 1;
    }
    let trajectories = build_trajectories(&scenario, &prepared)?;
    let pool = match options.threads {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PlannerError::Threads(n, e.to_string()))?,
        ),
        None => None,
    };
    let bar = progress_bar(options.progress, (indices.len() * policies.len()) as u64);
    let deadline = options.max_minutes.map(|m| m * 60.0);
    // With a time limit the samples extend the trajectories themselves, so that the limit
    // is checked between samples.
    // Every policy has the fleet's limits; the first one's serve as the estimate.
    if let (None, Some(policy)) = (deadline, policies.first()) {
        let tick = |done: usize, total: usize| {
            bar.set_message(format!("reference trajectories {done}/{total}"));
            bar.tick();
        };
        let warm = || {
            let reference = &prepared.reference;
            prewarm(&scenario, &trajectories, reference, &indices, policy, &tick)
        };
        match &pool {
            Some(p) => p.install(warm),
            None => warm(),
        }
    }
    let mut results = Vec::with_capacity(policies.len());
    for policy in policies {
        let ctx = SampleContext {
            scenario: &scenario,
            trajectories: &trajectories,
            snapshot_days: &prepared.layout.snapshot_days,
            rails_total: prepared.layout.rails.len(),
            policy,
        };
        let run_one = |&i: &u32| -> Option<SampleRecord> {
            if deadline.is_some_and(|d| started.elapsed().as_secs_f64() > d) {
                return None;
            }
            let r = run_sample(&ctx, i);
            bar.inc(1);
            Some(r)
        };
        let outcomes: Vec<Option<SampleRecord>> = match &pool {
            Some(p) => p.install(|| indices.par_iter().map(run_one).collect()),
            None => indices.par_iter().map(run_one).collect(),
        };
        let mut records = Vec::new();
        let mut not_run = Vec::new();
        for (i, o) in indices.iter().zip(outcomes) {
            match o {
                Some(r) => records.push(r),
                None => not_run.push(*i),
            }
        }
        let cache = cache_stats(&trajectories, &scenario, &records);
        results.push(PlanResult {
            layout: prepared.layout.clone(),
            shard: format!("{}/{}", options.shard.index, options.shard.count),
            records,
            not_run,
            cache,
            wall_seconds: started.elapsed().as_secs_f64(),
        });
    }
    bar.finish_and_clear();
    Ok(results)
}

/// Wear-load evaluations computed, against those that evaluating every sample on its own
/// would have needed: each sample would have computed the trajectories of its load
/// state (to the same lengths, an estimate from above the shared lengths).
fn cache_stats(t: &Trajectories, scenario: &Scenario, records: &[SampleRecord]) -> CacheStats {
    // (load state, counts) of every wheel and rail trajectory.
    let wheel_counts = t.wheels.iter().flat_map(|set| {
        set.iter()
            .enumerate()
            .filter_map(|(f, traj)| traj.lock().ok().map(|g| (f, g.counts())))
    });
    let rail_counts = t.rails.iter().flat_map(|set| {
        set.iter()
            .enumerate()
            .filter_map(|(f, traj)| traj.lock().ok().map(|g| (f, g.counts())))
    });
    let mut per_state = vec![0u64; scenario.planner.load_states().len()];
    let mut worst_residual: f64 = 0.0;
    let (mut reused_solves, mut unworn_cells, mut continued_solves) = (0, 0, 0);
    let mut converged = ConvergedByStage::default();
    let mut wear_steps = StepCounts::default();
    let mut seizure = SeizureWatch::default();
    for (f, c) in wheel_counts.chain(rail_counts) {
        per_state[f] += c.evaluations;
        worst_residual = worst_residual.max(c.worst_residual);
        reused_solves += c.reused;
        unworn_cells += c.dropped;
        continued_solves += c.continued;
        converged = converged.merged(&c.converged);
        wear_steps = wear_steps.merged(&c.steps);
        seizure = seizure.merged(&c.seizure);
    }
    let computed: u64 = per_state.iter().sum();
    let requests: u64 = records
        .iter()
        .map(|r| per_state[draw_load_state(scenario, r.sample)])
        .sum();
    CacheStats {
        requests: requests.max(computed),
        computed,
        worst_residual,
        reused_solves,
        unworn_cells,
        continued_solves,
        converged,
        wear_steps,
        seizure,
    }
}

fn progress_bar(show: bool, len: u64) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{spinner} samples {pos}/{len} [{elapsed_precise} elapsed, ETA {eta}] {wide_bar} {msg}",
    ) {
        bar.set_style(style);
    }
    bar
}

#[cfg(test)]
mod tests {
    //! The rails' traffic mix with other traffic: its axle shares are those of the passage
    //! accounting (`sample::daily_traffic`, which counts the same reference runs and the
    //! other traffic's daily rate independently of the mix), and an other traffic's share is
    //! split over its wheel classes by their probabilities.

    use super::*;
    use crate::fleet::OtherTraffic;

    fn scenario_with_other_traffic() -> Scenario {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut s = Scenario::load(&root.join("tests/data/planner/scenario.toml")).unwrap();
        // A second class (the same new profile under another id), so the split is visible.
        let mut worn = s.fleet.wheel_classes[0].clone();
        worn.id = "second".into();
        s.fleet.wheel_classes.push(worn);
        s.fleet.other_traffic.push(OtherTraffic {
            id: "freight".into(),
            vehicle_type: 0,
            nodes: vec!["A".into(), "B".into()],
            runs_per_day: 3.0,
            both_directions: true,
            class_probabilities: vec![0.25, 0.75],
            variation: ClassVariation::Fixed,
        });
        let route = s
            .network
            .route(&s.fleet.other_traffic[0].nodes, "test")
            .unwrap();
        s.other_traffic_routes.push(route);
        s
    }

    fn one_sample() -> PlanOptions {
        PlanOptions {
            samples: 1,
            seed: 7,
            threads: Some(1),
            shard: Shard::WHOLE,
            max_minutes: None,
            progress: false,
        }
    }

    #[test]
    fn an_input_error_names_its_file_once() {
        let file = Path::new("fleets/vehicles/x.toml");
        assert_eq!(
            input_text(file, "fleets/vehicles/x.toml: missing field `name`"),
            "fleets/vehicles/x.toml: missing field `name`"
        );
        assert_eq!(
            input_text(file, "no carbody mass"),
            "fleets/vehicles/x.toml: no carbody mass"
        );
    }

    #[test]
    fn other_traffic_enters_the_rail_mix_with_its_axles_and_classes() {
        let s = scenario_with_other_traffic();
        let p = prepare(&s, &one_sample()).unwrap();
        let days = s.run.horizon_days as usize;
        let traffic = crate::planner::sample::daily_traffic(&s, &p.reference, days);
        let line = s.network.section_index("L1").unwrap();
        let mut checked = 0;
        for spec in p.rail_specs.iter().filter(|r| r.cell.section == line) {
            let t = line * 3 + spec.cell.track.index();
            let all: f64 = traffic.track[t].iter().map(|d| d.0).sum();
            let other = 3.0 * days as f64 * f64::from(s.fleet.vehicle_types[0].axles);
            let share =
                |set: usize| -> f64 { spec.mix.iter().filter(|m| m.1 == set).map(|m| m.2).sum() };
            let classes = p.start_sets.len();
            let (first, second) = (share(classes), share(classes + 1));
            assert!((spec.mix.iter().map(|m| m.2).sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(
                (first + second - other / all).abs() < 1e-12,
                "{:?}",
                spec.mix
            );
            assert!((second - 3.0 * first).abs() < 1e-12, "{:?}", spec.mix);
            checked += 1;
        }
        assert_eq!(checked, 2, "both tracks of the line");
    }

    #[test]
    fn a_rail_under_two_wheel_states_takes_their_share_weighted_loads() {
        // Seed 003's w = Σ_j w_j p_j: a rail run against a mix of the new wheels (p 0.3) and
        // the same wheels after 1000 km of their own reference trajectory (p 0.7) takes, on
        // every node of both rails, 0.3 × the new wheels' load + 0.7 × the worn wheels'.
        // Each state is solved on its own (its own warm start); 1e-9 of the largest depth
        // leaves room for the summation order only.
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut s = Scenario::load(&root.join("tests/data/planner/scenario.toml")).unwrap();
        // The states are given below; the trajectories need not find their own.
        s.planner.rail_wheel_states = 1;
        let p = prepare(&s, &one_sample()).unwrap();
        let trajectories = build_trajectories(&s, &p).unwrap();
        let new = p.start_sets[0].1.clone();
        let worn = {
            let mut t = trajectories.wheels[0][0].lock().unwrap();
            t.extend_to(1000e3);
            t.steps.last().unwrap().profiles.clone()
        };
        assert_ne!(worn, new, "the wheels wore");
        let spec = p
            .rail_specs
            .iter()
            .find(|r| r.cell.radius_m.is_some_and(|r| r.abs() < 1000.0))
            .expect("a curved rail");
        let state = s.planner.load_states()[0];
        let loads = |states: WheelStates| {
            let mut t =
                rail_trajectory(&s, &p, spec, (state, &[&states]), step_settings(&s)).unwrap();
            let rails = t.steps[0].profiles.clone();
            t.loads_at(&rails).unwrap().unwrap()
        };
        let state = |profiles: &Vec<Profile>, share: f64| RailWheelState {
            profiles: profiles.clone(),
            share,
            approach: Vec::new(),
        };
        // The single-state runs keep the other state at share 0, so that every state's solve
        // starts where it starts in the mix (a worn state from the new one's equilibrium; a
        // cold start lands within the solver's tolerance of it, ~1e-6 of the loads, which
        // is not what this test is about).
        let mixed = loads(vec![state(&new, 0.3), state(&worn, 0.7)]);
        let only_new = loads(vec![state(&new, 1.0), state(&worn, 0.0)]);
        let only_worn = loads(vec![state(&new, 0.0), state(&worn, 1.0)]);
        for r in 0..2 {
            let peak = mixed[r].max_depth();
            assert!(peak > 0.0, "rail {r} wears");
            for (i, d) in mixed[r].depth.iter().enumerate() {
                let sum = 0.3 * only_new[r].depth[i] + 0.7 * only_worn[r].depth[i];
                assert!(
                    (d - sum).abs() <= 1e-9 * peak,
                    "rail {r} node {i}: {d} vs {sum}"
                );
            }
        }
        let differs = (0..only_new[0].depth.len()).any(|i| {
            (only_new[0].depth[i] - only_worn[0].depth[i]).abs() > 1e-3 * mixed[0].max_depth()
        });
        assert!(differs, "the two states load the rail differently");
    }
}
