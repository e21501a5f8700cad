//! Plots of a Monte Carlo forecast for a maintenance engineer (SVG through
//! [`super::plot::render`], the embedded font, the Okabe–Ito palette):
//!
//! * `wheel_bands_<vehicle type>.svg` — per vehicle type, one pair of panels per axle at the
//!   last snapshot: above, the nominal profile (grey) with the mean worn profile and the
//!   worn profiles at mean ± 2σ of the depth (dashed), y vs z in mm, sides a and b in two
//!   colours; below, the depth itself against y (mean line, p05–p95 band), since ~1 mm of
//!   wear hardly shows on a 70 mm profile. One figure per type with a panel pair per axle
//!   keeps every wheel position visible without mixing vehicle types, whose profiles and
//!   duties differ.
//! * `sd_fan_<vehicle type>.svg` — flange thickness Sd against time per class (axle × side):
//!   p05–p95 band, median, mean (dashed) and the EN 15313 Sd minimum
//!   ([`crate::fleet::reprofiling::en15313_limits`]) for the smallest initial diameter among
//!   the class's vehicles (the strictest limit of the class).
//! * `rail_side_wear.svg` — side wear at the horizon per rail of the curved sections (those
//!   with a radius; all rails when there is none), tightest curve first: mean (dot) and
//!   p05–p95 whisker. The layout does not say which rail is the high one, so both rails of
//!   a curve are drawn; the high rail is the one that wears.
//! * `workshop_load.svg` — wheelsets turned per month: mean with the p05–p95 band.
//!
//! A plot whose data are all undefined (e.g. every sample failed) is not written; the
//! caller lists only the files returned. Units: mm and days on the axes; inputs SI.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{padded_range, render, series_colour, Figure, PlotError, FONT_FAMILY};
use crate::fleet::reprofiling::en15313_limits;
use crate::planner::aggregate::Forecast;
use crate::planner::record::{PlanLayout, WheelClassInfo};
use crate::profile::MM;
use crate::stats::manifold::PositionSummary;

/// A line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend entry; empty = not in the legend.
    pub label: String,
    pub colour: RGBColor,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
    /// Draw a dot at every point instead of a line.
    pub dots: bool,
}

/// A shaded band between two curves sharing their x values.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub label: String,
    pub colour: RGBColor,
    pub lower: Vec<(f64, f64)>,
    pub upper: Vec<(f64, f64)>,
}

/// One chart: bands under curves.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPanel {
    pub caption: String,
    pub x_desc: String,
    pub y_desc: String,
    pub bands: Vec<Band>,
    pub curves: Vec<Curve>,
    /// Names of the integer y positions 0, 1, … (a categorical axis), if any.
    pub y_names: Vec<String>,
    pub legend: LegendAt,
}

/// Where a panel's legend goes (the corner the data leave free).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendAt {
    UpperLeft,
    UpperRight,
    MiddleLeft,
    LowerRight,
}

impl LegendAt {
    fn position(self) -> SeriesLabelPosition {
        match self {
            LegendAt::UpperLeft => SeriesLabelPosition::UpperLeft,
            LegendAt::UpperRight => SeriesLabelPosition::UpperRight,
            LegendAt::MiddleLeft => SeriesLabelPosition::MiddleLeft,
            LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }
}

impl BandPanel {
    fn new(caption: String, x_desc: &str, y_desc: &str) -> Self {
        BandPanel {
            caption,
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            bands: Vec::new(),
            curves: Vec::new(),
            y_names: Vec::new(),
            legend: LegendAt::UpperLeft,
        }
    }

    fn points(&self) -> impl Iterator<Item = &(f64, f64)> {
        let bands = self
            .bands
            .iter()
            .flat_map(|b| b.lower.iter().chain(&b.upper));
        bands.chain(self.curves.iter().flat_map(|c| c.points.iter()))
    }

    /// Whether anything finite is drawn.
    fn has_data(&self) -> bool {
        self.points().any(|p| p.0.is_finite() && p.1.is_finite())
    }
}

/// Panels on a grid of `columns` under a title.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelFigure {
    pub title: String,
    pub panels: Vec<BandPanel>,
    pub columns: usize,
    pub width: u32,
    pub panel_height: u32,
}

impl PanelFigure {
    fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.columns.max(1)).max(1)
    }
}

impl Figure for PanelFigure {
    fn size(&self) -> (u32, u32) {
        (self.width, self.panel_height * self.rows() as u32 + 50)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(&self.title, (FONT_FAMILY, 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((self.rows(), self.columns.max(1)));
        for (panel, area) in self.panels.iter().zip(areas) {
            draw_panel(&area, panel).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

fn finite(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// The polygon of a band: the lower curve forward and the upper one back, finite pairs only.
fn band_polygon(band: &Band) -> Vec<(f64, f64)> {
    let pairs: Vec<((f64, f64), (f64, f64))> = band
        .lower
        .iter()
        .zip(&band.upper)
        .filter(|(l, u)| l.0.is_finite() && l.1.is_finite() && u.0.is_finite() && u.1.is_finite())
        .map(|(l, u)| (*l, *u))
        .collect();
    let mut poly: Vec<(f64, f64)> = pairs.iter().map(|p| p.0).collect();
    poly.extend(pairs.iter().rev().map(|p| p.1));
    poly
}

/// A range at least ±1 wide around a degenerate one (a single month, a constant value).
fn widened((lo, hi): (f64, f64)) -> (f64, f64) {
    if hi - lo < 1e-6 {
        (lo - 1.0, hi + 1.0)
    } else {
        (lo, hi)
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &BandPanel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let x = widened(padded_range(panel.points().map(|p| p.0), 0.03));
    let y = if panel.y_names.is_empty() {
        widened(padded_range(panel.points().map(|p| p.1), 0.08))
    } else {
        (-0.6, panel.y_names.len() as f64 - 0.4)
    };
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .caption(&panel.caption, (FONT_FAMILY, 16))
        .x_label_area_size(40)
        .y_label_area_size(if panel.y_names.is_empty() { 70 } else { 230 })
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let names = &panel.y_names;
    let name_of = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 {
            names.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(panel.x_desc.as_str())
        .y_desc(panel.y_desc.as_str())
        .label_style((FONT_FAMILY, 13));
    if !names.is_empty() {
        // Enough ticks that every integer position gets one; the others print nothing.
        mesh.y_labels(names.len() * 4 + 1)
            .y_label_formatter(&name_of)
            .disable_y_mesh();
    }
    mesh.draw()?;
    for band in &panel.bands {
        let colour = band.colour;
        let poly = band_polygon(band);
        let drawn = chart.draw_series(std::iter::once(Polygon::new(
            poly,
            colour.mix(0.22).filled(),
        )))?;
        if !band.label.is_empty() {
            drawn.label(band.label.clone()).legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 20, y + 5)], colour.mix(0.22).filled())
            });
        }
    }
    for curve in &panel.curves {
        draw_curve(&mut chart, curve)?;
    }
    let labelled = panel.bands.iter().any(|b| !b.label.is_empty())
        || panel.curves.iter().any(|c| !c.label.is_empty());
    if labelled {
        chart
            .configure_series_labels()
            .position(panel.legend.position())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT_FAMILY, 12))
            .draw()?;
    }
    Ok(())
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_curve<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    curve: &Curve,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let colour = curve.colour;
    let points = finite(&curve.points);
    let drawn = if curve.dots {
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?
    } else if curve.dashed {
        chart.draw_series(DashedLineSeries::new(points, 6, 4, colour.stroke_width(2)))?
    } else {
        chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?
    };
    if !curve.label.is_empty() {
        let label = curve.label.clone();
        if curve.dots {
            drawn
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
        } else {
            let end = if curve.dashed { 10 } else { 20 };
            drawn.label(label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + end, y)], colour.stroke_width(2))
            });
        }
    }
    Ok(())
}

fn curve(label: &str, colour: RGBColor, points: Vec<(f64, f64)>, dashed: bool) -> Curve {
    Curve {
        label: label.into(),
        colour,
        points,
        dashed,
        dots: false,
    }
}

/// Grey of nominal profiles and limits.
const GREY: RGBColor = RGBColor(120, 120, 120);
const LIMIT_RED: RGBColor = RGBColor(200, 30, 30);

/// Vehicle types in the order of their first class in the layout.
fn vehicle_types(layout: &PlanLayout) -> Vec<String> {
    let mut types: Vec<String> = Vec::new();
    for c in &layout.wheel_classes {
        if !types.contains(&c.vehicle_type) {
            types.push(c.vehicle_type.clone());
        }
    }
    types
}

/// A file-name-safe form of a label.
pub fn file_stem(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The worn points of a class's grid at depths `depth(summary)`, mm.
fn worn_curve(
    class: &WheelClassInfo,
    summaries: &[PositionSummary],
    depth: impl Fn(&PositionSummary) -> f64,
) -> Vec<(f64, f64)> {
    summaries
        .iter()
        .enumerate()
        .take(class.grid.len())
        .map(|(i, p)| {
            let (y, z) = class.grid.worn_point(i, depth(p));
            (y / MM, z / MM)
        })
        .collect()
}

/// Depth (mm) against the nominal y (mm) of a class.
fn depth_curve(
    class: &WheelClassInfo,
    summaries: &[PositionSummary],
    depth: impl Fn(&PositionSummary) -> f64,
) -> Vec<(f64, f64)> {
    summaries
        .iter()
        .zip(&class.grid.y_m)
        .map(|(p, y)| (y / MM, depth(p) / MM))
        .collect()
}

/// The nominal profile of a class, mm.
fn nominal_curve(class: &WheelClassInfo) -> Curve {
    let g = &class.grid;
    let points = (0..g.len())
        .map(|i| (g.y_m[i] / MM, g.z_m[i] / MM))
        .collect();
    curve("nominal", GREY, points, false)
}

/// Adds a class's mean worn profile and its mean ± 2σ worn profiles to `panel`.
fn add_worn_profiles(
    panel: &mut BandPanel,
    class: &WheelClassInfo,
    s: &[PositionSummary],
    colour: RGBColor,
) {
    let sd = |p: &PositionSummary| p.variance.sqrt();
    let side = &class.side;
    let mean = worn_curve(class, s, |p| p.mean);
    let lo = worn_curve(class, s, |p| p.mean - 2.0 * sd(p));
    let hi = worn_curve(class, s, |p| p.mean + 2.0 * sd(p));
    panel
        .curves
        .push(curve(&format!("side {side}: mean"), colour, mean, false));
    panel
        .curves
        .push(curve(&format!("side {side}: mean ± 2σ"), colour, lo, true));
    panel.curves.push(curve("", colour, hi, true));
}

/// Adds a class's depth band (p05–p95) and mean depth to `panel`.
fn add_depth(
    panel: &mut BandPanel,
    class: &WheelClassInfo,
    s: &[PositionSummary],
    colour: RGBColor,
) {
    let side = &class.side;
    panel.bands.push(Band {
        label: format!("side {side}: p05–p95"),
        colour,
        lower: depth_curve(class, s, |p| p.p05),
        upper: depth_curve(class, s, |p| p.p95),
    });
    let mean = depth_curve(class, s, |p| p.mean);
    panel
        .curves
        .push(curve(&format!("side {side}: mean"), colour, mean, false));
}

/// The profile and depth panels of one axle of a vehicle type at the last snapshot.
fn axle_panels(f: &Forecast, classes: &[usize], axle: u32) -> [BandPanel; 2] {
    let last = f.layout.snapshot_days.len().saturating_sub(1);
    let day = f
        .layout
        .snapshot_days
        .get(last)
        .copied()
        .unwrap_or(f64::NAN);
    let mut profile = BandPanel::new(
        format!("axle {axle}: worn profile at day {day:.0}"),
        "lateral position y [mm] (field side →)",
        "z [mm] (up)",
    );
    let mut depth = BandPanel::new(
        format!("axle {axle}: depth at day {day:.0}"),
        "lateral position y on the nominal profile [mm]",
        "wear depth along the normal [mm]",
    );
    depth.legend = LegendAt::UpperRight;
    for (k, &c) in classes.iter().enumerate() {
        let info = &f.layout.wheel_classes[c];
        let Some(s) = f.wheel_manifolds.get(c).and_then(|m| m.get(last)) else {
            continue;
        };
        if k == 0 {
            profile.curves.push(nominal_curve(info));
        }
        add_worn_profiles(&mut profile, info, s, series_colour(k));
        add_depth(&mut depth, info, s, series_colour(k));
    }
    [profile, depth]
}

/// Classes of a vehicle type grouped by axle, ascending.
fn classes_by_axle(layout: &PlanLayout, vehicle_type: &str) -> Vec<(u32, Vec<usize>)> {
    let mut axles: Vec<(u32, Vec<usize>)> = Vec::new();
    for (c, info) in layout.wheel_classes.iter().enumerate() {
        if info.vehicle_type != vehicle_type {
            continue;
        }
        match axles.iter_mut().find(|(a, _)| *a == info.axle) {
            Some((_, list)) => list.push(c),
            None => axles.push((info.axle, vec![c])),
        }
    }
    axles.sort_by_key(|(a, _)| *a);
    axles
}

/// The wheel profile band figure of one vehicle type.
pub fn wheel_band_figure(f: &Forecast, vehicle_type: &str) -> PanelFigure {
    let panels = classes_by_axle(&f.layout, vehicle_type)
        .iter()
        .flat_map(|(axle, classes)| axle_panels(f, classes, *axle))
        .collect();
    PanelFigure {
        title: format!(
            "{vehicle_type}: wheel profiles at the horizon ({} scenario)",
            f.layout.scenario
        ),
        panels,
        columns: 1,
        width: 1100,
        panel_height: 340,
    }
}

/// The smallest initial diameter among the vehicles carrying wheel class `c`, m.
fn smallest_diameter(layout: &PlanLayout, c: usize) -> Option<f64> {
    layout
        .vehicles
        .iter()
        .filter(|v| v.wheel_classes.contains(&c))
        .map(|v| v.initial_diameter_m)
        .filter(|d| d.is_finite())
        .min_by(f64::total_cmp)
}

/// The Sd fan panel of wheel class `c`.
fn sd_panel(f: &Forecast, c: usize) -> BandPanel {
    let info = &f.layout.wheel_classes[c];
    let mut panel = BandPanel::new(info.label.clone(), "time [days]", "Sd [mm]");
    let days = &f.layout.snapshot_days;
    let spreads = f.wheel_measures.get(c).map(Vec::as_slice).unwrap_or(&[]);
    let series = |g: fn(&crate::planner::aggregate::Spread) -> f64| -> Vec<(f64, f64)> {
        days.iter()
            .zip(spreads)
            .map(|(t, m)| (*t, g(&m.sd) / MM))
            .collect()
    };
    let colour = series_colour(0);
    panel.bands.push(Band {
        label: "p05–p95".into(),
        colour,
        lower: series(|s| s.p05),
        upper: series(|s| s.p95),
    });
    // Sd falls from the upper left towards the limit below: the middle left stays free.
    panel.legend = LegendAt::MiddleLeft;
    panel
        .curves
        .push(curve("median", colour, series(|s| s.p50), false));
    panel
        .curves
        .push(curve("mean", series_colour(1), series(|s| s.mean), true));
    if let (Some(d), Some(first), Some(last)) =
        (smallest_diameter(&f.layout, c), days.first(), days.last())
    {
        let limit = en15313_limits(d).sd_min / MM;
        let label = format!("EN 15313 Sd min {limit:.1} mm (d {:.0} mm)", d / MM);
        panel.curves.push(curve(
            &label,
            LIMIT_RED,
            vec![(*first, limit), (*last, limit)],
            false,
        ));
    }
    panel
}

/// The Sd fan figure of one vehicle type: a panel per class, sides side by side.
pub fn sd_fan_figure(f: &Forecast, vehicle_type: &str) -> PanelFigure {
    let panels = classes_by_axle(&f.layout, vehicle_type)
        .iter()
        .flat_map(|(_, classes)| classes.iter().map(|&c| sd_panel(f, c)).collect::<Vec<_>>())
        .collect();
    PanelFigure {
        title: format!("{vehicle_type}: flange thickness Sd over the horizon"),
        panels,
        columns: 2,
        width: 1100,
        panel_height: 300,
    }
}

/// Rails drawn in the side-wear plot: those of curved sections, tightest first (all rails,
/// in layout order, when no section has a radius).
fn plotted_rails(layout: &PlanLayout) -> Vec<usize> {
    let mut curved: Vec<usize> = (0..layout.rails.len())
        .filter(|&r| layout.rails[r].min_radius_m.is_some())
        .collect();
    if curved.is_empty() {
        return (0..layout.rails.len()).collect();
    }
    curved.sort_by(|&a, &b| {
        let ra = layout.rails[a].min_radius_m.unwrap_or(f64::INFINITY);
        let rb = layout.rails[b].min_radius_m.unwrap_or(f64::INFINITY);
        ra.total_cmp(&rb).then(a.cmp(&b))
    });
    curved
}

/// Side wear at the horizon per rail: mean dots and p05–p95 whiskers, one row per rail
/// (the tightest curve on top).
pub fn rail_side_wear_figure(f: &Forecast) -> PanelFigure {
    let rails = plotted_rails(&f.layout);
    let last = f.layout.snapshot_days.len().saturating_sub(1);
    let day = f
        .layout
        .snapshot_days
        .get(last)
        .copied()
        .unwrap_or(f64::NAN);
    let mut panel = BandPanel::new(
        format!("side wear at day {day:.0}: mean (dot), p05–p95 (whisker)"),
        "side wear [mm]",
        "",
    );
    panel.legend = LegendAt::LowerRight;
    let colour = series_colour(0);
    let mut means = Vec::new();
    let n = rails.len();
    for (k, &r) in rails.iter().enumerate().rev() {
        let info = &f.layout.rails[r];
        let radius = info
            .min_radius_m
            .map_or(String::new(), |r| format!(" (R {r:.0} m)"));
        panel.y_names.push(format!("{}{radius}", info.label));
        let Some(m) = f.rail_measures.get(r).and_then(|m| m.get(last)) else {
            continue;
        };
        let y = (n - 1 - k) as f64;
        let label = if k == 0 { "p05–p95" } else { "" };
        let whisker = vec![(m.side.p05 / MM, y), (m.side.p95 / MM, y)];
        panel.curves.push(curve(label, colour, whisker, false));
        means.push((m.side.mean / MM, y));
    }
    panel.curves.push(Curve {
        label: "mean".into(),
        colour,
        points: means,
        dashed: false,
        dots: true,
    });
    PanelFigure {
        title: format!(
            "rail side wear at the horizon ({} scenario)",
            f.layout.scenario
        ),
        panels: vec![panel],
        columns: 1,
        width: 1000,
        panel_height: (140 + 30 * n as u32).clamp(320, 4000),
    }
}

/// Wheelsets turned per month: mean and p05–p95 band.
pub fn workshop_figure(f: &Forecast) -> PanelFigure {
    let mut panel = BandPanel::new(
        "wheelsets turned per month (30.4375-day months from day 0)".into(),
        "month",
        "wheelsets turned",
    );
    let at = |g: fn(&crate::planner::aggregate::MonthLoad) -> f64| -> Vec<(f64, f64)> {
        f.workshop
            .iter()
            .map(|m| (f64::from(m.month), g(m)))
            .collect()
    };
    let colour = series_colour(0);
    panel.bands.push(Band {
        label: "p05–p95 across samples".into(),
        colour,
        lower: at(|m| m.wheelsets.p05),
        upper: at(|m| m.wheelsets.p95),
    });
    panel
        .curves
        .push(curve("mean", colour, at(|m| m.wheelsets.mean), false));
    panel.curves.push(Curve {
        label: String::new(),
        colour,
        points: at(|m| m.wheelsets.mean),
        dashed: false,
        dots: true,
    });
    PanelFigure {
        title: format!("workshop load ({} scenario)", f.layout.scenario),
        panels: vec![panel],
        columns: 1,
        width: 1000,
        panel_height: 480,
    }
}

/// Every figure of a forecast with its file name (only those with data to draw).
pub fn forecast_figures(f: &Forecast) -> Vec<(String, PanelFigure)> {
    let mut out = Vec::new();
    let mut stems: Vec<String> = Vec::new();
    for t in vehicle_types(&f.layout) {
        // Distinct types whose names map to the same file stem get a counter.
        let mut stem = file_stem(&t);
        if stems.contains(&stem) {
            stem = format!("{stem}_{}", stems.len() + 1);
        }
        stems.push(stem.clone());
        out.push((format!("wheel_bands_{stem}.svg"), wheel_band_figure(f, &t)));
        out.push((format!("sd_fan_{stem}.svg"), sd_fan_figure(f, &t)));
    }
    out.push(("rail_side_wear.svg".into(), rail_side_wear_figure(f)));
    out.push(("workshop_load.svg".into(), workshop_figure(f)));
    out.retain(|(_, fig)| fig.panels.iter().any(BandPanel::has_data));
    out
}

/// Draws every figure of a forecast into `dir`; returns the file names written.
pub fn write_forecast_plots(dir: &Path, f: &Forecast) -> Result<Vec<String>, PlotError> {
    let mut names = Vec::new();
    for (name, figure) in forecast_figures(f) {
        render(&dir.join(&name), &figure)?;
        names.push(name);
    }
    Ok(names)
}
