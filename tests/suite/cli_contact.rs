//! The `railwear contact` commands as a user runs them: columns, file coordinates, mirror
//! symmetry of the scan, exit codes and messages.

use std::path::Path;
use std::process::{Command, Output};

fn railwear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(args)
        .output()
        .expect("run railwear")
}

fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(path)
        .display()
        .to_string()
}

const COLUMNS: &str = "y_ws_mm,side,patch,y_rail_mm,z_rail_mm,y_wheel_mm,contact_angle_rad,rolling_radius_mm,delta_r_mm,roll_rad,a_mm,b_mm,p0_mpa,fn_n";

fn scan_csv(wheel: &str, rail: &str, from: &str, to: &str, step: &str) -> Vec<Vec<String>> {
    let out = railwear(&[
        "contact",
        "scan",
        "--wheel",
        wheel,
        "--rail",
        rail,
        "--y-from-mm",
        from,
        "--y-to-mm",
        to,
        "--y-step-mm",
        step,
        "--csv",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(COLUMNS));
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn num(row: &[String], column: usize) -> f64 {
    row[column].parse().unwrap()
}

/// Shifting left by y mirrors shifting right by y: the left wheel's rows at +y equal the right
/// wheel's at −y (same file coordinates, since both sides use the same files), and Δr and the
/// roll change sign. Printed with 4–6 decimals, so equality of the text is expected.
#[test]
fn scan_is_mirror_symmetric_and_has_the_columns() {
    let w = repo("fleets/wheels/s1002.csv");
    let r = repo("networks/rails/uic60_1in40.csv");
    let rows = scan_csv(&w, &r, "-7", "7", "0.5");
    assert!(rows.iter().all(|r| r.len() == 14));
    let find = |y: f64, side: &str| -> Vec<&Vec<String>> {
        rows.iter()
            .filter(|r| (num(r, 0) - y).abs() < 1e-9 && r[1] == side)
            .collect()
    };
    for k in 1..=14 {
        let y = 0.5 * k as f64;
        let (plus, minus) = (find(y, "left"), find(-y, "right"));
        assert_eq!(plus.len(), minus.len(), "y {y}");
        for (p, m) in plus.iter().zip(&minus) {
            for column in [2, 3, 4, 5, 6, 7, 10, 11, 12, 13] {
                assert_eq!(p[column], m[column], "y {y}, column {column}");
            }
            assert!((num(p, 8) + num(m, 8)).abs() < 1e-9 && (num(p, 9) + num(m, 9)).abs() < 1e-12);
        }
    }
    // Flange contact on the left wheel between 6 and 7 mm (REFERENCE Part 2 §3.6).
    let flange = find(7.0, "left");
    assert!(flange.iter().any(|r| num(r, 6) > 0.8), "{flange:?}");
}

/// Coordinates are reported in the files' own frames: the Manchester wheel file is mirrored
/// (its y grows towards the flange) and its rail file has z down, so the same contact reads
/// with the opposite signs of the railwear CSV profiles' internal frame.
#[test]
fn scan_reports_file_coordinates() {
    let mbench = scan_csv(
        &repo("tests/data/profiles/MBench_S1002_v3.prw"),
        &repo("tests/data/profiles/MBench_UIC60_v3.prr"),
        "2",
        "2",
        "1",
    );
    let left = mbench.iter().find(|r| r[1] == "left").unwrap();
    // Left wheel at +2 mm touches near the flange side of the datum (internal y ≈ −10.8 mm):
    // +10.8 in the mirrored wheel file; the rail point lies below the top, z > 0 in a z-down file.
    assert!(num(left, 5) > 9.0 && num(left, 5) < 12.5, "{left:?}");
    assert!(num(left, 3) < -15.0 && num(left, 4) > 0.0, "{left:?}");
}

#[test]
fn patch_prints_the_five_quantities_and_saturates() {
    let out = railwear(&[
        "contact",
        "patch",
        "--a-mm",
        "6",
        "--b-mm",
        "4",
        "--fn-n",
        "10000",
        "--creep-long",
        "0.5",
        "--creep-lat",
        "0",
        "--spin-per-m",
        "0",
        "--mu",
        "0.3",
        "--model",
        "fastsim",
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "fx_n",
        "fy_n",
        "mz_nm",
        "slip_area_fraction",
        "friction_power_per_speed_n",
    ] {
        assert!(v[key].is_number(), "{key} missing in {v}");
    }
    // Full sliding: |F_x| = μN = 3000 N (grid pressure normalised to N).
    assert!((v["fx_n"].as_f64().unwrap() + 3000.0).abs() < 1e-6);
    assert_eq!(v["slip_area_fraction"].as_f64().unwrap(), 1.0);
    for model in ["fastrip", "polach", "linear", "she"] {
        let out = railwear(&[
            "contact",
            "patch",
            "--a-mm",
            "6",
            "--b-mm",
            "4",
            "--fn-n",
            "10000",
            "--creep-long",
            "1e-4",
            "--creep-lat",
            "-1e-4",
            "--spin-per-m",
            "0.1",
            "--mu",
            "0.3",
            "--model",
            model,
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{model}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("friction_power_per_speed_n"));
    }
}

/// User errors exit with 1 and name the flag or file and the value.
#[test]
fn bad_input_exits_1_naming_the_flag() {
    let patch = |extra: &[&str]| {
        let mut args = vec![
            "contact",
            "patch",
            "--a-mm",
            "6",
            "--b-mm",
            "4",
            "--fn-n",
            "10000",
            "--creep-long",
            "1e-3",
            "--creep-lat",
            "0",
            "--spin-per-m",
            "0",
            "--model",
            "fastsim",
        ];
        args.extend_from_slice(extra);
        railwear(&args)
    };
    for (extra, needle) in [
        (vec!["--mu", "0"], "--mu"),
        (vec!["--mu", "-0.2"], "--mu"),
        (vec!["--mu", "0.3", "--grid", "0x20"], "--grid"),
        (vec!["--mu", "0.3", "--grid", "twenty"], "--grid"),
    ] {
        let out = patch(&extra);
        assert_eq!(out.status.code(), Some(1), "{extra:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    let w = repo("fleets/wheels/s1002.csv");
    let r = repo("networks/rails/uic60_1in40.csv");
    let scan = |extra: &[&str]| {
        let mut args = vec![
            "contact",
            "scan",
            "--wheel",
            &w,
            "--rail",
            &r,
            "--y-from-mm",
            "0",
            "--y-to-mm",
            "1",
        ];
        args.extend_from_slice(extra);
        railwear(&args)
    };
    for (extra, needle) in [
        (vec!["--y-step-mm", "0"], "--y-step-mm"),
        (vec!["--y-step-mm", "0.5", "--load-n", "-1"], "--load-n"),
        (
            vec!["--y-step-mm", "0.5", "--inclination", "1/30"],
            "--inclination",
        ),
        (
            vec!["--y-step-mm", "0.5", "--gauge-mm", "2000"],
            "do not overlap",
        ),
    ] {
        let out = scan(&extra);
        assert_eq!(out.status.code(), Some(1), "{extra:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    let out = railwear(&[
        "contact",
        "scan",
        "--wheel",
        "no-such-wheel.csv",
        "--rail",
        &r,
        "--y-from-mm",
        "0",
        "--y-to-mm",
        "1",
        "--y-step-mm",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-wheel.csv"));
}

#[test]
fn plot_writes_an_svg() {
    let dir =
        std::env::temp_dir().join(format!("railwear-cli-contact-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("contact.svg");
    let out = railwear(&[
        "contact",
        "plot",
        "--wheel",
        &repo("fleets/wheels/s1002.csv"),
        "--rail",
        &repo("networks/rails/uic60_1in40.csv"),
        "--y-from-mm",
        "-8",
        "--y-to-mm",
        "8",
        "--y-step-mm",
        "0.5",
        "--patch-y-mm",
        "1",
        "-o",
        path.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("rolling-radius difference"));
    let bad = railwear(&[
        "contact",
        "plot",
        "--wheel",
        &repo("fleets/wheels/s1002.csv"),
        "--rail",
        &repo("networks/rails/uic60_1in40.csv"),
        "--y-from-mm",
        "0",
        "--y-to-mm",
        "1",
        "--y-step-mm",
        "0.5",
        "-o",
        dir.join("x.gif").to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(1));
}
