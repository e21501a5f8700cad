//! `railwear run`, `railwear merge`, `railwear reprofiling-study`: the Monte Carlo planner's
//! commands. With no scenario, `run` forecasts the bundled default (Florence T1 with its
//! Sirio fleet) into `reports/default/`.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::anyhow;
use clap::Args;

use super::CliError;
use crate::planner::checkpoint::{self, Manifest};
use crate::planner::engine::{plan, plan_with, PlanOptions, RunHooks};
use crate::planner::record::PlanResult;
use crate::planner::step_check::{halved, StepCheck};
use crate::planner::Forecast;
use crate::planner::{read_and_merge, write_partial, Shard};
use crate::report::output::{OutputDir, Resumed};
use crate::report::planner_report::{write_folded, write_forecast, ReportError};
use crate::scenario::Scenario;

/// The bundled default scenario and its report folder.
pub const DEFAULT_SCENARIO: &str = "networks/default_scenario.toml";
pub const DEFAULT_OUT: &str = "reports/default";

#[derive(Debug, Args, Default)]
pub struct RunArgs {
    /// Scenario file (TOML: network, fleet, [run], [planner]); default: the bundled
    /// networks/default_scenario.toml (Florence T1, Sirio fleet) into reports/default.
    ///
    /// [planner] chooses what is sampled and how the wear loads are computed, e.g.
    /// `loads = { model = "time_domain", realisations = 4 }` (time-domain runs per load cell
    /// with a track-irregularity realisation drawn per sample; ≈ 45× the default
    /// steady-curving cost), `payload_states = 3` (wear loads over the payload spread),
    /// `[planner.friction] values, weights, lubricated_values` (one friction state per
    /// sample, dry and lubricated rails), `cells = "virtual_track"` (wheel cells on the
    /// statistical virtual track's classes). All keys: README, "Scenario files".
    pub scenario: Option<PathBuf>,
    /// Monte Carlo samples (default: the scenario's run.samples).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Master seed (default: the scenario's run.seed). The same seed gives the same bytes
    /// for any --threads and any sharding.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder, written atomically (default: reports/<scenario file stem>, or
    /// reports/default for the default scenario).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard K of N (sample indices i with i mod N = K − 1) and write its partial
    /// results (partial.json) for `railwear merge`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Stop starting new samples after this many minutes; the report covers the samples
    /// finished and lists the others as not run (`--resume` runs them later).
    #[arg(long)]
    pub max_minutes: Option<f64>,
    /// Continue an interrupted run of the same scenario into the same --out: a run killed
    /// at any moment (its hidden staging folder .NAME.partial-PID stays beside the output
    /// folder) or stopped (SIGINT, SIGTERM, --max-minutes) runs only the samples it had not
    /// finished, and the report is the one an uninterrupted run writes, byte for byte.
    /// Refused if the finished samples come from another scenario, seed, sample count or
    /// shard. Without an interrupted run it starts a new one. Each finished sample is kept
    /// on disk as it completes (staging folder, samples/), in every run.
    #[arg(long)]
    pub resume: bool,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Estimate the numerical error of the wear steps: run the scenario a second time with
    /// every step halved (same seed and samples; about 2–3 times the cost again) and state in
    /// summary.md how far the worst wheel position's Sd and the most worn rail's side wear
    /// and worn area move, beside their sample spread. Not with --shard or --max-minutes.
    #[arg(long)]
    pub step_check: bool,
}

fn default_out(scenario: &Path, given: bool) -> PathBuf {
    if !given {
        return PathBuf::from(DEFAULT_OUT);
    }
    let stem = scenario
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario");
    PathBuf::from("reports").join(stem)
}

/// Runs a forecast (the default one without arguments).
pub fn run(a: &RunArgs) -> Result<(), CliError> {
    let path = a
        .scenario
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_SCENARIO));
    let scenario = Scenario::load(&path)?;
    let samples = a.samples.unwrap_or(scenario.run.samples);
    if samples == 0 {
        return Err(anyhow!("--samples must be at least 1").into());
    }
    if let Some(m) = a.max_minutes {
        if !(m.is_finite() && m > 0.0) {
            return Err(
                anyhow!("--max-minutes must be a positive number of minutes, got {m}").into(),
            );
        }
    }
    if a.threads == Some(0) {
        return Err(anyhow!("--threads must be at least 1").into());
    }
    if a.step_check && (a.shard.is_some() || a.max_minutes.is_some()) {
        return Err(anyhow!(
            "--step-check compares two whole runs: it cannot be combined with --shard or \
                --max-minutes"
        )
        .into());
    }
    if a.step_check && a.resume {
        return Err(anyhow!("--step-check runs two whole plans: it cannot be resumed").into());
    }
    let target = a
        .out
        .clone()
        .unwrap_or_else(|| default_out(&path, a.scenario.is_some()));
    // Create the folder first: a refused target fails before any work.
    let mut out = if a.resume {
        let (out, from) = OutputDir::resume(&target, a.overwrite)?;
        match from {
            Resumed::Interrupted(old) => eprintln!("resuming the run of {}", old.display()),
            Resumed::Stopped => eprintln!("resuming the stopped run of {}", target.display()),
            Resumed::Fresh => eprintln!("nothing to resume for {}: a new run", target.display()),
        }
        out
    } else {
        OutputDir::create(&target, a.overwrite)?
    };
    let options = PlanOptions {
        samples,
        seed: a.seed.unwrap_or(scenario.run.seed),
        threads: a.threads,
        shard: a.shard.unwrap_or(Shard::WHOLE),
        max_minutes: a.max_minutes,
        progress: super::progress::samples(a.quiet),
    };
    if a.step_check {
        let result = plan(&scenario, &options)?;
        write_checked(&out, &scenario, &options, &result)?;
        let done = out.commit()?;
        report_done(&done, &result);
        return Ok(());
    }
    out.keep_checkpoints();
    let result = plan_checkpointed(&path, &scenario, &options, &out)?;
    if result.not_run.is_empty() {
        checkpoint::remove_checkpoint(out.staging()).map_err(|e| anyhow!("{e}"))?;
    }
    write_result(&out, &result, options.shard.count > 1)?;
    let done = out.commit()?;
    report_done(&done, &result);
    if STOP.load(Ordering::Relaxed) && !result.not_run.is_empty() {
        return Err(anyhow!(
            "stopped by a signal: {} samples not run (listed in {}); `railwear run` with the \
             same arguments and --resume runs them",
            result.not_run.len(),
            done.display()
        )
        .into());
    }
    Ok(())
}

/// Set by the first SIGINT or SIGTERM: no further sample starts.
static STOP: AtomicBool = AtomicBool::new(false);

/// The first SIGINT/SIGTERM asks the run to stop after the samples in progress; a second
/// one ends the process at once (its staging folder stays for `--resume`).
fn stop_on_signals() {
    let installed = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::Relaxed) {
            eprintln!("\nsecond signal: stopping now (`--resume` continues the run)");
            std::process::exit(130);
        }
        eprintln!(
            "\nstopping after the samples in progress (a second signal stops at once); the \
             report lists the samples not run"
        );
    });
    if let Err(e) = installed {
        eprintln!("warning: cannot handle SIGINT/SIGTERM ({e}); they end the run at once");
    }
}

/// The plan with every finished sample kept in the staging folder as it completes, the
/// samples a killed or stopped run finished taken from there, and the signals handled.
fn plan_checkpointed(
    path: &Path,
    scenario: &Scenario,
    options: &PlanOptions,
    out: &OutputDir,
) -> Result<PlanResult, CliError> {
    let dir = out.staging().to_path_buf();
    let scenario_bytes = std::fs::read(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let shard = format!("{}/{}", options.shard.index, options.shard.count);
    let finished = checkpoint::read_samples(&dir).map_err(|e| anyhow!("{e}"))?;
    if !finished.is_empty() {
        eprintln!("{} samples finished before, not run again", finished.len());
    }
    let on_layout = |layout: &crate::planner::record::PlanLayout| {
        let manifest = Manifest::new(&scenario_bytes, &shard, layout);
        checkpoint::adopt_manifest(&dir, &manifest).map_err(|e| e.to_string())
    };
    let on_sample = |r: &crate::planner::record::SampleRecord| {
        checkpoint::write_sample(&dir, r).map_err(|e| e.to_string())
    };
    stop_on_signals();
    let hooks = RunHooks {
        finished,
        on_layout: Some(&on_layout),
        on_sample: Some(&on_sample),
        stop: Some(&STOP),
    };
    Ok(plan_with(scenario, options, &hooks)?)
}

fn report_done(done: &Path, result: &PlanResult) {
    eprintln!(
        "wrote {} ({} samples run, {} failed, {} not run; {:.1} s, wear-load cache hit rate {:.1} \
            %)",
        done.display(),
        result.records.len(),
        failed(result),
        result.not_run.len(),
        result.wall_seconds,
        100.0 * result.cache.hit_rate()
    );
}

/// The forecast of `result` with the numerical-error section of a second run at half steps.
fn write_checked(
    out: &OutputDir,
    scenario: &Scenario,
    options: &PlanOptions,
    result: &PlanResult,
) -> Result<(), CliError> {
    let mut fine_scenario = scenario.clone();
    fine_scenario.planner.step = halved(&scenario.planner.step);
    eprintln!("step check: the same forecast with every wear step halved");
    let fine = plan(&fine_scenario, options)?;
    let coarse_forecast = Forecast::fold(result).map_err(ReportError::from)?;
    let fine_forecast = Forecast::fold(&fine).map_err(ReportError::from)?;
    let check = StepCheck::compare(&coarse_forecast, &fine_forecast);
    write_folded(out, result, &coarse_forecast, Some(&check))?;
    Ok(())
}

fn failed(r: &PlanResult) -> usize {
    r.records
        .iter()
        .filter(|r| matches!(r.outcome, crate::planner::record::SampleOutcome::Failed(_)))
        .count()
}

/// A shard writes its partial results (for `railwear merge`); a whole run the report.
fn write_result(out: &OutputDir, result: &PlanResult, shard_only: bool) -> Result<(), CliError> {
    if shard_only {
        write_partial(&out.file(PARTIAL_FILE), result)?;
    } else {
        write_forecast(out, result)?;
    }
    Ok(())
}

/// The partial-results file of a shard's output folder.
pub const PARTIAL_FILE: &str = "partial.json";

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Output folders of `railwear run --shard K/N` (each holding partial.json), or the
    /// partial.json files themselves.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder of the merged report, written atomically.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

/// Merges shards into the report a single run gives, bit for bit.
pub fn merge(a: &MergeArgs) -> Result<(), CliError> {
    let paths: Vec<PathBuf> = a
        .shards
        .iter()
        .map(|p| {
            if p.is_dir() {
                p.join(PARTIAL_FILE)
            } else {
                p.clone()
            }
        })
        .collect();
    let out = OutputDir::create(&a.out, a.overwrite)?;
    let result = read_and_merge(&paths)?;
    write_forecast(&out, &result)?;
    let done = out.commit()?;
    eprintln!(
        "merged {} shard(s) into {} ({} samples, {} failed, {} not run)",
        paths.len(),
        done.display(),
        result.records.len(),
        failed(&result),
        result.not_run.len()
    );
    Ok(())
}

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Scenario file.
    pub scenario: PathBuf,
    /// Preventive reprofiling intervals to compare, km, comma-separated (the fleet's limits
    /// apply as well; a row without interval is added as the reference).
    #[arg(long, value_delimiter = ',', required = true)]
    pub intervals_km: Vec<f64>,
    /// Monte Carlo samples (default: the scenario's run.samples).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Master seed (default: the scenario's run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (default: reports/<scenario stem>_reprofiling).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `railwear reprofiling-study`: per interval, wheel life, material turned off, probability
/// of reaching a limit first, workshop load.
pub fn study(a: &StudyArgs) -> Result<(), CliError> {
    use crate::planner::study::interval_figures;
    use crate::report::study_report::{study_markdown, study_table, StudyHeader};
    use crate::report::tables::{write_tables, TextFile};
    let scenario = Scenario::load(&a.scenario)?;
    for &km in &a.intervals_km {
        if !(km.is_finite() && km > 0.0) {
            return Err(anyhow!("--intervals-km: {km} is not a positive distance in km").into());
        }
    }
    let samples = a.samples.unwrap_or(scenario.run.samples).max(1);
    let target = a.out.clone().unwrap_or_else(|| {
        let stem = a
            .scenario
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario");
        PathBuf::from("reports").join(format!("{stem}_reprofiling"))
    });
    let out = OutputDir::create(&target, a.overwrite)?;
    let base = scenario.fleet.reprofiling.clone();
    let mut intervals: Vec<Option<f64>> = vec![None];
    intervals.extend(a.intervals_km.iter().map(|km| Some(km * 1000.0)));
    let policies: Vec<_> = intervals
        .iter()
        .map(|i| {
            let mut p = base.clone();
            p.interval_m = *i;
            p
        })
        .collect();
    let options = PlanOptions {
        samples,
        seed: a.seed.unwrap_or(scenario.run.seed),
        threads: a.threads,
        shard: Shard::WHOLE,
        max_minutes: None,
        progress: super::progress::samples(a.quiet),
    };
    let results = crate::planner::engine::plan_policies(&scenario, &options, &policies)?;
    let usable = scenario
        .fleet
        .vehicles
        .first()
        .and_then(|v| {
            let t = &scenario.fleet.vehicle_types[v.vehicle_type];
            v.wheels.first().map(|w| w.diameter_m - t.scrap_diameter_m)
        })
        .unwrap_or(0.0);
    let figures: Vec<_> = results
        .iter()
        .zip(&intervals)
        .map(|(r, i)| interval_figures(r, *i, usable))
        .collect();
    let header = StudyHeader {
        scenario: &scenario.name,
        scenario_file: &a.scenario,
        samples,
        seed: options.seed,
        horizon_days: scenario.run.horizon_days,
    };
    let table = study_table(&figures);
    let text = study_markdown(&header, &figures);
    write_tables(
        &out,
        &[table],
        &[TextFile {
            name: "summary.md".into(),
            text,
        }],
    )?;
    let done = out.commit()?;
    eprintln!("wrote {}", done.display());
    Ok(())
}
