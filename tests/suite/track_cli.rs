//! `railwear track …` commands, run in-process through the same parse-and-run path as the
//! binary (`Cli::try_parse_from` + `run`; `main` only prints the error and exits with
//! `exit_code()`). In-process, because the binary in a shared build directory may belong to
//! another branch's latest build.

use std::path::PathBuf;

use railwear::cli::{run, Cli, CliError};
use railwear::track::{
    irregularity_rng, write_irregularity_csv, IrregularityGenerator, IrregularityModel,
    IrregularitySpec,
};

use clap::Parser;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("railwear-track-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run_args(args: &[&str]) -> Result<(), CliError> {
    let mut all = vec!["railwear", "track"];
    all.extend_from_slice(args);
    run(Cli::try_parse_from(all).expect("arguments parse"))
}

fn user_error(args: &[&str]) -> String {
    match run_args(args) {
        Err(e) => {
            assert_eq!(e.exit_code(), 1, "{e}");
            e.to_string()
        }
        Ok(()) => panic!("expected a user error for {args:?}"),
    }
}

#[test]
fn irregularity_plot_is_written_as_svg_and_png() {
    for ext in ["svg", "png"] {
        let path = temp(&format!("fra4.{ext}"));
        run_args(&[
            "irregularity",
            "--model",
            "fra4",
            "--length-m",
            "400",
            "--seed",
            "3",
            "--plot",
            path.to_str().unwrap(),
        ])
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        match ext {
            "svg" => assert!(String::from_utf8_lossy(&bytes).contains("<svg")),
            _ => assert_eq!(&bytes[1..4], b"PNG"),
        }
    }
}

#[test]
fn bad_irregularity_arguments_are_user_errors_naming_the_value() {
    let m = user_error(&[
        "irregularity",
        "--model",
        "fra9",
        "--length-m",
        "10",
        "--seed",
        "1",
    ]);
    assert!(m.contains("fra9") && m.contains("b176-low"), "{m}");
    let m = user_error(&[
        "irregularity",
        "--model",
        "b176-low",
        "--length-m",
        "10",
        "--seed",
        "1",
        "--wavelength-min-m",
        "200",
    ]);
    assert!(m.contains("empty") && m.contains("200"), "{m}");
    let m = user_error(&[
        "irregularity",
        "--model",
        "sncf-good",
        "--length-m",
        "-3",
        "--seed",
        "1",
    ]);
    assert!(m.contains("length_m") && m.contains("-3"), "{m}");
    let m = user_error(&[
        "irregularity",
        "--model",
        "fra1",
        "--length-m",
        "10",
        "--seed",
        "1",
        "--plot",
        "x.pdf",
    ]);
    assert!(m.contains("x.pdf") && m.contains(".svg"), "{m}");
    // An argument clap cannot parse never reaches run.
    assert!(Cli::try_parse_from([
        "railwear",
        "track",
        "irregularity",
        "--model",
        "fra1",
        "--length-m",
        "ten",
        "--seed",
        "1"
    ])
    .is_err());
}

#[test]
fn section_command_plots_and_rejects_bad_files_by_element() {
    let plot = temp("section.svg");
    run_args(&[
        "section",
        "tests/data/track_curve.toml",
        "--plot",
        plot.to_str().unwrap(),
    ])
    .unwrap();
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));

    let bad = temp("bad_section.toml");
    std::fs::write(
        &bad,
        "[[element]]\nkind = \"straight\"\nlength_m = 10.0\n[[element]]\nkind = \"arc\"\nlength_m = -4.0\nradius_m = 300.0\n",
    )
    .unwrap();
    let m = user_error(&["section", bad.to_str().unwrap()]);
    assert!(
        m.contains("bad_section.toml") && m.contains("element 1") && m.contains("-4"),
        "{m}"
    );

    std::fs::write(
        &bad,
        "[[element]]\nkind = \"arc\"\nlength_m = 4.0\nradius_mm = 300.0\n",
    )
    .unwrap();
    let m = user_error(&["section", bad.to_str().unwrap()]);
    assert!(m.contains("radius_mm"), "{m}");
    let m = user_error(&["section", "/nonexistent/section.toml"]);
    assert!(m.contains("/nonexistent/section.toml"), "{m}");
}

#[test]
fn measured_command_reads_a_file_and_compares_with_a_model() {
    let spec = IrregularitySpec::new(IrregularityModel::from_name("german-low").unwrap());
    let irr = IrregularityGenerator::new(&spec, 1500.0)
        .unwrap()
        .generate(&mut irregularity_rng(8, 0, 0));
    let csv = temp("measured.csv");
    write_irregularity_csv(std::fs::File::create(&csv).unwrap(), &irr).unwrap();
    let plot = temp("measured.png");
    run_args(&[
        "measured",
        csv.to_str().unwrap(),
        "--model",
        "german-low",
        "--plot",
        plot.to_str().unwrap(),
    ])
    .unwrap();
    assert!(plot.exists());

    std::fs::write(
        &csv,
        "s_m,lateral_mm,vertical_mm,gauge_mm,crosslevel_mm\n0,0,0,0,0\n0.25,0,x1,0,0\n",
    )
    .unwrap();
    let m = user_error(&["measured", csv.to_str().unwrap()]);
    assert!(
        m.contains("measured.csv:3") && m.contains("vertical_mm") && m.contains("x1"),
        "{m}"
    );
}
