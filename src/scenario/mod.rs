//! Scenarios: a small TOML file naming a network file, a fleet file and the run settings,
//! loaded into one validated whole (network, fleet, resolved operation model, other traffic
//! routes, the seed 003 §7 operational case). The planner (issue 8) extends the file with its
//! own tables; keys here keep their meaning.
//!
//! ```toml
//! [scenario]
//! name = "Florence T1, Sirio fleet"
//! network = "florence_t1.toml"     # relative to this file
//! fleet = "../fleets/sirio.toml"
//!
//! [run]
//! seed = 2016
//! horizon_days = 365
//! samples = 1                      # Monte Carlo samples (the planner's)
//!
//! [virtual_track]                  # optional
//! classes = 8
//! radius_edges_m = [250.0, 500.0]  # optional explicit bins
//! cant_edges_mm = [0.0, 40.0, 80.0]
//! ```
//!
//! Operational cases (seed 003 §7), derived from the files and checked against
//! `[fleet] operational_case` if the fleet declares one:
//!
//! * (a) wheel profile manifold and class probabilities both stable — no vehicle simulated
//!   wheel by wheel, other traffic with fixed p_j;
//! * (b) manifold changes, probabilities stationary — simulated vehicles (their wheels wear),
//!   deterministic operation (every row of P certain, deterministic sojourns) and fixed p_j;
//! * (c) probabilities change, manifold stationary — no simulated vehicles, other traffic
//!   whose p_j vary (schedule or Dirichlet);
//! * (d) both change — simulated vehicles with stochastic operation or varying p_j.

pub mod planner_settings;

use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::fleet::{ClassVariation, Fleet, FleetFileError};
use crate::network::virtual_track::MAX_CLASSES;
use crate::network::{Network, NetworkFileError, RouteError, Traversal, VirtualTrackOptions};
use crate::operation::{
    sample_fleet, OperationError, OperationModel, PassageAccount, SampleSettings, VehicleHistory,
};

/// Longest horizon, days: 1000 years, the planner's 12 000 report months
/// (`planner::aggregate::MAX_MONTHS` of 365.25/12 days). A rail or wheel forecast beyond a
/// century is already an extrapolation; the bound keeps a typo from planning forever.
pub const MAX_HORIZON_DAYS: u64 = 365_250;

/// Most Monte Carlo samples: the bundled forecast runs 15 in minutes; 10⁵ samples are weeks
/// of computing on a workstation and their records gigabytes. A plausibility bound.
pub const MAX_SAMPLES: u32 = 100_000;

/// A scenario file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    pub scenario: ScenarioHeader,
    pub run: RunSpec,
    #[serde(default)]
    pub virtual_track: Option<VirtualTrackSpec>,
    /// The planner's settings (documented in [`crate::scenario::planner_settings`]).
    #[serde(default)]
    pub planner: Option<crate::scenario::planner_settings::PlannerSpec>,
}

/// `[scenario]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioHeader {
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    pub network: String,
    pub fleet: String,
}

/// `[run]`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub seed: u64,
    pub horizon_days: u64,
    #[serde(default = "default_samples")]
    pub samples: u32,
}

fn default_samples() -> u32 {
    1
}

/// `[virtual_track]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VirtualTrackSpec {
    #[serde(default)]
    pub classes: Option<usize>,
    #[serde(default)]
    pub radius_edges_m: Option<Vec<f64>>,
    #[serde(default)]
    pub cant_edges_mm: Option<Vec<f64>>,
}

/// Seed 003 §7 operational case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperationalCase {
    A,
    B,
    C,
    D,
}

impl OperationalCase {
    pub fn letter(self) -> &'static str {
        match self {
            OperationalCase::A => "a",
            OperationalCase::B => "b",
            OperationalCase::C => "c",
            OperationalCase::D => "d",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            OperationalCase::A => "wheel profile manifold and class probabilities stable",
            OperationalCase::B => "wheel profile manifold changes, class probabilities stationary",
            OperationalCase::C => "class probabilities change, wheel profile manifold stationary",
            OperationalCase::D => {
                "both the wheel profile manifold and the class probabilities change"
            }
        }
    }
}

/// A scenario that cannot be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{path}: cannot read the file: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Syntax { path: PathBuf, message: String },
    #[error("{path}: {key} = {value}: {reason}")]
    Value {
        path: PathBuf,
        key: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error(transparent)]
    Planner(#[from] crate::scenario::planner_settings::PlannerSettingsError),
    #[error(transparent)]
    Network(#[from] NetworkFileError),
    #[error(transparent)]
    Fleet(#[from] FleetFileError),
    #[error("{path}: {source}")]
    Operation {
        path: PathBuf,
        source: Box<OperationError>,
    },
    #[error("{path}: {source}")]
    OtherTrafficRoute {
        path: PathBuf,
        source: Box<RouteError>,
    },
    #[error(
        "{path}: fleet.operational_case = \"{declared}\", but the files express case \
        ({derived}): {description}"
    )]
    CaseMismatch {
        path: PathBuf,
        declared: String,
        derived: &'static str,
        description: &'static str,
    },
}

/// A loaded, validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub name: String,
    pub description: Option<String>,
    pub source: PathBuf,
    pub network: Network,
    pub fleet: Fleet,
    /// The resolved operation model (absent for a fleet of other traffic only).
    pub operation: Option<OperationModel>,
    /// Traversals of each other-traffic entry (forward as written).
    pub other_traffic_routes: Vec<Vec<Traversal>>,
    pub run: RunSpec,
    pub virtual_track: VirtualTrackOptions,
    pub case: OperationalCase,
    pub planner: crate::scenario::planner_settings::PlannerSettings,
}

/// One Monte Carlo sample of operation: the histories and what they put on the rails.
#[derive(Debug, Clone)]
pub struct OperationSample {
    pub settings: SampleSettings,
    pub histories: Vec<VehicleHistory>,
    pub account: PassageAccount,
}

impl Scenario {
    /// Reads a scenario file and everything it names.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let spec: ScenarioSpec = toml::from_str(&text).map_err(|e| ScenarioError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_spec(&spec, base, path)
    }

    /// Builds a scenario from its parsed file; `base` resolves the file names.
    pub fn from_spec(
        spec: &ScenarioSpec,
        base: &Path,
        label: &Path,
    ) -> Result<Self, ScenarioError> {
        if spec.run.horizon_days == 0 || spec.run.horizon_days > MAX_HORIZON_DAYS {
            return Err(ScenarioError::Value {
                path: label.to_path_buf(),
                key: "run.horizon_days",
                value: spec.run.horizon_days.to_string(),
                reason: "the horizon must be from one day to 365 250 days (1000 years)",
            });
        }
        if spec.run.samples > MAX_SAMPLES {
            return Err(ScenarioError::Value {
                path: label.to_path_buf(),
                key: "run.samples",
                value: spec.run.samples.to_string(),
                reason: "at most 100 000 Monte Carlo samples",
            });
        }
        if let Some(n) = spec.virtual_track.as_ref().and_then(|v| v.classes) {
            if !(1..=MAX_CLASSES).contains(&n) {
                return Err(ScenarioError::Value {
                    path: label.to_path_buf(),
                    key: "virtual_track.classes",
                    value: n.to_string(),
                    reason: "give 1 to 1000 curve classes",
                });
            }
        }
        let planner = crate::scenario::planner_settings::PlannerSettings::from_spec(
            &spec.planner.clone().unwrap_or_default(),
            spec.run.horizon_days as f64,
            label,
        )?;
        let network = Network::load(&base.join(&spec.scenario.network))?;
        let fleet = Fleet::load(&base.join(&spec.scenario.fleet))?;
        let fleet_path = fleet.source.clone();
        let operation = fleet
            .operation
            .as_ref()
            .filter(|_| !fleet.vehicles.is_empty())
            .map(|op| OperationModel::resolve(op, &network, fleet.vehicles.len()))
            .transpose()
            .map_err(|source| ScenarioError::Operation {
                path: fleet_path.clone(),
                source: Box::new(source),
            })?;
        let other_traffic_routes = fleet
            .other_traffic
            .iter()
            .enumerate()
            .map(|(i, o)| network.route(&o.nodes, &format!("other_traffic[{i}].nodes")))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|source| ScenarioError::OtherTrafficRoute {
                path: fleet_path.clone(),
                source: Box::new(source),
            })?;
        let case = derive_case(&fleet, operation.as_ref());
        if let Some(declared) = &fleet.declared_case {
            if !declared.eq_ignore_ascii_case(case.letter()) {
                return Err(ScenarioError::CaseMismatch {
                    path: fleet_path,
                    declared: declared.clone(),
                    derived: case.letter(),
                    description: case.description(),
                });
            }
        }
        let mut virtual_track = VirtualTrackOptions::default();
        if let Some(v) = &spec.virtual_track {
            if let Some(n) = v.classes {
                virtual_track.classes = n;
            }
            virtual_track.radius_edges_m = v.radius_edges_m.clone();
            if let Some(c) = &v.cant_edges_mm {
                virtual_track.cant_edges_mm = c.clone();
            }
        }
        Ok(Scenario {
            name: spec.scenario.name.clone(),
            description: spec.scenario.description.clone(),
            source: label.to_path_buf(),
            network,
            fleet,
            operation,
            other_traffic_routes,
            run: spec.run,
            virtual_track,
            case,
            planner,
        })
    }

    /// Samples the operation of the whole fleet (histories and passage accounting) for one
    /// Monte Carlo sample. Other traffic is added as expected counts per day.
    pub fn sample_operation(
        &self,
        settings: SampleSettings,
    ) -> Result<OperationSample, OperationError> {
        let histories = match &self.operation {
            Some(model) => sample_fleet(&self.fleet, model, settings)?,
            None => Vec::new(),
        };
        let mut account = PassageAccount::new(&self.network, &self.fleet);
        for h in &histories {
            account.add_history(&self.network, &self.fleet, h);
        }
        for (i, route) in self.other_traffic_routes.iter().enumerate() {
            let mut rng = other_traffic_rng(settings.seed, settings.sample, i as u32);
            account.add_other_traffic(
                &self.network,
                &self.fleet,
                i,
                route,
                settings.horizon_days,
                &mut rng,
            );
        }
        Ok(OperationSample {
            settings,
            histories,
            account,
        })
    }

    /// Expected vehicle passes per day per section and direction, for the virtual track: the
    /// fleet's from the stationary regime of its routing chain and service pattern
    /// ([`OperationModel::expected_passes_per_day`]) plus other traffic's runs per day.
    pub fn expected_passes(&self) -> Result<Vec<[f64; 2]>, OperationError> {
        let mut passes = match &self.operation {
            Some(model) => model.expected_passes_per_day(&self.network)?,
            None => vec![[0.0; 2]; self.network.sections().len()],
        };
        for (o, route) in self
            .fleet
            .other_traffic
            .iter()
            .zip(&self.other_traffic_routes)
        {
            for t in route {
                let d = usize::from(t.direction == crate::network::Direction::Reverse);
                passes[t.section][d] += o.runs_per_day;
                if o.both_directions {
                    passes[t.section][1 - d] += o.runs_per_day;
                }
            }
        }
        Ok(passes)
    }
}

/// Stream of the daily class draws of other traffic entry `traffic`.
pub fn other_traffic_rng(seed: u64, sample: u32, traffic: u32) -> ChaCha8Rng {
    /// "othr-trf" in ASCII: the purpose tag.
    const PURPOSE: u64 = 0x6f74_6872_2d74_7266;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PURPOSE);
    rng.set_stream((u64::from(sample) << 32) | u64::from(traffic));
    rng
}

fn derive_case(fleet: &Fleet, operation: Option<&OperationModel>) -> OperationalCase {
    let manifold_changes = !fleet.vehicles.is_empty();
    let classes_vary = fleet
        .other_traffic
        .iter()
        .any(|o| o.variation != ClassVariation::Fixed);
    let operation_random = operation.is_some_and(OperationModel::is_stochastic);
    match (manifold_changes, classes_vary || operation_random) {
        (false, false) => OperationalCase::A,
        (true, false) => OperationalCase::B,
        (false, true) => OperationalCase::C,
        (true, true) => OperationalCase::D,
    }
}
