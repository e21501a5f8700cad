//! The Slurm scripts of `scripts/slurm/` and `.ci/slurm-e2e` without a cluster: they parse
//! (`bash -n`), and with stand-ins for `sbatch` and `railwear` that record their arguments,
//! the driver queues the array 1..N and a merge depending on it (afterok), an array task
//! runs its own shard with the task's CPUs as threads, the merge takes every shard folder,
//! and missing or wrong arguments stop the scripts with a message naming them before anything
//! is submitted or run. The real cluster run is `.ci/slurm-e2e` (README, "Slurm").
#![cfg(unix)]

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use super::common::{repo, temp_dir};

fn script(name: &str) -> PathBuf {
    repo().join("scripts/slurm").join(name)
}

/// An executable bash script at `path`.
fn write_exe(path: &Path, body: &str) {
    std::fs::write(path, format!("#!/usr/bin/env bash\n{body}")).unwrap();
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// A stand-in `railwear` that writes its arguments, one a line, to `$FAKE_RECORD` and exits
/// with `$FAKE_EXIT` (0 when unset).
fn fake_railwear(dir: &Path) -> PathBuf {
    let path = dir.join("railwear");
    write_exe(
        &path,
        "printf '%s\\n' \"$@\" > \"$FAKE_RECORD\"\nexit \"${FAKE_EXIT:-0}\"\n",
    );
    path
}

/// A stand-in `sbatch` in `dir`: call n writes its arguments to `sbatch-call-<n>` and
/// answers like `sbatch --parsable`, job id 4710 + n on cluster "test".
fn fake_sbatch(dir: &Path) {
    let body = format!(
        "n=$(( $(ls '{d}' | grep -c '^sbatch-call-') + 1 ))\n\
         printf '%s\\n' \"$@\" > '{d}/sbatch-call-'$n\n\
         echo \"$((4710 + n));test\"\n",
        d = dir.display()
    );
    write_exe(&dir.join("sbatch"), &body);
}

/// A command without the variables of a surrounding Slurm job or of a user's railwear setup.
fn clean(mut c: Command) -> Command {
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_JOB_ID",
        "SLURM_CPUS_PER_TASK",
        "SLURM_JOB_ID",
        "RAILWEAR_BIN",
        "RAILWEAR_SCENARIO",
        "RAILWEAR_SHARDS",
        "RAILWEAR_OUT",
        "RAILWEAR_MERGED",
        "RAILWEAR_RUN_ARGS",
        "RAILWEAR_OVERWRITE",
        "RAILWEAR_CPUS_PER_TASK",
        "RAILWEAR_MAX_PARALLEL",
        "RAILWEAR_SBATCH_ARGS",
    ] {
        c.env_remove(v);
    }
    c
}

fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(str::to_string)
        .collect()
}

fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn the_slurm_scripts_parse() {
    let paths = [
        script("submit"),
        script("railwear-shards.sbatch"),
        script("railwear-merge.sbatch"),
        repo().join(".ci/slurm-e2e"),
    ];
    for p in &paths {
        let o = Command::new("bash").arg("-n").arg(p).output().unwrap();
        assert!(o.status.success(), "bash -n {}: {}", p.display(), text(&o));
        let mode = std::fs::metadata(p).unwrap().permissions().mode();
        assert!(mode & 0o111 != 0, "{} is not executable", p.display());
    }
}

/// Two sbatch calls: the array 1..3 with 2 CPUs a task and the scenario, shard count, output
/// folder and run options as its arguments, then the merge with afterok on the array's id.
#[test]
fn submit_queues_the_array_then_a_merge_after_it() {
    let dir = temp_dir("slurm-submit");
    fake_sbatch(&dir);
    let bin = fake_railwear(&dir);
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, "").unwrap();
    let out = dir.join("out");
    let path = format!(
        "{}:{}",
        dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut c = clean(Command::new(script("submit")));
    c.env("PATH", path)
        .args(["-n", "3", "-c", "2", "-s", "--time=10", "-o"])
        .arg(&out)
        .arg("-b")
        .arg(&bin)
        .arg(&scenario)
        .args(["--", "--samples", "6", "--seed", "7"]);
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("\nSHARDS_JOB_ID=4711\n"), "{}", text(&o));
    assert!(stdout.ends_with("\nMERGE_JOB_ID=4712\n"), "{}", text(&o));
    assert!(out.join("logs").is_dir());

    let shards = lines(&dir.join("sbatch-call-1"));
    for want in ["--array=1-3", "--cpus-per-task=2", "--time=10"] {
        assert!(shards.iter().any(|a| a == want), "{want} not in {shards:?}");
    }
    let d = |p: &Path| p.display().to_string();
    let tail = [
        d(&script("railwear-shards.sbatch")),
        d(&scenario),
        "3".into(),
        d(&out),
        "--samples".into(),
        "6".into(),
        "--seed".into(),
        "7".into(),
    ];
    assert!(shards.ends_with(&tail), "{shards:?}");

    let merge = lines(&dir.join("sbatch-call-2"));
    for want in [
        "--dependency=afterok:4711",
        "--kill-on-invalid-dep=yes",
        "--time=10",
    ] {
        assert!(merge.iter().any(|a| a == want), "{want} not in {merge:?}");
    }
    let tail = [
        d(&script("railwear-merge.sbatch")),
        d(&out),
        "3".into(),
        d(&out.join("merged")),
    ];
    assert!(merge.ends_with(&tail), "{merge:?}");
    assert!(!dir.join("sbatch-call-3").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// Each missing or wrong argument: exit status 2, a message naming it, nothing submitted.
#[test]
fn submit_names_a_missing_or_wrong_argument_and_submits_nothing() {
    let dir = temp_dir("slurm-submit-errors");
    fake_sbatch(&dir);
    let bin = fake_railwear(&dir);
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, "").unwrap();
    std::fs::create_dir_all(dir.join("used/shard-1")).unwrap();
    let path = format!(
        "{}:{}",
        dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let s = scenario.display().to_string();
    let b = bin.display().to_string();
    let o = dir.join("out").display().to_string();
    let used = dir.join("used").display().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["-o", &o, "-b", &b, &s], "no shard count"),
        (vec!["-n", "3", "-b", &b, &s], "no output folder"),
        (vec!["-n", "3", "-o", &o, "-b", &b], "no scenario file"),
        (
            vec!["-n", "3", "-o", &o, "-b", &b, "nowhere.toml"],
            "nowhere.toml",
        ),
        (vec!["-n", "0", "-o", &o, "-b", &b, &s], "got '0'"),
        (
            vec!["-n", "3", "-c", "x", "-o", &o, "-b", &b, &s],
            "got 'x'",
        ),
        (
            vec!["-n", "3", "-o", &o, "-b", "/no/railwear", &s],
            "/no/railwear",
        ),
        (vec!["-n", "3", "-o", &used, "-b", &b, &s], "exists already"),
        (
            vec!["-n", "3", "-o", &o, "-b", &b, &s, "--", "--shard", "1/2"],
            "must not contain --shard",
        ),
        (
            vec!["-n", "3", "-o", &o, "-b", &b, "--bogus", &s],
            "--bogus",
        ),
        (vec!["-n"], "needs a value"),
    ];
    for (args, want) in cases {
        let mut c = clean(Command::new(script("submit")));
        let out = c.env("PATH", &path).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(want),
            "{args:?}: wanted {want:?}: {}",
            text(&out)
        );
    }
    let calls = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.file_name().to_string_lossy().starts_with("sbatch-call-"))
        })
        .count();
    assert_eq!(calls, 0, "sbatch was called");
    std::fs::remove_dir_all(&dir).ok();
}

/// Array task 2 of 3 runs shard 2/3 into OUT/shard-2 on the task's CPUs and passes the run
/// options and the exit status through; outside an array or outside 1..N it refuses.
#[test]
fn an_array_task_runs_its_own_shard() {
    let dir = temp_dir("slurm-shard-task");
    let bin = fake_railwear(&dir);
    let record = dir.join("args");
    let run = |task: Option<&str>, exit: &str| {
        let mut c = clean(Command::new("bash"));
        c.arg(script("railwear-shards.sbatch"))
            .args(["scenario.toml", "3", "out", "--samples", "6"])
            .current_dir(&dir)
            .env("RAILWEAR_BIN", &bin)
            .env("SLURM_CPUS_PER_TASK", "4")
            .env("FAKE_RECORD", &record)
            .env("FAKE_EXIT", exit);
        if let Some(t) = task {
            c.env("SLURM_ARRAY_TASK_ID", t);
        }
        c.output().unwrap()
    };
    std::fs::write(dir.join("scenario.toml"), "").unwrap();
    let o = run(Some("2"), "0");
    assert!(o.status.success(), "{}", text(&o));
    let want = "run scenario.toml --shard 2/3 --out out/shard-2 --quiet --threads 4 --samples 6";
    assert_eq!(lines(&record).join(" "), want);
    let o = run(Some("3"), "5");
    assert_eq!(o.status.code(), Some(5), "{}", text(&o));
    std::fs::remove_file(&record).unwrap();
    for (task, want) in [
        (
            None,
            "submit this script as a job array, sbatch --array=1-3",
        ),
        (Some("4"), "outside 1..3"),
        (Some("0"), "outside 1..3"),
    ] {
        let o = run(task, "0");
        assert_eq!(o.status.code(), Some(2), "{task:?}: {}", text(&o));
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(want),
            "{}",
            text(&o)
        );
        assert!(!record.exists(), "{task:?}: railwear was run");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The merge takes OUT/shard-1..N; with a shard's partial.json missing it names the shard
/// and does not run railwear (which would report that shard's samples as not run).
#[test]
fn the_merge_takes_every_shard_or_names_the_missing_one() {
    let dir = temp_dir("slurm-merge-task");
    let bin = fake_railwear(&dir);
    let record = dir.join("args");
    for k in [1, 3] {
        std::fs::create_dir_all(dir.join(format!("out/shard-{k}"))).unwrap();
        std::fs::write(dir.join(format!("out/shard-{k}/partial.json")), "{}").unwrap();
    }
    let run = || {
        let mut c = clean(Command::new("bash"));
        c.arg(script("railwear-merge.sbatch"))
            .args(["out", "3"])
            .current_dir(&dir)
            .env("RAILWEAR_BIN", &bin)
            .env("FAKE_RECORD", &record)
            .output()
            .unwrap()
    };
    let o = run();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr)
            .contains("1 of 3 shards have no partial.json under out (shard 2)"),
        "{}",
        text(&o)
    );
    assert!(!record.exists(), "railwear was run");
    std::fs::create_dir_all(dir.join("out/shard-2")).unwrap();
    std::fs::write(dir.join("out/shard-2/partial.json"), "{}").unwrap();
    let o = run();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        lines(&record).join(" "),
        "merge out/shard-1 out/shard-2 out/shard-3 --out out/merged"
    );
    std::fs::remove_dir_all(&dir).ok();
}
