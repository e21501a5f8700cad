//! The field-validation file (`networks/validation.toml`): the seeds' measured rail wear,
//! each site a bundled `simulate` case with the rail that was measured, the quantity the
//! seed measured, and the points (tonnage or vehicle count, measured value) with the
//! acceptance band of predicted/measured.
//!
//! ```toml
//! [[site]]
//! name = "Tvärbanan km 10+450, outer rail"
//! case = "cases/tvarbanan_10450.toml"   # relative to this file
//! rail = "high"                         # high | low | left | right (the case's tracked rail)
//! quantity = "worn_area_mm2"            # side_wear_mm | vertical_wear_mm | wear_45_mm |
//! worn_area_mm2 ratio_band = [0.6667, 1.5]            # accepted predicted/measured
//! source = "seed 001 Table 5-1"
//! [[site.point]]
//! mgt = 8.9                             # or vehicles = 51145 (× the case's gross vehicle mass)
//! measured = 35.0                       # in the quantity's unit
//! ```
//!
//! Wheel sites (`[[wheel_site]]`, the distance a fleet's wheels take to a limit) are
//! described in [`super::wheel_site`].
//!
//! Units as in the keys; every bad value is an error naming the file, the key and the value.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::simulate::case::TrackedRail;

/// Largest tonnage a validation point may ask for (MGT): 50, several times the seeds' largest
/// field horizon (8.9 MGT, seed 001); a bound against runs without end, not a model.
pub const MAX_POINT_MGT: f64 = 50.0;
/// Largest vehicle count of a point: 10⁷ (seed 000's largest is 51 145).
pub const MAX_POINT_VEHICLES: f64 = 1e7;
/// Most sites and points per site a file may list.
pub const MAX_SITES: usize = 100;
pub const MAX_POINTS: usize = 100;

/// A rail-wear quantity of `railwear simulate`'s rail measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Lateral (side) wear at the gauge point, 14 mm below the top (mm).
    SideWearMm,
    /// Vertical wear at the rail's centre line (mm).
    VerticalWearMm,
    /// Wear along the 45° line through the gauge corner (mm).
    Wear45Mm,
    /// Worn area of the profile (mm²).
    WornAreaMm2,
}

impl Quantity {
    pub fn name(self) -> &'static str {
        match self {
            Quantity::SideWearMm => "side_wear_mm",
            Quantity::VerticalWearMm => "vertical_wear_mm",
            Quantity::Wear45Mm => "wear_45_mm",
            Quantity::WornAreaMm2 => "worn_area_mm2",
        }
    }

    /// Words and unit for tables and plots.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::SideWearMm => "lateral wear [mm]",
            Quantity::VerticalWearMm => "vertical wear [mm]",
            Quantity::Wear45Mm => "45° wear [mm]",
            Quantity::WornAreaMm2 => "worn area [mm²]",
        }
    }
}

/// Where a measured point lies: a tonnage, or a count of vehicles of the case's vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointAt {
    Mgt(f64),
    Vehicles(f64),
}

/// One measured point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldPoint {
    pub at: PointAt,
    pub measured: f64,
}

/// One measured rail.
#[derive(Debug, Clone, PartialEq)]
pub struct Site {
    pub name: String,
    /// The case file (resolved).
    pub case: PathBuf,
    pub rail: TrackedRail,
    pub quantity: Quantity,
    /// Accepted predicted/measured: [low, high].
    pub ratio_band: [f64; 2],
    pub source: String,
    pub note: Option<String>,
    pub points: Vec<FieldPoint>,
}

/// A validation file.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationSpec {
    pub file: PathBuf,
    pub sites: Vec<Site>,
    /// The fleets' measured wheel wear ([`super::wheel_site`]).
    pub wheel_sites: Vec<super::wheel_site::WheelSite>,
}

/// A validation file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValidationFileError {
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
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSpec {
    #[serde(default)]
    site: Vec<SiteSpec>,
    #[serde(default)]
    wheel_site: Vec<super::wheel_site::WheelSiteSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SiteSpec {
    name: String,
    case: String,
    rail: TrackedRail,
    quantity: Quantity,
    ratio_band: [f64; 2],
    source: String,
    #[serde(default)]
    note: Option<String>,
    point: Vec<PointSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointSpec {
    #[serde(default)]
    mgt: Option<f64>,
    #[serde(default)]
    vehicles: Option<f64>,
    measured: f64,
}

impl ValidationSpec {
    /// Reads and checks a validation file.
    pub fn load(file: &Path) -> Result<Self, ValidationFileError> {
        let text = std::fs::read_to_string(file).map_err(|e| ValidationFileError::Io {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        let spec: FileSpec = toml::from_str(&text).map_err(|e| ValidationFileError::Syntax {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        let base = file.parent().map(Path::to_path_buf).unwrap_or_default();
        let invalid =
            |key: String, value: String, requirement: &str| ValidationFileError::Invalid {
                file: file.to_path_buf(),
                key,
                value,
                requirement: requirement.into(),
            };
        if (spec.site.is_empty() && spec.wheel_site.is_empty()) || spec.site.len() > MAX_SITES {
            return Err(invalid(
                "site".into(),
                spec.site.len().to_string(),
                "give 1 to 100 [[site]] tables (or at least one [[wheel_site]])",
            ));
        }
        let sites = spec
            .site
            .into_iter()
            .enumerate()
            .map(|(i, s)| site(i, s, &base, &invalid))
            .collect::<Result<Vec<_>, _>>()?;
        if spec.wheel_site.len() > MAX_SITES {
            return Err(invalid(
                "wheel_site".into(),
                spec.wheel_site.len().to_string(),
                "give at most 100 [[wheel_site]] tables",
            ));
        }
        let wheel_sites = spec
            .wheel_site
            .into_iter()
            .enumerate()
            .map(|(i, s)| super::wheel_site::wheel_site(file, i, s, &base))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            file: file.to_path_buf(),
            sites,
            wheel_sites,
        })
    }
}

fn site(
    i: usize,
    s: SiteSpec,
    base: &Path,
    invalid: &dyn Fn(String, String, &str) -> ValidationFileError,
) -> Result<Site, ValidationFileError> {
    let key = |k: &str| format!("site[{i}].{k}");
    let [lo, hi] = s.ratio_band;
    if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi) {
        return Err(invalid(
            key("ratio_band"),
            format!("[{lo}, {hi}]"),
            "must be [low, high] with 0 < low < high",
        ));
    }
    if s.point.is_empty() || s.point.len() > MAX_POINTS {
        return Err(invalid(
            key("point"),
            s.point.len().to_string(),
            "give 1 to 100 [[site.point]] tables",
        ));
    }
    let points = s
        .point
        .iter()
        .enumerate()
        .map(|(j, p)| point(&key(&format!("point[{j}]")), p, invalid))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Site {
        name: s.name,
        case: base.join(s.case),
        rail: s.rail,
        quantity: s.quantity,
        ratio_band: s.ratio_band,
        source: s.source,
        note: s.note,
        points,
    })
}

fn point(
    key: &str,
    p: &PointSpec,
    invalid: &dyn Fn(String, String, &str) -> ValidationFileError,
) -> Result<FieldPoint, ValidationFileError> {
    let in_range = |name: &str, v: f64, max: f64| {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(invalid(
                format!("{key}.{name}"),
                v.to_string(),
                &format!("must be positive and at most {max}"),
            ))
        }
    };
    let at = match (p.mgt, p.vehicles) {
        (Some(m), None) => PointAt::Mgt(in_range("mgt", m, MAX_POINT_MGT)?),
        (None, Some(v)) => PointAt::Vehicles(in_range("vehicles", v, MAX_POINT_VEHICLES)?),
        _ => {
            return Err(invalid(
                key.into(),
                "mgt/vehicles".into(),
                "give exactly one of mgt and vehicles",
            ))
        }
    };
    if !(p.measured.is_finite() && p.measured > 0.0) {
        return Err(invalid(
            format!("{key}.measured"),
            p.measured.to_string(),
            "must be positive",
        ));
    }
    Ok(FieldPoint {
        at,
        measured: p.measured,
    })
}
