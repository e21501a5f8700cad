//! Profile plots: several profiles overlaid in mm with equal axis scales and a legend, and,
//! against a reference, the wear depth along the profile in a second panel.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{padded_range, render, series_colour, Figure, PlotError, FONT_FAMILY};
use crate::profile::{Profile, ProfilePoint, MM};

/// A profile to draw, with its legend label.
pub struct LabelledProfile<'a> {
    pub label: String,
    pub profile: &'a Profile,
}

/// Wear depth along a reference profile: (lateral position y, depth), both mm.
pub struct DepthSeries {
    pub label: String,
    pub points_mm: Vec<(f64, f64)>,
}

/// Width of the profile panel in pixels; its height follows from the data for equal scales.
const PANEL_WIDTH_PX: u32 = 1100;
const DEPTH_PANEL_HEIGHT_PX: u32 = 320;
const MARGIN_PX: u32 = 70;

/// Draws the profiles (and optional wear depths) into an SVG or PNG file, written through a
/// temporary file so a failed plot leaves no partial file.
pub fn plot_profiles(
    path: &Path,
    profiles: &[LabelledProfile],
    depths: &[DepthSeries],
) -> Result<(), PlotError> {
    if profiles.is_empty() {
        return Err(PlotError::Empty("no profile given".into()));
    }
    let y_range = padded_range(
        profiles
            .iter()
            .flat_map(|p| p.profile.points().iter().map(|q| q.y_m() / MM)),
        0.04,
    );
    let z_range = padded_range(
        profiles
            .iter()
            .flat_map(|p| p.profile.points().iter().map(|q| q.z_m() / MM)),
        0.08,
    );
    let plot_w = (PANEL_WIDTH_PX - 2 * MARGIN_PX) as f64;
    let profile_h =
        ((z_range.1 - z_range.0) / (y_range.1 - y_range.0) * plot_w).ceil() as u32 + 2 * MARGIN_PX;
    render(
        path,
        &ProfileFigure {
            profiles,
            depths,
            y_range,
            z_range,
            profile_h,
        },
    )
}

struct ProfileFigure<'a, 'p> {
    profiles: &'a [LabelledProfile<'p>],
    depths: &'a [DepthSeries],
    y_range: (f64, f64),
    z_range: (f64, f64),
    profile_h: u32,
}

impl Figure for ProfileFigure<'_, '_> {
    fn size(&self) -> (u32, u32) {
        (
            PANEL_WIDTH_PX,
            self.profile_h
                + if self.depths.is_empty() {
                    0
                } else {
                    DEPTH_PANEL_HEIGHT_PX
                },
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_all(
            root.clone(),
            self.profiles,
            self.depths,
            self.y_range,
            self.z_range,
            self.profile_h,
        )
    }
}

fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    profiles: &[LabelledProfile],
    depths: &[DepthSeries],
    y_range: (f64, f64),
    z_range: (f64, f64),
    profile_h: u32,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (top, bottom) = if depths.is_empty() {
        (root.clone(), None)
    } else {
        let (t, b) = root.split_vertically(profile_h);
        (t, Some(b))
    };
    draw_profile_panel(&top, profiles, y_range, z_range).map_err(|e| e.to_string())?;
    if let Some(b) = bottom {
        draw_depth_panel(&b, depths, y_range).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn draw_profile_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    profiles: &[LabelledProfile],
    y_range: (f64, f64),
    z_range: (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let lines: Vec<(&str, Vec<(f64, f64)>)> = profiles
        .iter()
        .map(|lp| {
            let points = lp
                .profile
                .points()
                .iter()
                .map(|p| (p.y_m() / MM, p.z_m() / MM));
            (lp.label.as_str(), points.collect())
        })
        .collect();
    let axes = ("lateral position y [mm] (field side →)", "z [mm] (up)");
    draw_line_panel(area, y_range, z_range, axes, &lines)
}

fn draw_depth_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    depths: &[DepthSeries],
    y_range: (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let d_range = padded_range(
        depths
            .iter()
            .flat_map(|d| d.points_mm.iter().map(|p| p.1))
            .chain([0.0]),
        0.1,
    );
    let lines: Vec<(&str, Vec<(f64, f64)>)> = depths
        .iter()
        .map(|d| (d.label.as_str(), d.points_mm.clone()))
        .collect();
    let axes = (
        "lateral position on the reference y [mm]",
        "wear depth along the normal [mm]",
    );
    draw_line_panel(area, y_range, d_range, axes, &lines)
}

/// A panel of labelled lines, one series colour each in order, with its mesh (axis
/// descriptions `axes`: x, y) and a legend.
fn draw_line_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x_range: (f64, f64),
    y_range: (f64, f64),
    axes: (&str, &str),
    lines: &[(&str, Vec<(f64, f64)>)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .x_desc(axes.0)
        .y_desc(axes.1)
        .label_style((FONT_FAMILY, 14))
        .draw()?;
    for (i, (label, points)) in lines.iter().enumerate() {
        let colour = series_colour(i);
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 14))
        .draw()
}
