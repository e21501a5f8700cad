//! The planner's wear check of the statistical virtual track (issue 8, item 5): the wheel
//! wear rates the virtual track gives against those of the full network it stands for, both
//! computed with the planner's deterministic core (steady curving → patches → wear law,
//! [`QuasiStaticCore::loads`]).
//!
//! # Method
//!
//! Per vehicle type of the fleet, with the initial wheels of its first vehicle (fleet
//! order), and per planner friction state μ (weight w_μ, `[planner.friction]`):
//!
//! * **Full network**: every constant-curvature piece of every section, in each direction,
//!   is a situation — signed radius relative to the direction of travel, outer-rail cant,
//!   the section's line speed in that direction, the rails left and right of travel
//!   ([`travel_rails`]) at the section's nominal gauge — weighted by its length × passes in
//!   that direction (the traffic the virtual track was built from). Identical situations are
//!   merged, their weights summed, so each is solved once.
//! * **Virtual track**: each curved class k at (R_k, h_k, V_k) with weight p_k, run half as
//!   a left and half as a right curve (classes carry |κ| only), on the rails of the
//!   network's first section run forward at its nominal gauge (an assumption: the classes
//!   do not record rails).
//! * **Straight track**: pieces and classes with radius above
//!   [`STRAIGHT_RADIUS_M`] (3000 m) and the straight class have zero quasi-static wear, as in
//!   the planner: their creepages are below the wear threshold (see [`crate::planner::cells`]).
//!
//! Per wheel, the depth distributions per metre run are averaged with the weights of the
//! situations (full) or classes (virtual track) — straight track included, with zero load —
//! and then over the friction states with w_μ. From that mean distribution d̄:
//!
//! * worn area rate = Σ_i d̄_i w_i (trapezoid weights of the profile nodes), in
//!   mm² per 1000 km;
//! * max-depth rate = max_i d̄_i, in mm per 1000 km (the depth after running the mix).
//!
//! The fleet means are the means over all wheels of the vehicle. For a vehicle symmetric
//! fore–aft and left–right on mirror-symmetric rails, a left curve wears wheel (axle j,
//! side a) as the mirrored right curve wears (axle j, side b), so the mean over all wheels
//! does not depend on the curve's hand; with [`LeadingEnd::One`] always leading, it does not
//! depend on the leading end either. The per-wheel rates do depend on the hand mix, which
//! the virtual track sets to one half.
//!
//! # Failures
//!
//! A situation whose steady curving fails (no equilibrium within the accepted residual,
//! lost contact) is reported with its radius, cant, speed and μ, never dropped silently. For
//! that friction state:
//!
//! * a failed **full-network** situation's weight is removed from the full network and from
//!   the virtual-track class it falls into (the class keeps its R_k, h_k, V_k; its weight
//!   shrinks by the failed vehicle-km share);
//! * a failed **virtual-track** class (either hand) is removed with every full-network
//!   situation that falls into it;
//!
//! and both sides are renormalised to the weight that remains, so the comparison stays
//! like for like.
//!
//! Units: SI inside (m, m/s, depth m per m run); the report's rates are mm² and mm per
//! 1000 km. References: seed 002 §6 (virtual track, Table 1), seed 000 eq. 4–6 (wear load
//! per metre run of a steady run).

use std::collections::HashMap;
use std::path::PathBuf;

use rayon::prelude::*;

use crate::fleet::{Fleet, InitialProfile};
use crate::network::{Direction, Network, VirtualTrack};
use crate::operation::LeadingEnd;
use crate::planner::cells::{travel_rails, STRAIGHT_RADIUS_M};
use crate::planner::error::PlannerError;
use crate::planner::load_cells::rails_of;
use crate::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use crate::planner::wheel_layout::cached;
use crate::profile::io::ProfileCache;
use crate::profile::{Profile, ProfileKind};
use crate::scenario::Scenario;
use crate::vehicle::setup::Rails;
use crate::vehicle::{VehicleError, VehicleModel};
use crate::wear::{Lubrication, WearGrid, WearLaw, WearLoad};

/// Metres per 1000 km.
const PER_1000_KM: f64 = 1e6;
/// m² → mm².
const MM2_PER_M2: f64 = 1e6;
/// m → mm.
const MM_PER_M: f64 = 1e3;

/// Input that cannot give a wear check.
#[derive(Debug, thiserror::Error)]
pub enum WearCheckError {
    #[error(
        "{fleet}: the fleet has no vehicles simulated wheel by wheel (vehicle_series or \
        vehicle): the wear check needs a vehicle's initial wheels"
    )]
    NoVehicles { fleet: PathBuf },
    #[error("{fleet}: vehicle_type[{index}].model (vehicle type {vehicle_type}): {source}")]
    Model {
        fleet: PathBuf,
        index: usize,
        vehicle_type: String,
        source: Box<VehicleError>,
    },
    #[error(
        "{fleet}: vehicle_type[{index}].axles = {fleet_axles} (vehicle type {vehicle_type}): \
        its model {model} has {model_axles} wheelsets"
    )]
    AxleMismatch {
        fleet: PathBuf,
        index: usize,
        vehicle_type: String,
        fleet_axles: u32,
        model: PathBuf,
        model_axles: usize,
    },
    /// A wheel or rail profile file that cannot be read (the error names the file).
    #[error(transparent)]
    Profile(#[from] PlannerError),
    #[error("traffic: {given} sections given for a network of {expected} sections")]
    TrafficShape { given: usize, expected: usize },
    #[error(
        "traffic of section {section} ({id}) = {value}: passes must be finite and not negative"
    )]
    BadTraffic {
        section: usize,
        id: String,
        value: f64,
    },
}

/// One steady-curving situation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Situation {
    /// Signed radius relative to the direction of travel (> 0: a left curve), m.
    pub radius_m: f64,
    /// Raise of the outer rail, m.
    pub cant_m: f64,
    pub speed_mps: f64,
    /// Index into [`WearCheck::rails`].
    pub rails: usize,
}

impl Situation {
    fn key(&self) -> [u64; 4] {
        [
            self.radius_m.to_bits(),
            self.cant_m.to_bits(),
            self.speed_mps.to_bits(),
            self.rails as u64,
        ]
    }
}

/// A situation of one side of the comparison with its weight.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    /// Index into the distinct situations.
    situation: usize,
    /// Vehicle-km (full network) or share of the class weight (virtual track).
    weight: f64,
    /// Virtual-track class the situation belongs to.
    class: Option<usize>,
}

/// A vehicle type with the wheels the check runs.
#[derive(Debug, Clone)]
struct CheckedType {
    id: String,
    model: VehicleModel,
    wheels: Vec<Profile>,
    labels: Vec<String>,
}

/// Everything the check solves, set up from a scenario and its virtual track.
#[derive(Debug, Clone)]
pub struct WearCheck {
    types: Vec<CheckedType>,
    /// Vehicle types of the fleet without vehicles (not checked).
    pub skipped_types: Vec<String>,
    /// Rail sets (left, right of travel), their labels (file names, gauge) and their keys
    /// (files, gauge bits).
    pub rails: Vec<Rails>,
    pub rail_labels: Vec<String>,
    rail_keys: Vec<([PathBuf; 2], u64)>,
    /// Distinct situations to solve (curved, radius ≤ [`STRAIGHT_RADIUS_M`]).
    pub situations: Vec<Situation>,
    full: Vec<Entry>,
    /// Vehicle-km of all the network's traffic, straight track included.
    full_total: f64,
    virtual_track: Vec<Entry>,
    /// p_k of each class.
    class_weights: Vec<f64>,
    friction: Vec<(f64, f64)>,
    law: WearLaw,
}

/// A full-network and a virtual-track value of one rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateComparison {
    pub full: f64,
    pub virtual_track: f64,
}

impl RateComparison {
    /// (virtual − full) / full; `None` when the full-network value is zero.
    pub fn relative_error(&self) -> Option<f64> {
        if self.full == 0.0 {
            return (self.virtual_track == 0.0).then_some(0.0);
        }
        Some((self.virtual_track - self.full) / self.full)
    }
}

/// Rates of one wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelRates {
    /// "axle1/a", …
    pub wheel: String,
    /// Worn area, mm² per 1000 km.
    pub area_mm2_per_1000km: RateComparison,
    /// Largest depth, mm per 1000 km.
    pub max_depth_mm_per_1000km: RateComparison,
}

/// Rates of one vehicle type.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeRates {
    pub vehicle_type: String,
    pub wheels: Vec<WheelRates>,
    /// Means over all wheels.
    pub mean_area_mm2_per_1000km: RateComparison,
    pub mean_max_depth_mm_per_1000km: RateComparison,
    /// Share of the full network's vehicle-km excluded by failures, friction-weighted.
    pub excluded_full_share: f64,
    /// Share of the virtual track's weight excluded by failures, friction-weighted.
    pub excluded_virtual_share: f64,
}

/// Which side of the comparison a failed situation belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailedIn {
    FullNetwork,
    VirtualTrack,
    Both,
}

impl FailedIn {
    pub fn name(self) -> &'static str {
        match self {
            FailedIn::FullNetwork => "full network",
            FailedIn::VirtualTrack => "virtual track",
            FailedIn::Both => "full network and virtual track",
        }
    }
}

/// A steady-curving solve that failed.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveFailure {
    pub vehicle_type: String,
    pub situation: Situation,
    pub friction: f64,
    pub failed_in: FailedIn,
    pub reason: String,
}

/// The outcome of the check.
#[derive(Debug, Clone, PartialEq)]
pub struct WearCheckReport {
    pub types: Vec<TypeRates>,
    pub skipped_types: Vec<String>,
    /// Distinct situations solved per vehicle type and friction state.
    pub situations: usize,
    /// Steady-curving solves run (situations × friction states × vehicle types).
    pub solves: usize,
    pub failures: Vec<SolveFailure>,
    /// Largest equilibrium residual of a solve (over the vehicle weight; below
    /// [`crate::vehicle::curving::RESIDUAL_TOLERANCE`]).
    pub worst_residual: f64,
    /// Rails the virtual track ran on.
    pub virtual_rails: String,
}

impl WearCheck {
    /// Sets up the check of `vt`, built from `network` under `passes[section] = [forward,
    /// reverse]`, for the scenario's fleet, friction states and wear law.
    pub fn new(
        scenario: &Scenario,
        vt: &VirtualTrack,
        passes: &[[f64; 2]],
    ) -> Result<Self, WearCheckError> {
        let network = &scenario.network;
        check_traffic(network, passes)?;
        let mut files = ProfileCache::new();
        let (types, skipped_types) = checked_types(&scenario.fleet, &mut files)?;
        let mut check = WearCheck {
            types,
            skipped_types,
            rails: Vec::new(),
            rail_labels: Vec::new(),
            rail_keys: Vec::new(),
            situations: Vec::new(),
            full: Vec::new(),
            full_total: 0.0,
            virtual_track: Vec::new(),
            class_weights: vt.classes.iter().map(|c| c.weight).collect(),
            friction: scenario.planner.friction.clone(),
            law: scenario.planner.wear_law,
        };
        let mut index = SituationIndex::default();
        check.add_network(network, passes, vt, &mut files, &mut index)?;
        check.add_virtual_track(network, vt, &mut files, &mut index)?;
        Ok(check)
    }

    /// Steady-curving solves [`WearCheck::run`] will make.
    pub fn solves(&self) -> usize {
        self.types.len() * self.friction.len() * self.situations.len()
    }

    fn rails_index(
        &mut self,
        files: &mut ProfileCache,
        network: &Network,
        section: usize,
        direction: Direction,
    ) -> Result<usize, WearCheckError> {
        let s = network.section(section);
        let paths = travel_rails(s, direction);
        let gauge_m = s.geometry.nominal_gauge_m();
        let key = (paths.clone(), gauge_m.to_bits());
        if let Some(i) = self.rail_keys.iter().position(|k| *k == key) {
            return Ok(i);
        }
        let name = |p: &PathBuf| {
            p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            )
        };
        self.rails.push(rails_of(files, &paths, gauge_m)?);
        self.rail_labels.push(format!(
            "{} (left), {} (right), gauge {:.1} mm",
            name(&paths[0]),
            name(&paths[1]),
            gauge_m * MM_PER_M
        ));
        self.rail_keys.push(key);
        Ok(self.rails.len() - 1)
    }

    fn add_network(
        &mut self,
        network: &Network,
        passes: &[[f64; 2]],
        vt: &VirtualTrack,
        files: &mut ProfileCache,
        index: &mut SituationIndex,
    ) -> Result<(), WearCheckError> {
        let mut merged: HashMap<usize, usize> = HashMap::new();
        for (i, section) in network.sections().iter().enumerate() {
            for (d, direction) in [Direction::Forward, Direction::Reverse]
                .into_iter()
                .enumerate()
            {
                let n = passes[i][d];
                if n == 0.0 {
                    continue;
                }
                let rails = self.rails_index(files, network, i, direction)?;
                for p in section.pieces() {
                    let weight = n * p.length_m;
                    self.full_total += weight;
                    if p.radius_m() > STRAIGHT_RADIUS_M {
                        continue;
                    }
                    let k = p.curvature_along(direction);
                    let situation = Situation {
                        radius_m: 1.0 / k,
                        cant_m: p.cant_outer_m(),
                        speed_mps: section.speed_mps(direction),
                        rails,
                    };
                    let s = index.of(situation, &mut self.situations);
                    match merged.get(&s) {
                        Some(&e) => self.full[e].weight += weight,
                        None => {
                            merged.insert(s, self.full.len());
                            self.full.push(Entry {
                                situation: s,
                                weight,
                                class: vt.class_of(p.curvature_per_m, p.cant_outer_m()),
                            });
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn add_virtual_track(
        &mut self,
        network: &Network,
        vt: &VirtualTrack,
        files: &mut ProfileCache,
        index: &mut SituationIndex,
    ) -> Result<(), WearCheckError> {
        let rails = self.rails_index(files, network, 0, Direction::Forward)?;
        for (k, c) in vt.classes.iter().enumerate() {
            if c.straight || c.mean_radius_m > STRAIGHT_RADIUS_M {
                continue;
            }
            for sign in [1.0, -1.0] {
                let situation = Situation {
                    radius_m: sign * c.mean_radius_m,
                    cant_m: c.cant_m,
                    speed_mps: c.speed_mps,
                    rails,
                };
                self.virtual_track.push(Entry {
                    situation: index.of(situation, &mut self.situations),
                    weight: 0.5 * c.weight,
                    class: Some(k),
                });
            }
        }
        Ok(())
    }

    /// Solves every situation for every vehicle type and friction state — in parallel over
    /// the situations (rayon), each worker with its own contact-table cache; a solve does
    /// not depend on the cache's state, so neither do the results — calling `on_solve`
    /// after each solve, and compares the two sides.
    pub fn run(&self, on_solve: &(dyn Fn() + Sync)) -> WearCheckReport {
        let mut types = Vec::new();
        let mut failures = Vec::new();
        let mut worst_residual: f64 = 0.0;
        for t in &self.types {
            let mut sums = TypeSums::new(&t.wheels);
            for &(mu, w_mu) in &self.friction {
                let (loads, residual) = self.solve_all(t, mu, on_solve);
                worst_residual = worst_residual.max(residual);
                let failed: Vec<bool> = loads.iter().map(Result::is_err).collect();
                failures.extend(self.failures_of(t, mu, &loads));
                self.accumulate(&mut sums, &loads, &failed, w_mu);
            }
            types.push(sums.rates(t));
        }
        WearCheckReport {
            types,
            skipped_types: self.skipped_types.clone(),
            situations: self.situations.len(),
            solves: self.solves(),
            failures,
            worst_residual,
            virtual_rails: self.virtual_track.first().map_or_else(String::new, |e| {
                self.rail_labels[self.situations[e.situation].rails].clone()
            }),
        }
    }

    /// The loads of every situation at friction `mu`, and the largest equilibrium residual
    /// accepted.
    fn solve_all(
        &self,
        t: &CheckedType,
        mu: f64,
        on_solve: &(dyn Fn() + Sync),
    ) -> (Vec<Result<Vec<WearLoad>, String>>, f64) {
        let solved: Vec<(Result<Vec<WearLoad>, String>, f64)> = self
            .situations
            .par_iter()
            .map_init(
                || QuasiStaticCore::new(&t.model, self.law),
                |core, s| {
                    let case = CurveCase {
                        radius_m: s.radius_m,
                        cant_m: s.cant_m,
                        speed_mps: s.speed_mps,
                        leading: LeadingEnd::One,
                        friction: [mu; 2],
                        // The check compares the geometry of the two tracks' situations at
                        // one friction; lubrication is not a class dimension of the
                        // virtual track, so both sides are loaded dry.
                        lubrication: [Lubrication::Dry; 2],
                        track_section: None,
                        payload_state: 0,
                    };
                    let out = core
                        .loads(&t.wheels, &self.rails[s.rails], &case, true, None)
                        .map(|l| l.wheels)
                        .map_err(|e| e.to_string());
                    on_solve();
                    // A core's worst residual only grows: the largest over the results is
                    // the largest of all solves.
                    (out, core.worst_residual)
                },
            )
            .collect();
        let worst = solved.iter().map(|(_, r)| *r).fold(0.0, f64::max);
        (solved.into_iter().map(|(l, _)| l).collect(), worst)
    }

    fn failures_of(
        &self,
        t: &CheckedType,
        mu: f64,
        loads: &[Result<Vec<WearLoad>, String>],
    ) -> Vec<SolveFailure> {
        let uses = |side: &[Entry], s: usize| side.iter().any(|e| e.situation == s);
        loads
            .iter()
            .enumerate()
            .filter_map(|(s, l)| {
                let reason = l.as_ref().err()?;
                let failed_in = match (uses(&self.full, s), uses(&self.virtual_track, s)) {
                    (true, true) => FailedIn::Both,
                    (false, true) => FailedIn::VirtualTrack,
                    _ => FailedIn::FullNetwork,
                };
                Some(SolveFailure {
                    vehicle_type: t.id.clone(),
                    situation: self.situations[s],
                    friction: mu,
                    failed_in,
                    reason: reason.clone(),
                })
            })
            .collect()
    }

    /// Adds one friction state's mean loads of both sides, with weight `w_mu`.
    fn accumulate(
        &self,
        sums: &mut TypeSums,
        loads: &[Result<Vec<WearLoad>, String>],
        failed: &[bool],
        w_mu: f64,
    ) {
        let weights = self.valid_weights(failed);
        for (entries, side_weights, depth) in [
            (&self.full, &weights.full, &mut sums.full),
            (
                &self.virtual_track,
                &weights.virtual_track,
                &mut sums.virtual_track,
            ),
        ] {
            for (e, &w) in entries.iter().zip(side_weights) {
                let Some(Ok(wheels)) = loads.get(e.situation).filter(|_| w > 0.0) else {
                    continue;
                };
                for (d, load) in depth.iter_mut().zip(wheels) {
                    for (a, b) in d.iter_mut().zip(&load.depth) {
                        *a += w_mu * w * b;
                    }
                }
            }
        }
        sums.excluded_full += w_mu * weights.excluded_full;
        sums.excluded_virtual += w_mu * weights.excluded_virtual;
    }

    /// Normalised weights of every entry of both sides after the exclusions of
    /// failures (module docs).
    fn valid_weights(&self, failed: &[bool]) -> ValidWeights {
        let classes = self.class_weights.len();
        let mut class_failed = vec![false; classes];
        for e in &self.virtual_track {
            if failed[e.situation] {
                if let Some(c) = e.class {
                    class_failed[c] = true;
                }
            }
        }
        let in_failed_class = |e: &Entry| e.class.is_some_and(|c| class_failed[c]);
        // Full network.
        let mut removed_from_class = vec![0.0; classes];
        let mut excluded = 0.0;
        let mut full: Vec<f64> = Vec::with_capacity(self.full.len());
        for e in &self.full {
            if in_failed_class(e) {
                excluded += e.weight;
                full.push(0.0);
            } else if failed[e.situation] {
                excluded += e.weight;
                if let Some(c) = e.class {
                    removed_from_class[c] += e.weight / self.full_total;
                }
                full.push(0.0);
            } else {
                full.push(e.weight);
            }
        }
        let full_norm = self.full_total - excluded;
        full.iter_mut().for_each(|w| *w /= full_norm);
        // Virtual track: a class removed whole, or shrunk by its failed network share.
        let mut excluded_virtual: f64 = (0..classes)
            .filter(|&c| class_failed[c])
            .map(|c| self.class_weights[c])
            .sum();
        excluded_virtual += removed_from_class.iter().sum::<f64>();
        let virtual_norm = 1.0 - excluded_virtual;
        let virtual_track = self
            .virtual_track
            .iter()
            .map(|e| match e.class {
                Some(c) if !class_failed[c] => {
                    (e.weight - 0.5 * removed_from_class[c]).max(0.0) / virtual_norm
                }
                _ => 0.0,
            })
            .collect();
        ValidWeights {
            full,
            virtual_track,
            excluded_full: excluded / self.full_total,
            excluded_virtual,
        }
    }
}

/// Normalised entry weights of one friction state.
struct ValidWeights {
    full: Vec<f64>,
    virtual_track: Vec<f64>,
    excluded_full: f64,
    excluded_virtual: f64,
}

/// Distinct situations by their exact values.
#[derive(Default)]
struct SituationIndex(HashMap<[u64; 4], usize>);

impl SituationIndex {
    fn of(&mut self, s: Situation, list: &mut Vec<Situation>) -> usize {
        *self.0.entry(s.key()).or_insert_with(|| {
            list.push(s);
            list.len() - 1
        })
    }
}

/// Mean depth per metre run of every wheel, both sides, summed over friction states.
struct TypeSums {
    grids: Vec<WearGrid>,
    full: Vec<Vec<f64>>,
    virtual_track: Vec<Vec<f64>>,
    excluded_full: f64,
    excluded_virtual: f64,
}

impl TypeSums {
    fn new(wheels: &[Profile]) -> Self {
        let zeros: Vec<Vec<f64>> = wheels.iter().map(|w| vec![0.0; w.len()]).collect();
        TypeSums {
            grids: wheels.iter().map(WearGrid::new).collect(),
            full: zeros.clone(),
            virtual_track: zeros,
            excluded_full: 0.0,
            excluded_virtual: 0.0,
        }
    }

    fn rates(&self, t: &CheckedType) -> TypeRates {
        let area = |d: &[f64], g: &WearGrid| {
            d.iter().zip(g.weights()).map(|(a, w)| a * w).sum::<f64>() * PER_1000_KM * MM2_PER_M2
        };
        let depth = |d: &[f64]| d.iter().copied().fold(0.0, f64::max) * PER_1000_KM * MM_PER_M;
        let wheels: Vec<WheelRates> = (0..self.grids.len())
            .map(|w| WheelRates {
                wheel: t.labels[w].clone(),
                area_mm2_per_1000km: RateComparison {
                    full: area(&self.full[w], &self.grids[w]),
                    virtual_track: area(&self.virtual_track[w], &self.grids[w]),
                },
                max_depth_mm_per_1000km: RateComparison {
                    full: depth(&self.full[w]),
                    virtual_track: depth(&self.virtual_track[w]),
                },
            })
            .collect();
        TypeRates {
            vehicle_type: t.id.clone(),
            mean_area_mm2_per_1000km: mean_rate(&wheels, |w| w.area_mm2_per_1000km),
            mean_max_depth_mm_per_1000km: mean_rate(&wheels, |w| w.max_depth_mm_per_1000km),
            wheels,
            excluded_full_share: self.excluded_full,
            excluded_virtual_share: self.excluded_virtual,
        }
    }
}

fn mean_rate(wheels: &[WheelRates], f: impl Fn(&WheelRates) -> RateComparison) -> RateComparison {
    let n = wheels.len().max(1) as f64;
    RateComparison {
        full: wheels.iter().map(|w| f(w).full).sum::<f64>() / n,
        virtual_track: wheels.iter().map(|w| f(w).virtual_track).sum::<f64>() / n,
    }
}

fn check_traffic(network: &Network, passes: &[[f64; 2]]) -> Result<(), WearCheckError> {
    if passes.len() != network.sections().len() {
        return Err(WearCheckError::TrafficShape {
            given: passes.len(),
            expected: network.sections().len(),
        });
    }
    for (i, p) in passes.iter().enumerate() {
        if let Some(&value) = p.iter().find(|n| !(n.is_finite() && **n >= 0.0)) {
            return Err(WearCheckError::BadTraffic {
                section: i,
                id: network.section(i).id.clone(),
                value,
            });
        }
    }
    Ok(())
}

/// The vehicle types with vehicles (model, initial wheels of the first vehicle, labels) and
/// the ids of those without.
fn checked_types(
    fleet: &Fleet,
    files: &mut ProfileCache,
) -> Result<(Vec<CheckedType>, Vec<String>), WearCheckError> {
    if fleet.vehicles.is_empty() {
        return Err(WearCheckError::NoVehicles {
            fleet: fleet.source.clone(),
        });
    }
    let mut types = Vec::new();
    let mut skipped = Vec::new();
    for (index, vt) in fleet.vehicle_types.iter().enumerate() {
        let Some(vehicle) = fleet.vehicles.iter().find(|v| v.vehicle_type == index) else {
            skipped.push(vt.id.clone());
            continue;
        };
        let model = load_model(fleet, index)?;
        let wheels = vehicle
            .wheels
            .iter()
            .map(|w| match &w.initial {
                InitialProfile::Class(c) => fleet.wheel_classes[*c].profile.clone(),
                InitialProfile::File(p) => p.clone(),
            })
            .map(|path| cached(files, &path, ProfileKind::Wheel))
            .collect::<Result<Vec<_>, _>>()?;
        let labels = vehicle
            .wheels
            .iter()
            .map(|w| format!("axle{}/{}", w.axle, w.side.name()))
            .collect();
        types.push(CheckedType {
            id: vt.id.clone(),
            model,
            wheels,
            labels,
        });
    }
    Ok((types, skipped))
}

fn load_model(fleet: &Fleet, index: usize) -> Result<VehicleModel, WearCheckError> {
    let vt = &fleet.vehicle_types[index];
    let model = VehicleModel::load(&vt.model).map_err(|e| WearCheckError::Model {
        fleet: fleet.source.clone(),
        index,
        vehicle_type: vt.id.clone(),
        source: Box::new(e),
    })?;
    if model.wheelsets.len() != vt.axles as usize {
        return Err(WearCheckError::AxleMismatch {
            fleet: fleet.source.clone(),
            index,
            vehicle_type: vt.id.clone(),
            fleet_axles: vt.axles,
            model: vt.model.clone(),
            model_axles: model.wheelsets.len(),
        });
    }
    model_at_mean_payload(&model, vt).map_err(|message| {
        WearCheckError::Profile(PlannerError::Input {
            file: fleet.source.clone(),
            message,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two classes: class 0 (p 0.6) holds network situations 0 (weight 40) and 1 (20);
    /// class 1 (p 0.2) holds situation 2 (20); 20 vehicle-km straight (p 0.2). Virtual-track
    /// situations 3, 4 (class 0) and 5, 6 (class 1), half the class weight each.
    fn two_class_check() -> WearCheck {
        let entry = |situation, weight, class| Entry {
            situation,
            weight,
            class: Some(class),
        };
        WearCheck {
            types: Vec::new(),
            skipped_types: Vec::new(),
            rails: Vec::new(),
            rail_labels: Vec::new(),
            rail_keys: Vec::new(),
            situations: Vec::new(),
            full: vec![entry(0, 40.0, 0), entry(1, 20.0, 0), entry(2, 20.0, 1)],
            full_total: 100.0,
            virtual_track: vec![
                entry(3, 0.3, 0),
                entry(4, 0.3, 0),
                entry(5, 0.1, 1),
                entry(6, 0.1, 1),
            ],
            class_weights: vec![0.6, 0.2, 0.2],
            friction: vec![(0.3, 1.0)],
            law: WearLaw::default_named("tgamma").expect("built-in law"),
        }
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15)
    }

    #[test]
    fn without_failures_the_weights_are_the_shares() {
        let w = two_class_check().valid_weights(&[false; 7]);
        assert!(close(&w.full, &[0.4, 0.2, 0.2]), "{:?}", w.full);
        assert!(close(&w.virtual_track, &[0.3, 0.3, 0.1, 0.1]));
        assert_eq!((w.excluded_full, w.excluded_virtual), (0.0, 0.0));
    }

    /// Network situation 1 fails: 20 of 100 vehicle-km leave the network and class 0 (its
    /// hands keep 0.2 each); both sides renormalise to the 0.8 that remains.
    #[test]
    fn a_failed_network_situation_leaves_both_sides() {
        let mut failed = [false; 7];
        failed[1] = true;
        let w = two_class_check().valid_weights(&failed);
        assert!(close(&w.full, &[0.5, 0.0, 0.25]), "{:?}", w.full);
        assert!(close(&w.virtual_track, &[0.25, 0.25, 0.125, 0.125]));
        assert!((w.excluded_full - 0.2).abs() < 1e-15);
        assert!((w.excluded_virtual - 0.2).abs() < 1e-15);
    }

    /// One hand of class 1 fails: the class and its network situation 2 leave.
    #[test]
    fn a_failed_class_takes_its_network_situations_with_it() {
        let mut failed = [false; 7];
        failed[6] = true;
        let w = two_class_check().valid_weights(&failed);
        assert!(close(&w.full, &[0.5, 0.25, 0.0]), "{:?}", w.full);
        assert!(close(&w.virtual_track, &[0.375, 0.375, 0.0, 0.0]));
        assert!((w.excluded_full - 0.2).abs() < 1e-15);
        assert!((w.excluded_virtual - 0.2).abs() < 1e-15);
    }
}
