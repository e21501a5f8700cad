//! Reading and writing profile files.
//!
//! | format | extensions | file axes (as the format defines them) |
//! |---|---|---|
//! | two-column text | `.csv`, `.txt`, `.dat` | y, z in mm; `,`, `;`, tab or blanks between; `#`
//! comments; one optional header line. Axes as railwear writes them (y to the field side, z up); a
//! flipped or mirrored file is detected and corrected (see [`crate::profile::clean`]) | | SIMPACK |
//! `.prw` (wheel), `.prr` (rail) | `header`/`spline`/`point` blocks; `units.len.f` (file units per
//! m), `mirror.y`, `mirror.z`, `inversion` applied; after them y points to the field side and z
//! **down** (CONTACT's canonical form) | | MiniProf | `.whl` (wheel), `.ban` (rail) | `Key=Value`
//! header, blank line, columns per `ColumnDef` (X and Y used). Wheel: X from the flange back
//! towards the field side, Y towards the flange tip (down). Rail: X towards the gauge side, Y up |
//! | MiniProf legacy ASCII | any of the above, recognised by its first line (`#MINIWHEELPROF`,
//! `#MINIRAILPROF`, `MINIPROF <version>`) | free-text header, the instrument's `(Sd/Sh/qR)` line
//! (noted, never used), then `x z` pairs; axes as MiniProf's ([`miniprof_legacy`]) |
//!
//! Every error names the file and the line. The writer emits the internal frame in mm.

mod miniprof;
pub mod miniprof_legacy;
mod simpack;
mod text;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::clean::{clean_points, CleanError, CleaningReport, FileAxes, FileFrame, WheelOrigin};
use super::curve::{Profile, ProfileKind, ProfilePoint};
use super::error::ProfileFileError;
use super::MM;

/// Points as parsed from a file, before any conversion: file units and axes, with the line
/// each came from (1-based).
#[derive(Debug, Clone, Default)]
pub(crate) struct RawPoints {
    pub points: Vec<(f64, f64)>,
    pub lines: Vec<usize>,
    /// Kind stated inside the file, with the line that states it.
    pub declared_kind: Option<(ProfileKind, usize)>,
    /// What the parser saw and did not apply (reported with the cleaning).
    pub notes: Vec<String>,
}

/// The file formats railwear reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileFormat {
    Text,
    Simpack,
    MiniProf,
    /// MiniProf's legacy ASCII export, recognised by its content.
    MiniProfLegacy,
}

impl ProfileFormat {
    /// Format and implied kind from the file extension.
    pub fn from_path(path: &Path) -> Result<(Self, Option<ProfileKind>), ProfileFileError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        Ok(match ext.as_str() {
            "csv" | "txt" | "dat" => (ProfileFormat::Text, None),
            "prw" => (ProfileFormat::Simpack, Some(ProfileKind::Wheel)),
            "prr" => (ProfileFormat::Simpack, Some(ProfileKind::Rail)),
            "whl" => (ProfileFormat::MiniProf, Some(ProfileKind::Wheel)),
            "ban" => (ProfileFormat::MiniProf, Some(ProfileKind::Rail)),
            _ => {
                return Err(ProfileFileError::UnknownFormat {
                    path: path.to_path_buf(),
                    extension: ext,
                })
            }
        })
    }
}

/// How to read a profile file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadOptions {
    /// Wheel or rail; `None` takes it from the file (extension, SIMPACK `type`, railwear CSV
    /// comment) or, for bare text files, from the lateral extent.
    pub kind: Option<ProfileKind>,
    pub wheel_origin: WheelOrigin,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            kind: None,
            wheel_origin: WheelOrigin::Detect,
        }
    }
}

/// A profile read from a file, with what cleaning did to it.
#[derive(Debug, Clone)]
pub struct ReadProfile {
    pub profile: Profile,
    pub report: CleaningReport,
    pub format: ProfileFormat,
    /// How file coordinates map to the internal frame.
    pub frame: FileFrame,
}

impl ReadProfile {
    /// Internal point (m) → the file's own coordinates (mm), for reporting.
    pub fn to_file_mm(&self, p: nalgebra::Vector2<f64>) -> (f64, f64) {
        self.frame.to_file_mm(p)
    }
}

/// Reads any supported profile file.
pub fn read_profile(path: &Path, options: ReadOptions) -> Result<ReadProfile, ProfileFileError> {
    let (format, ext_kind) = ProfileFormat::from_path(path)?;
    let content = std::fs::read_to_string(path).map_err(|source| ProfileFileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_profile_str(path, &content, format, ext_kind, options)
}

/// Profiles read once per file and kind: a run that names the same file for many wheels,
/// rails or cells reads and cleans it once. A second request returns a copy of the first
/// read (the same bits).
#[derive(Debug, Default)]
pub struct ProfileCache(HashMap<(PathBuf, ProfileKind), Profile>);

impl ProfileCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// The profile of `path` read as `kind` (the file's own errors on the first read).
    pub fn get(&mut self, path: &Path, kind: ProfileKind) -> Result<Profile, ProfileFileError> {
        let key = (path.to_path_buf(), kind);
        if let Some(p) = self.0.get(&key) {
            return Ok(p.clone());
        }
        let options = ReadOptions {
            kind: Some(kind),
            ..Default::default()
        };
        let p = read_profile(path, options)?.profile;
        self.0.insert(key, p.clone());
        Ok(p)
    }
}

/// Reads profile text already in memory; `path` only names it in messages.
pub fn read_profile_str(
    path: &Path,
    content: &str,
    format: ProfileFormat,
    ext_kind: Option<ProfileKind>,
    options: ReadOptions,
) -> Result<ReadProfile, ProfileFileError> {
    let legacy = miniprof_legacy::signature(content);
    let format = if legacy.is_some() {
        ProfileFormat::MiniProfLegacy
    } else {
        format
    };
    let (raw, axes) = match format {
        ProfileFormat::Text => text::parse(path, content)?,
        ProfileFormat::Simpack => simpack::parse(path, content)?,
        ProfileFormat::MiniProf => {
            let kind = options.kind.or(ext_kind).unwrap_or(ProfileKind::Rail);
            miniprof::parse(path, content, kind)?
        }
        ProfileFormat::MiniProfLegacy => {
            let declared = legacy.flatten();
            match options.kind.or(declared).or(ext_kind) {
                Some(kind) => miniprof_legacy::parse(path, content, kind, declared)?,
                None => {
                    // `MINIPROF <version>` in a file whose name does not say: the kind
                    // from the lateral extent, as for a bare text file.
                    let (raw, axes) =
                        miniprof_legacy::parse(path, content, ProfileKind::Wheel, declared)?;
                    if extent_mm(&raw, axes) > WHEEL_MIN_EXTENT_MM {
                        (raw, axes)
                    } else {
                        miniprof_legacy::parse(path, content, ProfileKind::Rail, declared)?
                    }
                }
            }
        }
    };
    if raw.points.is_empty() {
        return Err(ProfileFileError::Empty {
            path: path.to_path_buf(),
        });
    }
    let mut report_notes = Vec::new();
    let kind = resolve_kind(path, &raw, options.kind, ext_kind, axes, &mut report_notes)?;
    let (profile, mut report, frame) = clean_points(kind, &raw.points, axes, options.wheel_origin)
        .map_err(|e| clean_error(path, &raw, e))?;
    report.notes.extend(raw.notes.iter().cloned());
    report.notes.extend(report_notes);
    Ok(ReadProfile {
        profile,
        report,
        format,
        frame,
    })
}

/// Lateral extent (mm) above which a bare text profile is taken to be a wheel: wheel
/// profiles span ≈ 130–145 mm, rail heads ≤ 80 mm.
const WHEEL_MIN_EXTENT_MM: f64 = 100.0;

fn resolve_kind(
    path: &Path,
    raw: &RawPoints,
    requested: Option<ProfileKind>,
    ext_kind: Option<ProfileKind>,
    axes: FileAxes,
    notes: &mut Vec<String>,
) -> Result<ProfileKind, ProfileFileError> {
    if let (Some(req), Some((declared, line))) = (requested, raw.declared_kind) {
        if req != declared {
            return Err(ProfileFileError::Syntax {
                path: path.to_path_buf(),
                line,
                message: format!(
                    "the file declares a {declared} profile but a {req} was asked for"
                ),
            });
        }
    }
    if let Some(kind) = requested.or(raw.declared_kind.map(|d| d.0)).or(ext_kind) {
        return Ok(kind);
    }
    let extent_mm = extent_mm(raw, axes);
    let kind = if extent_mm > WHEEL_MIN_EXTENT_MM {
        ProfileKind::Wheel
    } else {
        ProfileKind::Rail
    };
    notes.push(format!(
        "taken as a {kind} profile from its lateral extent ({extent_mm:.1} mm); pass --kind to \
            override"
    ));
    Ok(kind)
}

/// Lateral extent of the raw points, mm.
fn extent_mm(raw: &RawPoints, axes: FileAxes) -> f64 {
    let (lo, hi) = raw
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    (hi - lo) * axes.to_metres / MM
}

fn clean_error(path: &Path, raw: &RawPoints, e: CleanError) -> ProfileFileError {
    let line_of = |i: usize| raw.lines.get(i).copied().unwrap_or(0);
    match e {
        CleanError::Orientation { point, reason } => ProfileFileError::Orientation {
            path: path.to_path_buf(),
            line: line_of(point),
            reason,
        },
        CleanError::Geometry { point, source } => ProfileFileError::Geometry {
            path: path.to_path_buf(),
            line: line_of(point),
            source,
        },
    }
}

/// Writes a profile as railwear CSV: a comment naming the kind and frame, a header, and the
/// points in the internal frame in mm.
pub fn write_csv(path: &Path, profile: &Profile, comment: &str) -> Result<(), ProfileFileError> {
    let text = to_csv_string(profile, comment);
    write_atomically(path, text.as_bytes())
}

/// The CSV text [`write_csv`] writes.
pub fn to_csv_string(profile: &Profile, comment: &str) -> String {
    use std::fmt::Write;
    let mut out = String::with_capacity(profile.len() * 24 + 200);
    let _ = writeln!(out, "# railwear profile: kind={}", profile.kind());
    let _ = writeln!(
        out,
        "# frame: y to the field side, z up, mm; wheel origin at the tread datum"
    );
    for line in comment.lines() {
        let _ = writeln!(out, "# {line}");
    }
    out.push_str("y_mm,z_mm\n");
    for p in profile.points() {
        let _ = writeln!(out, "{:.6},{:.6}", p.y_m() / MM, p.z_m() / MM);
    }
    out
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a half-written file and a failed write leaves the old file intact.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ProfileFileError> {
    let io_err = |source| ProfileFileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let tmp: PathBuf = {
        let mut name = path.file_name().unwrap_or_default().to_os_string();
        name.push(".tmp");
        path.with_file_name(name)
    };
    std::fs::write(&tmp, bytes).map_err(io_err)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(e)
    })
}
