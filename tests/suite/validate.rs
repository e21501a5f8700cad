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
    // A site filter that matches nothing is an error naming the file and the text.
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .arg("validate")
        .arg(&file)
        .args(["--site", "Nowhere", "--quiet", "--out"])
        .arg(dir.join("out2"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("validation.toml") && err.contains("no site's name contains \"Nowhere\""),
        "{err}"
    );
    assert!(!dir.join("out2").exists());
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

/// A validation file with one wheel site on the planner's test scenario: its coaches' Sd
/// falling `loss_mm` below the new wheel's.
fn wheel_site_file(dir: &Path, limit_mm: f64, extra: &str) -> PathBuf {
    let text = format!(
        "[[wheel_site]]\nname = \"coaches\"\nscenario = \"{}\"\nmeasure = \"sd_mm\"\n\
         limit = {limit_mm}\nmeasured_km = 1000.0\nratio_band = [0.75, 1.25]\n\
         source = \"test\"\n{extra}\n",
        root("tests/data/planner/scenario.toml").display()
    );
    let file = dir.join("validation.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn a_wheel_site_reads_the_distance_at_which_the_reference_wheel_reaches_its_limit() {
    // Independent start: Sd of the test fleet's new S1002 wheel, generated by the standard's
    // geometry and measured 10 mm above the tread datum (EN 15313), 32.5 mm nominal.
    let new_sd_mm = 32.5;
    let limit_mm = new_sd_mm - 0.05;
    let dir = temp_dir("wheel-site");
    let spec = ValidationSpec::load(&wheel_site_file(&dir, limit_mm, "")).unwrap();
    assert_eq!(spec.sites.len(), 0);
    assert_eq!(spec.wheel_sites[0].max_km, 3000.0, "default: 3 × measured");
    let r = railwear::validate::run_wheel_site(&spec.wheel_sites[0], 1.0).unwrap();
    let (first, last) = (r.curve[0], *r.curve.last().unwrap());
    assert_eq!(first.0, 0.0);
    // The generated S1002 measures within 0.05 mm of its nominal 32.5 mm (README "Other
    // checks": the generator against the CONTACT benchmark's points to 0.4 µm).
    assert!((first.1 - new_sd_mm).abs() < 0.05, "new Sd {}", first.1);
    let km = r
        .reached_km
        .expect("the flange wears 0.05 mm within 3000 km");
    // The path stops at the first step at or below the limit, and the crossing lies on the
    // chord of the last two steps (linear between wear steps).
    assert!(last.1 <= limit_mm && r.curve[r.curve.len() - 2].1 > limit_mm);
    let (a, b) = (r.curve[r.curve.len() - 2], last);
    let chord = a.0 + (b.0 - a.0) * (limit_mm - a.1) / (b.1 - a.1);
    assert!((km - chord).abs() < 1e-9 && a.0 < km && km <= b.0);
    // Every step before the last is above the limit (the first crossing is the one read;
    // Sd itself may rise a little where the tread wears faster than the flange, lowering the
    // datum that Sd is measured from).
    assert!(r.curve[..r.curve.len() - 1].iter().all(|c| c.1 > limit_mm));
    assert!((r.ratio() - km / 1000.0).abs() < 1e-12);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_wheel_site_that_stops_short_says_so_and_bad_wheel_sites_are_refused() {
    let dir = temp_dir("wheel-site-bad");
    let spec = ValidationSpec::load(&wheel_site_file(&dir, 20.0, "max_km = 50.0")).unwrap();
    let r = railwear::validate::run_wheel_site(&spec.wheel_sites[0], 1.0).unwrap();
    assert_eq!(r.reached_km, None);
    assert!(r.ratio().is_nan() && !r.within_band());
    let end = r.curve.last().unwrap().0;
    assert!(
        (50.0..55.0 + 5000.0).contains(&end),
        "stops at the first step past 50 km: {end}"
    );
    for (extra, expected) in [
        ("max_km = 2e7", "wheel_site[0].max_km = 20000000"),
        ("max_km = -1.0", "wheel_site[0].max_km = -1"),
    ] {
        let err = ValidationSpec::load(&wheel_site_file(&dir, 22.0, extra))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("validation.toml") && err.contains(expected),
            "{err}"
        );
    }
    let err = ValidationSpec::load(&wheel_site_file(&dir, 0.0, ""))
        .unwrap_err()
        .to_string();
    assert!(err.contains("wheel_site[0].limit = 0"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
