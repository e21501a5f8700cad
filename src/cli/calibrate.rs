//! `railwear calibrate SCENARIO --campaigns MANIFEST [--out DIR]` (issue 19 item 4): the
//! posterior of the wear-coefficient factor from the fleet's measurement campaigns
//! ([`crate::calibrate`]), its report and a calibrated scenario.

use std::path::PathBuf;

use anyhow::{anyhow, Context};
use clap::Args;

use super::CliError;
use crate::calibrate::{calibrate, calibrated_scenario_toml, CalibrationSettings};
use crate::fleet::campaign::Manifest;
use crate::report::calibration_report::{
    calibration_markdown, plot_predicted_vs_measured, posterior_csv, predictions_csv,
};
use crate::report::output::OutputDir;
use crate::scenario::Scenario;
use crate::stats::importance::{LogNormal, MAX_DRAWS};

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Scenario file: its fleet (the campaigns' vehicles), network and planner settings.
    pub scenario: PathBuf,
    /// Measurement manifest (CSV, as `railwear fleet import` reads it) with two or more
    /// campaigns: every wheel measured in two consecutive campaigns of its vehicle is a pair.
    #[arg(long)]
    pub campaigns: PathBuf,
    /// Output folder (written atomically).
    #[arg(long, default_value = "reports/calibration")]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
    /// κ is bounded to [1/K, K]: the reference trajectories are followed to K times each
    /// pair's distance (cost grows with K).
    #[arg(long, default_value_t = 10.0)]
    pub max_factor: f64,
    /// Prior log standard deviation of κ (default ln 10 / 1.645: 90 % between 1/10 and 10,
    /// the seeds' models were 4–18× off before tuning).
    #[arg(long)]
    pub prior_log_sd: Option<f64>,
    /// Importance draws.
    #[arg(long, default_value_t = 20_000)]
    pub draws: usize,
    /// Seed of the draws.
    #[arg(long, default_value_t = 19)]
    pub seed: u64,
}

pub fn run(a: &CalibrateArgs) -> Result<(), CliError> {
    let mut settings = CalibrationSettings {
        max_factor: a.max_factor,
        draws: a.draws,
        seed: a.seed,
        ..Default::default()
    };
    if let Some(s) = a.prior_log_sd {
        if !(s.is_finite() && s > 0.0 && s <= 5.0) {
            return Err(CliError::User(anyhow!(
                "--prior-log-sd {s}: must be in (0, 5]"
            )));
        }
        settings.prior = LogNormal {
            median: settings.prior.median,
            log_sd: s,
        };
    }
    if !(10..=MAX_DRAWS).contains(&a.draws) {
        return Err(CliError::User(anyhow!(
            "--draws {}: between 10 and {MAX_DRAWS}",
            a.draws
        )));
    }
    let scenario = Scenario::load(&a.scenario)?;
    let text = std::fs::read_to_string(&a.scenario)
        .with_context(|| format!("cannot read {}", a.scenario.display()))?;
    let manifest = Manifest::load(&a.campaigns)?;
    let out = OutputDir::create(&a.out, a.overwrite)?;
    eprintln!(
        "following the reference trajectories of {} campaign start(s) to {}× their distance …",
        manifest.dates().len().saturating_sub(1),
        a.max_factor
    );
    let c = calibrate(&scenario, &manifest, settings)?;
    out.write(
        "calibration.md",
        calibration_markdown(&c, &a.scenario, &a.campaigns).as_bytes(),
    )?;
    out.write("predictions.csv", predictions_csv(&c).as_bytes())?;
    out.write("posterior.csv", posterior_csv(&c).as_bytes())?;
    plot_predicted_vs_measured(&out.file("predicted_vs_measured.svg"), &c)?;
    let calibrated =
        calibrated_scenario_toml(&text, &a.scenario, out.target(), &c.pooled.posterior)
            .map_err(|e| CliError::User(anyhow!(e)))?;
    out.write("calibrated_scenario.toml", calibrated.as_bytes())?;
    let written = out.commit()?;
    let p = &c.pooled.posterior;
    println!(
        "wrote {} ({} pairs; κ median {:.3}, 90 % [{:.3}, {:.3}], ESS {:.0})",
        written.display(),
        c.pairs.len(),
        p.median,
        p.q05,
        p.q95,
        p.ess
    );
    Ok(())
}
