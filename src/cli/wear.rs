//! `railwear wear …`: draw a wear law, replay a contact history into profile evolution.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::anyhow;
use clap::{ArgGroup, Args, Subcommand, ValueEnum};

use super::CliError;
use crate::contact::{Material, Side, TractionBound};
use crate::profile::io::{read_profile, ReadOptions, ReadProfile};
use crate::profile::ProfileKind;
use crate::report::output::OutputDir;
use crate::report::plot::{render, Line, LineFigure, LinePanel};
use crate::report::replay_report::write_replay;
use crate::wear::history::{read_history, HistoryReplay, LocalModel};
use crate::wear::law::{tgamma_wear_rate, ArchardParams, BrrParams, WearLaw, ZoboryParams};
use crate::wear::step::StepStrategy;
use crate::wear::{evolve_rail, evolve_wheel, EvolutionSettings, Smoothing};

#[derive(Debug, Subcommand)]
pub enum WearCommand {
    /// Draw a wear law (T-gamma K_W(I_W) as seed 000 Fig. 5, the KTH Archard wear map, the BRR
    /// rate, Zobory's tread rate), or print it as a table with --csv.
    Law(LawArgs),
    /// Replay a contact history (CSV, one row per time sample and patch; see the wear
    /// module docs for the columns) into wheel wear over --km or rail wear over --passages,
    /// writing profile snapshots, measures per step and plots to --out.
    Replay(ReplayArgs),
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum LawName {
    /// T-gamma / USFD local law (seeds 000, 002).
    Tgamma,
    /// Archard local law with the KTH wear map (seed 001).
    Archard,
    /// BRR global T-gamma law with Hertzian spreading (seed 004).
    Brr,
    /// Zobory's energy-dissipation law (seed 003).
    Zobory,
}

impl LawName {
    fn law(self) -> WearLaw {
        match self {
            LawName::Tgamma => WearLaw::Tgamma(Default::default()),
            LawName::Archard => WearLaw::Archard(ArchardParams::default()),
            LawName::Brr => WearLaw::BrrGlobal(BrrParams::default()),
            LawName::Zobory => WearLaw::Zobory(ZoboryParams::default()),
        }
    }
}

#[derive(Debug, Args)]
pub struct LawArgs {
    #[arg(long)]
    pub law: LawName,
    /// Plot file (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Print the law as CSV (T-gamma: iw_n_per_mm2, kw_ug_per_m_mm2 over 0–200 N/mm²).
    #[arg(long)]
    pub csv: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum SideArg {
    Left,
    Right,
    /// Both wheels of the axle, averaged.
    Both,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum BoundArg {
    Elliptic,
    Parabolic,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ModelArg {
    Fastsim,
    Fastrip,
}

#[derive(Debug, Args)]
#[command(group(ArgGroup::new("amount").required(true).args(["km", "passages"])))]
pub struct ReplayArgs {
    /// Contact history CSV.
    #[arg(long)]
    pub history: PathBuf,
    /// Wheel profile file the history's y_wheel_mm refer to.
    #[arg(long)]
    pub wheel: PathBuf,
    /// Rail profile file the history's y_rail_mm refer to.
    #[arg(long)]
    pub rail: PathBuf,
    #[arg(long)]
    pub law: LawName,
    /// Evolve the wheel over this many km (rail fixed).
    #[arg(long)]
    pub km: Option<f64>,
    /// Evolve the rail over this many axle passages (wheel fixed).
    #[arg(long)]
    pub passages: Option<f64>,
    /// Rows of which wheel to use: for --km, `both` averages the axle's two wheels; for
    /// --passages choose the rail (`left` or `right`): the two rails of a curve wear
    /// differently and are never averaged.
    #[arg(long, default_value = "both")]
    pub side: SideArg,
    /// Pressure FASTSIM gives the wear law per element: the Hertzian pressure (`elliptic`,
    /// as the laws' sources use) or Kalker's parabolic traction bound.
    #[arg(long, default_value = "elliptic")]
    pub fastsim_bound: BoundArg,
    /// Coefficient of friction for rebuilding the patches' local solutions.
    #[arg(long, default_value_t = 0.3)]
    pub mu: f64,
    /// Local tangential model.
    #[arg(long, default_value = "fastsim")]
    pub model: ModelArg,
    /// FASTSIM/FaStrip grid, NXxNY.
    #[arg(long, default_value = "20x20")]
    pub grid: String,
    /// Standard deviation of the area-conserving Gaussian smoothing of the wear depth, mm
    /// (0: none).
    #[arg(long, default_value_t = 1.0)]
    pub smoothing_sigma_mm: f64,
    /// Maximum wear depth per step, mm (adaptive steps; seed 002 uses 0.1 for wheels, KTH 0.05
    /// for rails).
    #[arg(long)]
    pub depth_step_mm: Option<f64>,
    /// Output folder (written atomically).
    #[arg(long, default_value = "reports/replay")]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
}

pub fn run(cmd: WearCommand) -> Result<(), CliError> {
    match cmd {
        WearCommand::Law(a) => law(&a),
        WearCommand::Replay(a) => replay(&a),
    }
}

/// A law drawn as labelled lines, with axis descriptions and CSV column names.
type LawTable = (
    Vec<(String, Vec<(f64, f64)>)>,
    &'static str,
    &'static str,
    [&'static str; 2],
);

/// The law as (x, y) points with axis descriptions and CSV column names.
fn law_table(name: LawName) -> LawTable {
    match name {
        LawName::Tgamma => (
            vec![(
                "K_W (seed 000 eq. 2, continuous branch)".into(),
                (0..=200)
                    .map(|i| (i as f64, tgamma_wear_rate(i as f64)))
                    .collect(),
            )],
            "I_W = T·γ/A [N/mm²]",
            "K_W [µg/(m·mm²)]",
            ["iw_n_per_mm2", "kw_ug_per_m_mm2"],
        ),
        LawName::Archard => {
            let p = ArchardParams::default();
            let v: Vec<f64> = (0..=150).map(|i| i as f64 * 0.01).collect();
            let line = |fraction: f64| {
                v.iter()
                    .map(|&v| (v, p.coefficient(v, fraction * p.hardness_pa) * 1e4))
                    .collect()
            };
            (
                vec![
                    ("p = 0.5 H".into(), line(0.5)),
                    ("p ≥ 0.8 H (seizure)".into(), line(0.8)),
                ],
                "sliding velocity [m/s]",
                "k [×1e-4] (dry; KTH map, UNCONFIRMED values)",
                ["v_slip_mps", "k_1e4_at_half_h"],
            )
        }
        LawName::Brr => {
            let p = BrrParams::default();
            (
                vec![(
                    "W(Tγ) (UNCONFIRMED coefficients)".into(),
                    (0..=400)
                        .map(|i| (i as f64, p.mass_rate(i as f64) * 1e9))
                        .collect(),
                )],
                "Tγ [N]",
                "W [µg/m]",
                ["t_gamma_n", "w_ug_per_m"],
            )
        }
        LawName::Zobory => {
            let p = ZoboryParams::default();
            (
                vec![(
                    "tread: k_t·Tγ (UNCONFIRMED k_t)".into(),
                    (0..=400)
                        .map(|i| (i as f64, p.k_tread_kg_per_j * i as f64 * 1e9))
                        .collect(),
                )],
                "dissipated energy per metre Tγ [N]",
                "worn mass [µg/m]",
                ["t_gamma_n", "mass_ug_per_m"],
            )
        }
    }
}

fn law(a: &LawArgs) -> Result<(), CliError> {
    let (lines, x_desc, y_desc, columns) = law_table(a.law);
    if a.csv {
        let mut out = format!("{},{}\n", columns[0], columns[1]);
        for (x, y) in &lines[0].1 {
            let _ = writeln!(out, "{x},{y}");
        }
        print!("{out}");
    }
    if let Some(path) = &a.plot {
        let figure = LineFigure {
            title: format!("wear law: {}", a.law.law().name()),
            panels: vec![LinePanel {
                x_desc: x_desc.into(),
                y_desc: y_desc.into(),
                lines: lines
                    .into_iter()
                    .map(|(label, points)| Line { label, points })
                    .collect(),
            }],
            width: 900,
            panel_height: 560,
        };
        render(path, &figure)?;
        eprintln!("wrote {}", path.display());
    }
    if !a.csv && a.plot.is_none() {
        return Err(CliError::User(anyhow!(
            "nothing to do: pass --csv and/or --plot FILE"
        )));
    }
    Ok(())
}

fn parse_grid(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || {
        CliError::User(anyhow!(
            "--grid must be NXxNY with positive integers, e.g. 20x20, got {text:?}"
        ))
    };
    let (x, y) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let nx = x.trim().parse::<usize>().map_err(|_| bad())?;
    let ny = y.trim().parse::<usize>().map_err(|_| bad())?;
    if nx == 0 || ny == 0 {
        return Err(bad());
    }
    Ok((nx, ny))
}

fn check_positive(flag: &str, value: f64) -> Result<(), CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(CliError::User(anyhow!(
            "{flag} must be positive, got {value}"
        )))
    }
}

fn read_kind(path: &Path, kind: ProfileKind) -> Result<ReadProfile, CliError> {
    Ok(read_profile(
        path,
        ReadOptions {
            kind: Some(kind),
            ..Default::default()
        },
    )?)
}

fn replay(a: &ReplayArgs) -> Result<(), CliError> {
    check_positive("--mu", a.mu)?;
    if a.passages.is_some() && a.side == SideArg::Both {
        return Err(CliError::User(anyhow!(
            "rail wear is per rail: pass --side left or --side right with --passages"
        )));
    }
    let grid = parse_grid(&a.grid)?;
    if let Some(km) = a.km {
        check_positive("--km", km)?;
    }
    if let Some(n) = a.passages {
        check_positive("--passages", n)?;
    }
    let history = read_history(&a.history)?;
    let wheel = read_kind(&a.wheel, ProfileKind::Wheel)?;
    let rail = read_kind(&a.rail, ProfileKind::Rail)?;
    let out = OutputDir::create(&a.out, a.overwrite)?;
    let law = a.law.law();
    let model = match a.model {
        ModelArg::Fastsim => LocalModel::Fastsim,
        ModelArg::Fastrip => LocalModel::Fastrip,
    };
    let mut replay = HistoryReplay::new(
        &history,
        law,
        a.mu,
        Material::default(),
        model,
        grid,
        wheel.frame,
        rail.frame,
    );
    replay.bound = match a.fastsim_bound {
        BoundArg::Elliptic => TractionBound::Elliptic,
        BoundArg::Parabolic => TractionBound::Parabolic,
    };
    replay.side = match a.side {
        SideArg::Left => Some(Side::Left),
        SideArg::Right => Some(Side::Right),
        SideArg::Both => None,
    };
    let smoothing = if a.smoothing_sigma_mm > 0.0 {
        Smoothing::Gaussian {
            sigma_mm: a.smoothing_sigma_mm,
        }
    } else {
        Smoothing::None
    };
    let mut step = StepStrategy::default();
    if let (
        Some(d),
        StepStrategy::Adaptive {
            wheel_depth_mm,
            rail_depth_mm,
            ..
        },
    ) = (a.depth_step_mm, &mut step)
    {
        check_positive("--depth-step-mm", d)?;
        *wheel_depth_mm = d;
        *rail_depth_mm = d;
    }
    let settings = EvolutionSettings {
        step,
        smoothing,
        ..Default::default()
    };
    let (snapshots, kind) = match (a.km, a.passages) {
        (Some(km), _) => (
            evolve_wheel(
                &mut replay,
                &wheel.profile,
                &rail.profile,
                km * 1e3,
                &settings,
            )
            .map_err(|e| CliError::User(anyhow!("{e}")))?,
            ProfileKind::Wheel,
        ),
        (None, Some(n)) => (
            evolve_rail(
                &mut replay,
                &[(wheel.profile.clone(), 1.0)],
                &rail.profile,
                n,
                &settings,
            )
            .map_err(|e| CliError::User(anyhow!("{e}")))?,
            ProfileKind::Rail,
        ),
        (None, None) => unreachable!("clap requires --km or --passages"),
    };
    write_replay(&out, &snapshots, kind)?;
    let done = out.commit()?;
    eprintln!("wrote {} ({} steps)", done.display(), snapshots.len() - 1);
    Ok(())
}
