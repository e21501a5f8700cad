//! `railwear network …` commands: check and plot network files.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::CliError;
use crate::network::{Lubrication, Network, RailSide};
use crate::report::network_plot::plot_network;

#[derive(Debug, Subcommand)]
pub enum NetworkCommand {
    /// Validate a network file (nodes, sections, rails, geometry, profile files) and print a
    /// summary of its sections.
    Check(CheckArgs),
    /// Draw the plan view of a network with the radius of every curve (.svg or .png).
    Plot(PlotArgs),
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Network file (TOML).
    pub file: PathBuf,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Network file (TOML).
    pub file: PathBuf,
    /// Output plot (.svg or .png).
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: PathBuf,
}

pub fn run_network(cmd: NetworkCommand) -> Result<(), CliError> {
    match cmd {
        NetworkCommand::Check(args) => run_check(args),
        NetworkCommand::Plot(args) => {
            let network = Network::load(&args.file)?;
            plot_network(&args.out, &network)?;
            eprintln!("plot written to {}", args.out.display());
            Ok(())
        }
    }
}

fn lubrication_text(l: &Lubrication) -> String {
    match l {
        Lubrication::Deliberate {
            lubricator_distance_m,
        } => format!("deliberate@{lubricator_distance_m:.0}m"),
        other => other.name().to_string(),
    }
}

fn run_check(args: CheckArgs) -> Result<(), CliError> {
    let network = Network::load(&args.file)?;
    println!(
        "{}: {} — {} nodes, {} sections, {:.3} km of line, {} connected part(s)",
        args.file.display(),
        network.name,
        network.graph().node_count(),
        network.sections().len(),
        network.line_length_m() / 1000.0,
        network.connected_parts()
    );
    println!(
        "{:<10} {:<8} {:<8} {:>9} {:>7} {:>9} {:>9}  {:<22} {:<22}",
        "section",
        "from",
        "to",
        "length m",
        "track",
        "min R m",
        "v km/h",
        "left rail",
        "right rail"
    );
    for s in network.sections() {
        let min_r = s
            .pieces()
            .iter()
            .filter(|p| p.curvature_per_m != 0.0)
            .map(|p| p.radius_m())
            .fold(f64::INFINITY, f64::min);
        println!(
            "{:<10} {:<8} {:<8} {:>9.1} {:>7} {:>9} {:>9}  {:<22} {:<22}",
            s.id,
            network.node(s.from).id,
            network.node(s.to).id,
            s.length_m(),
            format!("{:?}", s.layout).to_lowercase(),
            if min_r.is_finite() {
                format!("{min_r:.0}")
            } else {
                "straight".into()
            },
            format!("{:.0}/{:.0}", s.speed_mps[0] * 3.6, s.speed_mps[1] * 3.6),
            lubrication_text(&s.rail(RailSide::Left).lubrication),
            lubrication_text(&s.rail(RailSide::Right).lubrication),
        );
    }
    println!("ok");
    Ok(())
}
