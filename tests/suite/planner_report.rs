//! The report side of the planner: partial files, merges, the fold into a forecast and the
//! forecast folder, on hand-built `PlanResult`s whose values follow closed rules, so every
//! statistic is checked against a value computed here independently of the library.

use std::collections::BTreeMap;
use std::path::PathBuf;

use railwear::planner::aggregate::{Forecast, DAYS_PER_MONTH};
use railwear::planner::partial::{read_partial, write_partial, PARTIAL_FILE_NAME};
use railwear::planner::record::{
    CacheStats, ConvergedByStage, PlanLayout, PlanResult, ProfileGrid, RailInfo, RailMeasureRow,
    RailObservation, RunFacts, SampleFailure, SampleOutcome, SampleOutput, SampleRecord,
    SampledInputs, SeizureWatch, SolveCounts, StepCounts, TimeToLimitRow, TrajectoryKey,
    TrajectoryRead, TurningRow, VehicleInfo, WheelClassInfo, WheelMeasureRow, WheelObservation,
};
use railwear::planner::step_check::{MeasurePair, StepCheck};
use railwear::planner::{merge_results, MergeError, Shard};
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use railwear::report::output::OutputDir;
use railwear::report::planner_report::write_forecast;
use railwear::report::planner_summary::summary_markdown;

const SAMPLES: u32 = 20;
const FAILED: u32 = 7;
const VEHICLES: usize = 3;
const CLASSES: usize = 2;
const RAILS: usize = 3;
const GRID_POINTS: usize = 41;
const HORIZON_DAYS: f64 = 365.25;
const SNAPSHOTS: [f64; 3] = [0.0, 182.625, 365.25];

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-plan-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn layout() -> PlanLayout {
    let wheel = ProfileGrid::on(&s1002(DEFAULT_SPACING_M).unwrap(), GRID_POINTS);
    let rail = ProfileGrid::on(
        &uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap(),
        GRID_POINTS,
    );
    let class = |axle: u32| WheelClassInfo {
        label: format!("emu/axle{axle}/a"),
        vehicle_type: "emu".into(),
        axle,
        side: "a".into(),
        grid: wheel.clone(),
    };
    let rail_info = |section: &str, side: &str, radius: Option<f64>| RailInfo {
        label: format!("{section}/single/{side}"),
        section: section.into(),
        track: "single".into(),
        side: side.into(),
        min_radius_m: radius,
        grid: rail.clone(),
    };
    PlanLayout {
        scenario: "synthetic".into(),
        scenario_file: "networks/synthetic.toml".into(),
        seed: 42,
        samples: SAMPLES,
        horizon_days: HORIZON_DAYS,
        snapshot_days: SNAPSHOTS.to_vec(),
        wheel_classes: vec![class(1), class(2)],
        rails: vec![
            rail_info("C1", "left", Some(400.0)),
            rail_info("C1", "right", Some(400.0)),
            rail_info("S1", "left", None),
        ],
        vehicles: (0..VEHICLES)
            .map(|v| VehicleInfo {
                id: format!("emu-{v}"),
                vehicle_type: "emu".into(),
                wheel_classes: vec![0, 1],
                initial_diameter_m: if v == 2 { 0.80 } else { 0.85 },
            })
            .collect(),
        facts: RunFacts {
            friction: vec![(0.10, 1.0 / 6.0), (0.15, 2.0 / 3.0), (0.20, 1.0 / 6.0)],
            wear_law: "T-gamma".into(),
            ..Default::default()
        },
    }
}

/// Peak depth of a wheel, m (the closed rule every wheel test checks against).
fn wheel_peak(sample: u32, vehicle: usize, class: usize, snapshot: usize) -> f64 {
    let spread = ((sample as usize * 7 + vehicle * 3 + class) % 11) as f64 / 10.0;
    snapshot as f64 * (0.4e-3 + 0.3e-3 * spread)
}

fn wheel_depth(sample: u32, vehicle: usize, class: usize, snapshot: usize, i: usize) -> f64 {
    let bump = (-((i as f64 - 12.0) / 6.0).powi(2)).exp();
    wheel_peak(sample, vehicle, class, snapshot) * bump
}

fn rail_depth(sample: u32, rail: usize, snapshot: usize, i: usize) -> f64 {
    let bump = (-((i as f64 - 10.0) / 5.0).powi(2)).exp();
    snapshot as f64 * 1e-4 * (1.0 + rail as f64 + (sample % 5) as f64 / 4.0) * bump
}

/// Whether a wheel reached a limit, and on which day.
fn limit_day(sample: u32, vehicle: usize, class: usize) -> Option<f64> {
    (sample as usize + vehicle + class)
        .is_multiple_of(3)
        .then_some(100.0 + 5.0 * sample as f64 + vehicle as f64 + 0.5 * class as f64)
}

/// Day of vehicle `v`'s turning in sample `s` (some beyond the horizon).
fn turning_day(s: u32, v: usize) -> f64 {
    ((s as usize * 23 + v * 41) % 400) as f64 + 0.25
}

fn turning_wheelsets(s: u32, v: usize) -> u32 {
    if (s as usize + v).is_multiple_of(2) {
        2
    } else {
        4
    }
}

fn output(s: u32) -> SampleOutput {
    let mut out = SampleOutput::default();
    for (t, &day) in SNAPSHOTS.iter().enumerate() {
        for v in 0..VEHICLES {
            for c in 0..CLASSES {
                out.wheel_profiles.push(WheelObservation {
                    vehicle: v,
                    class: c,
                    snapshot: t,
                    depth_m: (0..GRID_POINTS)
                        .map(|i| wheel_depth(s, v, c, t, i))
                        .collect(),
                });
                let peak = wheel_peak(s, v, c, t);
                out.wheel_measures.push(WheelMeasureRow {
                    vehicle: v,
                    class: c,
                    snapshot: t,
                    distance_m: day * 400e3,
                    distance_since_turning_m: day * 300e3,
                    sh_m: 28e-3 + peak * 0.3,
                    sd_m: 32.5e-3 - peak * 2.0,
                    qr_m: 10.8e-3 - peak,
                    diameter_m: 0.85 - 2.0 * peak,
                    radius_loss_m: peak * 0.5,
                    sd_error_m: peak * 0.05,
                });
            }
        }
        for r in 0..RAILS {
            out.rail_profiles.push(RailObservation {
                rail: r,
                snapshot: t,
                depth_m: (0..GRID_POINTS).map(|i| rail_depth(s, r, t, i)).collect(),
            });
            let peak = rail_depth(s, r, t, 10);
            out.rail_measures.push(RailMeasureRow {
                rail: r,
                snapshot: t,
                tonnes: day * 20e3,
                axle_passages: day * 500.0,
                vertical_wear_m: peak * 0.5,
                side_wear_m: peak,
                wear_45_m: peak * 0.7,
                worn_area_m2: peak * 10e-3,
                side_wear_error_m: peak * 0.1,
                worn_area_error_m2: peak * 1e-3,
            });
        }
    }
    for v in 0..VEHICLES {
        for c in 0..CLASSES {
            let days = limit_day(s, v, c);
            out.time_to_limit.push(TimeToLimitRow {
                vehicle: v,
                class: c,
                days,
                distance_m: days.unwrap_or(HORIZON_DAYS) * 400e3,
                limit: days.map(|_| "Sd min".to_string()),
            });
        }
        out.turnings.push(TurningRow {
            vehicle: v,
            day: turning_day(s, v),
            distance_m: turning_day(s, v) * 400e3,
            wheelsets: turning_wheelsets(s, v),
            diameter_loss_m: 4e-3,
            diameter_after_m: 0.846,
            volume_removed_m3: 1e-4 * f64::from(turning_wheelsets(s, v)),
            reason: "Sd min".into(),
            scrapped: false,
        });
    }
    out
}

fn record(s: u32) -> SampleRecord {
    SampleRecord {
        sample: s,
        inputs: SampledInputs {
            friction_state: format!("μ {:.2}", 0.1 + 0.05 * (s % 3) as f64),
            friction: 0.1 + 0.05 * (s % 3) as f64,
            wear_factor: 0.8 + 0.02 * s as f64,
            irregularity_realisation: None,
            mean_daily_distance_m: 380e3 + 1e3 * s as f64,
        },
        outcome: if s == FAILED {
            SampleOutcome::Failed(SampleFailure {
                stage: "wheel wear".into(),
                reason: "no contact at lateral shift 9.5 mm".into(),
            })
        } else {
            SampleOutcome::Done(output(s))
        },
        reads: Vec::new(),
    }
}

fn whole() -> PlanResult {
    PlanResult {
        layout: layout(),
        shard: "1/1".into(),
        records: (0..SAMPLES).map(record).collect(),
        not_run: vec![],
        cache: CacheStats {
            requests: 1000,
            computed: 250,
            ..Default::default()
        },
        wall_seconds: 4321.987,
        measured_start: Default::default(),
    }
}

fn done_samples() -> Vec<u32> {
    (0..SAMPLES).filter(|&s| s != FAILED).collect()
}

/// Definition 7 quantile of unsorted values, written out here independently of `stats`.
fn quantile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let h = (v.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// Writes the forecast of `result` into a fresh folder; returns file name → bytes.
fn forecast_files(result: &PlanResult, name: &str) -> BTreeMap<String, Vec<u8>> {
    let base = temp_dir(name);
    let target = base.join("out");
    let out = OutputDir::create(&target, false).unwrap();
    let files = write_forecast(&out, result).unwrap();
    let dir = out.commit().unwrap();
    let mut bytes = BTreeMap::new();
    for f in &files {
        bytes.insert(f.clone(), std::fs::read(dir.join(f)).unwrap());
    }
    // Every file of the folder is listed.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), files.len());
    let _ = std::fs::remove_dir_all(&base);
    bytes
}

fn text(files: &BTreeMap<String, Vec<u8>>, name: &str) -> String {
    String::from_utf8(files[name].clone()).unwrap()
}

#[test]
fn manifold_statistics_equal_those_of_the_sample_profiles_computed_directly() {
    let f = Forecast::fold(&whole()).unwrap();
    for c in 0..CLASSES {
        for t in 0..SNAPSHOTS.len() {
            for i in [0, 5, 12, 20, GRID_POINTS - 1] {
                // Pool every vehicle of every completed sample (the rule, not the records).
                let values: Vec<f64> = done_samples()
                    .iter()
                    .flat_map(|&s| (0..VEHICLES).map(move |v| wheel_depth(s, v, c, t, i)))
                    .collect();
                let n = values.len() as f64;
                let mean = values.iter().sum::<f64>() / n;
                let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
                let m = &f.wheel_manifolds[c][t][i];
                assert_eq!(m.count as usize, values.len());
                // Welford vs the two-pass sum: rounding only, 1e-12 relative.
                assert!(close(m.mean, mean, 1e-12), "{c} {t} {i}");
                // Variance: Welford vs two-pass differ by rounding of the squared deviations.
                assert!(close(m.variance, var, 1e-9), "{c} {t} {i}");
                assert_eq!(m.p50, quantile(&values, 0.5));
                assert_eq!(m.p95, quantile(&values, 0.95));
            }
        }
    }
    for r in 0..RAILS {
        let t = 2;
        let values: Vec<f64> = done_samples()
            .iter()
            .map(|&s| rail_depth(s, r, t, 10))
            .collect();
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        assert!(close(f.rail_manifolds[r][t][10].mean, mean, 1e-12));
        let side = &f.rail_measures[r][t].side;
        assert!(close(side.mean, mean, 1e-12));
        assert_eq!(side.p05, quantile(&values, 0.05));
    }
}

#[test]
fn measure_spreads_match_direct_computation() {
    let f = Forecast::fold(&whole()).unwrap();
    let (c, t) = (1, 2);
    let sd: Vec<f64> = done_samples()
        .iter()
        .flat_map(|&s| (0..VEHICLES).map(move |v| 32.5e-3 - wheel_peak(s, v, c, t) * 2.0))
        .collect();
    let mean = sd.iter().sum::<f64>() / sd.len() as f64;
    let std = (sd.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (sd.len() - 1) as f64).sqrt();
    let got = &f.wheel_measures[c][t].sd;
    assert_eq!(got.count as usize, sd.len());
    assert!(close(got.mean, mean, 1e-12));
    assert!(close(got.sd, std, 1e-9));
    assert_eq!(got.p05, quantile(&sd, 0.05));
}

#[test]
fn folding_does_not_depend_on_the_order_of_the_records() {
    let result = whole();
    let mut shuffled = result.clone();
    // A fixed permutation: reversed, then rotated by 7.
    shuffled.records.reverse();
    shuffled.records.rotate_left(7);
    let a = Forecast::fold(&result).unwrap();
    let b = Forecast::fold(&shuffled).unwrap();
    // Debug prints every f64 in its shortest round-trip form: equal text = equal bits.
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(
        forecast_files(&result, "order-a"),
        forecast_files(&shuffled, "order-b")
    );
}

/// The whole result split round robin into `n` shards, as `--shard K/N` runs would.
fn shards(result: &PlanResult, n: u32) -> Vec<PlanResult> {
    (1..=n)
        .map(|k| {
            let shard = Shard { index: k, count: n };
            let records: Vec<SampleRecord> = result
                .records
                .iter()
                .filter(|r| shard.owns(u64::from(r.sample)))
                .cloned()
                .collect();
            PlanResult {
                layout: result.layout.clone(),
                shard: shard.to_string(),
                records: records.clone(),
                not_run: vec![],
                // What a shard run states: the counts of its own samples' reads.
                cache: CacheStats::of_records(&records),
                wall_seconds: result.wall_seconds / f64::from(n),
                measured_start: result.measured_start,
            }
        })
        .collect()
}

#[test]
fn merged_shards_equal_the_whole_run_and_give_identical_bytes() {
    let mut result = whole();
    // Each sample read one of two shared trajectories (by its parity) as far as its own
    // step, with 10 (s + 1) solves up to there; the run states the counts of the farthest
    // reads (samples 18 and 19 of 20: 190 + 200 solves), which the merge must find again
    // from the shards' records. A round wall time sums back exactly.
    for r in &mut result.records {
        r.reads = vec![TrajectoryRead {
            trajectory: TrajectoryKey::Wheel {
                set: 0,
                load_state: r.sample % 2,
            },
            step: r.sample,
            counts: SolveCounts {
                evaluations: 10 * (u64::from(r.sample) + 1),
                ..Default::default()
            },
        }];
    }
    result.cache = CacheStats::of_records(&result.records);
    assert_eq!(result.cache.computed, 190 + 200, "{:?}", result.cache);
    result.wall_seconds = 3.0;
    let dir = temp_dir("shards");
    let mut parts = Vec::new();
    for (k, part) in shards(&result, 3).into_iter().enumerate().rev() {
        // Through the partial files, as `railwear merge` reads them.
        let path = dir.join(format!("shard{k}"));
        std::fs::create_dir_all(&path).unwrap();
        let file = path.join(PARTIAL_FILE_NAME);
        write_partial(&file, &part).unwrap();
        let back = read_partial(&file).unwrap();
        assert_eq!(back, part);
        parts.push(back);
    }
    let merged = merge_results(parts).unwrap();
    let mut expected = result.clone();
    expected.shard = "merged".into();
    assert_eq!(merged, expected);
    let a = forecast_files(&expected, "whole");
    let b = forecast_files(&merged, "merged");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_merge_with_a_missing_shard_lists_its_samples_as_not_run() {
    let result = whole();
    let mut parts = shards(&result, 4);
    parts.remove(1); // shard 2/4: samples 1, 5, 9, 13, 17
    let merged = merge_results(parts).unwrap();
    assert_eq!(merged.not_run, vec![1, 5, 9, 13, 17]);
    let files = forecast_files(&merged, "missing");
    let summary = text(&files, "summary.md");
    assert!(summary.contains("| 20 | 15 | 14 | 1 | 5 |"), "{summary}");
    assert!(summary.contains("1, 5, 9, 13, 17"), "{summary}");
}

#[test]
fn merge_refuses_different_layouts_and_duplicate_samples_by_name() {
    let result = whole();
    let mut parts = shards(&result, 2);
    parts[1].layout.seed = 43;
    let err = merge_results(parts).unwrap_err();
    assert!(matches!(err, MergeError::LayoutMismatch { ref field, .. } if field == "seed"));
    let msg = err.to_string();
    assert!(
        msg.contains("1/2") && msg.contains("2/2") && msg.contains("42 vs 43"),
        "{msg}"
    );

    let mut parts = shards(&result, 2);
    parts[1].layout.wheel_classes[1].label = "emu/axle9/a".into();
    let msg = merge_results(parts).unwrap_err().to_string();
    assert!(
        msg.contains("wheel_classes[1]") && msg.contains("emu/axle9/a"),
        "{msg}"
    );

    let mut parts = shards(&result, 2);
    parts[1].layout.wheel_classes[0].grid.s_m[3] += 1e-9;
    let msg = merge_results(parts).unwrap_err().to_string();
    assert!(
        msg.contains("wheel_classes[0]") && msg.contains("emu/axle1/a"),
        "{msg}"
    );

    let mut parts = shards(&result, 2);
    let stray = parts[0].records[2].clone(); // sample 4 of shard 1/2
    parts[1].records.push(stray);
    let err = merge_results(parts).unwrap_err();
    assert_eq!(
        err,
        MergeError::DuplicateSample {
            sample: 4,
            first: "1/2".into(),
            second: "2/2".into()
        }
    );
    let msg = err.to_string();
    assert!(
        msg.contains("sample 4") && msg.contains("1/2") && msg.contains("2/2"),
        "{msg}"
    );
}

#[test]
fn a_failed_sample_is_excluded_and_reported() {
    let result = whole();
    let f = Forecast::fold(&result).unwrap();
    let pooled = (SAMPLES as usize - 1) * VEHICLES;
    assert_eq!(f.wheel_manifolds[0][2][12].count as usize, pooled);
    assert_eq!(f.wheel_measures[0][2].sd.count as usize, pooled);
    assert_eq!(f.time_to_limit[0].wheels as usize, pooled);
    assert_eq!(f.workshop[0].wheelsets.count as usize, SAMPLES as usize - 1);
    assert_eq!(f.failures.len(), 1);
    assert_eq!(f.failures[0].sample, FAILED);
    assert_eq!(f.samples_done(), SAMPLES as usize - 1);
    let files = forecast_files(&result, "failed");
    let failures = text(&files, "failures.csv");
    assert_eq!(
        failures,
        "sample,stage,reason\n7,wheel wear,no contact at lateral shift 9.5 mm\n"
    );
    let samples = text(&files, "samples.csv");
    assert!(
        samples.lines().nth(8).unwrap().ends_with(",failed"),
        "{samples}"
    );
    assert_eq!(samples.matches(",done").count(), SAMPLES as usize - 1);
    let summary = text(&files, "summary.md");
    assert!(summary.contains("| 20 | 20 | 19 | 1 | 0 |"), "{summary}");
    assert!(summary.contains("| 7 | wheel wear | no contact at lateral shift 9.5 mm |"));
    // No rows of the failed sample in the per-record tables.
    let measures = text(&files, "wheel_measures.csv");
    assert!(!measures.lines().any(|l| l.starts_with("7,")));
}

#[test]
fn time_to_limit_fraction_and_censoring_match_a_hand_count() {
    let f = Forecast::fold(&whole()).unwrap();
    for c in 0..CLASSES {
        let days: Vec<f64> = done_samples()
            .iter()
            .flat_map(|&s| (0..VEHICLES).filter_map(move |v| limit_day(s, v, c)))
            .collect();
        let n = done_samples().len() * VEHICLES;
        let frac = days.len() as f64 / n as f64;
        let t = &f.time_to_limit[c];
        assert_eq!(t.wheels as usize, n);
        assert_eq!(t.reached as usize, days.len());
        assert!(close(t.fraction, frac, 1e-15));
        assert!(close(
            t.fraction_se,
            (frac * (1.0 - frac) / n as f64).sqrt(),
            1e-12
        ));
        assert_eq!(t.days.p50, quantile(&days, 0.5));
        assert_eq!(t.days.p05, quantile(&days, 0.05));
        assert!(close(
            t.distance_m.p95,
            quantile(&days, 0.95) * 400e3,
            1e-12
        ));
    }
    // The table: censored rows have an empty (null) day and limit.
    let files = forecast_files(&whole(), "ttl");
    // The summary's fraction over every wheel of the type.
    let reached: usize = done_samples()
        .iter()
        .map(|&s| {
            (0..VEHICLES)
                .flat_map(|v| (0..CLASSES).map(move |c| (v, c)))
                .filter(|&(v, c)| limit_day(s, v, c).is_some())
                .count()
        })
        .sum();
    let all = done_samples().len() * VEHICLES * CLASSES;
    let summary = text(&files, "summary.md");
    assert!(
        summary.contains(&format!("({reached} of {all})")),
        "{summary}"
    );
    let table = text(&files, "time_to_limit.csv");
    let mut lines = table.lines();
    assert_eq!(
        lines.next().unwrap(),
        "sample,vehicle,class,days,km,limit,censored"
    );
    // Sample 0, vehicle 0: class 0 reached on day 100, class 1 censored at the horizon.
    assert_eq!(
        lines.next().unwrap(),
        "0,emu-0,emu/axle1/a,100.0,40000.0,Sd min,false"
    );
    assert_eq!(lines.next().unwrap(), "0,emu-0,emu/axle2/a,,146100.0,,true");
}

#[test]
fn workshop_load_bins_turnings_by_month_as_counted_by_hand() {
    let f = Forecast::fold(&whole()).unwrap();
    assert_eq!(f.workshop.len(), 12);
    // Hand count from the rule: month m holds the turnings with ⌊day / 30.4375⌋ = m.
    let mut outside = 0;
    for m in 0..12 {
        let per_sample: Vec<f64> = done_samples()
            .iter()
            .map(|&s| {
                (0..VEHICLES)
                    .filter(|&v| {
                        let d = turning_day(s, v);
                        d >= m as f64 * DAYS_PER_MONTH && d < (m + 1) as f64 * DAYS_PER_MONTH
                    })
                    .map(|v| f64::from(turning_wheelsets(s, v)))
                    .sum()
            })
            .collect();
        let load = &f.workshop[m];
        assert_eq!(load.month as usize, m + 1);
        let mean = per_sample.iter().sum::<f64>() / per_sample.len() as f64;
        assert!(close(load.wheelsets.mean, mean, 1e-12), "month {m}");
        assert_eq!(load.wheelsets.p95, quantile(&per_sample, 0.95));
    }
    for s in done_samples() {
        outside += (0..VEHICLES)
            .filter(|&v| turning_day(s, v) > HORIZON_DAYS)
            .count();
    }
    assert!(outside > 0);
    assert_eq!(f.workshop_events_outside as usize, outside);
}

#[test]
fn workshop_load_on_a_small_hand_made_case() {
    // Horizon of three months; sample 0 turns on days 0 (2 wheelsets), 30.4 (4), 30.4375
    // (2: first day of month 2), 91.3125 (2: the horizon day, month 3) and 100 (outside);
    // sample 1 on day 60 (4).
    let mut result = whole();
    result.layout.horizon_days = 3.0 * DAYS_PER_MONTH;
    result.layout.samples = 2;
    let turn = |day: f64, wheelsets: u32| TurningRow {
        vehicle: 0,
        day,
        distance_m: 0.0,
        wheelsets,
        diameter_loss_m: 0.0,
        diameter_after_m: 0.85,
        volume_removed_m3: 1e-4,
        reason: "interval".into(),
        scrapped: false,
    };
    let days = [(0.0, 2), (30.4, 4), (30.4375, 2), (91.3125, 2), (100.0, 2)];
    let sample = |s: u32, turnings: Vec<TurningRow>| SampleRecord {
        sample: s,
        inputs: record(s).inputs,
        outcome: SampleOutcome::Done(SampleOutput {
            turnings,
            ..Default::default()
        }),
        reads: Vec::new(),
    };
    result.records = vec![
        sample(0, days.iter().map(|&(d, w)| turn(d, w)).collect()),
        sample(1, vec![turn(60.0, 4)]),
    ];
    let f = Forecast::fold(&result).unwrap();
    assert_eq!(f.workshop.len(), 3);
    // Month 1: {6, 0}; month 2: {2, 4}; month 3: {2, 0}.
    let expect = [
        (3.0, 0.3, 3.0, 5.7),
        (3.0, 2.1, 3.0, 3.9),
        (1.0, 0.1, 1.0, 1.9),
    ];
    for (load, (mean, p05, p50, p95)) in f.workshop.iter().zip(expect) {
        assert!(close(load.wheelsets.mean, mean, 1e-15));
        assert!(close(load.wheelsets.p05, p05, 1e-12));
        assert!(close(load.wheelsets.p50, p50, 1e-15));
        assert!(close(load.wheelsets.p95, p95, 1e-12));
    }
    assert_eq!(f.workshop[0].vehicle_visits.mean, 1.0);
    assert!(close(f.workshop[0].volume_m3.mean, 1e-4, 1e-12));
    assert_eq!(f.workshop_events_outside, 1);
    assert_eq!(f.workshop[2].start_day, 2.0 * DAYS_PER_MONTH);
}

#[test]
fn writing_the_same_result_twice_gives_identical_bytes() {
    let result = whole();
    let a = forecast_files(&result, "twice-a");
    let b = forecast_files(&result, "twice-b");
    assert_eq!(a, b);
    for table in [
        "wheel_manifold",
        "rail_manifold",
        "wheel_measures",
        "rail_measures",
        "measure_bands",
        "time_to_limit",
        "workshop_load",
        "turnings",
        "failures",
        "samples",
    ] {
        assert!(a.contains_key(&format!("{table}.parquet")), "{table}");
        assert!(a.contains_key(&format!("{table}.csv")), "{table}");
    }
    for plot in [
        "wheel_bands_emu.svg",
        "sd_fan_emu.svg",
        "rail_side_wear.svg",
        "workshop_load.svg",
    ] {
        assert!(a.contains_key(plot), "{plot}");
        assert!(text(&a, plot).starts_with("<svg"), "{plot}");
    }
    assert!(text(&a, "report.html").starts_with("<!DOCTYPE html>"));
    let summary = text(&a, "summary.md");
    for f in a.keys() {
        assert!(summary.contains(&format!("`{f}`")), "{f} not listed");
    }
    assert!(!summary.contains("4321"), "wall time must not be written");
}

#[test]
fn manifold_table_rows_follow_the_layout_with_worn_points() {
    let result = whole();
    let files = forecast_files(&result, "manifold-table");
    let table = text(&files, "wheel_manifold.csv");
    let header = table.lines().next().unwrap();
    assert_eq!(
        header,
        "class,time_days,s_mm,y_mm,z_nominal_mm,mean_depth_mm,var_depth_mm2,p05_depth_mm,\
         p50_depth_mm,p95_depth_mm,mean_y_mm,mean_z_mm,var_z_mm2,count"
    );
    assert_eq!(
        table.lines().count(),
        1 + CLASSES * SNAPSHOTS.len() * GRID_POINTS
    );
    // Row of class 1, snapshot 2, point 12: the worn point is the nominal one moved by the
    // mean depth along the inward normal.
    let row = 1 + (SNAPSHOTS.len() + 2) * GRID_POINTS + 12;
    let cells: Vec<f64> = table
        .lines()
        .nth(row)
        .unwrap()
        .split(',')
        .skip(1)
        .map(|c| c.parse().unwrap())
        .collect();
    let g = &result.layout.wheel_classes[1].grid;
    let depths: Vec<f64> = done_samples()
        .iter()
        .flat_map(|&s| (0..VEHICLES).map(move |v| wheel_depth(s, v, 1, 2, 12)))
        .collect();
    let mean = depths.iter().sum::<f64>() / depths.len() as f64;
    assert!(close(cells[0], 365.25, 1e-15));
    assert!(close(cells[4], mean * 1e3, 1e-9));
    assert!(close(
        cells[9],
        (g.y_m[12] + mean * g.inward_y[12]) * 1e3,
        1e-9
    ));
    assert!(close(
        cells[10],
        (g.z_m[12] + mean * g.inward_z[12]) * 1e3,
        1e-9
    ));
    assert!(close(cells[11], cells[5] * g.inward_z[12].powi(2), 1e-9));
    assert_eq!(cells[12], depths.len() as f64);
}

#[test]
fn an_empty_result_still_writes_every_table_and_the_summary() {
    let mut result = whole();
    result.records.clear();
    result.not_run = (0..SAMPLES).collect();
    let files = forecast_files(&result, "empty");
    assert!(files.contains_key("failures.csv") && files.contains_key("summary.md"));
    let summary = text(&files, "summary.md");
    assert!(summary.contains("| 20 | 0 | 0 | 0 | 20 |"), "{summary}");
    assert!(summary.contains("--max-minutes"));
}

#[test]
fn a_result_contradicting_its_layout_is_refused_by_name() {
    let mut result = whole();
    if let SampleOutcome::Done(out) = &mut result.records[3].outcome {
        out.wheel_profiles[5].class = 9;
    }
    let err = Forecast::fold(&result).unwrap_err().to_string();
    assert!(
        err.contains("sample 3") && err.contains("wheel_profiles[5].class"),
        "{err}"
    );
    let mut result = whole();
    if let SampleOutcome::Done(out) = &mut result.records[4].outcome {
        out.rail_profiles[1].depth_m.pop();
    }
    let err = Forecast::fold(&result).unwrap_err().to_string();
    assert!(
        err.contains("sample 4") && err.contains("40 depths"),
        "{err}"
    );
    let mut result = whole();
    result.records.push(record(2));
    assert!(Forecast::fold(&result)
        .unwrap_err()
        .to_string()
        .contains("sample 2"));
}

#[test]
fn inconsistent_grids_and_horizons_are_refused_and_nan_values_do_not_break_the_report() {
    let mut result = whole();
    result.layout.rails[2].grid.inward_z.pop();
    let err = Forecast::fold(&result).unwrap_err().to_string();
    assert!(
        err.contains("S1/single/left") && err.contains("inward_z"),
        "{err}"
    );
    let mut result = whole();
    result.layout.horizon_days = f64::NAN;
    assert!(Forecast::fold(&result)
        .unwrap_err()
        .to_string()
        .contains("horizon_days"));
    // NaN values (a measure the engine could not evaluate) reach the tables as NaN and the
    // plots skip them; nothing panics.
    let mut result = whole();
    for r in &mut result.records {
        if let SampleOutcome::Done(out) = &mut r.outcome {
            out.wheel_profiles
                .iter_mut()
                .for_each(|o| o.depth_m[3] = f64::NAN);
            out.wheel_measures
                .iter_mut()
                .for_each(|m| m.sd_m = f64::NAN);
            out.rail_measures
                .iter_mut()
                .for_each(|m| m.side_wear_m = f64::INFINITY);
            out.turnings.iter_mut().for_each(|t| t.day = f64::NAN);
        }
    }
    let files = forecast_files(&result, "nan");
    assert!(text(&files, "wheel_measures.csv").contains("NaN"));
    assert!(files.contains_key("summary.md"));
}

#[test]
fn one_and_two_threads_give_identical_bytes() {
    let result = whole();
    let run = |threads: usize, name: &str| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| forecast_files(&result, name))
    };
    assert_eq!(run(1, "threads-1"), run(2, "threads-2"));
}

/// The summary states what the steady-curving solves did (issue 15: no stall accepted
/// silently): every count of the cache statistics, and each stall count as a share of all
/// solves (recounted here: 11 of 250 is 4.4 %, 7 of 250 is 2.8 %, the 230 converged 92.0 %,
/// 200 warm 80.0 %, 1 settled 0.4 %, 3 after the profile continuation 1.2 %).
#[test]
fn the_summary_counts_the_solves_by_outcome() {
    let mut result = whole();
    result.cache = CacheStats {
        requests: 1000,
        computed: 250,
        worst_residual: 3.2e-9,
        reused_solves: 7,
        unworn_cells: 2,
        continued_solves: 3,
        converged: ConvergedByStage {
            warm: 200,
            other_flanges: 11,
            centred: 20,
            yaw_held: 5,
            continuation: 4,
            settling: 1,
        },
        wear_steps: StepCounts {
            accepted: 40,
            rejected: 9,
            over_tolerance: 1,
            largest_error_m: 2.5e-5,
        },
        seizure: SeizureWatch {
            local_steps: 40,
            largest_share: 0.873,
            patches: 900,
            high_pressure_patches: 12,
            narrow_patches: 5,
            growing_trajectories: 2,
        },
    };
    let files = forecast_files(&result, "solve-counts");
    let summary = text(&files, "summary.md");
    assert!(summary.contains("## Steady-curving solves"), "{summary}");
    assert!(summary.contains("- 250 solves in all;"), "{summary}");
    assert!(summary.contains("- 0 stalls accepted"), "{summary}");
    assert!(summary.contains("- 241 (96.4 %) converged"), "{summary}");
    assert!(summary.contains("other flanges: 11 (4.4 %);"), "{summary}");
    assert!(summary.contains("(warm start): 200 (80.0 %);"), "{summary}");
    assert!(
        summary.contains("run into the curve: 1 (0.4 %);"),
        "{summary}"
    );
    assert!(
        summary.contains("- 7 (2.8 %) failed from every start"),
        "{summary}"
    );
    assert!(summary.contains("- 2 wide-curve cells"), "{summary}");
    assert!(
        summary.contains(
            "- of the converged, 3 (1.2 %) got there only after the profile continuation"
        ),
        "{summary}"
    );
    assert!(
        summary.contains("3.2e-9 of the vehicle weight"),
        "{summary}"
    );
    // The seizure watch: the largest share, the high-pressure patches, the flag.
    assert!(
        summary.contains("## Seizure region and contact pressure"),
        "{summary}"
    );
    assert!(
        summary.contains("Over the 40 wear steps under the Archard map"),
        "{summary}"
    );
    assert!(
        summary.contains("seizure region (p ≥ 0.8 H) was 87.3 %"),
        "{summary}"
    );
    assert!(summary.contains("12 of the 900 patches"), "{summary}");
    assert!(
        summary.contains("and 5 were narrower (2b) than two node spacings"),
        "{summary}"
    );
    assert!(
        summary.contains("**Flagged: in 2 trajectories"),
        "{summary}"
    );
    // The wear steps: taken, retried, taken above the tolerance, the largest estimate.
    assert!(summary.contains("## Wear steps"), "{summary}");
    assert!(
        summary.contains("40 controlled wear steps") && summary.contains("9 tries were rejected"),
        "{summary}"
    );
    assert!(
        summary.contains("1 steps were taken after the last retry")
            && summary.contains("largest estimate of a step taken 0.0250 mm"),
        "{summary}"
    );
}

/// The summary's numerical-error section (issue 15): every run states the path estimate and
/// how to get a second one; with one it lists each measure's coarse and fine value, the estimate 2 |coarse − fine|
/// and its ratio to the sample sd (recounted here: Sd 29.47 against 29.66 mm is 0.380 mm,
/// 0.40 of a 0.94 mm sd; a worn area of 72.6 against 85.0 mm² is 24.8 mm²).
#[test]
fn the_summary_states_the_numerical_error_of_a_step_check() {
    let result = whole();
    let plain = text(&forecast_files(&result, "no-step-check"), "summary.md");
    assert!(
        plain.contains("## Numerical error of the wear steps"),
        "{plain}"
    );
    assert!(
        plain.contains("A second estimate: `railwear run --step-check`"),
        "{plain}"
    );
    // The path estimate of every run: the synthetic records give each wheel an Sd error of
    // 0.05 × its peak depth, i.e. 0.025 × its Sd loss from 32.5 mm, so the worst class's
    // mean error is 0.025 × (32.5 mm − its mean Sd).
    let row = plain
        .lines()
        .skip_while(|l| !l.starts_with("| measure at the horizon | reported | estimated"))
        .nth(2)
        .expect("a path-estimate row");
    let mm = |cell: &str| -> f64 { cell.trim().trim_end_matches(" mm").parse().unwrap() };
    let cells: Vec<&str> = row.split('|').collect();
    assert!(cells[1].contains("Sd mean of"), "{row}");
    let (reported, error) = (mm(cells[2]), mm(cells[3]));
    assert!(
        (error - 0.025 * (32.5 - reported)).abs() < 2e-4,
        "{row}: expected {}",
        0.025 * (32.5 - reported)
    );
    let check = StepCheck {
        measures: vec![
            MeasurePair {
                what: "Sd mean of tram/axle1/a".into(),
                coarse: 29.47e-3,
                fine: 29.66e-3,
                sample_sd: 0.94e-3,
            },
            MeasurePair {
                what: "median worn area of T12/up/left".into(),
                coarse: 72.6e-6,
                fine: 85.0e-6,
                sample_sd: 20.0e-6,
            },
        ],
    };
    let forecast = Forecast::fold(&result).unwrap();
    let summary = summary_markdown(&forecast, &[], Some(&check));
    assert!(
        summary.contains(
            "| Sd mean of tram/axle1/a | 29.470 mm | 29.660 mm | 0.380 mm | 0.940 mm | 0.40 |"
        ),
        "{summary}"
    );
    assert!(
        summary.contains("| median worn area of T12/up/left | 72.6 mm² | 85.0 mm² | 24.8 mm² |"),
        "{summary}"
    );
}
