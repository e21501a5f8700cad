//! Shard partial files and their merge.
//!
//! A shard (`--shard K/N`) writes its [`PlanResult`] as `partial.json`: a small envelope
//! `{"format": "railwear-partial", "format_version": 1, "result": {…}}` around the result's
//! serde form. `railwear merge` reads the partials of every shard and [`merge_results`]
//! unions them into the result a single run would have given.
//!
//! Exactness: serde_json writes every `f64` with the shortest representation that parses
//! back to the same value (Ryū), and the crate enables serde_json's `float_roundtrip`
//! feature so that parsing is correctly rounded; a partial file therefore gives back every
//! float bit for bit, and a merged report equals the report of one run byte for byte. JSON
//! has no NaN or infinity (serde_json would write `null` and could not read it back), so
//! [`write_partial`] refuses a result holding a non-finite number and names it.
//!
//! Units: those of [`crate::planner::record`] (SI), unchanged.
//!
//! References: U. Adams, "Ryū: fast float-to-string conversion", PLDI 2018 (shortest
//! round-trip output); serde_json's `float_roundtrip` feature documentation (correctly
//! rounded parsing).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::record::{CacheStats, PlanLayout, PlanResult, RunFacts, SampleOutcome, SampleRecord};

/// File name of a shard's partial result inside its output folder.
pub const PARTIAL_FILE_NAME: &str = "partial.json";
/// Value of the envelope's `format` key.
pub const PARTIAL_FORMAT: &str = "railwear-partial";
/// Version of the partial-file layout; bumped whenever [`PlanResult`]'s serde form changes.
pub const PARTIAL_FORMAT_VERSION: u32 = 3;

/// A partial file could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum PartialError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a railwear partial file: {message}")]
    Json { path: PathBuf, message: String },
    #[error("{path}: key \"format\" is {found:?}, expected {PARTIAL_FORMAT:?}")]
    Format { path: PathBuf, found: String },
    #[error(
        "{path}: key \"format_version\" is {found}, this railwear reads version \
         {PARTIAL_FORMAT_VERSION}; re-run the shard with this version"
    )]
    Version { path: PathBuf, found: u32 },
    #[error(
        "{path}: key \"result.layout.samples\" is {found}, more than a plan may have ({})",
        crate::scenario::MAX_SAMPLES
    )]
    TooManySamples { path: PathBuf, found: u32 },
    #[error("{path}: {field} is {value}, which JSON cannot store (only finite numbers)")]
    NonFinite {
        path: PathBuf,
        field: String,
        value: f64,
    },
}

#[derive(Serialize)]
struct EnvelopeOut<'a> {
    format: &'a str,
    format_version: u32,
    result: &'a PlanResult,
}

/// The envelope's keys, read before the result so a wrong version is reported as such.
#[derive(Deserialize)]
struct EnvelopeHead {
    format: String,
    format_version: u32,
}

#[derive(Deserialize)]
struct EnvelopeIn {
    result: PlanResult,
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> PartialError + '_ {
    move |source| PartialError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn json_error(path: &Path, e: serde_json::Error) -> PartialError {
    PartialError::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes `result` to `path` (through a hidden sibling file renamed into place, so a failed
/// write leaves no partial file that looks complete). A shard writes it into its output
/// folder: `write_partial(&out.file(PARTIAL_FILE_NAME), &result)`.
pub fn write_partial(path: &Path, result: &PlanResult) -> Result<(), PartialError> {
    if let Some((field, value)) = first_non_finite(result) {
        return Err(PartialError::NonFinite {
            path: path.to_path_buf(),
            field,
            value,
        });
    }
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or(PARTIAL_FILE_NAME);
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    let written = stream_json(&tmp, result);
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written?;
    std::fs::rename(&tmp, path).map_err(io_error(path))
}

/// Streams the envelope of `result` into a new file at `path` (no full copy in memory).
fn stream_json(path: &Path, result: &PlanResult) -> Result<(), PartialError> {
    use std::io::Write as _;
    let file = std::fs::File::create(path).map_err(io_error(path))?;
    let mut out = std::io::BufWriter::new(file);
    let envelope = EnvelopeOut {
        format: PARTIAL_FORMAT,
        format_version: PARTIAL_FORMAT_VERSION,
        result,
    };
    serde_json::to_writer(&mut out, &envelope).map_err(|e| json_error(path, e))?;
    out.flush().map_err(io_error(path))
}

/// Reads a partial file written by [`write_partial`].
pub fn read_partial(path: &Path) -> Result<PlanResult, PartialError> {
    let text = std::fs::read_to_string(path).map_err(io_error(path))?;
    parse_partial(path, &text)
}

/// Parses the text of a partial file; `path` only names it in errors.
pub fn parse_partial(path: &Path, text: &str) -> Result<PlanResult, PartialError> {
    let head: EnvelopeHead = serde_json::from_str(text).map_err(|e| json_error(path, e))?;
    if head.format != PARTIAL_FORMAT {
        return Err(PartialError::Format {
            path: path.to_path_buf(),
            found: head.format,
        });
    }
    if head.format_version != PARTIAL_FORMAT_VERSION {
        return Err(PartialError::Version {
            path: path.to_path_buf(),
            found: head.format_version,
        });
    }
    let body: EnvelopeIn = serde_json::from_str(text).map_err(|e| json_error(path, e))?;
    // The merge lists every plan sample no shard ran: a claimed count is bounded as a
    // scenario's is, so a forged file cannot ask for a list of 2³² samples.
    let samples = body.result.layout.samples;
    if samples > crate::scenario::MAX_SAMPLES {
        return Err(PartialError::TooManySamples {
            path: path.to_path_buf(),
            found: samples,
        });
    }
    Ok(body.result)
}

/// The first non-finite number of a result, with where it is.
fn first_non_finite(r: &PlanResult) -> Option<(String, f64)> {
    let bad = |v: f64| !v.is_finite();
    let l = &r.layout;
    if bad(l.horizon_days) {
        return Some(("layout.horizon_days".into(), l.horizon_days));
    }
    if let Some((i, &v)) = l.snapshot_days.iter().enumerate().find(|(_, v)| bad(**v)) {
        return Some((format!("layout.snapshot_days[{i}]"), v));
    }
    if bad(r.wall_seconds) {
        return Some(("wall_seconds".into(), r.wall_seconds));
    }
    for v in &l.vehicles {
        if bad(v.initial_diameter_m) {
            let field = format!("vehicle {} initial_diameter_m", v.id);
            return Some((field, v.initial_diameter_m));
        }
    }
    for rail in &l.rails {
        if let Some(v) = rail.min_radius_m.filter(|v| bad(*v)) {
            return Some((format!("rail {} min_radius_m", rail.label), v));
        }
    }
    r.records.iter().find_map(record_non_finite)
}

fn first_bad(values: &[f64]) -> Option<(usize, f64)> {
    values
        .iter()
        .copied()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
}

/// The first non-finite number of one sample's record.
pub(crate) fn record_non_finite(rec: &SampleRecord) -> Option<(String, f64)> {
    let at = |what: String, v: f64| Some((format!("sample {}: {what}", rec.sample), v));
    let inputs = [
        ("friction", rec.inputs.friction),
        ("wear_factor", rec.inputs.wear_factor),
        ("mean_daily_distance_m", rec.inputs.mean_daily_distance_m),
    ];
    if let Some((name, v)) = inputs.iter().find(|(_, v)| !v.is_finite()) {
        return at(format!("inputs.{name}"), *v);
    }
    let SampleOutcome::Done(out) = &rec.outcome else {
        return None;
    };
    for (k, o) in out.wheel_profiles.iter().enumerate() {
        if let Some((i, v)) = first_bad(&o.depth_m) {
            return at(format!("wheel_profiles[{k}].depth_m[{i}]"), v);
        }
    }
    for (k, o) in out.rail_profiles.iter().enumerate() {
        if let Some((i, v)) = first_bad(&o.depth_m) {
            return at(format!("rail_profiles[{k}].depth_m[{i}]"), v);
        }
    }
    for (k, m) in out.wheel_measures.iter().enumerate() {
        let values = [
            ("distance_m", m.distance_m),
            ("distance_since_turning_m", m.distance_since_turning_m),
            ("sh_m", m.sh_m),
            ("sd_m", m.sd_m),
            ("qr_m", m.qr_m),
            ("diameter_m", m.diameter_m),
            ("radius_loss_m", m.radius_loss_m),
        ];
        if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
            return at(format!("wheel_measures[{k}].{name}"), *v);
        }
    }
    for (k, m) in out.rail_measures.iter().enumerate() {
        let values = [
            ("tonnes", m.tonnes),
            ("axle_passages", m.axle_passages),
            ("vertical_wear_m", m.vertical_wear_m),
            ("side_wear_m", m.side_wear_m),
            ("wear_45_m", m.wear_45_m),
            ("worn_area_m2", m.worn_area_m2),
        ];
        if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
            return at(format!("rail_measures[{k}].{name}"), *v);
        }
    }
    for (k, t) in out.time_to_limit.iter().enumerate() {
        if let Some(d) = t.days.filter(|d| !d.is_finite()) {
            return at(format!("time_to_limit[{k}].days"), d);
        }
        if !t.distance_m.is_finite() {
            return at(format!("time_to_limit[{k}].distance_m"), t.distance_m);
        }
    }
    for (k, t) in out.turnings.iter().enumerate() {
        let values = [
            ("day", t.day),
            ("distance_m", t.distance_m),
            ("diameter_loss_m", t.diameter_loss_m),
            ("diameter_after_m", t.diameter_after_m),
            ("volume_removed_m3", t.volume_removed_m3),
        ];
        if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
            return at(format!("turnings[{k}].{name}"), *v);
        }
    }
    None
}

/// Shards could not be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    #[error("nothing to merge: no shard results given")]
    Empty,
    #[error(
        "shards {first} and {second} come from different forecasts: layout field {field} \
         differs ({detail})"
    )]
    LayoutMismatch {
        first: String,
        second: String,
        field: String,
        detail: String,
    },
    #[error("sample {sample} appears twice: in shard {first} and in shard {second}")]
    DuplicateSample {
        sample: u32,
        first: String,
        second: String,
    },
    #[error("shard {shard} holds sample {sample}, but the plan has only {samples} samples")]
    SampleOutOfPlan {
        shard: String,
        sample: u32,
        samples: u32,
    },
}

/// Unions shard results into one: layouts must be equal, a sample may appear in one shard
/// only; records come out sorted by sample index, `not_run` lists every plan sample present
/// in no shard (stopped by `--max-minutes`, or its shard was not merged), the solve counts
/// are those of the steps the merged records read ([`CacheStats::of_records`], what one run
/// of those samples states), wall seconds are summed (the total compute time), and the shard label is
/// `"merged"`.
pub fn merge_results(parts: Vec<PlanResult>) -> Result<PlanResult, MergeError> {
    let first = parts.first().ok_or(MergeError::Empty)?;
    for other in &parts[1..] {
        if let Some((field, detail)) = layout_difference(&first.layout, &other.layout) {
            return Err(MergeError::LayoutMismatch {
                first: first.shard.clone(),
                second: other.shard.clone(),
                field,
                detail,
            });
        }
    }
    let layout = first.layout.clone();
    let mut owner: BTreeMap<u32, String> = BTreeMap::new();
    for part in &parts {
        for rec in &part.records {
            claim(&mut owner, rec.sample, &part.shard, layout.samples)?;
        }
    }
    let mut merged = PlanResult {
        layout,
        shard: "merged".into(),
        records: Vec::with_capacity(owner.len()),
        not_run: Vec::new(),
        cache: Default::default(),
        wall_seconds: 0.0,
        measured_start: first.measured_start,
    };
    for part in parts {
        merged.wall_seconds += part.wall_seconds;
        merged.records.extend(part.records);
    }
    merged.records.sort_by_key(|r| r.sample);
    // The counts of the steps the merged samples read: those a single run states.
    merged.cache = CacheStats::of_records(&merged.records);
    merged.not_run = (0..merged.layout.samples)
        .filter(|s| !owner.contains_key(s))
        .collect();
    Ok(merged)
}

/// Records that `shard` holds `sample`, refusing a second holder or a sample off the plan.
fn claim(
    owner: &mut BTreeMap<u32, String>,
    sample: u32,
    shard: &str,
    samples: u32,
) -> Result<(), MergeError> {
    if sample >= samples {
        return Err(MergeError::SampleOutOfPlan {
            shard: shard.to_string(),
            sample,
            samples,
        });
    }
    if let Some(first) = owner.get(&sample) {
        return Err(MergeError::DuplicateSample {
            sample,
            first: first.clone(),
            second: shard.to_string(),
        });
    }
    owner.insert(sample, shard.to_string());
    Ok(())
}

/// Reading or merging shard partial files failed.
#[derive(Debug, thiserror::Error)]
pub enum ShardFilesError {
    #[error(transparent)]
    Read(#[from] PartialError),
    #[error(transparent)]
    Merge(#[from] MergeError),
}

/// Reads every partial file of `paths` and merges them (what `railwear merge` does).
pub fn read_and_merge(paths: &[PathBuf]) -> Result<PlanResult, ShardFilesError> {
    let parts = paths
        .iter()
        .map(|p| read_partial(p))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(merge_results(parts)?)
}

/// The first layout field in which `a` and `b` differ, with a short description.
pub fn layout_difference(a: &PlanLayout, b: &PlanLayout) -> Option<(String, String)> {
    let scalar = |name: &str, x: String, y: String| {
        (x != y).then(|| (name.to_string(), format!("{x} vs {y}")))
    };
    scalar(
        "scenario",
        format!("{:?}", a.scenario),
        format!("{:?}", b.scenario),
    )
    .or_else(|| {
        scalar(
            "scenario_file",
            format!("{:?}", a.scenario_file),
            format!("{:?}", b.scenario_file),
        )
    })
    .or_else(|| scalar("seed", a.seed.to_string(), b.seed.to_string()))
    .or_else(|| scalar("samples", a.samples.to_string(), b.samples.to_string()))
    .or_else(|| {
        scalar(
            "horizon_days",
            format!("{:?}", a.horizon_days),
            format!("{:?}", b.horizon_days),
        )
    })
    .or_else(|| {
        list("snapshot_days", &a.snapshot_days, &b.snapshot_days, |v| {
            v.to_string()
        })
    })
    .or_else(|| {
        list("wheel_classes", &a.wheel_classes, &b.wheel_classes, |c| {
            c.label.clone()
        })
    })
    .or_else(|| list("rails", &a.rails, &b.rails, |r| r.label.clone()))
    .or_else(|| list("vehicles", &a.vehicles, &b.vehicles, |v| v.id.clone()))
    .or_else(|| {
        (a.facts != b.facts).then(|| {
            let settings = |f: &RunFacts| format!("{} / {} / {}", f.wear_law, f.step, f.smoothing);
            (
                "facts".to_string(),
                format!("{} vs {}", settings(&a.facts), settings(&b.facts)),
            )
        })
    })
}

/// Where two lists differ: their lengths, or the first differing element (named by `name`).
fn list<T: PartialEq>(
    field: &str,
    a: &[T],
    b: &[T],
    name: impl Fn(&T) -> String,
) -> Option<(String, String)> {
    if a.len() != b.len() {
        return Some((
            field.to_string(),
            format!("{} vs {} entries", a.len(), b.len()),
        ));
    }
    let i = a.iter().zip(b).position(|(x, y)| x != y)?;
    let (na, nb) = (name(&a[i]), name(&b[i]));
    let detail = if na == nb {
        format!("entry {na} has different contents")
    } else {
        format!("{na} vs {nb}")
    };
    Some((format!("{field}[{i}]"), detail))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::record::{
        CacheStats, SampledInputs, SolveCounts, TrajectoryKey, TrajectoryRead,
    };

    fn layout() -> PlanLayout {
        PlanLayout {
            scenario: "s".into(),
            scenario_file: "s.toml".into(),
            seed: 7,
            samples: 4,
            horizon_days: 100.0,
            snapshot_days: vec![0.0, 100.0],
            wheel_classes: vec![],
            rails: vec![],
            vehicles: vec![],
            facts: RunFacts {
                wear_law: "T-gamma".into(),
                ..Default::default()
            },
        }
    }

    fn record(sample: u32, friction: f64) -> SampleRecord {
        SampleRecord {
            sample,
            inputs: SampledInputs {
                friction_state: "dry".into(),
                friction,
                wear_factor: 1.0,
                irregularity_realisation: None,
                mean_daily_distance_m: 400e3,
            },
            outcome: SampleOutcome::Done(Default::default()),
            // Every sample reads one shared trajectory, sample s as far as its step s, up to
            // which 3 (s + 1) solves were made.
            reads: vec![TrajectoryRead {
                trajectory: TrajectoryKey::Wheel {
                    set: 0,
                    load_state: 0,
                },
                step: sample,
                counts: SolveCounts {
                    evaluations: 3 * (u64::from(sample) + 1),
                    ..Default::default()
                },
            }],
        }
    }

    fn result(shard: &str, samples: &[u32]) -> PlanResult {
        PlanResult {
            layout: layout(),
            shard: shard.into(),
            records: samples
                .iter()
                .map(|&s| record(s, 0.1 + 0.1 * s as f64))
                .collect(),
            not_run: vec![],
            cache: CacheStats {
                requests: 10,
                computed: 3,
                ..Default::default()
            },
            wall_seconds: 1.5,
            measured_start: Default::default(),
        }
    }

    #[test]
    fn awkward_floats_round_trip_exactly() {
        // Values whose shortest decimal form has 17 digits, subnormals and extremes.
        let mut r = result("1/1", &[0]);
        let awkward = [
            0.1 + 0.2,
            1.0 / 3.0,
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
            -2.2250738585072014e-308,
            9007199254740993.0,
        ];
        r.layout.snapshot_days = awkward.to_vec();
        let dir = std::env::temp_dir().join(format!("railwear-partial-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(PARTIAL_FILE_NAME);
        write_partial(&path, &r).unwrap();
        let back = read_partial(&path).unwrap();
        for (a, b) in awkward.iter().zip(&back.layout.snapshot_days) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(back, r);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn non_finite_values_and_wrong_versions_are_refused_by_name() {
        let mut r = result("1/1", &[0]);
        r.records[0].inputs.wear_factor = f64::NAN;
        let err = write_partial(Path::new("/nonexistent/partial.json"), &r).unwrap_err();
        assert!(
            err.to_string().contains("sample 0: inputs.wear_factor"),
            "{err}"
        );
        let text = r#"{"format": "railwear-partial", "format_version": 99, "result": {}}"#;
        let err = parse_partial(Path::new("x/partial.json"), text).unwrap_err();
        assert!(
            matches!(err, PartialError::Version { found: 99, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("x/partial.json"));
        let err = parse_partial(Path::new("y.json"), "{").unwrap_err();
        assert!(err.to_string().starts_with("y.json"), "{err}");
    }

    #[test]
    fn merge_unions_sorts_and_lists_missing_samples() {
        let merged = merge_results(vec![result("2/2", &[3, 1]), result("1/2", &[0])]).unwrap();
        let samples: Vec<u32> = merged.records.iter().map(|r| r.sample).collect();
        assert_eq!(samples, vec![0, 1, 3]);
        assert_eq!(merged.not_run, vec![2]);
        // The counts are those of the farthest read (sample 3's: 3 × 4 = 12 solves), not the
        // shards' sums; each of the 3 samples alone would have made them: 36 requests.
        assert_eq!(merged.cache.computed, 12);
        assert_eq!(merged.cache.requests, 36);
        assert_eq!(merged.shard, "merged");
        assert!(matches!(merge_results(vec![]), Err(MergeError::Empty)));
        let err = merge_results(vec![result("1/2", &[7])]).unwrap_err();
        assert!(matches!(err, MergeError::SampleOutOfPlan { sample: 7, .. }));
    }

    #[test]
    fn reading_and_merging_files_names_a_missing_file() {
        let dir = std::env::temp_dir().join(format!("railwear-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.json"), dir.join("b.json"));
        write_partial(&a, &result("1/2", &[0, 2])).unwrap();
        write_partial(&b, &result("2/2", &[1, 3])).unwrap();
        let merged = read_and_merge(&[a.clone(), b]).unwrap();
        assert_eq!(merged.records.len(), 4);
        assert!(merged.not_run.is_empty());
        let missing = dir.join("missing.json");
        let err = read_and_merge(&[a, missing.clone()])
            .unwrap_err()
            .to_string();
        assert!(err.contains(&missing.display().to_string()), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
