//! The planner end to end on a small scenario (two Manchester coaches on a line with one
//! R 400 m curve, 6 days, 3 samples): identical bytes for any thread count and for merged
//! shards, reprofiling bookkeeping, variance against input spread, bad input.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use railwear::planner::engine::{plan, plan_policies, PlanOptions};
use railwear::planner::record::{PlanResult, SampleOutcome};
use railwear::planner::{merge_results, Shard};
use railwear::report::output::OutputDir;
use railwear::report::planner_report::write_forecast;
use railwear::scenario::Scenario;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn scenario() -> Scenario {
    Scenario::load(&root("tests/data/planner/scenario.toml")).unwrap()
}

fn options(threads: usize, shard: Shard) -> PlanOptions {
    PlanOptions {
        samples: 3,
        seed: 7,
        threads: Some(threads),
        shard,
        max_minutes: None,
        progress: Default::default(),
    }
}

/// Every file of a written report, by name.
fn report_bytes(result: &PlanResult, name: &str) -> BTreeMap<String, Vec<u8>> {
    let dir = std::env::temp_dir().join(format!("railwear-planner-{}-{name}", std::process::id()));
    let out = OutputDir::create(&dir, true).unwrap();
    write_forecast(&out, result).unwrap();
    let dir = out.commit().unwrap();
    let mut files = BTreeMap::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let e = e.unwrap();
        files.insert(
            e.file_name().to_string_lossy().into_owned(),
            std::fs::read(e.path()).unwrap(),
        );
    }
    std::fs::remove_dir_all(&dir).ok();
    files
}

fn done(result: &PlanResult) -> Vec<&railwear::planner::record::SampleOutput> {
    result
        .records
        .iter()
        .map(|r| match &r.outcome {
            SampleOutcome::Done(o) => o,
            SampleOutcome::Failed(f) => panic!("sample {} failed: {f:?}", r.sample),
        })
        .collect()
}

/// 1 and 2 worker threads, and two shards merged, give the same bytes in every file; the
/// wear did something (the leading wheels lose flange thickness).
#[test]
fn threads_and_shards_give_identical_reports() {
    let s = scenario();
    let one = plan(&s, &options(1, Shard::WHOLE)).unwrap();
    let two = plan(&s, &options(2, Shard::WHOLE)).unwrap();
    let a = report_bytes(&one, "one");
    let b = report_bytes(&two, "two");
    assert!(a.len() > 10, "files: {:?}", a.keys());
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs between 1 and 2 threads");
    }
    let shards: Vec<PlanResult> = (1..=2)
        .map(|k| plan(&s, &options(2, Shard { index: k, count: 2 })).unwrap())
        .collect();
    let merged = merge_results(shards).unwrap();
    let m = report_bytes(&merged, "merged");
    for (name, bytes) in &a {
        if name == "summary.md" {
            // The summary names the shard ("1/1" against "merged").
            continue;
        }
        if name == "report.html" {
            // Its summary part renders summary.md; the plots, tables and links must agree.
            let page = |b: &[u8]| common::html_without_summary(std::str::from_utf8(b).unwrap());
            assert!(
                page(bytes) == page(&m[name]),
                "report.html differs between one run and merged shards outside its summary"
            );
            continue;
        }
        assert!(
            bytes == &m[name],
            "{name} differs between one run and merged shards"
        );
    }
    // New S1002 has Sd 32.5 mm; after six days some wheel has lost flange thickness.
    let outputs = done(&one);
    let worst = outputs
        .iter()
        .flat_map(|o| o.wheel_measures.iter())
        .map(|m| m.sd_m)
        .fold(f64::INFINITY, f64::min);
    assert!(worst < 32.4e-3, "worst Sd {worst}");
    // Every cell solve ends one way (issue 15): converged (by stage), failed and reused, or
    // a wide-curve cell taken as unworn; the intermediate solves of a continuation are not
    // cell solves, and a continued solve is one of the converged.
    let c = one.cache;
    assert_eq!(
        c.converged.total() + c.reused_solves + c.unworn_cells,
        c.computed,
        "{c:?}"
    );
    assert!(c.continued_solves <= c.converged.total());
}

/// A preventive interval of 150 km: every vehicle is turned when its km since turning reach
/// the interval. Bookkeeping checked against an independent recount from the turning rows:
/// km since turning at each snapshot = odometer − odometer at the last visit before it; each
/// cut is at least the base loss (2 mm) and the diameter after a visit is the one before
/// minus the cut.
#[test]
fn a_reprofiling_event_resets_the_wheel_with_the_recorded_loss() {
    let s = scenario();
    let mut policy = s.fleet.reprofiling.clone();
    policy.interval_m = Some(150_000.0);
    let result = plan_policies(&s, &options(2, Shard::WHOLE), &[policy])
        .unwrap()
        .remove(0);
    let mut visits = 0;
    for out in done(&result) {
        for v in 0..result.layout.vehicles.len() {
            let turns: Vec<_> = out.turnings.iter().filter(|t| t.vehicle == v).collect();
            visits += turns.len();
            let mut diameter = result.layout.vehicles[v].initial_diameter_m;
            for t in &turns {
                assert!(
                    t.diameter_loss_m >= 2e-3 - 1e-12,
                    "cut {}",
                    t.diameter_loss_m
                );
                assert!((t.diameter_after_m - (diameter - t.diameter_loss_m)).abs() < 1e-12);
                assert_eq!(t.reason, "interval");
                diameter = t.diameter_after_m;
            }
            for m in out.wheel_measures.iter().filter(|m| m.vehicle == v) {
                let day = result.layout.snapshot_days[m.snapshot];
                let last = turns
                    .iter()
                    .filter(|t| t.day <= day.floor())
                    .map(|t| t.distance_m)
                    .fold(0.0, f64::max);
                let since = m.distance_m - last;
                assert!(
                    (m.distance_since_turning_m - since).abs() < 1e-6,
                    "{} vs {since}",
                    m.distance_since_turning_m
                );
                assert!(m.distance_since_turning_m < 150_000.0 + 1.0);
            }
        }
    }
    assert!(visits > 0, "the interval must trigger within six days");
}

/// Removing the friction and wear-coefficient spread (one friction state, log-sd 0) leaves
/// only the operation's spread: the across-sample variance of the worst wheel's Sd at the
/// horizon must shrink.
#[test]
fn variance_shrinks_when_the_input_spread_is_removed() {
    let spread = scenario();
    let mut fixed = scenario();
    fixed.planner.wear_log_sd = 0.0;
    fixed.planner.friction = vec![(0.3, 1.0)];
    let variance = |s: &Scenario| {
        let r = plan(s, &options(2, Shard::WHOLE)).unwrap();
        let last = r.layout.snapshot_days.len() - 1;
        let worst: Vec<f64> = done(&r)
            .iter()
            .map(|o| {
                o.wheel_measures
                    .iter()
                    .filter(|m| m.snapshot == last)
                    .map(|m| m.sd_m)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        let mean = worst.iter().sum::<f64>() / worst.len() as f64;
        worst.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (worst.len() - 1) as f64
    };
    let (with, without) = (variance(&spread), variance(&fixed));
    assert!(
        without < with,
        "variance without spread {without} vs with {with}"
    );
}

/// A bad `[planner]` value stops the scenario before any sample, naming file and key.
#[test]
fn an_invalid_planner_table_is_rejected_by_name() {
    let (_, err) = common::rejected_scenario_variant(
        "tests/data/planner/scenario.toml",
        &[("weights = [0.5, 0.5]", "weights = [0.5]")],
        "planner-bad",
    );
    assert!(
        err.contains("bad.toml") && err.contains("planner.friction.weights"),
        "{err}"
    );
}

/// `railwear wheel-states`: the planner's reference wheel after 0 km is the fleet's
/// initial wheel (the S1002 file, read independently), and after 600 km it has lost flange
/// thickness and material (wear only removes); a distance out of bounds is refused by name.
#[test]
fn wheel_states_writes_the_reference_wheel_at_each_distance() {
    use railwear::profile::io::{read_profile, ReadOptions};
    use railwear::profile::measures::wheel_measures;
    let dir = common::temp_dir("wheel-states");
    let out = dir.join("states");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(["wheel-states", "tests/data/planner/scenario.toml"])
        .args(["--km", "0", "--km", "600", "--out"])
        .arg(&out)
        .current_dir(root(""))
        .status()
        .unwrap();
    assert!(status.success());
    let read = |name: &str| {
        read_profile(&out.join(name), ReadOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .profile
    };
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 2, "{names:?}");
    let new = read(&names[0]);
    let worn = read(&names[1]);
    assert!(names[0].ends_with("_0km.csv") && names[1].ends_with("_600km.csv"));
    let s1002 = wheel_measures(
        &read_profile(&root("fleets/wheels/s1002.csv"), ReadOptions::default())
            .unwrap()
            .profile,
    )
    .unwrap();
    let (m0, m1) = (
        wheel_measures(&new).unwrap(),
        wheel_measures(&worn).unwrap(),
    );
    // 1 µm: the CSV's six decimals in mm and the trajectory's resampling of the file.
    assert!((m0.flange_thickness - s1002.flange_thickness).abs() < 1e-6);
    assert!(
        m1.flange_thickness < m0.flange_thickness - 1e-6,
        "{m0:?} {m1:?}"
    );
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args([
            "wheel-states",
            "tests/data/planner/scenario.toml",
            "--km",
            "2e6",
            "--out",
        ])
        .arg(dir.join("bad"))
        .current_dir(root(""))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--km 2000000 is invalid"));
    std::fs::remove_dir_all(&dir).ok();
}
