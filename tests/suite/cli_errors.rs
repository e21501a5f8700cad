//! Command-line error messages: a library error that names its cause in its own message is
//! printed with that cause once, not once per level of the error chain.

use std::path::Path;
use std::process::Command;

#[test]
fn a_nested_error_names_its_cause_once() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact");
    let dir = std::env::temp_dir().join(format!("railwear-cli-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).display().to_string();
    for name in ["scenario.toml", "network.toml", "fleet.toml"] {
        let text = std::fs::read_to_string(data.join(name))
            .unwrap()
            .replace("../../../", &format!("{root}/"))
            // Section CA becomes a second section from B to A, and the route A → B → A
            // then has two sections to choose from between A and B.
            .replace("from = \"C\"\nto = \"A\"", "from = \"B\"\nto = \"A\"")
            .replace("[\"A\", \"B\", \"C\", \"A\"]", "[\"A\", \"B\", \"A\"]");
        std::fs::write(dir.join(name), text).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(["operation", "sample"])
        .arg(dir.join("scenario.toml"))
        .args(["--days", "1", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("fleet.toml: operation.route[0].nodes[0..1]"),
        "{err}"
    );
    assert_eq!(
        err.matches("a route must be unambiguous").count(),
        1,
        "{err}"
    );
}

/// `run --step-check` compares two whole runs: with `--shard` it is refused before any work,
/// with exit code 1, and the output folder is not created.
#[test]
fn a_step_check_of_a_shard_is_refused() {
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/planner_exact/scenario.toml");
    let dir = std::env::temp_dir().join(format!("railwear-cli-step-check-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .arg("run")
        .arg(&scenario)
        .args(["--step-check", "--shard", "1/2", "--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--step-check"), "{err}");
    assert!(err.contains("--shard"), "{err}");
    assert!(!dir.exists(), "nothing is written for a refused run");
}
