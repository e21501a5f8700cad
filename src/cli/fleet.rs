//! `railwear fleet import MANIFEST --fleet FLEET.toml -o FLEET_MEASURED.toml` (issue 19):
//! the fleet at its latest wheel measurements ([`crate::fleet::campaign`]);
//! `railwear fleet synthesize SCENARIO -o DIR`: campaigns made by the planner with a known
//! wear factor ([`crate::calibrate::synthetic`]).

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
    /// Make measurement campaigns with the planner itself (a known wear factor, smooth
    /// measurement noise): the fleet's vehicles at staggered ages since their last turning,
    /// each wheel's profile after κ × its distance on the planner's reference trajectory.
    ///
    /// Writes OUT/manifest.csv (the columns `fleet import` and `calibrate` read),
    /// OUT/profiles/*.csv and OUT/README.md with the settings, the true factor among them.
    /// For testing a calibration and for a staggered fleet state to forecast from.
    Synthesize(SynthesizeArgs),
}

#[derive(Debug, Args)]
pub struct SynthesizeArgs {
    /// The scenario whose fleet and planner make the campaigns.
    pub scenario: PathBuf,
    /// Output folder.
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// The true wear-coefficient factor κ.
    #[arg(long, default_value_t = 1.5)]
    pub factor: f64,
    /// Number of campaigns.
    #[arg(long, default_value_t = 3)]
    pub campaigns: usize,
    /// Distance each vehicle runs between campaigns, km.
    #[arg(long, default_value_t = 5000.0)]
    pub interval_km: f64,
    /// Distance since turning of the oldest vehicle at the first campaign, km (the others
    /// evenly younger, the first new).
    #[arg(long, default_value_t = 20000.0)]
    pub max_age_km: f64,
    /// RMS of the smooth noise on each profile, mm.
    #[arg(long, default_value_t = 0.05)]
    pub noise_mm: f64,
    /// Date of the first campaign (YYYY-MM-DD).
    #[arg(long, default_value = "2026-01-15")]
    pub first_date: String,
    /// Days between campaigns.
    #[arg(long, default_value_t = 91)]
    pub days_between: i64,
    /// Points per written profile.
    #[arg(long, default_value_t = 200)]
    pub points: usize,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Replace an existing output folder's files.
    #[arg(long)]
    pub overwrite: bool,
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
        FleetCommand::Synthesize(a) => synthesize(a),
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

fn synthesize(a: &SynthesizeArgs) -> Result<(), CliError> {
    use crate::calibrate::synthetic::{synthesize, SyntheticSettings};
    let manifest = a.out.join("manifest.csv");
    if manifest.exists() && !a.overwrite {
        return Err(CliError::User(anyhow!(
            "{} exists: pass --overwrite to replace it",
            manifest.display()
        )));
    }
    let first_date = chrono::NaiveDate::parse_from_str(&a.first_date, "%Y-%m-%d")
        .map_err(|e| CliError::User(anyhow!("--first-date {}: {e}", a.first_date)))?;
    let scenario = crate::scenario::Scenario::load(&a.scenario)?;
    let settings = SyntheticSettings {
        factor: a.factor,
        campaigns: a.campaigns,
        interval_m: a.interval_km * 1e3,
        max_age_m: a.max_age_km * 1e3,
        noise_m: a.noise_mm * 1e-3,
        seed: a.seed,
        first_date,
        days_between: a.days_between,
        points: a.points,
    };
    let wheels = synthesize(&scenario, &settings).map_err(|e| CliError::User(anyhow!(e)))?;
    let profiles = a.out.join("profiles");
    std::fs::create_dir_all(&profiles)
        .with_context(|| format!("cannot create {}", profiles.display()))?;
    let mut rows = String::from("vehicle,axle,side,file,date,odometer_km,diameter_mm\n");
    for w in &wheels {
        let name = format!(
            "{}_{}{}_{}.csv",
            w.vehicle,
            w.axle,
            w.side.name(),
            w.campaign + 1
        );
        let comment = format!(
            "synthetic campaign {} of {}: reference wheel after {:.0} km (factor {} x {:.0} \
             km), noise {} mm RMS, seed {}",
            w.campaign + 1,
            a.campaigns,
            w.reference_m / 1e3,
            a.factor,
            w.reference_m / 1e3 / a.factor,
            a.noise_mm,
            a.seed
        );
        crate::profile::io::write_csv(&profiles.join(&name), &w.profile, &comment)?;
        rows.push_str(&format!(
            "{},{},{},profiles/{name},{},{:.1},{:.2}\n",
            w.vehicle,
            w.axle,
            w.side.name(),
            w.date,
            w.odometer_km,
            w.diameter_mm
        ));
    }
    write_atomically(&manifest, rows.as_bytes())?;
    let readme = format!(
        "# Synthetic measurement campaigns\n\nMade by `railwear fleet synthesize {}` \
         (railwear {}): {} campaign(s) {} days apart from {}, every vehicle of the fleet \
         measured, the oldest {} km since turning at the first campaign and the others evenly \
         younger, {} km between campaigns.\n\n- **True wear factor κ = {}** (each profile is \
         the planner's reference wheel after κ × its distance, most probable friction \
         state, each wheel position on its own loads).\n- Noise: a smooth field along the \
         profile normal, {} mm RMS, seed {} (`calibrate::synthetic`).\n- {} profile files, \
         {} points each.\n",
        a.scenario.display(),
        env!("CARGO_PKG_VERSION"),
        a.campaigns,
        a.days_between,
        first_date,
        a.max_age_km,
        a.interval_km,
        a.factor,
        a.noise_mm,
        a.seed,
        wheels.len(),
        a.points
    );
    write_atomically(&a.out.join("README.md"), readme.as_bytes())?;
    println!(
        "wrote {} ({} wheels in {} campaign(s), true factor {})",
        manifest.display(),
        wheels.len(),
        a.campaigns,
        a.factor
    );
    Ok(())
}
