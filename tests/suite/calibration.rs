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
        let (reached_m, profiles) = &states.per_set[0][k - 1];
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

/// The ring's new coach (campaign 1, exact: repeatability 1 µm) and `later` campaigns
/// of it (repeatability 0.1 mm) `interval_m` apart, rows in `dir`; each later campaign's
/// profiles are `profiles[k]` with the noise of seed `seed + k`. Returns the manifest.
fn noisy_campaigns(
    dir: &Path,
    later: &[Vec<railwear::profile::Profile>],
    interval_m: f64,
    seed: u64,
) -> Manifest {
    use railwear::calibrate::synthetic::with_noise;
    use rand::SeedableRng;
    std::fs::create_dir_all(dir).unwrap();
    let new = Path::new(env!("CARGO_MANIFEST_DIR")).join("fleets/wheels/s1002.csv");
    let mut rows =
        String::from("vehicle,axle,side,file,date,odometer_km,diameter_mm,repeatability_mm\n");
    for w in 0..8 {
        let (axle, side) = (w / 2 + 1, if w % 2 == 0 { "a" } else { "b" });
        rows.push_str(&format!(
            "C1,{axle},{side},{},2025-01-10,0,920,0.001\n",
            new.display()
        ));
    }
    for (k, profiles) in later.iter().enumerate() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + k as u64);
        let date = chrono::NaiveDate::from_ymd_opt(2025, 1, 10).unwrap()
            + chrono::Duration::days(91 * (k as i64 + 1));
        for (w, profile) in profiles.iter().enumerate() {
            let (axle, side) = (w / 2 + 1, if w % 2 == 0 { "a" } else { "b" });
            let file = dir.join(format!("C1_{axle}{side}_{}.csv", k + 2));
            let noisy = with_noise(profile, NOISE_M, &mut rng).unwrap();
            write_csv(&file, &noisy, "noisy planner-made campaign").unwrap();
            rows.push_str(&format!(
                "C1,{axle},{side},{},{date},{},919,0.1\n",
                file.display(),
                (k + 1) as f64 * interval_m / 1e3
            ));
        }
    }
    let manifest = dir.join("campaigns.csv");
    std::fs::write(&manifest, rows).unwrap();
    Manifest::load(&manifest).unwrap()
}

/// Smooth profile noise of 0.05 mm RMS ([`railwear::calibrate::synthetic::with_noise`]):
/// its effect on a measure stays below the 0.1 mm repeatability the later campaigns state
/// (printed), so the 90 % intervals may be conservative, not too narrow.
const NOISE_M: f64 = 0.05e-3;

#[test]
fn the_true_factor_lies_in_the_90_percent_interval_of_most_noisy_replicates() {
    use railwear::calibrate::{calibrate_on, reference_paths, wheel_pairs};
    let dir = std::env::temp_dir().join(format!("railwear-coverage-{}", std::process::id()));
    let scenario = ring();
    let states = reference_wheel_profiles(&scenario, &[TRUE_FACTOR * DISTANCE_M]).unwrap();
    let (reached_m, exact) = &states.per_set[0][0];
    let truth = reached_m / DISTANCE_M;
    let settings = CalibrationSettings {
        max_factor: 3.5,
        ..Default::default()
    };
    // Every replicate's pairs start from the same new wheels over the same Δx: their
    // reference paths are computed once.
    let first = noisy_campaigns(&dir.join("r0"), std::slice::from_ref(exact), DISTANCE_M, 0);
    let (pairs0, _) = wheel_pairs(&first, &scenario.fleet).unwrap();
    let paths = reference_paths(&scenario, &pairs0, settings.max_factor, &mut Vec::new()).unwrap();
    let (mut inside, mut errors) = (0, Vec::new());
    for r in 0..20u64 {
        let manifest = noisy_campaigns(
            &dir.join(format!("r{r}")),
            std::slice::from_ref(exact),
            DISTANCE_M,
            1000 * r,
        );
        let (pairs, _) = wheel_pairs(&manifest, &scenario.fleet).unwrap();
        assert_eq!(pairs.len(), pairs0.len());
        for (p, q) in pairs.iter().zip(&pairs0) {
            assert_eq!(
                (p.axle, p.side, p.distance_m),
                (q.axle, q.side, q.distance_m)
            );
            assert_eq!(p.from.resolved, q.from.resolved, "the same start");
            errors.push(p.measured_m[0] - q.measured_m[0]);
        }
        let c = calibrate_on(pairs, &paths, &manifest.dates(), settings, Vec::new()).unwrap();
        let p = &c.pooled.posterior;
        let hit = p.q05 <= truth && truth <= p.q95;
        inside += usize::from(hit);
        eprintln!(
            "replicate {r:2}: median {:.4}, 90 % [{:.4}, {:.4}], ESS {:.0}{}",
            p.median,
            p.q05,
            p.q95,
            p.ess,
            if hit { "" } else { "  (misses the truth)" }
        );
    }
    // The noise's spread of the measured Sd change between replicates (its effect on Sd).
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let sd =
        (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (errors.len() - 1) as f64).sqrt();
    eprintln!(
        "true factor {truth:.4}: inside the 90 % interval in {inside} of 20 replicates; the \
         noise moves the Sd change by {:.3} mm (sd between replicates)",
        sd * 1e3
    );
    assert!(
        sd < 0.1e-3,
        "the noise must stay within the stated repeatability"
    );
    // Issue 19: 16–20 of 20 (a binomial 90 % coverage gives fewer than 16 with p ≈ 0.04).
    assert!((16..=20).contains(&inside), "{inside} of 20");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_posterior_narrows_as_campaigns_are_added() {
    let dir = std::env::temp_dir().join(format!("railwear-narrowing-{}", std::process::id()));
    let scenario = ring();
    // 150 km between campaigns: the fourth campaign's wheels (κ × 450 km) are still inside
    // EN 15313's Sd max, which the ring's tread wear reaches by κ × 800 km.
    const INTERVAL_M: f64 = 150e3;
    let distances: Vec<f64> = (1..=3)
        .map(|k| TRUE_FACTOR * INTERVAL_M * k as f64)
        .collect();
    let states = reference_wheel_profiles(&scenario, &distances).unwrap();
    let later: Vec<Vec<railwear::profile::Profile>> =
        states.per_set[0].iter().map(|(_, p)| p.clone()).collect();
    let settings = CalibrationSettings {
        max_factor: 3.5,
        ..Default::default()
    };
    let width = |campaigns: usize| {
        let manifest = noisy_campaigns(
            &dir.join(format!("c{campaigns}")),
            &later[..campaigns - 1],
            INTERVAL_M,
            7,
        );
        let c = calibrate(&scenario, &manifest, settings).unwrap();
        let p = &c.pooled.posterior;
        eprintln!(
            "{campaigns} campaigns ({} fitted pairs): median {:.4}, 90 % [{:.4}, {:.4}], width \
             {:.4}, notes {:?}",
            c.pooled.pairs,
            p.median,
            p.q05,
            p.q95,
            p.q95 - p.q05,
            c.notes
        );
        p.q95 - p.q05
    };
    // Two campaigns fit one pair per wheel; four fit two (the last is held out).
    let (two, four) = (width(2), width(4));
    assert!(
        four < two,
        "width {four} with four campaigns, {two} with two"
    );
    std::fs::remove_dir_all(&dir).ok();
}
