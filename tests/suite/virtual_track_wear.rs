//! The planner's wear check of the virtual track (issue 8, item 5) on a small test line
//! (`tests/data/vt_wear/`: a single-track R 400 m arc L1, an R 600 m arc L2 of the same cant
//! (80 mm) and speed (70 km/h), a straight depot spur D1; one Manchester coach; two friction states weighted
//! 1/4, 3/4; one curve class):
//!
//! * when every curved piece is one situation run equally in both directions, the virtual
//!   track's class is that situation and both hands weigh the same: the two sides agree;
//! * with two radii in one class, the full network's rate is the traffic-weighted mean of the
//!   loads of each radius, computed here from `QuasiStaticCore::loads` directly, and the
//!   virtual track's error is reported;
//! * the command line: the check by default, `--no-wear-check`, and bad input named.
//!
//! Each run solves at most 6 situations × 2 friction states (≈ 10–100 ms a solve).

use std::path::{Path, PathBuf};
use std::process::Command;

use railwear::network::{virtual_track, Direction};
use railwear::operation::LeadingEnd;
use railwear::planner::quasi_static::{model_at_mean_payload, CurveCase, QuasiStaticCore};
use railwear::planner::virtual_check::{WearCheck, WearCheckReport};
use railwear::profile::io::{read_profile, ReadOptions};
use railwear::profile::{Profile, ProfileKind};
use railwear::report::virtual_track_wear::wear_check_markdown;
use railwear::scenario::Scenario;
use railwear::vehicle::setup::Rails;
use railwear::vehicle::VehicleModel;
use railwear::wear::WearGrid;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn scenario() -> Scenario {
    Scenario::load(&root("tests/data/vt_wear/scenario.toml")).unwrap()
}

/// Sections in file order: L1, L2, D1.
fn section_index(s: &Scenario, id: &str) -> usize {
    s.network.section_index(id).unwrap()
}

/// Passes [forward, reverse] per section from (id, passes) pairs, zero elsewhere.
fn passes(s: &Scenario, given: &[(&str, [f64; 2])]) -> Vec<[f64; 2]> {
    let mut p = vec![[0.0; 2]; s.network.sections().len()];
    for (id, n) in given {
        p[section_index(s, id)] = *n;
    }
    p
}

fn check(s: &Scenario, p: &[[f64; 2]]) -> WearCheckReport {
    let vt = virtual_track(&s.network, p, &s.virtual_track).unwrap();
    assert_eq!(vt.classes.iter().filter(|c| !c.straight).count(), 1);
    WearCheck::new(s, &vt, p).unwrap().run(&|| {})
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// L1 run once each way, the straight spur once each way: the network's curved pieces are
/// one radius, cant and speed, half left and half right of travel, and so is the virtual
/// track's class. Tolerance 1e-9 relative: the class's R_k, h_k, V_k are recomputed from
/// weighted sums (R_k = 1/(Σw|κ|/Σw), V_k = √(Σwv²|κ|/(Σw|κ|_k))), which may differ from
/// the pieces' values in the last bits. On this line they come out equal to the bit, so both
/// sides share the two solves and the test checks the weights, the hand split and the
/// normalisation (an error there would show at 1e-3 or above: the wheels' loads differ by
/// far more between hands). (Were the bits to differ, a converged solve would move by
/// Newton's stopping tolerance only, ~1e-10 relative for a 1-ulp input change; the coach at
/// its mean payload does not converge on this curve but stalls at ≈ 8e-4 of its weight, so
/// the bit-equal inputs are what the tolerance rests on.)
#[test]
fn one_situation_per_hand_gives_the_full_networks_wear() {
    let s = scenario();
    let p = passes(&s, &[("L1", [1.0, 1.0]), ("D1", [1.0, 1.0])]);
    let report = check(&s, &p);
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    // The coach at its mean payload stalls on this curve at ≈ 8e-4 of its weight (accepted
    // below 5e-3): the equality below then rests on the two sides sharing the same solves.
    assert!(report.worst_residual < 5e-3, "{}", report.worst_residual);
    let t = &report.types[0];
    assert_eq!(t.wheels.len(), 8);
    let mean = t.mean_area_mm2_per_1000km;
    assert!(mean.full > 0.0);
    assert!(relative(mean.virtual_track, mean.full) < 1e-9, "{mean:?}");
    let depth = t.mean_max_depth_mm_per_1000km;
    assert!(
        relative(depth.virtual_track, depth.full) < 1e-9,
        "{depth:?}"
    );
    for w in &t.wheels {
        for r in [w.area_mm2_per_1000km, w.max_depth_mm_per_1000km] {
            assert!(
                relative(r.virtual_track, r.full) < 1e-9,
                "{}: {r:?}",
                w.wheel
            );
        }
    }
    assert!(mean.relative_error().unwrap().abs() < 1e-9);
}

/// The loads' fleet-mean worn area per metre run (m²/m) of one situation.
fn mean_area(
    core: &mut QuasiStaticCore,
    wheels: &[Profile],
    rails: &Rails,
    case: &CurveCase,
) -> f64 {
    let loads = core.loads(wheels, rails, case, true, None).unwrap();
    let areas: Vec<f64> = loads
        .wheels
        .iter()
        .zip(wheels)
        .map(|(l, w)| l.area(&WearGrid::new(w)))
        .collect();
    areas.iter().sum::<f64>() / areas.len() as f64
}

fn profile(path: &Path, kind: ProfileKind) -> Profile {
    let options = ReadOptions {
        kind: Some(kind),
        ..Default::default()
    };
    read_profile(path, options).unwrap().profile
}

/// L1 (R 400 m) once each way, L2 (R 600 m) twice forward and once in reverse, the spur once
/// each way: one curve class of two radii. The full network's fleet-mean area rate must be
/// Σ_μ w_μ Σ_s (n_s L_s / Σ n L) · area_s, computed here from each radius's loads.
/// Tolerance 1e-12 relative: the same solves in the same order of operations up to the
/// summation order of a handful of terms (rounding ~1e-16 each). The virtual track's one
/// class at the mean curvature cannot reproduce wear that is not linear in curvature: its
/// error is nonzero (above 1e-4, well above rounding) and in the summary.
#[test]
fn two_radii_in_one_class_weighted_against_direct_loads() {
    let s = scenario();
    let p = passes(
        &s,
        &[("L1", [1.0, 1.0]), ("L2", [2.0, 1.0]), ("D1", [1.0, 1.0])],
    );
    let report = check(&s, &p);
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    // 4 network situations (±400, ±600 m) and the class's two hands.
    assert_eq!(report.situations, 6);
    let length = |id: &str| s.network.section(section_index(&s, id)).length_m();
    let (l1, l2, d1) = (length("L1"), length("L2"), length("D1"));
    let total = 2.0 * l1 + 3.0 * l2 + 2.0 * d1;
    // (signed radius relative to travel, cant, speed, vehicle-km weight) with the network's
    // own values (its one piece per arc): a solve's loads move by ~1e-10 relative when an
    // input moves by one ulp (Newton's stopping tolerance), so 600 m written here instead of
    // 1/(1/600 m) would not meet 1e-12. L1 and L2 are left curves looking forward.
    let arc = |id: &str, direction: Direction| {
        let section = s.network.section(section_index(&s, id));
        let piece = section.pieces()[0];
        let sign = if direction == Direction::Forward {
            1.0
        } else {
            -1.0
        };
        (
            sign / piece.curvature_per_m,
            piece.cant_outer_m(),
            section.speed_mps(direction),
        )
    };
    let situations = [
        (arc("L1", Direction::Forward), l1),
        (arc("L1", Direction::Reverse), l1),
        (arc("L2", Direction::Forward), 2.0 * l2),
        (arc("L2", Direction::Reverse), l2),
    ];
    assert!((situations[2].0 .0 - 600.0).abs() < 1e-9);
    let fleet = &s.fleet;
    // At the type's mean payload, as the wear check loads its vehicles.
    let empty = VehicleModel::load(&fleet.vehicle_types[0].model).unwrap();
    let model = model_at_mean_payload(&empty, &fleet.vehicle_types[0]).unwrap();
    let wheel = profile(&fleet.wheel_classes[0].profile, ProfileKind::Wheel);
    let wheels = vec![wheel; 8];
    let section = s.network.section(0);
    let rails = Rails {
        profiles: [
            profile(&section.rails[0].profile, ProfileKind::Rail),
            profile(&section.rails[1].profile, ProfileKind::Rail),
        ],
        gauge_m: section.geometry.nominal_gauge_m(),
        inclination: Rails::standard().inclination,
    };
    let mut core = QuasiStaticCore::new(&model, s.planner.wear_law);
    let mut expected = 0.0;
    for &(mu, w_mu) in &s.planner.friction {
        for &((radius_m, cant_m, speed_mps), weight) in &situations {
            let case = CurveCase {
                radius_m,
                cant_m,
                speed_mps,
                leading: LeadingEnd::One,
                friction: [mu; 2],
                lubrication: Default::default(),
                track_section: None,
                payload_state: 0,
            };
            expected += w_mu * weight / total * mean_area(&mut core, &wheels, &rails, &case);
        }
    }
    // m²/m → mm² per 1000 km.
    expected *= 1e12;
    let mean = report.types[0].mean_area_mm2_per_1000km;
    assert!(
        relative(mean.full, expected) < 1e-12,
        "{} vs {expected}",
        mean.full
    );
    let error = mean.relative_error().unwrap();
    assert!(error.abs() > 1e-4, "{mean:?}");
    let md = wear_check_markdown(&report, &s.planner.friction);
    assert!(md.contains(&format!("{:+.2} %", error * 100.0)), "{md}");
    assert!(md.contains("6 distinct situations"), "{md}");
}

fn railwear(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(args)
        .output()
        .unwrap()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-vtwear-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The command runs the check by default and writes its table; `--no-wear-check` skips it.
#[test]
fn the_command_checks_by_default_and_skips_on_request() {
    let scenario = root("tests/data/vt_wear/scenario.toml");
    let scenario = scenario.to_str().unwrap();
    let checked = temp("checked");
    let out = railwear(&[
        "virtual-track",
        scenario,
        "--out",
        checked.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(checked.join("virtual_track_wear.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "vehicle_type,wheel,full_area_mm2_per_1000km,virtual_area_mm2_per_1000km,area_relative_error,full_max_depth_mm_per_1000km,virtual_max_depth_mm_per_1000km,max_depth_relative_error"
    );
    // Eight wheels and the mean.
    assert_eq!(csv.lines().count(), 1 + 9);
    assert!(checked.join("virtual_track_wear.parquet").is_file());
    let md = std::fs::read_to_string(checked.join("virtual_track.md")).unwrap();
    assert!(md.contains("## Wear check"), "{md}");
    let skipped = temp("skipped");
    let out = railwear(&[
        "virtual-track",
        scenario,
        "--no-wear-check",
        "--out",
        skipped.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(skipped.join("virtual_track.csv").is_file());
    assert!(!skipped.join("virtual_track_wear.csv").exists());
    let md = std::fs::read_to_string(skipped.join("virtual_track.md")).unwrap();
    assert!(md.contains("skipped (--no-wear-check)"), "{md}");
    std::fs::remove_dir_all(&checked).ok();
    std::fs::remove_dir_all(&skipped).ok();
}

/// A fleet whose axle count disagrees with its vehicle model stops the check with a user
/// error (exit 1) naming the fleet file, the key and the value, before any solve.
#[test]
fn an_axle_count_the_model_does_not_have_is_named() {
    let dir = temp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let data = root("tests/data/vt_wear");
    let fleet = std::fs::read_to_string(data.join("fleet.toml"))
        .unwrap()
        .replace("axles = 4", "axles = 6")
        .replace(
            "\"../../../fleets/",
            &format!("\"{}/", root("fleets").display()),
        );
    std::fs::write(dir.join("bad_fleet.toml"), fleet).unwrap();
    let scenario = std::fs::read_to_string(data.join("scenario.toml"))
        .unwrap()
        .replace(
            "\"network.toml\"",
            &format!("{:?}", data.join("network.toml")),
        )
        .replace("\"fleet.toml\"", "\"bad_fleet.toml\"");
    std::fs::write(dir.join("scenario.toml"), scenario).unwrap();
    let out_dir = dir.join("out");
    let out = railwear(&[
        "virtual-track",
        dir.join("scenario.toml").to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad_fleet.toml") && err.contains("vehicle_type[0].axles = 6"),
        "{err}"
    );
    assert!(err.contains("4 wheelsets"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
