//! Checkpoints of a resumable run (issue 20): each finished sample's record is written to
//! disk as soon as it is done, so that a run killed at any moment (SIGKILL, a lost node, a
//! pre-empted job) can be continued with `railwear run … --resume`.
//!
//! A checkpoint folder (the run's staging folder, see [`crate::report::output`]) holds
//!
//! * `checkpoint.json`: what the finished samples belong to — the railwear version, a hash
//!   of the scenario file's bytes, the shard and the plan's layout. A resumed run refuses
//!   records of another plan, naming the field that differs;
//! * `samples/sample-NNNNNN.json`: one record per finished sample, in the same exact JSON
//!   as a shard's `partial.json` (floats written shortest-round-trip and parsed correctly
//!   rounded, so a record read back is the record written, bit for bit). Each file is
//!   written under a temporary name and renamed into place: a kill leaves either the whole
//!   record or none.
//!
//! The scenario hash covers the scenario file itself; the files it names (network, fleet,
//! profiles) are covered by the layout, which lists every wheel class, rail and vehicle and
//! the run's settings ([`PlanLayout`]), not byte for byte.
//!
//! References: Fowler–Noll–Vo hash FNV-1a, 64 bit (offset basis 14695981039346656037,
//! prime 1099511628211; IETF draft-eastlake-fnv), written by hand: std's `DefaultHasher` is
//! not stable across Rust releases, and a checkpoint may be resumed by another build.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::partial::{layout_difference, record_non_finite};
use super::record::{PlanLayout, SampleRecord};

/// The manifest's file name inside a checkpoint folder.
pub const MANIFEST_FILE: &str = "checkpoint.json";
/// The folder of the finished samples' records inside a checkpoint folder.
pub const SAMPLES_DIR: &str = "samples";
const MANIFEST_FORMAT: &str = "railwear-checkpoint";
const SAMPLE_FORMAT: &str = "railwear-sample";
/// Version of the checkpoint files; bumped whenever [`SampleRecord`]'s serde form changes.
pub const CHECKPOINT_FORMAT_VERSION: u32 = 1;
/// Most sample files a checkpoint folder may hold (the planner's own bound on samples).
const MAX_SAMPLE_FILES: usize = 1_000_000;

/// A checkpoint could not be written, read, or does not fit the run.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a railwear checkpoint file: {message}")]
    Json { path: PathBuf, message: String },
    #[error("{path}: key \"{key}\" is {found}, expected {expected}")]
    Mismatch {
        path: PathBuf,
        key: String,
        found: String,
        expected: String,
    },
    #[error("{path}: {field} is {value}, which JSON cannot store (only finite numbers)")]
    NonFinite {
        path: PathBuf,
        field: String,
        value: f64,
    },
    #[error("{path}: more than {MAX_SAMPLE_FILES} sample files")]
    TooMany { path: PathBuf },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CheckpointError + '_ {
    move |source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn json(path: &Path, e: serde_json::Error) -> CheckpointError {
    CheckpointError::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// What the finished samples of a checkpoint belong to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    pub format_version: u32,
    pub railwear_version: String,
    /// FNV-1a 64 of the scenario file's bytes, hexadecimal.
    pub scenario_hash: String,
    /// The shard ("K/N"; "1/1" for a whole run).
    pub shard: String,
    pub layout: PlanLayout,
}

impl Manifest {
    /// The manifest of a run of the scenario file `scenario_bytes`, shard `shard`, layout
    /// `layout`, by this railwear.
    pub fn new(scenario_bytes: &[u8], shard: &str, layout: &PlanLayout) -> Self {
        Manifest {
            format: MANIFEST_FORMAT.into(),
            format_version: CHECKPOINT_FORMAT_VERSION,
            railwear_version: env!("CARGO_PKG_VERSION").into(),
            scenario_hash: format!("{:016x}", fnv1a64(scenario_bytes)),
            shard: shard.into(),
            layout: layout.clone(),
        }
    }

    /// The first key in which `found` (read from `path`) differs from `self`.
    fn mismatch(&self, path: &Path, found: &Manifest) -> Option<CheckpointError> {
        let differ = |key: &str, found: &str, expected: &str| {
            (found != expected).then(|| CheckpointError::Mismatch {
                path: path.to_path_buf(),
                key: key.into(),
                found: found.into(),
                expected: expected.into(),
            })
        };
        differ("format", &found.format, &self.format)
            .or_else(|| {
                let (f, e) = (found.format_version, self.format_version);
                differ("format_version", &f.to_string(), &e.to_string())
            })
            .or_else(|| {
                let (f, e) = (&found.railwear_version, &self.railwear_version);
                differ("railwear_version", f, e)
            })
            .or_else(|| differ("scenario_hash", &found.scenario_hash, &self.scenario_hash))
            .or_else(|| differ("shard", &found.shard, &self.shard))
            .or_else(|| {
                layout_difference(&found.layout, &self.layout).map(|(field, detail)| {
                    CheckpointError::Mismatch {
                        path: path.to_path_buf(),
                        key: format!("layout.{field}"),
                        found: detail,
                        expected: "the same as this run's".into(),
                    }
                })
            })
    }
}

/// FNV-1a, 64 bit (see the module docs).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET_BASIS: u64 = 14_695_981_039_346_656_037;
    const PRIME: u64 = 1_099_511_628_211;
    bytes
        .iter()
        .fold(OFFSET_BASIS, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// Writes `bytes` to `path` through a temporary sibling renamed into place.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CheckpointError> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&tmp, bytes).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Keeps the run's manifest in `dir`: writes it when there is none, else checks that the
/// one there is the same run's (a resumed run of another plan is refused by key).
pub fn adopt_manifest(dir: &Path, manifest: &Manifest) -> Result<(), CheckpointError> {
    let path = dir.join(MANIFEST_FILE);
    match std::fs::read_to_string(&path) {
        Ok(text) => {
            let found: Manifest = serde_json::from_str(&text).map_err(|e| json(&path, e))?;
            match manifest.mismatch(&path, &found) {
                Some(e) => Err(e),
                None => Ok(()),
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let text = serde_json::to_vec(manifest).map_err(|e| json(&path, e))?;
            write_atomically(&path, &text)
        }
        Err(e) => Err(io(&path)(e)),
    }
}

#[derive(Serialize)]
struct SampleOut<'a> {
    format: &'a str,
    format_version: u32,
    record: &'a SampleRecord,
}

#[derive(Deserialize)]
struct SampleIn {
    format: String,
    format_version: u32,
    record: SampleRecord,
}

fn sample_file(dir: &Path, sample: u32) -> PathBuf {
    dir.join(SAMPLES_DIR)
        .join(format!("sample-{sample:06}.json"))
}

/// Writes one finished sample's record into the checkpoint folder `dir`.
pub fn write_sample(dir: &Path, record: &SampleRecord) -> Result<(), CheckpointError> {
    let path = sample_file(dir, record.sample);
    if let Some((field, value)) = record_non_finite(record) {
        return Err(CheckpointError::NonFinite { path, field, value });
    }
    let folder = dir.join(SAMPLES_DIR);
    std::fs::create_dir_all(&folder).map_err(io(&folder))?;
    let envelope = SampleOut {
        format: SAMPLE_FORMAT,
        format_version: CHECKPOINT_FORMAT_VERSION,
        record,
    };
    let text = serde_json::to_vec(&envelope).map_err(|e| json(&path, e))?;
    write_atomically(&path, &text)
}

/// The finished samples' records of the checkpoint folder `dir`, in sample order (none when
/// it has no samples folder). Temporary files of a write cut off by a kill are ignored.
pub fn read_samples(dir: &Path) -> Result<Vec<SampleRecord>, CheckpointError> {
    let folder = dir.join(SAMPLES_DIR);
    let entries = match std::fs::read_dir(&folder) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(&folder)(e)),
    };
    let mut records = Vec::new();
    for entry in entries {
        let path = entry.map_err(io(&folder))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if !is_sample_file(name) {
            continue;
        }
        if records.len() >= MAX_SAMPLE_FILES {
            return Err(CheckpointError::TooMany { path: folder });
        }
        records.push(read_sample(&path)?);
    }
    records.sort_by_key(|r: &SampleRecord| r.sample);
    Ok(records)
}

/// Number of finished samples' records in `dir` (0 when it has no samples folder).
pub fn count_samples(dir: &Path) -> usize {
    std::fs::read_dir(dir.join(SAMPLES_DIR)).map_or(0, |entries| {
        entries
            .filter_map(Result::ok)
            .filter(|e| is_sample_file(&e.file_name().to_string_lossy()))
            .count()
    })
}

/// Whether a file of the samples folder is a finished sample's record: a `.json` file that
/// is not a hidden temporary one (records are written to `.NAME.tmp` and renamed).
fn is_sample_file(name: &str) -> bool {
    !name.starts_with('.') && name.ends_with(".json")
}

fn read_sample(path: &Path) -> Result<SampleRecord, CheckpointError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let parsed: SampleIn = serde_json::from_str(&text).map_err(|e| json(path, e))?;
    let mismatch = |key: &str, found: String, expected: String| CheckpointError::Mismatch {
        path: path.to_path_buf(),
        key: key.into(),
        found,
        expected,
    };
    if parsed.format != SAMPLE_FORMAT {
        return Err(mismatch("format", parsed.format, SAMPLE_FORMAT.into()));
    }
    if parsed.format_version != CHECKPOINT_FORMAT_VERSION {
        let (f, e) = (parsed.format_version, CHECKPOINT_FORMAT_VERSION);
        return Err(mismatch("format_version", f.to_string(), e.to_string()));
    }
    let stem = format!("sample-{:06}.json", parsed.record.sample);
    if path.file_name().and_then(|n| n.to_str()) != Some(stem.as_str()) {
        let n = parsed.record.sample;
        return Err(mismatch(
            "record.sample",
            n.to_string(),
            "the file's number".into(),
        ));
    }
    Ok(parsed.record)
}

/// Removes the checkpoint files of `dir` (a finished run's folder keeps only its report).
pub fn remove_checkpoint(dir: &Path) -> Result<(), CheckpointError> {
    let folder = dir.join(SAMPLES_DIR);
    if folder.exists() {
        std::fs::remove_dir_all(&folder).map_err(io(&folder))?;
    }
    let manifest = dir.join(MANIFEST_FILE);
    if manifest.exists() {
        std::fs::remove_file(&manifest).map_err(io(&manifest))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a 64 test vectors of the FNV reference (draft-eastlake-fnv, appendix): the empty
    /// string and "a", "foobar".
    #[test]
    fn fnv1a64_gives_the_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }
}
