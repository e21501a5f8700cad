//! The `railwear profile` commands as a user runs them: exit codes, outputs, messages.

use std::path::Path;
use std::process::{Command, Output};

fn railwear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(args)
        .output()
        .expect("run railwear")
}

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/profiles")
        .join(name)
        .display()
        .to_string()
}

fn tmp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn generate_then_measure_gives_the_nominal_s1002_as_json() {
    let dir = tmp_dir("gen");
    let out = dir.join("s1002.csv");
    let gen = railwear(&["profile", "generate", "s1002", "-o", out.to_str().unwrap()]);
    assert!(
        gen.status.success(),
        "{}",
        String::from_utf8_lossy(&gen.stderr)
    );
    let m = railwear(&["profile", "measure", out.to_str().unwrap(), "--json"]);
    assert_eq!(m.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&m.stdout).unwrap();
    // Nominal S1002 (EN 13715): Sh 28.0, Sd 32.5, qR 10.8 mm.
    assert!((v["flange_height_mm"].as_f64().unwrap() - 28.0).abs() < 0.05);
    assert!((v["flange_thickness_mm"].as_f64().unwrap() - 32.5).abs() < 0.05);
    assert!((v["qr_mm"].as_f64().unwrap() - 10.8).abs() < 0.05);
    assert!(
        v.get("radius_loss_mm").is_none(),
        "radius loss only with --against"
    );
}

#[test]
fn rail_wear_keys_appear_only_with_against() {
    let worn = data("worn/rail_left_iter795.ban");
    let plain: serde_json::Value =
        serde_json::from_slice(&railwear(&["profile", "measure", &worn, "--json"]).stdout).unwrap();
    assert!(plain.get("side_wear_mm").is_none());
    let with = railwear(&[
        "profile",
        "measure",
        &worn,
        "--against",
        &data("worn/rail_left_iter288.ban"),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&with.stdout).unwrap();
    for key in [
        "vertical_wear_mm",
        "side_wear_mm",
        "wear_45_mm",
        "worn_area_mm2",
    ] {
        assert!(v[key].as_f64().is_some(), "missing {key}");
    }
}

#[test]
fn a_bad_file_exits_1_naming_the_file_and_line() {
    let dir = tmp_dir("bad");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "1,2\n3,oops\n").unwrap();
    let out = railwear(&["profile", "measure", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv:2") && err.contains("oops"), "{err}");
    let missing = railwear(&["profile", "measure", "/nonexistent/x.csv"]);
    assert_eq!(missing.status.code(), Some(1));
}

#[test]
fn plot_writes_svg_and_png_and_refuses_other_extensions() {
    let dir = tmp_dir("plot");
    for name in ["p.svg", "p.png"] {
        let out = dir.join(name);
        let r = railwear(&[
            "profile",
            "plot",
            &data("worn/whl_left_iter288.whl"),
            "--against",
            &data("MBench_S1002_v3.prw"),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert!(std::fs::metadata(&out).unwrap().len() > 1000);
    }
    let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
    assert!(svg.contains("whl_left_iter288.whl"), "legend missing");
    let r = railwear(&[
        "profile",
        "plot",
        &data("MBench_S1002_v3.prw"),
        "-o",
        dir.join("p.pdf").to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(1));
    assert!(!dir.join("p.pdf").exists());
}

#[test]
fn mixing_wheel_and_rail_in_one_plot_is_a_user_error() {
    let dir = tmp_dir("mix");
    let r = railwear(&[
        "profile",
        "plot",
        &data("MBench_S1002_v3.prw"),
        &data("MBench_UIC60_v3.prr"),
        "-o",
        dir.join("m.svg").to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(1));
}

#[test]
fn help_explains_the_commands() {
    let r = railwear(&["profile", "--help"]);
    let text = String::from_utf8_lossy(&r.stdout);
    for word in ["generate", "measure", "plot", "Sd"] {
        assert!(text.contains(word), "--help lacks {word}: {text}");
    }
}
