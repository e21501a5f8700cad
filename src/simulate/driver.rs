//! A case from its file to its result: everything the case names is read and validated, the
//! provider is set up, and the wear core's driver of the run mode evolves the profiles.

use std::path::{Path, PathBuf};

use super::case::{CaseCreep, CaseError, CaseLocalModel, CaseSpec, RunMode, TrackedRail};
use super::provider::{DynamicsWearProvider, FrictionState, LocalPatchModel, ProviderCall};
use crate::contact::{
    FastripOptions, FastsimOptions, PolachParams, Side, TangentialModel, TractionBound,
};
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::measures::{rail_wear, RailWear};
use crate::profile::{Profile, ProfileKind};
use crate::progress::SharedProgress;
use crate::track::{
    irregularity_rng, ElementKind, IrregularityGenerator, IrregularityModel, IrregularitySpec,
    Section,
};
use crate::vehicle::setup::Rails;
use crate::vehicle::statics::GRAVITY_MPS2;
use crate::vehicle::{DynamicsError, DynamicsSettings, TrackTable, VehicleError, VehicleModel};
use crate::wear::evolution::CombinedEvolution;
use crate::wear::step::axle_passages_for_mgt;
use crate::wear::{
    evolve_combined, evolve_rail, evolve_wheel, EvolutionError, EvolutionSettings, Lubrication,
    Snapshot,
};

/// Why a simulation could not run.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    #[error("{file}: {key}: {message}")]
    Input {
        file: PathBuf,
        key: &'static str,
        message: String,
    },
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    #[error("wear evolution: {0}")]
    Evolution(#[from] EvolutionError),
}

/// A case with everything it names loaded.
#[derive(Debug)]
pub struct PreparedCase {
    pub file: PathBuf,
    pub spec: CaseSpec,
    pub vehicle: VehicleModel,
    pub section: Section,
    pub track: TrackTable,
    pub rails: Rails,
    /// The evolving wheel, and the wheel classes of a rail run with their weights.
    pub wheel: Profile,
    pub wheel_classes: Vec<(Profile, f64)>,
    pub tracked: Side,
    pub friction: Vec<FrictionState>,
    /// The wear law's lubrication of the left and the right rail.
    pub lubrication: [Lubrication; 2],
    pub settings: DynamicsSettings,
    pub evolution: EvolutionSettings,
    /// Mean axle load of the vehicle (t), for the tonnage.
    pub axle_load_t: f64,
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub enum SimulationResult {
    Wheel(Vec<Snapshot>),
    Rail(Vec<Snapshot>),
    Combined(CombinedEvolution),
}

/// The rail wear of every snapshot of a rail run against its first (initial) profile; an
/// error names the step whose profile could not be measured.
pub fn rail_wear_series(snapshots: &[Snapshot]) -> Result<Vec<RailWear>, String> {
    let Some(first) = snapshots.first() else {
        return Ok(Vec::new());
    };
    snapshots
        .iter()
        .map(|s| {
            rail_wear(&s.profile, &first.profile).map_err(|e| format!("rail step {}: {e}", s.step))
        })
        .collect()
}

/// Reads a case and everything it names.
pub fn prepare(file: &Path) -> Result<PreparedCase, SimulateError> {
    prepare_spec(file, CaseSpec::load(file)?)
}

/// Loads everything `spec` (read from, or derived from, the case file `file`; its paths
/// are relative to that file's folder) names: for callers that change a case before running
/// it (`railwear validate` sets the tracked rail and the horizon).
pub fn prepare_spec(file: &Path, spec: CaseSpec) -> Result<PreparedCase, SimulateError> {
    let base = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let input = |key: &'static str, message: String| SimulateError::Input {
        file: file.to_path_buf(),
        key,
        message,
    };
    let mut vehicle = VehicleModel::load(&base.join(&spec.vehicle))?;
    if let Some(payload) = spec.payload_kg {
        vehicle = vehicle.with_payload(payload).ok_or_else(|| {
            input(
                "payload_kg",
                format!("{payload} kg cannot be carried: the vehicle has no carbody mass"),
            )
        })?;
    }
    let section =
        Section::load(&base.join(&spec.section)).map_err(|e| input("section", e.to_string()))?;
    let irregularities = match &spec.irregularities {
        Some(choice) => {
            let model = IrregularityModel::from_name(&choice.model)
                .map_err(|e| input("irregularities.model", e.to_string()))?;
            let mut generator =
                IrregularityGenerator::new(&IrregularitySpec::new(model), section.length_m())
                    .map_err(|e| input("irregularities", e.to_string()))?;
            Some(generator.generate(&mut irregularity_rng(choice.seed, 0, 0)))
        }
        None => None,
    };
    let track = TrackTable::new(&section, irregularities)?;
    let read = |key: &'static str, name: &str, kind: ProfileKind| {
        let options = ReadOptions {
            kind: Some(kind),
            ..Default::default()
        };
        read_profile(&base.join(name), options)
            .map(|r| r.profile)
            .map_err(|e| input(key, e.to_string()))
    };
    let mut rails = Rails::standard();
    rails.gauge_m = spec
        .gauge_mm
        .map_or(section.nominal_gauge_m(), |g| g * 1e-3);
    if let Some(name) = &spec.rail {
        let rail = read("rail", name, ProfileKind::Rail)?;
        rails.profiles = [rail.clone(), rail];
    }
    let wheel = match &spec.wheel {
        Some(name) => read("wheel", name, ProfileKind::Wheel)?,
        None => vehicle.wheelsets[0].profiles[0].clone(),
    };
    let mut wheel_classes = Vec::new();
    for class in &spec.wheel_classes {
        wheel_classes.push((
            read("wheel_class.profile", &class.profile, ProfileKind::Wheel)?,
            class.weight,
        ));
    }
    if wheel_classes.is_empty() {
        wheel_classes.push((wheel.clone(), 1.0));
    }
    let outer = outer_rail(&section);
    let tracked = match spec.tracked_rail {
        TrackedRail::High => outer,
        TrackedRail::Low => other(outer),
        TrackedRail::Left => Side::Left,
        TrackedRail::Right => Side::Right,
    };
    let friction = spec
        .friction
        .iter()
        .map(|f| FrictionState {
            friction: high_and_low(outer, f.high_rail, f.low_rail),
            weight: f.weight,
        })
        .collect();
    let lubrication = spec
        .wear
        .rail_lubrication
        .map_or([Lubrication::Dry; 2], |l| {
            high_and_low(outer, l.high_rail, l.low_rail)
        });
    let mut settings = DynamicsSettings::new(spec.speed_kmh / 3.6, 0.3);
    settings.tangential = match spec.creep {
        CaseCreep::Polach => TangentialModel::Polach(PolachParams::default()),
        CaseCreep::She => TangentialModel::ShenHedrickElkins,
        CaseCreep::Linear => TangentialModel::Linear,
    };
    let mut evolution = EvolutionSettings::default();
    if let Some(step) = spec.wear.step {
        evolution.step = step;
    }
    if let Some(smoothing) = spec.wear.smoothing {
        evolution.smoothing = smoothing;
    }
    evolution.step_depth = spec.wear.step_depth;
    let axles = vehicle.axle_loads_n();
    let axle_load_t = axles.iter().sum::<f64>() / axles.len() as f64 / GRAVITY_MPS2 / 1e3;
    Ok(PreparedCase {
        file: file.to_path_buf(),
        spec,
        vehicle,
        section,
        track,
        rails,
        wheel,
        wheel_classes,
        tracked,
        friction,
        lubrication,
        settings,
        evolution,
        axle_load_t,
    })
}

/// `[left, right]` with `high` on the `outer` rail and `low` on the other.
fn high_and_low<T: Copy>(outer: Side, high: T, low: T) -> [T; 2] {
    let mut both = [low; 2];
    both[outer.index()] = high;
    both
}

fn other(side: Side) -> Side {
    match side {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    }
}

/// The outer rail of the section's main curve (the arc with the largest turning angle):
/// right for a left curve. A section without arcs counts as a left curve.
pub fn outer_rail(section: &Section) -> Side {
    let main = section
        .elements()
        .iter()
        .filter(|e| e.kind == ElementKind::Arc)
        .max_by(|a, b| {
            (a.length_m * a.curvature_per_m[0].abs())
                .total_cmp(&(b.length_m * b.curvature_per_m[0].abs()))
        });
    match main {
        Some(arc) if arc.curvature_per_m[0] < 0.0 => Side::Left,
        _ => Side::Right,
    }
}

/// FASTSIM for wear: 20 × 20 cells with the Hertzian (elliptic) pressure bound, because the
/// wear laws take the Hertzian contact pressure (seed 001 §2.3.2) — the same choice as the
/// contact-history replay (`wear::history`), so a replayed history gives the same loads.
pub fn wear_fastsim_options() -> FastsimOptions {
    FastsimOptions {
        bound: TractionBound::Elliptic,
        ..FastsimOptions::default()
    }
}

impl PreparedCase {
    /// The provider of this case.
    pub fn provider(&self) -> DynamicsWearProvider<'_> {
        let local = match self.spec.wear.local_model {
            CaseLocalModel::Fastsim => LocalPatchModel::Fastsim(wear_fastsim_options()),
            CaseLocalModel::Fastrip => LocalPatchModel::Fastrip(FastripOptions { nx: 20, ny: 20 }),
        };
        let mut p = DynamicsWearProvider::new(
            &self.vehicle,
            &self.track,
            self.settings.clone(),
            self.rails.clone(),
            self.tracked,
            self.friction.clone(),
            self.spec.wear.law,
            local,
        );
        p.window_m = self.spec.wear.window_m.map(|[a, b]| (a, b));
        p.lubrication = self.lubrication;
        p.sample_step_m = self.spec.wear.sample_step_m;
        if let Some(rtol) = self.spec.rtol {
            p.rtol = rtol;
        }
        p
    }

    /// Axle passages that carry `mgt` million gross tonnes with this vehicle.
    pub fn passages_for_mgt(&self, mgt: f64) -> f64 {
        axle_passages_for_mgt(mgt, self.axle_load_t)
    }

    /// Million gross tonnes carried per axle passage of this vehicle (the inverse of
    /// [`Self::passages_for_mgt`]).
    pub fn mgt_per_passage(&self) -> f64 {
        self.axle_load_t * 1e-6
    }

    /// Runs the case.
    pub fn simulate(&self) -> Result<(SimulationResult, Vec<ProviderCall>), SimulateError> {
        self.simulate_with_progress(SharedProgress::silent())
    }

    /// Runs the case, reporting each wear-load evaluation on `progress`.
    pub fn simulate_with_progress(
        &self,
        progress: SharedProgress,
    ) -> Result<(SimulationResult, Vec<ProviderCall>), SimulateError> {
        let mut provider = self.provider();
        provider.progress = progress;
        let rail = &self.rails.profiles[self.tracked.index()];
        let run = &self.spec.run;
        let result = match run.mode {
            RunMode::Wheel => {
                let km = run.wheel_km.unwrap_or_default();
                SimulationResult::Wheel(evolve_wheel(
                    &mut provider,
                    &self.wheel,
                    rail,
                    km * 1e3,
                    &self.evolution,
                )?)
            }
            RunMode::Rail => {
                let passages = self.passages_for_mgt(run.rail_mgt.unwrap_or_default());
                SimulationResult::Rail(evolve_rail(
                    &mut provider,
                    &self.wheel_classes,
                    rail,
                    passages,
                    &self.evolution,
                )?)
            }
            RunMode::Combined => {
                let km = run.wheel_km.unwrap_or_default();
                let passages = self.passages_for_mgt(run.rail_mgt.unwrap_or_default());
                SimulationResult::Combined(evolve_combined(
                    &mut provider,
                    &self.wheel,
                    rail,
                    km * 1e3,
                    passages,
                    &self.evolution,
                )?)
            }
        };
        Ok((result, provider.log))
    }
}
