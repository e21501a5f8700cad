//! `railwear validate [FILE] [--out DIR] [--scale F] [--site TEXT]`: the field validation of
//! [`crate::validate`] — every site of the validation file run to the seed's horizon,
//! written as `validation.md`, `validation.parquet`/`.csv` and `validation.svg`.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::report::output::OutputDir;
use crate::report::plot::render;
use crate::report::tables::write_tables;
use crate::report::validation_report::{
    validation_figure, validation_markdown, validation_table, wheel_validation_table,
};
use crate::validate::{run_all, ValidationSpec};

/// Smallest accepted `--scale`: 10⁻⁴ (a quick look at 0.9 kt on 8.9 MGT still takes a step).
const MIN_SCALE: f64 = 1e-4;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Validation file (TOML; see `railwear::validate::spec`).
    #[arg(default_value = "networks/validation.toml")]
    pub file: PathBuf,
    /// Output folder (written atomically).
    #[arg(long, default_value = "reports/validation")]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Multiply every horizon by F (0 < F ≤ 1) for a quick look; the report then says
    /// that it is no validation.
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Run only the sites whose name contains TEXT (repeat for several; case-sensitive):
    /// e.g. `--site Florence` or `--site "2+970"`. The report then covers those sites.
    #[arg(long = "site", value_name = "TEXT")]
    pub sites: Vec<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(a: &ValidateArgs) -> Result<(), CliError> {
    if !(a.scale.is_finite() && (MIN_SCALE..=1.0).contains(&a.scale)) {
        return Err(CliError::User(anyhow::anyhow!(
            "--scale {} is invalid: must be between {MIN_SCALE} and 1",
            a.scale
        )));
    }
    let mut spec = ValidationSpec::load(&a.file)?;
    if !a.sites.is_empty() {
        let wanted = |name: &str| a.sites.iter().any(|t| name.contains(t.as_str()));
        spec.sites.retain(|s| wanted(&s.name));
        spec.wheel_sites.retain(|s| wanted(&s.name));
        if spec.sites.is_empty() && spec.wheel_sites.is_empty() {
            return Err(CliError::User(anyhow::anyhow!(
                "{}: no site's name contains {}",
                a.file.display(),
                a.sites
                    .iter()
                    .map(|t| format!("{t:?}"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            )));
        }
    }
    let out = OutputDir::create(&a.out, a.overwrite)?;
    let bar = super::progress::bar(
        a.quiet,
        "{bar:30} {pos}/{len} sites [{elapsed_precise}] {msg}",
    );
    bar.set_length((spec.sites.len() + spec.wheel_sites.len()) as u64);
    bar.enable_steady_tick(std::time::Duration::from_millis(500));
    let started = std::time::Instant::now();
    let results = run_all(&spec, a.scale, &|name| {
        bar.set_message(name.to_string());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let results = results?;
    let seconds = started.elapsed().as_secs_f64();
    write_tables(
        &out,
        &[
            validation_table(&results.sites),
            wheel_validation_table(&results.wheel_sites),
        ],
        &[],
    )?;
    render(&out.file("validation.svg"), &validation_figure(&results))?;
    out.write(
        "validation.md",
        validation_markdown(&results, a.scale, seconds).as_bytes(),
    )?;
    let done = out.commit()?;
    eprintln!(
        "wrote {} ({} sites, {seconds:.0} s)",
        done.display(),
        results.sites.len() + results.wheel_sites.len()
    );
    Ok(())
}
