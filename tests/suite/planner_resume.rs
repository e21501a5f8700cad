//! Resumable runs (issue 20): a run killed at random moments (SIGKILL) and resumed each
//! time, and a run stopped by SIGTERM and resumed, give the uninterrupted run's bytes in
//! every file; the library's resume (finished records given back) gives the uninterrupted
//! result itself; leftover staging folders are refused, named, taken over or removed.
//!
//! The independent reference is the uninterrupted run of the same command: a resumed run
//! must not differ from it in a single byte (no tolerance: the planner is deterministic).
//! Scenario: the planner test scenario (two coaches, 6 days), 6 samples on one thread, with
//! `--max-minutes` set high so that the samples extend the shared trajectories themselves
//! (no parallel pre-extension): the first sample finishes about half way through the run,
//! the others near its end, so a kill or a signal can land between finished samples.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

use railwear::planner::engine::{plan, plan_with, PlanOptions, RunHooks};
use railwear::planner::Shard;
use railwear::report::output::{OutputDir, OutputError, Resumed};
use railwear::scenario::Scenario;
use rand::{Rng, SeedableRng};

const SAMPLES: &str = "6";

fn scenario_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner/scenario.toml")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run_command(out: &Path, resume: bool) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_railwear"));
    c.arg("run")
        .arg(scenario_path())
        .args([
            "--samples",
            SAMPLES,
            "--threads",
            "1",
            "--max-minutes",
            "1000",
        ])
        .args(["--quiet", "--out"])
        .arg(out);
    if resume {
        c.arg("--resume");
    }
    c
}

/// Every file under `dir`, by path relative to it.
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(base: &Path, dir: &Path, files: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, files);
            } else {
                let rel = p.strip_prefix(base).unwrap().to_string_lossy().into_owned();
                files.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut files = BTreeMap::new();
    walk(dir, dir, &mut files);
    files
}

fn assert_same_tree(reference: &Path, got: &Path) {
    let (a, b) = (tree(reference), tree(got));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "file lists differ"
    );
    for (name, bytes) in &a {
        assert!(
            bytes == &b[name],
            "{name} differs from the uninterrupted run"
        );
    }
}

/// The staging folder a run of `out` writes (the only one beside it), if there is one.
fn staging_of(out: &Path) -> Option<PathBuf> {
    let prefix = format!(".{}.partial-", out.file_name()?.to_str()?);
    std::fs::read_dir(out.parent()?)
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&prefix))
        })
}

fn finished_in(dir: &Path) -> usize {
    railwear::planner::checkpoint::count_samples(dir)
}

/// Waits until the child has finished `samples` samples (or has ended); false if it ended.
fn wait_for_samples(child: &mut Child, out: &Path, samples: usize) -> bool {
    let until = Instant::now() + Duration::from_secs(600);
    while Instant::now() < until {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        if staging_of(out).is_some_and(|s| finished_in(&s) >= samples) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("no progress within 600 s");
}

#[test]
fn killed_three_times_at_random_moments_and_resumed_gives_the_uninterrupted_bytes() {
    let dir = scratch("kill");
    let reference = dir.join("reference");
    let started = Instant::now();
    let status = run_command(&reference, false).status().unwrap();
    assert!(status.success());
    let whole = started.elapsed();
    // The reference keeps no checkpoint files: a finished run's folder is its report.
    assert!(!reference.join("samples").exists());
    assert!(!reference.join("checkpoint.json").exists());

    // Kill moments: (1) at a random time in the first 40 % of a run (before any sample
    // finished: the resume starts over); (2) a random 0–300 ms after the first finished
    // sample (of the 7 s or so before the next ones); (3) at a random time 5–30 % of a run
    // into the resumed run, which continues from the kept sample (or when it has finished
    // one more sample, if that comes first).
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20_261_222);
    let out = dir.join("resumed");
    let mut kept = Vec::new();
    for kill in 0..3 {
        let mut child = run_command(&out, true).spawn().unwrap();
        match kill {
            1 => {
                assert!(
                    wait_for_samples(&mut child, &out, 1),
                    "ended before the kill"
                );
                std::thread::sleep(Duration::from_millis(rng.random_range(0..300)));
            }
            _ => {
                let range = if kill == 0 { 0.02..0.4 } else { 0.05..0.3 };
                // Or, in the resumed run, as soon as it finished a sample beyond those kept:
                // the reference's time is measured on a machine that may be busier than
                // during the resumed run, which then gets that far sooner.
                let deadline = Instant::now() + whole.mul_f64(rng.random_range(range));
                let more = kept.last().map_or(usize::MAX, |&k| k + 1);
                while Instant::now() < deadline
                    && staging_of(&out).is_none_or(|s| finished_in(&s) < more)
                {
                    std::thread::sleep(Duration::from_millis(5));
                }
            }
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "run {kill} ended first"
        );
        child.kill().unwrap(); // SIGKILL
        let status = child.wait().unwrap();
        assert!(!status.success());
        assert!(!out.exists(), "a killed run leaves no output folder");
        kept.push(staging_of(&out).map_or(0, |s| finished_in(&s)));
    }
    assert!(
        kept[1] >= 1 && kept[2] >= 1,
        "samples kept after each kill: {kept:?}"
    );
    let status = run_command(&out, true).status().unwrap();
    assert!(status.success());
    assert!(
        staging_of(&out).is_none(),
        "the staging folder was taken over"
    );
    assert_same_tree(&reference, &out);
    // Resuming a finished run is refused by name.
    let again = run_command(&out, true).output().unwrap();
    assert!(!again.status.success());
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("nothing to resume"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_run_stopped_by_sigterm_reports_what_ran_and_resumes_to_the_uninterrupted_bytes() {
    let dir = scratch("term");
    let reference = dir.join("reference");
    assert!(run_command(&reference, false).status().unwrap().success());
    let out = dir.join("stopped");
    let mut child = run_command(&out, false).spawn().unwrap();
    assert!(
        wait_for_samples(&mut child, &out, 1),
        "ended before SIGTERM"
    );
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .unwrap()
        .success());
    let status = child.wait().unwrap();
    assert!(!status.success(), "a stopped run exits non-zero");
    // What finished is kept and reported; the samples not run are listed.
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("Not run ("), "{summary}");
    assert!(out.join("checkpoint.json").is_file());
    assert!(finished_in(&out) >= 1);
    assert!(
        finished_in(&out) < 6,
        "the samples after the one in progress did not run"
    );
    // A new run without --resume is refused (nothing is lost by accident).
    let refused = run_command(&out, false).output().unwrap();
    assert!(!refused.status.success());
    let status = run_command(&out, true).status().unwrap();
    assert!(status.success());
    assert_same_tree(&reference, &out);
    std::fs::remove_dir_all(&dir).ok();
}

fn options() -> PlanOptions {
    PlanOptions {
        samples: 3,
        seed: 7,
        threads: Some(2),
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: Default::default(),
    }
}

/// The library's resume: the uninterrupted result's record of sample 1 given back as
/// finished, the other two run — the same records and the same solve counts.
#[test]
fn a_resumed_plan_equals_the_uninterrupted_one() {
    let s = Scenario::load(&scenario_path()).unwrap();
    let whole = plan(&s, &options()).unwrap();
    let kept = std::sync::Mutex::new(Vec::new());
    let keep = |r: &railwear::planner::record::SampleRecord| {
        kept.lock().unwrap().push(r.sample);
        Ok(())
    };
    let hooks = RunHooks {
        finished: vec![whole.records[1].clone()],
        on_sample: Some(&keep),
        ..Default::default()
    };
    let resumed = plan_with(&s, &options(), &hooks).unwrap();
    let mut ran = kept.into_inner().unwrap();
    ran.sort();
    assert_eq!(ran, vec![0, 2], "only the unfinished samples ran");
    assert_eq!(resumed.records, whole.records);
    assert_eq!(resumed.cache, whole.cache);
    // A finished record of another plan's sample is refused.
    let mut alien = whole.records[0].clone();
    alien.sample = 9;
    let hooks = RunHooks {
        finished: vec![alien],
        ..Default::default()
    };
    let err = plan_with(&s, &options(), &hooks).unwrap_err().to_string();
    assert!(err.contains("sample 9"), "{err}");
}

/// Staging folders left by dead processes: one holding finished samples is refused by a
/// new run (named, with its count), discarded with overwrite, taken over by resume; an
/// empty one is removed. Process id 4 294 967 is above Linux's largest (2^22), so it is
/// never alive.
#[test]
fn leftover_staging_folders_are_refused_taken_over_or_removed() {
    let dir = scratch("staging");
    let target = dir.join("out");
    let dead = dir.join(".out.partial-4294967");
    std::fs::create_dir_all(dead.join("samples")).unwrap();
    std::fs::write(dead.join("samples/sample-000000.json"), "{}").unwrap();
    let err = OutputDir::create(&target, false).unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::Interrupted {
                samples: 1,
                pid: 4294967,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains(".out.partial-4294967"), "{err}");
    let (out, from) = OutputDir::resume(&target, false).unwrap();
    assert_eq!(from, Resumed::Interrupted(dead.clone()));
    assert!(out.staging().join("samples/sample-000000.json").is_file());
    assert!(!dead.exists());
    drop(out);
    let empty = dir.join(".out.partial-4294966");
    std::fs::create_dir_all(&empty).unwrap();
    let out = OutputDir::create(&target, false).unwrap();
    assert!(!empty.exists(), "an empty leftover is removed");
    drop(out);
    std::fs::remove_dir_all(&dir).ok();
}
