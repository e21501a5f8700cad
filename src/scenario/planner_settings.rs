//! The `[planner]` table of a scenario file: snapshot times, the wear law and step strategy,
//! the profile grid, and the stochastic inputs sampled per Monte Carlo sample. Every key is
//! optional; the defaults are stated here and echoed in each report's `summary.md`.
//!
//! ```toml
//! [planner]
//! snapshot_days = [0, 91, 182, 273, 365]  # default: quarterly, ending at the horizon
//! grid_points = 120                        # points of the manifold grids per profile
//! wear_law = { law = "tgamma" }            # any law of `wear::law` (default T-gamma)
//! step = { strategy = "adaptive", wheel_depth_mm = 0.1, rail_depth_mm = 0.2,
//!          max_wheel_km = 2000.0, max_rail_axle_passages = 200000.0 }
//!                                          # or { strategy = "controlled", wheel_error_mm,
//!                                          # rail_error_mm (each optional: a side without
//!                                          # one takes Euler steps), + the adaptive keys
//!                                          # as limits }
//! wheel_nodes = 300                        # profile points after each update
//! rail_nodes = 300
//! wheel_positions = "each"                 # or "vehicle_mean" (one profile per vehicle)
//! step_depth = "raw"                       # or "smoothed": what the depth limit bounds
//! loads = { model = "quasi_static" }       # or { model = "time_domain", realisations = 4 }
//! payload_states = 1                       # load-factor states per cell (1: the mean)
//! rail_wheel_states = 3                    # wheel states of the own fleet the rails run
//!                                          # against (1: the initial wheels only)
//! cells = "network"                        # or "virtual_track": how wheel cells are binned
//! smoothing = { method = "gaussian", sigma_mm = 1.0 }  # of each step's depth (or
//!                                          # moving_average / window_mm, none)
//! measured_wheels = { start = "joined", tolerance_mm = 0.5 }  # or { start = "own" }
//!
//! [planner.friction]                       # friction collective, one state per sample
//! values = [0.25, 0.30, 0.40]              # on rails of friction class "dry"
//! weights = [0.25, 0.50, 0.25]
//! lubricated_values = [0.10, 0.15, 0.20]   # the same states on "lubricated" rails
//!
//! [planner.wear_coefficient]               # multiplier on the law's coefficients
//! log_sd = 0.2                             # log-normal (0 = fixed)
//! median = 1.0                             # optional; `railwear calibrate` writes both
//! ```
//!
//! * **Friction** (seed 001 §4.3 runs its curves with a collective of friction values and
//!   weights): each sample draws one state of the collective for the whole horizon — the
//!   year-to-year spread of adhesion conditions (a wet or a dry year), not the daily one,
//!   which the weights of a single state would average out. A rail's friction class
//!   (network file: `friction_class = "dry" | "lubricated"`) picks the value of that state:
//!   `values` on dry rails, `lubricated_values` on lubricated ones, state by state (a wet
//!   year is wet on both). Seed 001 §4.3's collectives are dry 0.25/0.35/0.45 and lubricated
//!   0.10/0.15/0.20; without `lubricated_values`, three states take the latter, any other
//!   count its middle value 0.15 in every state.
//! * **Wear coefficient**: the laws' coefficients are uncertain by a factor (seed 003 §5
//!   reports wear-map coefficients scattered over a factor ≈ 2 between tests); a log-normal
//!   multiplier with median 1 and the given standard deviation of its logarithm. Since every
//!   load is linear in it, a sample with factor κ follows the reference trajectory at
//!   κ times its distance ([`crate::planner::trajectory`]); no extra wear evaluation.
//! * **Wheel positions**: `each` (default) evolves every wheel position of a vehicle on its
//!   own loads; `vehicle_mean` evolves one profile per vehicle under the mean load of all
//!   its wheels, as seeds 000 and 002 average their wear over the vehicle's wheels (and as
//!   `railwear simulate` does), so every position reports the same profile.
//! * **Step depth**: `raw` (default) sizes each step on the largest depth of the wear load as
//!   computed (seed 000 eq. 8 and 10, seed 002 §5); `smoothed` on the largest depth the
//!   update removes after its smoothing. They differ where a contact band is narrower than
//!   the smoothing window — a rail's gauge corner under flange contact, whose raw peak can be
//!   several times the depth actually removed — and there `smoothed` bounds what the profile
//!   changes by per step, with fewer steps.
//! * **Step strategy**: `adaptive` (Euler steps sized by the depth limit), `constant`, or
//!   `controlled`: steps sized so that their estimate of the Euler step's error on
//!   the maintenance measures meets `wheel_error_mm` / `rail_error_mm` per step (a side
//!   whose tolerance is left out takes the adaptive Euler steps), the adaptive keys
//!   bounding the step ([`crate::wear::step_control`]). `estimate = "midpoint"` (default)
//!   takes midpoint steps (two evaluations per step, first order in the tolerance);
//!   `estimate = "trapezoid"` takes Euler steps checked against the trapezoidal rule with
//!   the end state's loads, which are the next step's start loads (one evaluation per
//!   accepted step, order ½ in the tolerance; [`crate::wear::StepEstimate`]). README,
//!   "Planner cost".
//! * **Payload states**: the vehicles carry their type's mean payload (1, default), or the
//!   wear loads of each cell are the probability-weighted mean over `payload_states` states
//!   of the type's load-factor distribution — equal-probability bins, each at its
//!   conditional mean ([`crate::planner::quasi_static::payload_states`]): the expected wear
//!   over the payload spread, at `payload_states` times the cost. The operation's own payload
//!   draws (per run) still carry the rails' tonnage.
//! * **Rail wheel states** (issue 16): the rails wear against the own fleet's wheels as they
//!   wear, not against the initial wheels only. Each wheel set's reference trajectory is
//!   read at `rail_wheel_states` distances spread evenly over the wheels' running life in
//!   the horizon — from new to the reference operation's mean distance per vehicle over the
//!   horizon, or to the first reprofiling limit (or interval) if that comes first, after
//!   which turned wheels start again — and each state's rail loads are weighted by its
//!   share of the axle passages (trapezoidal weights: a load linear in the distance is
//!   averaged exactly), as seed 000 Fig. 8 and seed 003's w = Σ_j w_j p_j do. The mix is
//!   the horizon's mean: a rail's first days see worn wheels in it too (state it when the
//!   horizon is much longer than a wheel life: there the mix is what the rail sees).
//!   1 keeps the initial wheels only; other traffic keeps its classes as before.
//! * **Measured wheels** (fleet `measured = …`, `railwear fleet import`): `joined` (default)
//!   follows each measured wheel on its design profile's reference trajectory from its
//!   equivalent state, with the measured differences carried as offsets, where the
//!   reference explains the wheel within `tolerance_mm` (measures and shape); a vehicle
//!   that it does not gets its own trajectory, as `own` gives every measured vehicle
//!   ([`crate::planner::join`]). A turning restores the design profile either way.
//! * **Cells**: the wheels' load cells bin the network's curve pieces by curve band
//!   (`network`, default) or by the classes of the statistical virtual track of seed 002 §6
//!   under the scenario's `[virtual_track]` bins (`virtual_track`: each cell on its class's
//!   mean curve, cant and speed — the virtual track as the planner's fast path, with as few
//!   cells as its bins make; [`crate::planner::cells::wheel_cells`]). Rails keep their own
//!   section's curve either way.
//! * **Loads**: `quasi_static` (default) solves the steady curving of each load cell on
//!   ideal track ([`crate::planner::quasi_static`]); `time_domain` runs the vehicle through
//!   each cell's curve with the track irregularities of a realisation drawn per sample
//!   ([`crate::planner::time_domain`]) — the dynamics of `railwear simulate` (seed 003 §2:
//!   the lateral rail irregularities excite the vehicle, and the wear takes over their
//!   stochasticity). Each sample draws one realisation index 0 … `realisations` − 1 for the
//!   whole network (every section gets its own realisation of its irregularity model under
//!   that index), so the wear-load cache is keyed by (friction state, realisation). One
//!   time-domain cell costs ≈ 0.1 s for the Manchester coach and ≈ 0.74 s for a Sirio tram,
//!   ≈ 45 times its steady-curving solve (criterion, `benches/planner_bench.rs`): the mode is
//!   for small networks and for checking the quasi-static forecast, not for the default
//!   scenario. Straight track wears under it too (one more cell per rails and leading end).

use std::path::Path;

use serde::Deserialize;

use crate::network::FrictionClass;
use crate::wear::{Smoothing, StepStrategy, WearLaw};

/// `[planner]` as written.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    #[serde(default)]
    pub snapshot_days: Option<Vec<f64>>,
    #[serde(default)]
    pub grid_points: Option<usize>,
    #[serde(default)]
    pub wear_law: Option<WearLaw>,
    #[serde(default)]
    pub step: Option<StepStrategy>,
    #[serde(default)]
    pub wheel_nodes: Option<usize>,
    #[serde(default)]
    pub rail_nodes: Option<usize>,
    #[serde(default)]
    pub friction: Option<FrictionSpec>,
    #[serde(default)]
    pub wear_coefficient: Option<WearCoefficientSpec>,
    #[serde(default)]
    pub wheel_positions: WheelPositions,
    #[serde(default)]
    pub step_depth: StepDepth,
    #[serde(default)]
    pub loads: LoadModel,
    #[serde(default)]
    pub payload_states: Option<usize>,
    #[serde(default)]
    pub rail_wheel_states: Option<usize>,
    #[serde(default)]
    pub cells: CellSource,
    #[serde(default)]
    pub smoothing: Option<Smoothing>,
    #[serde(default)]
    pub measured_wheels: MeasuredWheels,
}

/// How wheels that start from a measured profile (fleet `measured = …`) are followed
/// (`[planner.measured_wheels]`, [`crate::planner::join`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "start", rename_all = "snake_case", deny_unknown_fields)]
pub enum MeasuredWheels {
    /// On their design's reference trajectory from their equivalent state, where it is
    /// within `tolerance_mm` of the measured wheel; else on their own trajectory.
    Joined {
        #[serde(default = "default_join_tolerance_mm")]
        tolerance_mm: f64,
    },
    /// Every measured vehicle on its own trajectory (cost grows with distinct vehicles).
    Own,
}

/// 0.5 mm: five times MiniProf's repeatability (0.1 mm, issue 19). A vehicle's misfit is
/// the largest of its wheels' three measures, so measurement noise alone puts it near three
/// repeatabilities (measured: 0.23 mm for the bundled synthetic campaign's Sirio trams, 36
/// measures each with ≈ 0.08 mm of noise); a vehicle that wore along another path is
/// further off.
fn default_join_tolerance_mm() -> f64 {
    0.5
}

impl Default for MeasuredWheels {
    fn default() -> Self {
        MeasuredWheels::Joined {
            tolerance_mm: default_join_tolerance_mm(),
        }
    }
}

/// How the wheels' load cells bin the network's curves (`[planner] cells`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CellSource {
    /// By curve band (the operation's radius bands, doubling from 50 m).
    #[default]
    Network,
    /// By the classes of the type's statistical virtual track (the scenario's
    /// `[virtual_track]` bins), each cell on its class's mean curve.
    VirtualTrack,
}

/// Where a load cell's wear loads come from (`[planner] loads`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum LoadModel {
    /// Steady curving on ideal track.
    #[default]
    QuasiStatic,
    /// Time-domain runs through each cell's curve with sampled irregularity realisations.
    TimeDomain(TimeDomainSettings),
}

/// `loads = { model = "time_domain", … }`: the realisations sampled and the cell track
/// ([`crate::planner::time_domain`] lays it out).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainSettings {
    /// Irregularity realisations per section that samples draw from.
    #[serde(default = "default_realisations")]
    pub realisations: u32,
    /// Straight track before the curve's transition, m.
    #[serde(default = "default_lead_in_m")]
    pub lead_in_m: f64,
    /// Clothoid (with the cant ramp) into the curve, m.
    #[serde(default = "default_transition_m")]
    pub transition_m: f64,
    /// Running on the curve, with the whole vehicle on it, before the wear window, m.
    #[serde(default = "default_settle_m")]
    pub settle_m: f64,
    /// Length of curve whose contact history makes the wear loads, m.
    #[serde(default = "default_window_m")]
    pub window_m: f64,
    /// Track length each output sample of the window stands for, m.
    #[serde(default = "default_sample_step_m")]
    pub sample_step_m: f64,
}

// Defaults of the time-domain cell track. Four realisations: the smallest pool whose spread
// the summary can show with its quartiles; more cost one trajectory set each.
fn default_realisations() -> u32 {
    4
}
// 20 m of straight and a 20 m clothoid: a tram or coach enters the curve from a settled
// state (the straight's length is that of the bundled curve cases' run-ins, networks/cases).
fn default_lead_in_m() -> f64 {
    20.0
}
fn default_transition_m() -> f64 {
    20.0
}
// 20 m on the curve before the window: the entry transient of the bundled vehicles decays
// within ≈ 10 m at their line speeds (`railwear dynamics` on networks/sections).
fn default_settle_m() -> f64 {
    20.0
}
// A 50 m window covers the irregularities' wavelengths up to 50 m once and the 3–25 m band,
// where the FRA and German spectra hold most of their lateral variance, twice or more.
fn default_window_m() -> f64 {
    50.0
}
// 0.5 m: `railwear simulate`'s default sample step (networks/cases).
fn default_sample_step_m() -> f64 {
    0.5
}

impl Default for TimeDomainSettings {
    fn default() -> Self {
        Self {
            realisations: default_realisations(),
            lead_in_m: default_lead_in_m(),
            transition_m: default_transition_m(),
            settle_m: default_settle_m(),
            window_m: default_window_m(),
            sample_step_m: default_sample_step_m(),
        }
    }
}

impl LoadModel {
    /// Realisations per section the samples draw from (1 for quasi-static loads, which do
    /// not see irregularities).
    pub fn realisations(&self) -> u32 {
        match self {
            LoadModel::QuasiStatic => 1,
            LoadModel::TimeDomain(t) => t.realisations,
        }
    }

    fn check(&self) -> Result<(), (&'static str, String, String)> {
        let LoadModel::TimeDomain(t) = self else {
            return Ok(());
        };
        if !(1..=1000).contains(&t.realisations) {
            return Err((
                "loads.realisations",
                t.realisations.to_string(),
                "must be between 1 and 1000".into(),
            ));
        }
        let lengths = [
            ("loads.lead_in_m", t.lead_in_m, 0.0),
            ("loads.transition_m", t.transition_m, 0.0),
            ("loads.settle_m", t.settle_m, 0.0),
            ("loads.window_m", t.window_m, t.sample_step_m),
        ];
        for (key, value, least) in lengths {
            if !(value.is_finite() && value >= least && value <= 10_000.0) {
                return Err((
                    key,
                    value.to_string(),
                    format!("must be a length from {least} m to 10 000 m"),
                ));
            }
        }
        // From 1 cm (about a contact patch's length; finer steps repeat the same contact and
        // 1e-300 m would ask for 10³⁰⁰ samples) to 5 m.
        if !(t.sample_step_m.is_finite() && t.sample_step_m >= 0.01 && t.sample_step_m <= 5.0) {
            return Err((
                "loads.sample_step_m",
                t.sample_step_m.to_string(),
                "must lie in [0.01, 5] m".into(),
            ));
        }
        Ok(())
    }
}

/// Which depth of a wear load the step's depth limit bounds (defined with the step
/// strategies, which the single-section evolution shares).
pub use crate::wear::StepDepth;

/// How the wheel positions of a vehicle evolve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WheelPositions {
    /// Each position on its own loads.
    #[default]
    Each,
    /// One profile under the mean load of all the vehicle's wheels (seed 000 eq. 4–8).
    VehicleMean,
}

/// `[planner.friction]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    pub values: Vec<f64>,
    pub weights: Vec<f64>,
    #[serde(default)]
    pub lubricated_values: Option<Vec<f64>>,
}

/// `[planner.wear_coefficient]`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WearCoefficientSpec {
    pub log_sd: f64,
    /// Median of the factor (default 1: the law's coefficients as published); a calibrated
    /// scenario carries the posterior's (issue 19).
    #[serde(default)]
    pub median: Option<f64>,
}

/// A `[planner]` value out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: planner.{key} = {value}: {reason}")]
pub struct PlannerSettingsError {
    pub file: String,
    pub key: &'static str,
    pub value: String,
    pub reason: String,
}

/// Checked planner settings, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    pub snapshot_days: Vec<f64>,
    pub grid_points: usize,
    pub wear_law: WearLaw,
    pub step: StepStrategy,
    pub wheel_nodes: usize,
    pub rail_nodes: usize,
    /// Friction states (coefficient on dry rails, probability), probabilities summing to 1.
    pub friction: Vec<(f64, f64)>,
    /// Coefficient of each friction state on lubricated rails.
    pub lubricated_friction: Vec<f64>,
    pub wear_log_sd: f64,
    /// Median of the per-sample wear-coefficient factor (1 unless calibrated).
    pub wear_median: f64,
    pub wheel_positions: WheelPositions,
    pub step_depth: StepDepth,
    pub loads: LoadModel,
    /// Payload states per load cell (1: the mean payload).
    pub payload_states: usize,
    /// Wheel states of each own-fleet wheel set that the rails wear against (1: the initial
    /// wheels only; [`crate::planner::load_cells`]' rail traffic).
    pub rail_wheel_states: usize,
    pub cells: CellSource,
    /// Smoothing of each step's depth before its removal ([`Smoothing`]).
    pub smoothing: Smoothing,
    pub measured_wheels: MeasuredWheels,
}

/// Dry wheel–rail friction of seed 001 (μ 0.3 on dry rail in its GENSYS runs) with a
/// lower (0.25, damp) and a higher (0.4, very dry) state; weights assumed (1/4, 1/2, 1/4).
const DEFAULT_FRICTION: [(f64, f64); 3] = [(0.25, 0.25), (0.30, 0.5), (0.40, 0.25)];
/// Seed 001 §4.3's lubricated collective (0.10, 0.15, 0.20), paired state by state with three
/// dry states; its middle value for any other count.
const LUBRICATED_FRICTION: [f64; 3] = [0.10, 0.15, 0.20];
/// Default spread of the wear coefficient: log-sd 0.2 (a factor 1.5 at ±2σ), assumed
/// (seed 003 §5 gives a scatter, not a distribution).
const DEFAULT_WEAR_LOG_SD: f64 = 0.2;
/// Seed 002's wheel depth threshold per step (0.1 mm); rails 0.2 mm (seed 000 updates its
/// rail after ≈ 0.1–0.2 mm; the coarser value halves the rail work of a network).
const DEFAULT_WHEEL_DEPTH_MM: f64 = 0.1;
const DEFAULT_RAIL_DEPTH_MM: f64 = 0.2;
/// Step caps: 2000 km of wheel running, 200 000 axle passages of rail.
const DEFAULT_MAX_WHEEL_KM: f64 = 2000.0;
const DEFAULT_MAX_RAIL_PASSAGES: f64 = 200_000.0;
/// Grid and profile resolution: 120 grid points (≈ 1.2 mm apart on a 140 mm wheel) and
/// 300 profile nodes (≈ 0.5 mm) keep a wear step near 10 ms.
const DEFAULT_GRID_POINTS: usize = 120;
/// Most payload states: each multiplies the cost of every load cell.
const MAX_PAYLOAD_STATES: usize = 9;

/// Default number of own-fleet wheel states per rail load (seed 001 §4.4 runs its rails
/// under three wheel profiles: new, ≈ 28 000 and ≈ 51 000 km, equally weighted).
const DEFAULT_RAIL_WHEEL_STATES: usize = 3;

/// Largest `rail_wheel_states`: each state multiplies the rails' load evaluations.
const MAX_RAIL_WHEEL_STATES: usize = 9;
const DEFAULT_NODES: usize = 300;

impl PlannerSettings {
    /// Checks a spec against the horizon; `file` names the scenario in errors.
    pub fn from_spec(
        spec: &PlannerSpec,
        horizon_days: f64,
        file: &Path,
    ) -> Result<Self, PlannerSettingsError> {
        let err = |key: &'static str, value: String, reason: &str| PlannerSettingsError {
            file: file.display().to_string(),
            key,
            value,
            reason: reason.to_string(),
        };
        let snapshot_days = match &spec.snapshot_days {
            Some(days) => check_snapshots(days, horizon_days)
                .map_err(|r| err("snapshot_days", format!("{days:?}"), &r))?,
            None => (0..=4).map(|q| horizon_days * q as f64 / 4.0).collect(),
        };
        let grid_points = spec.grid_points.unwrap_or(DEFAULT_GRID_POINTS);
        if !(10..=2000).contains(&grid_points) {
            return Err(err(
                "grid_points",
                grid_points.to_string(),
                "must be between 10 and 2000",
            ));
        }
        let wear_law = spec
            .wear_law
            .unwrap_or_else(|| WearLaw::default_named("tgamma").expect("built-in law"));
        wear_law
            .validate()
            .map_err(|e| err("wear_law", format!("{wear_law:?}"), &e.to_string()))?;
        let step = spec.step.unwrap_or(StepStrategy::Adaptive {
            wheel_depth_mm: DEFAULT_WHEEL_DEPTH_MM,
            rail_depth_mm: DEFAULT_RAIL_DEPTH_MM,
            max_wheel_km: DEFAULT_MAX_WHEEL_KM,
            max_rail_axle_passages: DEFAULT_MAX_RAIL_PASSAGES,
        });
        step.validate()
            .map_err(|e| err("step", format!("{step:?}"), &e.to_string()))?;
        let nodes = |key, v: Option<usize>| {
            let n = v.unwrap_or(DEFAULT_NODES);
            if (50..=5000).contains(&n) {
                Ok(n)
            } else {
                Err(err(key, n.to_string(), "must be between 50 and 5000"))
            }
        };
        let wheel_nodes = nodes("wheel_nodes", spec.wheel_nodes)?;
        let rail_nodes = nodes("rail_nodes", spec.rail_nodes)?;
        let friction = match &spec.friction {
            Some(f) => {
                check_friction(f).map_err(|(key, value, reason)| err(key, value, &reason))?
            }
            None => DEFAULT_FRICTION.to_vec(),
        };
        let lubricated_friction = match spec
            .friction
            .as_ref()
            .and_then(|f| f.lubricated_values.as_ref())
        {
            Some(v) => {
                check_lubricated(v, friction.len())
                    .map_err(|(key, value, reason)| err(key, value, &reason))?;
                v.clone()
            }
            None if friction.len() == LUBRICATED_FRICTION.len() => LUBRICATED_FRICTION.to_vec(),
            None => vec![LUBRICATED_FRICTION[1]; friction.len()],
        };
        let wear_log_sd = spec
            .wear_coefficient
            .map_or(DEFAULT_WEAR_LOG_SD, |w| w.log_sd);
        if !(wear_log_sd.is_finite() && (0.0..=2.0).contains(&wear_log_sd)) {
            return Err(err(
                "wear_coefficient.log_sd",
                wear_log_sd.to_string(),
                "must be between 0 and 2",
            ));
        }
        let wear_median = spec.wear_coefficient.and_then(|w| w.median).unwrap_or(1.0);
        // 1/100–100: the seeds' own models were 4–18× off their field data before tuning
        // (seed 001 Table 5-2); a factor beyond 100 is a unit error, not a calibration.
        if !(wear_median.is_finite() && (0.01..=100.0).contains(&wear_median)) {
            return Err(err(
                "wear_coefficient.median",
                wear_median.to_string(),
                "must be between 0.01 and 100",
            ));
        }
        spec.loads
            .check()
            .map_err(|(key, value, reason)| err(key, value, &reason))?;
        let payload_states = spec.payload_states.unwrap_or(1);
        if !(1..=MAX_PAYLOAD_STATES).contains(&payload_states) {
            return Err(err(
                "payload_states",
                payload_states.to_string(),
                &format!("must be between 1 and {MAX_PAYLOAD_STATES}"),
            ));
        }
        let rail_wheel_states = spec.rail_wheel_states.unwrap_or(DEFAULT_RAIL_WHEEL_STATES);
        if !(1..=MAX_RAIL_WHEEL_STATES).contains(&rail_wheel_states) {
            return Err(err(
                "rail_wheel_states",
                rail_wheel_states.to_string(),
                &format!("must be between 1 and {MAX_RAIL_WHEEL_STATES}"),
            ));
        }
        let smoothing = spec.smoothing.unwrap_or_default();
        check_smoothing(&smoothing).map_err(|(key, value)| {
            err(
                key,
                value.to_string(),
                "must be finite, positive and at most 50 (mm)",
            )
        })?;
        if let MeasuredWheels::Joined { tolerance_mm } = spec.measured_wheels {
            // 1 µm to 5 mm: below, no measured wheel joins (profile files carry µm); above,
            // a wheel half-way to its limits would join a new one.
            if !(tolerance_mm.is_finite() && (1e-3..=5.0).contains(&tolerance_mm)) {
                return Err(err(
                    "measured_wheels.tolerance_mm",
                    tolerance_mm.to_string(),
                    "must be between 0.001 and 5 (mm)",
                ));
            }
        }
        Ok(Self {
            snapshot_days,
            grid_points,
            wear_law,
            step,
            wheel_nodes,
            rail_nodes,
            friction,
            lubricated_friction,
            wear_log_sd,
            wear_median,
            wheel_positions: spec.wheel_positions,
            step_depth: spec.step_depth,
            loads: spec.loads,
            payload_states,
            rail_wheel_states,
            cells: spec.cells,
            smoothing,
            measured_wheels: spec.measured_wheels,
        })
    }
}

/// A smoothing's width, if it is not finite and positive: (key, value in mm).
fn check_smoothing(smoothing: &Smoothing) -> Result<(), (&'static str, f64)> {
    let (key, value) = match *smoothing {
        Smoothing::None => return Ok(()),
        Smoothing::Gaussian { sigma_mm } => ("smoothing.sigma_mm", sigma_mm),
        Smoothing::MovingAverage { window_mm } => ("smoothing.window_mm", window_mm),
        Smoothing::ParabolicSpline { knot_spacing_mm } => {
            ("smoothing.knot_spacing_mm", knot_spacing_mm)
        }
    };
    // 50 mm: wider than any wear band, beyond it the smoothing is no longer local.
    if value.is_finite() && value > 0.0 && value <= 50.0 {
        Ok(())
    } else {
        Err((key, value))
    }
}

impl PlannerSettings {
    /// Load states: (friction state, realisation) pairs; a sample's state indexes the
    /// wear-load cache ([`crate::planner::sample::Trajectories`]).
    pub fn load_states(&self) -> Vec<LoadState> {
        let realisations = self.loads.realisations();
        let time_domain = matches!(self.loads, LoadModel::TimeDomain(_));
        (0..self.friction.len())
            .flat_map(|friction| {
                (0..realisations).map(move |r| LoadState {
                    friction,
                    realisation: time_domain.then_some(r),
                })
            })
            .collect()
    }

    /// Coefficients of friction of load state `state` on rails of `classes` (left, right).
    pub fn friction_on(&self, classes: [FrictionClass; 2], state: LoadState) -> [f64; 2] {
        classes.map(|c| match c {
            FrictionClass::Dry => self.friction[state.friction].0,
            FrictionClass::Lubricated => self.lubricated_friction[state.friction],
        })
    }

    /// Index of (friction state, realisation) in [`Self::load_states`].
    pub fn load_state_index(&self, friction: usize, realisation: Option<u32>) -> usize {
        friction * self.loads.realisations() as usize + realisation.unwrap_or(0) as usize
    }
}

/// One load state of the wear-load cache.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadState {
    /// Index into the friction collective.
    pub friction: usize,
    /// Irregularity realisation (time-domain loads only).
    pub realisation: Option<u32>,
}

fn check_snapshots(days: &[f64], horizon: f64) -> Result<Vec<f64>, String> {
    if days.is_empty() {
        return Err("give at least one snapshot time".into());
    }
    if days
        .iter()
        .any(|d| !d.is_finite() || *d < 0.0 || *d > horizon)
    {
        return Err(format!(
            "every time must lie in 0 … {horizon} days (the horizon)"
        ));
    }
    if days.windows(2).any(|w| w[1] <= w[0]) {
        return Err("times must increase".into());
    }
    Ok(days.to_vec())
}

type FieldError = (&'static str, String, String);

fn check_lubricated(values: &[f64], states: usize) -> Result<(), FieldError> {
    if values.len() != states {
        return Err((
            "friction.lubricated_values",
            format!("{values:?}"),
            format!("needs one value per friction state ({states} values)"),
        ));
    }
    if let Some(v) = values
        .iter()
        .find(|v| !(v.is_finite() && **v > 0.0 && **v <= 1.0))
    {
        return Err((
            "friction.lubricated_values",
            v.to_string(),
            "friction coefficients must lie in (0, 1]".into(),
        ));
    }
    Ok(())
}

fn check_friction(f: &FrictionSpec) -> Result<Vec<(f64, f64)>, FieldError> {
    if f.values.is_empty() || f.values.len() != f.weights.len() {
        return Err((
            "friction.weights",
            format!("{:?}", f.weights),
            format!("needs one weight per value ({} values)", f.values.len()),
        ));
    }
    if let Some(v) = f
        .values
        .iter()
        .find(|v| !(v.is_finite() && **v > 0.0 && **v <= 1.0))
    {
        return Err((
            "friction.values",
            v.to_string(),
            "friction coefficients must lie in (0, 1]".into(),
        ));
    }
    if f.weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
        return Err((
            "friction.weights",
            format!("{:?}", f.weights),
            "weights must be ≥ 0".into(),
        ));
    }
    let total: f64 = f.weights.iter().sum();
    if total <= 0.0 {
        return Err((
            "friction.weights",
            format!("{:?}", f.weights),
            "at least one weight must be positive".into(),
        ));
    }
    Ok(f.values
        .iter()
        .zip(&f.weights)
        .map(|(v, w)| (*v, w / total))
        .collect())
}
