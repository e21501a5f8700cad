//! Wheel measurement campaigns (issue 19): a manifest of measured wheel profiles, and the
//! fleet's state at its latest measurement, written as a fleet file.
//!
//! The manifest is CSV, one row per wheel per campaign (several campaigns = several dates),
//! with a header naming the columns in any order:
//!
//! ```text
//! vehicle,axle,side,file,date,odometer_km,diameter_mm
//! S01,1,a,2025-03/S01_1a.whl,2025-03-12,41250,651.2
//! ```
//!
//! * `vehicle`: a vehicle id of the fleet (a series member counts: `S01`);
//! * `axle` (1-based from end 1) and `side` (`a`/`b`), as in the fleet's `wheels = [...]`;
//! * `file`: the wheel's profile in any format railwear reads (MiniProf current or legacy,
//!   SIMPACK, CSV), relative to the manifest's folder;
//! * `date`: the campaign's calendar date, ISO 8601 (`YYYY-MM-DD`);
//! * `odometer_km`: the vehicle's odometer at the measurement;
//! * `diameter_mm`: the wheel's measured running-circle diameter;
//! * optional `repeatability_mm`: the instrument's repeatability on Sd/Sh/qR (default
//!   [`DEFAULT_REPEATABILITY_MM`]), for the calibration's measurement-error model.
//!
//! Fields may not contain commas (no quoting; a pair of surrounding double quotes is
//! stripped). Every error names the manifest, the line, the column and the value.
//!
//! **The measured state** ([`MeasuredFleet::latest`]): each vehicle starts from the odometer
//! of its latest campaign, each measured wheel from its latest measured profile and
//! diameter. A wheel left out of its vehicle's latest campaign keeps its older measurement,
//! and the import says so (its profile is older than the odometer it starts at). Checked
//! against the fleet: the vehicle exists, the axle is one of its type's, no wheel is
//! measured twice on one date, all rows of a vehicle on one date give one odometer, the
//! odometer does not fall from one campaign to the next, the diameter lies between the
//! type's scrap and new diameters, and every file reads as a wheel profile.
//!
//! **The fleet file** ([`measured_fleet_toml`]): the base fleet file with its comments and
//! layout, its `[[vehicle_series]]` and `[[vehicle]]` tables replaced by one `[[vehicle]]`
//! per vehicle (series expanded) with every wheel listed, and its relative paths rebased to
//! the output's folder.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

use chrono::NaiveDate;

use super::model::{Fleet, InitialProfile};
use super::spec::VehicleSide;
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::ProfileKind;

/// MiniProf's repeatability on flange measures, mm (issue 19: ≈ 0.1 mm unless the manifest
/// says otherwise).
pub const DEFAULT_REPEATABILITY_MM: f64 = 0.1;

/// Most rows of one manifest: 10⁴ wheels (a large operator's fleet) in 100 campaigns.
/// A plausibility bound, so that a wrong file is refused before it is read into memory.
pub const MAX_MANIFEST_ROWS: usize = 1_000_000;

/// Largest odometer accepted, km: 10⁸ km is a hundred times a vehicle's working life.
pub const MAX_ODOMETER_KM: f64 = 1e8;

/// Largest difference between the odometers that rows of one vehicle on one date give, km:
/// the wheels of a vehicle are measured on one visit, so they share the reading.
pub const SAME_VISIT_ODOMETER_KM: f64 = 1.0;

/// The manifest's columns, the optional one last.
const REQUIRED_COLUMNS: [&str; 7] = [
    "vehicle",
    "axle",
    "side",
    "file",
    "date",
    "odometer_km",
    "diameter_mm",
];
const OPTIONAL_COLUMNS: [&str; 1] = ["repeatability_mm"];

/// A manifest that cannot be read, or a row that does not fit the fleet.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error("{path}: cannot read the manifest: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: line 1: {message}")]
    Header { path: PathBuf, message: String },
    #[error("{path}: line {line}: {column} = {value:?}: {reason}")]
    Row {
        path: PathBuf,
        line: usize,
        column: &'static str,
        value: String,
        reason: String,
    },
    #[error("{path}: more than {MAX_MANIFEST_ROWS} rows: not a measurement manifest")]
    TooManyRows { path: PathBuf },
    #[error("{path}: no rows after the header")]
    Empty { path: PathBuf },
}

/// One measured wheel of one campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignRow {
    /// 1-based line in the manifest.
    pub line: usize,
    pub vehicle: String,
    pub axle: u32,
    pub side: VehicleSide,
    /// As written in the manifest, and resolved against its folder.
    pub file: String,
    pub resolved: PathBuf,
    pub date: NaiveDate,
    pub odometer_km: f64,
    pub diameter_mm: f64,
    pub repeatability_mm: f64,
}

/// A manifest as read: its path and rows in file order.
#[derive(Debug, Clone)]
pub struct Manifest {
    pub path: PathBuf,
    pub rows: Vec<CampaignRow>,
}

impl Manifest {
    /// Reads and checks a manifest file (syntax and ranges; [`MeasuredFleet::latest`] checks
    /// it against a fleet).
    pub fn load(path: &Path) -> Result<Self, CampaignError> {
        let text = std::fs::read_to_string(path).map_err(|source| CampaignError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&text, path)
    }

    /// Parses manifest text; `path` names it and its folder resolves the files.
    pub fn from_str(text: &str, path: &Path) -> Result<Self, CampaignError> {
        let base = path.parent().unwrap_or(Path::new("."));
        let mut lines = text.lines().enumerate();
        let header = lines
            .by_ref()
            .find(|(_, l)| !l.trim().is_empty())
            .map(|(_, l)| l)
            .ok_or_else(|| CampaignError::Empty {
                path: path.to_path_buf(),
            })?;
        let columns = Columns::of(header, path)?;
        let mut rows = Vec::new();
        for (index, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            if rows.len() >= MAX_MANIFEST_ROWS {
                return Err(CampaignError::TooManyRows {
                    path: path.to_path_buf(),
                });
            }
            let row = RowText {
                path,
                line: index + 1,
                fields: split(line),
            };
            rows.push(columns.row(&row, base)?);
        }
        if rows.is_empty() {
            return Err(CampaignError::Empty {
                path: path.to_path_buf(),
            });
        }
        Ok(Manifest {
            path: path.to_path_buf(),
            rows,
        })
    }

    /// The campaign dates, in order.
    pub fn dates(&self) -> Vec<NaiveDate> {
        let mut d: Vec<NaiveDate> = self.rows.iter().map(|r| r.date).collect();
        d.sort();
        d.dedup();
        d
    }
}

/// Fields of a line, trimmed, surrounding double quotes stripped.
fn split(line: &str) -> Vec<&str> {
    line.split(',')
        .map(|f| {
            let f = f.trim();
            f.strip_prefix('"')
                .and_then(|g| g.strip_suffix('"'))
                .unwrap_or(f)
        })
        .collect()
}

/// Where each column is.
struct Columns {
    index: BTreeMap<&'static str, usize>,
    count: usize,
}

/// A data line being read.
struct RowText<'a> {
    path: &'a Path,
    line: usize,
    fields: Vec<&'a str>,
}

impl RowText<'_> {
    fn error(&self, column: &'static str, value: &str, reason: impl Into<String>) -> CampaignError {
        CampaignError::Row {
            path: self.path.to_path_buf(),
            line: self.line,
            column,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

impl Columns {
    fn of(header: &str, path: &Path) -> Result<Self, CampaignError> {
        let header_error = |message: String| CampaignError::Header {
            path: path.to_path_buf(),
            message,
        };
        let names = split(header);
        let mut index = BTreeMap::new();
        for (i, name) in names.iter().enumerate() {
            let known = REQUIRED_COLUMNS
                .iter()
                .chain(&OPTIONAL_COLUMNS)
                .find(|c| c.eq_ignore_ascii_case(name))
                .ok_or_else(|| {
                    header_error(format!(
                        "unknown column {name:?} (columns: {}, optional {})",
                        REQUIRED_COLUMNS.join(", "),
                        OPTIONAL_COLUMNS.join(", ")
                    ))
                })?;
            if index.insert(*known, i).is_some() {
                return Err(header_error(format!("column {known:?} appears twice")));
            }
        }
        if let Some(missing) = REQUIRED_COLUMNS.iter().find(|c| !index.contains_key(*c)) {
            return Err(header_error(format!(
                "no {missing:?} column (columns: {})",
                REQUIRED_COLUMNS.join(", ")
            )));
        }
        Ok(Columns {
            index,
            count: names.len(),
        })
    }

    fn field<'a>(&self, row: &RowText<'a>, column: &'static str) -> Option<&'a str> {
        self.index.get(column).map(|&i| row.fields[i])
    }

    fn row(&self, row: &RowText, base: &Path) -> Result<CampaignRow, CampaignError> {
        if row.fields.len() != self.count {
            return Err(row.error(
                "(row)",
                &row.fields.join(","),
                format!(
                    "{} fields where the header has {} columns",
                    row.fields.len(),
                    self.count
                ),
            ));
        }
        let text = |column| self.field(row, column).unwrap_or("");
        let vehicle = text("vehicle");
        if vehicle.is_empty() {
            return Err(row.error("vehicle", vehicle, "empty"));
        }
        let axle_text = text("axle");
        let axle = axle_text
            .parse::<u32>()
            .ok()
            .filter(|&a| a >= 1)
            .ok_or_else(|| row.error("axle", axle_text, "an axle position is 1, 2, 3, …"))?;
        let side_text = text("side");
        let side = match side_text.to_ascii_lowercase().as_str() {
            "a" => VehicleSide::A,
            "b" => VehicleSide::B,
            _ => return Err(row.error("side", side_text, "a side is `a` or `b`")),
        };
        let file = text("file");
        if file.is_empty() {
            return Err(row.error("file", file, "empty"));
        }
        let date_text = text("date");
        let date = NaiveDate::parse_from_str(date_text, "%Y-%m-%d").map_err(|e| {
            row.error(
                "date",
                date_text,
                format!("not a calendar date YYYY-MM-DD ({e})"),
            )
        })?;
        let number = |column: &'static str, low: f64, high: f64, what: &str| {
            let t = text(column);
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && (low..=high).contains(v))
                .ok_or_else(|| row.error(column, t, format!("{what} between {low} and {high}")))
        };
        let odometer_km = number("odometer_km", 0.0, MAX_ODOMETER_KM, "an odometer (km)")?;
        // 100–2000 mm: from a small industrial wheel to the largest locomotive wheels; the
        // fleet check narrows it to the type's scrap and new diameters.
        let diameter_mm = number("diameter_mm", 100.0, 2000.0, "a wheel diameter (mm)")?;
        let repeatability_mm = match self.field(row, "repeatability_mm") {
            None | Some("") => DEFAULT_REPEATABILITY_MM,
            Some(_) => number("repeatability_mm", 1e-3, 5.0, "a repeatability (mm)")?,
        };
        Ok(CampaignRow {
            line: row.line,
            vehicle: vehicle.to_string(),
            axle,
            side,
            file: file.to_string(),
            resolved: base.join(file),
            date,
            odometer_km,
            diameter_mm,
            repeatability_mm,
        })
    }
}

/// A measured wheel's latest state.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredWheel {
    pub axle: u32,
    pub side: VehicleSide,
    /// The manifest row it comes from.
    pub row: CampaignRow,
}

/// A vehicle's latest campaign and its wheels' latest measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredVehicle {
    /// Index into the fleet's vehicles.
    pub vehicle: usize,
    pub date: NaiveDate,
    pub odometer_km: f64,
    pub wheels: Vec<MeasuredWheel>,
}

/// The fleet's measured state: per measured vehicle its latest campaign, and what the
/// import has to say (wheels whose latest measurement is older than their vehicle's).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredFleet {
    pub vehicles: Vec<MeasuredVehicle>,
    pub notes: Vec<String>,
}

impl MeasuredFleet {
    /// The latest state of every measured vehicle and wheel of `manifest`, checked against
    /// `fleet` (module docs); every profile file is read once as a wheel.
    pub fn latest(manifest: &Manifest, fleet: &Fleet) -> Result<Self, CampaignError> {
        let error = |row: &CampaignRow, column: &'static str, value: String, reason: String| {
            CampaignError::Row {
                path: manifest.path.clone(),
                line: row.line,
                column,
                value,
                reason,
            }
        };
        let mut by_vehicle: BTreeMap<usize, Vec<&CampaignRow>> = BTreeMap::new();
        for row in &manifest.rows {
            let v = fleet
                .vehicles
                .iter()
                .position(|v| v.id == row.vehicle)
                .ok_or_else(|| {
                    error(
                        row,
                        "vehicle",
                        row.vehicle.clone(),
                        format!("not a vehicle of fleet {:?}", fleet.name),
                    )
                })?;
            let vehicle = &fleet.vehicles[v];
            let vt = &fleet.vehicle_types[vehicle.vehicle_type];
            if row.axle > vt.axles {
                return Err(error(
                    row,
                    "axle",
                    row.axle.to_string(),
                    format!("vehicle type {:?} has {} axles", vt.id, vt.axles),
                ));
            }
            let (scrap_mm, new_mm) = (vt.scrap_diameter_m * 1e3, vt.wheel_diameter_m * 1e3);
            if !(scrap_mm..=new_mm + 1.0).contains(&row.diameter_mm) {
                return Err(error(
                    row,
                    "diameter_mm",
                    row.diameter_mm.to_string(),
                    format!(
                        "outside vehicle type {:?}'s scrap and new diameters ({scrap_mm:.1}–\
                         {new_mm:.1} mm)",
                        vt.id
                    ),
                ));
            }
            by_vehicle.entry(v).or_default().push(row);
        }
        let mut vehicles = Vec::with_capacity(by_vehicle.len());
        let mut notes = Vec::new();
        for (v, mut rows) in by_vehicle {
            rows.sort_by_key(|r| (r.date, r.axle, r.side, r.line));
            check_visits(&rows, &error)?;
            let last = rows.last().expect("a vehicle has at least one row");
            let (date, odometer_km) = (last.date, last.odometer_km);
            let mut wheels: BTreeMap<(u32, VehicleSide), &CampaignRow> = BTreeMap::new();
            for row in &rows {
                wheels.insert((row.axle, row.side), row);
            }
            let mut measured = Vec::with_capacity(wheels.len());
            for ((axle, side), row) in wheels {
                check_wheel_file(row, &error)?;
                if row.date < date {
                    notes.push(format!(
                        "{} axle {axle} side {}: latest measurement {} (line {}) is older than \
                         the vehicle's latest campaign {date}: it starts from that profile at \
                         {odometer_km} km",
                        fleet.vehicles[v].id,
                        side.name(),
                        row.date,
                        row.line
                    ));
                }
                measured.push(MeasuredWheel {
                    axle,
                    side,
                    row: (*row).clone(),
                });
            }
            vehicles.push(MeasuredVehicle {
                vehicle: v,
                date,
                odometer_km,
                wheels: measured,
            });
        }
        Ok(MeasuredFleet { vehicles, notes })
    }
}

/// One vehicle's rows in date order: one measurement per wheel and date, one odometer per
/// visit, odometers that do not fall.
fn check_visits(
    rows: &[&CampaignRow],
    error: &dyn Fn(&CampaignRow, &'static str, String, String) -> CampaignError,
) -> Result<(), CampaignError> {
    for pair in rows.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if (a.date, a.axle, a.side) == (b.date, b.axle, b.side) {
            return Err(error(
                b,
                "date",
                b.date.to_string(),
                format!(
                    "axle {} side {} of {} is measured twice on this date (also line {})",
                    b.axle,
                    b.side.name(),
                    b.vehicle,
                    a.line
                ),
            ));
        }
        let same_visit = a.date == b.date;
        if same_visit && (a.odometer_km - b.odometer_km).abs() > SAME_VISIT_ODOMETER_KM {
            return Err(error(
                b,
                "odometer_km",
                b.odometer_km.to_string(),
                format!(
                    "{} on {} reads {} km on line {}: one visit, one odometer (within \
                     {SAME_VISIT_ODOMETER_KM} km)",
                    b.vehicle, b.date, a.odometer_km, a.line
                ),
            ));
        }
        if !same_visit && b.odometer_km < a.odometer_km - SAME_VISIT_ODOMETER_KM {
            return Err(error(
                b,
                "odometer_km",
                b.odometer_km.to_string(),
                format!(
                    "{}'s odometer falls from {} km on {} (line {}) to this on {}",
                    b.vehicle, a.odometer_km, a.date, a.line, b.date
                ),
            ));
        }
    }
    Ok(())
}

/// The row's file exists and reads as a wheel profile.
fn check_wheel_file(
    row: &CampaignRow,
    error: &dyn Fn(&CampaignRow, &'static str, String, String) -> CampaignError,
) -> Result<(), CampaignError> {
    let options = ReadOptions {
        kind: Some(ProfileKind::Wheel),
        ..Default::default()
    };
    if !row.resolved.is_file() {
        return Err(error(
            row,
            "file",
            row.file.clone(),
            format!("no such file ({})", row.resolved.display()),
        ));
    }
    read_profile(&row.resolved, options)
        .map(|_| ())
        .map_err(|e| error(row, "file", row.file.clone(), e.to_string()))
}

/// The base fleet file `base_text` (of the loaded `fleet`) with the measured state: every
/// vehicle one `[[vehicle]]` with every wheel listed, measured wheels from their latest
/// profile and diameter, measured vehicles at their latest odometer; relative paths written
/// relative to `out_dir`. Comments and the other tables are kept as written.
pub fn measured_fleet_toml(
    base_text: &str,
    fleet: &Fleet,
    measured: &MeasuredFleet,
    manifest: &Path,
    out_dir: &Path,
) -> Result<String, String> {
    use toml_edit::{value, Array, ArrayOfTables, DocumentMut, InlineTable, Item, Table};
    let mut doc: DocumentMut = base_text
        .parse()
        .map_err(|e| format!("{}: {e}", fleet.source.display()))?;
    let rebase = |p: &Path| {
        relative_path(p, out_dir)
            .to_string_lossy()
            .replace('\\', "/")
    };
    rebase_key(&mut doc, "vehicle_type", "model", |i| {
        fleet.vehicle_types.get(i).map(|t| rebase(&t.model))
    });
    rebase_key(&mut doc, "wheel_class", "profile", |i| {
        fleet.wheel_classes.get(i).map(|c| rebase(&c.profile))
    });
    doc.remove("vehicle_series");
    doc.remove("vehicle");
    let mut tables = ArrayOfTables::new();
    for (v, vehicle) in fleet.vehicles.iter().enumerate() {
        let state = measured.vehicles.iter().find(|m| m.vehicle == v);
        let mut t = Table::new();
        t.insert("id", value(vehicle.id.as_str()));
        t.insert(
            "vehicle_type",
            value(fleet.vehicle_types[vehicle.vehicle_type].id.as_str()),
        );
        let km = state.map_or(vehicle.odometer_m / 1e3, |s| s.odometer_km);
        t.insert("km", value(km));
        let mut wheels = Array::new();
        for wheel in &vehicle.wheels {
            let mut w = InlineTable::new();
            w.insert("axle", i64::from(wheel.axle).into());
            w.insert("side", wheel.side.name().into());
            let measured_wheel = state.and_then(|s| {
                s.wheels
                    .iter()
                    .find(|m| (m.axle, m.side) == (wheel.axle, wheel.side))
            });
            // The design profile stays the base fleet's (a turning restores it); the
            // measured profile is where the wheel starts.
            match &wheel.initial {
                InitialProfile::Class(c) => {
                    w.insert("class", fleet.wheel_classes[*c].id.as_str().into());
                }
                InitialProfile::File(p) => {
                    w.insert("profile", rebase(p).into());
                }
            }
            match (measured_wheel, &wheel.measured) {
                (Some(m), _) => {
                    w.insert("measured", rebase(&m.row.resolved).into());
                    w.insert("diameter_mm", m.row.diameter_mm.into());
                }
                (None, Some(p)) => {
                    w.insert("measured", rebase(p).into());
                    w.insert("diameter_mm", (wheel.diameter_m * 1e3).into());
                }
                (None, None) => {
                    w.insert("diameter_mm", (wheel.diameter_m * 1e3).into());
                }
            }
            wheels.push(w);
        }
        wheels.set_trailing_comma(true);
        for w in wheels.iter_mut() {
            w.decor_mut().set_prefix("\n    ");
        }
        wheels.set_trailing("\n");
        t.insert("wheels", value(wheels));
        tables.push(t);
    }
    doc.insert("vehicle", Item::ArrayOfTables(tables));
    let dates = measured.vehicles.iter().map(|m| m.date);
    let latest = dates.max().map_or("none".to_string(), |d| d.to_string());
    Ok(format!(
        "# Measured state written by `railwear fleet import` from {} (latest campaign {latest}):\n\
         # every vehicle at its latest odometer, every measured wheel from its latest profile and\n\
         # diameter. Base fleet: {}.\n{}",
        manifest.display(),
        fleet.source.display(),
        doc
    ))
}

/// Sets `array[i].key` to `path(i)` for every table of the array of tables `array` that has
/// the key.
fn rebase_key(
    doc: &mut toml_edit::DocumentMut,
    array: &str,
    key: &str,
    path: impl Fn(usize) -> Option<String>,
) {
    let Some(tables) = doc.get_mut(array).and_then(|i| i.as_array_of_tables_mut()) else {
        return;
    };
    for (i, t) in tables.iter_mut().enumerate() {
        if let (true, Some(p)) = (t.contains_key(key), path(i)) {
            t.insert(key, toml_edit::value(p));
        }
    }
}

/// `target` relative to the folder `from` (both made absolute against the working folder
/// and normalised lexically). Written here: it is one short function (the `pathdiff`
/// crate's whole purpose), and the fleet paths need no symlink resolution.
pub fn relative_path(target: &Path, from: &Path) -> PathBuf {
    let (t, f) = (lexical_absolute(target), lexical_absolute(from));
    let (tc, fc): (Vec<Component>, Vec<Component>) =
        (t.components().collect(), f.components().collect());
    let common = tc.iter().zip(&fc).take_while(|(a, b)| a == b).count();
    if common == 0 {
        // Different roots (Windows drives): no relative form.
        return t;
    }
    let mut out = PathBuf::new();
    for _ in common..fc.len() {
        out.push("..");
    }
    for c in &tc[common..] {
        out.push(c.as_os_str());
    }
    out
}

/// `p` absolute, with `.` dropped and `..` applied to the components before it.
fn lexical_absolute(p: &Path) -> PathBuf {
    let absolute = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut out = PathBuf::new();
    for c in absolute.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}
