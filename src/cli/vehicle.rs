//! `railwear curving …` (quasi-static steady curving) and `railwear dynamics …` (a time run
//! over a section, with diagnostics, contact history and a plot).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::anyhow;
use clap::{Args, ValueEnum};

use super::CliError;
use crate::contact::{PolachParams, Side, TangentialModel};
use crate::profile::io::{read_profile, ReadOptions};
use crate::profile::standard::RailInclination;
use crate::profile::ProfileKind;
use crate::report::output::OutputDir;
use crate::report::plot::{render, Line, LineFigure, LinePanel};
use crate::track::{
    irregularity_rng, IrregularityGenerator, IrregularityModel, IrregularitySpec, Section,
};
use crate::vehicle::curving::{steady_curving, CurvingCase, CurvingSolution};
use crate::vehicle::record::{diagnostics_csv, history_csv, DiagnosticRow};
use crate::vehicle::setup::{vehicle_contacts, Rails, TableCache};
use crate::vehicle::{run, DynamicsRun, DynamicsSettings, RunOptions, TrackTable, VehicleModel};

/// Tangential (creep force) model of the dynamics.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum CreepModel {
    /// Polach (1999 basic form).
    Polach,
    /// Kalker's linear theory saturated by Shen–Hedrick–Elkins.
    She,
    /// Kalker's linear theory (unbounded).
    Linear,
}

impl CreepModel {
    pub fn model(self) -> TangentialModel {
        match self {
            CreepModel::Polach => TangentialModel::Polach(PolachParams::default()),
            CreepModel::She => TangentialModel::ShenHedrickElkins,
            CreepModel::Linear => TangentialModel::Linear,
        }
    }
}

/// What the vehicle runs on.
#[derive(Debug, Args)]
pub struct TrackArgs {
    /// Rail profile file for both rails (default: new UIC60 at 1:40, built in).
    #[arg(long, value_name = "FILE")]
    pub rail: Option<PathBuf>,
    /// Track gauge (mm).
    #[arg(long, default_value_t = 1435.0)]
    pub gauge_mm: f64,
    /// Coefficient of friction on both rails.
    #[arg(long, default_value_t = 0.3)]
    pub mu: f64,
    /// Creep force model.
    #[arg(long, default_value = "polach")]
    pub creep: CreepModel,
}

/// `railwear curving`.
#[derive(Debug, Args)]
#[command(
    after_help = "Signs: lateral displacement, angle of attack and Y are positive towards the \
        OUTSIDE of the curve \
(attack: the wheelset's front turned outwards); Q is the vertical force on the rail. A radius > 0 \
        is a left curve, < 0 a right curve."
)]
pub struct CurvingArgs {
    /// Vehicle file (TOML), or a bundled vehicle: manchester, sirio, a32.
    #[arg(long)]
    pub vehicle: String,
    /// Curve radius (m); > 0 left curve, < 0 right curve.
    #[arg(long, allow_hyphen_values = true)]
    pub radius_m: f64,
    /// Cant: raise of the outer rail (mm).
    #[arg(long, default_value_t = 0.0)]
    pub cant_mm: f64,
    /// Speed (km/h).
    #[arg(long)]
    pub speed_kmh: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub track: TrackArgs,
}

/// `railwear dynamics`.
#[derive(Debug, Args)]
pub struct DynamicsArgs {
    /// Vehicle file (TOML), or a bundled vehicle: manchester, sirio, a32.
    #[arg(long)]
    pub vehicle: String,
    /// Section file (TOML, see `railwear track section`).
    #[arg(long)]
    pub section: PathBuf,
    /// Speed (km/h).
    #[arg(long)]
    pub speed_kmh: f64,
    /// Irregularity model (fra1…fra6, german-low, german-high, …); none if not given.
    #[arg(long)]
    pub irregularities: Option<String>,
    /// Seed of the irregularity realisation.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output interval of diagnostics and contact history (m).
    #[arg(long, default_value_t = 0.5)]
    pub output_step_m: f64,
    /// Initial lateral displacement of every wheelset (mm).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub initial_shift_mm: f64,
    /// Output folder: diagnostics.csv, contact_history.csv (written atomically).
    #[arg(long, default_value = "reports/dynamics")]
    pub out: PathBuf,
    /// Replace an existing output folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Plot of the run (.svg or .png): lateral displacement, angle of attack, Y/Q, T-gamma.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub track: TrackArgs,
}

/// A vehicle file, or a bundled vehicle by name (`fleets/vehicles/NAME.toml` under the
/// current folder, then under the crate's own folder).
pub fn vehicle_path(name: &str) -> Result<PathBuf, CliError> {
    let given = PathBuf::from(name);
    if given.exists() {
        return Ok(given);
    }
    let file = format!("fleets/vehicles/{name}.toml");
    for base in [
        PathBuf::from("."),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")),
    ] {
        let candidate = base.join(&file);
        if candidate.exists() {
            return Ok(candidate);
        }
    }
    Err(CliError::User(anyhow!(
        "--vehicle {name:?}: no such file, and no bundled vehicle of that name (manchester, sirio, \
            a32)"
    )))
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

/// The rails of `--rail`/`--gauge-mm`.
pub fn rails(track: &TrackArgs) -> Result<Rails, CliError> {
    check_positive("--gauge-mm", track.gauge_mm)?;
    let mut rails = Rails::standard();
    rails.gauge_m = track.gauge_mm * 1e-3;
    if let Some(path) = &track.rail {
        let options = ReadOptions {
            kind: Some(ProfileKind::Rail),
            ..Default::default()
        };
        let rail = read_profile(path, options)?.profile;
        rails.profiles = [rail.clone(), rail];
        rails.inclination = RailInclination::OneIn40;
    }
    Ok(rails)
}

fn settings(track: &TrackArgs, speed_kmh: f64) -> Result<DynamicsSettings, CliError> {
    check_positive("--speed-kmh", speed_kmh)?;
    check_positive("--mu", track.mu)?;
    let mut settings = DynamicsSettings::new(speed_kmh / 3.6, track.mu);
    settings.tangential = track.creep.model();
    Ok(settings)
}

pub fn curving(a: &CurvingArgs) -> Result<(), CliError> {
    let model = VehicleModel::load(&vehicle_path(&a.vehicle)?)?;
    let settings = settings(&a.track, a.speed_kmh)?;
    if !(a.radius_m.is_finite() && a.radius_m != 0.0) {
        return Err(CliError::User(anyhow!(
            "--radius-m must be a non-zero number, got {}",
            a.radius_m
        )));
    }
    if !(a.cant_mm.is_finite() && a.cant_mm >= 0.0) {
        return Err(CliError::User(anyhow!(
            "--cant-mm must be zero or positive, got {}",
            a.cant_mm
        )));
    }
    let contacts = vehicle_contacts(
        &model,
        &rails(&a.track)?,
        settings.material,
        &mut TableCache::new(),
    )?;
    let case = CurvingCase {
        radius_m: a.radius_m,
        cant_m: a.cant_mm * 1e-3,
        speed_mps: settings.speed_mps,
    };
    let solution = steady_curving(&model, &contacts, &case, &settings)?;
    if a.json {
        let text =
            serde_json::to_string_pretty(&solution).map_err(|e| CliError::Internal(e.into()))?;
        println!("{text}");
    } else {
        print!("{}", curving_table(&model, &solution));
    }
    Ok(())
}

fn curving_table(model: &VehicleModel, s: &CurvingSolution) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: cant deficiency {:.1} mm, carbody lateral acceleration {:.3} m/s² (outwards)",
        model.name, s.cant_deficiency_mm, s.carbody_lateral_acc_mps2
    );
    let _ = writeln!(
        out,
        "equilibrium: residual {:.1e} of the weight after {} Newton iterations, from {}",
        s.residual,
        s.iterations,
        s.stage.start()
    );
    let _ = writeln!(
        out,
        "{:<14} {:>9} {:>10} | {:>5} {:>9} {:>9} {:>6} {:>9} {:>7}",
        "wheelset", "y_mm", "attack_mr", "wheel", "Y_kN", "Q_kN", "Y/Q", "Tγ_N", "patches"
    );
    for (w, ws) in s.wheelsets.iter().enumerate() {
        let name = &model.bodies[model.wheelsets[w].body].name;
        for (k, wheel) in ws.wheels.iter().enumerate() {
            let (label, y, attack) = if k == 0 {
                (
                    name.as_str(),
                    format!("{:.3}", ws.lateral_mm),
                    format!("{:.3}", ws.attack_rad * 1e3),
                )
            } else {
                ("", String::new(), String::new())
            };
            let side = if wheel.side == Side::Left {
                "left"
            } else {
                "right"
            };
            let _ = writeln!(
                out,
                "{label:<14} {y:>9} {attack:>10} | {side:>5} {:>9.2} {:>9.2} {:>6.3} {:>9.1} {:>7}",
                wheel.y_n / 1e3,
                wheel.q_n / 1e3,
                wheel.y_n / wheel.q_n,
                wheel.tgamma_n,
                wheel.patches.len()
            );
        }
    }
    out
}

pub fn dynamics(a: &DynamicsArgs) -> Result<(), CliError> {
    let model = VehicleModel::load(&vehicle_path(&a.vehicle)?)?;
    let settings = settings(&a.track, a.speed_kmh)?;
    check_positive("--output-step-m", a.output_step_m)?;
    let section = Section::load(&a.section)?;
    let irregularities = match &a.irregularities {
        Some(name) => {
            let model = IrregularityModel::from_name(name)
                .map_err(|e| CliError::User(anyhow::Error::new(e).context("--irregularities")))?;
            let spec = IrregularitySpec::new(model);
            let mut generator = IrregularityGenerator::new(&spec, section.length_m())?;
            Some(generator.generate(&mut irregularity_rng(a.seed, 0, 0)))
        }
        None => None,
    };
    let track = TrackTable::new(&section, irregularities)?;
    let out = OutputDir::create(&a.out, a.overwrite)?;
    let contacts = vehicle_contacts(
        &model,
        &rails(&a.track)?,
        settings.material,
        &mut TableCache::new(),
    )?;
    let options = RunOptions {
        output_step_m: a.output_step_m,
        initial_wheelset_shift_m: a.initial_shift_mm * 1e-3,
        ..Default::default()
    };
    let started = std::time::Instant::now();
    let result = run(&model, &contacts, &track, &settings, &options)?;
    let comment = format!(
        "railwear dynamics: {} on {} at {:.1} km/h, mu {}; {:.1} m in {:.2} s",
        model.name,
        a.section.display(),
        a.speed_kmh,
        a.track.mu,
        result.to_m - result.from_m,
        started.elapsed().as_secs_f64()
    );
    out.write(
        "diagnostics.csv",
        diagnostics_csv(&result.diagnostics, &comment).as_bytes(),
    )?;
    out.write(
        "contact_history.csv",
        history_csv(&result.contacts, &comment).as_bytes(),
    )?;
    if let Some(path) = &a.plot {
        render(path, &run_figure(&model, &result))?;
        eprintln!("wrote {}", path.display());
    }
    let done = out.commit()?;
    eprintln!(
        "wrote {} ({:.1} m, {} steps, {} evaluations)",
        done.display(),
        result.to_m - result.from_m,
        result.stats.accepted_steps,
        result.stats.evaluations
    );
    Ok(())
}

/// Lateral displacement, angle of attack, Y/Q and T-gamma of every wheelset over distance.
pub fn run_figure(model: &VehicleModel, result: &DynamicsRun) -> LineFigure {
    let names: Vec<&str> = model
        .wheelsets
        .iter()
        .map(|w| model.bodies[w.body].name.as_str())
        .collect();
    let series = |f: &dyn Fn(&DiagnosticRow) -> f64, w: usize| -> Vec<(f64, f64)> {
        result
            .diagnostics
            .iter()
            .filter(|r| r.wheelset == w)
            .map(|r| (r.distance_m, f(r)))
            .collect()
    };
    let per_wheelset = |f: &dyn Fn(&DiagnosticRow) -> f64| -> Vec<Line> {
        (0..names.len())
            .map(|w| Line {
                label: names[w].to_string(),
                points: series(f, w),
            })
            .collect()
    };
    let per_wheel = |f: &dyn Fn(&DiagnosticRow, usize) -> f64| -> Vec<Line> {
        let mut lines = Vec::new();
        for (w, name) in names.iter().enumerate() {
            for (k, side) in ["left", "right"].iter().enumerate() {
                lines.push(Line {
                    label: format!("{name} {side}"),
                    points: series(&|r| f(r, k), w),
                });
            }
        }
        lines
    };
    let x = "vehicle station [m]".to_string();
    LineFigure {
        title: format!("{}: dynamics run", model.name),
        panels: vec![
            LinePanel {
                x_desc: x.clone(),
                y_desc: "lateral displacement [mm]".into(),
                lines: per_wheelset(&|r| r.lateral_m * 1e3),
            },
            LinePanel {
                x_desc: x.clone(),
                y_desc: "yaw to the track [mrad]".into(),
                lines: per_wheelset(&|r| r.yaw_rad * 1e3),
            },
            LinePanel {
                x_desc: x.clone(),
                y_desc: "Y/Q (Y towards the field side)".into(),
                lines: per_wheel(&|r, k| r.wheels[k].y_over_q),
            },
            LinePanel {
                x_desc: x,
                y_desc: "T-gamma [N]".into(),
                lines: per_wheel(&|r, k| r.wheels[k].tgamma_n),
            },
        ],
        width: 1100,
        panel_height: 300,
    }
}

/// Reads a profile file of `kind` (for the simulation cases).
pub fn read_kind(path: &Path, kind: ProfileKind) -> Result<crate::profile::Profile, CliError> {
    let options = ReadOptions {
        kind: Some(kind),
        ..Default::default()
    };
    Ok(read_profile(path, options)?.profile)
}
