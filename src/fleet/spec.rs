//! Fleet files as written (TOML, `deny_unknown_fields`, units in the keys). Paths are
//! relative to the fleet file's folder.
//!
//! ```toml
//! [fleet]
//! name = "Sirio trams (modelled)"
//! operational_case = "d"           # optional: seed 003 §7 case, checked against the file
//!
//! [[vehicle_type]]
//! id = "sirio"
//! model = "vehicles/sirio.toml"    # the dynamics model (issue 6); must exist
//! axles = 6                        # wheelsets / axle positions (independent wheels count)
//! wheel_diameter_mm = 660.0        # new wheel
//! tare_t = 38.0
//! bidirectional = true             # cabs at both ends: reverses without turning
//! [vehicle_type.payload]
//! capacity_persons = 200
//! mass_per_person_kg = 75.0
//! load_factor = { distribution = "beta", alpha = 2.0, beta = 3.0 }
//!
//! [[wheel_class]]                  # wheel-profile classes (seed 003 §7, p_j)
//! id = "new"
//! profile = "wheels/s1002.csv"
//!
//! [[vehicle_series]]               # S01 … S17; or [[vehicle]] one by one
//! prefix = "S"
//! first = 1
//! count = 17
//! digits = 2
//! vehicle_type = "sirio"
//! wheel_class = "new"
//!
//! [[other_traffic]]                # traffic not simulated wheel by wheel
//! id = "works"
//! vehicle_type = "sirio"
//! nodes = ["A", "B"]
//! runs_per_day = 2.0               # each way if `both_directions`
//! both_directions = true
//! wheel_classes = { new = 0.5, worn = 0.5 }
//! variation = { kind = "fixed" }   # or "schedule" (periods) or "dirichlet" (concentration)
//!
//! [reprofiling]
//! limits = "en15313"               # by wheel diameter, seed 002 Fig. 7
//! sd_min_mm = 26.0                 # optional tighter operator limits
//! turning_base_loss_mm = 2.0       # diameter lost at every turning
//! turning_loss_per_sd_mm = 3.0     # diameter lost per mm of flange thickness restored
//! scrap_diameter_mm = 590.0
//!
//! [operation]                      # the semi-Markov operation model (`railwear::operation`)
//! ```

use std::collections::BTreeMap;

use serde::Deserialize;

use super::operation_spec::OperationSpec;
use super::payload::LoadFactorSpec;

/// A whole fleet file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FleetSpec {
    pub fleet: FleetHeader,
    #[serde(rename = "vehicle_type", default)]
    pub vehicle_types: Vec<VehicleTypeSpec>,
    #[serde(rename = "wheel_class", default)]
    pub wheel_classes: Vec<WheelClassSpec>,
    #[serde(rename = "vehicle", default)]
    pub vehicles: Vec<VehicleSpec>,
    #[serde(rename = "vehicle_series", default)]
    pub vehicle_series: Vec<VehicleSeriesSpec>,
    #[serde(rename = "other_traffic", default)]
    pub other_traffic: Vec<OtherTrafficSpec>,
    pub reprofiling: ReprofilingSpec,
    #[serde(default)]
    pub operation: Option<OperationSpec>,
}

/// `[fleet]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FleetHeader {
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    /// Seed 003 §7 case the file means to express ("a" … "d"); checked if given.
    #[serde(default)]
    pub operational_case: Option<String>,
}

/// `[[vehicle_type]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleTypeSpec {
    pub id: String,
    #[serde(default)]
    pub name: Option<String>,
    /// Vehicle model file (issue 6), relative to the fleet file.
    pub model: String,
    pub axles: u32,
    /// New wheel diameter, mm.
    pub wheel_diameter_mm: f64,
    pub tare_t: f64,
    #[serde(default = "default_bidirectional")]
    pub bidirectional: bool,
    /// Last-cut diameter for this type, mm; default `[reprofiling].scrap_diameter_mm`.
    #[serde(default)]
    pub scrap_diameter_mm: Option<f64>,
    pub payload: PayloadSpec,
}

fn default_bidirectional() -> bool {
    true
}

/// `[vehicle_type.payload]`: rated payload, either persons × mass or tonnes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    #[serde(default)]
    pub capacity_persons: Option<f64>,
    #[serde(default)]
    pub mass_per_person_kg: Option<f64>,
    #[serde(default)]
    pub max_payload_t: Option<f64>,
    pub load_factor: LoadFactorSpec,
}

/// `[[wheel_class]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelClassSpec {
    pub id: String,
    pub profile: String,
    #[serde(default)]
    pub description: Option<String>,
    /// Wheel diameter of the class, mm (default: the new diameter of the vehicle type).
    #[serde(default)]
    pub wheel_diameter_mm: Option<f64>,
}

/// Vehicle side: `a` is on the left when end 1 leads.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize, serde::Serialize,
)]
#[serde(rename_all = "snake_case")]
pub enum VehicleSide {
    A,
    B,
}

impl VehicleSide {
    pub fn name(self) -> &'static str {
        match self {
            VehicleSide::A => "a",
            VehicleSide::B => "b",
        }
    }
}

/// One wheel's initial state in a `[[vehicle]]` (`wheels = [...]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSpec {
    /// Axle position from end 1, 1-based.
    pub axle: u32,
    pub side: VehicleSide,
    #[serde(default)]
    pub class: Option<String>,
    #[serde(default)]
    pub profile: Option<String>,
    /// The wheel's measured profile today (its design profile is `class` or `profile`, or
    /// the vehicle's `wheel_class`).
    #[serde(default)]
    pub measured: Option<String>,
    #[serde(default)]
    pub diameter_mm: Option<f64>,
}

/// `[[vehicle]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    pub id: String,
    pub vehicle_type: String,
    /// Odometer at the start of the horizon, km.
    #[serde(default)]
    pub km: f64,
    /// Class of every wheel not listed in `wheels`.
    #[serde(default)]
    pub wheel_class: Option<String>,
    /// Current diameter of every wheel not listed in `wheels`, mm (default: the class's or
    /// the type's new diameter).
    #[serde(default)]
    pub wheel_diameter_mm: Option<f64>,
    #[serde(default)]
    pub wheels: Vec<WheelSpec>,
}

/// `[[vehicle_series]]`: `count` vehicles `prefix` + number, alike.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSeriesSpec {
    pub prefix: String,
    #[serde(default = "default_first")]
    pub first: u32,
    pub count: u32,
    /// Zero-padded width of the number.
    #[serde(default)]
    pub digits: usize,
    pub vehicle_type: String,
    pub wheel_class: String,
    /// Odometer of the first vehicle, km; later ones add `km_step`.
    #[serde(default)]
    pub km: f64,
    #[serde(default)]
    pub km_step: f64,
    /// Wheels that differ from `wheel_class`, the same for every vehicle of the series.
    #[serde(default)]
    pub wheels: Vec<WheelSpec>,
}

fn default_first() -> u32 {
    1
}

/// How the class probabilities of other traffic vary (seed 003 §7 cases c, d).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ClassVariationSpec {
    /// Stationary p_j (cases a, b).
    Fixed,
    /// Piecewise constant in time: each period's p_j from its `from_day` on.
    Schedule { periods: Vec<ClassPeriodSpec> },
    /// Each day's p drawn from a Dirichlet distribution with mean p_j and concentration α₀
    /// (variance of p_j = p_j(1 − p_j)/(α₀ + 1)).
    Dirichlet { concentration: f64 },
}

/// One period of a class schedule.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassPeriodSpec {
    pub from_day: f64,
    pub wheel_classes: BTreeMap<String, f64>,
}

fn default_variation() -> ClassVariationSpec {
    ClassVariationSpec::Fixed
}

/// `[[other_traffic]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OtherTrafficSpec {
    pub id: String,
    pub vehicle_type: String,
    pub nodes: Vec<String>,
    pub runs_per_day: f64,
    #[serde(default)]
    pub both_directions: bool,
    pub wheel_classes: BTreeMap<String, f64>,
    #[serde(default = "default_variation")]
    pub variation: ClassVariationSpec,
}

/// Which limit set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitSet {
    /// EN 15313 as tabulated in seed 002 Fig. 7.
    En15313,
    /// Only the operator's own limits of the file (`sd_min_mm`, …; a limit not given does
    /// not apply): light rail and trams follow their operators' rules rather than EN 15313.
    Operator,
}

/// `[reprofiling]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReprofilingSpec {
    pub limits: LimitSet,
    #[serde(default)]
    pub sd_min_mm: Option<f64>,
    #[serde(default)]
    pub sd_max_mm: Option<f64>,
    #[serde(default)]
    pub sh_min_mm: Option<f64>,
    #[serde(default)]
    pub sh_max_mm: Option<f64>,
    #[serde(default)]
    pub qr_min_mm: Option<f64>,
    /// Preventive turning every this many km, whatever the measures.
    #[serde(default)]
    pub interval_km: Option<f64>,
    pub turning_base_loss_mm: f64,
    pub turning_loss_per_sd_mm: f64,
    pub scrap_diameter_mm: f64,
}
