//! The outputs of `railwear simulate`: profile snapshots and measures per step (Parquet and
//! CSV), plots of the profiles over the steps, of Sd, Sh and qR against km (wheel) and of
//! the rail wear against MGT, and the run's summary text.
//!
//! Units: tables and plots in mm, mm², km and MGT (named in the columns); the simulation's
//! values are SI.

use std::fmt::Write as _;

use super::output::OutputDir;
use super::plot::{render, Line, LineFigure, LinePanel, PlotError};
use super::profile_plot::{plot_profiles, LabelledProfile};
use super::snapshot_measures::{wheel_measure_rows, WHEEL_MEASURE_COLUMNS};
use super::tables::{write_tables, ColumnData, Table, TableError};
use crate::contact::Side;
use crate::profile::{ProfilePoint, MM};
use crate::simulate::{
    growing_seizure_run, rail_wear_series, PreparedCase, PressureDiagnostics, ProviderCall,
    SimulationResult, HIGH_PRESSURE_FACTOR,
};
use crate::wear::Snapshot;

/// A simulation result that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum SimulateReportError {
    #[error("wheel step {step}: {message}")]
    Measure { step: usize, message: String },
    #[error("{0}")]
    RailWear(String),
    #[error(transparent)]
    Table(#[from] TableError),
    #[error(transparent)]
    Plot(#[from] PlotError),
}

pub fn summary(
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
    let lubrication = |side: Side| {
        let l = case.lubrication[side.index()];
        format!("{side} rail {l:?} (k ÷ {})", l.reduction())
    };
    let _ = writeln!(
        s,
        "rail lubrication in the wear law (the Archard map's factor): {}, {}",
        lubrication(Side::Left),
        lubrication(Side::Right)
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
    pressure_lines(&mut s, log);
    s
}

/// Issue 15: the seizure share of the worn volume and the count of high-pressure patches,
/// evaluation by evaluation, and a flag when the share grows step after step.
fn pressure_lines(s: &mut String, log: &[ProviderCall]) {
    let shares = per_evaluation(log, |p| {
        let share = p.seizure_share();
        if share.is_finite() {
            format!("{:.1}", 100.0 * share)
        } else {
            "–".into()
        }
    });
    let _ = writeln!(
        s,
        "seizure share of the worn volume per evaluation (%, Archard map p ≥ 0.8 H): {shares}"
    );
    let high = per_evaluation(log, |p| {
        format!("{}/{}", p.high_pressure_patches, p.patches)
    });
    let _ = writeln!(
        s,
        "patches with p0 > {HIGH_PRESSURE_FACTOR} × 0.8 H per evaluation: {high}"
    );
    let narrow = per_evaluation(log, |p| {
        if p.tracked_volume > 0.0 {
            format!(
                "{} ({:.2} %)",
                p.narrow_patches,
                100.0 * p.narrow_volume / p.tracked_volume
            )
        } else {
            p.narrow_patches.to_string()
        }
    });
    let _ = writeln!(
        s,
        "tracked-rail patches narrower (2b) than two node spacings per evaluation (their share \
         of the worn volume): {narrow}"
    );
    if let Some(run) = growing_run(log) {
        let _ = writeln!(
            s,
            "WARNING: the seizure share grew in each of the last {run} evaluations — a sign of \
             numerical feedback through the profile (narrow features, small patches, seizure \
             wear); check the step and the smoothing"
        );
    }
}

/// One figure per evaluation, space-separated.
fn per_evaluation(log: &[ProviderCall], figure: impl Fn(&PressureDiagnostics) -> String) -> String {
    log.iter()
        .map(|c| figure(&c.pressure))
        .collect::<Vec<_>>()
        .join(" ")
}

/// [`growing_seizure_run`] over the evaluations' seizure shares.
fn growing_run(log: &[ProviderCall]) -> Option<usize> {
    let shares: Vec<f64> = log.iter().map(|c| c.pressure.seizure_share()).collect();
    growing_seizure_run(&shares)
}

/// Every snapshot's points as a table: step, amount, point index, arc length, y, z (mm).
fn profiles_table(name: &str, snapshots: &[Snapshot], amount_column: &str, scale: f64) -> Table {
    let (mut step, mut amount, mut point, mut s_mm, mut y_mm, mut z_mm) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for snap in snapshots {
        for (i, (p, s)) in snap.profile.points_with_arc_length().enumerate() {
            step.push(snap.step as u64);
            amount.push(snap.amount * scale);
            point.push(i as u64);
            s_mm.push(s / MM);
            y_mm.push(p.y_m() / MM);
            z_mm.push(p.z_m() / MM);
        }
    }
    Table::new(format!("profiles_{name}"))
        .with("step", ColumnData::U64(step))
        .with(amount_column, ColumnData::F64(amount))
        .with("point", ColumnData::U64(point))
        .with("s_mm", ColumnData::F64(s_mm))
        .with("y_mm", ColumnData::F64(y_mm))
        .with("z_mm", ColumnData::F64(z_mm))
}

fn profile_plot(
    out: &OutputDir,
    name: &str,
    snapshots: &[Snapshot],
    unit: &str,
    scale: f64,
) -> Result<(), SimulateReportError> {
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

pub fn write_wheel(
    out: &OutputDir,
    name: &str,
    snapshots: &[Snapshot],
) -> Result<(), SimulateReportError> {
    let columns = WHEEL_MEASURE_COLUMNS;
    let rows = wheel_measure_rows(snapshots).map_err(|e| SimulateReportError::Measure {
        step: e.step,
        message: e.message,
    })?;
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let (mut steps, mut km) = (Vec::new(), Vec::new());
    for (s, row) in snapshots.iter().zip(rows) {
        steps.push(s.step as u64);
        km.push(s.amount * 1e-3);
        for (column, v) in values.iter_mut().zip(row) {
            column.push(v);
        }
    }
    let mut measures = Table::new(format!("measures_{name}"))
        .with("step", ColumnData::U64(steps))
        .with("km", ColumnData::F64(km.clone()));
    for (column, v) in columns.iter().zip(&values) {
        measures = measures.with(*column, ColumnData::F64(v.clone()));
    }
    write_tables(
        out,
        &[profiles_table(name, snapshots, "km", 1e-3), measures],
        &[],
    )?;
    let series = |k: usize| {
        km.iter()
            .copied()
            .zip(values[k].iter().copied())
            .collect::<Vec<_>>()
    };
    let panels = [
        (1, "Sd flange thickness [mm]"),
        (0, "Sh flange height [mm]"),
        (2, "qR [mm]"),
        (3, "radius loss [mm]"),
    ];
    let figure = LineFigure {
        title: format!("{name}: EN 15313 measures against distance run"),
        panels: panels
            .iter()
            .map(|&(k, label)| LinePanel {
                x_desc: "distance run [km]".into(),
                y_desc: label.into(),
                lines: vec![Line {
                    label: String::new(),
                    points: series(k),
                }],
            })
            .collect(),
        width: 900,
        panel_height: 260,
    };
    render(&out.file(&format!("measures_{name}.svg")), &figure)?;
    profile_plot(out, name, snapshots, "km", 1e-3)
}

pub fn write_rail(
    out: &OutputDir,
    name: &str,
    snapshots: &[Snapshot],
    case: &PreparedCase,
) -> Result<(), SimulateReportError> {
    let mgt_per_passage = case.mgt_per_passage();
    let wear = rail_wear_series(snapshots).map_err(SimulateReportError::RailWear)?;
    let columns = [
        "side_wear_mm",
        "vertical_wear_mm",
        "wear_45_mm",
        "worn_area_mm2",
    ];
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let (mut steps, mut passages, mut mgt) = (Vec::new(), Vec::new(), Vec::new());
    for (s, w) in snapshots.iter().zip(&wear) {
        steps.push(s.step as u64);
        passages.push(s.amount);
        mgt.push(s.amount * mgt_per_passage);
        let row = [
            w.side_wear / MM,
            w.vertical_wear / MM,
            w.wear_45 / MM,
            w.worn_area / (MM * MM),
        ];
        for (column, v) in values.iter_mut().zip(row) {
            column.push(v);
        }
    }
    let mut measures = Table::new(format!("measures_{name}"))
        .with("step", ColumnData::U64(steps))
        .with("axle_passages", ColumnData::F64(passages))
        .with("mgt", ColumnData::F64(mgt.clone()));
    for (column, v) in columns.iter().zip(&values) {
        measures = measures.with(*column, ColumnData::F64(v.clone()));
    }
    write_tables(
        out,
        &[
            profiles_table(name, snapshots, "mgt", mgt_per_passage),
            measures,
        ],
        &[],
    )?;
    let labels = [
        "side wear [mm]",
        "vertical wear [mm]",
        "45° wear [mm]",
        "worn area [mm²]",
    ];
    let figure = LineFigure {
        title: format!("{name} ({} rail): wear against tonnage", case.tracked),
        panels: labels
            .iter()
            .enumerate()
            .map(|(k, label)| LinePanel {
                x_desc: "tonnage [MGT]".into(),
                y_desc: (*label).into(),
                lines: vec![Line {
                    label: String::new(),
                    points: mgt.iter().copied().zip(values[k].iter().copied()).collect(),
                }],
            })
            .collect(),
        width: 900,
        panel_height: 260,
    };
    render(&out.file(&format!("measures_{name}.svg")), &figure)?;
    profile_plot(out, name, snapshots, "MGT", mgt_per_passage)
}
