//! The planner's time-domain core for one load cell: the vehicle with its current wheel
//! profiles runs through the cell's curve on its current rails, with the track
//! irregularities of one realisation, and the contact history of a window on the curve
//! becomes the cell's wear loads — what `railwear simulate` does for one section
//! ([`crate::simulate::DynamicsWearProvider`]), with a load per wheel position instead of the
//! vehicle's mean.
//!
//! * **Cell track** (laid out once per cell and realisation, then cached): a straight of
//!   `lead_in_m`, a clothoid of `transition_m` with the cant ramp, and an arc of the cell's
//!   signed radius and cant long enough for the vehicle, `settle_m` of running with the whole
//!   vehicle on the arc, and the `window_m` whose contact history counts; the straight cell
//!   (infinite radius) is one straight of the same length. Gauge: the cell's rails'. The
//!   vehicle starts centred at the start of the track, as `simulate` does, and the
//!   irregularities fade in over its first 20 m ([`crate::vehicle::track_frame`]).
//! * **Irregularities**: the realisation `realisation` of the irregularity source of the
//!   cell's section ([`CurveCase::track_section`]), drawn over the cell track's length with
//!   the track module's stream (seed, section index, realisation): a sample that draws
//!   realisation r sees the same track on every cell of that section, and independent
//!   tracks on different sections. A measured source is used as measured (its first metres),
//!   whatever the realisation.
//! * **Loads** (seed 000 eq. 4–6, as the contact-history replay): each output sample of the
//!   window stands for `sample_step_m` of track; a wheel's load is its depth per metre run,
//!   a rail's the mean over the wheelsets of the depth per axle passage. Patches: FASTSIM
//!   under the Hertzian bound ([`crate::simulate::wear_fastsim_options`]).
//! * **Payload**: the vehicle carries its type's mean payload, as the quasi-static core.
//!
//! Units: SI throughout (m, N, m/s).

use std::collections::HashMap;

use crate::contact::Side;
use crate::network::{IrregularitySource, Network};
use crate::planner::quasi_static::{
    cell_vehicle, fleet_wheel, mean_node_spacing, CellLoads, CellVehicle, CurveCase, SolveFrame,
};
use crate::profile::Profile;
use crate::scenario::planner_settings::TimeDomainSettings;
use crate::simulate::{
    seizure_pressure_of, wear_fastsim_options, LocalPatchModel, PatchPlace, PatchWear,
    PressureDiagnostics,
};
use crate::track::{
    irregularity_rng, load_irregularity_csv, ElementSpec, Irregularities, IrregularityGenerator,
    Section, SectionSpec,
};
use crate::vehicle::record::ContactRecord;
use crate::vehicle::setup::{Rails, TableCache};
use crate::vehicle::{run, RunOptions, TrackTable, VehicleModel};
use crate::wear::accumulate::{PlacedPatch, RunAccumulator};
use crate::wear::{EvolutionError, WearGrid, WearLaw};

/// Identity of a cell track: curve, cant and gauge as bit patterns, and the irregularities.
type TrackKey = (u64, u64, u64, Option<usize>);

/// The time-domain wear evaluator of one vehicle type under one irregularity realisation
/// (tables and cell tracks cached across calls).
#[derive(Debug)]
pub struct TimeDomainCore<'a> {
    /// The vehicle at each payload state ([`CurveCase::payload_state`] indexes it; they share
    /// their geometry, so the cell track is laid out on the first).
    pub models: &'a [VehicleModel],
    pub law: WearLaw,
    pub settings: TimeDomainSettings,
    /// The wear window and arc length of every cell track (the vehicle's extent and the
    /// settings fix them).
    layout: CellTrackLayout,
    network: &'a Network,
    seed: u64,
    realisation: u32,
    cache: TableCache,
    tracks: HashMap<TrackKey, TrackTable>,
    patch: PatchWear,
}

impl<'a> TimeDomainCore<'a> {
    /// `seed` and `realisation` select the irregularities ([`irregularity_rng`]).
    pub fn new(
        model: &'a VehicleModel,
        law: WearLaw,
        settings: TimeDomainSettings,
        network: &'a Network,
        seed: u64,
        realisation: u32,
    ) -> Self {
        Self::with_payload_states(
            std::slice::from_ref(model),
            law,
            settings,
            network,
            seed,
            realisation,
        )
    }

    /// The vehicle at several payload states.
    pub fn with_payload_states(
        models: &'a [VehicleModel],
        law: WearLaw,
        settings: TimeDomainSettings,
        network: &'a Network,
        seed: u64,
        realisation: u32,
    ) -> Self {
        Self {
            layout: CellTrackLayout::new(&models[0], &settings),
            models,
            law,
            settings,
            network,
            seed,
            realisation,
            // The dynamics' ±20 mm tables (as `simulate`): a wheelset excited by the
            // irregularities may leave the steady state's ±12 mm.
            cache: TableCache::new(),
            tracks: HashMap::new(),
            patch: PatchWear::new(),
        }
    }

    /// Drops contact tables not built on `wheels` (see [`TableCache::retain_wheels`]).
    pub fn retain_tables(&mut self, wheels: &[crate::contact::ProfileId]) {
        self.cache.retain_wheels(wheels);
    }

    fn track(&mut self, case: &CurveCase, gauge_m: f64) -> Result<&TrackTable, EvolutionError> {
        let key = (
            case.radius_m.to_bits(),
            case.cant_m.to_bits(),
            gauge_m.to_bits(),
            case.track_section,
        );
        if !self.tracks.contains_key(&key) {
            let table = self.build_track(case, gauge_m)?;
            self.tracks.insert(key, table);
        }
        Ok(&self.tracks[&key])
    }

    fn build_track(&self, case: &CurveCase, gauge_m: f64) -> Result<TrackTable, EvolutionError> {
        let provider = |e: String| EvolutionError::Provider(format!("cell track: {e}"));
        let spec = cell_section(case, gauge_m, &self.settings, self.layout.arc_m);
        let section = Section::new(&spec).map_err(|e| provider(e.to_string()))?;
        let irregularities = match case.track_section {
            None => None,
            Some(i) => Some(
                self.irregularities(i, section.length_m())
                    .map_err(provider)?,
            ),
        };
        TrackTable::new(&section, irregularities).map_err(|e| provider(e.to_string()))
    }

    /// Realisation `self.realisation` of section `i`'s irregularities over `length` m.
    fn irregularities(&self, i: usize, length: f64) -> Result<Irregularities, String> {
        let section = self.network.sections().get(i).ok_or_else(|| {
            format!("no section {i} in the network for the irregularities of a cell")
        })?;
        match &section.irregularity {
            IrregularitySource::Model(spec) => {
                let mut generator =
                    IrregularityGenerator::new(spec, length).map_err(|e| e.to_string())?;
                let mut rng = irregularity_rng(self.seed, i as u32, self.realisation);
                Ok(generator.generate(&mut rng))
            }
            IrregularitySource::Measured(path) => {
                load_irregularity_csv(path).map_err(|e| format!("section {}: {e}", section.id))
            }
        }
    }

    /// Loads of the vehicle with `wheels` (fleet order) on `rails` (left/right of travel),
    /// its contact tables built on `geometry` (as [`crate::planner::quasi_static`]).
    pub fn loads_on_geometry(
        &mut self,
        wheels: &[Profile],
        geometry: &[Profile],
        rails: &Rails,
        case: &CurveCase,
    ) -> Result<CellLoads, EvolutionError> {
        let CellVehicle {
            model,
            settings,
            contacts,
        } = cell_vehicle(
            self.models,
            (wheels, geometry),
            rails,
            case,
            SolveFrame::AsGiven,
            &mut self.cache,
        )?;
        let provider_err = |e: &dyn std::fmt::Display| EvolutionError::Provider(e.to_string());
        let options = RunOptions {
            output_step_m: self.settings.sample_step_m,
            record_window_m: Some(self.layout.window_m),
            ..Default::default()
        };
        let track = self.track(case, rails.gauge_m)?;
        let history = run(&model, &contacts, track, &settings, &options)
            .map_err(|e| provider_err(&e))?
            .contacts;
        self.history_loads(&history, wheels, rails, case, settings.material)
    }

    fn history_loads(
        &mut self,
        records: &[ContactRecord],
        wheels: &[Profile],
        rails: &Rails,
        case: &CurveCase,
        material: crate::contact::Material,
    ) -> Result<CellLoads, EvolutionError> {
        let axles = wheels.len() / 2;
        let wheel_grids: Vec<WearGrid> = wheels.iter().map(WearGrid::new).collect();
        let rail_grids = [
            WearGrid::new(&rails.profiles[0]),
            WearGrid::new(&rails.profiles[1]),
        ];
        // The side of travel each fleet wheel runs on, and its accumulator: its wheel grid and
        // that side's rail.
        let mut sides = vec![Side::Left; 2 * axles];
        for p in 0..axles {
            for side in Side::BOTH {
                sides[fleet_wheel(axles, p, side, case.leading)] = side;
            }
        }
        let mut acc: Vec<RunAccumulator> = sides
            .iter()
            .zip(&wheel_grids)
            .map(|(side, grid)| RunAccumulator::new(grid, &rail_grids[side.index()]))
            .collect();
        let local = LocalPatchModel::Fastsim(wear_fastsim_options());
        // The law on each rail of travel, once for the whole history.
        let laws = case.lubrication.map(|l| self.law.on_rail(l));
        let step = self.settings.sample_step_m;
        let mut last_sample = f64::NAN;
        let (mut pressure, mut run_m) = (PressureDiagnostics::default(), 0.0);
        let spacing = rails.profiles.each_ref().map(mean_node_spacing);
        for r in records {
            if r.distance_m != last_sample {
                acc.iter_mut().for_each(|a| a.add_distance(step));
                run_m += step;
                last_sample = r.distance_m;
            }
            let Some(side) = r.side else { continue };
            self.patch
                .compute(&laws[side.index()], &local, material, r)?;
            let place = PatchPlace {
                seizure_pressure: seizure_pressure_of(&laws[side.index()]),
                tracked_node_spacing: Some(spacing[side.index()]),
            };
            pressure.add_patch(&self.patch, r, r.share * step, place);
            let w = fleet_wheel(axles, r.wheelset, side, case.leading);
            acc[w].add_patch(&PlacedPatch {
                strips: &self.patch.strips,
                s_wheel: r.s_wheel_m,
                s_rail: r.s_rail_m,
                sign: side.sign(),
                rolling_radius: r.rolling_radius_m,
                distance_step: r.share * step,
            });
        }
        let mut out = CellLoads::zero(wheels, rails);
        // Volumes per metre run, as the steady-curving core's.
        out.pressure
            .add_scaled(&pressure, if run_m > 0.0 { 1.0 / run_m } else { 0.0 });
        for (w, (a, side)) in acc.into_iter().zip(sides).enumerate() {
            let (wheel, rail) = a.finish().ok_or(EvolutionError::NoWear)?;
            out.wheels[w] = wheel;
            out.rails[side.index()].add_scaled(&rail, 1.0 / axles as f64);
        }
        Ok(out)
    }
}

/// Track beyond the vehicle's front at the end of the window, m (the last output sample
/// must lie inside the track).
const TRACK_END_MARGIN_M: f64 = 0.5;

/// Where a vehicle's wear window lies on the cell track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellTrackLayout {
    /// Stations of the vehicle reference whose samples count, m.
    pub window_m: (f64, f64),
    /// Length of the arc, m.
    pub arc_m: f64,
}

impl CellTrackLayout {
    /// The window starts `settle_m` after the rearmost body has entered the arc; the arc
    /// ends as the frontmost reaches it at the window's end (plus a margin).
    pub fn new(model: &VehicleModel, s: &TimeDomainSettings) -> Self {
        let (rear, front) = model.extent_m();
        let arc_start = s.lead_in_m + s.transition_m;
        let from = arc_start - rear + s.settle_m;
        let to = from + s.window_m;
        let end = to + front + TRACK_END_MARGIN_M.max(s.sample_step_m);
        Self {
            window_m: (from, to),
            arc_m: end - arc_start,
        }
    }
}

/// The cell track as a section file would give it: straight, clothoid, arc.
pub fn cell_section(
    case: &CurveCase,
    gauge_m: f64,
    settings: &TimeDomainSettings,
    arc_m: f64,
) -> SectionSpec {
    let cant_mm = case.cant_m.abs() * 1e3;
    let mut elements = Vec::new();
    if !case.radius_m.is_finite() {
        // The straight cell: one straight of the same length.
        elements.push(ElementSpec::Straight {
            length_m: settings.lead_in_m + settings.transition_m + arc_m,
            rail_inclination_one_in: None,
        });
        return section_spec(case, gauge_m, elements);
    }
    if settings.lead_in_m > 0.0 {
        elements.push(ElementSpec::Straight {
            length_m: settings.lead_in_m,
            rail_inclination_one_in: None,
        });
    }
    if settings.transition_m > 0.0 {
        elements.push(ElementSpec::Transition {
            length_m: settings.transition_m,
            radius_start_m: None,
            radius_end_m: None,
            cant_start_mm: None,
            cant_end_mm: None,
            rail_inclination_one_in: None,
        });
    }
    elements.push(ElementSpec::Arc {
        length_m: arc_m,
        radius_m: case.radius_m,
        cant_mm,
        gauge_widening_mm: 0.0,
        rail_inclination_one_in: None,
    });
    section_spec(case, gauge_m, elements)
}

fn section_spec(case: &CurveCase, gauge_m: f64, elements: Vec<ElementSpec>) -> SectionSpec {
    SectionSpec {
        name: Some(format!("cell track R {:.0} m", case.radius_m)),
        nominal_gauge_mm: gauge_m * 1e3,
        cant_base_mm: DEFAULT_CANT_BASE_MM,
        rail_inclination_one_in: DEFAULT_RAIL_INCLINATION_ONE_IN,
        start_x_m: 0.0,
        start_y_m: 0.0,
        start_heading_deg: 0.0,
        elements,
    }
}

/// Cant base (mm) and rail inclination (1 in n) of the cell track: the section files'
/// defaults (1500 mm, 1:40; `crate::track` element defaults); the contact tables take the
/// inclination from the rails, the track only its cant base.
const DEFAULT_CANT_BASE_MM: f64 = 1500.0;
const DEFAULT_RAIL_INCLINATION_ONE_IN: f64 = 40.0;
