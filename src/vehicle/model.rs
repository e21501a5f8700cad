//! The validated vehicle model in SI units: bodies, wheelsets (solid axle or independently
//! rotating wheels, with their wheel profiles), suspension connections with their static
//! preloads, and the axle loads that follow. Built from a vehicle file ([`super::spec`]);
//! every problem is a [`VehicleError`] naming the file, the key and the value.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::error::VehicleError;
use super::spec::{
    AxleKind, BodyKind, BodySpec, BumpStopSpec, SuspensionSpec, VehicleSpec, WheelSpec,
};
use super::statics::{distribute, StaticsProblem, GRAVITY_MPS2};
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::standard::{standard_wheel, DEFAULT_SPACING_M, STANDARD_WHEELS};
use crate::profile::{Profile, ProfileKind, MM};

/// Name of the built-in S1002 wheel profile in `profile` keys.
pub const STANDARD_S1002: &str = STANDARD_WHEELS[0];
/// Name of the built-in A32 tram wheel profile in `profile` keys (seed 001 §3.2.1, with the
/// assumptions of [`crate::profile::standard::a32`]).
pub const STANDARD_A32: &str = STANDARD_WHEELS[1];

/// Principal moments of inertia about the centre of gravity (kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
}

/// A rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    pub kind: BodyKind,
    /// Longitudinal position of the centre of gravity in the vehicle frame (m, forward > 0).
    pub x_m: f64,
    /// Height of the centre of gravity above the top of the rails (m).
    pub cog_height_m: f64,
    pub mass_kg: f64,
    pub inertia: Inertia,
}

/// The wheel data of a wheelset body.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheelset {
    /// Index of its body in [`VehicleModel::bodies`].
    pub body: usize,
    pub axle: AxleKind,
    /// Rolling radius at the tread datum (m).
    pub nominal_radius_m: f64,
    /// Back-to-back spacing of the wheels (m).
    pub flange_back_m: f64,
    /// Left and right wheel profile (internal profile frame), and what they were read from.
    pub profiles: [Profile; 2],
    pub profile_names: [String; 2],
    /// Constant torque on the wheelset (N·m, > 0 traction); shared equally by independent
    /// wheels (seed 003 §2: a constant torque per wheelset stands for the traction
    /// resistances and the traction or braking torque).
    pub traction_torque_nm: f64,
}

/// A lateral bump stop: no force within ±clearance, then the force table.
#[derive(Debug, Clone, PartialEq)]
pub struct BumpStop {
    pub clearance_m: f64,
    /// (total deflection m, force N), increasing, starting at (clearance, 0).
    pub table: Vec<(f64, f64)>,
}

impl BumpStop {
    /// Restoring force magnitude at deflection |d| (N): 0 inside the clearance, linear
    /// interpolation in the table, linear extrapolation of the last segment beyond it.
    pub fn force(&self, deflection: f64) -> f64 {
        let d = deflection.abs();
        if d <= self.clearance_m {
            return 0.0;
        }
        let t = &self.table;
        let i = t.partition_point(|p| p.0 < d).clamp(1, t.len() - 1);
        let (a, b) = (t[i - 1], t[i]);
        (a.1 + (b.1 - a.1) * (d - a.0) / (b.0 - a.0)).max(0.0)
    }
}

/// A suspension element between an upper and a lower body.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub name: String,
    pub upper: usize,
    pub lower: usize,
    /// Where it acts in the vehicle frame: x forward, y left, z above the rails (m).
    pub location: [f64; 3],
    /// Stiffness along the lower body's x, y, z (N/m) and damping (N·s/m).
    pub stiffness: [f64; 3],
    pub damping: [f64; 3],
    /// Yaw and roll stiffness (N·m/rad) and damping (N·m·s/rad) between the two bodies.
    pub yaw_stiffness: f64,
    pub yaw_damping: f64,
    pub roll_stiffness: f64,
    pub roll_damping: f64,
    pub bump_stop: Option<BumpStop>,
    pub load_share: f64,
    /// Static vertical preload (N, compressive > 0), from [`super::statics`].
    pub preload_n: f64,
}

/// A validated vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModel {
    pub name: String,
    pub description: Option<String>,
    /// The file it was read from (or a label).
    pub source: PathBuf,
    pub bodies: Vec<Body>,
    pub wheelsets: Vec<Wheelset>,
    pub connections: Vec<Connection>,
    /// Static load carried by each body (N): its weight plus what rests on it.
    body_load_n: Vec<f64>,
}

impl VehicleModel {
    /// Reads and validates a vehicle file.
    pub fn load(path: &Path) -> Result<Self, VehicleError> {
        let text = std::fs::read_to_string(path).map_err(|e| VehicleError::Io {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parses vehicle TOML; `file` names it in messages and anchors relative profile paths.
    pub fn from_toml_str(text: &str, file: &Path) -> Result<Self, VehicleError> {
        let spec: VehicleSpec = toml::from_str(text).map_err(|e| VehicleError::Syntax {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_spec(&spec, file)
    }

    /// Validates a parsed vehicle file.
    pub fn from_spec(spec: &VehicleSpec, file: &Path) -> Result<Self, VehicleError> {
        let mut builder = Builder {
            file: file.to_path_buf(),
            base: file.parent().map(Path::to_path_buf).unwrap_or_default(),
            profiles: HashMap::new(),
        };
        builder.build(spec)
    }

    /// Total mass (kg).
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass_kg).sum()
    }

    /// Static axle load of each wheelset (N): its weight plus its preloads.
    pub fn axle_loads_n(&self) -> Vec<f64> {
        self.wheelsets
            .iter()
            .map(|w| self.body_load_n[w.body])
            .collect()
    }

    /// The wheelset whose body is `body`, if any.
    pub fn wheelset_of_body(&self, body: usize) -> Option<usize> {
        self.wheelsets.iter().position(|w| w.body == body)
    }

    /// The frontmost and rearmost longitudinal positions of the vehicle's bodies and elements
    /// (m, vehicle frame): (rear, front).
    pub fn extent_m(&self) -> (f64, f64) {
        let xs = self
            .bodies
            .iter()
            .map(|b| b.x_m)
            .chain(self.connections.iter().map(|c| c.location[0]));
        xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
    }

    /// The same vehicle with the wheels of wheelset `index` replaced (left, right); `None` if
    /// there is no such wheelset.
    pub fn with_wheelset_profiles(
        &self,
        index: usize,
        profiles: [Profile; 2],
        names: [String; 2],
    ) -> Option<Self> {
        let mut out = self.clone();
        let w = out.wheelsets.get_mut(index)?;
        w.profiles = profiles;
        w.profile_names = names;
        Some(out)
    }

    /// Whether the vehicle is its own mirror image in its x–z plane, wheel profiles aside:
    /// every suspension element off the centre line (y ≠ 0) has a twin at −y between the same
    /// bodies with the same properties (bodies have no lateral offset in this model). Then a
    /// right curve is the mirror image of the left curve with the wheels and rails swapped
    /// side for side (issue 15: the planner solves it as that left curve).
    pub fn is_mirror_symmetric(&self) -> bool {
        self.connections.iter().all(|c| {
            c.location[1] == 0.0
                || self.connections.iter().any(|d| {
                    d.location == [c.location[0], -c.location[1], c.location[2]]
                        && same_element(c, d)
                })
        })
    }

    /// The vehicle carrying `payload_kg` more: shared among its carbodies in proportion to
    /// their masses, each carbody's inertias scaled with its mass (the payload spread like the
    /// body's own mass — passengers standing and seated along the car; assumed), its centre
    /// of gravity kept; the static loads are distributed again down the suspension
    /// ([`super::statics`]). `None` for a vehicle without carbody mass or a negative payload.
    pub fn with_payload(&self, payload_kg: f64) -> Option<Self> {
        if !(payload_kg.is_finite() && payload_kg >= 0.0) {
            return None;
        }
        let carbody_kg: f64 = self
            .bodies
            .iter()
            .filter(|b| b.kind == BodyKind::Carbody)
            .map(|b| b.mass_kg)
            .sum();
        if carbody_kg <= 0.0 {
            return None;
        }
        let mut out = self.clone();
        let scale = 1.0 + payload_kg / carbody_kg;
        for body in out
            .bodies
            .iter_mut()
            .filter(|b| b.kind == BodyKind::Carbody)
        {
            body.mass_kg *= scale;
            body.inertia.roll *= scale;
            body.inertia.pitch *= scale;
            body.inertia.yaw *= scale;
        }
        let loads = distribute(&out.bodies, &out.connections).ok()?;
        for (c, p) in out.connections.iter_mut().zip(&loads.preload_n) {
            c.preload_n = *p;
        }
        out.body_load_n = loads.body_load_n;
        Some(out)
    }

    pub fn with_all_wheel_profiles(&self, profile: &Profile, name: &str) -> Self {
        let mut out = self.clone();
        for w in &mut out.wheelsets {
            w.profiles = [profile.clone(), profile.clone()];
            w.profile_names = [name.to_string(), name.to_string()];
        }
        out
    }
}

/// Validation state: the file (for messages), its folder, profiles read so far.
struct Builder {
    file: PathBuf,
    base: PathBuf,
    profiles: HashMap<String, Profile>,
}

impl Builder {
    fn invalid(
        &self,
        key: String,
        value: impl std::fmt::Display,
        requirement: &str,
    ) -> VehicleError {
        VehicleError::Invalid {
            file: self.file.clone(),
            key,
            value: value.to_string(),
            requirement: requirement.to_string(),
        }
    }

    fn missing(&self, key: String, what: &'static str) -> VehicleError {
        VehicleError::Missing {
            file: self.file.clone(),
            key,
            what,
        }
    }

    /// A required value in (min, max), finite.
    fn required(
        &self,
        key: String,
        value: Option<f64>,
        what: &'static str,
        range: (f64, f64),
    ) -> Result<f64, VehicleError> {
        let v = value.ok_or_else(|| self.missing(key.clone(), what))?;
        self.within(key, v, range)
    }

    fn within(&self, key: String, v: f64, (min, max): (f64, f64)) -> Result<f64, VehicleError> {
        if v.is_finite() && v > min && v < max {
            Ok(v)
        } else {
            Err(self.invalid(
                key,
                v,
                &format!("must lie between {min} and {max} (exclusive)"),
            ))
        }
    }

    fn non_negative(&self, key: String, v: f64) -> Result<f64, VehicleError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be zero or positive and finite"))
        }
    }

    fn finite(&self, key: String, v: f64) -> Result<f64, VehicleError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, v, "must be finite"))
        }
    }

    fn build(&mut self, spec: &VehicleSpec) -> Result<VehicleModel, VehicleError> {
        if spec.bodies.is_empty() {
            return Err(self.missing("body".into(), "a vehicle needs at least one [[body]]"));
        }
        let mut index: HashMap<&str, usize> = HashMap::new();
        for (i, b) in spec.bodies.iter().enumerate() {
            if index.insert(b.name.as_str(), i).is_some() {
                return Err(self.invalid(
                    format!("body[{i}].name"),
                    &b.name,
                    "body names must be unique",
                ));
            }
        }
        let mut bodies = Vec::with_capacity(spec.bodies.len());
        let mut wheelsets = Vec::new();
        for (i, b) in spec.bodies.iter().enumerate() {
            let wheel = if b.kind == BodyKind::Wheelset {
                Some(self.wheelset(i, b, &spec.wheels)?)
            } else {
                self.reject_wheel_keys(b)?;
                None
            };
            let radius = wheel.as_ref().map(|w| w.nominal_radius_m);
            bodies.push(self.body(b, radius)?);
            if let Some(w) = wheel {
                wheelsets.push(w);
            }
        }
        if wheelsets.is_empty() {
            return Err(self.missing(
                "body".into(),
                "a vehicle needs at least one body of kind \"wheelset\"",
            ));
        }
        let mut connections = Vec::new();
        for (i, s) in spec.suspensions.iter().enumerate() {
            self.connections(i, s, &index, &mut connections)?;
        }
        self.check_connected(&bodies, &connections)?;
        let loads =
            distribute(&bodies, &connections).map_err(|p| self.statics_error(p, &bodies))?;
        for (c, p) in connections.iter_mut().zip(&loads.preload_n) {
            c.preload_n = *p;
        }
        Ok(VehicleModel {
            name: spec.name.clone(),
            description: spec.description.clone(),
            source: self.file.clone(),
            bodies,
            wheelsets,
            connections,
            body_load_n: loads.body_load_n,
        })
    }

    fn statics_error(&self, problem: StaticsProblem, bodies: &[Body]) -> VehicleError {
        match problem {
            StaticsProblem::NoSupport(b) => VehicleError::NoSupport {
                file: self.file.clone(),
                body: bodies[b].name.clone(),
            },
            StaticsProblem::Cycle(list) => VehicleError::SupportCycle {
                file: self.file.clone(),
                bodies: list
                    .iter()
                    .map(|&b| bodies[b].name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            },
        }
    }

    fn body(&self, b: &BodySpec, wheel_radius: Option<f64>) -> Result<Body, VehicleError> {
        let key = |k: &str| format!("body[{}].{k}", b.name);
        let mass_kg = self.required(
            key("mass_kg"),
            b.mass_kg,
            "every body needs a mass",
            (0.0, 1e7),
        )?;
        // Inertias up to 1e9 kg·m² (a 60 m, 100 t body has ≈ 3e7).
        let range = (0.0, 1e9);
        let inertia = Inertia {
            roll: self.required(
                key("ixx_kgm2"),
                b.ixx_kgm2,
                "every body needs its roll inertia",
                range,
            )?,
            pitch: self.required(
                key("iyy_kgm2"),
                b.iyy_kgm2,
                "every body needs its pitch (spin) inertia",
                range,
            )?,
            yaw: self.required(
                key("izz_kgm2"),
                b.izz_kgm2,
                "every body needs its yaw inertia",
                range,
            )?,
        };
        let cog_height_m = match (b.cog_height_m, wheel_radius) {
            (Some(h), _) => self.within(key("cog_height_m"), h, (-1.0, 10.0))?,
            (None, Some(r)) => r,
            (None, None) => {
                return Err(self.missing(
                    key("cog_height_m"),
                    "the height of the centre of gravity above the rails",
                ))
            }
        };
        Ok(Body {
            name: b.name.clone(),
            kind: b.kind,
            x_m: self.finite(key("x_m"), b.x_m)?,
            cog_height_m,
            mass_kg,
            inertia,
        })
    }

    fn reject_wheel_keys(&self, b: &BodySpec) -> Result<(), VehicleError> {
        let given = [
            ("axle", b.axle.is_some()),
            ("traction_torque_knm", b.traction_torque_knm.is_some()),
            ("profile", b.profile.is_some()),
            ("profile_left", b.profile_left.is_some()),
            ("profile_right", b.profile_right.is_some()),
            ("radius_mm", b.radius_mm.is_some()),
            ("flange_back_mm", b.flange_back_mm.is_some()),
        ];
        match given.iter().find(|(_, g)| *g) {
            Some((k, _)) => Err(self.invalid(
                format!("body[{}].{k}", b.name),
                "(given)",
                &format!(
                    "only wheelsets take wheel keys; this body is a {}",
                    b.kind.name()
                ),
            )),
            None => Ok(()),
        }
    }

    fn wheelset(
        &mut self,
        body: usize,
        b: &BodySpec,
        defaults: &WheelSpec,
    ) -> Result<Wheelset, VehicleError> {
        let key = |k: &str| format!("body[{}].{k}", b.name);
        let own = b.wheel_keys();
        let radius_mm = own.radius_mm.or(defaults.radius_mm);
        let nominal_radius_m = self.required(
            key("radius_mm"),
            radius_mm,
            "the nominal wheel radius (here or in [wheels])",
            (100.0, 1500.0),
        )? * MM;
        let flange_back_mm = own.flange_back_mm.or(defaults.flange_back_mm);
        let flange_back_m = self.required(
            key("flange_back_mm"),
            flange_back_mm,
            "the back-to-back spacing (here or in [wheels])",
            (200.0, 3000.0),
        )? * MM;
        let pick = |side: Option<&String>, both: Option<&String>| side.or(both).cloned();
        let left = pick(own.profile_left.as_ref(), own.profile.as_ref())
            .or_else(|| pick(defaults.profile_left.as_ref(), defaults.profile.as_ref()));
        let right = pick(own.profile_right.as_ref(), own.profile.as_ref())
            .or_else(|| pick(defaults.profile_right.as_ref(), defaults.profile.as_ref()));
        let left = left.ok_or_else(|| {
            self.missing(
                key("profile_left"),
                "a wheel profile (profile, profile_left, here or in [wheels])",
            )
        })?;
        let right = right.ok_or_else(|| {
            self.missing(
                key("profile_right"),
                "a wheel profile (profile, profile_right, here or in [wheels])",
            )
        })?;
        let torque = b.traction_torque_knm.unwrap_or(0.0);
        Ok(Wheelset {
            body,
            axle: b.axle.unwrap_or(AxleKind::Solid),
            nominal_radius_m,
            flange_back_m,
            profiles: [
                self.profile(key("profile_left"), &left)?,
                self.profile(key("profile_right"), &right)?,
            ],
            profile_names: [left, right],
            traction_torque_nm: self.finite(key("traction_torque_knm"), torque)? * 1e3,
        })
    }

    /// A wheel profile by name: a built-in ([`STANDARD_S1002`], [`STANDARD_A32`]) or a file
    /// relative to the vehicle file.
    fn profile(&mut self, key: String, name: &str) -> Result<Profile, VehicleError> {
        if let Some(p) = self.profiles.get(name) {
            return Ok(p.clone());
        }
        let profile = if let Some(generated) = standard_wheel(name, DEFAULT_SPACING_M) {
            generated.map_err(|e| VehicleError::Profile {
                file: self.file.clone(),
                key: key.clone(),
                path: name.into(),
                message: e.to_string(),
            })?
        } else {
            let path = self.base.join(name);
            let options = ReadOptions {
                kind: Some(ProfileKind::Wheel),
                ..Default::default()
            };
            read_profile(&path, options)
                .map_err(|e| VehicleError::Profile {
                    file: self.file.clone(),
                    key: key.clone(),
                    path: path.display().to_string(),
                    message: e.to_string(),
                })?
                .profile
        };
        self.profiles.insert(name.to_string(), profile.clone());
        Ok(profile)
    }

    fn connections(
        &self,
        i: usize,
        s: &SuspensionSpec,
        index: &HashMap<&str, usize>,
        out: &mut Vec<Connection>,
    ) -> Result<(), VehicleError> {
        let key = |k: &str| format!("suspension[{i}] ({}).{k}", s.name);
        let find = |n: &str| {
            index.get(n).copied().ok_or_else(|| {
                let mut known: Vec<&str> = index.keys().copied().collect();
                known.sort();
                VehicleError::UnknownBody {
                    file: self.file.clone(),
                    key: key("between"),
                    name: n.into(),
                    known: known.join(", "),
                }
            })
        };
        let (upper, lower) = (find(&s.between[0])?, find(&s.between[1])?);
        if upper == lower {
            return Err(self.invalid(
                key("between"),
                &s.between[0],
                "an element joins two different bodies",
            ));
        }
        let axes =
            |k: &str, a: super::spec::AxesSpec, scale: f64| -> Result<[f64; 3], VehicleError> {
                Ok([
                    self.non_negative(format!("{}.x", key(k)), a.x)? * scale,
                    self.non_negative(format!("{}.y", key(k)), a.y)? * scale,
                    self.non_negative(format!("{}.z", key(k)), a.z)? * scale,
                ])
            };
        let load_share = match s.load_share {
            Some(v) => self.within(key("load_share"), v, (0.0, f64::MAX))?,
            None => 1.0,
        };
        let base = Connection {
            name: s.name.clone(),
            upper,
            lower,
            location: [
                self.finite(key("x_m"), s.x_m)?,
                self.finite(key("y_m"), s.y_m)?,
                self.within(key("z_m"), s.z_m, (-1.0, 10.0))?,
            ],
            stiffness: axes("stiffness_kn_per_m", s.stiffness_kn_per_m, 1e3)?,
            damping: axes("damping_kns_per_m", s.damping_kns_per_m, 1e3)?,
            yaw_stiffness: self.non_negative(
                key("yaw_stiffness_knm_per_rad"),
                s.yaw_stiffness_knm_per_rad,
            )? * 1e3,
            yaw_damping: self
                .non_negative(key("yaw_damping_knms_per_rad"), s.yaw_damping_knms_per_rad)?
                * 1e3,
            roll_stiffness: self.non_negative(
                key("roll_stiffness_knm_per_rad"),
                s.roll_stiffness_knm_per_rad,
            )? * 1e3,
            roll_damping: self.non_negative(
                key("roll_damping_knms_per_rad"),
                s.roll_damping_knms_per_rad,
            )? * 1e3,
            bump_stop: s
                .bump_stop
                .as_ref()
                .map(|b| self.bump_stop(&key("bump_stop"), b))
                .transpose()?,
            load_share,
            preload_n: 0.0,
        };
        if s.pair {
            if base.location[1] == 0.0 {
                return Err(self.invalid(
                    key("y_m"),
                    0.0,
                    "a pair needs y_m ≠ 0 (its copies sit at ±y_m)",
                ));
            }
            let mut left = base.clone();
            left.name = format!("{} (left)", s.name);
            let mut right = base;
            right.name = format!("{} (right)", s.name);
            right.location[1] = -right.location[1];
            out.push(left);
            out.push(right);
        } else {
            out.push(base);
        }
        Ok(())
    }

    fn bump_stop(&self, key: &str, b: &BumpStopSpec) -> Result<BumpStop, VehicleError> {
        let clearance_m = self.non_negative(format!("{key}.clearance_mm"), b.clearance_mm)? * MM;
        if b.deflection_mm.is_empty() || b.deflection_mm.len() != b.force_kn.len() {
            return Err(self.invalid(
                format!("{key}.force_kn"),
                format!(
                    "{} values for {} deflections",
                    b.force_kn.len(),
                    b.deflection_mm.len()
                ),
                "deflection_mm and force_kn need the same number (≥ 1) of values",
            ));
        }
        let mut table = vec![(clearance_m, 0.0)];
        for (k, (&d, &f)) in b.deflection_mm.iter().zip(&b.force_kn).enumerate() {
            let (d, f) = (d * MM, f * 1e3);
            let last = table[table.len() - 1];
            if !(d.is_finite() && d > last.0) {
                return Err(self.invalid(
                    format!("{key}.deflection_mm[{k}]"),
                    d / MM,
                    "deflections must increase and exceed the clearance",
                ));
            }
            if !(f.is_finite() && f >= last.1) {
                return Err(self.invalid(
                    format!("{key}.force_kn[{k}]"),
                    f / 1e3,
                    "forces must be finite and must not decrease",
                ));
            }
            table.push((d, f));
        }
        Ok(BumpStop { clearance_m, table })
    }

    /// Every body must be reachable from the first through the elements.
    fn check_connected(
        &self,
        bodies: &[Body],
        connections: &[Connection],
    ) -> Result<(), VehicleError> {
        let n = bodies.len();
        let mut reached = vec![false; n];
        let mut stack = vec![0usize];
        reached[0] = true;
        while let Some(b) = stack.pop() {
            for c in connections {
                for (from, to) in [(c.upper, c.lower), (c.lower, c.upper)] {
                    if from == b && !reached[to] {
                        reached[to] = true;
                        stack.push(to);
                    }
                }
            }
        }
        if reached.iter().all(|&r| r) {
            return Ok(());
        }
        let names = |want: bool| {
            (0..n)
                .filter(|&b| reached[b] == want)
                .map(|b| bodies[b].name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        Err(VehicleError::Unconnected {
            file: self.file.clone(),
            first: names(true),
            rest: names(false),
        })
    }
}

/// Weight of a body (N).
pub fn weight_n(body: &Body) -> f64 {
    body.mass_kg * GRAVITY_MPS2
}

/// Whether two suspension elements are alike but for their name and location.
fn same_element(a: &Connection, b: &Connection) -> bool {
    a.upper == b.upper
        && a.lower == b.lower
        && a.stiffness == b.stiffness
        && a.damping == b.damping
        && a.yaw_stiffness == b.yaw_stiffness
        && a.yaw_damping == b.yaw_damping
        && a.roll_stiffness == b.roll_stiffness
        && a.roll_damping == b.roll_damping
        && a.bump_stop == b.bump_stop
        && a.load_share == b.load_share
        && a.preload_n == b.preload_n
}
