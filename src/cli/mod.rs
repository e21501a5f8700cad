//! The command-line interface: clap definitions and the mapping of each command onto the
//! library. Logic a library user would need lives in the library, not here.
//!
//! Exit codes: 0 success, 1 user error (bad input, with a message naming the file, key and
//! value), 2 internal error (a bug: please report it).

pub mod calibrate;
pub mod contact;
pub mod fleet;
pub mod network;
pub mod operation;
pub mod profile;
pub mod progress;
pub mod run;
pub mod simulate;
pub mod track;
pub mod validate;
pub mod vehicle;
pub mod wear;
pub mod wheel_states;

use clap::{Parser, Subcommand};

/// railwear — forecasts of railway wheel and rail profile wear across a network and fleet.
///
/// All lengths in files and on the command line are in the unit their name says (`_mm`,
/// `_m`, `_kmh`); profile point files are in mm.
#[derive(Debug, Parser)]
#[command(name = "railwear", version, about, long_about = None)]
pub struct Cli {
    /// Without a command: `railwear run` on the bundled default scenario.
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Wheel and rail profiles: generate standard profiles, measure (Sh, Sd, qR, rail wear)
    /// and plot.
    #[command(subcommand)]
    Profile(profile::ProfileCommand),
    /// Wheel–rail contact: scan a wheelset's contact over lateral shifts, solve one patch's
    /// creep forces, plot contact positions, Δr and a traction map.
    #[command(subcommand)]
    Contact(contact::ContactCommand),
    /// Track: irregularity realisations from PSD models, section geometry files, measured
    /// irregularity files and their PSD.
    #[command(subcommand)]
    Track(track::TrackCommand),
    /// Networks: validate a network file, draw its plan view with curve radii.
    #[command(subcommand)]
    Network(network::NetworkCommand),
    /// Operation: sample the semi-Markov operation histories of a scenario's fleet and write
    /// them with the passage accounting (Parquet and CSV).
    #[command(subcommand)]
    Operation(operation::OperationCommand),
    /// Statistical virtual track of a scenario (seed 002 Table 1 form) with its error against
    /// the full network.
    VirtualTrack(operation::VirtualTrackArgs),
    /// Wear laws and wear replay: draw a law (T-gamma, KTH Archard map, BRR, Zobory), replay a
    /// contact history (from railwear or Simpack/GENSYS/VAMPIRE) into profile evolution.
    #[command(subcommand)]
    Wear(wear::WearCommand),
    /// Quasi-static (steady) curving of a vehicle on a circular curve: per wheelset lateral
    /// displacement and angle of attack, per wheel Y, Q, T-gamma and contact patches.
    Curving(vehicle::CurvingArgs),
    /// A time-domain run of a vehicle over a section (optionally with irregularities):
    /// diagnostics and contact history as CSV, and a plot.
    Dynamics(vehicle::DynamicsArgs),
    /// The deterministic single-section wear simulation of a case file: dynamics → wear →
    /// scaled step → profile update until a mileage or tonnage, with profiles, measures and
    /// plots per step.
    Simulate(simulate::SimulateArgs),
    /// The field validation: every site of networks/validation.toml (the seeds' measured
    /// rail wear, Florence and Tvärbanan) run to the seed's own horizon with its bundled
    /// case; validation.md with predicted/measured per point, tables and plots.
    Validate(validate::ValidateArgs),
    /// The Monte Carlo fleet forecast of a scenario (default: the bundled Florence T1
    /// scenario into reports/default): wheel and rail profile manifolds, maintenance
    /// measures, time to limit, workshop load, summary.md and report.html.
    Run(run::RunArgs),
    /// Merge the partial results of `railwear run --shard K/N` runs (e.g. a Slurm job
    /// array) into the report one run gives, bit for bit.
    Merge(run::MergeArgs),
    /// The planner's reference wheel profile of each vehicle after given distances (worn
    /// wheel classes for case files from railwear's own wheel evolution on a network).
    WheelStates(wheel_states::WheelStatesArgs),
    /// Calibrate the wear-coefficient factor to the fleet's own measurement campaigns:
    /// its posterior per vehicle type, predicted against measured wear, a hold-out check
    /// with three or more campaigns, and a calibrated scenario for `railwear run`.
    Calibrate(calibrate::CalibrateArgs),
    /// Fleets: start a fleet from its wheel measurement campaigns (`fleet import`).
    #[command(subcommand)]
    Fleet(fleet::FleetCommand),
    /// Reprofiling-interval study: per preventive interval, wheel life in km, material
    /// turned off, probability of reaching a limit before the interval, workshop load.
    ReprofilingStudy(run::StudyArgs),
}

/// A failed command: a user error (exit 1) or an internal one (exit 2).
#[derive(Debug)]
pub enum CliError {
    User(anyhow::Error),
    Internal(anyhow::Error),
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::User(_) => 1,
            CliError::Internal(_) => 2,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::User(e) => write!(f, "error: {}", chain_text(e)),
            CliError::Internal(e) => write!(f, "internal error (please report): {}", chain_text(e)),
        }
    }
}

/// An error and its causes, "outer: cause: …", leaving out a cause whose text the message
/// already holds (library errors name their source in their own message, so anyhow's `{:#}`
/// would print it once per level).
fn chain_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
    }
    text
}

/// Library errors reach the CLI because of bad input: they are user errors.
impl<E: Into<anyhow::Error>> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError::User(e.into())
    }
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<(), CliError> {
    let Some(command) = cli.command else {
        return run::run(&run::RunArgs::default());
    };
    match command {
        Command::Profile(cmd) => profile::run(cmd),
        Command::Contact(cmd) => contact::run(cmd),
        Command::Track(cmd) => track::run(cmd),
        Command::Network(cmd) => network::run_network(cmd),
        Command::Operation(cmd) => operation::run_operation(cmd),
        Command::VirtualTrack(args) => operation::run_virtual_track(args),
        Command::Wear(cmd) => wear::run(cmd),
        Command::Curving(args) => vehicle::curving(&args),
        Command::Dynamics(args) => vehicle::dynamics(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Validate(args) => validate::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Merge(args) => run::merge(&args),
        Command::ReprofilingStudy(args) => run::study(&args),
        Command::WheelStates(args) => wheel_states::run(&args),
        Command::Fleet(command) => fleet::run(&command),
        Command::Calibrate(args) => calibrate::run(&args),
    }
}
