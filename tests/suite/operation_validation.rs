//! Fleet files, operation models and scenarios: the bundled scenarios load with the seed 003
//! case they declare; every bad input gives an error naming the file and key; the CLI
//! (`operation sample`, `virtual-track`) exits with 1 and writes nothing on bad input, and
//! writes the same bytes for the same seed.

use crate::common;

use std::path::Path;

use clap::Parser;
use railwear::cli::{run, Cli, CliError};
use railwear::fleet::{Fleet, InitialProfile, VehicleSide};
use railwear::scenario::{OperationalCase, Scenario};

fn run_args(args: &[&str]) -> Result<(), CliError> {
    let mut all = vec!["railwear"];
    all.extend_from_slice(args);
    run(Cli::try_parse_from(all).expect("arguments parse"))
}

/// Loads a scenario made of the line network and `fleet`; returns the error text.
fn scenario_error(name: &str, network: &str, fleet: &str) -> String {
    let dir = common::temp_dir(name);
    let path = common::write_scenario(&dir, network, fleet);
    match Scenario::load(&path) {
        Ok(_) => panic!("expected an error for {name}"),
        Err(e) => e.to_string(),
    }
}

fn fleet_error(name: &str, fleet: &str) -> String {
    let m = scenario_error(name, &common::line_network(), fleet);
    assert!(m.contains("fleet.toml"), "{m}");
    m
}

#[test]
fn bundled_scenarios_load_with_their_declared_case() {
    for file in [
        "default_scenario.toml",
        "tvarbanan_scenario.toml",
        "minuetto_scenario.toml",
    ] {
        let s = Scenario::load(&common::networks_dir().join(file)).unwrap();
        assert_eq!(s.case, OperationalCase::D, "{file}");
    }
    let a32 = Fleet::load(&common::fleets_dir().join("a32.toml")).unwrap();
    assert_eq!(a32.vehicles.len(), 22, "seed 001: 22 vehicles");
    // Seed 001 §4.1: the three wheel profiles one per bogie.
    let v = &a32.vehicles[0];
    let class_of =
        |axle, side| match &v.wheels[railwear::fleet::Vehicle::wheel_index(axle, side)].initial {
            InitialProfile::Class(c) => a32.wheel_classes[*c].id.clone(),
            InitialProfile::File(_) => "file".into(),
        };
    assert_eq!(class_of(1, VehicleSide::A), "new");
    assert_eq!(class_of(4, VehicleSide::B), "worn_28k");
    assert_eq!(class_of(6, VehicleSide::A), "worn_51k");
    // Max loaded mass of seed 001 Table 3-3 from tare + 211 persons × 75 kg = 53.4 t: the
    // table's 53.5 t is given to 0.1 t.
    let t = &a32.vehicle_types[0];
    assert!(((t.tare_kg + t.payload.max_payload_kg) / 1000.0 - 53.5).abs() <= 0.1);
}

#[test]
fn the_line_scenario_is_case_d_and_a_deterministic_one_is_case_b() {
    let dir = common::temp_dir("case");
    let path = common::write_scenario(
        &dir,
        &common::line_network(),
        &common::fleet_text(4, common::LINE_OPERATION),
    );
    assert_eq!(Scenario::load(&path).unwrap().case, OperationalCase::D);
    let rigid = common::LINE_OPERATION
        .replace(
            "{ distribution = \"gamma\", shape = 9.0, scale_min = 1.0 }",
            "{ distribution = \"deterministic\", value_min = 9.0 }",
        )
        .replace(
            "{ distribution = \"exponential\", mean_min = 8.0 }",
            "{ distribution = \"deterministic\", value_min = 8.0 }",
        )
        .replace("back = { out = 0.7, short = 0.3 }", "back = { out = 1.0 }")
        .replace(
            "entry = { out = 0.5, short = 0.5 }",
            "entry = { out = 1.0 }",
        )
        .replace(
            "short = { short_back = 1.0 }\nshort_back = { out = 0.5, short = 0.5 }",
            "",
        );
    let path = common::write_scenario(
        &dir,
        &common::line_network(),
        &common::fleet_text(4, &rigid),
    );
    assert_eq!(Scenario::load(&path).unwrap().case, OperationalCase::B);
    // Declaring another case than the files express is an error.
    let declared = common::fleet_text(4, &rigid).replace(
        "name = \"test fleet\"",
        "name = \"test fleet\"\noperational_case = \"d\"",
    );
    let m = fleet_error("case-mismatch", &declared);
    assert!(
        m.contains("operational_case = \"d\"") && m.contains("case (b)"),
        "{m}"
    );
}

#[test]
fn bad_fleet_files_name_file_and_key() {
    let base = common::fleet_text(4, common::LINE_OPERATION);
    let cases: Vec<(String, &str)> = vec![
        (base.replace("vehicle_type = \"tram\"\nwheel_class", "vehicle_type = \"bus\"\nwheel_class"), "vehicle_series[0].vehicle_type = \"bus\": unknown vehicle type"),
        (base.replace("wheel_class = \"new\"", "wheel_class = \"old\""), "vehicle_series[0].wheel_class = \"old\": unknown wheel class"),
        (base.replace("vehicles/sirio.toml", "vehicles/none.toml"), "vehicle_type[0].model = \"vehicles/none.toml\": the file does not exist"),
        (base.replace("wheels/s1002.csv", "rails/uic60_1in40.csv"), "the profile is a rail profile"),
        (base.replace("max = 1.0", "max = 1.5"), "vehicle_type[0].payload.load_factor.max = 1.5"),
        (base.replace("tare_t = 30.0", "tare_t = -1.0"), "vehicle_type[0].tare_t = -1 t"),
        (base.replace("scrap_diameter_mm = 600.0", "scrap_diameter_mm = 700.0"), "larger than the scrap diameter"),
        (base.replace("axles = 2", "axles = 0"), "vehicle_type[0].axles = 0"),
        (base.replace("limits = \"en15313\"", "limits = \"en15313\"\nsd_min_mm = 60.0"), "reprofiling.sd_min_mm = 60 mm"),
        (base.replace("[[vehicle_series]]", "[[vehicle]]\nid = \"V1\"\nvehicle_type = \"tram\"\nwheel_class = \"new\"\n\n[[vehicle_series]]"), "duplicate id"),
        (
            base.replace("[reprofiling]", "[[other_traffic]]\nid = \"x\"\nvehicle_type = \"tram\"\nnodes = [\"A\", \"B\"]\nruns_per_day = 2.0\nwheel_classes = { new = 0.7 }\n\n[reprofiling]"),
            "other_traffic[0].wheel_classes: probabilities sum to 0.7",
        ),
        (
            base.replace("[reprofiling]", "[[other_traffic]]\nid = \"x\"\nvehicle_type = \"tram\"\nnodes = [\"A\", \"B\"]\nruns_per_day = 2.0\nwheel_classes = { new = 1.5 }\n\n[reprofiling]"),
            "other_traffic[0].wheel_classes.new = 1.5",
        ),
        (
            base.replace("[reprofiling]", "[[other_traffic]]\nid = \"x\"\nvehicle_type = \"tram\"\nnodes = [\"A\", \"C\"]\nruns_per_day = 2.0\nwheel_classes = { new = 1.0 }\n\n[reprofiling]"),
            "other_traffic[0].nodes[0..1]: no section joins \"A\" and \"C\"",
        ),
    ];
    for (i, (fleet, expected)) in cases.iter().enumerate() {
        let m = fleet_error(&format!("fleet-{i}"), fleet);
        assert!(
            m.contains(expected),
            "case {i}: expected '{expected}' in: {m}"
        );
    }
}

#[test]
fn bad_operation_models_name_the_key() {
    let base = common::LINE_OPERATION;
    let cases: Vec<(String, &str)> = vec![
        (base.replace("nodes = [\"A\", \"B\", \"C\", \"D\"]", "nodes = [\"A\", \"C\", \"D\"]"), "operation.route[0].nodes[0..1]: no section joins \"A\" and \"C\""),
        (base.replace("back = { out = 0.7, short = 0.3 }", "back = { out = 0.7, short = 0.2 }"), "operation.transition.back: the row of P sums to 0.9"),
        (base.replace("back = { out = 0.7, short = 0.3 }", "back = { out = 1.3, short = -0.3 }"), "operation.transition.back (entry"),
        (base.replace("out = { back = 1.0 }", "out = { short = 1.0 }"), "operation.transition.out.short: route \"short\" starts at \"A\" but route \"out\" ends at \"D\""),
        (base.replace("out = { back = 1.0 }", "out = { nowhere = 1.0 }"), "operation.transition.out.nowhere = \"nowhere\": unknown route"),
        (base.replace("shape = 9.0, scale_min = 1.0", "shape = 9.0, scale_min = 0.0"), "operation.route[0].sojourn.scale_min = 0"),
        (base.replace("shape = 2.0, scale_min = 4.0", "shape = -2.0, scale_min = 4.0"), "operation.route[2].sojourn.shape = -2"),
        (base.replace("[0, 0, 0, 0, 0, 2, 3, 4, 4,", "[0, 0, 0, 0, 0, 2, 3, 9, 4,"), "operation.service.vehicles_in_service[7] = 9"),
        (base.replace("[0, 0, 0, 0, 0, 2, 3, 4, 4,", "[0, 0, 0, 0, 2, 3, 4, 4,"), "give 24 values"),
        (base.replace("pull_in = [\"pull_in\"]", "pull_in = [\"back\"]"), "pull-in route \"back\" ends at \"A\", not at the depot"),
        (base.replace("entry = { out = 0.5, short = 0.5 }", "entry = { back = 1.0 }"), "operation.service.entry.back"),
        (base.replace("distribution = \"weibull\"", "distribution = \"cauchy\""), "cauchy"),
    ];
    for (i, (operation, expected)) in cases.iter().enumerate() {
        let m = fleet_error(&format!("operation-{i}"), &common::fleet_text(4, operation));
        assert!(
            m.contains(expected),
            "case {i}: expected '{expected}' in: {m}"
        );
    }
}

fn sample_args<'a>(scenario: &'a str, out: &'a str, seed: &'a str) -> Vec<&'a str> {
    vec![
        "operation",
        "sample",
        scenario,
        "--days",
        "3",
        "--seed",
        seed,
        "--out",
        out,
    ]
}

#[test]
fn cli_sample_writes_parquet_and_csv_reproducibly() {
    let dir = common::temp_dir("operation-cli");
    let scenario = common::write_scenario(
        &dir,
        &common::line_network(),
        &common::fleet_text(4, common::LINE_OPERATION),
    );
    let (a, b) = (dir.join("a"), dir.join("b"));
    run_args(&sample_args(
        scenario.to_str().unwrap(),
        a.to_str().unwrap(),
        "5",
    ))
    .unwrap();
    run_args(&sample_args(
        scenario.to_str().unwrap(),
        b.to_str().unwrap(),
        "5",
    ))
    .unwrap();
    for table in [
        "route_visits",
        "section_runs",
        "rail_passages",
        "rail_mix",
        "wheel_section_km",
        "wheel_curve_km",
    ] {
        for ext in ["parquet", "csv"] {
            let name = format!("{table}.{ext}");
            let x = std::fs::read(a.join(&name)).unwrap();
            assert!(!x.is_empty(), "{name}");
            assert_eq!(
                x,
                std::fs::read(b.join(&name)).unwrap(),
                "{name}: same seed, same bytes"
            );
        }
    }
    assert_eq!(
        &std::fs::read(a.join("rail_passages.parquet")).unwrap()[..4],
        b"PAR1"
    );
    // The CSV agrees with the library's accounting.
    let s = Scenario::load(&scenario).unwrap();
    let sample = s
        .sample_operation(railwear::operation::SampleSettings {
            seed: 5,
            sample: 0,
            horizon_days: 3,
        })
        .unwrap();
    let csv = std::fs::read_to_string(a.join("section_runs.csv")).unwrap();
    let runs: usize = sample.histories.iter().map(|h| h.runs.len()).sum();
    assert_eq!(
        csv.lines().count(),
        runs + 1,
        "header and one row per section run"
    );
    // Running again into the same folder needs --overwrite; without it nothing changes.
    let again = sample_args(scenario.to_str().unwrap(), a.to_str().unwrap(), "6");
    let e = run_args(&again).unwrap_err();
    assert_eq!(e.exit_code(), 1);
    assert!(e.to_string().contains("--overwrite"), "{e}");
    let same =
        |name: &str| std::fs::read(a.join(name)).unwrap() == std::fs::read(b.join(name)).unwrap();
    assert!(same("section_runs.csv"));
    let mut again = again;
    again.push("--overwrite");
    run_args(&again).unwrap();
    assert_ne!(
        std::fs::read(a.join("section_runs.csv")).unwrap(),
        std::fs::read(b.join("section_runs.csv")).unwrap()
    );
}

#[test]
fn cli_bad_input_exits_with_1_and_writes_nothing() {
    let dir = common::temp_dir("operation-cli-bad");
    let fleet = common::fleet_text(
        4,
        &common::LINE_OPERATION.replace("out = { back = 1.0 }", "out = { back = 0.5 }"),
    );
    let scenario = common::write_scenario(&dir, &common::line_network(), &fleet);
    let out = dir.join("out");
    let e = run_args(&sample_args(
        scenario.to_str().unwrap(),
        out.to_str().unwrap(),
        "1",
    ))
    .unwrap_err();
    assert_eq!(e.exit_code(), 1);
    assert!(e.to_string().contains("operation.transition.out"), "{e}");
    let vt_out = dir.join("vt");
    let e = run_args(&[
        "virtual-track",
        scenario.to_str().unwrap(),
        "--out",
        vt_out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert_eq!(e.exit_code(), 1);
    assert!(!out.exists() && !vt_out.exists());
    // A missing scenario file, and --days 0.
    let e = run_args(&sample_args(
        dir.join("none.toml").to_str().unwrap(),
        out.to_str().unwrap(),
        "1",
    ))
    .unwrap_err();
    assert_eq!(e.exit_code(), 1);
    let good = common::write_scenario(
        &dir.join("good"),
        &common::line_network(),
        &common::fleet_text(2, common::LINE_OPERATION),
    );
    let e = run_args(&[
        "operation",
        "sample",
        good.to_str().unwrap(),
        "--days",
        "0",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert_eq!(e.exit_code(), 1);
    let e = run_args(&[
        "virtual-track",
        good.to_str().unwrap(),
        "--classes",
        "0",
        "--out",
        vt_out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert_eq!(e.exit_code(), 1);
    assert!(!out.exists() && !vt_out.exists());
    assert!(!leftovers(&dir), "no temporary folders left behind");
}

fn leftovers(dir: &Path) -> bool {
    std::fs::read_dir(dir).unwrap().any(|e| {
        e.unwrap()
            .file_name()
            .to_string_lossy()
            .contains(".partial-")
    })
}

#[test]
fn cli_virtual_track_writes_the_table_and_markdown() {
    let dir = common::temp_dir("vt-cli");
    let out = dir.join("vt");
    let scenario = common::networks_dir().join("default_scenario.toml");
    // The planner's wear check (tests/suite/virtual_track_wear.rs) would add ≈ 1 min here.
    run_args(&[
        "virtual-track",
        scenario.to_str().unwrap(),
        "--no-wear-check",
        "--classes",
        "5",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    let md = std::fs::read_to_string(out.join("virtual_track.md")).unwrap();
    assert!(
        md.contains("| R min (m) |") && md.contains("KS distance"),
        "{md}"
    );
    let csv = std::fs::read_to_string(out.join("virtual_track.csv")).unwrap();
    assert!(csv.starts_with("radius_min_m,radius_max_m,mean_radius_m,cant_range_mm,cant_mm,speed_kmh,weight_percent"), "{csv}");
    let weights: f64 = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap().parse::<f64>().unwrap())
        .sum();
    assert!((weights - 100.0).abs() < 1e-9);
    // From a sampled history instead of the stationary expectation.
    run_args(&[
        "virtual-track",
        scenario.to_str().unwrap(),
        "--no-wear-check",
        "--days",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--overwrite",
    ])
    .unwrap();
    assert!(std::fs::read_to_string(out.join("virtual_track.md"))
        .unwrap()
        .contains("sampled history, 2 days"));
}

/// A fleet of other traffic only (no vehicle simulated wheel by wheel).
fn other_traffic_fleet(variation: &str) -> String {
    format!(
        r#"
[fleet]
name = "other traffic only"

[[vehicle_type]]
id = "freight"
model = "vehicles/sirio.toml"
axles = 4
wheel_diameter_mm = 920.0
tare_t = 20.0
[vehicle_type.payload]
max_payload_t = 60.0
load_factor = {{ distribution = "deterministic", value = 0.5 }}

[[wheel_class]]
id = "new"
profile = "wheels/s1002.csv"
[[wheel_class]]
id = "worn"
profile = "wheels/s1002.csv"

[[other_traffic]]
id = "freight"
vehicle_type = "freight"
nodes = ["A", "B", "C"]
runs_per_day = 10.0
both_directions = true
wheel_classes = {{ new = 0.5, worn = 0.5 }}
variation = {variation}

[reprofiling]
limits = "en15313"
turning_base_loss_mm = 2.0
turning_loss_per_sd_mm = 3.0
scrap_diameter_mm = 840.0
"#
    )
}

#[test]
fn cases_a_and_c_and_class_schedules() {
    let dir = common::temp_dir("cases-ac");
    let fixed = common::write_scenario(
        &dir.join("a"),
        &common::line_network(),
        &other_traffic_fleet("{ kind = \"fixed\" }"),
    );
    let s = Scenario::load(&fixed).unwrap();
    assert_eq!(s.case, OperationalCase::A);
    let sample = s
        .sample_operation(railwear::operation::SampleSettings {
            seed: 1,
            sample: 0,
            horizon_days: 10,
        })
        .unwrap();
    let ab = s.network.section_index("AB").unwrap();
    let rail = sample.account.rail(
        ab,
        railwear::network::TrackUse::ForwardTrack,
        railwear::network::RailSide::Left,
    );
    // 10 runs a day × 10 days × 4 axles, half on each class; 40 t each run.
    assert_eq!(rail.axle_passages, 400.0);
    assert_eq!(rail.wheels_by_class, vec![200.0, 200.0, 0.0]);
    assert!((rail.gross_tonnes - 100.0 * 50.0).abs() < 1e-9);
    // A schedule: all new wheels for days 0–4, all worn from day 5.
    let schedule = "{ kind = \"schedule\", periods = [{ from_day = 0.0, wheel_classes = { new = 1.0 } }, { from_day = 5.0, wheel_classes = { worn = 1.0 } }] }";
    let path = common::write_scenario(
        &dir.join("c"),
        &common::line_network(),
        &other_traffic_fleet(schedule),
    );
    let s = Scenario::load(&path).unwrap();
    assert_eq!(s.case, OperationalCase::C);
    let sample = s
        .sample_operation(railwear::operation::SampleSettings {
            seed: 1,
            sample: 0,
            horizon_days: 10,
        })
        .unwrap();
    let rail = sample.account.rail(
        ab,
        railwear::network::TrackUse::ReverseTrack,
        railwear::network::RailSide::Right,
    );
    assert_eq!(rail.wheels_by_class, vec![200.0, 200.0, 0.0]);
    // Dirichlet: every day's mix sums to one, so the class counts sum to the axle passages.
    let path = common::write_scenario(
        &dir.join("d"),
        &common::line_network(),
        &other_traffic_fleet("{ kind = \"dirichlet\", concentration = 20.0 }"),
    );
    let s = Scenario::load(&path).unwrap();
    assert_eq!(s.case, OperationalCase::C);
    let sample = s
        .sample_operation(railwear::operation::SampleSettings {
            seed: 1,
            sample: 0,
            horizon_days: 10,
        })
        .unwrap();
    let rail = sample.account.rail(
        ab,
        railwear::network::TrackUse::ForwardTrack,
        railwear::network::RailSide::Left,
    );
    assert!((rail.wheels_by_class.iter().sum::<f64>() - 400.0).abs() < 1e-9);
    assert_ne!(rail.wheels_by_class[0], 200.0, "the mix varies");
    // A schedule that does not start at day 0 is an error.
    let late = schedule.replace("from_day = 0.0", "from_day = 1.0");
    let m = fleet_error("late-schedule", &other_traffic_fleet(&late));
    assert!(
        m.contains("other_traffic[0].variation.periods[0].from_day = 1 day"),
        "{m}"
    );
}
