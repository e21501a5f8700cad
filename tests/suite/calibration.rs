//! The calibration (issue 19 item 4) against campaigns the planner made itself with a
//! known factor: the reproduction ring's coach measured new, after Δx and after 2Δx, its
//! later profiles being the planner's own reference wheels after κ·Δx and κ·2Δx (κ = 2.5,
//! at the nearest steps: the true factor is the first step's distance over Δx). The
//! posterior from the first pair must find it, and predict the held-out second pair.

use std::path::{Path, PathBuf};

use railwear::calibrate::{calibrate, calibrated_scenario_toml, CalibrationSettings};
use railwear::fleet::campaign::Manifest;
use railwear::planner::reference::reference_wheel_profiles;
use railwear::profile::io::write_csv;
use railwear::scenario::Scenario;
use railwear::wear::StepStrategy;

/// The reproduction ring with 0.2 mm wheel steps (its own 0.05 mm resolve the ring's two
/// days; campaigns of 1000 km need no such resolution, and the test four times fewer
/// steps). Campaigns and calibration use the same steps, so the model is exact either way.
fn ring() -> Scenario {
    let mut s = Scenario::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/scenario.toml"),
    )
    .unwrap();
    s.planner.step = StepStrategy::Adaptive {
        wheel_depth_mm: 0.2,
        rail_depth_mm: 0.2,
        max_wheel_km: 100_000.0,
        max_rail_axle_passages: 1e6,
    };
    s
}

/// Δx of the campaign pair, m, and the factor the second campaign is made with.
const DISTANCE_M: f64 = 400e3;
const TRUE_FACTOR: f64 = 2.5;

/// Writes the three campaigns into `dir`: the fleet's new wheels, then the reference wheels
/// after TRUE_FACTOR·Δx and TRUE_FACTOR·2Δx (repeatability 0.1 mm, the default); returns
/// the manifest path and the exact factor of the first later step.
fn planner_made_campaign(dir: &Path) -> (PathBuf, f64) {
    let scenario = ring();
    let new = Path::new(env!("CARGO_MANIFEST_DIR")).join("fleets/wheels/s1002.csv");
    let mut rows = String::from("vehicle,axle,side,file,date,odometer_km,diameter_mm\n");
    for w in 0..8 {
        let (axle, side) = (w / 2 + 1, if w % 2 == 0 { "a" } else { "b" });
        rows.push_str(&format!(
            "C1,{axle},{side},{},2025-01-10,0,920\n",
            new.display()
        ));
    }
    let mut exact = 0.0;
    let distances = [TRUE_FACTOR * DISTANCE_M, TRUE_FACTOR * DISTANCE_M * 2.0];
    let states = reference_wheel_profiles(&scenario, &distances).unwrap();
    for (k, date) in [(1, "2025-07-10"), (2, "2026-01-10")] {
        let (reached_m, profiles) = &states[0][k - 1];
        if k == 1 {
            exact = reached_m / DISTANCE_M;
        }
        for (w, profile) in profiles.iter().enumerate() {
            let (axle, side) = (w / 2 + 1, if w % 2 == 0 { "a" } else { "b" });
            let file = dir.join(format!("C1_{axle}{side}_{k}.csv"));
            write_csv(&file, profile, "planner-made campaign").unwrap();
            rows.push_str(&format!(
                "C1,{axle},{side},{},{date},{},919\n",
                file.display(),
                k as f64 * DISTANCE_M / 1e3
            ));
        }
    }
    let manifest = dir.join("campaigns.csv");
    std::fs::write(&manifest, rows).unwrap();
    (manifest, exact)
}

#[test]
fn the_posterior_finds_the_factor_a_planner_made_campaign_was_made_with() {
    let dir = std::env::temp_dir().join(format!("railwear-calibration-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (manifest, exact) = planner_made_campaign(&dir);
    let manifest = Manifest::load(&manifest).unwrap();
    let settings = CalibrationSettings {
        max_factor: 3.5,
        ..Default::default()
    };
    let c = calibrate(&ring(), &manifest, settings).unwrap();
    let p = &c.pooled.posterior;
    eprintln!(
        "true factor {exact:.4}; posterior median {:.4}, 90 % [{:.4}, {:.4}], ESS {:.0}, {} pairs",
        p.median,
        p.q05,
        p.q95,
        p.ess,
        c.pairs.len()
    );
    assert_eq!(c.pairs.len(), 16, "every wheel of the coach, twice");
    assert_eq!(c.pooled.pairs, 8, "the second pairs are held out");
    // The data are the model's own states (no noise but the profiles' 6-decimal CSV), so
    // the likelihood peaks at the true factor; with 0.14 mm of assumed error per change the
    // posterior is narrow: its median within 2 % of the truth, the truth inside the 90 %.
    assert!((p.median / exact - 1.0).abs() < 0.02, "median {}", p.median);
    assert!(p.q05 <= exact && exact <= p.q95, "[{}, {}]", p.q05, p.q95);
    assert!(p.ess > 50.0, "ESS {}", p.ess);
    // At κ = 1 (the law as published) the wheel has run 2.5 times less of its path, and
    // Sd only falls along it: the predicted change is smaller than the measured one; at the
    // posterior median it meets it within the measurement error — the held-out pairs too,
    // predicted from the trajectories of their own (CSV-written) start profiles.
    for pred in c.predictions.iter().filter(|p| p.measure == "Sd") {
        let sigma = c.pairs[pred.pair].sigma_m;
        assert!(pred.nominal_m.abs() < pred.measured_m.abs(), "{pred:?}");
        assert!(
            (pred.calibrated_m - pred.measured_m).abs() < 3.0 * sigma,
            "{pred:?}"
        );
    }
    let held: Vec<_> = c.predictions.iter().filter(|p| p.held_out).collect();
    assert_eq!(held.len(), 24);
    let inside = held
        .iter()
        .filter(|p| (p.interval_m.0..=p.interval_m.1).contains(&p.measured_m))
        .count();
    assert!(
        inside >= 22,
        "{inside} of 24 held-out changes inside their 90 % interval"
    );
    // The calibrated scenario carries the posterior and loads, with the same planner.
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/scenario.toml"),
    )
    .unwrap();
    let written = calibrated_scenario_toml(
        &text,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/scenario.toml"),
        &dir,
        p,
    )
    .unwrap();
    let path = dir.join("calibrated.toml");
    std::fs::write(&path, written).unwrap();
    let calibrated = Scenario::load(&path).unwrap();
    assert!((calibrated.planner.wear_median / p.log_mean.exp() - 1.0).abs() < 1e-5);
    assert!((calibrated.planner.wear_log_sd - p.log_sd).abs() < 1e-6);
    // The report: every prediction in the table and the CSV, a plot.
    use railwear::report::calibration_report::{
        calibration_markdown, plot_predicted_vs_measured, predictions_csv,
    };
    let md = calibration_markdown(&c, Path::new("ring.toml"), Path::new("campaigns.csv"));
    assert!(md.contains("| all | 8 |"), "{md}");
    assert!(md.contains("of 24 measured changes lie inside"), "{md}");
    assert_eq!(predictions_csv(&c).lines().count(), 1 + 48);
    plot_predicted_vs_measured(&dir.join("p.svg"), &c).unwrap();
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_command_refuses_a_manifest_without_two_campaigns_and_absurd_draws() {
    use std::process::Command;
    let dir = std::env::temp_dir().join(format!("railwear-calibrate-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let new = Path::new(env!("CARGO_MANIFEST_DIR")).join("fleets/wheels/s1002.csv");
    let manifest = dir.join("one.csv");
    std::fs::write(
        &manifest,
        format!(
            "vehicle,axle,side,file,date,odometer_km,diameter_mm\nC1,1,a,{},2025-01-10,0,920\n",
            new.display()
        ),
    )
    .unwrap();
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/scenario.toml");
    let run = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_railwear"))
            .arg("calibrate")
            .arg(&scenario)
            .arg("--campaigns")
            .arg(&manifest)
            .arg("--out")
            .arg(dir.join("out"))
            .args(extra)
            .output()
            .unwrap()
    };
    let one = run(&[]);
    assert_eq!(one.status.code(), Some(1));
    let err = String::from_utf8_lossy(&one.stderr);
    assert!(
        err.contains("no wheel is measured in two campaigns"),
        "{err}"
    );
    assert!(!dir.join("out").exists(), "nothing written");
    let draws = run(&["--draws", "5"]);
    assert_eq!(draws.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&draws.stderr).contains("--draws 5"));
    std::fs::remove_dir_all(&dir).ok();
}
