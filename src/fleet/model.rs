//! The validated fleet: vehicle types, wheel-profile classes, vehicles with the initial state
//! of every wheel, traffic that is not simulated wheel by wheel, and the reprofiling policy.
//! SI inside (m, kg); the file's mm, t and km are converted here, once.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use super::error::{FleetError, FleetFileError};
use super::operation_spec::OperationSpec;
use super::payload::LoadFactor;
use super::reprofiling::ReprofilingPolicy;
use super::spec::{
    ClassVariationSpec, FleetSpec, OtherTrafficSpec, VehicleSeriesSpec, VehicleSide, VehicleSpec,
    VehicleTypeSpec, WheelClassSpec,
};
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::{ProfileKind, MM};
use crate::units::TONNE_KG as TONNE;

/// Plausible wheel diameters, mm: from 300 mm (small low-floor tram wheels) to 1250 mm
/// (above the largest locomotive wheels in service, about 1250 mm).
const DIAMETER_RANGE_MM: (f64, f64) = (300.0, 1250.0);
/// Most axle positions of one vehicle: articulated trams have up to 8 bogies (16 axles).
const MAX_AXLES: u32 = 32;

/// Most vehicles of one fleet file (listed and in series together): a national operator's
/// whole rolling stock is of the order of 10⁴–10⁵ vehicles, and every vehicle is simulated
/// wheel by wheel. A plausibility bound that keeps a typo in a series count from allocating
/// billions of vehicles.
pub const MAX_FLEET_VEHICLES: u64 = 100_000;
/// Widest zero-padded vehicle number of a series: a `u32` has at most 10 digits.
const MAX_SERIES_DIGITS: usize = 10;

/// Rated payload and the distribution of the fraction on board.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    pub max_payload_kg: f64,
    pub load_factor: LoadFactor,
}

/// A vehicle type.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleType {
    pub id: String,
    pub name: String,
    /// Dynamics model file (issue 6), checked to exist.
    pub model: PathBuf,
    pub axles: u32,
    pub wheel_diameter_m: f64,
    pub tare_kg: f64,
    pub bidirectional: bool,
    pub scrap_diameter_m: f64,
    pub payload: Payload,
}

impl VehicleType {
    /// Mean gross mass, kg.
    pub fn mean_mass_kg(&self) -> f64 {
        self.tare_kg + self.mean_payload_kg()
    }

    /// Mean payload (rated payload × mean load factor), kg.
    pub fn mean_payload_kg(&self) -> f64 {
        self.payload.max_payload_kg * self.payload.load_factor.mean()
    }
}

/// A wheel-profile class.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelClass {
    pub id: String,
    pub profile: PathBuf,
    pub description: Option<String>,
    pub diameter_m: Option<f64>,
}

/// Where a wheel's initial profile comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialProfile {
    /// Index into [`Fleet::wheel_classes`].
    Class(usize),
    /// Its own profile file.
    File(PathBuf),
}

/// One wheel of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Axle position from end 1, 1-based.
    pub axle: u32,
    pub side: VehicleSide,
    /// The wheel's design profile: the reference its wear is followed from, and the
    /// profile a turning restores.
    pub initial: InitialProfile,
    /// Its measured profile today (`measured` in the fleet file, written by
    /// `railwear fleet import`), if it is not at its design profile.
    pub measured: Option<PathBuf>,
    /// Its current diameter, m.
    pub diameter_m: f64,
}

impl Wheel {
    /// The file of the profile the wheel runs on today: its measured one, or its design
    /// profile's (`classes`: the fleet's wheel classes).
    pub fn current_profile<'f>(&'f self, classes: &'f [WheelClass]) -> &'f Path {
        match (&self.measured, &self.initial) {
            (Some(m), _) => m,
            (None, InitialProfile::File(p)) => p,
            (None, InitialProfile::Class(c)) => &classes[*c].profile,
        }
    }

    /// The file of its design profile (`classes`: the fleet's wheel classes).
    pub fn design_profile<'f>(&'f self, classes: &'f [WheelClass]) -> &'f Path {
        match &self.initial {
            InitialProfile::File(p) => p,
            InitialProfile::Class(c) => &classes[*c].profile,
        }
    }
}

/// A vehicle simulated wheel by wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub id: String,
    /// Index into [`Fleet::vehicle_types`].
    pub vehicle_type: usize,
    pub odometer_m: f64,
    /// Wheels in the order axle 1 side a, axle 1 side b, axle 2 side a, …
    pub wheels: Vec<Wheel>,
}

impl Vehicle {
    /// Index of a wheel in [`Vehicle::wheels`].
    pub fn wheel_index(axle: u32, side: VehicleSide) -> usize {
        (axle as usize - 1) * 2 + usize::from(side == VehicleSide::B)
    }
}

/// How other traffic's class probabilities vary.
#[derive(Debug, Clone, PartialEq)]
pub enum ClassVariation {
    Fixed,
    /// (first day, p over the fleet's classes), days increasing, first at 0.
    Schedule(Vec<(f64, Vec<f64>)>),
    Dirichlet {
        concentration: f64,
    },
}

/// Traffic not simulated wheel by wheel (seed 003 §7: other operators' vehicles).
#[derive(Debug, Clone, PartialEq)]
pub struct OtherTraffic {
    pub id: String,
    pub vehicle_type: usize,
    pub nodes: Vec<String>,
    pub runs_per_day: f64,
    pub both_directions: bool,
    /// p_j over [`Fleet::wheel_classes`] (sums to 1).
    pub class_probabilities: Vec<f64>,
    pub variation: ClassVariation,
}

/// A validated fleet file.
#[derive(Debug, Clone)]
pub struct Fleet {
    pub name: String,
    pub description: Option<String>,
    pub source: PathBuf,
    pub vehicle_types: Vec<VehicleType>,
    pub wheel_classes: Vec<WheelClass>,
    pub vehicles: Vec<Vehicle>,
    pub other_traffic: Vec<OtherTraffic>,
    pub reprofiling: ReprofilingPolicy,
    /// The operation model as written; resolved against a network by `railwear::operation`.
    pub operation: Option<OperationSpec>,
    /// The seed 003 case the file declares, if any (checked by the scenario).
    pub declared_case: Option<String>,
}

impl Fleet {
    /// Reads and validates a fleet file; relative paths resolve against its folder.
    pub fn load(path: &Path) -> Result<Self, FleetFileError> {
        let text = std::fs::read_to_string(path).map_err(|e| FleetError::Io(e).in_file(path))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(&text, base, path)
    }

    /// Parses fleet TOML; `base` resolves relative files, `label` names it in errors.
    pub fn from_toml_str(text: &str, base: &Path, label: &Path) -> Result<Self, FleetFileError> {
        let spec: FleetSpec =
            toml::from_str(text).map_err(|e| FleetError::Syntax(e.to_string()).in_file(label))?;
        build(&spec, base, label).map_err(|e| e.in_file(label))
    }

    pub fn vehicle_type_index(&self, id: &str) -> Option<usize> {
        self.vehicle_types.iter().position(|t| t.id == id)
    }

    pub fn wheel_class_index(&self, id: &str) -> Option<usize> {
        self.wheel_classes.iter().position(|c| c.id == id)
    }
}

fn build(spec: &FleetSpec, base: &Path, label: &Path) -> Result<Fleet, FleetError> {
    let reprofiling = ReprofilingPolicy::from_spec(&spec.reprofiling)?;
    let mut ids = IdSet::default();
    let mut vehicle_types = Vec::with_capacity(spec.vehicle_types.len());
    for (i, t) in spec.vehicle_types.iter().enumerate() {
        ids.claim("vehicle type", &format!("vehicle_type[{i}].id"), &t.id)?;
        vehicle_types.push(vehicle_type(
            t,
            &format!("vehicle_type[{i}]"),
            base,
            &reprofiling,
        )?);
    }
    let mut wheel_classes = Vec::with_capacity(spec.wheel_classes.len());
    for (i, c) in spec.wheel_classes.iter().enumerate() {
        ids.claim("wheel class", &format!("wheel_class[{i}].id"), &c.id)?;
        wheel_classes.push(wheel_class(c, &format!("wheel_class[{i}]"), base)?);
    }
    let names = Names {
        types: &vehicle_types,
        classes: &wheel_classes,
    };
    let mut total = spec.vehicles.len() as u64;
    for (i, s) in spec.vehicle_series.iter().enumerate() {
        total = total.saturating_add(u64::from(s.count));
        if total > MAX_FLEET_VEHICLES {
            return Err(FleetError::value(
                format!("vehicle_series[{i}].count"),
                f64::from(s.count),
                "",
                format!(
                    "the fleet would have {total} vehicles or more; at most \
                    {MAX_FLEET_VEHICLES} are accepted"
                ),
            ));
        }
    }
    let mut vehicles = Vec::new();
    for (i, v) in spec.vehicles.iter().enumerate() {
        let key = format!("vehicle[{i}]");
        ids.claim("vehicle", &format!("{key}.id"), &v.id)?;
        vehicles.push(vehicle(v, &key, base, &names)?);
    }
    for (i, s) in spec.vehicle_series.iter().enumerate() {
        let key = format!("vehicle_series[{i}]");
        for v in series_vehicles(s, &key)? {
            ids.claim("vehicle", &format!("{key} (vehicle {})", v.id), &v.id)?;
            vehicles.push(vehicle(&v, &key, base, &names)?);
        }
    }
    let mut other_traffic = Vec::new();
    for (i, o) in spec.other_traffic.iter().enumerate() {
        let key = format!("other_traffic[{i}]");
        ids.claim("other traffic", &format!("{key}.id"), &o.id)?;
        other_traffic.push(other(o, &key, &names)?);
    }
    if vehicles.is_empty() && other_traffic.is_empty() {
        return Err(FleetError::invalid(
            "fleet",
            "the fleet has neither vehicles nor other traffic",
        ));
    }
    if !vehicles.is_empty() && spec.operation.is_none() {
        return Err(FleetError::invalid(
            "operation",
            "the fleet has vehicles but no [operation] table saying how they run",
        ));
    }
    Ok(Fleet {
        name: spec.fleet.name.clone(),
        description: spec.fleet.description.clone(),
        source: label.to_path_buf(),
        vehicle_types,
        wheel_classes,
        vehicles,
        other_traffic,
        reprofiling,
        operation: spec.operation.clone(),
        declared_case: spec.fleet.operational_case.clone(),
    })
}

/// Ids of one kind must be unique (each kind has its own namespace).
#[derive(Default)]
struct IdSet {
    seen: HashMap<(&'static str, String), String>,
}

impl IdSet {
    fn claim(&mut self, what: &'static str, key: &str, id: &str) -> Result<(), FleetError> {
        if id.is_empty() || id.chars().any(|c| c.is_whitespace() || c == ',') {
            return Err(FleetError::BadId {
                key: key.to_string(),
                id: id.to_string(),
            });
        }
        if let Some(first) = self.seen.get(&(what, id.to_string())) {
            return Err(FleetError::DuplicateId {
                key: key.to_string(),
                id: id.to_string(),
                first_key: first.clone(),
            });
        }
        self.seen.insert((what, id.to_string()), key.to_string());
        Ok(())
    }
}

struct Names<'a> {
    types: &'a [VehicleType],
    classes: &'a [WheelClass],
}

impl Names<'_> {
    fn vehicle_type(&self, key: &str, id: &str) -> Result<usize, FleetError> {
        self.types
            .iter()
            .position(|t| t.id == id)
            .ok_or_else(|| FleetError::Unknown {
                key: key.to_string(),
                id: id.to_string(),
                what: "vehicle type",
                known: self
                    .types
                    .iter()
                    .map(|t| t.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    fn class(&self, key: &str, id: &str) -> Result<usize, FleetError> {
        self.classes
            .iter()
            .position(|c| c.id == id)
            .ok_or_else(|| FleetError::Unknown {
                key: key.to_string(),
                id: id.to_string(),
                what: "wheel class",
                known: self
                    .classes
                    .iter()
                    .map(|c| c.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
}

fn positive(key: String, v: f64, unit: &'static str) -> Result<f64, FleetError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(FleetError::value(
            key,
            v,
            unit,
            "must be a positive finite number",
        ))
    }
}

fn diameter(key: String, mm: f64) -> Result<f64, FleetError> {
    if mm.is_finite() && (DIAMETER_RANGE_MM.0..=DIAMETER_RANGE_MM.1).contains(&mm) {
        Ok(mm * MM)
    } else {
        Err(FleetError::value(
            key,
            mm,
            "mm",
            "a wheel diameter must lie between 300 and 1250 mm",
        ))
    }
}

fn vehicle_type(
    t: &VehicleTypeSpec,
    key: &str,
    base: &Path,
    policy: &ReprofilingPolicy,
) -> Result<VehicleType, FleetError> {
    let model = base.join(&t.model);
    if !model.is_file() {
        return Err(FleetError::MissingFile {
            key: format!("{key}.model"),
            file: t.model.clone(),
            resolved: model,
        });
    }
    if t.axles == 0 || t.axles > MAX_AXLES {
        return Err(FleetError::value(
            format!("{key}.axles"),
            f64::from(t.axles),
            "",
            "a vehicle has 1 to 32 axle positions",
        ));
    }
    let wheel_diameter_m = diameter(format!("{key}.wheel_diameter_mm"), t.wheel_diameter_mm)?;
    let tare_kg = positive(format!("{key}.tare_t"), t.tare_t, "t")? * TONNE;
    let scrap_diameter_m = match t.scrap_diameter_mm {
        Some(mm) => diameter(format!("{key}.scrap_diameter_mm"), mm)?,
        None => policy.scrap_diameter_m,
    };
    if scrap_diameter_m >= wheel_diameter_m {
        return Err(FleetError::value(
            format!("{key}.wheel_diameter_mm"),
            t.wheel_diameter_mm,
            "mm",
            format!(
                "the new wheel must be larger than the scrap diameter {} mm",
                scrap_diameter_m / MM
            ),
        ));
    }
    let p = &t.payload;
    let payload_key = format!("{key}.payload");
    let max_payload_kg = match (p.capacity_persons, p.mass_per_person_kg, p.max_payload_t) {
        (Some(n), Some(m), None) => {
            positive(format!("{payload_key}.capacity_persons"), n, "persons")?
                * positive(format!("{payload_key}.mass_per_person_kg"), m, "kg")?
        }
        (None, None, Some(t)) => positive(format!("{payload_key}.max_payload_t"), t, "t")? * TONNE,
        _ => {
            return Err(FleetError::invalid(
                payload_key,
                "give either capacity_persons and mass_per_person_kg, or max_payload_t",
            ))
        }
    };
    let load_factor = p
        .load_factor
        .resolve(&format!("{payload_key}.load_factor"))?;
    Ok(VehicleType {
        id: t.id.clone(),
        name: t.name.clone().unwrap_or_else(|| t.id.clone()),
        model,
        axles: t.axles,
        wheel_diameter_m,
        tare_kg,
        bidirectional: t.bidirectional,
        scrap_diameter_m,
        payload: Payload {
            max_payload_kg,
            load_factor,
        },
    })
}

fn wheel_profile(key: &str, file: &str, base: &Path) -> Result<PathBuf, FleetError> {
    let resolved = base.join(file);
    if !resolved.is_file() {
        return Err(FleetError::MissingFile {
            key: key.to_string(),
            file: file.to_string(),
            resolved,
        });
    }
    let read =
        read_profile(&resolved, ReadOptions::default()).map_err(|e| FleetError::BadProfile {
            key: key.to_string(),
            file: file.to_string(),
            source: Box::new(e),
        })?;
    if read.profile.kind() != ProfileKind::Wheel {
        return Err(FleetError::RailProfileOnWheel {
            key: key.to_string(),
            file: file.to_string(),
        });
    }
    Ok(resolved)
}

fn wheel_class(c: &WheelClassSpec, key: &str, base: &Path) -> Result<WheelClass, FleetError> {
    Ok(WheelClass {
        id: c.id.clone(),
        profile: wheel_profile(&format!("{key}.profile"), &c.profile, base)?,
        description: c.description.clone(),
        diameter_m: c
            .wheel_diameter_mm
            .map(|mm| diameter(format!("{key}.wheel_diameter_mm"), mm))
            .transpose()?,
    })
}

fn series_vehicles(s: &VehicleSeriesSpec, key: &str) -> Result<Vec<VehicleSpec>, FleetError> {
    if s.count == 0 {
        return Err(FleetError::value(
            format!("{key}.count"),
            0.0,
            "",
            "a series needs at least one vehicle",
        ));
    }
    if s.digits > MAX_SERIES_DIGITS {
        return Err(FleetError::value(
            format!("{key}.digits"),
            s.digits as f64,
            "",
            format!("vehicle numbers have at most {MAX_SERIES_DIGITS} digits"),
        ));
    }
    if s.first.checked_add(s.count - 1).is_none() {
        return Err(FleetError::value(
            format!("{key}.first"),
            f64::from(s.first),
            "",
            format!(
                "with count = {} the last vehicle number exceeds {}",
                s.count,
                u32::MAX
            ),
        ));
    }
    Ok((0..s.count)
        .map(|k| VehicleSpec {
            id: format!("{}{:0width$}", s.prefix, s.first + k, width = s.digits),
            vehicle_type: s.vehicle_type.clone(),
            km: s.km + s.km_step * f64::from(k),
            wheel_class: Some(s.wheel_class.clone()),
            wheel_diameter_mm: None,
            wheels: s.wheels.clone(),
        })
        .collect())
}

fn vehicle(v: &VehicleSpec, key: &str, base: &Path, names: &Names) -> Result<Vehicle, FleetError> {
    let type_index = names.vehicle_type(&format!("{key}.vehicle_type"), &v.vehicle_type)?;
    let vt = &names.types[type_index];
    if !(v.km.is_finite() && v.km >= 0.0) {
        return Err(FleetError::value(
            format!("{key}.km"),
            v.km,
            "km",
            "an odometer must be finite and not negative",
        ));
    }
    let default_class = v
        .wheel_class
        .as_deref()
        .map(|c| names.class(&format!("{key}.wheel_class"), c))
        .transpose()?;
    let default_diameter = match v.wheel_diameter_mm {
        Some(mm) => Some(diameter(format!("{key}.wheel_diameter_mm"), mm)?),
        None => None,
    };
    let mut wheels: Vec<Option<Wheel>> = vec![None; vt.axles as usize * 2];
    for (i, w) in v.wheels.iter().enumerate() {
        let wkey = format!("{key}.wheels[{i}]");
        if w.axle == 0 || w.axle > vt.axles {
            return Err(FleetError::value(
                format!("{wkey}.axle"),
                f64::from(w.axle),
                "",
                format!("vehicle type \"{}\" has axles 1..={}", vt.id, vt.axles),
            ));
        }
        let initial = match (&w.class, &w.profile, default_class) {
            (Some(c), None, _) => {
                InitialProfile::Class(names.class(&format!("{wkey}.class"), c)?)
            }
            (None, Some(f), _) => {
                InitialProfile::File(wheel_profile(&format!("{wkey}.profile"), f, base)?)
            }
            // A measured wheel of a vehicle whose wheels are of one class.
            (None, None, Some(c)) if w.measured.is_some() => InitialProfile::Class(c),
            _ => {
                return Err(FleetError::invalid(
                    wkey,
                    "give exactly one of `class` and `profile` (the design profile;                      `measured` is the wheel's profile today)",
                ))
            }
        };
        let measured = w
            .measured
            .as_deref()
            .map(|f| wheel_profile(&format!("{wkey}.measured"), f, base))
            .transpose()?;
        let index = Vehicle::wheel_index(w.axle, w.side);
        if wheels[index].is_some() {
            return Err(FleetError::invalid(
                wkey,
                format!("axle {} side {} is given twice", w.axle, w.side.name()),
            ));
        }
        let diameter_m = match w.diameter_mm {
            Some(mm) => diameter(format!("{wkey}.diameter_mm"), mm)?,
            None => initial_diameter(&initial, default_diameter, names, vt),
        };
        wheels[index] = Some(Wheel {
            axle: w.axle,
            side: w.side,
            initial,
            measured,
            diameter_m,
        });
    }
    let mut out = Vec::with_capacity(wheels.len());
    for (index, w) in wheels.into_iter().enumerate() {
        let axle = index as u32 / 2 + 1;
        let side = if index % 2 == 0 {
            VehicleSide::A
        } else {
            VehicleSide::B
        };
        let wheel = match (w, default_class) {
            (Some(w), _) => w,
            (None, Some(c)) => {
                let initial = InitialProfile::Class(c);
                Wheel {
                    axle,
                    side,
                    diameter_m: initial_diameter(&initial, default_diameter, names, vt),
                    measured: None,
                    initial,
                }
            }
            (None, None) => {
                return Err(FleetError::invalid(
                    key,
                    format!(
                        "wheel on axle {axle} side {} has no profile: give wheel_class or list \
                        it in wheels",
                        side.name()
                    ),
                ))
            }
        };
        if wheel.diameter_m <= vt.scrap_diameter_m {
            return Err(FleetError::value(
                format!("{key} (axle {axle} side {})", side.name()),
                wheel.diameter_m / MM,
                "mm",
                format!(
                    "the wheel is at or below the scrap diameter {} mm",
                    vt.scrap_diameter_m / MM
                ),
            ));
        }
        out.push(wheel);
    }
    Ok(Vehicle {
        id: v.id.clone(),
        vehicle_type: type_index,
        odometer_m: v.km * 1000.0,
        wheels: out,
    })
}

fn initial_diameter(
    initial: &InitialProfile,
    default: Option<f64>,
    names: &Names,
    vt: &VehicleType,
) -> f64 {
    let class_diameter = match initial {
        InitialProfile::Class(c) => names.classes[*c].diameter_m,
        InitialProfile::File(_) => None,
    };
    default.or(class_diameter).unwrap_or(vt.wheel_diameter_m)
}

/// p over the fleet's classes from a `{ class = p }` table.
fn class_probabilities(
    key: &str,
    table: &BTreeMap<String, f64>,
    names: &Names,
) -> Result<Vec<f64>, FleetError> {
    if table.is_empty() {
        return Err(FleetError::invalid(
            key,
            "give the probability of at least one wheel class",
        ));
    }
    let mut p = vec![0.0; names.classes.len()];
    for (id, &v) in table {
        let index = names.class(&format!("{key}.{id}"), id)?;
        if !(0.0..=1.0).contains(&v) {
            return Err(FleetError::value(
                format!("{key}.{id}"),
                v,
                "",
                "a probability must lie in [0, 1]",
            ));
        }
        p[index] = v;
    }
    let sum: f64 = p.iter().sum();
    if (sum - 1.0).abs() > 1e-9 {
        return Err(FleetError::ProbabilitySum {
            key: key.to_string(),
            sum,
        });
    }
    Ok(p)
}

fn other(o: &OtherTrafficSpec, key: &str, names: &Names) -> Result<OtherTraffic, FleetError> {
    let vehicle_type = names.vehicle_type(&format!("{key}.vehicle_type"), &o.vehicle_type)?;
    if !(o.runs_per_day.is_finite() && o.runs_per_day >= 0.0) {
        return Err(FleetError::value(
            format!("{key}.runs_per_day"),
            o.runs_per_day,
            "1/day",
            "must be finite and not negative",
        ));
    }
    let base_probabilities =
        class_probabilities(&format!("{key}.wheel_classes"), &o.wheel_classes, names)?;
    let variation = match &o.variation {
        ClassVariationSpec::Fixed => ClassVariation::Fixed,
        ClassVariationSpec::Dirichlet { concentration } => ClassVariation::Dirichlet {
            concentration: positive(format!("{key}.variation.concentration"), *concentration, "")?,
        },
        ClassVariationSpec::Schedule { periods } => {
            let mut out = Vec::with_capacity(periods.len());
            for (i, period) in periods.iter().enumerate() {
                let pkey = format!("{key}.variation.periods[{i}]");
                let previous = out.last().map_or(-1.0, |(d, _): &(f64, Vec<f64>)| *d);
                if !(period.from_day.is_finite() && period.from_day > previous)
                    || (i == 0 && period.from_day != 0.0)
                {
                    return Err(FleetError::value(
                        format!("{pkey}.from_day"),
                        period.from_day,
                        "day",
                        "periods start at day 0 and their from_day increases",
                    ));
                }
                out.push((
                    period.from_day,
                    class_probabilities(
                        &format!("{pkey}.wheel_classes"),
                        &period.wheel_classes,
                        names,
                    )?,
                ));
            }
            if out.is_empty() {
                return Err(FleetError::invalid(
                    format!("{key}.variation.periods"),
                    "a schedule needs at least one period",
                ));
            }
            ClassVariation::Schedule(out)
        }
    };
    Ok(OtherTraffic {
        id: o.id.clone(),
        vehicle_type,
        nodes: o.nodes.clone(),
        runs_per_day: o.runs_per_day,
        both_directions: o.both_directions,
        class_probabilities: base_probabilities,
        variation,
    })
}
