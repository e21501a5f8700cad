//! `railwear simulate CASE.toml`: the deterministic single-section wear simulation, written
//! to an output folder: profile snapshots and measures per step (CSV), plots of the profiles
//! over the steps, of Sd, Sh and qR against km (wheel) and of the rail wear against MGT, and a
//! summary of the run.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::CliError;
use crate::profile::measures::{radius_loss, rail_wear, wheel_measures};
use crate::profile::wear_ops::worn_area;
use crate::profile::MM;
use crate::report::output::OutputDir;
use crate::report::plot::{render, Line, LineFigure, LinePanel};
use crate::report::profile_plot::{plot_profiles, LabelledProfile};
use crate::simulate::{prepare, PreparedCase, ProviderCall, SimulationResult};
use crate::wear::Snapshot;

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
    let (result, log) = case.simulate()?;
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

fn summary(
    case: &PreparedCase,
    result: &SimulationResult,
    log: &[ProviderCall],
    seconds: f64,
) -> String {
    let mut s = String::new();
    let spec = &case.spec;
    let _ = writeln!(s, "case: {} ({})", spec.name, case.file.display());
    let _ = writeln!(
        s,
        "vehicle: {} ({} wheelsets, mean axle load {:.2} t)",
        case.vehicle.name,
        case.vehicle.wheelsets.len(),
        case.axle_load_t
    );
    let _ = writeln!(
        s,
        "section: {} ({:.1} m), speed {:.1} km/h, tracked rail {}",
        case.section.name().unwrap_or("-"),
        case.section.length_m(),
        spec.speed_kmh,
        case.tracked
    );
    let _ = writeln!(
        s,
        "wear law: {}, friction states: {}",
        spec.wear.law.name(),
        case.friction.len()
    );
    let steps = match result {
        SimulationResult::Wheel(w) => format!("wheel steps: {}", w.len() - 1),
        SimulationResult::Rail(r) => format!("rail steps: {}", r.len() - 1),
        SimulationResult::Combined(c) => format!(
            "rail steps: {}, wheel steps per rail step: {:?}",
            c.rail.len() - 1,
            c.wheel_per_rail_step
                .iter()
                .map(|w| w.len() - 1)
                .collect::<Vec<_>>()
        ),
    };
    let _ = writeln!(s, "{steps}");
    let _ = writeln!(
        s,
        "wear-load evaluations: {}, {:.1} s in total ({:.2} s each on average)",
        log.len(),
        seconds,
        seconds / log.len().max(1) as f64
    );
    s
}

fn profiles_csv(snapshots: &[Snapshot], amount_column: &str, scale: f64) -> String {
    let mut text = format!("step,{amount_column},point,s_mm,y_mm,z_mm\n");
    for snap in snapshots {
        for (i, (p, s)) in snap
            .profile
            .points()
            .iter()
            .zip(snap.profile.arc_length())
            .enumerate()
        {
            let _ = writeln!(
                text,
                "{},{},{i},{:.6},{:.6},{:.6}",
                snap.step,
                snap.amount * scale,
                s / MM,
                p.x / MM,
                p.y / MM
            );
        }
    }
    text
}

fn profile_plot(
    out: &OutputDir,
    name: &str,
    snapshots: &[Snapshot],
    unit: &str,
    scale: f64,
) -> Result<(), CliError> {
    let every = (snapshots.len() / 6).max(1);
    let mut chosen: Vec<&Snapshot> = snapshots.iter().step_by(every).collect();
    if let Some(last) = snapshots.last() {
        if chosen.last().is_none_or(|c| c.step != last.step) {
            chosen.push(last);
        }
    }
    let labelled: Vec<LabelledProfile> = chosen
        .iter()
        .map(|s| LabelledProfile {
            label: format!("step {} ({:.3} {unit})", s.step, s.amount * scale),
            profile: &s.profile,
        })
        .collect();
    plot_profiles(&out.file(&format!("profiles_{name}.svg")), &labelled, &[])?;
    Ok(())
}

fn write_wheel(out: &OutputDir, name: &str, snapshots: &[Snapshot]) -> Result<(), CliError> {
    out.write(
        &format!("profiles_{name}.csv"),
        profiles_csv(snapshots, "km", 1e-3).as_bytes(),
    )?;
    let reference = &snapshots[0].profile;
    let mut text = String::from(
        "step,km,flange_height_mm,flange_thickness_mm,qr_mm,radius_loss_mm,worn_area_mm2\n",
    );
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 4];
    for s in snapshots {
        let m = wheel_measures(&s.profile)
            .map_err(|e| CliError::User(anyhow!("wheel step {}: {e}", s.step)))?;
        let loss = radius_loss(&s.profile, reference)
            .map_err(|e| CliError::User(anyhow!("wheel step {}: {e}", s.step)))?;
        let km = s.amount * 1e-3;
        let _ = writeln!(
            text,
            "{},{km},{:.6},{:.6},{:.6},{:.6},{:.6}",
            s.step,
            m.flange_height / MM,
            m.flange_thickness / MM,
            m.qr / MM,
            loss / MM,
            worn_area(reference, &s.profile) / (MM * MM)
        );
        for (k, v) in [m.flange_thickness, m.flange_height, m.qr, loss]
            .iter()
            .enumerate()
        {
            series[k].push((km, v / MM));
        }
    }
    out.write(&format!("measures_{name}.csv"), text.as_bytes())?;
    let labels = [
        "Sd flange thickness [mm]",
        "Sh flange height [mm]",
        "qR [mm]",
        "radius loss [mm]",
    ];
    let figure = LineFigure {
        title: format!("{name}: EN 15313 measures against distance run"),
        panels: series
            .into_iter()
            .zip(labels)
            .map(|(points, label)| LinePanel {
                x_desc: "distance run [km]".into(),
                y_desc: label.into(),
                lines: vec![Line {
                    label: String::new(),
                    points,
                }],
            })
            .collect(),
        width: 900,
        panel_height: 260,
    };
    render(&out.file(&format!("measures_{name}.svg")), &figure)?;
    profile_plot(out, name, snapshots, "km", 1e-3)
}

fn write_rail(
    out: &OutputDir,
    name: &str,
    snapshots: &[Snapshot],
    case: &PreparedCase,
) -> Result<(), CliError> {
    let mgt_per_passage = case.axle_load_t * 1e-6;
    out.write(
        &format!("profiles_{name}.csv"),
        profiles_csv(snapshots, "mgt", mgt_per_passage).as_bytes(),
    )?;
    let reference = &snapshots[0].profile;
    let mut text = String::from(
        "step,axle_passages,mgt,vertical_wear_mm,side_wear_mm,wear_45_mm,worn_area_mm2\n",
    );
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 4];
    for s in snapshots {
        let w = rail_wear(&s.profile, reference)
            .map_err(|e| CliError::User(anyhow!("rail step {}: {e}", s.step)))?;
        let mgt = s.amount * mgt_per_passage;
        let _ = writeln!(
            text,
            "{},{},{mgt:.6},{:.6},{:.6},{:.6},{:.6}",
            s.step,
            s.amount,
            w.vertical_wear / MM,
            w.side_wear / MM,
            w.wear_45 / MM,
            w.worn_area / (MM * MM)
        );
        for (k, v) in [
            w.side_wear / MM,
            w.vertical_wear / MM,
            w.wear_45 / MM,
            w.worn_area / (MM * MM),
        ]
        .iter()
        .enumerate()
        {
            series[k].push((mgt, *v));
        }
    }
    out.write(&format!("measures_{name}.csv"), text.as_bytes())?;
    let labels = [
        "side wear [mm]",
        "vertical wear [mm]",
        "45° wear [mm]",
        "worn area [mm²]",
    ];
    let figure = LineFigure {
        title: format!("{name} ({} rail): wear against tonnage", case.tracked),
        panels: series
            .into_iter()
            .zip(labels)
            .map(|(points, label)| LinePanel {
                x_desc: "tonnage [MGT]".into(),
                y_desc: label.into(),
                lines: vec![Line {
                    label: String::new(),
                    points,
                }],
            })
            .collect(),
        width: 900,
        panel_height: 260,
    };
    render(&out.file(&format!("measures_{name}.svg")), &figure)?;
    profile_plot(out, name, snapshots, "MGT", mgt_per_passage)
}
