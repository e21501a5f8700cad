//! `railwear validate` (issue 16): the validation file, the runs to each point, the report.
//!
//! The full validation (the seeds' horizons, ≈ 20 min) is a command (README "How results
//! were validated"); here its machinery runs on shortened horizons:
//! * a point given in vehicles lands at vehicles × the case's gross vehicle mass, computed
//!   independently from the vehicle file's bodies and the case's payload: the same site
//!   given in MGT and in vehicles predicts the same value (to rounding, 1e-9);
//! * the predicted value is the simulated curve read at the point, and the ratio is
//!   predicted/measured; the report and the tables say so;
//! * bad validation files are refused with the file, the key and the value.

use std::path::{Path, PathBuf};
use std::process::Command;

use railwear::validate::{run_sites, ValidationSpec};
use railwear::vehicle::VehicleModel;

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-validate-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A validation file with one Tvärbanan 2+220 site per `points` text (absolute case path).
fn validation_file(dir: &Path, sites: &[(&str, &str)]) -> PathBuf {
    let case = root("networks/cases/tvarbanan_2220.toml");
    let mut text = String::new();
    for (name, points) in sites {
        text.push_str(&format!(
            "[[site]]\nname = \"{name}\"\ncase = \"{}\"\nrail = \"high\"\n\
             quantity = \"worn_area_mm2\"\nratio_band = [0.6667, 1.5]\nsource = \"test\"\n{points}\n",
            case.display()
        ));
    }
    let file = dir.join("validation.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn a_point_in_vehicles_is_the_point_at_their_gross_tonnage() {
    // The A32 of the case, loaded with the case's payload (4747.5 kg): gross mass from the
    // vehicle file's bodies, not from the code's axle loads.
    let gross_t = VehicleModel::load(&root("fleets/vehicles/a32.toml"))
        .unwrap()
        .total_mass_kg()
        / 1e3
        + 4.7475;
    let mgt = 0.02;
    let vehicles = mgt * 1e6 / gross_t;
    let dir = temp_dir("vehicles");
    let file = validation_file(
        &dir,
        &[
            (
                "in MGT",
                &format!("[[site.point]]\nmgt = {mgt}\nmeasured = 30.0"),
            ),
            (
                "in vehicles",
                &format!("[[site.point]]\nvehicles = {vehicles}\nmeasured = 30.0"),
            ),
        ],
    );
    let spec = ValidationSpec::load(&file).unwrap();
    let results = run_sites(&spec, 1.0, &|_| {}).unwrap();
    let (a, b) = (&results[0].points[0], &results[1].points[0]);
    assert!(
        (b.mgt / a.mgt - 1.0).abs() < 1e-9,
        "{} against {} MGT",
        b.mgt,
        a.mgt
    );
    assert!((b.predicted / a.predicted - 1.0).abs() < 1e-9);
    assert_eq!(b.vehicles, Some(vehicles));
    // The point is the end of the run: the last snapshot's value, and the ratio its quotient.
    let last = results[0].curve.last().unwrap();
    assert!((last.0 - mgt).abs() < 1e-12 && (a.predicted - last.1).abs() <= 1e-12 * last.1);
    assert!(a.predicted > 0.0 && a.ratio() == a.predicted / 30.0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_command_writes_the_report_and_says_a_shortened_run_is_no_validation() {
    let dir = temp_dir("cli");
    let file = validation_file(
        &dir,
        &[("site", "[[site.point]]\nmgt = 7.8\nmeasured = 30.0")],
    );
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .arg("validate")
        .arg(&file)
        .args(["--scale", "0.002", "--quiet", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = std::fs::read_to_string(dir.join("out/validation.md")).unwrap();
    assert!(md.contains("no validation"), "{md}");
    assert!(
        md.contains("| site | worn area [mm²] | 0.016 MGT |"),
        "{md}"
    );
    let csv = std::fs::read_to_string(dir.join("out/validation.csv")).unwrap();
    assert!(csv.starts_with("site,quantity,mgt,vehicles,predicted,measured,ratio,in_band"));
    assert!(dir.join("out/validation.svg").exists() && dir.join("out/validation.parquet").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_validation_files_are_refused_by_file_key_and_value() {
    let dir = temp_dir("bad");
    let cases = [
        (
            "[[site.point]]\nmgt = 1.0\nvehicles = 10.0\nmeasured = 1.0",
            "site[0].point[0]",
        ),
        (
            "[[site.point]]\nmgt = 500.0\nmeasured = 1.0",
            "site[0].point[0].mgt = 500",
        ),
        (
            "[[site.point]]\nmgt = 1.0\nmeasured = -2.0",
            "site[0].point[0].measured = -2",
        ),
        ("", "missing field `point`"),
    ];
    for (points, expected) in cases {
        let file = validation_file(&dir, &[("site", points)]);
        let err = ValidationSpec::load(&file).unwrap_err().to_string();
        assert!(
            err.contains("validation.toml") && err.contains(expected),
            "{err}"
        );
    }
    let file = validation_file(
        &dir,
        &[("site", "[[site.point]]\nmgt = 1.0\nmeasured = 1.0")],
    );
    let text = std::fs::read_to_string(&file)
        .unwrap()
        .replace("[0.6667, 1.5]", "[1.5, 0.6667]");
    std::fs::write(&file, text).unwrap();
    let err = ValidationSpec::load(&file).unwrap_err().to_string();
    assert!(err.contains("site[0].ratio_band = [1.5, 0.6667]"), "{err}");
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .arg("validate")
        .arg(&file)
        .args(["--quiet", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("ratio_band"));
    assert!(!dir.join("out").exists(), "nothing written for a bad file");
    std::fs::remove_dir_all(&dir).ok();
}
