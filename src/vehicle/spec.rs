//! The vehicle file format (TOML, units in the keys, `deny_unknown_fields`), as written in
//! `fleets/vehicles/*.toml`. [`super::model`] validates it into SI.
//!
//! ```toml
//! name = "Manchester benchmark vehicle 1"
//! description = "…"                       # optional
//!
//! [wheels]                                 # defaults for every wheelset (all optional)
//! profile = "../wheels/s1002.csv"          # a file, relative to this file, "s1002" or "a32"
//! radius_mm = 460.0                        # nominal rolling radius at the tread datum
//! flange_back_mm = 1360.0                  # back-to-back spacing
//!
//! [[body]]
//! name = "carbody"
//! kind = "carbody"                         # carbody | bogie | bolster | wheelset
//! x_m = 0.0                                # position of the centre of gravity, forward > 0
//! cog_height_m = 1.8                       # above the top of the rails
//! mass_kg = 32000.0
//! ixx_kgm2 = 56800.0                       # roll, pitch, yaw inertias about the CoG
//! iyy_kgm2 = 1970000.0
//! izz_kgm2 = 1970000.0
//!
//! [[body]]
//! name = "ws1"
//! kind = "wheelset"
//! axle = "solid"                           # or "independent" (independently rotating wheels)
//! x_m = 10.78
//! mass_kg = 1813.0                         # wheelset (or wheel pair with its axle bridge)
//! ixx_kgm2 = 1120.0
//! iyy_kgm2 = 112.0                         # spin inertia: of the axle, or of EACH wheel
//! izz_kgm2 = 1120.0
//! # optional: radius_mm, flange_back_mm, profile, profile_left, profile_right,
//! #           traction_torque_knm (> 0 traction, < 0 braking; split equally between
//! #           independent wheels); cog_height_m defaults to the wheel radius
//!
//! [[suspension]]
//! name = "primary ws1"
//! between = ["bogie_front", "ws1"]         # [upper, lower]: the upper body rests on the lower
//! x_m = 10.78                              # where the element acts (vehicle frame)
//! y_m = 1.0                                # lateral, > 0 left
//! z_m = 0.46                               # height above the rails
//! pair = true                              # also at −y_m (each copy takes every value below)
//! stiffness_kn_per_m = { x = 31391.0, y = 3884.0, z = 1220.0 }
//! damping_kns_per_m = { x = 15.0, y = 2.0, z = 4.0 }
//! # optional: yaw_stiffness_knm_per_rad, yaw_damping_knms_per_rad,
//! #           roll_stiffness_knm_per_rad, roll_damping_knms_per_rad,
//! #           bump_stop = { clearance_mm = 25.0, deflection_mm = [30.0, …], force_kn = [0.6, …] },
//! #           load_share = 1.0 (its share of the upper body's weight among the upper body's
//! #           vertical supports, elements with stiffness z > 0)
//! ```

use serde::Deserialize;

/// What a rigid body is. Wheelsets are the bodies that touch the rails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyKind {
    Carbody,
    Bogie,
    Bolster,
    Wheelset,
}

impl BodyKind {
    pub fn name(self) -> &'static str {
        match self {
            BodyKind::Carbody => "carbody",
            BodyKind::Bogie => "bogie",
            BodyKind::Bolster => "bolster",
            BodyKind::Wheelset => "wheelset",
        }
    }
}

/// How the two wheels of a wheelset turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AxleKind {
    /// Both wheels on one rigid axle: one spin.
    #[default]
    Solid,
    /// Independently rotating wheels on an axle bridge: one spin per wheel.
    Independent,
}

/// A whole vehicle file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub wheels: WheelSpec,
    #[serde(rename = "body", default)]
    pub bodies: Vec<BodySpec>,
    #[serde(rename = "suspension", default)]
    pub suspensions: Vec<SuspensionSpec>,
}

/// Wheel data: the `[wheels]` defaults, or a wheelset's own keys.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSpec {
    /// Both wheels' profile: a file relative to the vehicle file, or `s1002` or `a32` (built in).
    #[serde(default)]
    pub profile: Option<String>,
    #[serde(default)]
    pub profile_left: Option<String>,
    #[serde(default)]
    pub profile_right: Option<String>,
    #[serde(default)]
    pub radius_mm: Option<f64>,
    #[serde(default)]
    pub flange_back_mm: Option<f64>,
}

/// One `[[body]]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub name: String,
    pub kind: BodyKind,
    pub x_m: f64,
    #[serde(default)]
    pub cog_height_m: Option<f64>,
    #[serde(default)]
    pub mass_kg: Option<f64>,
    #[serde(default)]
    pub ixx_kgm2: Option<f64>,
    #[serde(default)]
    pub iyy_kgm2: Option<f64>,
    #[serde(default)]
    pub izz_kgm2: Option<f64>,
    /// Wheelsets only.
    #[serde(default)]
    pub axle: Option<AxleKind>,
    #[serde(default)]
    pub traction_torque_knm: Option<f64>,
    #[serde(default)]
    pub profile: Option<String>,
    #[serde(default)]
    pub profile_left: Option<String>,
    #[serde(default)]
    pub profile_right: Option<String>,
    #[serde(default)]
    pub radius_mm: Option<f64>,
    #[serde(default)]
    pub flange_back_mm: Option<f64>,
}

impl BodySpec {
    /// The body's own wheel keys (they override the `[wheels]` defaults).
    pub fn wheel_keys(&self) -> WheelSpec {
        WheelSpec {
            profile: self.profile.clone(),
            profile_left: self.profile_left.clone(),
            profile_right: self.profile_right.clone(),
            radius_mm: self.radius_mm,
            flange_back_mm: self.flange_back_mm,
        }
    }
}

/// Values along the element's x, y, z axes (those of the lower body).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxesSpec {
    #[serde(default)]
    pub x: f64,
    #[serde(default)]
    pub y: f64,
    #[serde(default)]
    pub z: f64,
}

/// A lateral bump stop: free play, then a force table (total deflection, force).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumpStopSpec {
    pub clearance_mm: f64,
    pub deflection_mm: Vec<f64>,
    pub force_kn: Vec<f64>,
}

/// One `[[suspension]]` element.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    pub name: String,
    pub between: [String; 2],
    pub x_m: f64,
    #[serde(default)]
    pub y_m: f64,
    pub z_m: f64,
    #[serde(default)]
    pub pair: bool,
    #[serde(default)]
    pub stiffness_kn_per_m: AxesSpec,
    #[serde(default)]
    pub damping_kns_per_m: AxesSpec,
    #[serde(default)]
    pub yaw_stiffness_knm_per_rad: f64,
    #[serde(default)]
    pub yaw_damping_knms_per_rad: f64,
    #[serde(default)]
    pub roll_stiffness_knm_per_rad: f64,
    #[serde(default)]
    pub roll_damping_knms_per_rad: f64,
    #[serde(default)]
    pub bump_stop: Option<BumpStopSpec>,
    #[serde(default)]
    pub load_share: Option<f64>,
}
