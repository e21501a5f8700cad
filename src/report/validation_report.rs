//! The field validation's report: `validation.md` (predicted against measured per point,
//! the ratio and whether it lies in the site's band, with sources and notes), the table of
//! points (Parquet/CSV) and a plot per site of the predicted wear against tonnage with the
//! measured points and their acceptance bands.
//!
//! Units: MGT, mm, mm² as in each site's quantity.

use std::fmt::Write as _;

use super::plot::{Line, LineFigure, LinePanel};
use super::tables::{ColumnData, Table};
use crate::validate::SiteResult;

/// The markdown report. `scale` < 1 marks a shortened run, which is no validation.
pub fn validation_markdown(results: &[SiteResult], scale: f64, seconds: f64) -> String {
    let mut md = String::from("# Field validation\n\n");
    if scale != 1.0 {
        let _ = writeln!(
            md,
            "**Shortened run: every horizon × {scale}. The measured values are the field's at \
             the full horizon, so the ratios below are no validation.**\n"
        );
    }
    md.push_str(
        "Each site is a bundled `railwear simulate` case run in rail mode to the seed's own \
         horizon, with the case files' coefficients (one parameter set, the seeds'; nothing \
         fitted). Predicted values at the measured tonnage by linear interpolation between \
         the wear steps. Tonnage in mega gross tonnes (tare + payload).\n\n",
    );
    md.push_str(
        "| site | quantity | at | predicted | measured | predicted/measured | band | in band |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in results {
        let [lo, hi] = r.site.ratio_band;
        for p in &r.points {
            let at = match p.vehicles {
                Some(v) => format!("{v:.0} vehicles ({:.3} MGT)", p.mgt),
                None => format!("{:.3} MGT", p.mgt),
            };
            let inside = (lo..=hi).contains(&p.ratio());
            let _ = writeln!(
                md,
                "| {} | {} | {at} | {:.4} | {:.4} | {:.3} | {lo:.3}–{hi:.3} | {} |",
                r.site.name,
                r.site.quantity.label(),
                p.predicted,
                p.measured,
                p.ratio(),
                if inside { "yes" } else { "**no**" }
            );
        }
    }
    let inside = results.iter().filter(|r| r.within_band()).count();
    let _ = writeln!(
        md,
        "\n{inside} of {} sites within their band; {seconds:.0} s in all.\n",
        results.len()
    );
    md.push_str("## Sites\n\n");
    for r in results {
        let _ = writeln!(
            md,
            "- **{}**: case `{}`, {} rail, {} wear steps, {:.0} s; measured: {}.{}",
            r.site.name,
            r.site.case.display(),
            r.site.rail.name(),
            r.steps,
            r.seconds,
            r.site.source,
            r.site
                .note
                .as_ref()
                .map(|n| format!(" {n}"))
                .unwrap_or_default()
        );
    }
    md
}

/// One row per measured point.
pub fn validation_table(results: &[SiteResult]) -> Table {
    let mut site = Vec::new();
    let mut quantity = Vec::new();
    let (mut mgt, mut vehicles, mut predicted, mut measured, mut ratio) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut inside = Vec::new();
    for r in results {
        let [lo, hi] = r.site.ratio_band;
        for p in &r.points {
            site.push(r.site.name.clone());
            quantity.push(r.site.quantity.name().to_string());
            mgt.push(p.mgt);
            vehicles.push(p.vehicles.unwrap_or(f64::NAN));
            predicted.push(p.predicted);
            measured.push(p.measured);
            ratio.push(p.ratio());
            inside.push(u64::from((lo..=hi).contains(&p.ratio())));
        }
    }
    Table::new("validation")
        .with("site", ColumnData::Str(site))
        .with("quantity", ColumnData::Str(quantity))
        .with("mgt", ColumnData::F64(mgt))
        .with("vehicles", ColumnData::F64(vehicles))
        .with("predicted", ColumnData::F64(predicted))
        .with("measured", ColumnData::F64(measured))
        .with("ratio", ColumnData::F64(ratio))
        .with("in_band", ColumnData::U64(inside))
}

/// A panel per site: the predicted curve against tonnage, and at each measured point a
/// vertical bar over its acceptance band (measured × [low, high]).
pub fn validation_figure(results: &[SiteResult]) -> LineFigure {
    LineFigure {
        title: "Field validation: predicted rail wear against tonnage".into(),
        panels: results
            .iter()
            .map(|r| {
                let [lo, hi] = r.site.ratio_band;
                let mut lines = vec![Line {
                    label: "railwear".into(),
                    points: r.curve.clone(),
                }];
                lines.extend(r.points.iter().map(|p| Line {
                    label: "measured × band".into(),
                    points: vec![(p.mgt, p.measured * lo), (p.mgt, p.measured * hi)],
                }));
                LinePanel {
                    x_desc: format!("{}: tonnage [MGT]", r.site.name),
                    y_desc: r.site.quantity.label().into(),
                    lines,
                }
            })
            .collect(),
        width: 900,
        panel_height: 240,
    }
}
