//! The load cells of a plan with their rails loaded: each vehicle type's wheel cells
//! ([`crate::planner::cells::wheel_cells`], the distinct steady-curving situations its wheels
//! meet, with their share of the running), and the distinct rail curves — the rails of the
//! layout grouped by a [`RailCurveKey`], each group one rail trajectory — with the traffic
//! mix that wears them.
//!
//! Curves of one radius band, hand, cant (to 10 mm) and speed (to 5 km/h) with the same
//! rails, gauge, friction, lubrication and traffic share a rail trajectory (the first one's
//! geometry): the rail-side analogue of the wheel cells' bands. With time-domain loads every
//! section keeps its own rails: its irregularity realisation is its own.
//!
//! Units: m, m/s; shares are fractions of a vehicle type's running (wheel cells) or of a
//! track's axle passages (traffic mix).

use std::collections::HashMap;
use std::path::PathBuf;

use crate::fleet::ClassVariation;
use crate::network::{Direction, FrictionClass, RailSide, TrackUse};
use crate::operation::{LeadingEnd, VehicleHistory};
use crate::planner::cells::{
    rail_cells, travel_friction_classes, travel_lubrication, travel_rails, wheel_cells, RailCell,
    RailCurveSide, SectionTrack,
};
use crate::planner::error::PlannerError;
use crate::planner::record::{ProfileGrid, RailInfo};
use crate::planner::sample::other_traffic_tracks;
use crate::planner::wheel_layout::{cached, grid_on};
use crate::profile::io::ProfileCache;
use crate::profile::{Profile, ProfileKind};
use crate::scenario::planner_settings::{CellSource, LoadModel};
use crate::scenario::Scenario;
use crate::vehicle::setup::Rails;
use crate::wear::Lubrication;

/// A wheel cell with its rails loaded.
#[derive(Debug, Clone)]
pub(super) struct WeightedCellSpec {
    pub radius_m: f64,
    pub cant_m: f64,
    pub speed_mps: f64,
    pub leading: LeadingEnd,
    pub rails: Rails,
    pub friction_classes: [FrictionClass; 2],
    pub lubrication: [Lubrication; 2],
    pub share: f64,
    /// Section whose irregularities stand for the cell's (time-domain loads).
    pub section: usize,
}

/// A vehicle type on a track: its share of the track's axle passages, with the rail wheel
/// set it runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TrafficShare {
    pub vehicle_type: usize,
    /// Index into the rail wheel sets (the start sets, then the other traffic's classes).
    pub wheel_set: usize,
    pub axle_share: f64,
}

/// A distinct rail curve: geometry, rails, traffic mix.
#[derive(Debug, Clone)]
pub(super) struct RailSpec {
    pub cell: RailCell,
    pub rails: Rails,
    pub friction_classes: [FrictionClass; 2],
    pub lubrication: [Lubrication; 2],
    pub grids: [ProfileGrid; 2],
    pub mix: Vec<TrafficShare>,
}

/// What makes two rail cells one rail trajectory (see the module docs); floats enter by
/// their bits (gauge, axle shares) or rounded to the stated resolution.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct RailCurveKey {
    /// Time-domain loads: the section (its own irregularities); quasi-static: `None`.
    own_track: Option<usize>,
    friction_classes: [FrictionClass; 2],
    lubrication: [Lubrication; 2],
    /// Curve class of the radius and whether it turns left (`None`: straight).
    band: Option<(usize, bool)>,
    cant_10mm: i64,
    speed_5kmh: i64,
    leading_two_tenths: i64,
    rails: [PathBuf; 2],
    gauge_bits: u64,
    mix: Vec<(usize, usize, u64)>,
}

/// The rails of the layout: the distinct curves, and per section rail (two per rail cell,
/// left then right) its report record, its curve and side of travel, its (section, track).
pub(super) struct RailLayout {
    pub specs: Vec<RailSpec>,
    pub rails: Vec<RailInfo>,
    /// Per section rail: its rail curve and side of travel.
    pub rail_of: Vec<RailCurveSide>,
    /// Per section rail: its section and track.
    pub rail_track: Vec<SectionTrack>,
}

/// The wheel sets the rails see: the start sets (same indices), then each other traffic's
/// wheel class with a positive probability, its profile on every wheel of its vehicle type;
/// and the index of each (vehicle type, class) among them.
pub(super) struct RailWheelSets {
    pub sets: Vec<(usize, Vec<Profile>)>,
    pub of_class: HashMap<TypeClass, usize>,
}

/// A wheel class on a vehicle type (indices into the fleet's vehicle types and wheel
/// classes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) struct TypeClass {
    pub vehicle_type: usize,
    pub class: usize,
}

impl TypeClass {
    fn of(vehicle_type: usize, class: usize) -> Self {
        TypeClass {
            vehicle_type,
            class,
        }
    }
}

/// The rails of profile files `paths` (left, right of travel) at gauge `gauge_m`, with the
/// standard inclination.
pub(crate) fn rails_of(
    files: &mut ProfileCache,
    paths: &[PathBuf; 2],
    gauge_m: f64,
) -> Result<Rails, PlannerError> {
    Ok(Rails {
        profiles: [
            cached(files, &paths[0], ProfileKind::Rail)?,
            cached(files, &paths[1], ProfileKind::Rail)?,
        ],
        gauge_m,
        inclination: Rails::standard().inclination,
    })
}

/// Per vehicle type: its wheel cells from the reference histories, each with the rails and
/// gauge of its own sections.
pub(super) fn wheel_cell_specs(
    scenario: &Scenario,
    reference: &[VehicleHistory],
    files: &mut ProfileCache,
) -> Result<Vec<Vec<WeightedCellSpec>>, PlannerError> {
    let fleet = &scenario.fleet;
    let time_domain = matches!(scenario.planner.loads, LoadModel::TimeDomain(_));
    let bins = match scenario.planner.cells {
        CellSource::Network => None,
        CellSource::VirtualTrack => Some(&scenario.virtual_track),
    };
    let mut by_type = Vec::new();
    for (t, vt) in fleet.vehicle_types.iter().enumerate() {
        let hs: Vec<_> = reference
            .iter()
            .filter(|h| fleet.vehicles[h.vehicle].vehicle_type == t)
            .collect();
        let cells = wheel_cells(&scenario.network, &hs, time_domain, bins)
            .map_err(|e| PlannerError::Setup(format!("wheel cells of {}: {e}", vt.id)))?;
        let specs = cells
            .into_iter()
            .map(|c| {
                Ok(WeightedCellSpec {
                    radius_m: c.radius_m,
                    cant_m: c.cant_m,
                    speed_mps: c.speed_mps,
                    leading: c.leading,
                    // The cell's own gauge: until issue 17's review every wheel cell had the
                    // gauge of section 0.
                    rails: rails_of(files, &c.rails, c.gauge_m)?,
                    friction_classes: c.friction_classes,
                    lubrication: c.lubrication,
                    share: c.share,
                    section: c.section,
                })
            })
            .collect::<Result<Vec<_>, PlannerError>>()?;
        by_type.push(specs);
    }
    Ok(by_type)
}

/// The rail wheel sets: `start_sets`, then the other traffic's classes.
pub(super) fn rail_wheel_sets(
    scenario: &Scenario,
    files: &mut ProfileCache,
    start_sets: &[(usize, Vec<Profile>)],
) -> Result<RailWheelSets, PlannerError> {
    let fleet = &scenario.fleet;
    let mut out = RailWheelSets {
        sets: start_sets.to_vec(),
        of_class: HashMap::new(),
    };
    for o in &fleet.other_traffic {
        let vt = &fleet.vehicle_types[o.vehicle_type];
        for (j, p) in o.class_probabilities.iter().enumerate() {
            if *p <= 0.0 || out.of_class.contains_key(&TypeClass::of(o.vehicle_type, j)) {
                continue;
            }
            let profile = cached(files, &fleet.wheel_classes[j].profile, ProfileKind::Wheel)?;
            out.sets
                .push((o.vehicle_type, vec![profile; 2 * vt.axles as usize]));
            out.of_class
                .insert(TypeClass::of(o.vehicle_type, j), out.sets.len() - 1);
        }
    }
    Ok(out)
}

/// The rails of the layout and their distinct curves.
pub(super) fn rail_layout(
    scenario: &Scenario,
    reference: &[VehicleHistory],
    files: &mut ProfileCache,
    vehicle_set: &[usize],
    wheel_sets: &RailWheelSets,
) -> Result<RailLayout, PlannerError> {
    let mut out = RailLayout {
        specs: Vec::new(),
        rails: Vec::new(),
        rail_of: Vec::new(),
        rail_track: Vec::new(),
    };
    let mut index_of: HashMap<RailCurveKey, usize> = HashMap::new();
    for cell in rail_cells(&scenario.network, reference) {
        let section = scenario.network.section(cell.section);
        let paths = travel_rails(section, cell.direction);
        let gauge_m = section.geometry.nominal_gauge_m();
        let rails = rails_of(files, &paths, gauge_m)?;
        let friction_classes = travel_friction_classes(section, cell.direction);
        let lubrication = travel_lubrication(section, cell.direction);
        let mix = traffic_mix(
            scenario,
            reference,
            &cell,
            vehicle_set,
            &wheel_sets.of_class,
        );
        let key = RailCurveKey {
            own_track: match scenario.planner.loads {
                LoadModel::TimeDomain(_) => Some(cell.section),
                LoadModel::QuasiStatic => None,
            },
            friction_classes,
            lubrication,
            band: cell
                .radius_m
                .map(|r| (crate::operation::curve_class_of(r.abs()), r > 0.0)),
            cant_10mm: (cell.cant_m / 0.010).round() as i64,
            speed_5kmh: (cell.speed_mps * 3.6 / 5.0).round() as i64,
            leading_two_tenths: (cell.leading_two_share * 10.0).round() as i64,
            rails: paths.clone(),
            gauge_bits: gauge_m.to_bits(),
            mix: mix
                .iter()
                .map(|m| (m.vehicle_type, m.wheel_set, m.axle_share.to_bits()))
                .collect(),
        };
        let spec_index = match index_of.get(&key) {
            Some(&i) => i,
            None => {
                let p = &scenario.planner;
                out.specs.push(RailSpec {
                    cell,
                    grids: [
                        grid_on(&rails.profiles[0], p.rail_nodes, p.grid_points)?,
                        grid_on(&rails.profiles[1], p.rail_nodes, p.grid_points)?,
                    ],
                    rails,
                    friction_classes,
                    lubrication,
                    mix,
                });
                index_of.insert(key, out.specs.len() - 1);
                out.specs.len() - 1
            }
        };
        out.push_section_rails(scenario, &cell, spec_index);
    }
    Ok(out)
}

impl RailLayout {
    /// The two rails of `cell`'s track (left, then right of the section's forward
    /// direction), on curve `spec_index`.
    fn push_section_rails(&mut self, scenario: &Scenario, cell: &RailCell, spec_index: usize) {
        let section = scenario.network.section(cell.section);
        let track_name = match cell.track {
            TrackUse::Single => "single",
            TrackUse::ForwardTrack => "up",
            TrackUse::ReverseTrack => "down",
        };
        for side in [RailSide::Left, RailSide::Right] {
            // Index of this section rail among the rails left/right of travel.
            let travel_index = match (cell.direction, side) {
                (Direction::Forward, RailSide::Left) | (Direction::Reverse, RailSide::Right) => 0,
                _ => 1,
            };
            self.rails.push(RailInfo {
                label: format!("{}/{}/{}", section.id, track_name, side.name()),
                section: section.id.clone(),
                track: track_name.into(),
                side: side.name().into(),
                min_radius_m: cell.radius_m.map(f64::abs),
                grid: self.specs[spec_index].grids[travel_index].clone(),
            });
            self.rail_of.push(RailCurveSide {
                curve: spec_index,
                travel_side: travel_index,
            });
            self.rail_track.push(SectionTrack {
                section: cell.section,
                track: cell.track.index(),
            });
        }
    }
}

/// Axle shares on a track: the fleet's vehicle types from the reference sample, each with
/// the start set of its first vehicle as its wheels, and the other traffic at its daily rate
/// over the horizon, split over its wheel classes by their mean probabilities
/// ([`mean_class_probabilities`]).
fn traffic_mix(
    scenario: &Scenario,
    reference: &[VehicleHistory],
    cell: &RailCell,
    vehicle_set: &[usize],
    class_sets: &HashMap<TypeClass, usize>,
) -> Vec<TrafficShare> {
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
    let share = |vehicle_type, wheel_set, axle_share| TrafficShare {
        vehicle_type,
        wheel_set,
        axle_share,
    };
    let mut out: Vec<TrafficShare> = (0..axles.len())
        .filter(|&t| axles[t] > 0.0)
        .filter_map(|t| {
            let v = fleet.vehicles.iter().position(|v| v.vehicle_type == t)?;
            Some(share(t, vehicle_set[v], axles[t]))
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
            if let Some(&set) = class_sets.get(&TypeClass::of(o.vehicle_type, j)) {
                out.push(share(o.vehicle_type, set, total * pj));
            }
        }
    }
    let total: f64 = out.iter().map(|m| m.axle_share).sum();
    out.into_iter()
        .filter(|m| m.axle_share > 0.0)
        .map(|m| TrafficShare {
            axle_share: m.axle_share / total,
            ..m
        })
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
