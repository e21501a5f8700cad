//! `railwear wheel-states SCENARIO --km K …`: the planner's reference wheel profile of each
//! vehicle start set after K km ([`crate::planner::reference::reference_wheel_states`]),
//! written as profile CSVs (`<vehicle type>_set<N>_<K>km.csv`) that case files can name as
//! wheel classes.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::planner::reference::reference_wheel_states;
use crate::profile::io::to_csv_string;
use crate::report::output::OutputDir;
use crate::scenario::Scenario;

/// Largest distance asked for (km): ten times a long wheel life (≈ 10⁵ km between
/// turnings), a bound against an endless run, not a model.
const MAX_KM: f64 = 1e6;

/// Most distances in one call.
const MAX_DISTANCES: usize = 100;

#[derive(Debug, Args)]
pub struct WheelStatesArgs {
    /// Scenario file (network, fleet, [planner]): its reference wheel trajectories.
    pub scenario: PathBuf,
    /// Distance run (km), once per state wanted, e.g. `--km 28000 --km 51000`.
    #[arg(long, required = true)]
    pub km: Vec<f64>,
    /// Output folder (written atomically).
    #[arg(long, default_value = "reports/wheel_states")]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

pub fn run(a: &WheelStatesArgs) -> Result<(), CliError> {
    if a.km.len() > MAX_DISTANCES {
        return Err(CliError::User(anyhow::anyhow!(
            "--km given {} times: at most {MAX_DISTANCES}",
            a.km.len()
        )));
    }
    if let Some(bad) =
        a.km.iter()
            .find(|k| !(k.is_finite() && (0.0..=MAX_KM).contains(*k)))
    {
        return Err(CliError::User(anyhow::anyhow!(
            "--km {bad} is invalid: must be between 0 and {MAX_KM} km"
        )));
    }
    let scenario = Scenario::load(&a.scenario)?;
    let out = OutputDir::create(&a.out, a.overwrite)?;
    let distances: Vec<f64> = a.km.iter().map(|k| k * 1e3).collect();
    let states = reference_wheel_states(&scenario, &distances)?;
    for s in &states {
        let name = format!(
            "{}_set{}_{:.0}km.csv",
            s.vehicle_type,
            s.start_set + 1,
            s.asked_m / 1e3
        );
        let comment = format!(
            "railwear wheel-states {} --km {:.0}: the planner's reference wheel trajectory \
             (vehicle-mean wheel, most probable friction state, median wear factor, no turning)\n\
             vehicle type {}, start set {}, at {:.1} km (the step nearest to {:.0} km)",
            a.scenario.display(),
            s.asked_m / 1e3,
            s.vehicle_type,
            s.start_set + 1,
            s.distance_m / 1e3,
            s.asked_m / 1e3
        );
        out.write(&name, to_csv_string(&s.profile, &comment).as_bytes())?;
    }
    let done = out.commit()?;
    eprintln!("wrote {} ({} wheel profiles)", done.display(), states.len());
    Ok(())
}
