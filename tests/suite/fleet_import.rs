//! Measurement campaigns (issue 19 item 2): the manifest reader, the fleet's latest measured
//! state, and `railwear fleet import`, on manifests written here against the bundled Sirio
//! fleet. References: the manifest's own rows (which campaign is latest is a fact of the
//! file), the fleet loaded back from the written file, and one error per kind of bad row
//! naming its line, column and value.

use std::path::{Path, PathBuf};
use std::process::Command;

use railwear::fleet::campaign::{CampaignError, Manifest, MeasuredFleet};
use railwear::fleet::{Fleet, InitialProfile, Vehicle, VehicleSide};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh folder with two measured wheel profiles under `2025-03/`.
fn campaign_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-fleet-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(dir.join("2025-03")).unwrap();
    for (from, to) in [
        ("sirio_s1002_40000km.csv", "w40.csv"),
        ("sirio_s1002_80000km.csv", "w80.csv"),
    ] {
        std::fs::copy(
            root().join("fleets/wheels").join(from),
            dir.join("2025-03").join(to),
        )
        .unwrap();
    }
    dir
}

const HEADER: &str = "vehicle,axle,side,file,date,odometer_km,diameter_mm\n";

/// `railwear fleet import DIR/manifest.csv --fleet fleets/sirio.toml -o OUT`.
fn import(dir: &Path, out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(["fleet", "import"])
        .arg(dir.join("manifest.csv"))
        .arg("--fleet")
        .arg(root().join("fleets/sirio.toml"))
        .arg("-o")
        .arg(out)
        .output()
        .unwrap()
}

fn sirio() -> Fleet {
    Fleet::load(&root().join("fleets/sirio.toml")).unwrap()
}

fn manifest(dir: &Path, rows: &str) -> Result<Manifest, CampaignError> {
    let path = dir.join("manifest.csv");
    std::fs::write(&path, format!("{HEADER}{rows}")).unwrap();
    Manifest::load(&path)
}

fn row_error(e: CampaignError) -> (usize, &'static str, String, String) {
    match e {
        CampaignError::Row {
            line,
            column,
            value,
            reason,
            ..
        } => (line, column, value, reason),
        other => panic!("expected a row error, got {other}"),
    }
}

#[test]
fn every_wheel_starts_from_its_latest_measurement_and_the_vehicle_from_its_odometer() {
    let dir = campaign_dir("latest");
    // Two campaigns, the later one listed first; axle 2 side a is measured only in the
    // earlier one.
    let rows = "S03,1,a,2025-03/w80.csv,2025-03-12,81250,651.2\n\
                S03,1,b,2025-03/w80.csv,2025-03-12,81250.4,650.8\n\
                S03,1,a,2025-03/w40.csv,2024-09-01,40100,655.0\n\
                S03,2,a,2025-03/w40.csv,2024-09-01,40100,655.5\n";
    let m = manifest(&dir, rows).unwrap();
    assert_eq!(m.dates().len(), 2);
    let fleet = sirio();
    let measured = MeasuredFleet::latest(&m, &fleet).unwrap();
    assert_eq!(measured.vehicles.len(), 1);
    let s03 = &measured.vehicles[0];
    assert_eq!(fleet.vehicles[s03.vehicle].id, "S03");
    assert_eq!(s03.date.to_string(), "2025-03-12");
    // The latest campaign's odometer: its rows in (axle, side) order, the last one's
    // (81250.4 km, within the 1 km by which one visit's readings may differ).
    assert_eq!(s03.odometer_km, 81250.4);
    let wheel = |axle, side| {
        s03.wheels
            .iter()
            .find(|w| (w.axle, w.side) == (axle, side))
            .unwrap()
    };
    assert_eq!(wheel(1, VehicleSide::A).row.file, "2025-03/w80.csv");
    assert_eq!(wheel(1, VehicleSide::A).row.diameter_mm, 651.2);
    assert_eq!(wheel(2, VehicleSide::A).row.file, "2025-03/w40.csv");
    assert_eq!(measured.notes.len(), 1, "{:?}", measured.notes);
    assert!(
        measured.notes[0].contains("S03 axle 2 side a"),
        "{:?}",
        measured.notes
    );

    // The command writes a fleet that loads from another folder, with the same state.
    let out = dir.join("out/measured.toml");
    std::fs::create_dir_all(dir.join("out")).unwrap();
    let run = import(&dir, &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let written = Fleet::load(&out).unwrap();
    assert_eq!(written.vehicles.len(), fleet.vehicles.len());
    for (a, b) in written.vehicles.iter().zip(&fleet.vehicles) {
        assert_eq!(a.id, b.id);
        assert_eq!(a.wheels.len(), b.wheels.len());
        if a.id != "S03" {
            // Unmeasured vehicles are unchanged.
            assert_eq!(a, b);
        }
    }
    let v = written.vehicles.iter().find(|v| v.id == "S03").unwrap();
    assert!((v.odometer_m - s03.odometer_km * 1e3).abs() < 1e-6);
    let w = &v.wheels[Vehicle::wheel_index(1, VehicleSide::A)];
    assert!((w.diameter_m - 0.6512).abs() < 1e-12);
    // It starts from its measured file and keeps its design class (a turning restores it).
    let measured = w.measured.as_ref().expect("axle 1 a is measured");
    assert_eq!(
        std::fs::read(measured).unwrap(),
        std::fs::read(dir.join("2025-03/w80.csv")).unwrap()
    );
    assert_eq!(w.initial, InitialProfile::Class(0));
    let untouched = &v.wheels[Vehicle::wheel_index(3, VehicleSide::B)];
    assert_eq!(untouched.initial, InitialProfile::Class(0));
    assert_eq!(untouched.measured, None);
    // The base file's comments are kept.
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("# Measured state written by `railwear fleet import`"));
    // An existing output is not replaced without --overwrite (exit 1, file unchanged).
    let again = import(&dir, &out);
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--overwrite"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_rows_name_their_line_column_and_value() {
    let dir = campaign_dir("errors");
    let fleet = sirio();
    let good = "S03,1,a,2025-03/w80.csv,2025-03-12,81250,651.2\n";
    // Syntax and ranges (the manifest alone).
    for (bad, column, value) in [
        (
            "S03,0,a,2025-03/w80.csv,2025-03-12,81250,651.2\n",
            "axle",
            "0",
        ),
        (
            "S03,1,c,2025-03/w80.csv,2025-03-12,81250,651.2\n",
            "side",
            "c",
        ),
        (
            "S03,1,a,2025-03/w80.csv,2025-02-30,81250,651.2\n",
            "date",
            "2025-02-30",
        ),
        (
            "S03,1,a,2025-03/w80.csv,2025-03-12,-5,651.2\n",
            "odometer_km",
            "-5",
        ),
        (
            "S03,1,a,2025-03/w80.csv,2025-03-12,81250,NaN\n",
            "diameter_mm",
            "NaN",
        ),
    ] {
        let (line, col, val, _) = row_error(manifest(&dir, &format!("{good}{bad}")).unwrap_err());
        assert_eq!((line, col, val.as_str()), (3, column, value));
    }
    // Against the fleet.
    for (bad, column, value, says) in [
        (
            "S99,1,a,2025-03/w80.csv,2025-03-12,81250,651.2\n",
            "vehicle",
            "S99",
            "not a vehicle",
        ),
        (
            "S03,7,a,2025-03/w80.csv,2025-03-12,81250,651.2\n",
            "axle",
            "7",
            "has 6 axles",
        ),
        (
            "S03,1,b,2025-03/w80.csv,2025-03-12,81250,700\n",
            "diameter_mm",
            "700",
            "scrap and new",
        ),
        (
            "S03,1,a,2025-03/w40.csv,2025-03-12,81250,651.2\n",
            "date",
            "2025-03-12",
            "twice",
        ),
        (
            "S03,1,b,2025-03/w40.csv,2025-03-12,90000,651.2\n",
            "odometer_km",
            "90000",
            "one visit",
        ),
        (
            "S03,1,b,2025-03/w40.csv,2025-04-12,1000,651.2\n",
            "odometer_km",
            "1000",
            "falls",
        ),
        (
            "S03,1,b,2025-03/none.csv,2025-03-12,81250,651.2\n",
            "file",
            "2025-03/none.csv",
            "no such file",
        ),
    ] {
        let m = manifest(&dir, &format!("{good}{bad}")).unwrap();
        let (line, col, val, reason) = row_error(MeasuredFleet::latest(&m, &fleet).unwrap_err());
        assert_eq!((line, col, val.as_str()), (3, column, value), "{reason}");
        assert!(reason.contains(says), "{reason}");
    }
    // A rail profile is not a wheel.
    std::fs::copy(
        root().join("tests/data/profiles/worn/rail_left_iter288.ban"),
        dir.join("2025-03/rail.ban"),
    )
    .unwrap();
    let m = manifest(&dir, "S03,1,b,2025-03/rail.ban,2025-03-12,81250,651.2\n").unwrap();
    let (line, col, _, reason) = row_error(MeasuredFleet::latest(&m, &fleet).unwrap_err());
    assert_eq!((line, col), (2, "file"), "{reason}");
    // The header.
    let path = dir.join("manifest.csv");
    std::fs::write(
        &path,
        "vehicle,axle,side,file,date,odometer_km,wheel_mm\nS03,1,a,x,2025-01-01,1,650\n",
    )
    .unwrap();
    let e = Manifest::load(&path).unwrap_err().to_string();
    assert!(e.contains("unknown column \"wheel_mm\""), "{e}");
    std::fs::write(&path, HEADER).unwrap();
    assert!(matches!(
        Manifest::load(&path),
        Err(CampaignError::Empty { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn relative_paths_are_rebased_between_folders() {
    use railwear::fleet::campaign::relative_path;
    assert_eq!(
        relative_path(Path::new("/a/b/c/f.csv"), Path::new("/a/x/y")),
        PathBuf::from("../../b/c/f.csv")
    );
    assert_eq!(
        relative_path(Path::new("/a/b/./c/../f.csv"), Path::new("/a/b")),
        PathBuf::from("f.csv")
    );
}

#[test]
fn synthesize_writes_campaigns_that_import_and_refuses_bad_settings() {
    let dir = std::env::temp_dir().join(format!("railwear-synth-{}", std::process::id()));
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/scenario.toml");
    let synth = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_railwear"))
            .args(["fleet", "synthesize"])
            .arg(&scenario)
            .arg("-o")
            .arg(&dir)
            .args(extra)
            .output()
            .unwrap()
    };
    let bad = synth(&["--campaigns", "0"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("campaigns 0"));
    let bad = synth(&["--noise-mm", "5"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("noise 5 mm"));
    assert!(!dir.join("manifest.csv").exists(), "nothing written");
    let ok = synth(&[
        "--campaigns",
        "2",
        "--interval-km",
        "50",
        "--max-age-km",
        "40",
        "--factor",
        "2",
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let manifest = std::fs::read_to_string(dir.join("manifest.csv")).unwrap();
    // The ring's one coach: 8 wheels in each of 2 campaigns, 50 km apart.
    assert_eq!(manifest.lines().count(), 1 + 16);
    let second: Vec<&str> = manifest.lines().nth(9).unwrap().split(',').collect();
    assert_eq!(second[4], "2026-04-16");
    assert!(
        (second[5].parse::<f64>().unwrap() - 90.0).abs() < 1e-9,
        "{second:?}"
    );
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(readme.contains("True wear factor κ = 2"), "{readme}");
    // What it writes is a campaign `fleet import` reads.
    let fleet = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/fleet.toml");
    let out = dir.join("measured.toml");
    let import = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(["fleet", "import"])
        .arg(dir.join("manifest.csv"))
        .arg("--fleet")
        .arg(&fleet)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        import.status.success(),
        "{}",
        String::from_utf8_lossy(&import.stderr)
    );
    let measured = Fleet::load(&out).unwrap();
    assert!(measured.vehicles[0]
        .wheels
        .iter()
        .all(|w| w.measured.is_some()));
    // Not replaced without --overwrite.
    let again = synth(&["--campaigns", "1"]);
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--overwrite"));
    std::fs::remove_dir_all(&dir).ok();
}
