//! `railwear fleet import MANIFEST --fleet FLEET.toml -o FLEET_MEASURED.toml` (issue 19):
//! the fleet at its latest wheel measurements ([`crate::fleet::campaign`]).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context};
use clap::{Args, Subcommand};

use super::CliError;
use crate::fleet::campaign::{measured_fleet_toml, Manifest, MeasuredFleet};
use crate::fleet::Fleet;
use crate::profile::io::write_atomically;

#[derive(Debug, Subcommand)]
pub enum FleetCommand {
    /// Start a fleet from its wheel measurement campaigns: every measured wheel from its
    /// latest profile and diameter, every measured vehicle from its latest odometer.
    ///
    /// MANIFEST is CSV with the columns vehicle, axle, side, file, date, odometer_km,
    /// diameter_mm (optional repeatability_mm), one row per wheel per campaign; `file` is
    /// the wheel's profile (MiniProf current or legacy, SIMPACK, CSV) relative to the
    /// manifest. The output is the fleet file with every vehicle listed and its wheels
    /// named, comments kept, paths rebased to the output's folder; it is checked by loading
    /// it before it replaces anything.
    Import(ImportArgs),
}

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// Measurement manifest (CSV).
    pub manifest: PathBuf,
    /// The fleet file the vehicles belong to.
    #[arg(long)]
    pub fleet: PathBuf,
    /// The measured fleet file to write.
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub overwrite: bool,
}

pub fn run(command: &FleetCommand) -> Result<(), CliError> {
    match command {
        FleetCommand::Import(a) => import(a),
    }
}

fn import(a: &ImportArgs) -> Result<(), CliError> {
    if a.out.exists() && !a.overwrite {
        return Err(CliError::User(anyhow!(
            "{} exists: pass --overwrite to replace it",
            a.out.display()
        )));
    }
    let fleet = Fleet::load(&a.fleet)?;
    let base_text = std::fs::read_to_string(&a.fleet)
        .with_context(|| format!("cannot read {}", a.fleet.display()))?;
    let manifest = Manifest::load(&a.manifest)?;
    let measured = MeasuredFleet::latest(&manifest, &fleet)?;
    let out_dir = match a.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let text = measured_fleet_toml(&base_text, &fleet, &measured, &a.manifest, &out_dir)
        .map_err(|e| CliError::User(anyhow!(e)))?;
    check_before_writing(&text, &out_dir, &a.out)?;
    write_atomically(&a.out, text.as_bytes())?;
    let wheels: usize = measured.vehicles.iter().map(|v| v.wheels.len()).sum();
    let dates = manifest.dates();
    println!(
        "wrote {} ({} of {} vehicles measured, {wheels} wheels; {} campaign(s), {} to {})",
        a.out.display(),
        measured.vehicles.len(),
        fleet.vehicles.len(),
        dates.len(),
        dates.first().map_or(String::new(), |d| d.to_string()),
        dates.last().map_or(String::new(), |d| d.to_string()),
    );
    for note in &measured.notes {
        eprintln!("note: {note}");
    }
    Ok(())
}

/// The written text must load as a fleet from the output's folder (its paths rebased there):
/// a fault of the import is found before anything is replaced.
fn check_before_writing(text: &str, out_dir: &Path, out: &Path) -> Result<(), CliError> {
    Fleet::from_toml_str(text, out_dir, out).map_err(|e| {
        CliError::Internal(anyhow!("the measured fleet does not load as a fleet: {e}"))
    })?;
    Ok(())
}
