//! The simulation case file (TOML, units in the keys, `deny_unknown_fields`; paths relative
//! to the case file), as bundled in `networks/cases/*.toml`:
//!
//! ```toml
//! name = "Florence A-V08"
//! vehicle = "../../fleets/vehicles/sirio.toml"
//! section = "../sections/florence_av08.toml"
//! speed_kmh = 14.0
//! rail = "../rails/uic60_1in40.csv"     # optional: both rails' initial profile (default
//!                                       # UIC60 1:40)
//! wheel = "../../fleets/wheels/s1002.csv" # optional: the evolving wheel (default: the
//!                                       # vehicle's)
//! tracked_rail = "high"                 # high | low | left | right: the rail that wears
//! payload_kg = 4750.0                   # optional mean payload: loaded dynamics, gross
//!                                       # tonnes
//! creep = "polach"                      # polach | she | linear (dynamics)
//!
//! [[friction]]                          # the load collective's friction (seed 001 §4.3)
//! high_rail = 0.15                      # on the high (outer) rail
//! low_rail = 0.35
//! weight = 0.6667
//!
//! [[wheel_class]]                       # optional: wheel-profile classes for the rail
//! profile = "../../fleets/wheels/s1002.csv"   # (mode "rail"), weights p_j
//! weight = 1.0
//!
//! [irregularities]                      # optional
//! model = "german-low"
//! seed = 1
//!
//! [wear]
//! law = { law = "archard" }             # any wear::WearLaw (tagged by `law`)
//! local_model = "fastsim"               # fastsim | fastrip: the local patch solution
//! window_m = [60.0, 160.0]              # optional: stations sampled for wear (default: all)
//! sample_step_m = 0.5
//! smoothing = { method = "gaussian", sigma_mm = 1.0 }   # optional (or moving_average, window_mm)
//! step = { strategy = "adaptive", wheel_depth_mm = 0.1, rail_depth_mm = 0.05,
//!          max_wheel_km = 2000.0, max_rail_axle_passages = 3000.0 }
//! step_depth = "raw"                    # or "smoothed": the limit bounds the smoothed depth
//! rail_lubrication = { high_rail = "deliberate", low_rail = "natural" }
//!                                       # optional (default dry): the Archard map's factor
//!                                       # per rail (seed 001 §4.5)
//!
//! [run]
//! mode = "rail"                         # rail | wheel | combined (seed 000 Fig. 8)
//! rail_mgt = 2.0                        # rail and combined modes
//! wheel_km = 5000.0                     # wheel and combined modes (wheel life per rail step)
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::wear::{Lubrication, Smoothing, StepDepth, StepStrategy, WearLaw};

/// Which rail evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TrackedRail {
    /// The outer rail of the section's main curve.
    #[default]
    High,
    Low,
    Left,
    Right,
}

impl TrackedRail {
    /// The name as the case file writes it.
    pub fn name(self) -> &'static str {
        match self {
            TrackedRail::High => "high",
            TrackedRail::Low => "low",
            TrackedRail::Left => "left",
            TrackedRail::Right => "right",
        }
    }
}

/// The dynamics' creep force model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CaseCreep {
    #[default]
    Polach,
    She,
    Linear,
}

/// The local patch solution of the wear computation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CaseLocalModel {
    #[default]
    Fastsim,
    Fastrip,
}

/// Largest accepted `payload_kg` (kg).
const MAX_PAYLOAD_KG: f64 = 1e6;

/// Accepted `wear.sample_step_m`, m: from 1 cm (about a contact patch's length; finer steps
/// repeat the same contact) to 5 m (the planner's own bound). Plausibility bounds: a step of
/// 1e-300 m would ask for 10³⁰⁰ samples.
const SAMPLE_STEP_RANGE_M: (f64, f64) = (0.01, 5.0);
/// Largest `run.wheel_km`, km: ten times a long wheelset life (≈ 10⁶ km). A bound on the
/// number of wear steps, not a model.
const MAX_WHEEL_KM: f64 = 1e7;
/// Largest `run.rail_mgt`, MGT: a rail's life is of the order of 10³ MGT; 10⁵ bounds the
/// number of wear steps, not a model.
const MAX_RAIL_MGT: f64 = 1e5;

/// One friction state of the load collective.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionCase {
    pub high_rail: f64,
    pub low_rail: f64,
    pub weight: f64,
}

/// One wheel-profile class with its weight p_j.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelClassSpec {
    pub profile: String,
    pub weight: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IrregularityChoice {
    /// A model name as `railwear track irregularity --model` takes it.
    pub model: String,
    #[serde(default = "one")]
    pub seed: u64,
}

fn one() -> u64 {
    1
}

fn default_sample_step() -> f64 {
    0.5
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WearSpec {
    pub law: WearLaw,
    #[serde(default)]
    pub local_model: CaseLocalModel,
    #[serde(default)]
    pub window_m: Option<[f64; 2]>,
    #[serde(default = "default_sample_step")]
    pub sample_step_m: f64,
    #[serde(default)]
    pub smoothing: Option<Smoothing>,
    #[serde(default)]
    pub step: Option<StepStrategy>,
    /// What the adaptive step's depth limit bounds (`raw` or `smoothed`; default raw).
    #[serde(default)]
    pub step_depth: StepDepth,
    /// Lubrication of the high and the low rail for the wear law (issue 16; default both
    /// dry): the Archard map's k is divided by its factor on every patch of that rail
    /// ([`crate::wear::WearLaw::on_rail`]).
    #[serde(default)]
    pub rail_lubrication: Option<RailLubrication>,
}

/// The wear law's lubrication of each rail of a case (seed 001 §4.5: natural ÷ 5.5,
/// deliberate ÷ 11; `natural_enblom` ÷ 7 and `deliberate_enblom` ÷ 21 as §5.2 proposes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailLubrication {
    pub high_rail: Lubrication,
    pub low_rail: Lubrication,
}

/// What is evolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunMode {
    /// The wheel over `wheel_km` on the fixed initial rail.
    Wheel,
    /// The rail over `rail_mgt` under the wheel classes (or the vehicle's wheel).
    Rail,
    /// Both on their own time scales (seed 000 Fig. 8).
    Combined,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub mode: RunMode,
    #[serde(default)]
    pub rail_mgt: Option<f64>,
    #[serde(default)]
    pub wheel_km: Option<f64>,
}

/// A case file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    pub vehicle: String,
    pub section: String,
    pub speed_kmh: f64,
    #[serde(default)]
    pub rail: Option<String>,
    #[serde(default)]
    pub wheel: Option<String>,
    #[serde(default)]
    pub gauge_mm: Option<f64>,
    #[serde(default)]
    pub tracked_rail: TrackedRail,
    #[serde(default)]
    pub creep: CaseCreep,
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Mean payload carried (kg; default 0, the vehicle file's own mass): the dynamics run
    /// the loaded vehicle ([`crate::vehicle::VehicleModel::with_payload`]) and the tonnage
    /// counts its gross mass, as the field's mega gross tonnes do.
    #[serde(default)]
    pub payload_kg: Option<f64>,
    #[serde(rename = "friction")]
    pub friction: Vec<FrictionCase>,
    #[serde(rename = "wheel_class", default)]
    pub wheel_classes: Vec<WheelClassSpec>,
    #[serde(default)]
    pub irregularities: Option<IrregularityChoice>,
    pub wear: WearSpec,
    pub run: RunSpec,
}

/// A case file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error("{file}: cannot read the file: {message}")]
    Io { file: PathBuf, message: String },
    #[error("{file}: {message}")]
    Syntax { file: PathBuf, message: String },
    #[error("{file}: {key} = {value} is invalid: {requirement}")]
    Invalid {
        file: PathBuf,
        key: String,
        value: String,
        requirement: String,
    },
    #[error("{file}: {key}: {message}")]
    Reference {
        file: PathBuf,
        key: String,
        message: String,
    },
}

impl CaseSpec {
    pub fn load(path: &Path) -> Result<Self, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let spec: CaseSpec = toml::from_str(&text).map_err(|e| CaseError::Syntax {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        spec.validate(path)?;
        Ok(spec)
    }

    fn validate(&self, file: &Path) -> Result<(), CaseError> {
        let invalid = |key: &str, value: f64, requirement: &str| CaseError::Invalid {
            file: file.to_path_buf(),
            key: key.into(),
            value: value.to_string(),
            requirement: requirement.into(),
        };
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(key, v, "must be positive"))
            }
        };
        positive("speed_kmh", self.speed_kmh)?;
        if let Some(p) = self.payload_kg {
            // 1000 t: far above any rail vehicle's payload; a bound, not a model.
            if !(p.is_finite() && (0.0..=MAX_PAYLOAD_KG).contains(&p)) {
                return Err(invalid("payload_kg", p, "must be between 0 and 1e6 kg"));
            }
        }
        if self.friction.is_empty() {
            return Err(invalid(
                "friction",
                0.0,
                "give at least one [[friction]] state",
            ));
        }
        for (i, f) in self.friction.iter().enumerate() {
            positive(&format!("friction[{i}].high_rail"), f.high_rail)?;
            positive(&format!("friction[{i}].low_rail"), f.low_rail)?;
            positive(&format!("friction[{i}].weight"), f.weight)?;
        }
        for (i, c) in self.wheel_classes.iter().enumerate() {
            positive(&format!("wheel_class[{i}].weight"), c.weight)?;
        }
        let step = self.wear.sample_step_m;
        if !(SAMPLE_STEP_RANGE_M.0..=SAMPLE_STEP_RANGE_M.1).contains(&step) {
            return Err(invalid(
                "wear.sample_step_m",
                step,
                "must lie between 0.01 and 5 m",
            ));
        }
        if let Some([a, b]) = self.wear.window_m {
            if !(a.is_finite() && b > a) {
                return Err(invalid(
                    "wear.window_m",
                    b - a,
                    "must be [from, to] with to > from",
                ));
            }
        }
        self.wear.law.validate().map_err(|e| CaseError::Reference {
            file: file.to_path_buf(),
            key: "wear.law".into(),
            message: e.to_string(),
        })?;
        if let Some(step) = &self.wear.step {
            step.validate().map_err(|e| CaseError::Reference {
                file: file.to_path_buf(),
                key: "wear.step".into(),
                message: e.to_string(),
            })?;
        }
        let needs = |key: &str, v: Option<f64>, max: f64| match v {
            Some(x) if x > max => Err(invalid(key, x, &format!("must be at most {max:e}"))),
            Some(x) => positive(key, x),
            None => Err(invalid(key, f64::NAN, "is needed by this run mode")),
        };
        match self.run.mode {
            RunMode::Wheel => needs("run.wheel_km", self.run.wheel_km, MAX_WHEEL_KM)?,
            RunMode::Rail => needs("run.rail_mgt", self.run.rail_mgt, MAX_RAIL_MGT)?,
            RunMode::Combined => {
                needs("run.wheel_km", self.run.wheel_km, MAX_WHEEL_KM)?;
                needs("run.rail_mgt", self.run.rail_mgt, MAX_RAIL_MGT)?;
            }
        }
        Ok(())
    }
}
