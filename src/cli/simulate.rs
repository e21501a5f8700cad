//! `railwear simulate CASE.toml`: the deterministic single-section wear simulation, written
//! to an output folder ([`crate::report::simulate_report`] writes it).

use std::path::PathBuf;

use clap::Args;

use super::progress::Bar;
use super::CliError;
use crate::progress::SharedProgress;
use crate::report::output::OutputDir;
use crate::report::simulate_report::{summary, write_rail, write_wheel};
use crate::simulate::{prepare, SimulationResult};

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Case file (TOML; see `railwear::simulate::case`), e.g. networks/cases/florence_av08.toml.
    pub case: PathBuf,
    /// Output folder (written atomically; default reports/simulate/<case name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

pub fn run(a: &SimulateArgs) -> Result<(), CliError> {
    let case = prepare(&a.case)?;
    let target = a.out.clone().unwrap_or_else(|| {
        let stem = a
            .case
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("case");
        PathBuf::from("reports/simulate").join(stem)
    });
    let out = OutputDir::create(&target, a.overwrite)?;
    let started = std::time::Instant::now();
    let bar = indicatif::ProgressBar::new_spinner().with_style(
        indicatif::ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}")
            .expect("a valid progress template"),
    );
    bar.set_message("first wear-load evaluation");
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let progress = SharedProgress(std::sync::Arc::new(Bar(bar.clone())));
    let outcome = case.simulate_with_progress(progress);
    bar.finish_and_clear();
    let (result, log) = outcome?;
    let seconds = started.elapsed().as_secs_f64();
    match &result {
        SimulationResult::Wheel(snaps) => write_wheel(&out, "wheel", snaps)?,
        SimulationResult::Rail(snaps) => write_rail(&out, "rail", snaps, &case)?,
        SimulationResult::Combined(c) => {
            write_rail(&out, "rail", &c.rail, &case)?;
            if let Some(last) = c.wheel_per_rail_step.last() {
                write_wheel(&out, "wheel_last_rail_step", last)?;
            }
            if let Some(first) = c.wheel_per_rail_step.first() {
                write_wheel(&out, "wheel_first_rail_step", first)?;
            }
        }
    }
    out.write(
        "summary.txt",
        summary(&case, &result, &log, seconds).as_bytes(),
    )?;
    let done = out.commit()?;
    eprintln!(
        "wrote {} ({} dynamics-driven wear-load evaluations, {seconds:.1} s)",
        done.display(),
        log.len()
    );
    Ok(())
}
