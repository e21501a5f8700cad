//! The field validation's report: `validation.md` (predicted against measured per point,
//! the ratio and whether it lies in the site's band, with sources and notes), the table of
//! points (Parquet/CSV) and a plot per site of the predicted wear against tonnage with the
//! measured points and their acceptance bands.
//!
//! Units: MGT, mm, mm² as in each site's quantity.

use std::fmt::Write as _;

use super::plot::{Line, LineFigure, LinePanel};
use super::tables::{ColumnData, Table};
use crate::validate::{SiteResult, ValidationResults, WheelSiteResult};

/// The markdown report. `scale` < 1 marks a shortened run, which is no validation.
pub fn validation_markdown(all: &ValidationResults, scale: f64, seconds: f64) -> String {
    let results = &all.sites;
    let mut md = String::from("# Field validation\n\n");
    if scale != 1.0 {
        let _ = writeln!(
            md,
            "**Shortened run: every horizon × {scale}. The measured values are the field's at \
             the full horizon, so the ratios below are no validation.**\n"
        );
    }
    rail_sites_markdown(&mut md, results);
    wheel_sites_markdown(&mut md, &all.wheel_sites);
    let inside = results.iter().filter(|r| r.within_band()).count()
        + all.wheel_sites.iter().filter(|r| r.within_band()).count();
    let _ = writeln!(
        md,
        "\n{inside} of {} sites within their band; {seconds:.0} s in all.\n",
        results.len() + all.wheel_sites.len()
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
            note_suffix(&r.site.note)
        );
    }
    for r in &all.wheel_sites {
        let _ = writeln!(
            md,
            "- **{}**: scenario `{}`, the planner's reference wheel (vehicle mean, most \
             probable friction state, median wear factor, no turning), {} wear steps, \
             {:.0} s; measured: {}.{}",
            r.site.name,
            r.site.scenario.display(),
            r.curve.len().saturating_sub(1),
            r.seconds,
            r.site.source,
            note_suffix(&r.site.note)
        );
    }
    md
}

/// The rail sites' table: predicted against measured wear at each point.
fn rail_sites_markdown(md: &mut String, results: &[SiteResult]) {
    if results.is_empty() {
        return;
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
}

/// A site's note after its source (with a leading space), or nothing.
fn note_suffix(note: &Option<String>) -> String {
    note.as_ref().map(|n| format!(" {n}")).unwrap_or_default()
}

/// The wheel sites' table: the distance to the limit, predicted against measured.
fn wheel_sites_markdown(md: &mut String, wheel_sites: &[WheelSiteResult]) {
    if wheel_sites.is_empty() {
        return;
    }
    md.push_str(
        "\nWheel sites: the distance a fleet's wheels run from new until a maintenance \
         measure reaches its limit, on the planner's reference wheel trajectory of the \
         site's scenario.\n\n\
         | site | measure | limit | predicted | measured | predicted/measured | band | in band |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in wheel_sites {
        let [lo, hi] = r.site.ratio_band;
        let predicted = match r.reached_km {
            Some(km) => format!("{km:.0} km"),
            None => format!(
                "not reached by {:.0} km ({:.2} mm there)",
                r.curve.last().map_or(0.0, |c| c.0),
                r.curve.last().map_or(f64::NAN, |c| c.1)
            ),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} mm | {predicted} | {:.0} km | {:.3} | {lo:.3}–{hi:.3} | {} |",
            r.site.name,
            r.site.measure.label(),
            r.site.limit_mm,
            r.site.measured_km,
            r.ratio(),
            if r.within_band() { "yes" } else { "**no**" }
        );
    }
}

/// One row per wheel site.
pub fn wheel_validation_table(wheel_sites: &[WheelSiteResult]) -> Table {
    let [mut site, mut measure] = [Vec::new(), Vec::new()];
    let (mut limit, mut predicted, mut measured, mut ratio) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut inside = Vec::new();
    for r in wheel_sites {
        site.push(r.site.name.clone());
        measure.push(r.site.measure.label().to_string());
        limit.push(r.site.limit_mm);
        predicted.push(r.reached_km.unwrap_or(f64::NAN));
        measured.push(r.site.measured_km);
        ratio.push(r.ratio());
        inside.push(u64::from(r.within_band()));
    }
    Table::new("validation_wheels")
        .with("site", ColumnData::Str(site))
        .with("measure", ColumnData::Str(measure))
        .with("limit_mm", ColumnData::F64(limit))
        .with("predicted_km", ColumnData::F64(predicted))
        .with("measured_km", ColumnData::F64(measured))
        .with("ratio", ColumnData::F64(ratio))
        .with("in_band", ColumnData::U64(inside))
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
pub fn validation_figure(all: &ValidationResults) -> LineFigure {
    let mut panels: Vec<LinePanel> = all.sites.iter().map(site_panel).collect();
    panels.extend(all.wheel_sites.iter().map(wheel_site_panel));
    LineFigure {
        title: "Field validation: predicted wear against tonnage and distance".into(),
        panels,
        width: 900,
        panel_height: 240,
    }
}

/// A wheel site's panel: the measure against distance, the limit, and the measured
/// distance's acceptance band drawn along the limit.
fn wheel_site_panel(r: &WheelSiteResult) -> LinePanel {
    let [lo, hi] = r.site.ratio_band;
    let (km, limit) = (r.site.measured_km, r.site.limit_mm);
    let end = r.curve.last().map_or(km, |c| c.0).max(hi * km);
    LinePanel {
        x_desc: format!("{}: distance [km]", r.site.name),
        y_desc: r.site.measure.label().into(),
        lines: vec![
            Line {
                label: "railwear".into(),
                points: r.curve.clone(),
            },
            Line {
                label: "limit".into(),
                points: vec![(0.0, limit), (end, limit)],
            },
            Line {
                label: "measured × band".into(),
                points: vec![(km * lo, limit), (km * hi, limit)],
            },
        ],
    }
}

/// A rail site's panel.
fn site_panel(r: &SiteResult) -> LinePanel {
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
}
