//! The outputs of `railwear wear replay`: every step's profile points (`profiles.csv`), the
//! measures per step (`measures.csv`: Sh, Sd, qR, radius loss and worn area of a wheel;
//! vertical, side and 45° wear and worn area of a rail), their plot against distance or axle
//! passages, and a plot of the profiles over the steps.
//!
//! Units: mm, mm², km and axle passages, named in the columns.

use std::fmt::Write as _;

use super::output::{OutputDir, OutputError};
use super::plot::{render, Line, LineFigure, LinePanel, PlotError};
use super::profile_plot::{plot_profiles, LabelledProfile};
use super::snapshot_measures::{wheel_measure_rows, WHEEL_MEASURE_COLUMNS};
use crate::profile::measures::rail_wear;
use crate::profile::{ProfileKind, ProfilePoint, MM};
use crate::wear::Snapshot;

/// A replay that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum ReplayReportError {
    #[error("step {step}: {message}")]
    Measure { step: usize, message: String },
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Writes the replay's `snapshots` of a `kind` profile into `out`.
pub fn write_replay(
    out: &OutputDir,
    snapshots: &[Snapshot],
    kind: ProfileKind,
) -> Result<(), ReplayReportError> {
    let amount_col = if kind == ProfileKind::Wheel {
        "km"
    } else {
        "axle_passages"
    };
    let mut profiles = format!("step,{amount_col},point,s_mm,y_mm,z_mm\n");
    for snap in snapshots {
        let amount = if kind == ProfileKind::Wheel {
            snap.amount / 1e3
        } else {
            snap.amount
        };
        for (i, (p, s)) in snap.profile.points_with_arc_length().enumerate() {
            let _ = writeln!(
                profiles,
                "{},{amount},{i},{:.6},{:.6},{:.6}",
                snap.step,
                s / MM,
                p.y_m() / MM,
                p.z_m() / MM
            );
        }
    }
    out.write("profiles.csv", profiles.as_bytes())?;
    let (measures, figure) = measures_table(snapshots, kind)?;
    out.write("measures.csv", measures.as_bytes())?;
    render(&out.file("measures.svg"), &figure)?;
    let every = (snapshots.len() / 6).max(1);
    let chosen: Vec<&Snapshot> = snapshots
        .iter()
        .step_by(every)
        .chain(snapshots.last())
        .collect();
    let labelled: Vec<LabelledProfile> = chosen
        .iter()
        .map(|s| LabelledProfile {
            label: format!(
                "step {} ({:.4} {amount_col})",
                s.step,
                if kind == ProfileKind::Wheel {
                    s.amount / 1e3
                } else {
                    s.amount
                }
            ),
            profile: &s.profile,
        })
        .collect();
    plot_profiles(&out.file("profiles.svg"), &labelled, &[])?;
    Ok(())
}

fn measures_table(
    snapshots: &[Snapshot],
    kind: ProfileKind,
) -> Result<(String, LineFigure), ReplayReportError> {
    let reference = &snapshots[0].profile;
    let mut text = String::new();
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 4];
    let labels: [&str; 4];
    let x_desc;
    if kind == ProfileKind::Wheel {
        text.push_str(&format!("step,km,{}\n", WHEEL_MEASURE_COLUMNS.join(",")));
        labels = ["Sh [mm]", "Sd [mm]", "qR [mm]", "radius loss [mm]"];
        x_desc = "distance run [km]";
        let rows = wheel_measure_rows(snapshots).map_err(|e| ReplayReportError::Measure {
            step: e.step,
            message: e.message,
        })?;
        for (s, [sh, sd, qr, loss, area]) in snapshots.iter().zip(rows) {
            let km = s.amount / 1e3;
            let _ = writeln!(
                text,
                "{},{km},{sh:.6},{sd:.6},{qr:.6},{loss:.6},{area:.6}",
                s.step
            );
            for (k, v) in [sh, sd, qr, loss].into_iter().enumerate() {
                series[k].push((km, v));
            }
        }
    } else {
        text.push_str(
            "step,axle_passages,vertical_wear_mm,side_wear_mm,wear_45_mm,worn_area_mm2\n",
        );
        labels = [
            "vertical wear [mm]",
            "side wear [mm]",
            "45° wear [mm]",
            "worn area [mm²]",
        ];
        x_desc = "axle passages";
        for s in snapshots {
            let w = rail_wear(&s.profile, reference).map_err(|e| ReplayReportError::Measure {
                step: s.step,
                message: e.to_string(),
            })?;
            let _ = writeln!(
                text,
                "{},{},{:.6},{:.6},{:.6},{:.6}",
                s.step,
                s.amount,
                w.vertical_wear / MM,
                w.side_wear / MM,
                w.wear_45 / MM,
                w.worn_area / (MM * MM)
            );
            for (k, v) in [
                w.vertical_wear / MM,
                w.side_wear / MM,
                w.wear_45 / MM,
                w.worn_area / (MM * MM),
            ]
            .iter()
            .enumerate()
            {
                series[k].push((s.amount, *v));
            }
        }
    }
    let panels = series
        .into_iter()
        .zip(labels)
        .map(|(points, label)| LinePanel {
            x_desc: x_desc.into(),
            y_desc: label.into(),
            lines: vec![Line {
                label: String::new(),
                points,
            }],
        })
        .collect();
    Ok((
        text,
        LineFigure {
            title: "measures per step".into(),
            panels,
            width: 900,
            panel_height: 260,
        },
    ))
}
