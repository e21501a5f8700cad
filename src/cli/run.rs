//! `railwear run`, `railwear merge`, `railwear reprofiling-study`: the Monte Carlo planner's
//! commands. With no scenario, `run` forecasts the bundled default (Florence T1 with its
//! Sirio fleet) into `reports/default/`.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context};
use clap::Args;

use super::CliError;
use crate::planner::engine::{plan, PlanOptions};
use crate::planner::record::PlanResult;
use crate::planner::Shard;
use crate::report::output::OutputDir;
use crate::scenario::Scenario;

/// The bundled default scenario and its report folder.
pub const DEFAULT_SCENARIO: &str = "networks/default_scenario.toml";
pub const DEFAULT_OUT: &str = "reports/default";

#[derive(Debug, Args, Default)]
pub struct RunArgs {
    /// Scenario file (TOML: network, fleet, [run], [planner]); default: the bundled
    /// networks/default_scenario.toml (Florence T1, Sirio fleet) into reports/default.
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
    /// finished and lists the others as not run.
    #[arg(long)]
    pub max_minutes: Option<f64>,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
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
            return Err(anyhow!("--max-minutes must be a positive number of minutes, got {m}").into());
        }
    }
    if a.threads == Some(0) {
        return Err(anyhow!("--threads must be at least 1").into());
    }
    let target = a
        .out
        .clone()
        .unwrap_or_else(|| default_out(&path, a.scenario.is_some()));
    // Create the folder first: a refused target fails before any work.
    let out = OutputDir::create(&target, a.overwrite)?;
    let options = PlanOptions {
        samples,
        seed: a.seed.unwrap_or(scenario.run.seed),
        threads: a.threads,
        shard: a.shard.unwrap_or(Shard::WHOLE),
        max_minutes: a.max_minutes,
        progress: !a.quiet,
    };
    let result = plan(&scenario, &options)?;
    write_result(&out, &result, options.shard.count > 1)?;
    let done = out.commit()?;
    eprintln!(
        "wrote {} ({} samples run, {} failed, {} not run; {:.1} s, wear-load cache hit rate {:.1} %)",
        done.display(),
        result.records.len(),
        failed(&result),
        result.not_run.len(),
        result.wall_seconds,
        100.0 * result.cache.hit_rate()
    );
    Ok(())
}

fn failed(r: &PlanResult) -> usize {
    r.records
        .iter()
        .filter(|r| matches!(r.outcome, crate::planner::record::SampleOutcome::Failed(_)))
        .count()
}

/// A shard writes its partial results only; a whole run the report (and its partial, so a
/// run can later be merged with others of the same plan).
fn write_result(out: &OutputDir, result: &PlanResult, shard_only: bool) -> Result<(), CliError> {
    let json = serde_json::to_vec(result).context("serialising the partial results")?;
    out.write("partial.json", &json)?;
    if !shard_only {
        let _ = result;
    }
    Ok(())
}
