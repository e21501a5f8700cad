//! The dynamics-driven wear-load provider: for the current wheel and rail profiles it runs
//! the vehicle over the representative section once per friction state of the load
//! collective, turns the contact history of the sampling window into wear loads, and
//! averages them with the states' weights. The wear core's drivers (`evolve_wheel`,
//! `evolve_rail`, `evolve_combined`) call it at every step.
//!
//! * **Profiles**: `wheel` is put on every wheel of the vehicle (both sides; the profile frame
//!   mirrors it onto the right wheels), `rail` replaces the tracked rail; the other rail keeps
//!   its initial profile.
//! * **Wear of a patch** (as the contact-history replay does, [`crate::wear::history`]): the
//!   patch's local solution by FASTSIM or FaStrip from its semi-axes, normal force, creepages
//!   and friction; strip depths by the law (local laws per element, global laws spread by the
//!   lateral load); deposited at the contact's arc lengths on both profiles.
//! * **Accounting**: each output sample of the vehicle station stands for `sample_step_m` of
//!   track. The wheel load (depth per metre run) is the mean over all wheels of the vehicle;
//!   the rail load (depth per axle passage) the mean over the wheelsets passing the tracked
//!   rail.
//! * **Caching**: contact tables are cached by their inputs across calls.

use crate::contact::{
    fastrip, fastsim, FastripOptions, FastsimOptions, LocalSolution, PatchProblem, Side,
};
use crate::profile::Profile;
use crate::progress::SharedProgress;
use crate::vehicle::record::ContactRecord;
use crate::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use crate::vehicle::{run, DynamicsSettings, RunOptions, TrackTable, VehicleModel};
use crate::wear::accumulate::{PlacedPatch, RunAccumulator};
use crate::wear::law::{Lubrication, WearLaw};
use crate::wear::patch::{
    global_strip_wear, local_lateral_load, local_strip_wear, seizure_volume, GlobalPatch,
    LateralLoad, StripWear,
};
use crate::wear::{EvolutionError, PairLoads, WearGrid, WearLoad, WearLoadProvider};

/// The local patch model of the wear computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalPatchModel {
    Fastsim(FastsimOptions),
    Fastrip(FastripOptions),
}

/// One friction state: coefficient on the left and right rail, and its weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionState {
    pub friction: [f64; 2],
    pub weight: f64,
}

/// What one call of the provider did (for the run log).
#[derive(Debug, Clone, PartialEq)]
pub struct ProviderCall {
    pub dynamics_runs: usize,
    pub contact_records: usize,
    pub seconds: f64,
    /// The patches' numerical-feedback diagnostics of this call (issue 15).
    pub pressure: PressureDiagnostics,
}

/// Over the patches of one wear-load evaluation: the share of the worn volume that comes
/// from the Archard map's seizure region, and how many patches have a peak Hertz pressure
/// p0 = 1.5 N/(π a b) above 1.5 × the seizure pressure 0.8 H (H of the Archard law, else the
/// default 2.8 GPa). New S1002 on a new 60E1 gauge corner gives p0 ≈ 2.3–2.4 GPa, just above
/// 0.8 H; patches far above it are ridges of the profile that the contact cannot resolve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PressureDiagnostics {
    /// Worn volume of all patches and its seizure part: each patch's volume per passage
    /// weighted by the running distance it stands for (m⁴; only the ratio is reported).
    pub volume: f64,
    pub seizure_volume: f64,
    pub patches: usize,
    pub high_pressure_patches: usize,
    /// Patches on the tracked rail narrower (2b) than two node spacings of its profile:
    /// features the profile's nodes cannot resolve (issue 15).
    pub narrow_patches: usize,
    /// The tracked rail's patches' part of `volume`, and the narrow patches' part of that.
    pub tracked_volume: f64,
    pub narrow_volume: f64,
}

impl PressureDiagnostics {
    /// Seizure share of the worn volume (NaN without wear).
    pub fn seizure_share(&self) -> f64 {
        if self.volume > 0.0 {
            self.seizure_volume / self.volume
        } else {
            f64::NAN
        }
    }

    /// Adds `other`'s volumes × `k` and its patch counts (the planner's mix of load cells
    /// and traffic: volumes weighted by their shares, patches counted).
    pub fn add_scaled(&mut self, other: &PressureDiagnostics, k: f64) {
        self.volume += k * other.volume;
        self.seizure_volume += k * other.seizure_volume;
        self.patches += other.patches;
        self.high_pressure_patches += other.high_pressure_patches;
        self.narrow_patches += other.narrow_patches;
        self.tracked_volume += k * other.tracked_volume;
        self.narrow_volume += k * other.narrow_volume;
    }

    /// Adds one patch (its volumes just computed in `patch`) standing for `weight` m of the
    /// run, placed by `on`.
    pub fn add_patch(&mut self, patch: &PatchWear, r: &ContactRecord, weight: f64, on: PatchPlace) {
        let p0 = 1.5 * r.normal_force_n / (std::f64::consts::PI * r.a_m * r.b_m);
        self.patches += 1;
        if p0 > HIGH_PRESSURE_FACTOR * on.seizure_pressure {
            self.high_pressure_patches += 1;
        }
        let volume = weight * patch.volume;
        self.volume += volume;
        self.seizure_volume += weight * patch.seizure_volume;
        if let Some(node_spacing) = on.tracked_node_spacing {
            self.tracked_volume += volume;
            if r.b_m < node_spacing {
                self.narrow_patches += 1;
                self.narrow_volume += volume;
            }
        }
    }
}

/// What the diagnostics need of where a patch lies.
#[derive(Debug, Clone, Copy)]
pub struct PatchPlace {
    /// The wear law's seizure pressure (Pa): the Archard law's, else the default Archard
    /// map's 0.8 × 2.8 GPa ([`seizure_pressure_of`]).
    pub seizure_pressure: f64,
    /// On the tracked rail: its mean node spacing (m); `None` on the other rail (and in the
    /// planner, which tracks no single rail).
    pub tracked_node_spacing: Option<f64>,
}

/// The seizure pressure 0.8 H of `law` (Pa): the Archard map's own, else the default
/// Archard map's (H = 2.8 GPa, seed 001 §4.5), the reference of the high-pressure count.
pub fn seizure_pressure_of(law: &WearLaw) -> f64 {
    match law {
        WearLaw::Archard(p) => p.seizure_pressure(),
        _ => crate::wear::law::ArchardParams::default().seizure_pressure(),
    }
}

/// The length of the run of strict increases of the seizure share (per evaluation or wear
/// step) that ends at the last one, if it is at least [`GROWING_EVALUATIONS`] long and the
/// share at least doubled over it: the issue-15 flag of numerical feedback through the
/// profile. NaN shares (no local wear) end a run.
pub fn growing_seizure_run(shares: &[f64]) -> Option<usize> {
    let mut run = 0;
    for w in shares.windows(2).rev() {
        if w[1] > w[0] {
            run += 1;
        } else {
            break;
        }
    }
    let first = shares.len().checked_sub(run + 1)?;
    (run >= GROWING_EVALUATIONS && shares[shares.len() - 1] >= 2.0 * shares[first]).then_some(run)
}

/// Consecutive growing evaluations that raise the flag: three, so that one or two steps of a
/// contact moving onto a new band do not.
pub const GROWING_EVALUATIONS: usize = 3;

/// Factor on the seizure pressure above which a patch counts as a high-pressure patch
/// (issue 15: 1.5 × 0.8 H).
pub const HIGH_PRESSURE_FACTOR: f64 = 1.5;

/// The dynamics-driven [`WearLoadProvider`].
#[derive(Debug)]
pub struct DynamicsWearProvider<'a> {
    pub vehicle: &'a VehicleModel,
    pub track: &'a TrackTable,
    pub settings: DynamicsSettings,
    /// Initial rails; the tracked one is replaced by the provider's argument.
    pub rails: Rails,
    pub tracked: Side,
    pub friction: Vec<FrictionState>,
    pub law: WearLaw,
    /// The law's lubrication on the left and the right rail ([`WearLaw::on_rail`]; default
    /// dry).
    pub lubrication: [Lubrication; 2],
    pub local_model: LocalPatchModel,
    /// Stations (vehicle reference) whose samples count for wear; `None`: the whole run.
    pub window_m: Option<(f64, f64)>,
    pub sample_step_m: f64,
    pub rtol: f64,
    pub cache: TableCache,
    pub log: Vec<ProviderCall>,
    /// Ticked after every call with the evaluation count and its time (long cases run for
    /// many minutes; `railwear simulate` shows a spinner).
    pub progress: SharedProgress,
    patch: PatchWear,
    /// The diagnostics of the call under way.
    pressure: PressureDiagnostics,
}

/// Strip depths of contact-history patches under a law (scratch buffers reused, so the hot
/// loop does not allocate once warm). Shared by this provider and the planner's
/// quasi-static core.
#[derive(Debug, Default)]
pub struct PatchWear {
    local: LocalSolution,
    lateral: Vec<LateralLoad>,
    /// The strips of the last patch.
    pub strips: Vec<StripWear>,
    /// Worn volume per passage of the last patch under a local law, and its part from the
    /// Archard map's seizure region (m³; 0 under global laws).
    pub volume: f64,
    pub seizure_volume: f64,
}

impl PatchWear {
    pub fn new() -> Self {
        Self::default()
    }

    /// Strip depths of one patch into `self.strips`: the patch's local solution by FASTSIM or
    /// FaStrip, then local laws per element or global laws spread by the lateral load.
    pub fn compute(
        &mut self,
        law: &WearLaw,
        model: &LocalPatchModel,
        material: crate::contact::Material,
        r: &ContactRecord,
    ) -> Result<(), EvolutionError> {
        let problem = PatchProblem {
            a: r.a_m,
            b: r.b_m,
            normal_force: r.normal_force_n,
            creepage: r.creepage,
            friction: r.friction,
            material,
            rolling_speed: r.speed_mps,
        };
        let forces = match model {
            LocalPatchModel::Fastsim(o) => fastsim(&problem, o, &mut self.local),
            LocalPatchModel::Fastrip(o) => fastrip(&problem, o, &mut self.local),
        }
        .map_err(|e| EvolutionError::Provider(format!("patch at {:.2} m: {e}", r.distance_m)))?;
        (self.volume, self.seizure_volume) = (0.0, 0.0);
        if law.is_local() {
            local_strip_wear(law, &self.local, r.speed_mps, &mut self.strips);
            (self.volume, self.seizure_volume) = seizure_volume(law, &self.local, r.speed_mps);
        } else {
            local_lateral_load(&self.local, &mut self.lateral);
            let global = GlobalPatch {
                normal_force: r.normal_force_n,
                forces,
                creepage: r.creepage,
                contact_angle: r.contact_angle_rad,
            };
            global_strip_wear(law, &global, &self.lateral, &mut self.strips);
        }
        Ok(())
    }
}

impl<'a> DynamicsWearProvider<'a> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        vehicle: &'a VehicleModel,
        track: &'a TrackTable,
        settings: DynamicsSettings,
        rails: Rails,
        tracked: Side,
        friction: Vec<FrictionState>,
        law: WearLaw,
        local_model: LocalPatchModel,
    ) -> Self {
        Self {
            vehicle,
            track,
            settings,
            rails,
            tracked,
            friction,
            law,
            lubrication: [Lubrication::Dry; 2],
            local_model,
            window_m: None,
            sample_step_m: 0.5,
            rtol: 1e-4,
            cache: TableCache::new(),
            log: Vec::new(),
            progress: SharedProgress::silent(),
            patch: PatchWear::new(),
            pressure: PressureDiagnostics::default(),
        }
    }

    /// The contact history of one friction state with `wheel` everywhere and `rail` tracked.
    pub fn contact_history(
        &mut self,
        wheel: &Profile,
        rail: &Profile,
        friction: [f64; 2],
    ) -> Result<Vec<ContactRecord>, EvolutionError> {
        let model = self
            .vehicle
            .with_all_wheel_profiles(wheel, "evolving wheel");
        let mut rails = self.rails.clone();
        rails.profiles[self.tracked.index()] = rail.clone();
        let contacts = vehicle_contacts(&model, &rails, self.settings.material, &mut self.cache)
            .map_err(|e| EvolutionError::Provider(e.to_string()))?;
        let mut settings = self.settings.clone();
        settings.friction = friction;
        let options = RunOptions {
            output_step_m: self.sample_step_m,
            record_window_m: self.window_m,
            rtol: self.rtol,
            ..Default::default()
        };
        let result = run(&model, &contacts, self.track, &settings, &options)
            .map_err(|e| EvolutionError::Provider(e.to_string()))?;
        Ok(result.contacts)
    }

    /// Wear loads of one contact history.
    fn history_loads(
        &mut self,
        records: &[ContactRecord],
        wheel: &Profile,
        rail: &Profile,
    ) -> Result<PairLoads, EvolutionError> {
        let other = self.rails.profiles[1 - self.tracked.index()].clone();
        let (wheel_grid, tracked_grid, other_grid) = (
            WearGrid::new(wheel),
            WearGrid::new(rail),
            WearGrid::new(&other),
        );
        let mut tracked = RunAccumulator::new(&wheel_grid, &tracked_grid);
        let mut untracked = RunAccumulator::new(&wheel_grid, &other_grid);
        let wheelsets = self.vehicle.wheelsets.len() as f64;
        // Mean node spacing of the tracked rail (m): a patch of lateral width 2b below two of
        // them is narrower than the profile resolves.
        let node_spacing = rail.total_length() / (rail.len().max(2) - 1) as f64;
        let seizure_pressure = seizure_pressure_of(&self.law);
        // The law on each rail, once for the whole history.
        let laws = self.lubrication.map(|l| self.law.on_rail(l));
        let mut last_sample = f64::NAN;
        for r in records {
            if r.distance_m != last_sample {
                tracked.add_distance(self.sample_step_m);
                untracked.add_distance(self.sample_step_m);
                last_sample = r.distance_m;
            }
            let Some(side) = r.side else { continue };
            self.patch.compute(
                &laws[side.index()],
                &self.local_model,
                self.settings.material,
                r,
            )?;
            let weight = r.share * self.sample_step_m / wheelsets;
            let place = PatchPlace {
                seizure_pressure,
                tracked_node_spacing: (side == self.tracked).then_some(node_spacing),
            };
            self.pressure.add_patch(&self.patch, r, weight, place);
            let placed = PlacedPatch {
                strips: &self.patch.strips,
                s_wheel: r.s_wheel_m,
                s_rail: r.s_rail_m,
                sign: side.sign(),
                rolling_radius: r.rolling_radius_m,
                distance_step: weight,
            };
            if side == self.tracked {
                tracked.add_patch(&placed);
            } else {
                untracked.add_patch(&placed);
            }
        }
        let (wheel_a, rail_load) = tracked.finish().ok_or(EvolutionError::NoWear)?;
        let (wheel_b, _) = untracked.finish().ok_or(EvolutionError::NoWear)?;
        let wheel_load = WearLoad::weighted_average(&[(&wheel_a, 1.0), (&wheel_b, 1.0)])
            .ok_or(EvolutionError::NoWear)?;
        Ok(PairLoads {
            wheel: wheel_load,
            rail: rail_load,
        })
    }
}

impl WearLoadProvider for DynamicsWearProvider<'_> {
    fn loads(&mut self, wheel: &Profile, rail: &Profile) -> Result<PairLoads, EvolutionError> {
        let started = std::time::Instant::now();
        let mut per_state = Vec::with_capacity(self.friction.len());
        let mut records = 0;
        self.pressure = PressureDiagnostics::default();
        for state in self.friction.clone() {
            let history = self.contact_history(wheel, rail, state.friction)?;
            records += history.len();
            per_state.push((self.history_loads(&history, wheel, rail)?, state.weight));
        }
        let wheels: Vec<(&WearLoad, f64)> = per_state.iter().map(|(l, w)| (&l.wheel, *w)).collect();
        let rails: Vec<(&WearLoad, f64)> = per_state.iter().map(|(l, w)| (&l.rail, *w)).collect();
        let loads = PairLoads {
            wheel: WearLoad::weighted_average(&wheels).ok_or(EvolutionError::NoWear)?,
            rail: WearLoad::weighted_average(&rails).ok_or(EvolutionError::NoWear)?,
        };
        self.log.push(ProviderCall {
            dynamics_runs: self.friction.len(),
            contact_records: records,
            seconds: started.elapsed().as_secs_f64(),
            pressure: self.pressure,
        });
        self.progress.note(&format!(
            "wear-load evaluation {} ({} dynamics runs, {:.1} s)",
            self.log.len(),
            self.friction.len(),
            started.elapsed().as_secs_f64()
        ));
        Ok(loads)
    }
}

#[cfg(test)]
mod growth_tests {
    use super::growing_seizure_run;

    /// The flag: three or more strict increases ending at the last evaluation, over which the
    /// share at least doubled (recounted by hand for each case).
    #[test]
    fn a_share_growing_step_after_step_is_flagged() {
        assert_eq!(growing_seizure_run(&[0.1, 0.2, 0.3, 0.5]), Some(3));
        assert_eq!(growing_seizure_run(&[0.4, 0.1, 0.2, 0.3, 0.5]), Some(3));
        // Two increases only.
        assert_eq!(growing_seizure_run(&[0.1, 0.2, 0.15, 0.2, 0.4]), None);
        // Growing but not doubled (0.10 → 0.13).
        assert_eq!(growing_seizure_run(&[0.1, 0.11, 0.12, 0.13]), None);
        // Falling at the end.
        assert_eq!(growing_seizure_run(&[0.1, 0.2, 0.3, 0.5, 0.4]), None);
        assert_eq!(growing_seizure_run(&[]), None);
        // No local wear (NaN) is no growth.
        assert_eq!(growing_seizure_run(&[f64::NAN; 5]), None);
    }
}
