//! `railwear operation sample` and `railwear virtual-track` (with the planner's wear check of
//! the virtual track): commands on scenarios.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, Subcommand};

use super::CliError;
use crate::network::{virtual_track, VirtualTrack, VirtualTrackOptions};
use crate::operation::SampleSettings;
use crate::planner::virtual_check::{WearCheck, WearCheckReport};
use crate::report::operation_tables::{operation_tables, virtual_track_outputs};
use crate::report::output::OutputDir;
use crate::report::tables::write_tables;
use crate::report::virtual_track_wear::{wear_check_markdown, wear_check_table};
use crate::scenario::Scenario;

#[derive(Debug, Subcommand)]
pub enum OperationCommand {
    /// Sample the operation histories of a scenario's fleet and write them, with the passage
    /// accounting, as Parquet and CSV tables.
    Sample(SampleArgs),
}

#[derive(Debug, Args)]
pub struct SampleArgs {
    /// Scenario file (TOML naming a network and a fleet).
    pub scenario: PathBuf,
    /// Horizon, days (default: the scenario's run.horizon_days).
    #[arg(long)]
    pub days: Option<u64>,
    /// Master seed (default: the scenario's run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Monte Carlo sample index (its own random streams).
    #[arg(long, default_value_t = 0)]
    pub sample: u32,
    /// Output folder (written atomically).
    #[arg(long, default_value = "reports/operation")]
    pub out: PathBuf,
    /// Replace the output folder if it exists and is not empty.
    #[arg(long)]
    pub overwrite: bool,
}

#[derive(Debug, Args)]
pub struct VirtualTrackArgs {
    /// Scenario file (TOML naming a network and a fleet).
    pub scenario: PathBuf,
    /// Number of curvature classes (default: the scenario's, else 10).
    #[arg(long)]
    pub classes: Option<usize>,
    /// Weight the track by a sampled history of this many days instead of the stationary
    /// expectation of the routing chain.
    #[arg(long)]
    pub days: Option<u64>,
    /// Seed of the sampled history (with --days; default: the scenario's run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output folder (written atomically): virtual_track.csv/.parquet, virtual_track.md and,
    /// with the wear check, virtual_track_wear.csv/.parquet.
    #[arg(long, default_value = "reports/virtual_track")]
    pub out: PathBuf,
    /// Replace the output folder if it exists and is not empty.
    #[arg(long)]
    pub overwrite: bool,
    /// Skip the planner's wear check (wheel wear of the virtual track against the full
    /// network's, by steady curving; run by default when the fleet has vehicles).
    #[arg(long)]
    pub no_wear_check: bool,
}

pub fn run_operation(cmd: OperationCommand) -> Result<(), CliError> {
    match cmd {
        OperationCommand::Sample(args) => run_sample(args),
    }
}

fn settings(
    scenario: &Scenario,
    days: Option<u64>,
    seed: Option<u64>,
    sample: u32,
) -> Result<SampleSettings, CliError> {
    let horizon_days = days.unwrap_or(scenario.run.horizon_days);
    if horizon_days == 0 {
        return Err(CliError::User(anyhow::anyhow!(
            "--days = 0: the horizon must be at least one day"
        )));
    }
    Ok(SampleSettings {
        seed: seed.unwrap_or(scenario.run.seed),
        sample,
        horizon_days,
    })
}

fn run_sample(args: SampleArgs) -> Result<(), CliError> {
    let scenario = Scenario::load(&args.scenario)?;
    let settings = settings(&scenario, args.days, args.seed, args.sample)?;
    let out = OutputDir::create(&args.out, args.overwrite)?;
    let sample = scenario.sample_operation(settings)?;
    let tables = operation_tables(&scenario, &sample);
    write_tables(&out, &tables, &[])?;
    out.commit()?;
    let runs: usize = sample.histories.iter().map(|h| h.runs.len()).sum();
    let km: f64 = sample
        .histories
        .iter()
        .flat_map(|h| h.runs.iter())
        .map(|r| scenario.network.section(r.section as usize).length_m() / 1000.0)
        .sum();
    println!(
        "{}: case ({}) {}; {} vehicles, {} days, seed {}, sample {}: {} section runs, {:.0} \
            vehicle-km",
        scenario.name,
        scenario.case.letter(),
        scenario.case.description(),
        scenario.fleet.vehicles.len(),
        settings.horizon_days,
        settings.seed,
        settings.sample,
        runs,
        km
    );
    for t in &tables {
        println!("  {:<18} {:>9} rows", t.name, t.rows());
    }
    println!("written to {} (Parquet and CSV)", args.out.display());
    Ok(())
}

pub fn run_virtual_track(args: VirtualTrackArgs) -> Result<(), CliError> {
    let scenario = Scenario::load(&args.scenario)?;
    let mut options: VirtualTrackOptions = scenario.virtual_track.clone();
    if let Some(n) = args.classes {
        options.classes = n;
        options.radius_edges_m = None;
    }
    let out = OutputDir::create(&args.out, args.overwrite)?;
    let (passes, weighting) = match args.days {
        Some(days) => {
            let settings = settings(&scenario, Some(days), args.seed, 0)?;
            let sample = scenario.sample_operation(settings)?;
            (
                sample.account.passes_by_direction(&scenario.network),
                format!("sampled history, {days} days, seed {}", settings.seed),
            )
        }
        None => (
            scenario.expected_passes()?,
            "stationary expectation of the routing chain".to_string(),
        ),
    };
    let vt = virtual_track(&scenario.network, &passes, &options)?;
    let (table, mut md) =
        virtual_track_outputs(&format!("{} (traffic: {weighting})", scenario.name), &vt);
    let mut tables = vec![table];
    if args.no_wear_check {
        md.text
            .push_str("\nWear check: skipped (--no-wear-check).\n");
    } else if scenario.fleet.vehicles.is_empty() {
        md.text
            .push_str("\nWear check: none — the fleet has no vehicles simulated wheel by wheel.\n");
    } else {
        let started = Instant::now();
        let report = wear_check(&scenario, &vt, &passes)?;
        tables.push(wear_check_table(&report));
        md.text
            .push_str(&wear_check_markdown(&report, &scenario.planner.friction));
        md.text.push_str(&format!(
            "\nWear check run time: {:.1} s.\n",
            started.elapsed().as_secs_f64()
        ));
    }
    md.text.push('\n');
    write_tables(&out, &tables, std::slice::from_ref(&md))?;
    out.commit()?;
    print!("{}", md.text);
    let names: Vec<String> = tables
        .iter()
        .map(|t| format!("{}.csv/.parquet", t.name))
        .collect();
    println!(
        "written to {} ({}, virtual_track.md)",
        args.out.display(),
        names.join(", ")
    );
    Ok(())
}

/// The wear check with a progress bar over its steady-curving solves.
fn wear_check(
    scenario: &Scenario,
    vt: &VirtualTrack,
    passes: &[[f64; 2]],
) -> Result<WearCheckReport, CliError> {
    let check = WearCheck::new(scenario, vt, passes)?;
    let bar = super::progress::bar(
        false,
        "{spinner} wear check: steady curving {pos}/{len} [{elapsed_precise} elapsed, ETA {eta}] \
            {wide_bar}",
    );
    bar.set_length(check.solves() as u64);
    let report = check.run(&|| bar.inc(1));
    bar.finish_and_clear();
    Ok(report)
}
