//! What the planner produces: the layout of a forecast (shared by every sample: snapshot
//! times, wheel position classes, rails, their grids) and the record of one Monte Carlo
//! sample. Records are the planner's partial accumulators: a shard writes the records of
//! its samples, `railwear merge` unions shards and folds the records in sample order, so a
//! merged report is bit for bit the report of one run ([`crate::stats`] on ordering).
//!
//! Units: SI inside (m, s); the `_mm`/`_days`/`_km` suffixes of report columns are applied
//! when tables are written. Profile shapes are stored as **depths along the nominal
//! profile's normal** (m, positive = material removed) on a fixed arc-length grid of the
//! nominal profile ([`ProfileGrid`]); the worn point is [`ProfileGrid::worn_point`].

use serde::{Deserialize, Serialize};

use crate::profile::{Profile, ProfilePoint};
use crate::vehicle::curving::SolveStage;

/// Points of the nominal profile where depths are recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileGrid {
    /// Arc length on the nominal profile from its first point, m.
    pub s_m: Vec<f64>,
    /// Nominal lateral and vertical coordinates, m (profile frame of [`crate::profile`]).
    pub y_m: Vec<f64>,
    pub z_m: Vec<f64>,
    /// Unit normal pointing into the material (the direction depths are removed along).
    pub inward_y: Vec<f64>,
    pub inward_z: Vec<f64>,
}

impl ProfileGrid {
    /// `points` positions at equal arc length over the whole nominal profile.
    ///
    /// The depth at a grid point of a worn profile is
    /// [`crate::profile::wear_ops::depth_at`] along the nominal outward normal (positive =
    /// material removed); [`ProfileGrid::depths_of`] computes them all.
    pub fn on(profile: &Profile, points: usize) -> Self {
        let total = profile.total_length();
        let n = points.max(2);
        let mut grid = ProfileGrid {
            s_m: Vec::with_capacity(n),
            y_m: Vec::with_capacity(n),
            z_m: Vec::with_capacity(n),
            inward_y: Vec::with_capacity(n),
            inward_z: Vec::with_capacity(n),
        };
        for i in 0..n {
            let s = total * i as f64 / (n - 1) as f64;
            let p = profile.point_at(s);
            let inward = -profile.normal_at(s);
            grid.s_m.push(s);
            grid.y_m.push(p.y_m());
            grid.z_m.push(p.z_m());
            grid.inward_y.push(inward.y_m());
            grid.inward_z.push(inward.z_m());
        }
        grid
    }

    pub fn len(&self) -> usize {
        self.s_m.len()
    }

    pub fn is_empty(&self) -> bool {
        self.s_m.is_empty()
    }

    /// Depths of a worn profile at every grid point, m (0 where the worn profile does not
    /// reach, e.g. beyond its ends).
    pub fn depths_of(&self, worn: &Profile) -> Vec<f64> {
        self.depths_found(worn)
            .into_iter()
            .map(|d| d.unwrap_or(0.0))
            .collect()
    }

    /// Depths of a worn profile at every grid point, m, `None` where the grid normal does
    /// not meet it.
    pub fn depths_found(&self, worn: &Profile) -> Vec<Option<f64>> {
        (0..self.len())
            .map(|i| {
                let n = nalgebra::Vector2::new(-self.inward_y[i], -self.inward_z[i]);
                let p = nalgebra::Vector2::new(self.y_m[i], self.z_m[i]);
                crate::profile::wear_ops::depth_at(n, p, worn)
            })
            .collect()
    }

    /// The worn point (y, z), m, at grid position `i` for a depth `depth_m` removed there.
    pub fn worn_point(&self, i: usize, depth_m: f64) -> (f64, f64) {
        (
            self.y_m[i] + depth_m * self.inward_y[i],
            self.z_m[i] + depth_m * self.inward_z[i],
        )
    }
}

/// Which side of the vehicle a wheel is on (fleet convention: side a, side b).
pub use crate::fleet::VehicleSide;
pub use crate::network::{RailSide, TrackUse};

/// A wheel position class: vehicle type × axle × side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelClassInfo {
    /// e.g. `sirio/axle1/a`.
    pub label: String,
    pub vehicle_type: String,
    /// 1-based, counted from end 1.
    pub axle: u32,
    /// "a" or "b".
    pub side: String,
    /// Nominal (new) profile and its grid.
    pub grid: ProfileGrid,
}

/// A rail: section × track × side (looking forward along the section).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RailInfo {
    /// e.g. `AV08/up/left`.
    pub label: String,
    pub section: String,
    /// "single", "up" or "down".
    pub track: String,
    /// "left" or "right".
    pub side: String,
    /// Tightest radius of the section, m (`None`: straight).
    pub min_radius_m: Option<f64>,
    pub grid: ProfileGrid,
}

/// A simulated vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleInfo {
    pub id: String,
    pub vehicle_type: String,
    /// Indices into [`PlanLayout::wheel_classes`] of its wheels, ordered axle 1 a, 1 b, 2 a …
    pub wheel_classes: Vec<usize>,
    pub initial_diameter_m: f64,
}

/// The layout of one forecast: identical for every sample and every shard of one scenario
/// and settings (a merge refuses shards whose layouts differ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanLayout {
    pub scenario: String,
    pub scenario_file: String,
    pub seed: u64,
    /// Samples of the whole plan (all shards).
    pub samples: u32,
    pub horizon_days: f64,
    /// Times of the profile snapshots, days from the start (0 first, the horizon last).
    pub snapshot_days: Vec<f64>,
    pub wheel_classes: Vec<WheelClassInfo>,
    pub rails: Vec<RailInfo>,
    pub vehicles: Vec<VehicleInfo>,
    /// What the summary states of the run's inputs and settings (the report words it).
    pub facts: RunFacts,
}

/// The run's inputs and settings as facts, for the summary's "What was sampled" and
/// "Settings" ([`crate::planner::description`] gathers them; `report` words them). They
/// travel with the layout into the shards' partial files, so a merge states them without
/// the scenario.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RunFacts {
    /// The friction collective: (μ, probability).
    pub friction: Vec<(f64, f64)>,
    /// μ of the same states on rails of friction class "lubricated", when the network has
    /// any.
    pub lubricated_friction: Option<Vec<f64>>,
    /// Log standard deviation of the per-sample wear-coefficient factor.
    pub wear_log_sd: f64,
    /// Median of that factor (1 unless the scenario is calibrated).
    #[serde(default = "unit_median")]
    pub wear_median: f64,
    /// The wear law, the step strategy and the smoothing as the scenario resolved them, in
    /// their debug form.
    pub wear_law: String,
    pub step: String,
    pub smoothing: String,
    /// Steps sized on the smoothed depth (else on the raw one).
    pub step_depth_smoothed: bool,
    pub wheel_nodes: usize,
    pub rail_nodes: usize,
    pub grid_points: usize,
    /// One profile per vehicle under its wheels' mean load (else each position its own).
    pub vehicle_mean_positions: bool,
    /// Per vehicle type: (id, wheel cells).
    pub wheel_cells: Vec<(String, usize)>,
    /// Wheel cells binned by the virtual track's classes (else by curve band).
    pub cells_on_virtual_track: bool,
    /// Distinct rail curves that are curved.
    pub curved_rail_curves: usize,
    /// Time-domain loads (`None`: quasi-static).
    pub time_domain: Option<TimeDomainFacts>,
    /// Payload states per load cell.
    pub payload_states: usize,
    /// Per vehicle type: (id, its payload states as (kg, probability)).
    pub payloads: Vec<(String, Vec<(f64, f64)>)>,
    /// Wheel states of the own fleet the rails run against.
    pub rail_wheel_states: usize,
}

/// The time-domain run of a load cell (m) and its irregularity realisations.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TimeDomainFacts {
    pub lead_in_m: f64,
    pub transition_m: f64,
    pub settle_m: f64,
    pub window_m: f64,
    pub sample_step_m: f64,
    pub realisations: u32,
}

/// The stochastic inputs drawn for one sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampledInputs {
    /// Label of the friction state of the friction collective, e.g. "μ 0.30".
    pub friction_state: String,
    pub friction: f64,
    /// Multiplier on every wear coefficient (1 = nominal).
    pub wear_factor: f64,
    /// Track-irregularity realisation index (time-domain loads; `None`: not drawn).
    #[serde(default)]
    pub irregularity_realisation: Option<u32>,
    /// Fleet mean of the daily km per vehicle in this sample, m.
    pub mean_daily_distance_m: f64,
}

/// One wheel's profile at one snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelObservation {
    /// Index into [`PlanLayout::vehicles`].
    pub vehicle: usize,
    /// Index into [`PlanLayout::wheel_classes`].
    pub class: usize,
    /// Index into [`PlanLayout::snapshot_days`].
    pub snapshot: usize,
    /// Depth along the class grid's normals, m.
    pub depth_m: Vec<f64>,
}

/// One rail's profile at one snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RailObservation {
    /// Index into [`PlanLayout::rails`].
    pub rail: usize,
    pub snapshot: usize,
    pub depth_m: Vec<f64>,
}

/// Maintenance measures of one wheel at one snapshot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelMeasureRow {
    pub vehicle: usize,
    pub class: usize,
    pub snapshot: usize,
    /// Odometer since the start of the forecast, m.
    pub distance_m: f64,
    /// Since the last reprofiling (or the start), m.
    pub distance_since_turning_m: f64,
    /// Flange height Sh, flange thickness Sd, qR, m.
    pub sh_m: f64,
    pub sd_m: f64,
    pub qr_m: f64,
    /// Rolling-circle diameter, m (after any turning), and the radius lost to wear since
    /// the last turning at the tread datum, m.
    pub diameter_m: f64,
    pub radius_loss_m: f64,
    /// Estimated numerical error of `sd_m` (signed, m; [`crate::planner::numerical_error`]).
    pub sd_error_m: f64,
}

/// Wear of one rail at one snapshot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RailMeasureRow {
    pub rail: usize,
    pub snapshot: usize,
    /// Tonnage over the rail since the start, gross tonnes.
    pub tonnes: f64,
    pub axle_passages: f64,
    pub vertical_wear_m: f64,
    pub side_wear_m: f64,
    pub wear_45_m: f64,
    pub worn_area_m2: f64,
    /// Estimated numerical errors of `side_wear_m` (m) and `worn_area_m2` (m²), signed
    /// ([`crate::planner::numerical_error`]).
    pub side_wear_error_m: f64,
    pub worn_area_error_m2: f64,
}

/// When a wheel first reached a reprofiling limit (censored when it did not within the
/// horizon).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeToLimitRow {
    pub vehicle: usize,
    pub class: usize,
    /// Days from the start; `None` = not reached within the horizon (right-censored).
    pub days: Option<f64>,
    /// Distance run until then (or until the horizon when censored), m.
    pub distance_m: f64,
    /// The limit(s) reached, e.g. "Sd min", or the operator interval "interval".
    pub limit: Option<String>,
}

/// One workshop event: a vehicle's wheelsets turned (or replaced).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TurningRow {
    pub vehicle: usize,
    pub day: f64,
    pub distance_m: f64,
    /// Wheelsets turned in this visit.
    pub wheelsets: u32,
    /// Largest diameter loss over the vehicle's wheels, m (the cut follows the worst wheel).
    pub diameter_loss_m: f64,
    /// Diameter after the cut, m.
    pub diameter_after_m: f64,
    /// Material turned off, all wheels of the vehicle together, m³.
    pub volume_removed_m3: f64,
    /// Why: the limits breached, or "interval".
    pub reason: String,
    /// The cut went below the scrap diameter: the wheels were replaced by new ones.
    pub scrapped: bool,
}

/// What went wrong in a sample that failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleFailure {
    /// The stage: "operation", "wheel wear", "rail wear", "measures".
    pub stage: String,
    pub reason: String,
}

/// Everything a successful sample contributes.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SampleOutput {
    pub wheel_profiles: Vec<WheelObservation>,
    pub rail_profiles: Vec<RailObservation>,
    pub wheel_measures: Vec<WheelMeasureRow>,
    pub rail_measures: Vec<RailMeasureRow>,
    pub time_to_limit: Vec<TimeToLimitRow>,
    pub turnings: Vec<TurningRow>,
}

/// A sample's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SampleOutcome {
    Done(SampleOutput),
    Failed(SampleFailure),
}

/// One Monte Carlo sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRecord {
    pub sample: u32,
    pub inputs: SampledInputs,
    pub outcome: SampleOutcome,
    /// The trajectories it read, in key order (see [`TrajectoryRead`]).
    #[serde(default)]
    pub reads: Vec<TrajectoryRead>,
}

/// What the steady-curving solves and wear steps of a trajectory did up to one of its
/// steps (cumulative from its start; every count only grows along the trajectory).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SolveCounts {
    pub evaluations: u64,
    /// Solves that failed from every start and took the previous state's loads of their cell.
    pub reused: u64,
    /// Wide-curve cells without an equilibrium, taken as unworn.
    pub dropped: u64,
    /// Solves that converged only after the profile continuation (counted among the
    /// converged ones too, by the stage of their last solve).
    pub continued: u64,
    /// Largest equilibrium residual accepted.
    pub worst_residual: f64,
    /// Solves that converged, by stage.
    pub converged: ConvergedByStage,
    /// The trajectory's wear steps.
    pub steps: StepCounts,
    /// Seizure share and high-pressure patches of its steps' loads.
    pub seizure: SeizureWatch,
}

/// Which shared trajectory a sample read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum TrajectoryKey {
    /// The wheels of vehicle start set `set` under load state `load_state`.
    Wheel { set: u32, load_state: u32 },
    /// The rails of rail curve `curve` under load state `load_state`.
    Rail { curve: u32, load_state: u32 },
}

impl TrajectoryKey {
    pub fn load_state(&self) -> u32 {
        match *self {
            TrajectoryKey::Wheel { load_state, .. } | TrajectoryKey::Rail { load_state, .. } => {
                load_state
            }
        }
    }
}

/// How far a sample read one trajectory: the step that covers its farthest read (or the
/// trajectory's stop, one past its last step) and the trajectory's counts up to it.
///
/// The counts a report states are those of the steps the samples read, taken from the
/// records (the farthest read of each trajectory over all samples), not from the
/// trajectories in memory: so they are a function of the set of samples alone, and a run,
/// the merge of its shards and a resumed run state the same counts (issue 20).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryRead {
    pub trajectory: TrajectoryKey,
    pub step: u32,
    pub counts: SolveCounts,
}

/// How the deterministic core's wear-load cache was used (for the summary and benches).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CacheStats {
    pub requests: u64,
    pub computed: u64,
    /// Largest equilibrium residual accepted in a steady-curving solve (over the weight).
    #[serde(default)]
    pub worst_residual: f64,
    /// Solves whose every start stalled (warm, other flanges, cold): recorded failures, after
    /// which the cell reused its loads of the previous state.
    #[serde(default)]
    pub reused_solves: u64,
    /// Wide-curve cells without an equilibrium, taken as unworn.
    #[serde(default)]
    pub unworn_cells: u64,
    /// Solves that converged only after following the equilibrium through intermediate
    /// profiles from the geometry it last converged on (also counted in `converged`).
    #[serde(default)]
    pub continued_solves: u64,
    /// Solves that converged, by the stage that got there.
    #[serde(default)]
    pub converged: ConvergedByStage,
    /// What the wear steps of the reference trajectories did.
    #[serde(default)]
    pub wear_steps: StepCounts,
    /// Seizure share and high-pressure patches over those steps (issue 15).
    #[serde(default)]
    pub seizure: SeizureWatch,
}

/// The wear steps of trajectories: taken, retried shorter by the step control, and taken
/// with their error estimate above the tolerance (`StepStrategy::Controlled`; the other
/// strategies only take steps).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepCounts {
    pub accepted: u64,
    pub rejected: u64,
    pub over_tolerance: u64,
    /// Largest error estimate of a step taken (m of depth; 0 without step control).
    pub largest_error_m: f64,
}

impl StepCounts {
    /// The sum of two tallies (saturating), the larger estimate.
    pub fn merged(&self, other: &Self) -> Self {
        Self {
            accepted: self.accepted.saturating_add(other.accepted),
            rejected: self.rejected.saturating_add(other.rejected),
            over_tolerance: self.over_tolerance.saturating_add(other.over_tolerance),
            largest_error_m: self.largest_error_m.max(other.largest_error_m),
        }
    }
}

/// Issue 15's watch on numerical feedback through the profile, over the wear steps of the
/// reference trajectories: the share of each step's worn volume that comes from the Archard
/// map's seizure region (p ≥ 0.8 H, coefficient k4), the patches whose peak Hertz pressure
/// p0 exceeds 1.5 × 0.8 H, and the trajectories whose seizure share grew in each of their
/// last steps ([`crate::simulate::growing_seizure_run`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SeizureWatch {
    /// Wear steps whose loads came from a local law (the seizure share is defined).
    pub local_steps: u64,
    /// Largest seizure share of a step's worn volume (0–1).
    pub largest_share: f64,
    /// Patches in all steps' loads, and those above 1.5 × 0.8 H.
    pub patches: u64,
    pub high_pressure_patches: u64,
    /// Patches narrower (2b) than two node spacings of their rail's profile.
    #[serde(default)]
    pub narrow_patches: u64,
    /// Trajectories whose seizure share grew in each of their last steps and doubled.
    pub growing_trajectories: u64,
}

impl SeizureWatch {
    /// The watch over one trajectory's steps (their loads' diagnostics, in order).
    pub fn of_steps(steps: &[crate::simulate::PressureDiagnostics]) -> Self {
        let shares: Vec<f64> = steps.iter().map(|p| p.seizure_share()).collect();
        Self {
            local_steps: shares.iter().filter(|s| s.is_finite()).count() as u64,
            largest_share: shares
                .iter()
                .filter(|s| s.is_finite())
                .fold(0.0, |a, &b| a.max(b)),
            patches: steps.iter().map(|p| p.patches as u64).sum(),
            high_pressure_patches: steps.iter().map(|p| p.high_pressure_patches as u64).sum(),
            narrow_patches: steps.iter().map(|p| p.narrow_patches as u64).sum(),
            growing_trajectories: u64::from(
                crate::simulate::growing_seizure_run(&shares).is_some(),
            ),
        }
    }

    /// Two watches together (counts summed, the larger share).
    pub fn merged(&self, other: &Self) -> Self {
        Self {
            local_steps: self.local_steps.saturating_add(other.local_steps),
            largest_share: self.largest_share.max(other.largest_share),
            patches: self.patches.saturating_add(other.patches),
            high_pressure_patches: self
                .high_pressure_patches
                .saturating_add(other.high_pressure_patches),
            narrow_patches: self.narrow_patches.saturating_add(other.narrow_patches),
            growing_trajectories: self
                .growing_trajectories
                .saturating_add(other.growing_trajectories),
        }
    }
}

/// Converged steady-curving solves counted by the stage whose Newton iteration reached the
/// tolerance ([`SolveStage`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ConvergedByStage {
    pub warm: u64,
    pub centred: u64,
    pub yaw_held: u64,
    #[serde(default)]
    pub other_flanges: u64,
    pub continuation: u64,
    pub settling: u64,
}

impl ConvergedByStage {
    pub fn add(&mut self, stage: SolveStage) {
        let count = match stage {
            SolveStage::Warm => &mut self.warm,
            SolveStage::Centred => &mut self.centred,
            SolveStage::YawHeld => &mut self.yaw_held,
            SolveStage::OtherFlanges => &mut self.other_flanges,
            SolveStage::Continuation => &mut self.continuation,
            SolveStage::Settling => &mut self.settling,
        };
        *count += 1;
    }

    /// The sum of two tallies (saturating).
    pub fn merged(&self, other: &Self) -> Self {
        Self {
            warm: self.warm.saturating_add(other.warm),
            centred: self.centred.saturating_add(other.centred),
            yaw_held: self.yaw_held.saturating_add(other.yaw_held),
            other_flanges: self.other_flanges.saturating_add(other.other_flanges),
            continuation: self.continuation.saturating_add(other.continuation),
            settling: self.settling.saturating_add(other.settling),
        }
    }

    /// (what the stage started from, count), in the order of [`SolveStage`]'s variants.
    pub fn entries(&self) -> [(&'static str, u64); 6] {
        [
            (SolveStage::Warm, self.warm),
            (SolveStage::OtherFlanges, self.other_flanges),
            (SolveStage::Centred, self.centred),
            (SolveStage::YawHeld, self.yaw_held),
            (SolveStage::Continuation, self.continuation),
            (SolveStage::Settling, self.settling),
        ]
        .map(|(stage, count)| (stage.start(), count))
    }

    pub fn total(&self) -> u64 {
        self.entries().iter().map(|(_, n)| n).sum()
    }
}

impl CacheStats {
    /// The counts of the steps the `records` read: per trajectory its farthest read over
    /// all records, summed over trajectories. `requests` is what evaluating each sample on
    /// its own would have cost: per record, the evaluations of every trajectory of its load
    /// state (an estimate from above, as the shared lengths are the longest).
    pub fn of_records(records: &[SampleRecord]) -> Self {
        let mut farthest: std::collections::BTreeMap<TrajectoryKey, TrajectoryRead> =
            std::collections::BTreeMap::new();
        for read in records.iter().flat_map(|r| r.reads.iter()) {
            farthest
                .entry(read.trajectory)
                .and_modify(|f| {
                    if read.step > f.step {
                        *f = *read;
                    }
                })
                .or_insert(*read);
        }
        let mut per_state: std::collections::BTreeMap<u32, u64> = Default::default();
        let mut c = CacheStats::default();
        for read in farthest.values() {
            let n = &read.counts;
            *per_state.entry(read.trajectory.load_state()).or_default() += n.evaluations;
            c.computed += n.evaluations;
            c.worst_residual = c.worst_residual.max(n.worst_residual);
            c.reused_solves += n.reused;
            c.unworn_cells += n.dropped;
            c.continued_solves += n.continued;
            c.converged = c.converged.merged(&n.converged);
            c.wear_steps = c.wear_steps.merged(&n.steps);
            c.seizure = c.seizure.merged(&n.seizure);
        }
        let requests: u64 = records
            .iter()
            .filter_map(|r| r.reads.first())
            .map(|read| per_state[&read.trajectory.load_state()])
            .sum();
        c.requests = requests.max(c.computed);
        c
    }

    pub fn hit_rate(&self) -> f64 {
        if self.requests == 0 {
            0.0
        } else {
            1.0 - self.computed as f64 / self.requests as f64
        }
    }
}

/// The planner's result: layout plus the records (in sample order once folded). This is
/// also the content of a shard's partial file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanResult {
    pub layout: PlanLayout,
    /// The shard that produced these records ("1/1" for a whole run; "merged" after merge).
    pub shard: String,
    pub records: Vec<SampleRecord>,
    /// Samples of the plan not run because `--max-minutes` stopped the run.
    pub not_run: Vec<u32>,
    pub cache: CacheStats,
    /// Wall time of the sampling, s (not part of any table, so runs stay byte-identical).
    pub wall_seconds: f64,
    /// How the fleet's measured wheels started.
    #[serde(default)]
    pub measured_start: MeasuredStart,
}

/// How the fleet's measured wheels started ([`crate::planner::join`]), for the summary.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MeasuredStart {
    /// Vehicles with measured wheels joined to their design's reference trajectory.
    pub joined_vehicles: u32,
    /// Vehicles with measured wheels on trajectories of their own.
    pub own_vehicles: u32,
    /// Largest misfit of a joined wheel in any load state, m.
    pub largest_joined_misfit_m: f64,
    /// Smallest misfit that kept a vehicle off the join, m (0: none did).
    pub smallest_own_misfit_m: f64,
    /// The join's tolerance, m (0: `start = "own"`).
    pub tolerance_m: f64,
}

/// The wear factor's median in facts written before it was recorded: 1.
fn unit_median() -> f64 {
    1.0
}

#[cfg(test)]
mod seizure_watch_tests {
    use super::SeizureWatch;
    use crate::simulate::PressureDiagnostics;

    fn step(volume: f64, seizure: f64, patches: usize, high: usize) -> PressureDiagnostics {
        PressureDiagnostics {
            volume,
            seizure_volume: seizure,
            patches,
            high_pressure_patches: high,
            ..Default::default()
        }
    }

    /// Recounted by hand: shares 0.1, 0.25, 0.4, 0.6 (three rises, 0.6 ≥ 2 × 0.1: flagged),
    /// a step without local wear (NaN share) not counted; 4 + 5 + 6 + 7 + 3 patches.
    #[test]
    fn the_watch_counts_steps_patches_and_flags_a_growing_share() {
        let steps = [
            step(0.0, 0.0, 3, 0),
            step(1.0, 0.1, 4, 0),
            step(2.0, 0.5, 5, 1),
            step(1.0, 0.4, 6, 2),
            step(1.0, 0.6, 7, 3),
        ];
        let w = SeizureWatch::of_steps(&steps);
        assert_eq!(w.local_steps, 4);
        assert!((w.largest_share - 0.6).abs() < 1e-15);
        assert_eq!((w.patches, w.high_pressure_patches), (25, 6));
        assert_eq!(w.growing_trajectories, 1);
        // A share that falls at the end is not flagged; merging sums counts, keeps the max.
        let calm = SeizureWatch::of_steps(&steps[..4].iter().rev().cloned().collect::<Vec<_>>());
        assert_eq!(calm.growing_trajectories, 0);
        let both = w.merged(&calm);
        assert_eq!((both.local_steps, both.growing_trajectories), (7, 1));
        assert!((both.largest_share - 0.6).abs() < 1e-15);
    }
}
